"""tools/run.sh's arguments reach snakemake so that `--configfile X target` keeps the
target a target (snakemake's --configfile takes several files). tools/run.sh runs with
stub env.sh, snakemake and python that record what they are given."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]

STUB_SNAKEMAKE = """#!/usr/bin/env python3
import sys
with open(sys.argv[0] + ".calls", "a") as f:
    f.write("\\x1f".join(sys.argv[1:]) + "\\n")
"""
STUB_PYTHON = """#!/usr/bin/env bash
# python -m predyn.data path|fetch (tools/run.sh's data step)
if [ "$3" = path ]; then echo /tmp/predyn-test-data; fi
exit 0
"""


@pytest.fixture
def run_sh(tmp_path):
    tools = tmp_path / "tools"
    stub = tmp_path / "stub"
    tools.mkdir()
    stub.mkdir()
    shutil.copy(REPO / "tools" / "run.sh", tools / "run.sh")
    (tools / "env.sh").write_text(f'export PATH="{stub}:$PATH"\n')
    for name, text in (("snakemake", STUB_SNAKEMAKE), ("python", STUB_PYTHON)):
        (stub / name).write_text(text)
        (stub / name).chmod(0o755)

    def run(*args):
        calls = stub / "snakemake.calls"
        calls.unlink(missing_ok=True)
        env = {k: v for k, v in os.environ.items() if k not in ("PREDYN_DATA_MIRROR",)}
        subprocess.run(["bash", str(tools / "run.sh"), *args], check=True, cwd=tmp_path, env=env, timeout=60)
        return [line.split("\x1f") for line in calls.read_text().splitlines()]

    return run


def _parse(argv):
    """snakemake's own reading of the arguments: (configfiles, targets)."""
    from snakemake.cli import get_argument_parser

    a = get_argument_parser().parse_args(argv)
    return [str(c) for c in (a.configfile or [])], list(a.targets)


TARGET = "results/studies/_aggregate/lifting_pareto/pareto.parquet"


@pytest.mark.parametrize("args", [
    ["--configfile", "config/studies_lifting.yaml", TARGET],
    [TARGET, "--configfile", "config/studies_lifting.yaml"],
    ["--configfile=config/studies_lifting.yaml", TARGET],
    ["--configfiles", "config/studies_lifting.yaml", TARGET],
])
def test_configfile_then_target_keeps_the_target(run_sh, args):
    (call,) = run_sh(*args, "-n")
    configfiles, targets = _parse(call)
    assert configfiles == ["config/studies_lifting.yaml"]
    assert targets == [TARGET]
    assert "-n" in call and call[0] == "-j2"


def test_several_config_files_and_targets(run_sh):
    (call,) = run_sh("--configfile", "config/studies_lifting.yaml", "config/studies_walking.yaml", TARGET,
                     "results/predict/arm2/lift/summary.parquet")
    configfiles, targets = _parse(call)
    assert configfiles == ["config/studies_lifting.yaml", "config/studies_walking.yaml"]
    assert targets == [TARGET, "results/predict/arm2/lift/summary.parquet"]


def test_report_still_runs_twice_with_the_config(run_sh):
    calls = run_sh("--report", "out.html", "--configfile", "config/studies_lifting.yaml", TARGET)
    assert len(calls) == 2
    for call in calls:
        assert _parse(call) == (["config/studies_lifting.yaml"], [TARGET])
    assert "--report" in calls[1] and "out.html" in calls[1]
