"""Trials declared in the config (`mocap: trials:`, schema workflow/schemas/mocap.schema.yaml)
loaded without code: markers (C3D/TRC), the marker set, force plates, subject data.

Paths of data files (markers, static, forces, reference IK) are relative to `data_dir`
unless the trial says `relative_to: project`; the marker-set path is relative to the
project. `trial_files(spec, ...)` lists a trial's input files (for Snakemake inputs and for
skipping trials whose data are absent); `load_trial(spec, ...)` reads and checks them:

- markers with the trial's axes and optional unit override, and the NaN-only / unit checks
  of the readers;
- the marker set, checked against the trial (absent or NaN-only markers: InputError naming
  the marker file and the marker);
- plates: from `forces.file` (.mot, .sto, .csv or the C3D itself), shifted by
  `forces.time_offset_s`, with the same axes as the markers unless `forces.axes` is given;
- subject mass and height from `subject:` (or the file's metadata, reported as such).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

from predyn.errors import InputError
from predyn.mocap.markerset import MarkerSet, load_markerset
from predyn.mocap.readers import Trial, read_c3d, read_forces, read_markers

__all__ = ["LoadedTrial", "resolve_path", "trial_files", "load_trial", "merged_settings", "trial_contacts", "trial_grf",
           "trial_events", "trial_cycles"]

DEFAULTS = {
    "filter": {"cutoff_hz": 8.0, "max_gap_s": 0.1},
    "events": {"method": "auto", "force_threshold_n": 20.0, "kinematic_method": "zeni", "smooth_hz": 6.0},
    "grf": {"threshold_n": 20.0},
}


@dataclass
class LoadedTrial:
    name: str
    task: str
    trial: Trial
    markerset: MarkerSet
    static: Trial | None = None
    plates: list = field(default_factory=list)
    subject: dict = field(default_factory=dict)
    settings: dict = field(default_factory=dict)
    spec: dict = field(default_factory=dict)


def resolve_path(rel, spec, data_dir, project_dir):
    """A trial's data path: relative to data_dir (default) or the project (`relative_to`)."""
    base = Path(project_dir) if spec.get("relative_to", "data_dir") == "project" else Path(data_dir)
    p = Path(rel)
    return p if p.is_absolute() else base / p


def merged_settings(spec, defaults=None):
    """Per-trial filter/events/grf settings over the section defaults over predyn's own."""
    out = {k: dict(v) for k, v in DEFAULTS.items()}
    for src in (defaults or {}, spec):
        for k in out:
            if isinstance(src.get(k), dict):
                out[k].update(src[k])
    return out


def trial_files(spec, data_dir, project_dir):
    """{role: Path} of every input file of the trial (markers, static, forces, reference
    IK files, marker set)."""
    files = {"markers": resolve_path(spec["markers"], spec, data_dir, project_dir),
             "marker_set": Path(project_dir) / spec["marker_set"]}
    if isinstance(spec.get("static"), dict):
        files["static"] = resolve_path(spec["static"]["markers"], spec, data_dir, project_dir)
    if isinstance(spec.get("forces"), dict) and spec["forces"].get("file"):
        files["forces"] = resolve_path(spec["forces"]["file"], spec, data_dir, project_dir)
    ref = spec.get("reference_ik")
    if isinstance(ref, dict):
        files["reference_ik"] = resolve_path(ref["file"], spec, data_dir, project_dir)
        if ref.get("columns"):
            files["reference_ik_columns"] = resolve_path(ref["columns"], spec, data_dir, project_dir)
    return files


def trial_inputs(spec, data_dir, project_dir="."):
    """{role: path string} of a trial's input files (for Snakemake inputs)."""
    return {k: str(v) for k, v in trial_files(spec, data_dir, project_dir).items()}


def load_trial(spec, data_dir, project_dir, model=None, defaults=None, config_file="<config>"):
    """Read a trial declared in the config; InputError naming the file and field on bad input."""
    name = spec.get("name", "<unnamed>")
    files = trial_files(spec, data_dir, project_dir)
    for role, path in files.items():
        if not path.is_file():
            raise InputError(path, f"mocap.trials[{name}].{role}", "an existing file", "missing")
    axes = spec.get("axes")
    units = spec.get("units")
    trial = read_markers(files["markers"], axes=axes, units=units)
    trial = replace(trial, name=name)
    ms = load_markerset(files["marker_set"], model)
    ms.check_trial(trial)
    static = None
    if "static" in files:
        st = spec["static"]
        static = read_markers(files["static"], axes=st.get("axes", axes), units=st.get("units", units))
        ms.check_trial(static, static=True)
    plates = []
    if "forces" in files:
        fs = spec["forces"]
        f_axes = fs.get("axes", axes)
        if files["forces"].resolve() == files["markers"].resolve() and files["markers"].suffix.lower() == ".c3d":
            plates = trial.plates if f_axes == axes else read_c3d(files["forces"], axes=f_axes).plates
            if fs.get("time_offset_s"):
                plates = [p.shifted(fs["time_offset_s"]) for p in plates]
        else:
            plates = read_forces(files["forces"], axes=f_axes, time_offset=fs.get("time_offset_s", 0.0),
                                 fmt=fs.get("format"))
        _check_clocks(trial, plates, files["forces"], f"mocap.trials[{name}].forces")
        names = [p.name for p in plates]
        for k in (fs.get("plates") or {}):
            if k not in names:
                raise InputError(files["forces"], f"mocap.trials[{name}].forces.plates.{k}",
                                 f"a plate of the force file ({', '.join(names)})", k)
    subject = dict(spec.get("subject") or {})
    if not subject and static is None:
        raise InputError(config_file, f"mocap.trials[{name}].subject", "mass_kg and height_m (or a static trial)", None)
    return LoadedTrial(name=name, task=spec["task"], trial=trial, markerset=ms, static=static, plates=plates,
                       subject=subject, settings=merged_settings(spec, defaults), spec=dict(spec))


