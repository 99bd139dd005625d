"""The book's double-support split, applied to a measured walk (issue 17, diagnosis).

    .venv/bin/python benchmarks/double_support_split.py [--trial subject01_walk1]

The walking task gets each foot's ground reaction from the total wrench by the book's
two-step algorithm (FORMULATION sec. 4, predyn.dynamics.ground): in double support each foot
carries a share of the one wrench, share_A = d_B / (d_A + d_B) by distance from the ZMP to
the feet's reference points, so both feet's forces point the same way. People's do not:
after heel strike the leading foot brakes while the trailing one pushes off (the
step-to-step transition; Donelan, Kram & Kuo 2002, J Exp Biol 205:3717), and each leg's
force runs roughly along the leg.

This script takes a trial with force plates under each foot (the mocap stage's
`grf.parquet`, `joints.parquet`, `subject.yaml`), replaces the two measured reactions in
every double-support frame (both feet above 20 N) by the book's split of their sum (the
reference points as the walking task's double support has them: the leading foot's heel
points, the trailing foot's ball and toe points, each the mean of the model's contact
points at the IK posture), and runs the same inverse dynamics (predyn.mocap.
inverse_dynamics.run, the trial's own settings) on both. The total wrench is unchanged, so
the residuals are the same; what changes is how the legs share it.

Prints, over the double-support frames of the trial, the per-foot horizontal force (BW)
measured and split, and the hip, knee and ankle flexion moments (N m/kg, RMS and peak
|.|) of both legs with the measured and the split reactions; writes
results/benchmarks/double_support_split.parquet (one row per DOF and source).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from predyn.dynamics import ground  # noqa: E402
from predyn.io import read_table, write_table  # noqa: E402
from predyn.mocap import inverse_dynamics as mid  # noqa: E402
from predyn.mocap.workflow import trial_id_settings, trial_specs  # noqa: E402
from predyn.model import model_from_dict  # noqa: E402

LOADED_N = 20.0
DOFS = ["hip_flexion", "knee_flexion", "ankle_dorsiflexion"]


def contact_reference(model, dyn, q, foot, part):
    """(x, z) mean of the model's contact points of one part of a foot at posture q."""
    names = [p.name for p in model.points]
    pts = {"heel": [f"heel_med_{foot}", f"heel_lat_{foot}"], "front": [f"ball_med_{foot}", f"ball_lat_{foot}", f"toe_{foot}"]}[part]
    pos = np.asarray(dyn.points(q, np.zeros_like(q), np.zeros_like(q))[0])
    xs = [pos[:, names.index(p)] for p in pts]
    return float(np.mean([x[0] for x in xs])), float(np.mean([x[2] for x in xs]))


