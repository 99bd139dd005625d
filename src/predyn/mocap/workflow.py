"""Helpers of the mocap rules (workflow/rules/mocap.smk) and their scripts: which trials the
study config declares, which of them have their data, the inputs of each rule, and the
per-trial processing (scaling, IK, cycles). The rule files only call these. Determinants
and comparisons live in predyn.validate (determinants, comparisons); IK settings in
predyn.mocap.ik; a trial's input files in predyn.mocap.trials.

Config (config/config.yaml), besides `mocap: defaults/trials` (schema
workflow/schemas/mocap.schema.yaml) and `validate:` (validate.schema.yaml):

    mocap:
      ik:          IK settings: defaults, then per marker set, then per trial (mocap_ik.schema.yaml)
      scaling:     static-trial scaling: defaults and per marker set segment pairs (mocap_scaling.schema.yaml)
      synthetic:   the synthetic trial (predyn.mocap.synthetic.DEFAULTS; mocap_synthetic.schema.yaml)

Trials whose data files are absent (data_dir missing or incomplete) are skipped with a
message on stderr; the synthetic trial's files are produced by the rule synthetic_trial.
"""

from __future__ import annotations

import copy
import sys
from pathlib import Path

import numpy as np

from predyn.errors import InputError
from predyn.mocap.ik import trial_ik_settings
from predyn.mocap.trials import trial_inputs
from predyn.validate.determinants import DETERMINANT_UNITS, determinants, q_matrix

__all__ = [
    "split_mocap_config",
    "check_mocap_extras",
    "mocap_trials",
    "trial_specs",
    "available_trials",
    "trial_inputs",
    "synthetic_outputs",
]

EXTRA_KEYS = ("ik", "scaling", "synthetic")
SETTING_KEYS = ("filter", "events", "grf")  # mocap.defaults -> each trial


# -- config ----------------------------------------------------------------------------------
def split_mocap_config(mocap):
    """(part A's section without this module's keys, {ik, scaling, synthetic})."""
    mocap = dict(mocap or {})
    extras = {k: mocap.pop(k) for k in EXTRA_KEYS if k in mocap}
    return mocap, extras


SCHEMA_DIR = Path(__file__).resolve().parents[3] / "workflow" / "schemas"


def check_mocap_extras(mocap, file="config/config.yaml", schema_dir=None):
    """Validate mocap.ik / scaling / synthetic against workflow/schemas/mocap_<key>.schema.yaml
    (schema_dir: the workflow's schemas directory; InputError naming the field)."""
    import jsonschema
    import yaml

    schema_dir = Path(schema_dir) if schema_dir is not None else SCHEMA_DIR
    for key in EXTRA_KEYS:
        if key not in (mocap or {}):
            continue
        schema = yaml.safe_load((schema_dir / f"mocap_{key}.schema.yaml").read_text(encoding="utf-8"))
        v = jsonschema.Draft202012Validator(schema)
        errs = sorted(v.iter_errors(mocap[key]), key=lambda e: list(e.absolute_path))
        if errs:
            e = errs[0]
            path = ".".join(str(p) for p in ["mocap", key, *e.absolute_path])
            raise InputError(file, path, e.message, e.instance if not isinstance(e.instance, dict) else None)


# -- trials ------------------------------------------------------------------------------------
def trial_mocap_config(mocap, trial):
    """The part of the mocap config one trial's rules read: everything but the trial list,
    with per-trial IK settings of this trial only (so editing another trial's settings does
    not change this trial's rule params, and reruns nothing of it)."""
    out = {k: copy.deepcopy(v) for k, v in (mocap or {}).items() if k != "trials"}
    ik = dict(out.get("ik") or {})
    if "trials" in ik:
        ik["trials"] = {trial: ik["trials"][trial]} if trial in (ik["trials"] or {}) else {}
    if ik:
        out["ik"] = ik
    return out


