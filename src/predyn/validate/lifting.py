"""Predicted box lift against the Millard, Sreenivasa & Mombaur (2017) stoop lifts (book
ch. 8.6, FORMULATION secs. 10 and 13; issue 11 sec. 3).

Data: `<data_dir>/mocap_lifting/millard2017_stoop/` (MANIFEST sec. 4): two stoop lifts of a
15 kg box (stoop1, stoop2), markers in C3D (lab x forward, y left, z up), the box pose in
`<c3d stem>_15kgBox_2D.csv` (time [s, the original trial's clock], box x [m], box z [m],
pitch [rad]; the pose of the box body of the authors' model vuaHuman2d_15kgBox, whose frame
origin is the box's centre of mass) and the plates in `<c3d stem>_F1Cop1F2Cop2.csv`.

Axes: predyn X forward, Y up, Z right; lab (x, y, z) -> predyn (x, z, -y).

% lift height. A lift is normalised by the box's height, not by time: p % of lift height is
the first instant the box centre reaches h_lo + p/100 (h_hi - h_lo), where h_lo is the
lowest height and h_hi the highest height after it (the rise, as
predyn.mocap.events.lift_window finds it). The 0 % and 100 % levels are taken `rest_tol_m`
(2 mm by default) inside the rise, so that noise of a box at rest (SD 0.03 mm in these CSVs)
does not pick the instant: 0 % is lift-off, 100 % the arrival at the end height. First
crossings make the instant non-decreasing in p even for a box that stalls or dips.
The prediction uses box.parquet `y`, the trials the box CSV's z.

Determinants (deg): the book's six, hip, knee, ankle, trunk, shoulder, elbow flexion, from
predyn.validate.determinants (task "lifting": the model's anatomical signs, hip flexion
against the ASIS-PSIS plane as the mocap stage writes it, trunk flexion = the sum of the
four spine flexions). The sided ones are the mean of right and left (`side: mean`; or
`r`, `l`). The measured ones are results/mocap/<trial>/determinants.parquet, the same
function on the trial's IK.

Measures per determinant, on a grid of `n_points` over 0..100 % lift height:
- reference = the mean of the trials' curves; band = the min-max envelope of the trials
  (with two trials a 95 % band cannot be estimated; the envelope is what they span);
- E = integral over the lift-height fraction 0..1 of (predicted - reference)^2 [deg^2]
  (a constant offset of c deg gives E = c^2), E_sum = sum of the six; rms = sqrt(E) [deg];
  E_<trial> the same against each trial;
- R^2 at key frames (0, 20, ..., 100 %) about the identity and Pearson's
  (predyn.validate.bands.r2_keyframes);
- inside_band_share = the fraction of grid points with min <= predicted <= max.

Ground reaction (body weights): the total vertical force on the feet, sum of `fy` over the
feet, / (body mass * g) (the prediction's summary body_mass_kg, the trial's subject mass;
the box's weight is carried through the feet, so a static end reads (m + m_box)/m). The
Millard plates do not separate the feet (both stand on plate 2; plate 1 carries the box
before lift-off and is left out), so only the total is compared: its peak over 0..100 % and
the RMS difference from each trial and the trials' mean.
"""

from __future__ import annotations

import re
import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

from predyn.errors import InputError
from predyn.model.gravity import G  # the wholebody model's gravity (m/s^2)
from predyn.validate.bands import KEY_FRAMES, r2_keyframes, share_inside
from predyn.validate.walking import integral_sq_error

__all__ = [
    "DETERMINANTS",
    "DEFAULTS",
    "TABLE_UNITS",
    "G",
    "MILLARD_DIR",
    "box_csv_path",
    "read_box_csv",
    "lift_rise",
    "lift_height_times",
    "lift_curves",
    "six_determinants",
    "measured_series",
    "predicted_series",
    "compare_determinants",
    "total_vertical_bw",
    "compare_grf",
    "prediction_status",
    "run",
    "validation_figures",
    "millard_lift_geometry",
    "rule_inputs",
    "table_units",
    "main",
]

