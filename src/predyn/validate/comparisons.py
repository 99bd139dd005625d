"""The validation stage's comparisons (workflow/rules/validate.smk, config `validate:`): which
comparisons the study declares and can run, their inputs, and each comparison's metric
table and figures -- a trial's IK against a reference IK (over time), a normative band
(Schwartz 2008, % cycle) or another trial; and the synthetic trial's recovery of its
known joint angles."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from predyn.errors import InputError
from predyn.mocap.trials import trial_inputs
from predyn.validate.determinants import DETERMINANT_UNITS, q_matrix

__all__ = [
    "comparisons",
    "available_comparisons",
    "comparison_inputs",
    "qik_sagittal",
    "foot_off_pct",
    "run_comparison",
    "filter_metrics",
    "synthetic_recovery",
    "RECOVERY_GROUP",
]


def comparisons(validate_cfg):
    return {c["name"]: c for c in (validate_cfg or {}).get("comparisons") or []}


def _sources(c):
    return [c.get("subject") or {}, c.get("reference") or {}]


def available_comparisons(validate_cfg, trials_available, all_trials, data_dir, log=None):
    """Names of comparisons whose trials are processed (and whose data exist)."""
    log = sys.stderr if log is None else log
    out = []
    for name, c in comparisons(validate_cfg).items():
        need = []
        for s in _sources(c):
            for k in ("trial", "reference_ik"):
                if k in s:
                    need.append(s[k])
        unknown = [t for t in need if t not in all_trials]
        if unknown:
            raise InputError(
                "config/config.yaml", f"validate.comparisons[{name}]", "trials of mocap.trials", unknown[0]
            )
        if "prediction" in (c.get("subject") or {}) or "prediction" in (c.get("reference") or {}):
            print(f"[predyn] comparison {name}: predictions are compared by the studies stage; skipped here", file=log)
            continue
        absent = [t for t in need if t not in trials_available]
        if any("normative" in s for s in _sources(c)) and not Path(data_dir).is_dir():
            absent.append("normative data")
        if absent:
            print(f"[predyn] comparison {name} skipped: {', '.join(absent)} not available", file=log)
            continue
        out.append(name)
    return out


def comparison_inputs(c, all_trials, data_dir, project_dir="."):
    """{role: path} of a comparison: the trials' determinants/cycles/joints and references."""
    out = {}
    for side, s in (("subject", c.get("subject") or {}), ("reference", c.get("reference") or {})):
        if "trial" in s:
            t = s["trial"]
            out[f"{side}_determinants"] = f"results/mocap/{t}/determinants.parquet"
            out[f"{side}_cycles"] = f"results/mocap/{t}/cycles.parquet"
            out[f"{side}_events"] = f"results/mocap/{t}/events.parquet"
        if "reference_ik" in s:
            spec = all_trials[s["reference_ik"]]
            files = trial_inputs(spec, data_dir, project_dir)
            out[f"{side}_reference_ik"] = files["reference_ik"]
            if "reference_ik_columns" in files:
                out[f"{side}_reference_ik_columns"] = files["reference_ik_columns"]
            out[f"{side}_joints"] = f"results/mocap/{s['reference_ik']}/joints.parquet"
        if "normative" in s:
            out[f"{side}_normative"] = str(Path(data_dir) / "normative" / s["normative"])
    return out


def _reference_series(c, side_inputs, spec_ref):
    """{determinant: (t, values)} of a reference IK file mapped by reference_columns (deg)."""
    from predyn.mocap.readers import read_ik_mot, read_qik_csv

    ref = spec_ref["reference_ik"]
    if ref["format"] == "opensim_mot":
        df, units = read_ik_mot(side_inputs["reference_ik"])
    else:
        df, units = read_qik_csv(side_inputs["reference_ik"], side_inputs["reference_ik_columns"])
        df, units = qik_sagittal(df, units)
    t = df["time"].to_numpy(float) + float(ref.get("time_offset_s", 0.0))
    out = {}
    for det, m in (c.get("reference_columns") or {}).items():
        col = m["column"]
        if col not in df.columns:
            raise InputError(
                side_inputs["reference_ik"],
                f"column '{col}'",
                f"a column of the reference IK (validate.comparisons[{c['name']}].reference_columns.{det})",
                "absent",
            )
        v = df[col].to_numpy(float) * float(m.get("sign", 1))
        unit = units.get(col, m.get("unit", "rad"))
        if unit == "rad":
            v = np.degrees(v)
        out[det] = (t, v)
    return out


