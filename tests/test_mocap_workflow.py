"""The mocap and validate rules (workflow/rules/mocap.smk, validate.smk) and their helpers
(predyn.mocap.workflow): without the published data the trials that need them are skipped
with a message and the synthetic trial runs end to end; determinant conventions; config
checks. Real-data IK belongs to the workflow run, not to the tests."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys

import numpy as np
import pytest
import yaml

from predyn.errors import InputError
from predyn.io import read_table
from predyn.mocap import workflow as wf
from predyn.mocap.ik import trial_ik_settings
from predyn.model import load_model
from predyn.validate import determinants as vd

from conftest import MODELS, REPO

SNAKEMAKE = [
    sys.executable,
    "-m",
    "snakemake",
    "--snakefile",
    str(REPO / "workflow" / "Snakefile"),
    "--workflow-profile",
    "none",
]


@pytest.fixture(scope="module")
def config():
    return yaml.safe_load(open(REPO / "config" / "config.yaml"))


@pytest.fixture(scope="module")
def synthetic_run(tmp_path_factory, config):
    project = tmp_path_factory.mktemp("mocap_wf")
    (project / "config").mkdir()
    for sub in ("models", "tasks", "strength", "fatigue", "mocap"):
        if (REPO / "config" / sub).is_dir():
            shutil.copytree(REPO / "config" / sub, project / "config" / sub)
    cfg = dict(config)
    cfg["data_dir"] = str(project / "no-data-here")
    (project / "config" / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    targets = ["results/validate/synthetic_recovery.parquet", "results/mocap/synthetic_walk/cycles.parquet"]
    proc = subprocess.run(
        SNAKEMAKE + ["--directory", str(project), "--cores", "2", *targets], capture_output=True, text=True
    )
    assert proc.returncode == 0, proc.stderr[-4000:]
    return project, proc


@pytest.mark.slow
def test_absent_data_skips_real_trials_with_a_message(synthetic_run, config):
    project, proc = synthetic_run
    for t in config["mocap"]["trials"]:
        assert f"mocap trial {t['name']} skipped" in proc.stderr
        assert not (project / "results" / "mocap" / t["name"]).exists()
    for c in config["validate"]["comparisons"]:
        assert f"comparison {c['name']} skipped" in proc.stderr
    # the default target list holds the synthetic trial only (dry run of the whole study)
    dry = subprocess.run(
        SNAKEMAKE + ["--directory", str(project), "-n", "--cores", "1"], capture_output=True, text=True
    )
    assert dry.returncode == 0, dry.stderr[-3000:]
    assert "synthetic_recovery" in dry.stdout and "subject01_walk1" not in dry.stdout


@pytest.mark.slow
def test_synthetic_trial_outputs_and_recovery(synthetic_run):
    project, _ = synthetic_run
    d = project / "results" / "mocap" / "synthetic_walk"
    joints, units, meta = read_table(d / "joints.parquet")
    assert list(joints.columns[:3]) == ["time", "dof", "q"] and units["time"] == "s"
    assert joints["dof"].nunique() == 55
    res, runits, _ = read_table(d / "ik_residuals.parquet")
    assert list(res.columns) == ["frame", "time", "marker", "residual_m"] and runits["residual_m"] == "m"
    assert "toe_marker_l" in set(res["marker"])
    gap = res[res["marker"] == "toe_marker_l"]
    assert len(gap) < res["frame"].nunique()  # the dropout gap has no residual rows
    rec, _, _ = read_table(project / "results" / "validate" / "synthetic_recovery.parquet")
    det = rec[(rec["determinant"] == "determinant_dofs") & (rec["metric"] == "worst_dof_rms")]["value"].item()
    assert det < 1.0
    cyc, cunits, _ = read_table(d / "cycles.parquet")
    assert {"trial", "cycle", "pct", "determinant", "value"} <= set(cyc.columns)
    assert set(cyc["determinant"]) >= {"hip_flexion_r", "knee_flexion_l", "pelvic_tilt", "pelvic_rotation"}
    assert cyc.groupby(["foot", "cycle", "determinant"]).size().eq(101).all()
    dets, dunits, _ = read_table(d / "determinants.parquet")
    assert set(dets["determinant"]) == set(vd.DETERMINANTS_WALKING)
    # one cycle per foot at least (kinematic events, 2 synthetic cycles)
    assert set(cyc["foot"]) == {"r", "l"}
    # the unfilled 0.3 s toe-marker gap: its frames are invalid, no cycle crosses it
    g = yaml.safe_load(open(project / "config" / "config.yaml"))["mocap"]["synthetic"]["gap"]
    per_frame = joints.groupby("time")["valid"].all()
    bad = per_frame.index[~per_frame.to_numpy()]
    assert len(bad) and bad.min() >= g["start_s"] - 1e-9 and bad.max() < g["start_s"] + g["duration_s"]
    assert json.loads(meta["unfilled_gaps"])[0][0] == g["marker"]
    _, _, cmeta = read_table(d / "cycles.parquet")
    assert json.loads(cmeta["dropped_cycles"]) == []
    assert (cyc["t_end"] <= g["start_s"]).all()


def test_determinant_conventions():
    model = load_model(MODELS / "wholebody.yaml")
    names = model.dof_names
    q = np.tile(model.neutral, (3, 1))
    q[1, names.index("hip_flexion_r")] = np.radians(30)
    q[2, names.index("pelvis_tilt")] = np.radians(-10)  # pelvis front down = anterior tilt
    d = vd.determinants(model, q, "lifting")
    t0 = vd.pelvis_asis_psis_tilt(model)
    assert 5 < t0 < 15  # the model's ASIS-PSIS line at home (PSIS above ASIS)
    assert d["hip_flexion_r"][1] - d["hip_flexion_r"][0] == pytest.approx(
        30 - 3.5, abs=1e-9
    )  # neutral hip flexion 3.5 deg
    assert d["pelvic_tilt"][2] - d["pelvic_tilt"][0] == pytest.approx(10.0)
    assert d["pelvic_tilt"][0] == pytest.approx(t0)
    m = vd.determinants(model, q, "walking", pelvis_reference="model")
    assert m["pelvic_tilt"][0] == pytest.approx(0.0) and "trunk_flexion" not in m
    assert set(d) == set(vd.DETERMINANTS_LIFTING)
    x = np.linspace(0, 3, 50)
    z = 0.02 * np.sin(2 * np.pi * x / 1.5)  # two whole periods: no trend
    lat = vd.lateral_displacement(x, z)
    assert np.allclose(lat, z - z.mean(), atol=2e-3)


def test_ik_settings_merge_and_config_checks(config):
    mocap = config["mocap"]
    s = trial_ik_settings(mocap, "subject01_walk1", "opensim_subject01")
    assert "toe_flexion_r" in s["freeze"] and "wrist_flexion_r" in s["freeze"]
    assert s["couple"] and s["method"] == mocap["ik"]["defaults"]["method"]
    bad = {**mocap, "ik": {"defaults": {"method": "newton"}}}
    with pytest.raises(InputError, match="mocap.ik.defaults.method"):
        wf.check_mocap_extras(bad)
    part_a, extras = wf.split_mocap_config(mocap)
    assert set(extras) == {"ik", "scaling", "synthetic"} and "trials" in part_a
    names = [t["name"] for t in wf.mocap_trials(mocap)]
    assert "subject01_walk1" in names and names[-1] == "synthetic_walk"


def _fake_loaded(t, plates=(), task="walking", spec=None):
    from predyn.mocap.readers import Plate, Trial
    from predyn.mocap.trials import LoadedTrial

    tr = Trial(path="fake.trc", time=t, markers={"M": np.zeros((len(t), 3))}, rate_hz=1 / (t[1] - t[0]),
               units_source="m")
    pl = [Plate(name=f"plate{k + 1}", time=p, rate_hz=1 / (p[1] - p[0]), force=np.ones((len(p), 3)),
                cop=np.zeros((len(p), 3)), moment=np.zeros((len(p), 3))) for k, p in enumerate(plates)]
    ms = type("MS", (), {"name": "set"})()
    return LoadedTrial(name="fake", task=task, trial=tr, markerset=ms, plates=pl,
                       settings={"filter": {"cutoff_hz": 6.0, "max_gap_s": 0.1}}, spec=spec or {})


def test_time_range_cuts_the_plates_too(monkeypatch):
    import predyn.mocap.trials as T

    t, tp = np.arange(0, 2.001, 0.01), np.arange(0, 2.001, 0.001)
    monkeypatch.setattr(T, "load_trial", lambda spec, d, p: _fake_loaded(t, [tp]))
    lt = wf.load({"name": "fake", "time_range": [0.5, 1.5]}, ".")
    assert lt.trial.time[0] == pytest.approx(0.5) and lt.trial.time[-1] == pytest.approx(1.5)
    (p,) = lt.plates
    assert p.time[0] == pytest.approx(0.5) and p.time[-1] == pytest.approx(1.5)
    assert len(p.force) == len(p.cop) == len(p.moment) == len(p.time)


@pytest.mark.parametrize("filt, called", [(None, True), (False, False)])
def test_run_cycles_follows_the_trial_filter_setting(monkeypatch, filt, called):
    import predyn.mocap.filtering as F

    t = np.arange(0, 2.001, 0.01)
    spec = {"name": "fake", "task": "lifting", "lift": {"start_s": 0.5, "end_s": 1.5}}
    lt = _fake_loaded(t, task="lifting", spec=spec)
    calls = []
    monkeypatch.setattr(wf, "load", lambda *a, **k: lt)
    monkeypatch.setattr(wf, "q_matrix", lambda joints, names: (t, np.zeros((len(t), 1))))
    monkeypatch.setattr(wf, "determinants", lambda model, q, task: {"x": np.sin(t)})
    monkeypatch.setattr(F, "filter_trial", lambda trial, **k: calls.append(k) or (trial, None))
    ik = {"trials": {"fake": {"filter": filt}}} if filt is not None else {}
    out = wf.run_cycles(spec, None, type("M", (), {"dof_names": ["q"]})(), ".", mocap={"ik": ik})
    assert bool(calls) is called
    assert out["cycles"] == [("lift", 0.5, 1.5)]


def test_time_comparison_window_is_common_to_all_determinants(monkeypatch):
    from predyn.validate import comparisons as cmp

    t_pred_a, t_pred_b = np.linspace(0.0, 3.0, 301), np.linspace(0.5, 2.5, 201)
    t_ref = np.linspace(0.2, 2.8, 261)
    pred = {"a": (t_pred_a, np.sin(t_pred_a)), "b": (t_pred_b, np.cos(t_pred_b))}
    refs = {"a": (t_ref, np.sin(t_ref)), "b": (t_ref, np.cos(t_ref))}
    monkeypatch.setattr(cmp, "_trial_series", lambda path, dets=None: pred)
    monkeypatch.setattr(cmp, "_reference_series", lambda c, side, spec_ref: refs)
    c = {"name": "c", "subject": {"trial": "s"}, "reference": {"reference_ik": "r"}, "domain": "time",
         "determinants": ["a", "b"]}
    _, _, notes = cmp.run_comparison(c, {"subject_determinants": "x", "reference_reference_ik": "y"}, {}, {"r": {}})
    assert notes["time_window_s"] == pytest.approx([0.5, 2.5])
