"""Gait and lifting determinants of a joints table [FORMULATION sec. 13, book 7.12 / 8.6]:
the same functions serve measured motion (results/mocap/<trial>/joints.parquet) and
predicted motion (results/predict/<task>/<case>/profiles.parquet: time, dof, q).

API (for measured and predicted walking alike):

    t, dets = joints_determinants(joints, model, task="walking")   # {name: (N,) deg or m}
    curves = cycle_curves(t, dets, t0, t1)                         # {name: (pct, values)}
    table = predyn.validate.compare_to_band(curves, band, speed_group="Free")
    # band = predyn.validate.read_schwartz2008(path, "joint_rotations", z=1.96)

`determinants(model, q, task)` is the same on a q matrix (N, n) in the model's DOF order.
Names and signs: DETERMINANTS_WALKING / DETERMINANTS_LIFTING (the model declares which DOFs
they read: its `dof_groups.determinants`).
"""

from __future__ import annotations

import numpy as np

from predyn.errors import InputError

__all__ = [
    "DETERMINANTS_WALKING",
    "DETERMINANTS_LIFTING",
    "DETERMINANT_UNITS",
    "pelvis_asis_psis_tilt",
    "determinants",
    "lateral_displacement",
    "q_matrix",
    "determinants_table",
    "joints_determinants",
    "cycle_curves",
]


_SAGITTAL = [
    "hip_flexion_r",
    "hip_flexion_l",
    "knee_flexion_r",
    "knee_flexion_l",
    "ankle_dorsiflexion_r",
    "ankle_dorsiflexion_l",
    "pelvic_tilt",
    "pelvic_rotation",
    "pelvic_lateral_displacement",
]

# the frontal-plane determinants of walking (Schwartz 2008 tabulates both): the hips'
# adduction and the pelvis's obliquity
DETERMINANTS_WALKING = _SAGITTAL + ["hip_adduction_r", "hip_adduction_l", "pelvic_obliquity"]


DETERMINANTS_LIFTING = _SAGITTAL + [
    "trunk_flexion",
    "shoulder_flexion_r",
    "shoulder_flexion_l",
    "elbow_flexion_r",
    "elbow_flexion_l",
]


DETERMINANT_UNITS = {"pelvic_lateral_displacement": "m"}


def pelvis_asis_psis_tilt(model):
    """Anterior tilt (deg) of the model's ASIS-PSIS line at its home posture (PSIS above
    ASIS positive), from its asis/psis marker points; 0 if the model has none."""
    try:
        pts = [np.asarray(model.point(f"{k}_{s}").position) for k in ("asis", "psis") for s in ("r", "l")]
    except KeyError:
        return 0.0
    asis, psis = (pts[0] + pts[1]) / 2, (pts[2] + pts[3]) / 2
    return float(np.degrees(np.arctan2(psis[1] - asis[1], asis[0] - psis[0])))