def synthetic_settings(mocap):
    from predyn.mocap.synthetic import synthetic_config

    s = dict((mocap or {}).get("synthetic") or {})
    enabled = s.pop("enabled", True)
    name = s.pop("trial", "synthetic_walk")
    out_dir = s.pop("dir", "results/mocap/synthetic")
    fmt = s.pop("format", "c3d")
    extra = {k: s.pop(k) for k in ("recovery_dofs", "recovery_tolerance_deg") if k in s}
    return {
        "enabled": bool(enabled),
        "trial": name,
        "dir": out_dir,
        "format": fmt,
        "config": synthetic_config(s),
        **extra,
    }


def synthetic_outputs(mocap):
    """{role: path} of the rule synthetic_trial."""
    s = synthetic_settings(mocap)
    d = s["dir"]
    return {
        "walk_trc": f"{d}/walk.trc",
        "walk_c3d": f"{d}/walk.c3d",
        "static_trc": f"{d}/static.trc",
        "static_c3d": f"{d}/static.c3d",
        "markerset": f"{d}/markerset.yaml",
        "truth": f"{d}/truth.parquet",
        "model": f"{d}/truth_model.yaml",
    }


def synthetic_trial_spec(mocap):
    """The synthetic walk as a trial entry of the same form as the configured ones."""
    s = synthetic_settings(mocap)
    out = synthetic_outputs(mocap)
    c = s["config"]
    fmt = s["format"]
    subj = c["subject"]
    return {
        "name": s["trial"],
        "description": "predyn's synthetic gait trial (predyn.mocap.synthetic): known motion, noise, gap, Z-up lab",
        "task": "walking",
        "relative_to": "project",
        "markers": out[f"walk_{fmt}"],
        "marker_set": out["markerset"],
        "axes": list(c["axes"]),
        "subject": {
            "mass_kg": subj["mass_kg"],
            "height_m": subj["stature_m"],
            "sex": subj.get("sex", "male"),
            "source": "mocap.synthetic.subject (nominal; the segment factors are recovered by scaling)",
        },
        "static": {"markers": out[f"static_{fmt}"], "axes": list(c["axes"])},
        "synthetic": True,
    }


def mocap_trials(mocap):
    """All trials of the study: the configured ones, then the synthetic walk (if enabled)."""
    trials = [dict(t) for t in (mocap or {}).get("trials") or []]
    if synthetic_settings(mocap)["enabled"]:
        trials.append(synthetic_trial_spec(mocap))
    # mocap.defaults under each trial's own settings (the trial's keys win), so a rule's
    # params carry the settings it uses
    defaults = (mocap or {}).get("defaults") or {}
    for t in trials:
        for key in SETTING_KEYS:
            if isinstance(defaults.get(key), dict):
                t[key] = {**copy.deepcopy(defaults[key]), **(t.get(key) or {})}
    names = [t["name"] for t in trials]
    for k, n in enumerate(names):
        if names.index(n) != k:
            raise InputError("config/config.yaml", f"mocap.trials[{k}].name", "unique trial names", n)
    return trials


def trial_id_settings(mocap, trial_name):
    """Inverse-dynamics settings of a trial: predyn's defaults < mocap.defaults.inverse_dynamics <
    the trial's `inverse_dynamics` (a param of rule inverse_dynamics only)."""
    from predyn.mocap.inverse_dynamics import id_settings

    spec = trial_specs(mocap)[trial_name]
    d = ((mocap or {}).get("defaults") or {}).get("inverse_dynamics") or {}
    return id_settings({**d, **(spec.get("inverse_dynamics") or {})})


def trial_specs(mocap):
    return {t["name"]: t for t in mocap_trials(mocap)}


def available_trials(mocap, data_dir, project_dir=".", log=None):
    """Names of the trials whose input files exist (or are made by the workflow: the
    synthetic trial); a message on `log` (stderr) for each skipped trial."""
    log = sys.stderr if log is None else log
    out = []
    for spec in mocap_trials(mocap):
        if spec.get("synthetic"):
            out.append(spec["name"])
            continue
        files = trial_inputs(spec, data_dir, project_dir)
        missing = [f"{k}: {v}" for k, v in files.items() if not Path(v).is_file()]
        if missing:
            print(
                f"[predyn] mocap trial {spec['name']} skipped: input files absent ({'; '.join(missing[:3])}"
                f"{' ...' if len(missing) > 3 else ''}); set data_dir in the config to process it",
                file=log,
            )
            continue
        out.append(spec["name"])
    return out


