"""The validation stage of predicted walking (issue 8 sec. 6; rule validate_walking): a
predicted step (results/predict/walking/<case>/) as a stride of the left side
(predyn.validate.walking.stride_curves) against

- the Schwartz et al. (2008) bands of one speed group (Free by default; mean +- 1 SD, the
  table's own band): determinants (deg), joint moments (N m/kg), ground reaction (BW);
- a processed measured walk (rule cycles / inverse_dynamics / grf of results/mocap/<trial>/):
  its determinants over its gait cycles, its joint moments (N m/kg) and its ground reaction
  (BW), normalised on the same cycles. The cycles of both feet are pooled as the curves of
  one ipsilateral limb (the prediction is symmetric): a right cycle's hip_flexion_r is
  compared with the predicted hip_flexion_l. The reference is the trial's mean cycle; its
  band (mean +- z SD over the cycles, z = validate.band_z) and so the share inside it only
  when the trial has at least `min_cycles_band` cycles of that quantity (else NaN, and
  n_band_points 0). A cycle's moments and ground reaction are used only if its foot's
  plates carry the stance: the foot's vertical impulse over the cycle is at least
  `min_plate_fraction` of half the body weight's impulse (m g (t1 - t0) / 2, what one foot
  of a steady walk carries); a foot stepping beside the plates would read as a light
  stance, and its leg's moments are not meaningful there (mocap.inverse_dynamics).

Sign maps and metrics: predyn.validate.walking (the measured moments have the model's DOF
names and sign convention, so the same maps apply).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from predyn.model.gravity import G
from predyn.validate.bands import KEY_FRAMES
from predyn.validate.walking import ANGLES, GRF, MOMENTS, QUANTITY_UNITS, compare_curves

__all__ = [
    "DEFAULTS",
    "TABLE_UNITS",
    "settings",
    "measured_curves",
    "measured_band",
    "compare_to_measured",
    "validation_figures",
    "run",
    "empty_table",
    "table_units",
    "rule_inputs",
]

DEFAULTS = {
    "speed_group": "Free",
    "schwartz_z": 1.0,
    "band_z": 1.96,
    "min_cycles_band": 3,
    "min_plate_fraction": 0.9,
    "n_points": 101,
    "key_frames_pct": list(KEY_FRAMES),
}

TABLE_UNITS = {
    "quantity": "",
    "unit": "",
    "share_inside_band": "fraction of the band's points",
    "n_band_points": "",
    "r2_keyframes": "",
    "r2_pearson_keyframes": "",
    "E_i": "(row unit)^2 (integral over the cycle fraction 0..1)",
    "peak_predicted": "row unit (column unit)",
    "peak_reference": "row unit (column unit)",
    "min_predicted": "row unit (column unit)",
    "min_reference": "row unit (column unit)",
    "speed_group": "",
    "reference": "",
    "n_cycles": "",
}


def table_units(table):
    """TABLE_UNITS of the columns `table` has (for predyn.io.write_table)."""
    return {c: TABLE_UNITS.get(c, "") for c in table.columns}


# measured determinant (side-less base or pelvic name) -> predicted quantity
_DET_TO_QUANTITY = {
    "hip_flexion": "hip_flexion_l",
    "knee_flexion": "knee_flexion_l",
    "ankle_dorsiflexion": "ankle_dorsiflexion_l",
    "hip_adduction": "hip_adduction_l",
    "pelvic_tilt": "pelvic_tilt",
    "pelvic_rotation": "pelvic_rotation",
    "pelvic_obliquity": "pelvic_obliquity",
}


def _side_dof(dof_l, foot):
    return dof_l[:-2] + "_" + foot if dof_l.endswith("_l") else dof_l


def _normalize(t, y, t0, t1, n):
    pct = np.linspace(0.0, 100.0, int(n))
    tq = t0 + pct / 100.0 * (t1 - t0)
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    ok = np.isfinite(y)
    v = np.interp(tq, t[ok], y[ok], left=np.nan, right=np.nan) if ok.sum() >= 2 else np.full(len(pct), np.nan)
    # NaN where a bracketing sample is NaN (no interpolation across invalid frames)
    bad = ~ok
    if bad.any():
        i = np.clip(np.searchsorted(t, tq), 1, len(t) - 1)
        v[bad[i] | bad[i - 1]] = np.nan
    return pct, v


def measured_curves(
    cycles, cycle_list, moments=None, grf=None, mass_kg=None, gravity=G, n=101, min_plate_fraction=0.9, log=None
):
    """Long DataFrame (foot, cycle, pct, quantity, value, unit) of a measured trial in the
    predicted quantities' names, signs and units, plus a list of notes (cycles left out).

    cycles: the cycles table of rule cycles (trial, cycle, foot, pct, determinant, value);
    cycle_list: [(foot, t0, t1)] (its metadata `cycles`); moments: moments.parquet of rule
    inverse_dynamics (time, dof, tau_per_kg, valid); grf: grf.parquet of rule grf (time,
    foot, fx, fy); mass_kg: the subject's body mass."""
    rows, notes = [], []
    for det, g in cycles.groupby("determinant", sort=False):
        base = det[:-2] if det[-2:] in ("_r", "_l") else det
        q = _DET_TO_QUANTITY.get(base)
        if q is None:
            continue
        for (foot, cyc), c in g.groupby(["foot", "cycle"], sort=True):
            c = c.sort_values("pct")
            rows.append(
                pd.DataFrame(
                    {
                        "foot": foot,
                        "cycle": int(cyc),
                        "pct": c["pct"].to_numpy(float),
                        "quantity": q,
                        "value": c["value"].to_numpy(float),
                        "unit": QUANTITY_UNITS[q],
                    }
                )
            )
    counter = {}
    bw = None if mass_kg is None else float(mass_kg) * gravity
    for foot, t0, t1 in cycle_list:
        counter[foot] = counter.get(foot, 0) + 1
        k = counter[foot]
        ok_plates = True
        if grf is not None and bw is not None:
            gf = grf[grf["foot"] == foot].sort_values("time")
            sel = (gf["time"] >= t0) & (gf["time"] <= t1)
            ts, fy = gf.loc[sel, "time"].to_numpy(float), gf.loc[sel, "fy"].to_numpy(float)
            frac = float(np.trapezoid(np.nan_to_num(fy), ts) / (0.5 * bw * (t1 - t0))) if len(ts) > 1 else 0.0
            ok_plates = frac >= min_plate_fraction
            if not ok_plates:
                notes.append(
                    f"cycle {foot}{k} ({t0:.3f}-{t1:.3f} s): the plates carry {frac:.2f} of a foot's share of "
                    f"the body weight's impulse (< {min_plate_fraction}): its moments and GRF left out"
                )
            else:
                for q, (col, sign) in GRF.items():
                    pct, v = _normalize(gf["time"], sign * gf[col].to_numpy(float) / bw, t0, t1, n)
                    rows.append(
                        pd.DataFrame({"foot": foot, "cycle": k, "pct": pct, "quantity": q, "value": v, "unit": "BW"})
                    )
        if moments is not None and ok_plates:
            for q, (dof_l, sign) in MOMENTS.items():
                m = moments[moments["dof"] == _side_dof(dof_l, foot)].sort_values("time")
                if m.empty:
                    continue
                y = sign * m["tau_per_kg"].to_numpy(float)
                if "valid" in m.columns:
                    y = np.where(m["valid"].to_numpy(bool), y, np.nan)
                pct, v = _normalize(m["time"], y, t0, t1, n)
                rows.append(
                    pd.DataFrame({"foot": foot, "cycle": k, "pct": pct, "quantity": q, "value": v, "unit": "N m/kg"})
                )
    if log is not None:
        for s in notes:
            print(f"[validate_walking] measured {s}", file=log)
    cols = ["foot", "cycle", "pct", "quantity", "value", "unit"]
    if not rows:
        return pd.DataFrame({c: pd.Series(dtype=float if c in ("pct", "value") else object) for c in cols}), notes
    return pd.concat(rows, ignore_index=True)[cols], notes