MILLARD_DIR = Path("mocap_lifting") / "millard2017_stoop"
DETERMINANTS = (
    "hip_flexion",
    "knee_flexion",
    "ankle_dorsiflexion",
    "trunk_flexion",
    "shoulder_flexion",
    "elbow_flexion",
)
SIDED = ("hip_flexion", "knee_flexion", "ankle_dorsiflexion", "shoulder_flexion", "elbow_flexion")
DEFAULTS = {
    "side": "mean",
    "n_points": 101,
    "key_frames_pct": list(KEY_FRAMES),
    "rest_tol_m": 0.002,
    "gravity": G,
}
X_LABEL = "% lift height"
TABLE_UNITS = {
    "determinant": "",
    "unit": "",
    "E": "deg^2",
    "E_unit": "",
    "rms": "deg",
    "r2_keyframes": "",
    "r2_pearson_keyframes": "",
    "inside_band_share": "fraction of the grid points",
    "n_band_points": "",
    "n_trials": "",
    "band": "",
    "reference": "",
    "peak_predicted": "deg",
    "peak_reference": "deg",
    "min_predicted": "deg",
    "min_reference": "deg",
    "status": "",
    "pct": "% lift height",
    "predicted_deg": "deg",
    "trial_mean_deg": "deg",
    "trial_min_deg": "deg",
    "trial_max_deg": "deg",
    "predicted_bw": "BW",
    "trial_mean_bw": "BW",
    "quantity": "",
    "value": "row unit",
    "E_sum": "deg^2",
    "prediction_stage": "",
    "prediction_success": "",
    "body_mass_kg": "kg",
    "box_mass_kg": "kg",
    "trials": "",
}


def table_units(table):
    """Units of the columns of `table` (TABLE_UNITS; E_<trial>, E_sum_<trial> deg^2;
    measured_bw_<trial>, grf_*_bw BW; <trial>_deg deg)."""
    out = {}
    for c in table.columns:
        if c in TABLE_UNITS:
            out[c] = TABLE_UNITS[c]
        elif c.startswith("E_"):
            out[c] = "deg^2"
        elif c.endswith("_bw") or c.startswith("measured_bw_"):
            out[c] = "BW"
        elif c.endswith("_deg"):
            out[c] = "deg"
        else:
            out[c] = ""
    return out


# -- the box and % lift height -------------------------------------------------------------
def box_csv_path(c3d_path):
    """The box-pose CSV beside a Millard C3D excerpt: `<stem>_15kgBox_2D.csv` (or the one
    `<stem>_*Box_2D.csv`)."""
    p = Path(c3d_path)
    cand = p.with_name(f"{p.stem}_15kgBox_2D.csv")
    if cand.is_file():
        return cand
    found = sorted(p.parent.glob(f"{p.stem}_*Box_2D.csv"))
    if len(found) != 1:
        raise InputError(p.parent, f"{p.stem}_*Box_2D.csv", "one box-pose CSV beside the C3D", len(found))
    return found[0]


def read_box_csv(path, time_offset=None):
    """The headerless box CSV (time [s], box x [m], box z [m], pitch [rad]) as a DataFrame
    (time, x, y, pitch) in predyn axes (x forward = lab x, y up = lab z). time_offset [s] is
    added to the times; None re-zeroes them on the first sample (the C3D excerpt's frame 0)."""
    path = Path(path)
    if not path.is_file():
        raise InputError(path, "<file>", "a box-pose CSV (time, x, z, pitch)", "absent")
    try:
        a = np.loadtxt(path, delimiter=",", ndmin=2)
    except ValueError as exc:
        raise InputError(path, "<csv>", "a headerless numeric CSV (time, x, z, pitch)", str(exc)) from exc
    if a.shape[1] != 4 or len(a) < 3:
        raise InputError(path, "<columns>", "4 columns (time, x, z, pitch) and >= 3 rows", a.shape)
    if not np.isfinite(a).all():
        raise InputError(path, "<values>", "finite numbers", "NaN or inf")
    if np.any(np.diff(a[:, 0]) <= 0):
        raise InputError(path, "column 1 (time)", "increasing times", "non-increasing")
    off = -a[0, 0] if time_offset is None else float(time_offset)
    return pd.DataFrame({"time": a[:, 0] + off, "x": a[:, 1], "y": a[:, 2], "pitch": a[:, 3]})


def lift_rise(height, where="<box>"):
    """(i_lo, i_hi): index of the lowest height and of the highest height after it (m)."""
    h = np.asarray(height, float)
    if np.isfinite(h).sum() < 3:
        raise InputError(where, "height", "a box height trace with >= 3 valid samples", int(np.isfinite(h).sum()))
    i_lo = int(np.nanargmin(h))
    i_hi = i_lo + int(np.nanargmax(h[i_lo:]))
    if not h[i_hi] > h[i_lo]:
        raise InputError(where, "height", "a rising box height (a lift)", f"rise {h[i_hi] - h[i_lo]:.3g} m")
    return i_lo, i_hi


