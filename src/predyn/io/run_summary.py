"""The end-of-run summary of the prediction stages that did not succeed.

Every workflow run ends (workflow/Snakefile, `onsuccess:` and `onerror:`) with one screen
that lists each stage of this run's predictions with `success = false` in its
`summary.parquet` (results/predict/<task>/<case>/ and results/studies/<study>/<point>/):
task, case, stage, status, what it means, and the log to read. The stages are those of the
run's jobs (the DAG: every job the targets need, run now or up to date from an earlier run),
so a case that failed before is listed again as long as its files stand. A run with nothing
to do ends before Snakemake's hooks; `python -m predyn.io.run_summary [results]` lists the
stages of every summary under results/ that did not succeed.

What a status means (KIND):

- "infeasible": IPOPT found no point that satisfies the constraints
  (Infeasible_Problem_Detected), or the optimal stage was skipped because the feasibility
  stage found that. An answer: the person cannot do the task as posed (not an error).
- "failed": the solver stopped without an answer (Maximum_Iterations_Exceeded,
  Restoration_Failed, ...). The last iterate is kept for diagnosis only.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pandas as pd

__all__ = ["INFEASIBLE", "FAILED", "kind", "not_succeeded", "format_summary", "report_run", "dag_jobs", "scan_results", "main"]

INFEASIBLE, FAILED = "infeasible", "failed"
#: IPOPT return statuses that are an answer: no motion satisfies the constraints
INFEASIBLE_STATUSES = ("Infeasible_Problem_Detected",)
KIND_TEXT = {INFEASIBLE: "infeasible (an answer: no motion meets the constraints)",
             FAILED: "failed (no answer: solver stopped)"}
MAX_ROWS = 15
SUMMARY_NAME = "summary.parquet"


def kind(status):
    """INFEASIBLE or FAILED for the status of a stage that did not succeed."""
    s = str(status)
    return INFEASIBLE if any(k in s for k in INFEASIBLE_STATUSES) else FAILED


def _task_case(path):
    """(task, case) from a summary's path: results/predict/<task>/<case>/summary.parquet, or
    results/studies/<study>/<p1>=<v1>/.../summary.parquet -> (<study>, <p1>=<v1>/...)."""
    parts = Path(path).parts
    for anchor in ("predict", "studies"):
        if anchor in parts:
            i = len(parts) - 1 - parts[::-1].index(anchor)
            rest = parts[i + 1:-1]
            if rest:
                return rest[0], "/".join(rest[1:]) or "-"
    return Path(path).parent.parent.name, Path(path).parent.name


def _log_for(stage, logs):
    """The log of a stage among a case's logs: the one named <stage>.log, else the case's
    single log (whole-body and study jobs log both stages in one file)."""
    logs = sorted({str(p) for p in logs})
    named = [p for p in logs if Path(p).stem == str(stage)]
    return (named or logs or [""])[0]


def not_succeeded(summaries):
    """The stages that did not succeed. summaries: {path of a summary.parquet: [log paths
    of the jobs that wrote the case's files]}; absent or unreadable files and tables without
    a `success` column are passed over. Returns a DataFrame (task, case, stage, status,
    kind, log, summary), in the order given, and the number of stages read."""
    rows, n = [], 0
    for path, logs in summaries.items():
        p = Path(path)
        if not p.is_file():
            continue
        try:
            df = pd.read_parquet(p)
        except Exception:  # noqa: BLE001 - a summary being rewritten or broken is not this report's business
            continue
        if "success" not in df.columns:
            continue
        n += len(df)
        task, case = _task_case(p)
        for i, r in df.iterrows():
            if bool(r["success"]):
                continue
            stage = str(r.get("stage", i))
            status = str(r.get("status", ""))
            rows.append({"task": task, "case": case, "stage": stage, "status": status, "kind": kind(status),
                         "log": _log_for(stage, logs), "summary": str(p)})
    cols = ["task", "case", "stage", "status", "kind", "log", "summary"]
    return pd.DataFrame(rows, columns=cols), n


def _clip(s, n):
    s = str(s)
    return s if len(s) <= n else s[: n - 3] + "..."


def format_summary(bad, n_stages, max_rows=MAX_ROWS):
    """The one-screen text: a headline, then one line per stage (at most max_rows)."""
    if n_stages == 0:
        return "[predyn] run summary: no prediction stages in this run's targets"
    if bad.empty:
        return f"[predyn] run summary: all {n_stages} prediction stages of this run's targets succeeded"
    n_inf = int((bad["kind"] == INFEASIBLE).sum())
    n_fail = len(bad) - n_inf
    head = (f"[predyn] run summary: {len(bad)} of {n_stages} prediction stages did not succeed: "
            f"{n_inf} infeasible (an answer: no motion meets the constraints), "
            f"{n_fail} failed (no answer: the solver stopped)")
    tab = pd.DataFrame({"task": bad["task"].map(lambda s: _clip(s, 20)), "case": bad["case"].map(lambda s: _clip(s, 32)),
                        "stage": bad["stage"], "status": bad["status"].map(lambda s: _clip(s, 64)),
                        "kind": bad["kind"], "log": bad["log"]})
    lines = [head]
    shown = tab.head(max_rows)
    widths = {c: max(len(c), *(len(str(v)) for v in shown[c])) for c in shown.columns}
    fmt = lambda vals: "  " + "  ".join(str(v).ljust(widths[c]) for c, v in zip(shown.columns, vals)).rstrip()  # noqa: E731
    lines.append(fmt(shown.columns))
    lines += [fmt(r) for r in shown.itertuples(index=False)]
    if len(tab) > max_rows:
        lines.append(f"  ... and {len(tab) - max_rows} more (each case's summary.parquet: columns success, status)")
    lines.append("  infeasible = the task as posed cannot be done (not an error); failed = read the log")
    return "\n".join(lines)


def dag_jobs(dag):
    """[(outputs, logs)] of every job of a Snakemake DAG (workflow.dag), as strings."""
    if dag is None:
        return []
    return [([str(f) for f in job.output], [str(f) for f in job.log]) for job in dag.jobs]


def report_run(jobs, file=None, max_rows=MAX_ROWS):
    """Print the run summary of `jobs` ([(outputs, logs)], e.g. dag_jobs(workflow.dag)) on
    `file` (stderr). The summaries are the jobs' outputs named summary.parquet under
    results/predict/ or results/studies/; a case's logs are those of every job writing into
    its directory. Returns the DataFrame of the stages that did not succeed."""
    logs_by_dir = {}
    for outputs, logs in jobs:
        for o in outputs:
            logs_by_dir.setdefault(str(Path(o).parent), set()).update(logs)
    summaries = {}
    for outputs, _ in jobs:
        for o in outputs:
            p = Path(o)
            if p.name == SUMMARY_NAME and ("predict" in p.parts or "studies" in p.parts) and "_aggregate" not in p.parts:
                summaries[str(p)] = sorted(logs_by_dir.get(str(p.parent), ()))
    bad, n = not_succeeded(dict(sorted(summaries.items())))
    print(format_summary(bad, n, max_rows), file=file or sys.stderr)
    return bad


def scan_results(results="results"):
    """[(outputs, logs)] for every case summary under `results` (predict/<task>/<case>/ and
    studies/<study>/<point>/), the logs found under results/logs/ for the same folder
    (<dir>/*.log and <dir>.log), as report_run takes them."""
    root = Path(results)
    jobs = []
    for sub in ("predict", "studies"):
        for p in sorted((root / sub).rglob(SUMMARY_NAME)):
            rel = p.parent.relative_to(root)
            if "_aggregate" in rel.parts:
                continue
            logdir = root / "logs" / rel
            logs = sorted(str(q) for q in logdir.glob("*.log")) if logdir.is_dir() else []
            if logdir.with_suffix(".log").is_file():
                logs.append(str(logdir.with_suffix(".log")))
            jobs.append(([str(p)], logs))
    return jobs


def main(argv=None):
    """`python -m predyn.io.run_summary [results]`: the summary of every case under results/.
    Exit status 0 (a stage that did not succeed is a result, not an error of this command)."""
    args = sys.argv[1:] if argv is None else list(argv)
    report_run(scan_results(args[0] if args else "results"), file=sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main())