def measured_band(curves, z=1.96):
    """Mean cycle and band (determinant, pct, mean, sd, lower, upper, n) per quantity over
    the measured cycles (both feet pooled); sd NaN with fewer than 2 cycles."""
    out = []
    for q, g in curves.groupby("quantity", sort=False):
        s = g.groupby("pct")["value"]
        mean, n = s.mean(), s.count()
        sd = s.std(ddof=1).where(n > 1)
        out.append(
            pd.DataFrame(
                {
                    "determinant": q,
                    "pct": mean.index.to_numpy(float),
                    "mean": mean.to_numpy(float),
                    "sd": sd.to_numpy(float),
                    "lower": (mean - z * sd).to_numpy(float),
                    "upper": (mean + z * sd).to_numpy(float),
                    "n": n.to_numpy(int),
                    "unit": QUANTITY_UNITS.get(q, ""),
                }
            )
        )
    cols = ["determinant", "pct", "mean", "sd", "lower", "upper", "n", "unit"]
    return pd.concat(out, ignore_index=True)[cols] if out else pd.DataFrame(columns=cols)


def compare_to_measured(pred, measured, keys=KEY_FRAMES, z=1.96, min_cycles_band=3, reference="measured"):
    """compare_curves of the predicted stride against the measured mean cycle, one row per
    quantity both have; share inside the trial's band only with >= min_cycles_band cycles."""
    band = measured_band(measured, z)
    ncyc = (
        measured.groupby("quantity")
        .apply(lambda g: g[["foot", "cycle"]].drop_duplicates().shape[0], include_groups=False)
        .to_dict()
        if len(measured)
        else {}
    )
    rows = []
    for q, c in pred.groupby("quantity", sort=False):
        if q not in ncyc:
            continue
        t = compare_curves(c, band, keys, with_share=ncyc[q] >= min_cycles_band)
        if len(t):
            t["n_cycles"] = int(ncyc[q])
            rows.append(t)
    if not rows:
        out = compare_curves(pred.iloc[:0], band, keys)
        out["n_cycles"] = pd.Series(dtype="int64")
    else:
        out = pd.concat(rows, ignore_index=True)
    out["reference"] = reference
    return out, band