def lift_height_times(time, height, pct, rest_tol_m=0.002, where="<box>"):
    """Times [s] at which the box first reaches pct % of its rise (see the module docstring):
    level(p) = h_lo + p/100 (h_hi - h_lo), clipped to [h_lo + tol, h_hi - tol]; the first
    sample at or above the level after the lowest point, linearly interpolated with the
    sample before it."""
    t = np.asarray(time, float)
    h = np.asarray(height, float)
    i_lo, i_hi = lift_rise(h, where)
    lo, hi = h[i_lo], h[i_hi]
    tol = min(float(rest_tol_m), 0.25 * (hi - lo))
    levels = np.clip(lo + np.asarray(pct, float) / 100.0 * (hi - lo), lo + tol, hi - tol)
    seg_t, seg_h = t[i_lo : i_hi + 1], h[i_lo : i_hi + 1]
    # running maximum: the first crossing of a level = where the running max first reaches it
    run_max = np.fmax.accumulate(np.where(np.isfinite(seg_h), seg_h, -np.inf))
    out = np.empty(len(levels))
    for k, lev in enumerate(levels):
        j = int(np.searchsorted(run_max, lev, side="left"))
        j = min(max(j, 1), len(seg_t) - 1)
        h0, h1 = seg_h[j - 1], seg_h[j]  # the crossing sample pair: h0 <= run_max[j-1] < lev <= h1
        frac = 1.0 if not h1 > h0 else (lev - h0) / (h1 - h0)
        out[k] = seg_t[j - 1] + np.clip(frac, 0.0, 1.0) * (seg_t[j] - seg_t[j - 1])
    return out


def lift_curves(time, series, box_time, box_height, n=101, rest_tol_m=0.002, where="<box>"):
    """(pct (n,), {name: (n,)}): each series (sampled at `time`) at the instants of 0..100 %
    lift height of the box trace (box_time, box_height [m]); linear interpolation, NaN
    outside the samples or next to a NaN sample."""
    pct = np.linspace(0.0, 100.0, int(n))
    tq = lift_height_times(box_time, box_height, pct, rest_tol_m, where)
    t = np.asarray(time, float)
    out = {}
    for name, y in series.items():
        y = np.asarray(y, float)
        ok = np.isfinite(y)
        v = np.interp(tq, t[ok], y[ok], left=np.nan, right=np.nan) if ok.sum() >= 2 else np.full(len(tq), np.nan)
        if (~ok).any():
            i = np.clip(np.searchsorted(t, tq), 1, len(t) - 1)
            v[~ok[i] | ~ok[i - 1]] = np.nan
        out[name] = v
    return pct, out


# -- determinants ----------------------------------------------------------------------------
def six_determinants(dets, side="mean", where="<determinants>"):
    """{determinant: (N,) deg} of the book's six from a DETERMINANTS_LIFTING dict (sided
    names with _r/_l): side 'mean' (of right and left), 'r' or 'l'."""
    if side not in ("mean", "r", "l"):
        raise InputError(where, "side", "'mean', 'r' or 'l'", side)
    out = {}
    for d in DETERMINANTS:
        if d not in SIDED:
            if d not in dets:
                raise InputError(where, "determinant", f"'{d}'", sorted(dets)[:5])
            out[d] = np.asarray(dets[d], float)
            continue
        need = [f"{d}_r", f"{d}_l"] if side == "mean" else [f"{d}_{side}"]
        miss = [k for k in need if k not in dets]
        if miss:
            raise InputError(where, "determinant", f"{', '.join(need)}", f"missing {miss}")
        out[d] = np.mean([np.asarray(dets[k], float) for k in need], axis=0)
    return out


def measured_series(table, where="<determinants.parquet>"):
    """(time (N,), {determinant: (N,)}) of a mocap determinants table (time, determinant,
    value[, valid]); invalid frames are NaN."""
    need = {"time", "determinant", "value"}
    if not need <= set(table.columns):
        raise InputError(where, "columns", sorted(need), sorted(table.columns))
    tab = table
    if "valid" in tab.columns:
        tab = tab.assign(value=np.where(tab["valid"].astype(bool), tab["value"].astype(float), np.nan))
    wide = tab.pivot(index="time", columns="determinant", values="value").sort_index()
    return wide.index.to_numpy(float), {c: wide[c].to_numpy(float) for c in wide.columns}


def predicted_series(profiles, model, where="<profiles.parquet>"):
    """(time (N,), {determinant: (N,) deg}) of a predicted profiles table (time, dof, q) by
    predyn.validate.determinants (task lifting, ASIS-PSIS pelvis reference, as measured)."""
    from predyn.validate.determinants import joints_determinants

    need = {"time", "dof", "q"}
    if not need <= set(profiles.columns):
        raise InputError(where, "columns", sorted(need), sorted(profiles.columns))
    return joints_determinants(profiles, model, task="lifting")