def determinants(model, q, task="walking", pelvis_reference="asis_psis"):
    """{name: (N,) values} from joint coordinates q (N, n) rad/m of the 55-DOF model.

    Angles in degrees with the model's anatomical signs (positive = hip/knee/shoulder/elbow
    flexion, ankle dorsiflexion, hip adduction); pelvic_rotation = pelvis_rotation (right side
    forward positive); pelvic_obliquity = -pelvis_list (right side up positive; walking
    only, with the hips' adduction); pelvic_lateral_displacement (m) = the pelvis origin's
    distance to the right of the trial's line of progression (lateral_displacement);
    trunk_flexion = the sum of the four spine flexions (thorax relative to the pelvis).

    pelvis_reference 'asis_psis' (default) measures pelvic tilt and hip flexion against the
    ASIS-PSIS plane, as Plug-in Gait and the normative tables do: pelvic_tilt = anterior tilt
    of the ASIS-PSIS line = t0 - pelvis_tilt, hip_flexion = hip_flexion(q) + t0, with t0 the
    model's home ASIS-PSIS tilt (pelvis_asis_psis_tilt; 9.9 deg for wholebody). 'model' uses
    the model's pelvis frame (level at home): pelvic_tilt = -pelvis_tilt, hip flexion = q.
    """
    names = model.dof_names
    idx = {n: i for i, n in enumerate(names)}

    def anat(d):
        j = model.joints[idx[d]]
        sign = (j.anatomical or {}).get("sign", 1)
        zero = (j.anatomical or {}).get("zero", 0.0)
        return np.degrees(sign * (q[:, idx[d]] - zero))

    if pelvis_reference not in ("asis_psis", "model"):
        raise InputError("<determinants>", "pelvis_reference", "'asis_psis' or 'model'", pelvis_reference)
    t0 = pelvis_asis_psis_tilt(model) if pelvis_reference == "asis_psis" else 0.0
    out = {}
    for side in ("r", "l"):
        out[f"hip_flexion_{side}"] = anat(f"hip_flexion_{side}") + t0
        out[f"knee_flexion_{side}"] = anat(f"knee_flexion_{side}")
        out[f"ankle_dorsiflexion_{side}"] = anat(f"ankle_dorsiflexion_{side}")
    out["pelvic_tilt"] = anat("pelvis_tilt") + t0  # anatomical name pelvic_tilt_anterior, sign -1
    out["pelvic_rotation"] = anat("pelvis_rotation")
    out["pelvic_lateral_displacement"] = lateral_displacement(q[:, idx["pelvis_tx"]], q[:, idx["pelvis_tz"]])
    if task == "walking":
        for side in ("r", "l"):
            out[f"hip_adduction_{side}"] = anat(f"hip_adduction_{side}")
        out["pelvic_obliquity"] = anat("pelvis_list")  # anatomical name pelvic_obliquity_right_up, sign -1
    if task == "lifting":
        out["trunk_flexion"] = sum(anat(f"spine{k}_flexion") for k in (1, 2, 3, 4))
        for side in ("r", "l"):
            out[f"shoulder_flexion_{side}"] = anat(f"shoulder_flexion_{side}")
            out[f"elbow_flexion_{side}"] = anat(f"elbow_flexion_{side}")
    order = DETERMINANTS_LIFTING if task == "lifting" else DETERMINANTS_WALKING
    return {k: out[k] for k in order}


def lateral_displacement(x, z):
    """Signed distance (m, positive = right of the walking direction) of the horizontal path
    (x, z) from its line of progression: through the mean point, along the start-to-end
    direction (for a treadmill trial, whose pelvis barely moves forward, along X)."""
    x = np.asarray(x, float)
    z = np.asarray(z, float)
    ok = np.isfinite(x) & np.isfinite(z)
    out = np.full_like(x, np.nan)
    if ok.sum() < 2:
        return out
    p = np.column_stack([x[ok], z[ok]])
    c = p.mean(axis=0)
    span = p[-1] - p[0]
    if np.linalg.norm(span) < 0.3:  # treadmill / in place: progression along predyn X
        d = np.array([1.0, 0.0])
    else:  # the start-to-end direction (a fitted line would lean toward the sway of the ends)
        d = span / np.linalg.norm(span)
    right = np.array([-d[1], d[0]])  # X forward, Z right: right of (dx, dz) is (-dz, dx)
    out[ok] = (p - c) @ right
    return out


def q_matrix(joints, dof_names):
    """(time (N,), q (N, n)) from a long joints table (time, dof, q)."""
    wide = joints.pivot(index="time", columns="dof", values="q")
    missing = [d for d in dof_names if d not in wide.columns]
    if missing:
        raise InputError("<joints.parquet>", "dof", f"every DOF of the model ({len(dof_names)})", missing[:3])
    return wide.index.to_numpy(float), wide[dof_names].to_numpy(float)


def determinants_table(t, dets, valid=None):
    """Long table (time, determinant, value, unit, valid); valid per frame (default all)."""
    import pandas as pd

    valid = np.ones(len(t), bool) if valid is None else np.asarray(valid, bool)
    frames = [
        pd.DataFrame({"time": t, "determinant": k, "value": v, "unit": DETERMINANT_UNITS.get(k, "deg"), "valid": valid})
        for k, v in dets.items()
    ]
    return pd.concat(frames, ignore_index=True)


def joints_determinants(joints, model, task="walking", pelvis_reference="asis_psis"):
    """(time (N,), {determinant: (N,)}) of a long joints/profiles table (time, dof, q)."""
    t, q = q_matrix(joints, model.dof_names)
    return t, determinants(model, q, task, pelvis_reference)


def cycle_curves(t, dets, t0, t1, n=51):
    """{determinant: (pct (n,), values (n,))}: each series linearly resampled on 0..100 % of
    the interval [t0, t1] (NaN outside the samples), the form compare_to_band takes."""
    t = np.asarray(t, float)
    pct = np.linspace(0.0, 100.0, int(n))
    tt = t0 + (t1 - t0) * pct / 100.0
    return {k: (pct, np.interp(tt, t, np.asarray(v, float), left=np.nan, right=np.nan)) for k, v in dets.items()}