# -- figures -----------------------------------------------------------------------------------
_GROUPS = {
    "determinants": [q for q in ANGLES],
    "moments": [q for q in MOMENTS],
    "grf": [q for q in GRF],
}
_YLABEL = {"deg": "angle (deg)", "N m/kg": "moment (N m/kg)", "BW": "force (body weights)"}


def validation_figures(
    pred,
    schwartz_band=None,
    measured=None,
    title="",
    speed_group="Free",
    schwartz_z=1.0,
    labels=("predicted", "measured"),
):
    """{determinants, moments, grf: Figure}: per quantity the predicted stride, the Schwartz
    mean +- z SD band (shaded) and mean (dashed), the measured mean cycle (dotted) and its
    cycles (thin). A legend below the panels, outside the axes."""
    from matplotlib.figure import Figure

    figs = {}
    for group, qs in _GROUPS.items():
        qs = [q for q in qs if (pred["quantity"] == q).any()]
        if not qs:
            continue
        cols = min(4, len(qs))
        nrow = int(np.ceil(len(qs) / cols))
        fig = Figure(figsize=(3.6 * cols + 0.4, 2.7 * nrow + 1.3), layout="constrained")
        axes = fig.subplots(nrow, cols, squeeze=False).ravel()
        for ax in axes[len(qs) :]:
            ax.set_visible(False)
        for ax, q in zip(axes, qs):
            if schwartz_band is not None:
                b = schwartz_band[schwartz_band["determinant"] == q].sort_values("pct")
                if len(b):
                    ax.fill_between(
                        b["pct"],
                        b["lower"],
                        b["upper"],
                        color="0.85",
                        label=f"Schwartz 2008 {speed_group} mean +- {schwartz_z:g} SD",
                    )
                    ax.plot(b["pct"], b["mean"], "k--", lw=1, label="Schwartz 2008 mean")
            if measured is not None and len(measured):
                m = measured[measured["quantity"] == q]
                first = True
                for (foot, cyc), g in m.groupby(["foot", "cycle"], sort=True):
                    ax.plot(
                        g["pct"],
                        g["value"],
                        color="C1",
                        lw=0.6,
                        alpha=0.6,
                        label=f"{labels[1]} cycles" if first else None,
                    )
                    first = False
                if len(m):
                    mm = m.groupby("pct")["value"].mean()
                    ax.plot(mm.index, mm.to_numpy(), color="C1", ls=":", lw=1.8, label=f"{labels[1]} mean cycle")
            p = pred[pred["quantity"] == q].sort_values("pct")
            ax.plot(p["pct"], p["value"], color="C0", lw=1.8, label=labels[0])
            unit = str(p["unit"].iloc[0])
            ax.set_title(q.replace("_", " "), fontsize=9)
            ax.set_xlabel("% stride (left heel strike to left heel strike)", fontsize=8)
            ax.set_ylabel(_YLABEL.get(unit, unit), fontsize=8)
            ax.set_xlim(0, 100)
        handles, names = {}, []
        for ax in axes[: len(qs)]:
            for h, lab in zip(*ax.get_legend_handles_labels()):
                if lab not in handles:
                    handles[lab] = h
                    names.append(lab)
        fig.legend(
            [handles[k] for k in names],
            names,
            loc="outside lower center",
            ncol=min(len(names), 5 if cols >= 4 else 3 if cols == 3 else 2),
            fontsize=8,
        )
        fig.suptitle(f"{title}: {group}" if title else group)
        figs[group] = fig
    return figs