def split_grf(grf, joints, model):
    """The grf table with both feet's rows in double support replaced by the book's split
    of their summed wrench; returns (table, double-support times)."""
    from predyn.dynamics import Dynamics

    dyn = Dynamics(model)
    w = {c: grf.pivot(index="time", columns="foot", values=c) for c in ("fx", "fy", "fz", "cop_x", "cop_y", "cop_z", "tx", "ty", "tz")}
    q_wide = joints.pivot(index="time", columns="dof", values="q")[list(model.dof_names)]
    ds = w["fy"].index[(w["fy"] > LOADED_N).all(axis=1)]
    out = grf.set_index(["time", "foot"]).sort_index().copy()
    for t in ds:
        F, M0 = np.zeros(3), np.zeros(3)
        for foot in ("r", "l"):
            f = np.array([w[c].at[t, foot] for c in ("fx", "fy", "fz")])
            cop = np.array([w[c].at[t, foot] for c in ("cop_x", "cop_y", "cop_z")])
            tq = np.nan_to_num(np.array([w[c].at[t, foot] for c in ("tx", "ty", "tz")]))
            F, M0 = F + f, M0 + np.cross(cop, f) + tq
        h = float(np.mean([w["cop_y"].at[t, s] for s in ("r", "l")]))  # the plates' surface
        zx, zz, my = ground.zmp(F, M0, h)
        k = int(np.argmin(np.abs(q_wide.index.to_numpy() - t)))
        q = q_wide.iloc[k].to_numpy(float)
        # leading foot: the one further along the walk (the pelvis's direction of travel)
        heel = {s: contact_reference(model, dyn, q, s, "heel") for s in ("r", "l")}
        travel = np.sign(q_wide["pelvis_tx"].iloc[-1] - q_wide["pelvis_tx"].iloc[0]) or 1.0
        lead = "r" if travel * (heel["r"][0] - heel["l"][0]) > 0 else "l"
        trail = "l" if lead == "r" else "r"
        a, b = heel[lead], contact_reference(model, dyn, q, trail, "front")
        sa, sb = ground.split_shares(zx, zz, a, b)
        pa, pb = ground.split_points(zx, zz, a, b, sa, sb)
        for foot, s, p in ((lead, sa, pa), (trail, sb, pb)):
            out.loc[(t, foot), ["fx", "fy", "fz"]] = s * F
            out.loc[(t, foot), ["cop_x", "cop_y", "cop_z"]] = [p[0], h, p[1]]
            out.loc[(t, foot), ["tx", "ty", "tz"]] = [0.0, s * my, 0.0]
    return out.reset_index(), np.asarray(ds, float)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--trial", default="subject01_walk1")
    ap.add_argument("--output", default=str(REPO / "results" / "benchmarks" / "double_support_split.parquet"))
    args = ap.parse_args()
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    spec = trial_specs(cfg["mocap"])[args.trial]
    base = REPO / "results" / "mocap" / args.trial
    joints, _, _ = read_table(base / "joints.parquet")
    grf, _, _ = read_table(base / "grf.parquet")
    subject = yaml.safe_load((base / "subject.yaml").read_text())
    model = model_from_dict(subject["model"], file=base / "subject.yaml")
    settings = trial_id_settings(cfg["mocap"], args.trial)
    split, ds = split_grf(grf, joints, model)
    runs = {src: mid.run(spec, joints, g, model, settings, log=open("/dev/null", "w")) for src, g in (("measured", grf), ("split", split))}
    mass = runs["measured"]["body_mass_kg"]
    bw = mass * 9.81
    t_ik = runs["measured"]["moments"].time.unique()
    in_ds = np.isin(np.round(t_ik, 6), np.round(ds, 6)) | (np.min(np.abs(t_ik[:, None] - ds[None, :]), axis=1) < 0.5 * np.median(np.diff(t_ik)))
    t_ds = set(t_ik[in_ds])
    print(f"{args.trial}: {len(ds)} force-plate samples in double support, {len(t_ds)} IK frames")
    # per-foot anterior-posterior force in double support (BW): the first frames after each heel strike
    for src, g in (("measured", grf), ("split", split)):
        g = g[g.time.isin(ds)]
        wx = g.pivot(index="time", columns="foot", values="fx") / bw
        opposite = float(np.mean(np.sign(wx["r"]) != np.sign(wx["l"])))
        print(f"  {src:8s} fx (BW) r {wx['r'].min():+.3f}..{wx['r'].max():+.3f}, l {wx['l'].min():+.3f}..{wx['l'].max():+.3f}; "
              f"feet pushing opposite ways in {opposite:.0%} of the double support")
    # the split moves load between the feet, not the total: the six residuals must agree
    res = {src: r["residuals"].set_index(["time", "dof"]).sort_index() for src, r in runs.items()}
    col = next(c for c in res["measured"].columns if c not in ("valid",) and np.issubdtype(res["measured"][c].dtype, np.floating))
    diff = (res["split"][col] - res["measured"][col]).abs().max()
    print(f"  residuals ({col}) measured vs split: max |difference| {diff:.2e}")
    rows = []
    for src, r in runs.items():
        m = r["moments"]
        m = m[m.time.isin(t_ds) & m.valid]
        for d in DOFS:
            for side in ("r", "l"):
                v = m[m.dof == f"{d}_{side}"].tau_per_kg.to_numpy()
                rows.append({"source": src, "dof": f"{d}_{side}", "rms_N_m_per_kg": float(np.sqrt(np.mean(v**2))),
                             "peak_abs_N_m_per_kg": float(np.abs(v).max()), "frames": int(v.size)})
    df = pd.DataFrame(rows)
    wide = df.pivot(index="dof", columns="source", values=["rms_N_m_per_kg", "peak_abs_N_m_per_kg"]).round(3)
    print("joint moments over the double-support frames (N m/kg):")
    print(wide.to_string())
    write_table(args.output, df, {"rms_N_m_per_kg": "N m/kg", "peak_abs_N_m_per_kg": "N m/kg"},
                {"trial": args.trial, "script": "benchmarks/double_support_split.py", "loaded_N": LOADED_N})
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
