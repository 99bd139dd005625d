"""Outputs of a lifting case beyond the common whole-body tables: the box's pose over the
lift (box.parquet), the checks of the done-when list on the profile grid (summary
columns), the recording with the box and the figures as the book's 8.10-8.14."""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pandas as pd

from predyn.predict.evaluation import NodeData
from predyn.tasks.wholebody_run import zmp_checks

LIFT_DETERMINANTS = (("hip_flexion_r", "hip flexion"), ("knee_flexion_r", "knee flexion"), ("ankle_dorsiflexion_r", "ankle dorsiflexion"),
                     ("spine*_flexion", "trunk flexion (sum of spine flexions)"), ("shoulder_flexion_r", "shoulder flexion"),
                     ("elbow_flexion_r", "elbow flexion"))


def box_function(setup):
    """Function (y, p) -> (centre (3,), rotation (3, 3) column-major (9,)) of the box."""
    na = len(setup.body.active)
    y = ca.SX.sym("y", 3 * na)
    p = ca.SX.sym("p", setup.params.size)
    d = NodeData(setup.body, y, p, setup.phases[0])
    c, r = setup.box.pose(d)
    return ca.Function("box_pose", [y, p], [c, ca.vec(r)])


def box_poses(setup, ev):
    """(centres (3, N), rotations (N, 3, 3)) on the profile grid of `ev` (its node states)."""
    n = ev["y"].shape[1]
    c, r = box_function(setup).map(n)(ev["y"], np.tile(ev["p"][:, None], (1, n)))
    return np.asarray(c), np.asarray(r).T.reshape(n, 3, 3).transpose(0, 2, 1)


def box_table(ev):
    """time [s], x, y, z [m] (box centre, global), pitch [rad] (rotation of the box's x
    axis above the horizontal, about its width axis)."""
    c, r = ev["box_centre"], ev["box_rotation"]
    pitch = np.arctan2(r[:, 1, 0], np.hypot(r[:, 0, 0], r[:, 2, 0]))
    return pd.DataFrame({"time": ev["t"], "x": c[0], "y": c[1], "z": c[2], "pitch": pitch})


def box_distance(point, centre, rot, half):
    """Euclidean distance (m) of a point from a solid oriented box (0 inside)."""
    u = np.asarray(rot).T @ (np.asarray(point) - np.asarray(centre))
    return float(np.linalg.norm(np.maximum(np.abs(u) - half, 0.0)))


def clearance(setup, ev):
    """Smallest distance (m) between the box and a collision sphere's surface on the
    profile grid (negative: penetration), and the sphere where it occurs."""
    term = next((t for t in setup.terms if t.kind == "box_clearance"), None)
    if term is None:
        return float("nan"), ""
    q = ev["q"]
    pos = np.asarray(setup.body.dyn.points.map(q.shape[1])(q, np.zeros_like(q), np.zeros_like(q))[0])
    names = setup.body.point_names
    npts = len(names)
    half = 0.5 * np.asarray(setup.box.size)
    best, where = np.inf, ""
    for k in range(q.shape[1]):
        block = pos[:, k * npts : (k + 1) * npts]
        for name, points, radius, _ in term.spheres:
            centre = np.mean([block[:, names.index(p)] for p in points], axis=0)
            dist = box_distance(centre, ev["box_centre"][:, k], ev["box_rotation"][k], half) - radius
            if dist < best:
                best, where = dist, f"{name} at t = {ev['t'][k]:.3f} s"
    return float(best), where


def grip_errors(setup, ev):
    """Largest distance (m) of a hand point from its handle at the start and the end."""
    names = setup.body.point_names
    q = ev["q"][:, [0, -1]]
    pos = np.asarray(setup.body.dyn.points.map(2)(q, np.zeros_like(q), np.zeros_like(q))[0])
    npts = len(names)
    err = 0.0
    for k, where in enumerate(("start", "end")):
        h = setup.box.handle_targets(setup.box_positions[where])
        for point, target in ((setup.box.hand_r, h["r"]), (setup.box.hand_l, h["l"])):
            err = max(err, float(np.linalg.norm(pos[:, k * npts + names.index(point)] - target)))
    return err