# -- the rule's entry point ----------------------------------------------------------------------
def settings(cfg=None, validate_cfg=None):
    """DEFAULTS < validate.key_frames_pct / band_z of the config < `cfg` (the rule's params)."""
    out = dict(DEFAULTS)
    v = validate_cfg or {}
    if "key_frames_pct" in v:
        out["key_frames_pct"] = list(v["key_frames_pct"])
    if "band_z" in v:
        out["band_z"] = float(v["band_z"])
    out.update({k: val for k, val in (cfg or {}).items() if val is not None})
    return out


def _stage_row(summary):
    s = summary
    if "stage" in s.columns:
        ok = s[s["success"].astype(bool)] if "success" in s.columns else s
        pick = ok if len(ok) else s
        opt = pick[pick["stage"] == "optimal"]
        return (opt if len(opt) else pick).iloc[-1]
    return s.iloc[-1]


def run(profiles, grf, summary, schwartz_dir, asis_psis_tilt_deg=0.0, measured=None, cfg=None, title="", log=None):
    """Both comparisons of one predicted case.

    profiles, grf, summary: the case's tables (rule predict_wholebody); measured: None or
    {trial, cycles, cycle_list, moments, grf, mass_kg} of a processed walk; cfg: settings().
    Returns {curves, schwartz, measured, measured_curves, figures, notes}."""
    import sys

    log = sys.stderr if log is None else log
    cfg = settings(cfg)
    row = _stage_row(summary)
    mass = float(row["body_mass_kg"])
    notes = {
        "body_mass_kg": mass,
        "speed_m_s": float(row.get("speed_m_s", np.nan)),
        "step_length_m": float(row.get("step_length_m", np.nan)),
        "stage": str(row.get("stage", "")),
        "success": bool(row.get("success", True)),
        "asis_psis_tilt_deg": float(asis_psis_tilt_deg),
    }
    if not notes["success"]:
        print(
            f"[validate_walking] {title}: the prediction did not converge (stage {notes['stage']}): "
            "the tables compare its last iterate",
            file=log,
        )
    keys = tuple(cfg["key_frames_pct"])
    from predyn.validate.walking import compare_to_schwartz, schwartz_bands, stride_curves

    curves = stride_curves(
        profiles,
        grf,
        notes["step_length_m"],
        mass,
        asis_psis_tilt_deg=asis_psis_tilt_deg,
        mirror=bool(cfg.get("mirror", True)),
    )
    sch = compare_to_schwartz(curves, schwartz_dir, cfg["speed_group"], keys, z=cfg["schwartz_z"])
    band = schwartz_bands(schwartz_dir, cfg["speed_group"], cfg["schwartz_z"])
    sch["reference"] = f"Schwartz 2008 {cfg['speed_group']}"
    meas_tab, meas_curves = None, None
    if measured is not None:
        meas_curves, mnotes = measured_curves(
            measured["cycles"],
            measured["cycle_list"],
            measured.get("moments"),
            measured.get("grf"),
            measured.get("mass_kg"),
            n=cfg["n_points"],
            min_plate_fraction=cfg["min_plate_fraction"],
            log=log,
        )
        meas_tab, _ = compare_to_measured(
            curves,
            meas_curves,
            keys,
            z=cfg["band_z"],
            min_cycles_band=cfg["min_cycles_band"],
            reference=str(measured.get("trial", "measured")),
        )
        notes["measured_notes"] = mnotes
        few = meas_tab.loc[meas_tab["n_cycles"] < cfg["min_cycles_band"], "quantity"].tolist()
        if few:
            notes["share_skipped"] = (
                f"fewer than {cfg['min_cycles_band']} measured cycles: no band, share not computed "
                f"({', '.join(few)})"
            )
            print(f"[validate_walking] {title}: {notes['share_skipped']}", file=log)
    figs = validation_figures(
        curves,
        band,
        meas_curves,
        title=title,
        speed_group=cfg["speed_group"],
        schwartz_z=cfg["schwartz_z"],
        labels=("predicted", str(measured.get("trial", "measured")) if measured else "measured"),
    )
    for name, t in (("Schwartz", sch), ("measured", meas_tab)):
        if t is None:
            continue
        for r in t.itertuples(index=False):
            print(
                f"[validate_walking] {title} vs {name}: {r.quantity}: share {r.share_inside_band:.2f}, "
                f"R2 {r.r2_keyframes:.3f}, E_i {r.E_i:.4g} ({r.unit})^2, peak {r.peak_predicted:.3g} vs {r.peak_reference:.3g}",
                file=log,
            )
    return {
        "curves": curves,
        "schwartz": sch,
        "measured": meas_tab,
        "measured_curves": meas_curves,
        "figures": figs,
        "notes": notes,
    }