def compare_determinants(pct, pred, trials, keys=KEY_FRAMES, status="ok"):
    """(determinants table, keyframes table) of predicted curves {det: (n,)} against the
    trials' curves {trial: {det: (n,)}} on the same pct grid; see the module docstring."""
    names = sorted(trials)
    rows, krows = [], []
    keys = np.asarray(keys, float)
    for d in DETERMINANTS:
        p = np.asarray(pred.get(d, np.full(len(pct), np.nan)), float)
        m = np.vstack([np.asarray(trials[k][d], float) for k in names])
        with warnings.catch_warnings():  # all-NaN grid points (no trial there) stay NaN
            warnings.simplefilter("ignore", RuntimeWarning)
            mean, lo, hi = np.nanmean(m, 0), np.nanmin(m, 0), np.nanmax(m, 0)
        r2 = r2_keyframes(pct, p, pct, mean, keys)
        share, n_band = share_inside(pct, p, pct, lo, hi)
        E = integral_sq_error(pct, p, pct, mean, n=len(pct))
        row = {
            "determinant": d,
            "unit": "deg",
            "E": E,
            "E_unit": "deg^2 (integral over the lift-height fraction 0..1)",
            "rms": float(np.sqrt(E)) if np.isfinite(E) else float("nan"),
            "r2_keyframes": r2["r2"],
            "r2_pearson_keyframes": r2["r2_pearson"],
            "inside_band_share": share,
            "n_band_points": n_band,
            "n_trials": len(names),
            "band": f"min-max of {len(names)} trials",
            "reference": "mean of " + ", ".join(names),
        }
        for k in names:
            row[f"E_{k}"] = integral_sq_error(pct, p, pct, trials[k][d], n=len(pct))
        row.update(
            peak_predicted=_nan_stat(np.nanmax, p),
            peak_reference=_nan_stat(np.nanmax, mean),
            min_predicted=_nan_stat(np.nanmin, p),
            min_reference=_nan_stat(np.nanmin, mean),
            status=status,
        )
        rows.append(row)
        at = lambda y: np.interp(keys, pct, y, left=np.nan, right=np.nan)  # noqa: E731
        kr = pd.DataFrame(
            {
                "determinant": d,
                "pct": keys,
                "predicted_deg": at(p),
                "trial_mean_deg": at(mean),
                "trial_min_deg": at(lo),
                "trial_max_deg": at(hi),
            }
        )
        for k in names:
            kr[f"{k}_deg"] = at(np.asarray(trials[k][d], float))
        kr["status"] = status
        krows.append(kr)
    return pd.DataFrame(rows), pd.concat(krows, ignore_index=True)


def _nan_stat(f, v):
    v = np.asarray(v, float)
    return float(f(v)) if np.isfinite(v).any() else float("nan")


# -- ground reaction ------------------------------------------------------------------------
def total_vertical_bw(grf, mass_kg, gravity=G, where="<grf.parquet>"):
    """(time (N,), (N,) BW): the vertical force (fy, Y up) summed over the table's feet
    (r, l, and 'both' of a shared plate), / (mass_kg gravity)."""
    if not (mass_kg is not None and float(mass_kg) > 0):
        raise InputError(where, "body_mass_kg", "a positive body mass", mass_kg)
    need = {"time", "foot", "fy"}
    if not need <= set(grf.columns):
        raise InputError(where, "columns", sorted(need), sorted(grf.columns))
    fy = grf.pivot_table(index="time", columns="foot", values="fy", aggfunc="sum").sort_index()
    return fy.index.to_numpy(float), fy.fillna(0.0).sum(axis=1).to_numpy(float) / (float(mass_kg) * gravity)


def compare_grf(pct, pred_bw, trials_bw, status="ok"):
    """(long grf table: pct, predicted_bw, measured_bw_<trial>..., trial_mean_bw; rows of
    summary quantities {quantity: value}) of the total vertical force over % lift height."""
    names = sorted(trials_bw)
    p = np.asarray(pred_bw, float)
    tab = pd.DataFrame({"pct": np.asarray(pct, float), "predicted_bw": p})
    for k in names:
        tab[f"measured_bw_{k}"] = np.asarray(trials_bw[k], float)
    m = tab[[f"measured_bw_{k}" for k in names]].to_numpy(float)
    tab["trial_mean_bw"] = np.nanmean(m, axis=1) if names and np.isfinite(m).any() else np.nan
    tab["status"] = status
    out = {"grf_peak_predicted_bw": _nan_stat(np.nanmax, p)}
    for k in names + ["trial_mean"]:
        col = tab[f"measured_bw_{k}" if k != "trial_mean" else "trial_mean_bw"].to_numpy(float)
        ok = np.isfinite(p) & np.isfinite(col)
        out[f"grf_peak_{k}_bw"] = _nan_stat(np.nanmax, col)
        out[f"grf_rms_diff_{k}_bw"] = float(np.sqrt(np.mean((p[ok] - col[ok]) ** 2))) if ok.any() else float("nan")
    return tab, out


