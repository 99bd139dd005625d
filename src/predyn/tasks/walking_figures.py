"""Figures of a predicted walking step, as the book's 7.16-7.19: a stick diagram, the
gait determinants, hip/knee/ankle torques and the ground reactions over a stride (the
step and its mirror image; no filtering)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from predyn.io.figures import save_figure, save_sagittal

DETERMINANTS = ("hip_flexion", "knee_flexion", "ankle_dorsiflexion")
PELVIS = (("pelvis_tilt", "pelvic tilt (anterior -)"), ("pelvis_list", "pelvic list"), ("pelvis_rotation", "pelvic rotation"))


def stride(setup, ev, key):
    """(t over 2T, a DOF's curve over the stride): step 1 as predicted, then the mirrored
    step for step 2: the mirror DOF's values (a left DOF takes the right side's values of
    step 1) with the sign the task's symmetry gives it (`symmetry.negate`: pelvic list
    and rotation, lateral/rotational spine and neck DOFs change sign; pelvis_tx of `q`
    advanced by one step length), as `wholebody_run.mirror_full` builds the next step."""
    from predyn.predict.terms import glob_match
    from predyn.tasks.phases import mirror_name as _mirror_name

    names = setup.model.dof_names
    T = setup.layout.duration
    if int(setup.gait.get("steps", 1)) == 2:  # already a stride
        return ev["t"], lambda dof: ev[key][names.index(dof)]
    t = np.concatenate([ev["t"], ev["t"][1:] + T])
    neg = setup.task.data.get("symmetry", {}).get("negate", [])

    def side(dof):
        a = ev[key][names.index(dof)]
        sign = -1.0 if glob_match([dof], neg) else 1.0
        b = sign * np.asarray(ev[key][names.index(_mirror_name(dof))], float)
        if key == "q" and dof == "pelvis_tx":
            b = b + float(setup.gait["step_length_m"])
        return np.concatenate([a, b[1:]])

    return t, side


def determinant_curves(setup, ev):
    """The curves determinants.png draws: (% stride, {dof: angle [deg]}) for the left
    hip, knee and ankle (`<determinant>_l`) and the pelvis DOFs of PELVIS."""
    t, side = stride(setup, ev, "q")
    dofs = [d + "_l" for d in DETERMINANTS] + [d for d, _ in PELVIS]
    return 100 * t / t[-1], {d: np.rad2deg(side(d)) for d in dofs}


def walking_figures(setup, ev, rows, directory):
    """Write stick.png, determinants.png, torques.png and grf.png into `directory`."""
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    status = {r["stage"]: r["status"] for r in rows}
    title = f"{setup.task.name}/{setup.name}: {status.get('optimal', '')}"
    model, dyn = setup.model, setup.body.dyn
    names = model.dof_names
    bw = setup.body.mass * setup.body.gravity

    # stick diagram (sagittal view), one figure every 10 % of the step
    fig = Figure(figsize=(10, 4))
    ax = fig.add_subplot(111)
    n = ev["q"].shape[1]
    pnames = setup.body.point_names
    chains = [("hip_r", "knee_r", "ankle_r", "heel_r", "ball_r", "toe_r"), ("hip_l", "knee_l", "ankle_l", "heel_l", "ball_l", "toe_l"),
              ("midhip", "spine4", "neck_upper", "head_top"), ("shoulder_r", "elbow_r", "wrist_r"), ("shoulder_l", "elbow_l", "wrist_l")]
    for k in np.linspace(0, n - 1, 11).astype(int):
        q = ev["q"][:, k]
        pos = np.asarray(dyn.points(q, np.zeros_like(q), np.zeros_like(q))[0])
        for c, chain in enumerate(chains):
            idx = [pnames.index(p) for p in chain if p in pnames]
            ax.plot(pos[0, idx], pos[1, idx], color=("C3" if chain[0].endswith("_r") else "C0" if chain[0].endswith("_l") else "0.3"), lw=1)
    save_sagittal(fig, ax, d / "stick.png", f"{title} - stick diagram every 10 % of the step (right red, left blue)")

    # determinants over a stride (left side)
    pct, curves = determinant_curves(setup, ev)
    fig = Figure(figsize=(10, 7))
    axs = fig.subplots(2, 3)
    for ax, det in zip(axs[0], DETERMINANTS):
        ax.plot(pct, curves[det + "_l"])
        ax.set_title(det.replace("_", " "))
        ax.set_ylabel("angle [deg]")
    for ax, (dof, label) in zip(axs[1], PELVIS):
        ax.plot(pct, curves[dof])
        ax.set_title(label + " (step 1; step 2 mirrored)")
        ax.set_ylabel("angle [deg]")
    for ax in axs.ravel():
        ax.set_xlabel("% stride (left heel strike to left heel strike)")
    fig.suptitle(title + " - determinants")
    fig.tight_layout()
    save_figure(fig, d / "determinants.png")

    # hip, knee, ankle torques (N m/kg) with the torque limits
    t, tside = stride(setup, ev, "tau")
    pct = 100 * t / t[-1]
    fig = Figure(figsize=(10, 3.5))
    axs = fig.subplots(1, 3)
    lims = dict(zip([names[i] for i in setup.body.actuated], setup.terms[0].limits if getattr(setup.terms[0], "limits", None) is not None else []))
    for ax, det in zip(axs, DETERMINANTS):
        ax.plot(pct, tside(det + "_l") / setup.body.mass, label="predicted")
        if det + "_l" in lims:
            for s in (-1, 1):
                ax.axhline(s * lims[det + "_l"] / setup.body.mass, color="0.6", ls="--", lw=0.8, label="limit" if s > 0 else None)
        ax.set_title(det.replace("_", " ") + " torque (left)")
        ax.set_ylabel("torque [N m/kg]")
        ax.set_xlabel("% stride")
    axs[0].legend(loc="best", fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, d / "torques.png")

    # ground reaction of the left foot over a stride (body weights)
    fl, _ = ev["grf"]["l"]
    fr, _ = ev["grf"]["r"]
    stride_case = int(setup.gait.get("steps", 1)) == 2
    f = fl / bw if stride_case else np.hstack([fl, (fr * np.array([[1.0], [1.0], [-1.0]]))[:, 1:]]) / bw
    fig = Figure(figsize=(10, 3.5))
    axs = fig.subplots(1, 3)
    for ax, c, label in zip(axs, range(3), ("fore-aft (x)", "vertical (y)", "lateral (z)")):
        ax.plot(pct, f[c])
        ax.set_title(f"left foot GRF, {label}")
        ax.set_ylabel("force [body weights]")
        ax.set_xlabel("% stride")
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, d / "grf.png")
