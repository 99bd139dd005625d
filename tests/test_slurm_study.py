"""The demonstration study through a real single-node SLURM cluster on this machine.

Installs Debian's slurm-wlm and munge if missing (apt-get, needs root; the test is skipped,
saying why, only where that is impossible), starts munged, slurmctld and slurmd with
tools/slurm_local.sh (state in a temporary directory), runs the study with the slurm
profile (workflow/profiles/slurm) in a temporary copy of the project, checks from SLURM
itself (squeue, scontrol, the jobcomp log, the per-job logs) that every job ran as a SLURM
job with the profile's resources, compares the outputs with a local run, and stops the
daemons it started by their PIDs.
"""

from __future__ import annotations

import fcntl
import os
import re
import shutil
import subprocess
import time

import pytest

from conftest import REPO
from test_studies_workflow import TARGET, assert_same_study_outputs, make_study_project, run_snakemake

# a SLURM cluster and a study run through it
pytestmark = pytest.mark.slow

SLURM_LOCAL = REPO / "tools" / "slurm_local.sh"
PROFILE = REPO / "workflow" / "profiles" / "slurm"
TOOLS = ("slurmctld", "slurmd", "munged", "sbatch", "srun", "squeue", "scontrol")
LOCK = "/tmp/predyn-slurm-test.lock"  # one test cluster at a time on this machine


def _install_or_skip():
    if all(shutil.which(t) for t in TOOLS):
        return
    if os.geteuid() != 0:
        pytest.skip("SLURM cannot be installed here: slurm-wlm/munge are missing and installing them needs root (apt-get)")
    if not shutil.which("apt-get"):
        pytest.skip("SLURM cannot be installed here: slurm-wlm/munge are missing and there is no apt-get")
    res = subprocess.run([str(SLURM_LOCAL), "install"], capture_output=True, text=True, timeout=900)
    if res.returncode != 0 or not all(shutil.which(t) for t in TOOLS):
        pytest.skip(f"SLURM cannot be installed here: apt-get install slurm-wlm munge failed: {res.stderr.strip()[-800:]}")


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    _install_or_skip()
    if os.geteuid() != 0:
        pytest.skip("SLURM is installed but a local cluster needs root (slurmd runs as root)")
    lock = open(LOCK, "a+")
    fcntl.flock(lock, fcntl.LOCK_EX)
    state = tmp_path_factory.mktemp("slurm_state")
    res = subprocess.run([str(SLURM_LOCAL), "start", str(state)], capture_output=True, text=True, timeout=120)
    pids = {d: int((state / f"{d}.pid").read_text()) for d in ("munged", "slurmctld", "slurmd") if (state / f"{d}.pid").is_file()}
    try:
        if res.returncode != 0:
            logs = "\n".join(f"--- {p.name}\n{p.read_text()[-1500:]}" for p in state.glob("*.log"))
            pytest.fail(f"local SLURM did not start:\n{res.stderr}\n{logs}")
        assert {"slurmctld", "slurmd"} <= set(pids)
        yield state, pids
    finally:
        subprocess.run([str(SLURM_LOCAL), "stop", str(state)], capture_output=True, text=True, timeout=120)
        for _ in range(100):
            if not any(_alive(p) for p in pids.values()):
                break
            time.sleep(0.1)
        lock.close()
    assert not [d for d, p in pids.items() if _alive(p)], "daemons still running after stop"


def test_demo_study_runs_as_slurm_jobs_and_matches_local(cluster, tmp_path):
    state, pids = cluster
    project = make_study_project(tmp_path / "on_slurm")
    proc = run_snakemake(project, "--slurm-keep-successful-logs", TARGET, profile=str(PROFILE), timeout=900)
    out = proc.stdout + proc.stderr
    submitted = dict(re.findall(r"Job (\d+) has been submitted with SLURM jobid (\d+)", out))
    ids = sorted(submitted.values(), key=int)
    assert len(ids) == 7, out[-4000:]  # 6 cases + the aggregation

    # squeue still lists finished jobs (MinJobAge = 600 s): all COMPLETED, under this run's name
    sq = subprocess.run(["squeue", "--states=all", "--noheader", "--format=%i|%T|%j", "--jobs", ",".join(ids)],
                        capture_output=True, text=True, check=True).stdout
    rows = {line.split("|")[0]: line.split("|")[1:] for line in sq.split()}
    assert set(rows) == set(ids), sq
    assert {r[0] for r in rows.values()} == {"COMPLETED"}, sq
    run_id = re.search(r"SLURM run ID: (\S+)", out).group(1)
    assert {r[1] for r in rows.values()} == {run_id}

    # scontrol: exit code, working directory, and the profile's per-rule resources
    rules = {}
    for i in ids:
        info = subprocess.run(["scontrol", "show", "job", i], capture_output=True, text=True, check=True).stdout
        assert "JobState=COMPLETED" in info and "ExitCode=0:0" in info, info
        assert f"WorkDir={project}" in info, info
        rule = re.search(r"Comment=rule_(\w+?)_wildcards", info) or re.search(r"Comment=rule_(\w+)", info)
        rules[i] = rule.group(1) if rule else ""
        if rules[i] == "study_case":
            assert "MinMemoryNode=1500M" in info and "TimeLimit=00:15:00" in info, info
    assert sorted(rules.values()) == ["study_aggregate"] + ["study_case"] * 6, rules

    # slurmctld's job completion log and the executor's per-job logs
    jobcomp = (state / "jobcomp.log").read_text()
    for i in ids:
        assert re.search(rf"JobId={i} .*JobState=COMPLETED", jobcomp), jobcomp[-2000:]
    logs = {p.stem: p for p in (project / ".snakemake" / "slurm_logs").rglob("*.log")}
    for i in ids:
        assert i in logs, sorted(logs)
        text = logs[i].read_text()
        assert "Finished jobid: 0" in text or "steps (100%) done" in text, text[-2000:]

    # the same study run locally gives the same tables and recordings
    local = make_study_project(tmp_path / "local")
    run_snakemake(local, "--cores", "2", TARGET)
    assert_same_study_outputs(local, project)