# -- the prediction's status ---------------------------------------------------------------------
def prediction_status(summary):
    """(status text, the stage row used): 'ok' when the optimal stage succeeded, else
    'prediction not converged: stage <stage> (<solver status>); last iterate compared'."""
    if summary is None or len(summary) == 0:
        return "no prediction: empty summary", None
    s = summary
    row = (
        s[s["stage"] == "optimal"].iloc[-1] if "stage" in s.columns and (s["stage"] == "optimal").any() else s.iloc[-1]
    )
    ok = bool(row.get("success", True))
    if ok:
        return "ok", row
    return (
        f"prediction not converged: stage {row.get('stage', '?')} ({row.get('status', '?')}); last iterate compared",
        row,
    )


# -- the stage -----------------------------------------------------------------------------------
def settings(cfg=None, validate_cfg=None):
    """DEFAULTS < validate.key_frames_pct of the config < `cfg` (the rule's params)."""
    out = dict(DEFAULTS)
    v = validate_cfg or {}
    if "key_frames_pct" in v:
        out["key_frames_pct"] = list(v["key_frames_pct"])
    out.update({k: val for k, val in (cfg or {}).items() if val is not None})
    return out


def run(prediction, trials, model, cfg=None, title="", log=None):
    """The comparison of one predicted lift with the trials.

    prediction: {profiles, grf, box, summary} (the case's tables; profiles/grf/box may be
    None or empty when the prediction wrote none); trials: {name: {determinants (the mocap
    determinants table), box (read_box_csv, on the mocap clock), grf (the mocap grf table or
    None), mass_kg}}; model: the predicted model (predyn.model). Returns {determinants,
    keyframes, grf, summary, curves, figures}; the tables carry `status`."""
    log = sys.stderr if log is None else log
    cfg = settings(cfg)
    n, tol, g, side = int(cfg["n_points"]), float(cfg["rest_tol_m"]), float(cfg["gravity"]), cfg["side"]
    keys = tuple(cfg["key_frames_pct"])
    status, row = prediction_status(prediction.get("summary"))
    pct = np.linspace(0.0, 100.0, n)
    tcurves, tgrf = {}, {}
    for k, tr in sorted(trials.items()):
        b = tr["box"]
        t, dets = measured_series(tr["determinants"], where=f"results/mocap/{k}/determinants.parquet")
        _, tcurves[k] = lift_curves(t, six_determinants(dets, side), b["time"], b["y"], n, tol, where=f"{k} box")
        if tr.get("grf") is not None:
            tg, fy = total_vertical_bw(tr["grf"], tr["mass_kg"], g, where=f"results/mocap/{k}/grf.parquet")
            tgrf[k] = lift_curves(tg, {"fy": fy}, b["time"], b["y"], n, tol, where=f"{k} box")[1]["fy"]
    pcurves, pbw = {}, np.full(n, np.nan)
    prof, box = prediction.get("profiles"), prediction.get("box")
    mass = float(row["body_mass_kg"]) if row is not None and "body_mass_kg" in row else float("nan")
    if prof is None or len(prof) == 0 or box is None or len(box) == 0:
        status = status if status != "ok" else "no prediction: empty profiles or box table"
    else:
        try:
            bt, bh = box["time"].to_numpy(float), box["y"].to_numpy(float)
            t, dets = predicted_series(prof, model)
            _, pcurves = lift_curves(t, six_determinants(dets, side), bt, bh, n, tol, where="box.parquet")
            if prediction.get("grf") is not None and len(prediction["grf"]) and np.isfinite(mass):
                tg, fy = total_vertical_bw(prediction["grf"], mass, g)
                pbw = lift_curves(tg, {"fy": fy}, bt, bh, n, tol, where="box.parquet")[1]["fy"]
        except InputError as exc:
            if status == "ok":
                raise
            status = f"{status}; not comparable: {exc}"
            pcurves = {}
    det_tab, key_tab = compare_determinants(pct, pcurves, tcurves, keys, status)
    grf_tab, grf_sum = compare_grf(pct, pbw, tgrf, status)
    summary = {
        "E_sum": float(det_tab["E"].sum(min_count=len(DETERMINANTS))),
        "E_unit": "deg^2 (sum of the six E, each an integral over the lift-height fraction 0..1)",
        "mean_r2_keyframes": float(det_tab["r2_keyframes"].mean()),
        "mean_inside_band_share": float(det_tab["inside_band_share"].mean()),
        **{f"E_sum_{k}": float(det_tab[f"E_{k}"].sum(min_count=len(DETERMINANTS))) for k in sorted(trials)},
        **grf_sum,
        "prediction_stage": "" if row is None else str(row.get("stage", "")),
        "prediction_success": False if row is None else bool(row.get("success", True)),
        "body_mass_kg": mass,
        "box_mass_kg": float(row["box_mass_kg"]) if row is not None and "box_mass_kg" in row else float("nan"),
        "trials": ", ".join(sorted(trials)),
        "band": f"min-max of {len(trials)} trials",
        "side": str(side),
        "status": status,
    }
    for r in det_tab.itertuples(index=False):
        print(
            f"[validate_lifting] {title}: {r.determinant}: E {r.E:.4g} deg^2, R2 {r.r2_keyframes:.3f}, "
            f"inside {r.inside_band_share:.2f}",
            file=log,
        )
    print(f"[validate_lifting] {title}: E_sum {summary['E_sum']:.4g} deg^2; status: {status}", file=log)
    curves = {"pct": pct, "predicted": pcurves, "trials": tcurves, "grf_predicted": pbw, "grf_trials": tgrf}
    figs = validation_figures(curves, title=title, status=status)
    return {
        "determinants": det_tab,
        "keyframes": key_tab,
        "grf": grf_tab,
        "summary": pd.DataFrame([summary]),
        "curves": curves,
        "figures": figs,
    }