def _check_clocks(trial, plates, path, field):
    """The force plates' clock spans the markers' (after forces.time_offset_s): start and
    end within max(2 marker frames, 1 % of the trial). A force file whose clock runs
    longer or shorter (a wrong rate, a missing offset) is an InputError naming it."""
    if not plates or trial.time.size < 2:
        return
    m0, m1 = float(trial.time[0]), float(trial.time[-1])
    tol = max(2.0 / trial.rate_hz, 0.01 * (m1 - m0))
    for p in plates:
        p0, p1 = float(p.time[0]), float(p.time[-1])
        if abs(p0 - m0) > tol or abs(p1 - m1) > tol:
            raise InputError(path, f"{field} (plate {p.name} time)",
                             f"a clock spanning the markers' {m0:.4g}-{m1:.4g} s within {tol:.3g} s "
                             "(check the force file's rate and forces.time_offset_s)", f"{p0:.4g}-{p1:.4g} s")


# -- per-trial processing helpers (events, cycles, ground reactions) -------------------------


def trial_contacts(lt):
    """Plate contacts of a loaded trial, assigned to feet (config `forces.plates` first, the
    marker set's foot markers otherwise)."""
    from predyn.mocap.grf import assign_contacts

    if not lt.plates:
        return []
    fixed = (lt.spec.get("forces") or {}).get("plates")
    return assign_contacts(lt.plates, lt.trial, lt.markerset.foot_markers(), threshold=lt.settings["grf"]["threshold_n"],
                           fixed=fixed)


def trial_grf(lt, contacts=None):
    """grf table (contract columns + free moments) of a loaded trial, or None without plates."""
    from predyn.mocap.grf import grf_table

    if not lt.plates:
        return None
    contacts = trial_contacts(lt) if contacts is None else contacts
    return grf_table(lt.plates, contacts, threshold=lt.settings["grf"]["threshold_n"])


def _pelvis_centre(lt, trial):
    import numpy as np

    names = lt.markerset.role("pelvis") or []
    names = [n for n in names if n in trial.markers]
    if not names:
        return None
    return np.nanmean(trial.marker_array(names), axis=1)


def trial_events(lt, trial=None, grf=None):
    """Gait events of a walking trial per its `events` settings: 'force' from the plates'
    vertical force per foot, 'zeni'/'velocity' from the foot markers, 'given' from config,
    'auto' = force for each foot that has plate contacts, the kinematic method otherwise."""
    from predyn.mocap.events import Event, events_from_grf, events_from_kinematics

    trial = lt.trial if trial is None else trial
    ev_cfg = lt.settings["events"]
    method = ev_cfg.get("method", "auto")
    if method == "given":
        given = ev_cfg.get("heel_strikes") or {}
        return sorted((Event(float(t), f, "heel_strike", "config") for f, ts in given.items() for t in ts),
                      key=lambda e: e.time)
    out = []
    feet_with_force = set()
    if method in ("auto", "force") and lt.plates:
        grf = trial_grf(lt) if grf is None else grf
        fe = events_from_grf(grf, threshold=ev_cfg.get("force_threshold_n", 20.0))
        feet_with_force = {e.foot for e in fe}
        out += fe
    if method == "force" and not feet_with_force:
        raise InputError(lt.trial.path, f"mocap.trials[{lt.name}].events.method", "force plates with foot contacts",
                         "none")
    kin = ev_cfg.get("kinematic_method", "zeni") if method in ("auto", "force") else method
    if method != "force":
        pelvis = _pelvis_centre(lt, trial)
        for foot in ("r", "l"):
            if foot in feet_with_force:
                continue
            heel, toe = lt.markerset.role(f"heel_{foot}"), lt.markerset.role(f"toe_{foot}")
            if not heel or not toe:
                continue
            out += events_from_kinematics(trial.time, trial.markers[heel], trial.markers[toe], foot, method=kin,
                                          pelvis=pelvis, smooth_hz=ev_cfg.get("smooth_hz", 6.0))
    return sorted(out, key=lambda e: (e.time, e.foot))


def trial_cycles(lt, events=None, trial=None):
    """[(foot, t0, t1)]: walking heel strike to heel strike per foot; lifting the lift
    window (config start/end, or from the lift markers' mean height; foot = 'lift')."""
    import numpy as np

    from predyn.mocap.events import gait_cycles, lift_window

    trial = lt.trial if trial is None else trial
    if lt.task == "lifting":
        cfg = lt.spec.get("lift") or {}
        if "start_s" in cfg and "end_s" in cfg:
            return [("lift", float(cfg["start_s"]), float(cfg["end_s"]))]
        names = cfg.get("markers") or lt.markerset.role("hand") or []
        if not names:
            raise InputError(lt.markerset.path, "roles.hand", "hand markers (or mocap.trials[].lift) for a lifting trial",
                             None)
        h = np.nanmean(trial.marker_array(names)[:, :, 1], axis=1)
        t0, t1 = lift_window(trial.time, h, cfg.get("start_frac", 0.05), cfg.get("end_frac", 0.95))
        return [("lift", t0, t1)]
    events = trial_events(lt, trial) if events is None else events
    # 'given' events are heel strikes only: no toe off to require between them
    need_to = lt.settings["events"].get("method", "auto") != "given"
    return [(foot, a, b) for foot in ("r", "l") for a, b in gait_cycles(events, foot, require_toe_off=need_to)]