def summary_measures(setup, ev):
    """The done-when checks of a solved stage on the profile grid."""
    bw = setup.body.mass * setup.body.gravity
    dist, where = clearance(setup, ev)
    from predyn.predict.carried import moment_on_grid

    moment = moment_on_grid(setup.box, ev["t"], ev["box_centre"], ev["box_rotation"])
    width_axis = np.asarray(ev["box_rotation"])[:, :, 2]  # (N, 3): the hand line, right hand from left
    return {"max_box_moment_Nm": float(np.max(np.linalg.norm(moment, axis=0))), "max_grip_error_m": grip_errors(setup, ev), "min_box_clearance_m": dist, "min_box_clearance_at": where,
            # the box's roll (its width axis against the horizontal) and yaw (against the lateral axis)
            "max_box_roll_deg": float(np.rad2deg(np.max(np.abs(np.arcsin(np.clip(width_axis[:, 1], -1.0, 1.0)))))),
            "max_box_yaw_deg": float(np.rad2deg(np.max(np.abs(np.arctan2(width_axis[:, 0], np.abs(width_axis[:, 2])))))),
            **zmp_checks(ev), **setup.torque_limit_measures(ev),
            "peak_grf_vertical_bw": float(np.max(ev["grf"]["r"][0][1] + ev["grf"]["l"][0][1]) / bw)}


SUMMARY_UNITS = {"max_box_moment_Nm": "N m", "box_mass_kg": "kg", "duration_s": "s", "box_start_height_m": "m", "box_end_height_m": "m", "max_grip_error_m": "m",
                 "min_box_clearance_m": "m", "min_box_clearance_at": "", "zmp_inside_share": "", "min_zmp_margin_m": "m",
                 "peak_grf_vertical_bw": "body weights", "max_torque_limit_ratio": "", "max_torque_limit_ratio_dof": "", "max_box_roll_deg": "deg",
                 "max_box_yaw_deg": "deg"}


def add_box(setup, ev):
    """ev plus the box's pose on its grid (keys box_centre (3, N), box_rotation (N, 3, 3))."""
    if "box_centre" not in ev:
        ev["box_centre"], ev["box_rotation"] = box_poses(setup, ev)
    return ev


# -- recording -------------------------------------------------------------------------
def _faces(corners):
    """Four closed faces (top, bottom, right, left) of a box's (3, 8) corners, as (4, 3)."""
    c = corners.T  # index = 4 sx + 2 sy + sz with s in {0: -, 1: +}
    idx = {"top": [2, 3, 7, 6], "bottom": [0, 1, 5, 4], "right": [1, 3, 7, 5], "left": [0, 2, 6, 4]}
    return {k: c[v] for k, v in idx.items()}


def write_lifting_recording(setup, ev, path, properties):
    """The lift: the figure, the box (its faces), GRF arrows at the centres of pressure,
    the ZMP and the support polygon, on one timeline."""
    from predyn.io.recording import write_recording
    from predyn.tasks.wholebody_run import _polygons, grf_loads

    loads = grf_loads(ev["grf"])
    zx, zz = ev["zmp"]
    polygons = {"support_polygon": _polygons(setup, dict(ev, mirrored=[False] * len(ev["t"])))}
    faces = [_faces(setup.box.corners(ev["box_centre"][:, k], ev["box_rotation"][k])) for k in range(len(ev["t"]))]
    for name in ("top", "bottom", "right", "left"):
        polygons[f"box/{name}"] = [f[name] for f in faces]
    write_recording(path, setup.model, ev["t"], ev["q"].T, ev["tau"].T, loads=loads, properties=properties, dynamics=setup.body.dyn,
                    extra_scalars={"zmp/margin_m": ev["margin"], "zmp/x_m": zx, "zmp/z_m": zz, "box/height_m": ev["box_centre"][1]},
                    markers={"zmp": np.vstack([zx, np.zeros_like(zx), zz]).T[:, None, :], "box/centre": ev["box_centre"].T[:, None, :]},
                    polygons=polygons)


# -- figures ---------------------------------------------------------------------------
def determinant(setup, ev, pattern, key="q"):
    """A determinant's curve (N,): one DOF, or the sum over a pattern (trunk flexion)."""
    from predyn.predict.terms import glob_match

    names = setup.model.dof_names
    return sum(ev[key][names.index(n)] for n in glob_match(names, [pattern]))