# -- figures -------------------------------------------------------------------------------------
def validation_figures(curves, title="", status="ok"):
    """{determinants, grf: Figure}: predicted (solid) against each trial (thin), their mean
    (dashed) and min-max envelope (shaded) over % lift height; legends below the axes."""
    from matplotlib.figure import Figure

    pct, names = curves["pct"], sorted(curves["trials"])
    figs = {}
    fig = Figure(figsize=(11.5, 6.8), layout="constrained")
    axes = fig.subplots(2, 3).ravel()
    for ax, d in zip(axes, DETERMINANTS):
        if names:
            m = np.vstack([curves["trials"][k][d] for k in names])
            ax.fill_between(pct, np.nanmin(m, 0), np.nanmax(m, 0), color="0.85", label=f"trials min-max ({len(names)})")
            ax.plot(pct, np.nanmean(m, 0), "k--", lw=1, label="trial mean")
            for i, k in enumerate(names):
                ax.plot(pct, curves["trials"][k][d], color=f"C{i + 1}", lw=0.8, label=f"measured {k}")
        if d in curves["predicted"]:
            ax.plot(pct, curves["predicted"][d], color="C0", lw=1.8, label="predicted")
        ax.set_title(d.replace("_", " "), fontsize=9)
        ax.set_xlabel(X_LABEL, fontsize=8)
        ax.set_ylabel("angle (deg)", fontsize=8)
        ax.set_xlim(0, 100)
    _legend_below(fig, axes)
    fig.suptitle(_title(title, "determinants", status))
    figs["determinants"] = fig
    fig = Figure(figsize=(8.5, 5.2), layout="constrained")
    ax = fig.subplots()
    for i, k in enumerate(sorted(curves["grf_trials"])):
        ax.plot(pct, curves["grf_trials"][k], color=f"C{i + 1}", lw=1, label=f"measured {k} (plate 2, both feet)")
    if np.isfinite(curves["grf_predicted"]).any():
        ax.plot(pct, curves["grf_predicted"], color="C0", lw=1.8, label="predicted (both feet)")
    ax.set_xlabel(X_LABEL)
    ax.set_ylabel("total vertical ground reaction (body weights)")
    ax.set_xlim(0, 100)
    _legend_below(fig, [ax], ncol=2)
    fig.suptitle(_title(title, "vertical ground reaction", status))
    figs["grf"] = fig
    return figs


def _title(title, what, status):
    import textwrap

    s = f"{title}: {what}" if title else what
    return s if status == "ok" else s + "\n" + textwrap.fill(f"({status})", 80)


def _legend_below(fig, axes, ncol=3):
    handles, names = {}, []
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in handles:
                handles[lab] = h
                names.append(lab)
    if names:
        fig.legend(
            [handles[k] for k in names], names, loc="outside lower center", ncol=min(len(names), ncol), fontsize=8
        )


# -- the Millard lift geometry ---------------------------------------------------------------------
def _horizontal(p):
    return np.asarray(p, float)[..., [0, 2]]