def qik_sagittal(df, units):
    """Derived columns of a Millard 2017 qIK table: `<Segment>_sagittal_rad`, the rotation
    about the model's lateral axis (y, to the left) of each segment's rotation relative to its
    parent, from its three Euler angles (intrinsic x-y-z: R = Rx Ry Rz, the convention under
    which the feet stay flat through the lift) as atan2(R[0,2], R[2,2]); and
    `Trunk_sagittal_rad` for MiddleTrunk then UpperTrunk (thorax relative to pelvis). A single
    Euler angle is not the flexion angle here: near the deepest stoop the thigh's x and z
    angles pass +-180 deg."""
    from scipy.spatial.transform import Rotation

    df = df.copy()
    units = dict(units)
    rots = {}
    for c in list(df.columns):
        if c.endswith("_rotx_rad"):
            seg = c[: -len("_rotx_rad")]
            cols = [f"{seg}_rot{a}_rad" for a in "xyz"]
            if all(k in df.columns for k in cols):
                rots[seg] = Rotation.from_euler("XYZ", df[cols].to_numpy(float))
    for seg, r in list(rots.items()) + (
        [("Trunk", rots["MiddleTrunk"] * rots["UpperTrunk"])] if "MiddleTrunk" in rots and "UpperTrunk" in rots else []
    ):
        m = r.as_matrix()
        df[f"{seg}_sagittal_rad"] = np.arctan2(m[:, 0, 2], m[:, 2, 2])
        units[f"{seg}_sagittal_rad"] = "rad"
    return df, units


def _trial_series(path, determinants_wanted=None):
    from predyn.io import read_table

    df, _, _ = read_table(path)
    out = {}
    for det, g in df.groupby("determinant", sort=False):
        if determinants_wanted is None or det in determinants_wanted:
            g = g.sort_values("time")
            out[det] = (g["time"].to_numpy(float), g["value"].to_numpy(float))
    return out


def foot_off_pct(events, cycles):
    """Mean ipsilateral foot-off (% of cycle) over the gait cycles [(foot, t0, t1)]."""
    vals = []
    for foot, t0, t1 in cycles:
        to = [e for e in events if e[1] == foot and e[2] == "toe_off" and t0 < e[0] < t1]
        if to:
            vals.append(100.0 * (to[0][0] - t0) / (t1 - t0))
    return float(np.mean(vals)) if vals else float("nan")


def run_comparison(c, inputs, validate_cfg, trials):
    """(metric table DataFrame (determinant, metric, value, unit), {figure name: Figure},
    notes dict) of one configured comparison."""
    import pandas as pd

    from predyn.io import read_table
    from predyn.validate import compare_series, compare_to_band, mean_cycle, read_schwartz2008
    from predyn.validate.bands import r2_keyframes
    from predyn.validate.figures import plot_band_comparison, plot_r2_keyframes, plot_series_comparison

    subj = c["subject"]
    ref = c["reference"]
    dets = c.get("determinants")
    keys = tuple(validate_cfg.get("key_frames_pct", (0, 20, 40, 60, 80, 100)))
    figs, notes = {}, {}
    domain = c.get("domain", "cycle")
    if "trial" not in subj:
        raise InputError("config/config.yaml", f"validate.comparisons[{c['name']}].subject", "a mocap trial", subj)
    if "reference_ik" in ref and domain == "time":
        pred = _trial_series(inputs["subject_determinants"], dets)
        refs = _reference_series(
            c,
            {
                "reference_ik": inputs["reference_reference_ik"],
                "reference_ik_columns": inputs.get("reference_reference_ik_columns"),
            },
            trials[ref["reference_ik"]],
        )
        common = [d for d in (dets or pred) if d in pred and d in refs]
        if not common:
            raise InputError(
                "config/config.yaml",
                f"validate.comparisons[{c['name']}].determinants",
                "determinants of both the trial and the reference columns",
                dets,
            )
        t_ref = refs[common[0]][0]
        # the window every determinant covers in both the trial and the reference
        t0 = max(max(pred[d][0][0] for d in common), max(refs[d][0][0] for d in common))
        t1 = min(min(pred[d][0][-1] for d in common), min(refs[d][0][-1] for d in common))
        sel = (t_ref >= t0 - 1e-9) & (t_ref <= t1 + 1e-9)
        tt = t_ref[sel]
        p = {d: np.interp(tt, *pred[d]) for d in common}
        r = {d: np.interp(tt, *refs[d]) for d in common}
        table = compare_series(tt, p, r, {d: DETERMINANT_UNITS.get(d, "deg") for d in common})
        notes["time_window_s"] = [float(t0), float(t1)]
        figs["series"] = plot_series_comparison(tt, p, r, title=c["name"], labels=("predyn IK", "reference IK"))
        return table, figs, notes
    if "normative" in ref:
        cyc, _, _ = read_table(inputs["subject_cycles"])
        curves = mean_cycle(cyc, dets)
        ncfg = (validate_cfg.get("normative") or {}).get(ref["normative"], {})
        band = read_schwartz2008(
            inputs["reference_normative"],
            ncfg.get("table", "joint_rotations"),
            z=float(validate_cfg.get("band_z", 1.96)),
        )
        group = ref.get("speed_group", "auto")
        if group == "auto":
            from predyn.validate import read_schwartz2008_events, select_speed_group

            ev, _, evmeta = read_table(inputs["subject_events"])
            import json

            cycles = [tuple(x) for x in json.loads(evmeta.get("cycles", "[]"))]
            fo = foot_off_pct(list(ev[["time", "foot", "event"]].itertuples(index=False, name=None)), cycles)
            if np.isfinite(fo):
                group, dist = select_speed_group(read_schwartz2008_events(inputs["reference_normative"]), fo)
                notes.update(foot_off_pct=fo, speed_group=group, speed_group_distance_sd=dist)
            else:
                group = "Free"
                notes.update(foot_off_pct=None, speed_group=group, speed_group_note="no foot-off events: Free")
        table = compare_to_band(curves, band, speed_group=group, keys=keys)
        missing = [d for d in curves if not (band["determinant"] == d).any()]
        if missing:
            notes["not_in_band_table"] = missing
        figs["band"] = plot_band_comparison(
            curves,
            band,
            speed_group=group,
            title=f"{c['name']} (Schwartz 2008 {group}, mean +- {validate_cfg.get('band_z', 1.96)} SD)",
            labels=(subj["trial"], "Schwartz 2008"),
        )
        b = band[band["speed_group"] == group]
        pairs = {}
        for d, (pct, val) in curves.items():
            bd = b[b["determinant"] == d].sort_values("pct")
            if len(bd):
                rk = r2_keyframes(pct, val, bd["pct"].to_numpy(float), bd["mean"].to_numpy(float), keys)
                pairs[d] = (rk["pred"], rk["ref"])
        figs["r2_keyframes"] = plot_r2_keyframes(pairs, title=f"{c['name']}: key frames", keys=keys)
        return table, figs, notes
    if "trial" in ref:
        a = mean_cycle(read_table(inputs["subject_cycles"])[0], dets)
        b = mean_cycle(read_table(inputs["reference_cycles"])[0], dets)
        common = [d for d in a if d in b]
        pct = np.linspace(0, 100, 101)
        p = {d: np.interp(pct, *a[d]) for d in common}
        r = {d: np.interp(pct, *b[d]) for d in common}
        table = compare_series(pct, p, r, {d: DETERMINANT_UNITS.get(d, "deg") for d in common})
        figs["series"] = plot_series_comparison(
            pct, p, r, title=c["name"], xlabel="% cycle", labels=(subj["trial"], ref["trial"])
        )
        return table, figs, notes
    raise InputError(
        "config/config.yaml",
        f"validate.comparisons[{c['name']}].reference",
        "reference_ik (domain time), normative or trial",
        ref,
    )


