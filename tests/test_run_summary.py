"""The end-of-run summary of the prediction stages that did not succeed
(predyn.io.run_summary; workflow/Snakefile onsuccess/onerror), on tmp summaries."""

import pandas as pd
import pytest

from predyn.io import run_summary as rs


def _summary(path, rows):
    path.parent.mkdir(parents=True, exist_ok=True)
    pd.DataFrame(rows, columns=["stage", "status", "success", "T"]).to_parquet(path)
    return str(path)


@pytest.fixture
def run(tmp_path):
    """Four cases as a run's jobs: one fine, one infeasible (optimal skipped), one that ran
    out of iterations, a study point whose optimal stage failed; plus an aggregate and a
    table without a success column, which the summary passes over."""
    r = tmp_path / "results"
    ok = _summary(r / "predict/arm2/lift/summary.parquet", [("feasible", "Solve_Succeeded", True, 1.0),
                                                             ("optimal", "Solve_Succeeded", True, 1.0)])
    inf = _summary(r / "predict/lifting/heavy/summary.parquet",
                   [("feasible", "Infeasible_Problem_Detected", False, float("nan")),
                    ("optimal", "skipped: feasibility stage failed (Infeasible_Problem_Detected)", False, float("nan"))])
    mx = _summary(r / "predict/walking/stride/summary.parquet", [("feasible", "Solve_Succeeded", True, 1.1),
                                                                 ("optimal", "Maximum_Iterations_Exceeded", False, float("nan"))])
    st = _summary(r / "studies/walking_backpack/backpack_lb=80/summary.parquet",
                  [("feasible", "Solve_Succeeded", True, 0.5), ("optimal", "Restoration_Failed", False, float("nan"))])
    agg = _summary(r / "studies/_aggregate/walking_backpack/summary.parquet", [("optimal", "x", False, 0.0)])
    other = r / "predict/pendulum/errors.parquet"
    other.parent.mkdir(parents=True)
    pd.DataFrame({"case": ["a"], "error": [0.1]}).to_parquet(other)
    L = lambda p: str(r / "logs" / p)  # noqa: E731
    jobs = [
        ([str(r / "predict/arm2/lift/feasible_x.parquet"), str(r / "predict/arm2/lift/feasible_summary.parquet")],
         [L("predict/arm2/lift/feasible.log")]),
        ([ok, str(r / "predict/arm2/lift/profiles.parquet")], [L("predict/arm2/lift/optimal.log")]),
        ([str(r / "predict/lifting/heavy/feasible_summary.parquet")], [L("predict/lifting/heavy/feasible.log")]),
        ([inf], [L("predict/lifting/heavy/optimal.log")]),
        ([mx, str(r / "predict/walking/stride/grf.parquet")], [L("predict/walking/stride/wholebody.log")]),
        ([st], [L("studies/walking_backpack/backpack_lb=80.log")]),
        ([agg], [L("studies/walking_backpack/aggregate.log")]),
        ([str(other)], []),
    ]
    return r, jobs


def test_the_stages_that_did_not_succeed_with_kind_and_log(run, capsys):
    r, jobs = run
    bad = rs.report_run(jobs)
    got = bad[["task", "case", "stage", "status", "kind"]].values.tolist()
    assert got == [
        ["lifting", "heavy", "feasible", "Infeasible_Problem_Detected", "infeasible"],
        ["lifting", "heavy", "optimal", "skipped: feasibility stage failed (Infeasible_Problem_Detected)", "infeasible"],
        ["walking", "stride", "optimal", "Maximum_Iterations_Exceeded", "failed"],
        ["walking_backpack", "backpack_lb=80", "optimal", "Restoration_Failed", "failed"],
    ]
    # the stage's own log where there is one per stage, else the case's single log
    assert bad["log"].tolist() == [str(r / "logs/predict/lifting/heavy/feasible.log"),
                                   str(r / "logs/predict/lifting/heavy/optimal.log"),
                                   str(r / "logs/predict/walking/stride/wholebody.log"),
                                   str(r / "logs/studies/walking_backpack/backpack_lb=80.log")]
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert lines[0] == ("[predyn] run summary: 4 of 8 prediction stages did not succeed: 2 infeasible (an answer: no "
                        "motion meets the constraints), 2 failed (no answer: the solver stopped)")
    assert lines[1].split() == ["task", "case", "stage", "status", "kind", "log"]
    assert "Maximum_Iterations_Exceeded" in lines[4] and lines[4].rstrip().endswith("predict/walking/stride/wholebody.log")
    assert "arm2" not in err and "_aggregate" not in err
    assert len(lines) == 7  # headline, header, 4 stages, the legend: one screen


def test_all_succeeded_and_nothing_to_report(tmp_path):
    ok = _summary(tmp_path / "results/predict/arm2/lift/summary.parquet", [("feasible", "Solve_Succeeded", True, 1.0),
                                                                           ("optimal", "Solve_Succeeded", True, 1.0)])
    bad, n = rs.not_succeeded({ok: []})
    assert bad.empty and n == 2
    assert rs.format_summary(bad, n) == "[predyn] run summary: all 2 prediction stages of this run's targets succeeded"
    # a summary that was not written (the job failed before it) is passed over
    bad, n = rs.not_succeeded({str(tmp_path / "results/predict/x/y/summary.parquet"): []})
    assert bad.empty and n == 0
    assert "no prediction stages" in rs.format_summary(bad, n)


def test_kind():
    assert rs.kind("Infeasible_Problem_Detected") == rs.INFEASIBLE
    assert rs.kind("skipped: feasibility stage failed (Infeasible_Problem_Detected)") == rs.INFEASIBLE
    for s in ("Maximum_Iterations_Exceeded", "Restoration_Failed", "skipped: feasibility stage failed (Maximum_Iterations_Exceeded)"):
        assert rs.kind(s) == rs.FAILED


def test_more_than_a_screen_is_cut(tmp_path):
    summaries = {_summary(tmp_path / f"results/studies/s/load_N={k}/summary.parquet",
                          [("optimal", "Maximum_Iterations_Exceeded", False, 0.0)]): [] for k in range(40)}
    bad, n = rs.not_succeeded(summaries)
    text = rs.format_summary(bad, n, max_rows=15)
    assert len(text.splitlines()) == 1 + 1 + 15 + 1 + 1
    assert "... and 25 more" in text


def test_scan_results_finds_the_logs(run, capsys):
    r, _ = run
    for p in ("predict/lifting/heavy/feasible.log", "predict/lifting/heavy/optimal.log",
              "predict/walking/stride/wholebody.log", "studies/walking_backpack/backpack_lb=80.log"):
        (r / "logs" / p).parent.mkdir(parents=True, exist_ok=True)
        (r / "logs" / p).write_text("log\n")
    assert rs.main([str(r)]) == 0
    out = capsys.readouterr().out
    assert "4 of 8 prediction stages did not succeed" in out
    assert str(r / "logs/predict/lifting/heavy/feasible.log") in out
    assert str(r / "logs/studies/walking_backpack/backpack_lb=80.log") in out
