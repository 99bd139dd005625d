"""End to end: the fatigue rules on a small config in a temporary project (no shared data)."""

import shutil
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
import yaml

from predyn.io import read_table

from conftest import REPO

SNAKEMAKE = [sys.executable, "-m", "snakemake", "--snakefile", str(REPO / "workflow" / "Snakefile"),
             "--workflow-profile", "none", "--cores", "2"]


def profiles(n=101, T=1.0, amp=20.0):
    t = np.linspace(0, T, n)
    frames = []
    for dof, a in (("q1", amp), ("q2", -0.4 * amp)):
        q = 0.5 * np.sin(np.pi * t)
        frames.append(pd.DataFrame({"time": t, "dof": dof, "q": q, "qd": np.gradient(q, t), "qdd": 0.0,
                                    "tau": a * np.sin(np.pi * t)}))
    return pd.concat(frames, ignore_index=True)


def make_project(tmp_path, prof):
    (tmp_path / "config").mkdir()
    for sub in ("models", "tasks", "fatigue", "strength"):
        if (REPO / "config" / sub).is_dir():
            shutil.copytree(REPO / "config" / sub, tmp_path / "config" / sub)
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    cfg["data_dir"] = str(tmp_path / "no-data-here")
    fat = cfg["fatigue"]
    fat["endurance"]["regions"] = ["elbow", "shoulder"]
    fat["endurance"]["fits"] = [f for f in fat["endurance"]["fits"] if f["name"] in ("log_20_90", "abs_10_90")]
    fat["tasks"]["intermittent"] = [{"name": "short", "joint_region": "elbow", "level": 0.5, "on_s": 10,
                                     "off_s": 10, "cycles": 3, "dt_s": 0.1}]
    dyn = fat["tasks"]["dynamic"][0]
    dyn.update(name="mini", profiles="inputs/profiles.parquet", repeats=3, rest_s=0.5, recovery_s=0)
    for d in dyn["dofs"].values():
        d["strength"]["source"] = "constant"
    fat["tasks"]["dynamic"] = [dyn]
    (tmp_path / "config" / "config.yaml").write_text(yaml.safe_dump(cfg))
    (tmp_path / "inputs").mkdir()
    prof.to_parquet(tmp_path / "inputs" / "profiles.parquet")
    return tmp_path


def run(project, *targets):
    return subprocess.run(SNAKEMAKE + ["--directory", str(project), *targets], capture_output=True, text=True)


@pytest.fixture(scope="module")
def project(tmp_path_factory):
    p = make_project(tmp_path_factory.mktemp("fatigue_wf"), profiles())
    proc = run(p, "results/fatigue/endurance.parquet", "results/fatigue/tasks/short.parquet",
               "results/fatigue/tasks/mini.parquet")
    assert proc.returncode == 0, proc.stderr[-4000:]
    return p


@pytest.mark.slow
def test_endurance_and_fit_tables(project):
    et, units, meta = read_table(project / "results/fatigue/endurance.parquet")
    for col in ("joint_region", "intensity", "et_model_s", "et_published_s", "F", "R", "L"):
        assert col in et.columns
    assert units["et_model_s"] == "s" and units["F"] == "1/s" and units["intensity"] == "1"
    assert set(et.joint_region) == {"elbow", "shoulder"} and (et.L == 10.0).all()
    assert et.intensity.min() == pytest.approx(0.10) and et.intensity.max() == pytest.approx(1.0)
    np.testing.assert_allclose(et.et_ode_s, et.et_model_s, rtol=1e-7)
    elbow = et[et.joint_region == "elbow"]
    np.testing.assert_allclose(elbow.et_published_s, 17.98 * elbow.intensity**-2.21, rtol=1e-12)
    fit, funits, _ = read_table(project / "results/fatigue/fit.parquet")
    assert set(fit.fit) == {"log_20_90", "abs_10_90"}
    row = fit[(fit.joint_region == "elbow") & (fit.fit == "abs_10_90")].iloc[0]
    assert row.published_F == 0.00912 and abs(row.F_rel_diff_published) < 0.05
    assert (project / "results/figures/fatigue/endurance_curves.png").stat().st_size > 10_000


@pytest.mark.slow
def test_task_tables(project):
    short, units, meta = read_table(project / "results/fatigue/tasks/short.parquet")
    assert {"time", "joint", "TL", "MR", "MA", "MF", "capacity"} <= set(short.columns)
    assert units["time"] == "s"
    np.testing.assert_allclose(short.MR + short.MA + short.MF, 1.0, atol=1e-10)
    mini, units, meta = read_table(project / "results/fatigue/tasks/mini.parquet")
    assert set(mini.dof) == {"q1", "q2"} and set(mini.joint) == {"shoulder", "elbow"}
    q1 = mini[mini.dof == "q1"]
    np.testing.assert_allclose(q1.TL, q1.tau.abs() / 68.6, atol=1e-12)  # constant strength from config
    np.testing.assert_allclose(q1.available_strength_Nm, q1.capacity * q1.strength_Nm)
    assert "constant" in meta["summary"]
    log = (project / "results/logs/fatigue/simulate_fatigue_mini.log").read_text()
    assert "strength tau>=0: constant 68.6 N m" in log


@pytest.mark.slow
def test_bad_profiles_fail_naming_file_column_row(project, tmp_path):
    bad = profiles()
    bad.loc[13, "tau"] = np.nan
    p = make_project(tmp_path, bad)
    shutil.copytree(project / "results", p / "results", ignore=shutil.ignore_patterns("tasks"))
    proc = run(p, "results/fatigue/tasks/mini.parquet")
    assert proc.returncode != 0
    log = (p / "results/logs/fatigue/simulate_fatigue_mini.log").read_text()
    assert "inputs/profiles.parquet: field 'line 15, column tau (file lines from 1, header = line 1)': expected a finite number" in log
    assert not (p / "results/fatigue/tasks/mini.parquet").exists()


def test_rule_helpers_dynamic_inputs_and_default_targets():
    from predyn.fatigue import rules

    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())["fatigue"]
    tasks = rules.task_table(cfg)
    dyn = [n for n, t in tasks.items() if t["kind"] == "dynamic"]
    assert dyn == ["arm2_lift"] and tasks["arm2_lift"]["profiles"] == "results/predict/arm2/lift/profiles.parquet"
    made = {"results/predict/arm2/lift/profiles.parquet"}
    inputs = rules.task_inputs(cfg, tasks["arm2_lift"], lambda p: p in made)
    assert inputs["profiles"] == "results/predict/arm2/lift/profiles.parquet" and inputs["strength_fits"] == []
    made.add("results/strength/fits.parquet")
    assert rules.task_inputs(cfg, tasks["arm2_lift"], lambda p: p in made)["strength_fits"] == ["results/strength/fits.parquet"]
    msgs = []
    names = rules.default_tasks(tasks, lambda p: False, msgs.append)
    assert "arm2_lift" not in names and len(names) == len(tasks) - 1 and "arm2_lift" in msgs[0]
    cfg["tasks"]["dynamic"] = [dict(cfg["tasks"]["dynamic"][0], name=cfg["tasks"]["intermittent"][0]["name"])]
    with pytest.raises(ValueError):
        rules.task_table(cfg)