def filter_metrics(table, metrics):
    """Keep the configured metrics (and the pooled 'all' rows); None keeps everything."""
    if not metrics:
        return table
    keep = set(metrics) | {"n", "band_points"}
    return table[table["metric"].isin(keep) | (table["determinant"] == "all")].reset_index(drop=True)


def synthetic_recovery(joints, truth, model, dofs=None):
    """Table (determinant = DOF or 'determinants'/'all_free', metric, value, unit) of the
    recovered joint angles vs the truth: RMS, max |error|, mean error (deg; m for the
    translations) on the truth's time grid."""
    import pandas as pd

    t, q = q_matrix(joints, model.dof_names)
    tr = truth[truth["trial"] == "walk"]
    tt, qt = q_matrix(tr, model.dof_names)
    rows = []
    errs = {}
    for i, d in enumerate(model.dof_names):
        qi = np.interp(tt, t, q[:, i], left=np.nan, right=np.nan)
        e = qi - qt[:, i]
        rev = model.joints[i].revolute
        if rev:
            e = np.degrees(e)
        if np.nanmax(np.abs(qt[:, i] - qt[0, i])) < 1e-12 and np.nanmax(np.abs(e)) < 1e-9:
            continue  # neither moves nor is estimated (held)
        errs[d] = e
        u = "deg" if rev else "m"
        rows += [
            {"determinant": d, "metric": "rms", "value": float(np.sqrt(np.nanmean(e**2))), "unit": u},
            {"determinant": d, "metric": "max_abs", "value": float(np.nanmax(np.abs(e))), "unit": u},
            {"determinant": d, "metric": "mean", "value": float(np.nanmean(e)), "unit": u},
        ]
    if dofs is None:
        dofs = model.dof_groups.get(RECOVERY_GROUP, [])
    for label, names in (
        ("determinant_dofs", dofs or []),
        ("all_rotational", [d for d in errs if model.joints[model.joint_index(d)].revolute]),
    ):
        names = [d for d in names if d in errs]
        if names:
            allv = np.concatenate([errs[d] for d in names])
            rows.append(
                {"determinant": label, "metric": "rms", "value": float(np.sqrt(np.nanmean(allv**2))), "unit": "deg"}
            )
            rows.append(
                {
                    "determinant": label,
                    "metric": "worst_dof_rms",
                    "value": float(max(np.sqrt(np.nanmean(errs[d] ** 2)) for d in names)),
                    "unit": "deg",
                }
            )
    return pd.DataFrame(rows, columns=["determinant", "metric", "value", "unit"])


# the DOFs whose recovery the synthetic trial reports by default: the model's group
RECOVERY_GROUP = "determinants"
