"""The posture rule end to end in a temporary project copy (Snakemake subprocess), and a bad
target unit stopping the workflow at parse time with a message naming file and field."""

import os
import shutil
import subprocess
import sys

import pytest
import yaml

from predyn.io import read_table

from conftest import REPO

# every test runs snakemake on a project
pytestmark = pytest.mark.slow

SNAKEMAKE = [sys.executable, "-m", "snakemake", "--snakefile", str(REPO / "workflow" / "Snakefile"), "--workflow-profile", "none"]


def make_project(tmp_path):
    (tmp_path / "config").mkdir()
    for sub in ("models", "tasks", "strength", "fatigue", "mocap"):
        if (REPO / "config" / sub).is_dir():
            shutil.copytree(REPO / "config" / sub, tmp_path / "config" / sub)
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    cfg["data_dir"] = str(tmp_path / "no-data-here")
    cfg["posture"]["tasks"] = ["config/tasks/posture_arm3.yaml"]
    (tmp_path / "config" / "config.yaml").write_text(yaml.safe_dump(cfg))
    return tmp_path


def run(project, *targets):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO / "src"), os.environ.get("PYTHONPATH", "")])}
    return subprocess.run(SNAKEMAKE + ["--directory", str(project), "--cores", "1", *targets], capture_output=True, text=True, env=env)


def test_posture_rule_writes_the_contract(tmp_path):
    project = make_project(tmp_path)
    proc = run(project, "results/posture/arm3/book_3_6/summary.parquet")
    assert proc.returncode == 0, proc.stderr[-4000:]
    case = project / "results/posture/arm3/book_3_6"
    summ, units, meta = read_table(case / "summary.parquet")
    assert list(summ["status"]) == ["reached", "reached", "unreachable"]
    assert units["distance_m"] == "m" and meta["task"] == "arm3"
    assert (case / "postures.parquet").is_file() and (case / "recording.rrd").is_file()
    assert (project / "results/figures/posture/arm3/book_3_6.png").is_file()
    assert not list((project / "results").rglob(".*.tmp*"))


def test_bad_target_unit_stops_the_workflow(tmp_path):
    project = make_project(tmp_path)
    f = project / "config/tasks/posture_arm3.yaml"
    data = yaml.safe_load(f.read_text())
    data["cases"]["book_3_6"]["unit"] = "in"
    f.write_text(yaml.safe_dump(data))
    proc = run(project, "-n")
    assert proc.returncode != 0
    out = proc.stdout + proc.stderr
    assert "posture_arm3.yaml" in out and "'cases.book_3_6.unit'" in out and "a length unit" in out, out[-3000:]
    assert not (project / "results").exists()
