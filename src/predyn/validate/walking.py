"""Predicted walking against normative gait (Schwartz et al. 2008, Free speed): the
determinants, the joint moments (N m/kg) and the ground reaction (body weights) of a
predicted step, assembled into a stride of the left side (the step, then its mirror),
compared by the share of the cycle inside the table's band, R^2 at key frames
(0, 20, ..., 100 %) and E_i = integral of the squared error over the cycle (FORMULATION
sec. 13).

The stride of the left side. The predicted step runs from left heel strike (t = 0) to right
heel strike (t = T); the next step is its mirror image (sides swapped; the lateral and
rotational pelvis DOFs change sign, as the task's symmetry condition states), so over the
stride (0..2T = 0..100 %) the left side's curve is the left DOF over the step, then the
right DOF over the step; a pelvis DOF that changes sign in the mirror is the DOF over the
step, then minus it. A case that already covers a whole stride (`mirror=False`) is used
as it is.

Sign maps to the table's conventions (Plug-in Gait; the model's anatomical signs are +1 for
every leg DOF: flexion, dorsiflexion, adduction positive):

- angles (deg): hip/knee flexion, ankle dorsiflexion and hip adduction as the model's DOFs;
  pelvic tilt anterior = -pelvis_tilt (the model's anatomical sign -1); pelvic obliquity
  (ipsilateral = left side up) = pelvis_list (the model's right-up obliquity is -pelvis_list);
  pelvic rotation (ipsilateral = left side forward) = -pelvis_rotation (the model's
  pelvis_rotation is right side forward). Pelvic tilt and hip flexion are measured against
  the ASIS-PSIS plane as Plug-in Gait and the measured determinants do
  (predyn.validate.determinants): + t0, the model's home ASIS-PSIS tilt
  (`asis_psis_tilt_deg`; 9.9 deg for wholebody; 0 = the model's pelvis frame).
- moments (N m/kg): the table's are internal, extensor/abductor/plantarflexor positive; the
  model's tau drives q positive, so hip/knee extension moment = -tau(hip/knee flexion)/m,
  ankle plantarflexion moment = -tau(ankle dorsiflexion)/m, hip abduction moment =
  -tau(hip adduction)/m.
- ground reaction (BW): the force on the left foot / (m g); vertical = fy (Y up),
  anterior = fx (X forward).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from predyn.model.gravity import G  # the wholebody model's gravity (m/s^2): body weight = m G
from predyn.validate.bands import KEY_FRAMES, r2_keyframes, share_inside
from predyn.validate.normative import read_schwartz2008

__all__ = [
    "ANGLES",
    "MOMENTS",
    "GRF",
    "G",
    "QUANTITY_UNITS",
    "stride_curves",
    "schwartz_bands",
    "compare_curves",
    "compare_to_schwartz",
    "integral_sq_error",
]


# quantity -> (model DOF of the left side or pelvis, sign)
ANGLES = {
    "hip_flexion_l": ("hip_flexion_l", 1.0),
    "knee_flexion_l": ("knee_flexion_l", 1.0),
    "ankle_dorsiflexion_l": ("ankle_dorsiflexion_l", 1.0),
    "hip_adduction_l": ("hip_adduction_l", 1.0),
    "pelvic_tilt": ("pelvis_tilt", -1.0),
    "pelvic_obliquity": ("pelvis_list", 1.0),
    "pelvic_rotation": ("pelvis_rotation", -1.0),
}
# the quantities measured against the ASIS-PSIS plane (+ t0)
ASIS_PSIS = ("hip_flexion_l", "pelvic_tilt")
MOMENTS = {
    "hip_extension_moment_l": ("hip_flexion_l", -1.0),
    "knee_extension_moment_l": ("knee_flexion_l", -1.0),
    "ankle_plantarflexion_moment_l": ("ankle_dorsiflexion_l", -1.0),
    "hip_abduction_moment_l": ("hip_adduction_l", -1.0),
}
# quantity -> (grf column, sign)
GRF = {"grf_vertical_l": ("fy", 1.0), "grf_anterior_l": ("fx", 1.0)}
# pelvis DOFs that change sign in the mirrored step (the task's symmetry.negate)
MIRROR_NEGATE = ("pelvis_list", "pelvis_rotation", "pelvis_tz")
QUANTITY_UNITS = {**{k: "deg" for k in ANGLES}, **{k: "N m/kg" for k in MOMENTS}, **{k: "BW" for k in GRF}}


def _mirror_dof(dof):
    return dof[:-2] + "_r" if dof.endswith("_l") else dof


def stride_curves(profiles, grf, step_length=None, mass_kg=None, asis_psis_tilt_deg=0.0, mirror=True, gravity=G):
    """Left-side curves over one stride (pct 0..100) from a step's profiles and grf tables:
    step 1 as predicted, step 2 the mirror (the right side's values; see the module
    docstring). Returns a DataFrame (pct, quantity, value, unit) with angles in deg,
    moments in N m/kg, GRF in body weights (m `gravity`). step_length is not needed (kept
    for the caller's record); mirror=False: the tables already cover the stride."""
    if mass_kg is None or not mass_kg > 0:
        raise ValueError(f"stride_curves: a positive body mass is needed, got {mass_kg!r}")
    t = np.unique(profiles["time"].to_numpy(float))
    T = t[-1] - t[0]
    tt = t - t[0]
    wide = {c: profiles.pivot(index="time", columns="dof", values=c).reindex(t) for c in ("q", "tau")}
    pct = (np.concatenate([tt, tt[1:] + T]) / (2 * T) if mirror else tt / T) * 100.0
    rows = []

    def series(col, dof, sign):
        a = wide[col][dof].to_numpy(float)
        if not mirror:
            return sign * a
        b = wide[col][_mirror_dof(dof)].to_numpy(float)
        if dof in MIRROR_NEGATE:
            b = -b
        return sign * np.concatenate([a, b[1:]])

    for name, (dof, sign) in ANGLES.items():
        v = np.rad2deg(series("q", dof, sign)) + (asis_psis_tilt_deg if name in ASIS_PSIS else 0.0)
        rows.append(pd.DataFrame({"pct": pct, "quantity": name, "value": v, "unit": "deg"}))
    for name, (dof, sign) in MOMENTS.items():
        rows.append(
            pd.DataFrame({"pct": pct, "quantity": name, "value": series("tau", dof, sign) / mass_kg, "unit": "N m/kg"})
        )
    bw = mass_kg * gravity
    for name, (col, sign) in GRF.items():
        # on the profile grid (the contract's; interpolated should the clocks differ by rounding)
        g = grf.pivot(index="time", columns="foot", values=col).sort_index()
        gt = g.index.to_numpy(float)
        a, b = (np.interp(t, gt, g[f].to_numpy(float), left=np.nan, right=np.nan) for f in ("l", "r"))
        v = np.concatenate([a, b[1:]]) if mirror else a
        rows.append(pd.DataFrame({"pct": pct, "quantity": name, "value": sign * v / bw, "unit": "BW"}))
    return pd.concat(rows, ignore_index=True)


def schwartz_bands(schwartz_dir, speed_group="Free", z=1.0):
    """The Schwartz 2008 bands (determinant, pct, mean, sd, lower, upper, unit) of one speed
    group over the three tables this comparison uses (mean +- z SD; z = 1: the table's own)."""
    return pd.concat(
        [
            read_schwartz2008(schwartz_dir, tab, z=z, speed_groups=[speed_group])
            for tab in ("joint_rotations", "joint_moments", "grf")
        ],
        ignore_index=True,
    )


def integral_sq_error(pct, values, ref_pct, ref_mean, n=501):
    """E_i = integral over the cycle (fraction 0..1) of (prediction - reference)^2, both
    linearly interpolated on n points of 0..100 % (unit^2); NaN points are left out."""
    grid = np.linspace(0.0, 100.0, n)
    p, v = np.asarray(pct, float), np.asarray(values, float)
    rp, rm = np.asarray(ref_pct, float), np.asarray(ref_mean, float)
    ok, rok = np.isfinite(v), np.isfinite(rm)
    if ok.sum() < 2 or rok.sum() < 2:
        return float("nan")
    e = np.interp(grid, p[ok], v[ok]) - np.interp(grid, rp[rok], rm[rok])
    return float(np.trapezoid(e**2, grid / 100.0))


def compare_curves(curves, band, keys=KEY_FRAMES, with_share=True):
    """One row per quantity of `curves` (pct, quantity, value, unit) found in `band`
    (determinant, pct, mean, lower, upper): share inside [lower, upper] (NaN if not
    with_share), R^2 at key frames (about the identity, and Pearson's), E_i, the curve's
    and the reference mean's max and min."""
    out = []
    for q, c in curves.groupby("quantity", sort=False):
        r = band[band["determinant"] == q].sort_values("pct")
        if r.empty:
            continue
        c = c.sort_values("pct")
        pct, v = c["pct"].to_numpy(float), c["value"].to_numpy(float)
        rp, rm = r["pct"].to_numpy(float), r["mean"].to_numpy(float)
        if with_share:
            share, n = share_inside(pct, v, rp, r["lower"].to_numpy(float), r["upper"].to_numpy(float))
        else:
            share, n = float("nan"), 0
        r2 = r2_keyframes(pct, v, rp, rm, keys)
        out.append(
            {
                "quantity": q,
                "unit": str(c["unit"].iloc[0]),
                "share_inside_band": share,
                "n_band_points": int(n),
                "r2_keyframes": r2["r2"],
                "r2_pearson_keyframes": r2["r2_pearson"],
                "E_i": integral_sq_error(pct, v, rp, rm),
                "peak_predicted": float(np.nanmax(v)),
                "peak_reference": float(np.nanmax(rm)),
                "min_predicted": float(np.nanmin(v)),
                "min_reference": float(np.nanmin(rm)),
            }
        )
    return pd.DataFrame(
        out,
        columns=[
            "quantity",
            "unit",
            "share_inside_band",
            "n_band_points",
            "r2_keyframes",
            "r2_pearson_keyframes",
            "E_i",
            "peak_predicted",
            "peak_reference",
            "min_predicted",
            "min_reference",
        ],
    )


def compare_to_schwartz(curves, schwartz_dir, speed_group="Free", keys=KEY_FRAMES, z=1.0):
    """One row per quantity: share inside the mean +- z SD band (z = 1: the table's own),
    R^2 at key frames, E_i (integral over the cycle, fraction 0..1, of the squared error
    against the table's mean; unit^2), the prediction's and the table's peaks."""
    out = compare_curves(curves, schwartz_bands(schwartz_dir, speed_group, z), keys)
    out["speed_group"] = speed_group
    return out
