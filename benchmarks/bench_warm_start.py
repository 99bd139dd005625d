"""Warm starts of the optimal stage after a change of cost weights (what an identification's
inner solves and a Pareto sweep do): from the previous optimum alone (primal: IPOPT
initialises the multipliers itself) against the optimum with its multipliers (primal-dual:
predyn.tasks.wholebody_run.WARM_START_IPOPT), on a lifting case.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_warm_start.py [--case box_9kg] [--moves 1.05,1.3,2] [--out f]

The case is solved once from its initial guess; then, for each move m, the first cost
weight is multiplied by m and the second divided by it, and the optimal stage is run from
the optimum both ways (the normalisation of the first solve kept). Prints a table and writes
results/benchmarks/warm_start.parquet (case, move, start, iterations, wall_s, objective,
status, ratio_iterations, ratio_wall): ratios primal-dual / primal of the same move.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import pandas as pd
from bench_table import report

from predyn.tasks.lifting import build_lifting_case, load_lifting_task
from predyn.tasks.named import named_trajectory
from predyn.tasks.wholebody_run import cost_scales, normalises_objectives, solve_stages

ROOT = Path(__file__).resolve().parents[1]
TASK = ROOT / "config" / "tasks" / "lifting.yaml"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="box_9kg")
    ap.add_argument("--moves", default="1.05,1.3,2")
    ap.add_argument("--out", default=str(ROOT / "results" / "benchmarks" / "warm_start.parquet"))
    a = ap.parse_args(argv)
    setup = build_lifting_case(load_lifting_task(TASK), a.case, root=ROOT)
    first = dict(solve_stages(setup))
    feas, opt = first["feasible"], first["optimal"]
    if not opt["success"]:
        raise SystemExit(f"{a.case}: the first solve failed ({opt['status']})")
    P = setup.params
    weights = [e[0] for e in P.entries if e[0].startswith("cost_weight:")][:2]
    base = cost_scales(setup, feas["x"]) if normalises_objectives(setup.case) else {}
    print(f"[bench] {a.case}: first solve {feas['iterations']}+{opt['iterations']} iterations, J {opt['objective']:.6f}; "
          f"moving {weights[0]} up and {weights[1]} down", flush=True)
    rows = []
    for move in (float(m) for m in a.moves.split(",")):
        params = dict(base)
        for name, f in zip(weights, (move, 1.0 / move)):
            params[name] = f * float(opt["p"][P.slice(name)][0])
        for start, named in (("primal", named_trajectory(setup, opt["x"])), ("primal-dual", named_trajectory(setup, opt["x"], opt))):
            t0 = time.perf_counter()
            o = dict(solve_stages(setup, params, start=named))["optimal"]
            rows.append({"case": a.case, "move": move, "start": start, "iterations": int(o["iterations"]),
                         "wall_s": time.perf_counter() - t0, "objective": float(o["objective"]), "status": str(o["status"])})
            print(f"[bench] move {move:g}, {start}: {o['iterations']} its, {rows[-1]['wall_s']:.1f} s, J {o['objective']:.8f}", flush=True)
    df = pd.DataFrame(rows)
    ref = df[df.start == "primal"].set_index("move")
    df["ratio_iterations"] = df.iterations / df.move.map(ref.iterations)
    df["ratio_wall"] = df.wall_s / df.move.map(ref.wall_s)
    report(df, a.out)


if __name__ == "__main__":
    main()