def lifting_figures(setup, ev, rows, directory):
    """snapshots.png (8.10), zmp.png (8.11), grf.png (8.12), torques.png (8.13),
    determinants.png (8.14) in `directory`."""
    from matplotlib.figure import Figure

    from predyn.io.figures import save_figure, save_sagittal

    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    status = {r["stage"]: r["status"] for r in rows}
    title = f"{setup.task.name}/{setup.name}: {status.get('optimal', '')}"
    dyn, pnames = setup.body.dyn, setup.body.point_names
    pct = 100.0 * ev["t"] / ev["t"][-1]
    bw = setup.body.mass * setup.body.gravity

    fig = Figure(figsize=(11, 4))
    ax = fig.add_subplot(111)
    chains = [("hip_r", "knee_r", "ankle_r", "heel_r", "ball_r"), ("midhip", "spine1", "spine2", "spine3", "spine4", "neck_lower", "neck_upper", "head_top"),
              ("shoulder_r", "elbow_r", "wrist_r", "hand_r")]
    n = ev["q"].shape[1]
    for j, k in enumerate(np.linspace(0, n - 1, 6).astype(int)):
        q = ev["q"][:, k]
        pos = np.asarray(dyn.points(q, np.zeros_like(q), np.zeros_like(q))[0])
        dx = 1.0 * j
        for chain in chains:
            idx = [pnames.index(p) for p in chain]
            ax.plot(pos[0, idx] + dx, pos[1, idx], color="0.2", lw=1.2)
        corners = setup.box.corners(ev["box_centre"][:, k], ev["box_rotation"][k])
        side = _faces(corners)["right"]
        ax.fill(side[:, 0] + dx, side[:, 1], color="C1", alpha=0.5)
        ax.text(dx, -0.12, f"{pct[k]:.0f} %", ha="center", fontsize=8)
    save_sagittal(fig, ax, d / "snapshots.png", f"{title} - snapshots (sagittal view, right side)",
                  xlabel="x, forward [m] (each snapshot shifted by 1 m)")

    fig = Figure(figsize=(6, 5))
    ax = fig.add_subplot(111)
    order = next(t.order for t in setup.terms if t.kind == "zmp_support")["stance"]
    q0 = ev["q"][:, 0]
    pos = np.asarray(dyn.points(q0, np.zeros_like(q0), np.zeros_like(q0))[0])
    poly = np.array([[pos[2, pnames.index(v)], pos[0, pnames.index(v)]] for v in order + order[:1]])
    ax.plot(poly[:, 0], poly[:, 1], color="C2", label="support polygon")
    sc = ax.scatter(ev["zmp"][1], ev["zmp"][0], c=pct, cmap="viridis", s=8, label="ZMP")
    fig.colorbar(sc, ax=ax, label="% lift")
    ax.set_xlabel("z, right [m]")
    ax.set_ylabel("x, forward [m]")
    ax.set_aspect("equal")
    ax.legend(loc="upper left", bbox_to_anchor=(1.25, 1.0), fontsize=8)
    ax.set_title(f"{title}\nZMP path in the support polygon", fontsize=9)
    save_figure(fig, d / "zmp.png")

    fig = Figure(figsize=(10, 3.5))
    axs = fig.subplots(1, 2)
    for ax, c, label in zip(axs, (1, 0), ("vertical (y)", "fore-aft (x)")):
        for side, color in (("r", "C3"), ("l", "C0")):
            ax.plot(pct, ev["grf"][side][0][c] / bw, color=color, label=f"{'right' if side == 'r' else 'left'} foot")
        ax.set_title(f"GRF, {label}")
        ax.set_ylabel("force [body weights]")
        ax.set_xlabel("% lift")
    axs[1].legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, d / "grf.png")

    names = setup.model.dof_names
    jt = next((t for t in setup.terms if t.kind == "joint_torques" and t.limits is not None), None)
    lims = dict(zip([names[i] for i in setup.body.actuated], jt.limits)) if jt is not None else {}
    fig = Figure(figsize=(11, 3.5))
    axs = fig.subplots(1, 4)
    for ax, dof in zip(axs, ("knee_flexion_r", "hip_flexion_r", "elbow_flexion_r", "spine1_flexion")):
        ax.plot(pct, ev["tau"][names.index(dof)], label="predicted")
        if dof in lims:
            for s in (-1, 1):
                ax.axhline(s * lims[dof], color="0.6", ls="--", lw=0.8, label="limit" if s > 0 else None)
        ax.set_title(dof.replace("_", " ") + " torque", fontsize=9)
        ax.set_ylabel("torque [N m]")
        ax.set_xlabel("% lift")
    axs[-1].legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, d / "torques.png")

    fig = Figure(figsize=(11, 6))
    axs = fig.subplots(2, 3)
    for ax, (pattern, label) in zip(axs.ravel(), LIFT_DETERMINANTS):
        ax.plot(pct, np.rad2deg(determinant(setup, ev, pattern)))
        ax.set_title(label, fontsize=9)
        ax.set_ylabel("angle [deg]")
        ax.set_xlabel("% lift")
    fig.suptitle(title + " - determinants")
    fig.tight_layout()
    save_figure(fig, d / "determinants.png")
