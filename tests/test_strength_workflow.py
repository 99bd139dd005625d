"""Rule fit_strength through Snakemake, on a reduced config in a temporary project."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from predyn.io import read_table

# every test runs snakemake on a project
pytestmark = pytest.mark.slow

REPO = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake", "--snakefile", str(REPO / "workflow" / "Snakefile"),
             "--workflow-profile", "none", "--cores", "2"]
TARGET = "results/strength/fits.parquet"


def make_project(root):
    (root / "config").mkdir(parents=True)
    for sub in ("models", "tasks", "strength", "fatigue"):
        if (REPO / "config" / sub).is_dir():
            shutil.copytree(REPO / "config" / sub, root / "config" / sub)
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    cfg["data_dir"] = str(root / "no-data-here")  # the rule must not need ../shared
    s = cfg["strength"]
    s["anderson2007"].update(sexes=["male"], age_groups=["18-25"])
    s["joints"] = {"knee": s["joints"]["knee"]}
    (root / "config" / "config.yaml").write_text(yaml.safe_dump(cfg))
    return root


def run(project, check=True):
    proc = subprocess.run(SNAKEMAKE + ["--directory", str(project), TARGET], capture_output=True, text=True)
    if check and proc.returncode != 0:
        raise AssertionError(proc.stderr[-4000:])
    return proc


@pytest.fixture(scope="module")
def project(tmp_path_factory):
    p = make_project(tmp_path_factory.mktemp("strength_wf"))
    run(p)
    return p


def test_rule_writes_table_figures_and_log(project):
    df, units, meta = read_table(project / TARGET)
    assert len(df) == 6 * 3  # (2 Anderson knee + 4 example groups) x (sigmoid, peak, Anderson form)
    assert units["a"] == "N m" and units["d"] == "rad" and len(meta["config_hash"]) == 64
    pngs = sorted((project / "results" / "figures" / "strength").glob("*.png"))
    assert len(pngs) == 6
    log = (project / "results" / "logs" / "strength" / "fit_strength.log").read_text()
    assert "R2=" in log
    assert not list((project / "results").rglob("*.tmp*"))


def test_rerun_gives_identical_bytes(project, tmp_path):
    again = make_project(tmp_path / "again")
    run(again)
    assert (again / TARGET).read_bytes() == (project / TARGET).read_bytes()


def test_bad_table_fails_naming_file_column_row_and_leaves_nothing(tmp_path):
    p = make_project(tmp_path / "bad")
    table = p / "config" / "strength" / "example_dynamometer_synthetic.csv"
    lines = table.read_text().splitlines()
    i = next(k for k, line in enumerate(lines) if line.startswith("knee,extension,male,30,0,"))
    lines[i] = "knee,extension,male,30,0,-12.5,18-25"
    table.write_text("\n".join(lines) + "\n")
    proc = run(p, check=False)
    assert proc.returncode != 0
    log = (p / "results" / "logs" / "strength" / "fit_strength.log").read_text()
    assert "example_dynamometer_synthetic.csv" in log and "column 'torque'" in log
    assert f"line {i + 1}" in log and "torque >= 0" in log
    assert not (p / TARGET).exists()
    assert not (p / "results" / "figures" / "strength").exists()
