"""Wall time of the benchmark solves: build, feasible and optimal stages (median of 5).

The cases are built on the assembled per-node NLP, the one engine (the MX build it was
compared with here is now the tests' oracle, tests/mx_problem.py).

    .venv/bin/python benchmarks/bench_predict.py [--repeats 5]

Prints a table and writes results/benchmarks/predict.parquet.
"""

import argparse
import statistics
import sys
import time
from pathlib import Path

import pandas as pd

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from predyn.io import write_table  # noqa: E402
from predyn.tasks import build_case, load_task  # noqa: E402
from predyn.tasks.run import run_feasible, run_optimal  # noqa: E402

CASES = [("pendulum.yaml", c) for c in ("case1_effort", "case1_minmax", "case1_mintime", "case1_constant", "case2_effort",
                                          "case2_minmax", "case3_effort", "case3_minmax", "case4_effort", "case4_minmax")]
CASES += [("arm2_time_optimal.yaml", "time_optimal"), ("arm2_lift.yaml", "lift")]
VARIANT = "assembled per-node NLP (task files)"  # the one engine


def one(spec, case):
    t0 = time.perf_counter()
    setup = build_case(spec, case, root=REPO)
    build = time.perf_counter() - t0
    first, r1 = run_feasible(setup)
    sol, r2 = run_optimal(setup, first.x_flat, first.success, first.status)
    return {"build_s": build, "feasible_solve_s": r1["solve_s"], "optimal_solve_s": r2["solve_s"],
            "feasible_iterations": r1["iterations"], "optimal_iterations": r2["iterations"],
            "T": r2["T"], "objective": r2["objective"], "status": r2["status"], "total_s": time.perf_counter() - t0}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    rows = []
    for fname, case in CASES:
        spec = load_task(REPO / "config" / "tasks" / fname)
        runs = [one(spec, case) for _ in range(args.repeats)]
        med = {k: statistics.median(r[k] for r in runs) for k in ("build_s", "feasible_solve_s", "optimal_solve_s", "total_s")}
        last = runs[-1]
        rows.append({"task": spec.name, "case": case, "variant": VARIANT, "repeats": args.repeats, **med,
                     "solver_s": med["feasible_solve_s"] + med["optimal_solve_s"],
                     "feasible_iterations": last["feasible_iterations"], "optimal_iterations": last["optimal_iterations"],
                     "T": last["T"], "objective": last["objective"], "status": last["status"]})
        r = rows[-1]
        print(f"{spec.name:9s} {case:15s} {VARIANT:36s} build {r['build_s']:.3f} s  solver {r['solver_s']:.3f} s  "
              f"total {r['total_s']:.3f} s  it {r['feasible_iterations']}+{r['optimal_iterations']}  T {r['T']:.4f}  {r['status']}", flush=True)
    df = pd.DataFrame(rows)
    out = REPO / "results" / "benchmarks" / "predict.parquet"
    out.parent.mkdir(parents=True, exist_ok=True)
    units = {"build_s": "s", "feasible_solve_s": "s", "optimal_solve_s": "s", "total_s": "s", "solver_s": "s", "T": "s", "objective": ""}
    write_table(out, df, units, {"benchmark": "predict", "statistic": f"median of {args.repeats}"})
    with pd.option_context("display.width", 200, "display.max_columns", 20):
        print(df[["task", "case", "variant", "build_s", "solver_s", "total_s", "feasible_iterations", "optimal_iterations", "T"]].to_string(index=False))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