def _trial_geometry(c3d_path, rest_tol_m=0.002, lift_markers=("RFIN", "LFIN"), fracs=(0.05, 0.95), cutoff_hz=8.0):
    """One row of millard_lift_geometry for one C3D excerpt."""
    from predyn.mocap.events import lift_window
    from predyn.mocap.filtering import filter_trial
    from predyn.mocap.readers import read_c3d, read_force_csv

    c3d_path = Path(c3d_path)
    trial = read_c3d(c3d_path, axes=["x", "z", "-y"])
    bpath = box_csv_path(c3d_path)
    box = read_box_csv(bpath)
    if len(box) != len(trial.time):
        raise InputError(bpath, "<rows>", f"one box pose per C3D frame ({len(trial.time)})", len(box))
    raw0 = np.loadtxt(bpath, delimiter=",", ndmin=2)[0, 0]
    m = re.search(r"_f(\d+)f(\d+)$", c3d_path.stem)
    if m and abs(int(m.group(1)) / trial.rate_hz - raw0) > 0.5 / trial.rate_hz:
        raise InputError(bpath, "column 1 (time)", f"first time = frame {m.group(1)} / {trial.rate_hz:g} Hz", raw0)
    mk = {k: trial.markers[k] for k in ("RANK", "LANK", "RHEE", "LHEE", "RTOE", "LTOE", *lift_markers)}
    for k, v in mk.items():
        if not np.isfinite(v).all():
            raise InputError(c3d_path, f"marker '{k}'", "present in every frame", "gaps")
    # the floor: the vertical coordinate of the feet's plate's COP (plate 2 carries both feet)
    fpath = c3d_path.with_name(f"{c3d_path.stem}_F1Cop1F2Cop2.csv")
    plates = read_force_csv(fpath, axes=["x", "z", "-y"])
    feet_plate = max(plates, key=lambda p: float(np.nanmedian(p.force[:, 1])))
    floor_y = float(np.nanmedian(feet_plate.cop[feet_plate.force[:, 1] > 20.0, 1]))
    ank = 0.5 * (mk["RANK"] + mk["LANK"]).mean(axis=0)  # (3,) mean over frames
    t, bx, by = box["time"].to_numpy(), box["x"].to_numpy(), box["y"].to_numpy()
    i_lo, i_hi = lift_rise(by, bpath)
    t_off, t_on = lift_height_times(t, by, [0.0, 100.0], rest_tol_m, bpath)
    i_off = int(np.argmin(np.abs(t - t_off)))  # the lift-off frame
    rest = t < t_off  # frames before lift-off
    rest &= by <= by[i_lo] + rest_tol_m
    fin = 0.5 * (mk[lift_markers[0]] + mk[lift_markers[1]])
    fin_f = filter_trial(trial, cutoff_hz=cutoff_hz)[0]
    h_fin = np.nanmean(np.stack([fin_f.markers[k][:, 1] for k in lift_markers]), axis=0)
    w0, w1 = lift_window(trial.time, h_fin, *fracs)
    bw0, bw1 = lift_window(t, by, *fracs)

    def foot_angle(side):
        v = _horizontal(mk[f"{side}TOE"] - mk[f"{side}HEE"]).mean(axis=0)
        a = np.degrees(np.arctan2(v[1], v[0]))  # + = toe to the right (Z right)
        return a if side == "R" else -a  # toe-out positive on either side

    end = slice(len(t) - 1, len(t))
    row = {
        "trial": c3d_path.stem.split("_")[0],
        "file": c3d_path.name,
        "floor_y_m": floor_y,
        "h1_m": float(by[rest].mean() - floor_y),
        "h2_m": float(by[end].mean() - floor_y),
        "h_peak_m": float(by[i_hi] - floor_y),
        "d1_m": float(bx[rest].mean() - ank[0]),
        "d2_m": float(bx[end].mean() - ank[0]),
        "d_at_peak_m": float(bx[i_hi] - ank[0]),
        "lateral_hands_start_m": float(fin[rest, 2].mean() - ank[2]),
        "lateral_hands_end_m": float(fin[end, 2].mean() - ank[2]),
        # the grip: the finger markers' height at lift-off and at the end, and how far above
        # the box's centre they hold it (the handles' height over the centre)
        "h_hands_liftoff_m": float(fin[i_off, 1] - floor_y),
        "h_hands_end_m": float(fin[end, 1].mean() - floor_y),
        "hands_above_box_m": float(0.5 * ((fin[i_off, 1] - by[i_off]) + (fin[end, 1].mean() - by[end].mean()))),
        "pitch1_deg": float(np.degrees(box["pitch"].to_numpy()[rest].mean())),
        "pitch2_deg": float(np.degrees(box["pitch"].to_numpy()[end].mean())),
        "T_lift_fingers_s": float(w1 - w0),
        "t_lift_fingers_start_s": float(w0),
        "t_lift_fingers_end_s": float(w1),
        "T_box_5_95_s": float(bw1 - bw0),
        "T_box_liftoff_to_end_s": float(t_on - t_off),
        "t_box_liftoff_s": float(t_off),
        "t_box_end_s": float(t_on),
        "T_trial_s": float(t[-1] - t[0]),
        "feet_distance_ankle_markers_m": float(np.linalg.norm(_horizontal(mk["RANK"] - mk["LANK"]).mean(axis=0))),
        "feet_distance_heel_markers_m": float(np.linalg.norm(_horizontal(mk["RHEE"] - mk["LHEE"]).mean(axis=0))),
        "feet_distance_toe_markers_m": float(np.linalg.norm(_horizontal(mk["RTOE"] - mk["LTOE"]).mean(axis=0))),
        "toe_out_r_deg": float(foot_angle("R")),
        "toe_out_l_deg": float(foot_angle("L")),
        "n_rest_frames": int(rest.sum()),
        "max_foot_marker_sd_m": float(
            max(np.std(mk[k], axis=0).max() for k in ("RANK", "LANK", "RHEE", "LHEE", "RTOE", "LTOE"))
        ),
    }
    row["toe_out_mean_deg"] = 0.5 * (row["toe_out_r_deg"] + row["toe_out_l_deg"])
    return row