# -- per-trial processing (called by the rule scripts) ------------------------------------------
JOINT_UNITS = {
    "time": "s",
    "dof": "",
    "q": "rad (m for the prismatic DOFs pelvis_tx|ty|tz)",
    "dof_type": "",
    "valid": "",
}
RESIDUAL_UNITS = {"frame": "", "time": "s", "marker": "", "residual_m": "m"}


def load(spec, data_dir, project_dir="."):
    """part A's LoadedTrial of a trial spec (markers, marker set, static, plates, subject),
    cut to the trial's time_range."""
    from dataclasses import replace

    from predyn.mocap.trials import load_trial

    lt = load_trial(spec, data_dir, project_dir)
    tr = spec.get("time_range")
    if tr:
        t0, t1 = float(tr[0]), float(tr[1])
        # the plates used for contacts/GRF/events (lt.plates, possibly from a separate force
        # file) are cut to the same interval as the markers
        plates = lt.trial.with_plates(lt.plates).window(t0, t1).plates
        lt = replace(lt, trial=lt.trial.window(t0, t1), plates=plates)
    return lt


def _filtered(lt, settings):
    from predyn.mocap.filtering import filter_trial

    if not settings.get("filter", True):
        return lt.trial, None
    f = lt.settings["filter"]
    return filter_trial(lt.trial, cutoff_hz=f["cutoff_hz"], max_gap_s=f["max_gap_s"])


def _subsample(trial, max_rate_hz):
    """Frame indices at no more than max_rate_hz (every k-th frame) and k."""
    n = trial.n_frames
    if not max_rate_hz or trial.rate_hz <= max_rate_hz * (1 + 1e-9):
        return np.arange(n), 1
    k = int(np.ceil(trial.rate_hz / float(max_rate_hz) - 1e-9))
    return np.arange(0, n, k), k


def run_ik(spec, mocap, data_dir, project_dir=".", log=None):
    """Scale the subject, IK of every (kept) frame. Returns a dict with the IKResult, the
    SubjectModel, the settings used and the trial."""
    from predyn.mocap.ik import IKSolver, ik_unknowns, marker_model
    from predyn.mocap.scaling import build_subject

    log = sys.stderr if log is None else log
    lt = load(spec, data_dir, project_dir)
    settings = trial_ik_settings(mocap, spec["name"], lt.markerset.name)
    print(
        f"[ik {spec['name']}] {lt.trial.n_frames} frames at {lt.trial.rate_hz:g} Hz, {len(lt.trial.markers)} markers "
        f"({lt.trial.path}); marker set {lt.markerset.name}; static: "
        f"{lt.static.path if lt.static is not None else 'none (calibration on the trial)'}",
        file=log,
        flush=True,
    )
    trial, frep = _filtered(lt, settings)
    subject = build_subject(lt, (mocap or {}).get("scaling"), settings, log=log)
    model = subject.model
    # markers with IK weight 0 (e.g. OpenSim apply=false) neither move the model nor count in
    # the residual statistics
    names = [k for k in subject.markers if k in trial.markers and subject.markers[k][2] > 0]
    mm = marker_model(model, {k: subject.markers[k] for k in names})
    groups, lo, hi = ik_unknowns(model, settings)
    solver = IKSolver(
        mm,
        groups,
        lower=lo,
        upper=hi,
        method=settings["method"],
        smoothness=settings["smoothness"],
        tol=settings["tol"],
        max_iter=settings["max_iter"],
    )
    frames, k = _subsample(trial, settings.get("max_rate_hz"))
    targets = trial.marker_array(names)[frames]
    print(
        f"[ik {spec['name']}] {len(names)} markers, {solver.n_variables} unknowns ({model.ndof} DOFs), method "
        f"{settings['method']}, frames {len(frames)}" + (f" (every {k}th)" if k > 1 else ""),
        file=log,
        flush=True,
    )
    q_ref = subject.static_q if subject.static_q is not None else model.neutral
    res = solver.solve_trial(
        trial.time[frames],
        targets,
        q_ref,
        frames=frames,
        progress_every=settings.get("progress_every", 50),
        log=log,
        label=spec["name"],
    )
    valid, gaps = frame_validity(trial, names, frames, res.q)
    if gaps or not valid.all():
        print(
            f"[ik {spec['name']}] {int((~valid).sum())} of {len(valid)} frames invalid (joints.parquet valid = false): "
            + (
                "unfilled marker gaps "
                + ", ".join(f"{m} {a:.3f}-{b:.3f} s" for m, a, b in gaps)
                if gaps
                else "IK failed"
            ),
            file=log,
            flush=True,
        )
    s = res.summary()
    print(
        f"[ik {spec['name']}] done in {s['wall_s']:.1f} s: mean RMS {1000 * s['mean_rms_m']:.1f} mm, p95 "
        f"{1000 * s['p95_m']:.1f} mm, worst marker {s['worst_marker']} ({1000 * s['worst_marker_rms_m']:.1f} mm RMS)",
        file=log,
        flush=True,
    )
    return {
        "result": res,
        "subject": subject,
        "settings": settings,
        "trial": lt,
        "filter": frep,
        "every": k,
        "valid": valid,
        "gaps": gaps,
        "marker_model": mm,
        "targets": targets,
    }


