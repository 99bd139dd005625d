"""Whole-body walking step: build and both stages per case and variant.

    .venv/bin/python benchmarks/bench_walking.py [--cases step] [--variants default,...] [--repeats 1]

Variants (over the task file's settings):
  default           the task as configured (spatial RNEA, frozen DOFs as constants,
                    limited-memory feasibility stage, exact-Hessian optimal stage)
  exact_feasible    exact Hessian in the feasibility stage too
  limited_memory    limited-memory Hessian in both stages
  frozen_as_bounds  the 17 frozen DOFs as variables with equal bounds
  lagrangian        the recursive Lagrangian inverse dynamics instead of the spatial RNEA
  compiled          node Jacobians and Hessians compiled with tcc
  constraint_grid   torque limits, ZMP and friction on the constraint grid, 2 Gauss points
  mumps_default_order  MUMPS's own choice of ordering instead of METIS
The old MX/SX `Problem` path (expanded SX, MX autodiff) is not run: at walking size its
build was killed at 16 GB after 209 s (PERFORMANCE.md, walking-size proxy).
Prints a table and writes results/benchmarks/walking.parquet (one row per case and
variant; wall_s = build + both solves, one process, OPENBLAS_NUM_THREADS=1 recommended).
"""

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from predyn.io import write_table  # noqa: E402
from predyn.tasks.wholebody import build_wholebody_case, load_wholebody_task  # noqa: E402
from predyn.tasks.wholebody_run import evaluate_grid, solve_stages, zmp_checks  # noqa: E402

VARIANTS = {
    "default": {},
    "exact_feasible": {"ipopt_feasible": {"hessian_approximation": "exact"}},
    "limited_memory": {"ipopt_optimal": {"hessian_approximation": "limited-memory"}},
    "frozen_as_bounds": {"frozen_as_bounds": True},
    "lagrangian": {"dynamics": "lagrangian"},
    "compiled": {"transcription": {"compile": "tcc"}},  # Jacobians and Hessians compiled with tcc
    # the dynamics' path terms on the constraint grid (3 points per phase, the knots and
    # phase bounds) instead of the quadrature points: the ZMP then leaves the polygon
    # between them
    "constraint_grid": {"transcription": {"dynamic_constraints": "grid", "gauss": 2}},
    "mumps_default_order": {"ipopt": {"mumps_pivot_order": 7}},  # MUMPS chooses its ordering
}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--task", default=str(REPO / "config" / "tasks" / "walking.yaml"))
    ap.add_argument("--cases", default="step")
    ap.add_argument("--variants", default=",".join(VARIANTS))
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--data-dir", default=str(REPO.parent / "shared" / "data"))
    args = ap.parse_args()
    task = load_wholebody_task(args.task)
    data_dir = args.data_dir if Path(args.data_dir).is_dir() else None
    rows = []
    for case in args.cases.split(","):
        for variant in args.variants.split(","):
            for rep in range(args.repeats):
                t0 = time.perf_counter()
                setup = build_wholebody_case(task, case, root=REPO, overrides=VARIANTS[variant], data_dir=data_dir)
                stages = solve_stages(setup)
                wall = time.perf_counter() - t0
                st = dict(stages)
                # the answer's check on the output grid (not timed): ZMP inside its polygon
                zmp = zmp_checks(evaluate_grid(setup, st["optimal"]["x"], st["optimal"]["p"], 101))
                row = {"case": case, "variant": variant, "repeat": rep, "n_variables": setup.nlp.n_variables,
                       "n_constraints": setup.nlp.n_constraints, "build_s": setup.build_s,
                       "solve_s": st["feasible"]["solve_s"] + st["optimal"]["solve_s"],
                       "feasible_solve_s": st["feasible"]["solve_s"], "optimal_solve_s": st["optimal"]["solve_s"],
                       "iterations": st["feasible"]["iterations"] + st["optimal"]["iterations"],
                       "feasible_iterations": st["feasible"]["iterations"], "optimal_iterations": st["optimal"]["iterations"],
                       "status": st["optimal"]["status"], "feasible_status": st["feasible"]["status"],
                       "objective": st["optimal"]["objective"], "wall_s": wall,
                       "zmp_inside_share": zmp["zmp_inside_share"]}
                rows.append(row)
                print(f"{case:10} {variant:17} {row['n_variables']:5d} var {row['n_constraints']:5d} con  build {row['build_s']:6.1f} s  "
                      f"solve {row['solve_s']:6.1f} s ({row['feasible_iterations']}+{row['optimal_iterations']} it)  "
                      f"wall {wall:6.1f} s  J {row['objective']:.4g}  ZMP inside {row['zmp_inside_share']:.0%}  {row['status']}", flush=True)
    df = pd.DataFrame(rows)
    med = df.groupby(["case", "variant"], sort=False).median(numeric_only=True).reset_index()
    base = med[med.variant == "default"].set_index("case")["wall_s"]
    med["wall_ratio_to_default"] = [w / base.get(c, np.nan) for c, w in zip(med["case"], med["wall_s"])]
    print(med[["case", "variant", "build_s", "solve_s", "iterations", "wall_s", "wall_ratio_to_default", "zmp_inside_share"]].to_string(index=False))
    out = REPO / "results" / "benchmarks" / "walking.parquet"
    out.parent.mkdir(parents=True, exist_ok=True)
    units = {"build_s": "s", "solve_s": "s", "feasible_solve_s": "s", "optimal_solve_s": "s", "wall_s": "s", "objective": "s", "zmp_inside_share": ""}
    write_table(out, df, units, {"benchmark": "walking", "cpu_count": os.cpu_count(), "openblas_threads": os.environ.get("OPENBLAS_NUM_THREADS", "")})
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
