"""The stance hip's moment in the world frame, and where the hip sits, for walking profiles
(issue 17: is the pelvis's turn a physical saving or one of the hip's Euler axes?).

    .venv/bin/python benchmarks/stance_hip_moment.py [profiles.parquet[=label] ...]

Default inputs: the step's own profiles and those of `ablate_walking.py` variants `default`
and `pelvis_held` of the first table (v0), where they exist. For each, over single
support (25-95 % of the step, the left leg in stance):

- the moment vector M at the left hip joint in world axes, from the three hip torques
  (tau_i = a_i . M, a_i the DOF axes from forward kinematics; N m/kg): its forward (x,
  frontal plane), vertical (y) and lateral (z, sagittal plane) components and |M|. An
  effort on the joint-axis torques could gain from a skewed decomposition; |M| cannot.
- geometry (m): the hip joint centre against the whole-body COM and the ankle across the
  walk (z), and the hips' separation along the walk (x).

Prints one line per input; no file (the inputs are the ablation's outputs).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pandas as pd

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from predyn.model import load_model  # noqa: E402
from predyn.model.anthropometry import forward_kinematics  # noqa: E402

MODEL = REPO / "config" / "models" / "wholebody.yaml"
DEFAULTS = [(REPO / "results" / "predict" / "walking" / "step" / "profiles.parquet", "step"),
            (REPO / "results" / "benchmarks" / "walking_ablation_profiles_v0:default.parquet", "v0:default"),
            (REPO / "results" / "benchmarks" / "walking_ablation_profiles_v0:pelvis_held.parquet", "v0:pelvis_held")]


def world_point(model, frames, name):
    p = next(p for p in model.points if p.name == name)
    return (frames[p.frame] @ np.array([*p.position, 1.0]))[:3]


def body_com(model, frames):
    m = np.array([j.link.mass for j in model.joints])
    c = np.array([(frames[j.index] @ np.array([*j.link.com, 1.0]))[:3] for j in model.joints])
    return (m[:, None] * c).sum(axis=0) / m.sum()


def hip_moment(model, frames, tau, side):
    """World-frame moment vector (3,) at the hip of `side` from its three DOF torques."""
    names = model.dof_names
    axes, t = [], []
    for dof in (f"hip_flexion_{side}", f"hip_adduction_{side}", f"hip_rotation_{side}"):
        j = model.joints[names.index(dof)]
        base = (frames[j.parent] if j.parent >= 0 else np.eye(4)) @ np.asarray(j.origin)
        axes.append(base[:3, 2])
        t.append(tau[names.index(dof)])
    return np.linalg.solve(np.array(axes), np.array(t))


def analyse(model, path, mass):
    prof = pd.read_parquet(path)
    names = model.dof_names
    Q = prof.pivot(index="time", columns="dof", values="q")[names]
    T = prof.pivot(index="time", columns="dof", values="tau")[names]
    dur = float(Q.index.max())
    rows = []
    for t in Q.index[(Q.index > 0.25 * dur) & (Q.index < 0.95 * dur)]:
        F = forward_kinematics(model, Q.loc[t].to_numpy())
        M = hip_moment(model, F, T.loc[t].to_numpy(), "l") / mass
        hip, ankle, com = world_point(model, F, "hip_l"), world_point(model, F, "ankle_l"), body_com(model, F)
        rows.append({"Mx": abs(M[0]), "My": abs(M[1]), "Mz": abs(M[2]), "M": float(np.linalg.norm(M)),
                     "hip_to_com_z": abs(hip[2] - com[2]), "hip_to_ankle_z": abs(hip[2] - ankle[2]),
                     "hips_dx": abs(world_point(model, F, "hip_r")[0] - hip[0])})
    d = pd.DataFrame(rows)
    rot = np.rad2deg(Q["pelvis_rotation"].to_numpy())
    return d, (rot.min(), rot.max())


def main():
    args = sys.argv[1:]
    inputs = [(Path(a.split("=")[0]), a.split("=")[1] if "=" in a else Path(a).stem) for a in args] or [d for d in DEFAULTS if d[0].is_file()]
    model = load_model(MODEL)
    mass = model.total_mass
    for path, label in inputs:
        d, (r0, r1) = analyse(model, path, mass)
        mean, peak = d.mean(), d.max()
        print(f"{label:16s} pelvis rotation {r0:5.1f}..{r1:5.1f} deg | stance hip, N m/kg mean (peak): frontal {mean.Mx:.2f} ({peak.Mx:.2f}) "
              f"sagittal {mean.Mz:.2f} ({peak.Mz:.2f}) vertical {mean.My:.2f} |M| {mean.M:.2f} | m: hip-COM across {mean.hip_to_com_z:.3f} "
              f"hip-ankle across {mean.hip_to_ankle_z:.3f} hips along the walk {mean.hips_dx:.3f}")


if __name__ == "__main__":
    main()