def millard_lift_geometry(data_dir, rest_tol_m=0.002, cutoff_hz=8.0):
    """The measured lift of each Millard 2017 stoop trial, and their mean (row `mean`).

    Frame: predyn axes (X forward = lab x, Y up = lab z, Z right = -lab y). Feet reference:
    the midpoint of the ankle markers RANK/LANK (lateral malleoli), mean over all frames
    (the feet do not move: max_foot_marker_sd_m). Floor: the vertical coordinate of the
    centre of pressure of the plate the feet stand on (plate 2; median over frames with
    more than 20 N), -0.0100 m in both trials (the box's plate 1: -0.0115 m).

    Box: the box CSV's pose (x, z) = the origin of the box body of vuaHuman2d_15kgBox = its
    centre of mass. Start = mean over the frames before lift-off (the box within rest_tol_m
    of its lowest height, before it first rises rest_tol_m above it); end = the last frame
    of the excerpt (the subject stands holding the box); *_peak = the highest point.
    h = height above the floor, d = forward distance from the ankle midpoint [m]. The 2-D
    box has no lateral coordinate: lateral_hands_* is the midpoint of the finger markers
    RFIN/LFIN relative to the ankle midpoint (+ right) [m]. h_hands_liftoff_m,
    h_hands_end_m: that midpoint's height at lift-off and at the end; hands_above_box_m:
    its mean height above the box's centre at those two instants (where the handles are).

    Durations [s]: T_lift_fingers_s = the mocap stage's lift window (finger markers
    RFIN/LFIN, mean height after the 8 Hz filter, 5 % to 95 % of their rise:
    predyn.mocap.events.lift_window); T_box_5_95_s the same window on the box height;
    T_box_liftoff_to_end_s from lift-off to arrival within rest_tol_m of the highest point;
    T_trial_s the excerpt. Feet: horizontal distances between the ankle, heel and toe
    markers [m]; toe-out = angle of the heel->toe marker line from lab X (+ outward) [deg].
    """
    d = Path(data_dir) / MILLARD_DIR
    files = sorted(d.glob("stoop*_t*_f*f*.c3d"))
    if not files:
        raise InputError(d, "stoop*_t*_f*f*.c3d", "the Millard 2017 stoop C3D excerpts", "none")
    rows = [_trial_geometry(f, rest_tol_m, cutoff_hz=cutoff_hz) for f in files]
    tab = pd.DataFrame(rows)
    mean = {c: (tab[c].mean() if pd.api.types.is_numeric_dtype(tab[c]) else "") for c in tab.columns}
    mean.update(trial="mean", file="")
    mean["n_rest_frames"] = int(tab["n_rest_frames"].sum())
    return pd.concat([tab, pd.DataFrame([mean])], ignore_index=True)


def rule_inputs(case, trials, data_dir, specs):
    """{role: path} of rule validate_lifting: the prediction's tables and per trial its
    mocap determinants, grf and box CSV (beside the trial's C3D under data_dir)."""
    p = f"results/predict/lifting/{case}"
    out = {
        "profiles": f"{p}/profiles.parquet",
        "grf": f"{p}/grf.parquet",
        "box": f"{p}/box.parquet",
        "summary": f"{p}/summary.parquet",
    }
    for k in trials:
        out[f"determinants_{k}"] = f"results/mocap/{k}/determinants.parquet"
        out[f"grf_{k}"] = f"results/mocap/{k}/grf.parquet"
        c3d = Path(data_dir) / specs[k]["markers"]
        out[f"box_{k}"] = str(c3d.with_name(f"{c3d.stem}_15kgBox_2D.csv"))
    return out


def main(argv=None):
    """`python -m predyn.validate.lifting geometry <data_dir>`: print the geometry table."""
    import argparse

    ap = argparse.ArgumentParser(prog="python -m predyn.validate.lifting")
    sub = ap.add_subparsers(dest="cmd", required=True)
    g = sub.add_parser("geometry", help="the measured box start/end, feet and duration of the Millard stoop lifts")
    g.add_argument("data_dir")
    g.add_argument("--rest-tol-m", type=float, default=DEFAULTS["rest_tol_m"])
    a = ap.parse_args(argv)
    tab = millard_lift_geometry(a.data_dir, a.rest_tol_m).drop(columns=["file"])
    with pd.option_context("display.width", 200, "display.max_columns", None, "display.float_format", "{:.4f}".format):
        print(tab.set_index("trial").T.to_string())
    return 0


if __name__ == "__main__":
    sys.exit(main())