def empty_table(reference=""):
    """The comparison table with no rows (a measured trial that is not available)."""
    from predyn.validate.walking import compare_curves

    out = compare_curves(
        pd.DataFrame(columns=["pct", "quantity", "value", "unit"]),
        pd.DataFrame(columns=["determinant", "pct", "mean", "lower", "upper"]),
    )
    out["n_cycles"] = pd.Series(dtype="int64")
    out["reference"] = pd.Series(dtype=object)
    return out


def rule_inputs(case, task_file, data_dir, trial=None):
    """{role: path} of rule validate_walking for one case: the prediction's tables, its task
    file, the Schwartz 2008 directory and (trial not None) the measured trial's cycles,
    moments and ground reaction."""
    from pathlib import Path

    d = f"results/predict/walking/{case}"
    out = {
        "profiles": f"{d}/profiles.parquet",
        "grf": f"{d}/grf.parquet",
        "summary": f"{d}/summary.parquet",
        "task": str(task_file),
        "schwartz": str(Path(data_dir) / "normative" / "schwartz2008"),
    }
    if trial is not None:
        m = f"results/mocap/{trial}"
        out.update(cycles=f"{m}/cycles.parquet", moments=f"{m}/moments.parquet", measured_grf=f"{m}/grf.parquet")
    return out