def frame_validity(trial, names, frames, q):
    """(valid (len(frames),) bool, gaps [(marker, t_start, t_end)]) of the IK frames: a frame is
    invalid when its IK gave no joint angles (NaN) or when it lies inside an unfilled gap
    (filtering.unfilled_gaps) of a marker the IK uses; t_end = time of the last missing frame."""
    from predyn.mocap.filtering import unfilled_gaps

    frames = np.asarray(frames, int)
    bad = np.zeros(trial.n_frames, bool)
    gaps = []
    for m, a, b in unfilled_gaps(trial, names):
        bad[a:b] = True
        gaps.append((m, float(trial.time[a]), float(trial.time[b - 1])))
    valid = ~bad[frames] & np.isfinite(np.asarray(q, float)).all(axis=1)
    return valid, gaps


def joints_table(res, model, valid=None):
    """Long joints table (time, dof, q, dof_type, valid); valid (N,) per frame (default: q finite)."""
    df = res.joints_frame()
    types = {j.name: j.type for j in model.joints}
    df["dof_type"] = df["dof"].map(types)
    if valid is None:
        valid = np.isfinite(res.q).all(axis=1)
    df["valid"] = np.repeat(np.asarray(valid, bool), res.q.shape[1])
    return df


def joint_validity(joints):
    """(time (N,), valid (N,)) per frame of a joints table (q finite, and its `valid` column)."""
    ok = np.isfinite(joints["q"].to_numpy(float))
    if "valid" in joints.columns:
        ok &= joints["valid"].to_numpy(bool)
    g = joints.assign(_ok=ok).groupby("time", sort=True)["_ok"].all()
    return g.index.to_numpy(float), g.to_numpy(bool)


def marker_summary_table(res):
    """DataFrame (marker, rms_m, mean_m, p95_m, max_m, visible_frames) + the trial row '*'."""
    import pandas as pd

    rows = [
        {
            "marker": k,
            "rms_m": v["rms"],
            "mean_m": v["mean"],
            "p95_m": v["p95"],
            "max_m": v["max"],
            "visible_frames": v["visible"],
        }
        for k, v in res.marker_summary().items()
    ]
    s = res.summary()
    r = res.residual[np.isfinite(res.residual)]
    rows.append(
        {
            "marker": "*",
            "rms_m": float(np.sqrt(np.mean(r**2))) if len(r) else float("nan"),
            "mean_m": float(np.mean(r)) if len(r) else float("nan"),
            "p95_m": s["p95_m"],
            "max_m": s["max_m"],
            "visible_frames": int(len(res.time)),
        }
    )
    return pd.DataFrame(rows)


