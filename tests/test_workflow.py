"""End to end: the Snakemake workflow on a small config in a temporary directory."""

import shutil
import subprocess
import sys

import numpy as np
import pytest
import yaml

from predyn.io import read_recording_scalars, read_table

from conftest import REPO

# every test runs snakemake on a project
pytestmark = pytest.mark.slow

SNAKEMAKE = [sys.executable, "-m", "snakemake", "--snakefile", str(REPO / "workflow" / "Snakefile"), "--workflow-profile", "none"]


def make_project(tmp_path, tasks):
    (tmp_path / "config").mkdir()
    shutil.copytree(REPO / "config" / "models", tmp_path / "config" / "models")
    shutil.copytree(REPO / "config" / "tasks", tmp_path / "config" / "tasks")
    for extra in ("strength", "fatigue"):
        if (REPO / "config" / extra).is_dir():
            shutil.copytree(REPO / "config" / extra, tmp_path / "config" / extra)
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    cfg["predict"]["tasks"] = tasks
    cfg["data_dir"] = str(tmp_path / "no-data-here")
    (tmp_path / "config" / "config.yaml").write_text(yaml.safe_dump(cfg))
    return tmp_path


def run(project, *targets, check=True):
    proc = subprocess.run(SNAKEMAKE + ["--directory", str(project), "--cores", "2", *targets], capture_output=True, text=True)
    if check and proc.returncode != 0:
        raise AssertionError(proc.stderr[-4000:])
    return proc


@pytest.fixture(scope="module")
def pendulum_run(tmp_path_factory):
    project = make_project(tmp_path_factory.mktemp("wf"), ["config/tasks/pendulum.yaml"])
    cases = ["case1_effort", "case1_constant"]
    targets = [f"results/predict/pendulum/{c}/{f}" for c in cases for f in ("summary.parquet", "profiles.parquet", "recording.rrd")]
    run(project, *targets)
    return project, cases


def test_contract_files_and_columns(pendulum_run):
    project, cases = pendulum_run
    for case in cases:
        d = project / "results" / "predict" / "pendulum" / case
        summ, units, meta = read_table(d / "summary.parquet")
        assert list(summ["stage"]) == ["feasible", "optimal"]
        for col in ("task", "case", "stage", "status", "success", "objective", "T", "iterations", "wall_s",
                    "n_variables", "n_constraints", "max_violation", "build_s", "solve_s"):
            assert col in summ.columns, col
        assert summ["success"].all()
        assert units["T"] == "s" and units["solve_s"] == "s"
        assert meta["model"] == "pendulum" and len(meta["config_hash"]) == 64
        prof, punits, _ = read_table(d / "profiles.parquet")
        assert {"time", "dof", "q", "qd", "qdd", "tau"} <= set(prof.columns)
        assert punits["time"] == "s"
        assert prof["time"].max() == pytest.approx(0.43)
        # the recording's torque series equals the profile's torque
        rec = read_recording_scalars(d / "recording.rrd", contents="/plots/tau/**")
        assert len(rec) == prof["time"].nunique()
        tau_col = [c for c in rec.columns if "tau" in c and "q1" in c][0]
        np.testing.assert_allclose(np.asarray(rec[tau_col], float).ravel(), prof["tau"].to_numpy(), atol=1e-9)


def test_rerun_from_scratch_gives_identical_tables(pendulum_run, tmp_path):
    project, cases = pendulum_run
    again = make_project(tmp_path, ["config/tasks/pendulum.yaml"])
    run(again, f"results/predict/pendulum/{cases[0]}/profiles.parquet")
    a = project / "results/predict/pendulum" / cases[0] / "profiles.parquet"
    b = again / "results/predict/pendulum" / cases[0] / "profiles.parquet"
    assert a.read_bytes() == b.read_bytes()


def test_config_violating_schema_fails_naming_field(tmp_path):
    project = make_project(tmp_path, ["config/tasks/pendulum.yaml"])
    cfg = yaml.safe_load((project / "config" / "config.yaml").read_text())
    cfg["predict"]["tasks"] = "config/tasks/pendulum.yaml"  # a string, not a list
    (project / "config" / "config.yaml").write_text(yaml.safe_dump(cfg))
    proc = run(project, "-n", check=False)
    assert proc.returncode != 0
    out = proc.stdout + proc.stderr
    assert "instance['tasks']" in out and "'array'" in out
