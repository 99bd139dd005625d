"""End to end: the demonstration study of config/config.yaml through Snakemake in temporary
copies of the project: outputs and aggregation, reproducibility from scratch, resuming
after an interrupt, and the HTML report.

Helpers here (make_study_project, run_snakemake, assert_same_study_outputs) are also used
by tests/test_slurm_study.py.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.dataset as ds
import pyarrow.parquet as pq
import pytest
import yaml

from predyn.io import read_recording_scalars, read_table
from predyn.studies import load_studies
from predyn.studies.aggregate import RUN_DEPENDENT

from conftest import REPO

# every test runs the study workflow (snakemake subprocesses)
pytestmark = pytest.mark.slow

SNAKEFILE = REPO / "workflow" / "Snakefile"
STUDY = "arm2_lift_demo"
CASE_FILES = ("summary.parquet", "profiles.parquet", "feasible_x.parquet", "recording.rrd")
AGG_FILES = ("summary.parquet", "profiles.parquet", "comparison.parquet")
TARGET = f"results/studies/_aggregate/{STUDY}/comparison.parquet"


def make_study_project(path):
    """A project copy that runs the default config's demonstration study (and nothing
    else of its own); its NLP cache starts empty."""
    path = Path(path)
    (path / "config").mkdir(parents=True)
    for sub in ("models", "tasks"):
        shutil.copytree(REPO / "config" / sub, path / "config" / sub)
    for extra in ("strength", "fatigue", "mocap"):
        if (REPO / "config" / extra).is_dir():
            shutil.copytree(REPO / "config" / extra, path / "config" / extra)
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    cfg["data_dir"] = str(path / "no-data-here")
    cfg["studies"]["run"] = [s for s in cfg["studies"]["run"] if s["name"] == STUDY]
    (path / "config" / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path


def snakemake_cmd(project, *args, profile="none"):
    return [sys.executable, "-m", "snakemake", "--snakefile", str(SNAKEFILE), "--workflow-profile", profile,
            "--directory", str(project), *args]


def run_snakemake(project, *args, profile="none", check=True, timeout=600):
    proc = subprocess.run(snakemake_cmd(project, *args, profile=profile), capture_output=True, text=True, timeout=timeout)
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake failed ({proc.returncode}):\n{proc.stderr[-6000:]}")
    return proc


def study(project):
    cfg = yaml.safe_load((Path(project) / "config" / "config.yaml").read_text())
    return load_studies(cfg["studies"], root=project)[STUDY]


def case_dirs(project):
    return [Path(project) / "results" / "studies" / STUDY / c.path for c in study(project).cases]


def _table_content(path):
    t = pq.read_table(path)
    keep = [c for c in t.column_names if c not in RUN_DEPENDENT]
    return t.select(keep), t.schema.metadata


def assert_same_study_outputs(a, b):
    """Same Parquet content in two projects (all columns except the run-dependent timings
    and cache hits; schema metadata included) and the same recordings by content."""
    pairs = [(d, Path(b) / d.relative_to(a)) for d in case_dirs(a)]
    files = [(da / f, db / f) for da, db in pairs for f in CASE_FILES if f.endswith(".parquet")]
    agg = Path("results") / "studies" / "_aggregate" / STUDY
    files += [(Path(a) / agg / f, Path(b) / agg / f) for f in AGG_FILES]
    for fa, fb in files:
        ta, ma = _table_content(fa)
        tb, mb = _table_content(fb)
        assert ta.schema == tb.schema, fa
        assert ma == mb, f"schema metadata differs: {fa}"
        # NaN equals NaN here (T and iterate_T are NaN where there is no value, issue 9)
        assert ta.to_pandas().equals(tb.to_pandas()), f"content differs: {fa} vs {fb}"
    for da, db in pairs:
        ra = read_recording_scalars(da / "recording.rrd")
        rb = read_recording_scalars(db / "recording.rrd")
        assert ra.equals(rb), da


def stray_temporaries(project):
    return sorted(str(p) for p in (Path(project) / "results").rglob(".*.tmp*"))


@pytest.fixture(scope="module")
def local_run(tmp_path_factory):
    project = make_study_project(tmp_path_factory.mktemp("study_a"))
    t0 = time.perf_counter()
    proc = run_snakemake(project, "--cores", "2", TARGET)
    return project, proc, time.perf_counter() - t0


def test_demo_study_outputs(local_run):
    project, proc, wall = local_run
    s = study(project)
    assert len(s.cases) == 6
    for d in case_dirs(project):
        for f in CASE_FILES:
            assert (d / f).is_file(), d / f
        summ, units, meta = read_table(d / "summary.parquet")
        assert list(summ["stage"]) == ["feasible", "optimal"] and summ["success"].all()
        assert meta["study"] == STUDY and meta["study_case"] == str(d.relative_to(project / "results/studies" / STUDY))
    # the per-case files form a hive dataset (read exactly the declared files)
    files = [str(d / "summary.parquet") for d in case_dirs(project)]
    dset = ds.dataset(files, partitioning="hive", partition_base_dir=str(project / "results/studies" / STUDY))
    t = dset.to_table()
    assert t.num_rows == 12 and {"load_N", "torque_limit_Nm"} <= set(t.column_names)
    # aggregated tables
    agg = project / "results/studies/_aggregate" / STUDY
    comp, cu, _ = read_table(agg / "comparison.parquet")
    assert list(comp["case_path"]) == [c.path for c in s.cases]
    for col in ("load_N", "torque_limit_Nm", "objective", "T", "peak_tau_q1", "peak_tau_q2", "status",
                "status_feasible", "build_s", "solve_s", "timing_cost_ratio", "nlp_cache"):
        assert col in comp.columns, col
    assert cu["peak_tau_q1"] == "N m" and cu["load_N"] == "N" and cu["T"] == "s"
    assert comp["success"].all()
    # torque limits hold (at the constraint points; between them within 1 %); more load costs more
    assert (comp["peak_tau_q1"] <= comp["torque_limit_Nm"] * 1.01).all()
    for tl, g in comp.groupby("torque_limit_Nm"):
        assert g.sort_values("load_N")["objective"].is_monotonic_increasing, tl
    summ, _, _ = read_table(agg / "summary.parquet")
    assert len(summ) == 12 and summ["load_N"].dtype.kind == "i"
    prof, _, _ = read_table(agg / "profiles.parquet")
    assert len(prof) == 6 * 2 * 201
    for f in ("comparison.html",):
        assert (agg / f).stat().st_size > 1000
    for f in ("curves.png", "outcomes.png"):
        assert (project / "results/figures/studies" / STUDY / f).stat().st_size > 10000
    # one solver shape: one case compiles it, cases running meanwhile build in memory
    # ("busy"), the later ones load it ("hit")
    states = list(comp["nlp_cache"])
    if states != ["off"] * len(states):
        assert states.count("miss") == 1 and set(states) <= {"miss", "busy", "hit"} and "hit" in states, states
    assert not stray_temporaries(project)


def test_rerun_from_scratch_is_identical(local_run, tmp_path):
    project, _, _ = local_run
    again = make_study_project(tmp_path / "study_b")
    run_snakemake(again, "--cores", "2", TARGET)
    assert_same_study_outputs(project, again)


def test_report_has_study_figures_with_captions(local_run):
    project, _, _ = local_run
    report = project / "results" / "report.html"
    run_snakemake(project, "--report", str(report), TARGET)
    text = report.read_text(errors="replace")
    for needle in ("outcomes.png", "curves.png", "comparison.html", "Scalar outcomes of study", "Studies"):
        assert needle in text, needle


def _finished_cases(log_text):
    """Wildcards of the study_case jobs Snakemake reported finished, from its log."""
    jobs = {}
    for m in re.finditer(r"rule study_case:.*?jobid: (\d+).*?wildcards: study=([^,\n]+), point=([^\n]+)", log_text, re.S):
        jobs[m.group(1)] = m.group(3).strip()
    done = re.findall(r"Finished jobid: (\d+) \(Rule: study_case\)", log_text)
    return {jobs[j] for j in done if j in jobs}


def test_interrupted_run_resumes_without_recomputing(local_run, tmp_path):
    project = make_study_project(tmp_path / "study_c")
    log = tmp_path / "first.log"
    with open(log, "w") as fh:
        # SIG_DFL for SIGINT in the child: a shell's background job (and so pytest, and
        # any child) starts with SIGINT ignored, and Python then installs no Ctrl-C handler
        proc = subprocess.Popen(snakemake_cmd(project, "--cores", "1", TARGET), stdout=fh, stderr=subprocess.STDOUT,
                                start_new_session=True,
                                preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
        deadline = time.time() + 300
        while time.time() < deadline and proc.poll() is None:
            if re.search(r"Finished jobid: \d+ \(Rule: study_case\)", log.read_text()):
                break
            time.sleep(0.2)
        assert proc.poll() is None, "snakemake finished before it could be interrupted:\n" + log.read_text()[-3000:]
        time.sleep(1.0)  # let the next case start
        # Ctrl-C (snakemake and its running job), again until snakemake reports it, in
        # case one lands before its handler is installed
        for _ in range(25):
            os.killpg(proc.pid, signal.SIGINT)
            try:
                proc.wait(timeout=0.2)
                break
            except subprocess.TimeoutExpired:
                if "Terminating processes on user request" in log.read_text():
                    break
        try:
            proc.wait(timeout=120)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            raise
    assert proc.returncode != 0
    text = log.read_text()
    finished = _finished_cases(text)
    cases = [c.path for c in study(project).cases]
    assert finished and len(finished) < len(cases), text[-3000:]
    base = project / "results" / "studies" / STUDY
    # no partial file where a finished one is expected: every present output is whole
    stamps = {}
    for c in cases:
        for f in CASE_FILES:
            p = base / c / f
            if p.exists():
                if f.endswith(".parquet"):
                    pq.read_table(p)
                else:
                    read_recording_scalars(p)
        if c in finished:
            stamps[c] = {f: (base / c / f).stat().st_mtime_ns for f in CASE_FILES}
    assert not stray_temporaries(project)
    # resume: only the unfinished cases (and the aggregation) run
    res = run_snakemake(project, "--cores", "2", "--rerun-incomplete", TARGET)
    out = res.stdout + res.stderr
    ran = set(re.findall(r"wildcards: study=[^,\n]+, point=([^\n]+)", out))
    ran = {r.strip() for r in ran}
    assert ran == set(cases) - finished, (ran, finished)
    for c, st in stamps.items():
        assert {f: (base / c / f).stat().st_mtime_ns for f in CASE_FILES} == st, c
    assert_same_study_outputs(local_run[0], project)


def _with_table_study(project, text):
    (project / "config" / "studies").mkdir(exist_ok=True)
    (project / "config" / "studies" / "t.csv").write_text(text)
    cfg = yaml.safe_load((project / "config" / "config.yaml").read_text())
    cfg["studies"]["run"] = [s for s in cfg["studies"]["run"] if s["name"] != "from_table"]
    cfg["studies"]["run"].append({"name": "from_table", "task": "config/tasks/arm2_lift.yaml", "case": "lift",
                                  "table": "config/studies/t.csv"})
    (project / "config" / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))


def test_table_study_expands_and_bad_rows_are_named(tmp_path):
    project = make_study_project(tmp_path / "p")
    _with_table_study(project, "load_N,control_points\n5,8\n5,10\n")
    proc = run_snakemake(project, "-n", "results/studies/_aggregate/from_table/comparison.parquet")
    out = proc.stdout + proc.stderr
    assert "results/studies/from_table/load_N=5/control_points=8/summary.parquet" in out
    assert "results/studies/from_table/load_N=5/control_points=10/summary.parquet" in out
    _with_table_study(project, "load_N,torque_limit_Nm\n5,8\n-5,8\n")
    proc = run_snakemake(project, "-n", check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "config/studies/t.csv" in out and "less than the minimum of 0" in out and "line 3, column load_N (file lines from 1, header = line 1)" in out, out[-3000:]