def subject_yaml(subject, markers_present):
    """The scaled model and marker calibration as one YAML-ready dict."""
    model = subject.model
    return {
        "model": subject.model_dict,
        "segment_scales": {k: float(v) for k, v in subject.scales.items()},
        "markers": {
            k: {"frame": model.joints[int(v[0])].name, "offset": [float(x) for x in v[1]], "weight": float(v[2])}
            for k, v in subject.markers.items()
            if k in markers_present
        },
        "report": _plain(subject.report),
    }


def _plain(obj):
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _plain(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        return float(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    return obj


def residual_figure(res, title=""):
    from matplotlib.figure import Figure

    per = res.marker_summary()
    names = sorted(per, key=lambda k: -per[k]["rms"])
    fig = Figure(figsize=(max(6.0, 0.22 * len(names) + 2), 6.4), layout="constrained")
    ax1, ax2 = fig.subplots(2, 1)
    x = np.arange(len(names))
    ax1.bar(x, [1000 * per[k]["rms"] for k in names], label="RMS")
    ax1.plot(x, [1000 * per[k]["p95"] for k in names], "k_", ms=8, label="95th percentile")
    ax1.set_xticks(x, names, rotation=90, fontsize=7)
    ax1.set_ylabel("residual (mm)")
    ax1.axhline(20, color="r", lw=0.8, ls="--")
    ax1.legend(fontsize=7)
    ax2.plot(res.time, 1000 * res.frame_rms(), lw=1)
    ax2.set_xlabel("time (s)")
    ax2.set_ylabel("frame RMS (mm)")
    s = res.summary()
    fig.suptitle(f"{title}: mean RMS {1000 * s['mean_rms_m']:.1f} mm, p95 {1000 * s['p95_m']:.1f} mm", fontsize=10)
    return fig


def cycles_long(trial_name, t, dets, cycles, task):
    """Long cycles table (trial, cycle, foot, pct, determinant, value, t_start, t_end).

    Walking: sided determinants on the cycles of their own foot; pelvic ones on every
    cycle, for a left cycle with pelvic_rotation, pelvic_obliquity and
    pelvic_lateral_displacement sign-flipped (ipsilateral side forward / up / to the right
    positive, as normative tables present each side). Lifting: every determinant on the
    lift window."""
    import pandas as pd

    from predyn.mocap.events import normalize

    rows = []
    counter = {}
    for foot, t0, t1 in cycles:
        counter[foot] = counter.get(foot, 0) + 1
        for name, y in dets.items():
            if task == "walking":
                side = name[-2:] if name[-2:] in ("_r", "_l") else None
                if side is not None and side[1] != foot:
                    continue
                if side is None and foot == "l" and name in ("pelvic_rotation", "pelvic_obliquity", "pelvic_lateral_displacement"):
                    y = -y
            pct, val = normalize(t, y, t0, t1)
            rows.append(
                pd.DataFrame(
                    {
                        "trial": trial_name,
                        "cycle": counter[foot],
                        "foot": foot,
                        "pct": pct,
                        "determinant": name,
                        "value": val,
                        "t_start": t0,
                        "t_end": t1,
                    }
                )
            )
    if not rows:
        return pd.DataFrame(
            {
                c: pd.Series(dtype=d)
                for c, d in (
                    ("trial", object),
                    ("cycle", "int64"),
                    ("foot", object),
                    ("pct", float),
                    ("determinant", object),
                    ("value", float),
                    ("t_start", float),
                    ("t_end", float),
                )
            }
        )
    return pd.concat(rows, ignore_index=True)


def run_cycles(spec, joints, model, data_dir, project_dir=".", log=None, mocap=None, joints_meta=None):
    """Determinants over the whole trial, events and the cycles table. Returns dict.
    `mocap` (the mocap config) gives the trial's IK settings, whose `filter` decides whether
    the markers are filtered as for IK. Invalid frames of the joints table (its `valid`
    column: unfilled marker gaps, failed IK) carry no event, and a cycle across them is
    dropped (`dropped_cycles`: foot, t_start, t_end, reason; `joints_meta` = the joints
    table's metadata, whose `unfilled_gaps` name the markers)."""
    from predyn.mocap.trials import trial_cycles, trial_events

    log = sys.stderr if log is None else log
    task = spec["task"]
    t, q = q_matrix(joints, model.dof_names)
    dets = determinants(model, q, task)
    lt = load(spec, data_dir, project_dir)
    trial, _ = _filtered(lt, trial_ik_settings(mocap, spec["name"], lt.markerset.name))
    from predyn.mocap.events import drop_invalid_cycles

    tv, valid = joint_validity(joints) if joints is not None else (t, np.ones(len(t), bool))
    events = [] if task == "lifting" else trial_events(lt, trial)
    raw = (joints_meta or {}).get("unfilled_gaps", [])
    if isinstance(raw, str):
        import json

        raw = json.loads(raw)
    gaps = [tuple(g) for g in raw]
    if not valid.all():
        # no event inside invalid frames (a marker gap hides the true one)
        events = [e for e in events if _valid_at(tv, valid, e.time)]
    cycles, dropped = drop_invalid_cycles(trial_cycles(lt, events, trial), tv, valid, gaps)
    for foot, a, b in cycles:
        print(f"[cycles {spec['name']}] {foot}: {a:.3f}-{b:.3f} s", file=log)
    if dropped:
        print(
            f"[cycles {spec['name']}] dropped {len(dropped)} cycle(s) across invalid frames: "
            + "; ".join(f"{d['foot']} {d['t_start']:.3f}-{d['t_end']:.3f} s ({d['reason']})" for d in dropped),
            file=log,
        )
    if not cycles:
        print(f"[cycles {spec['name']}] no complete cycle found", file=log)
    table = cycles_long(spec["name"], t, dets, cycles, task)
    return {
        "time": t,
        "determinants": dets,
        "valid": np.interp(t, tv, valid.astype(float)) > 0.5,
        "events": events,
        "cycles": cycles,
        "dropped_cycles": dropped,
        "table": table,
        "trial": lt,
    }


def _valid_at(tv, valid, time):
    """Whether the frames around `time` (the two bracketing IK frames) are valid."""
    i = int(np.searchsorted(tv, time))
    return bool(valid[max(0, i - 1) : min(len(tv), i + 1)].all())


def cycles_x_label(task):
    """The x axis of a trial's normalised curves: a walking trial's gait cycle ("% cycle"),
    a lifting trial's lift window ("% lift")."""
    return "% lift" if task == "lifting" else "% cycle"


def cycles_figure(table, title="", task="walking"):
    """One panel per determinant: every cycle's curve (% of cycle; % of the lift for a
    lifting trial), each y axis in the determinant's unit, the legend outside the axes."""
    from matplotlib.figure import Figure

    from predyn.io.figures import legend_outside

    dets = list(dict.fromkeys(table["determinant"])) if len(table) else []
    n = max(1, len(dets))
    cols = min(3, n)
    rows = int(np.ceil(n / cols))
    fig = Figure(figsize=(3.8 * cols + 1.4, 2.5 * rows + 0.6), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    for ax in axes[len(dets) :]:
        ax.set_visible(False)
    for ax, det in zip(axes, dets):
        sub = table[table["determinant"] == det]
        for (foot, cyc), g in sub.groupby(["foot", "cycle"], sort=True):
            ax.plot(g["pct"], g["value"], lw=1, label=f"{foot}{cyc}")
        ax.set_title(det, fontsize=9)
        ax.set_xlabel(cycles_x_label(task))
        ax.set_ylabel(f"{det} ({DETERMINANT_UNITS.get(det, 'deg')})", fontsize=8)
    if dets:
        legend_outside(fig, axes[: len(dets)], fontsize=6)
    fig.suptitle(title or ("lift" if task == "lifting" else "cycles"))
    return fig
