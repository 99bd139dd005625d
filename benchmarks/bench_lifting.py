"""Cost of the box-lifting prediction (issue 11): build and both stages of the default case
(`box_9kg`) and of variants, and a Pareto point after the first (the weights are NLP
parameters: no rebuild, warm started from its neighbour's optimum).

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_lifting.py [--repeats N] [--variants a,b] [--cases a,b] [--out f]

Prints a table and writes results/benchmarks/lifting.parquet (case, variant, n_variables,
n_constraints, build_s, solve_s, iterations, status, wall_s, ratio). Medians over the
repeats; `ratio` is wall_s against the default variant of the same run.
"""

from __future__ import annotations

import argparse
import functools
import statistics
import time
from pathlib import Path

import pandas as pd
from bench_table import report

from predyn.predict.assembled import AssembledNLP
from predyn.schemas import read_yaml
from predyn.tasks.lifting import build_lifting_case, load_lifting_task
from predyn.tasks.named import named_trajectory
from predyn.tasks.wholebody_run import cost_scales, solve_stages

ROOT = Path(__file__).resolve().parents[1]
TASK = ROOT / "config" / "tasks" / "lifting.yaml"

VARIANTS = {
    "default": {},
    "exact_cost_hessian": {"transcription": {"cost_hessian": "exact"}},
    "dynamics_at_quadrature": {"transcription": {"dynamic_constraints": "quadrature"}},
    "virtual_machine": {"transcription": {"compile": "none"}},  # Jacobians and Hessians not compiled
    # the inverse dynamics' Jacobian and Hessian with gcc -O1, the rest with tcc (walking's
    # setting; the first run compiles into the persistent cache)
    "compile_gcc": {"transcription": {"compile": "gcc"}},
    "hessian_ad": {},  # engine option, ENGINE below
    "mumps_pivtol": {"ipopt": {"mumps_pivtol": 1.0e-8}},  # MUMPS pivot tolerance 1e-8 (IPOPT's default 1e-6)
    # the optimal stage's IPOPT options, one change each (issue 19: fewer iterations)
    # (the engine's default is mu_strategy adaptive with the quality-function oracle)
    "mu_monotone": {"ipopt_optimal": {"mu_strategy": "monotone"}},
    "mu_oracle_loqo": {"ipopt_optimal": {"mu_oracle": "loqo"}},
    "mu_init_1e-2": {"ipopt_optimal": {"mu_init": 1.0e-2}},
    "mu_init_1e-4": {"ipopt_optimal": {"mu_init": 1.0e-4}},
    "nlp_scaling_none": {"ipopt_optimal": {"nlp_scaling_method": "none"}},
    "jacobi_scaling_off": {"transcription": {"scaling": "none"}},  # the per-variable scaling of solve_stages off
    "acceptable_obj_1e-5": {"ipopt_optimal": {"acceptable_obj_change_tol": 1.0e-5}},
    "no_perturb_always_cd": {"ipopt_optimal": {"perturb_always_cd": "no"}},
}
# the torque limits at every constraint point (the task's default before issue 19's
# change to the knots: 1270 rows instead of 829)
_TASK_TERMS = read_yaml(TASK)["terms"]
VARIANTS["torque_limits_everywhere"] = {"terms": [{k: v for k, v in t.items() if k != "grid"} if t["type"] == "joint_torques" and t["mode"] == "path"
                                                  else t for t in _TASK_TERMS]}
# AssembledNLP options of a variant the lifting task file does not set: node Hessians by
# AD of the whole node function (before issue 19) instead of the chain rule through the
# inverse dynamics
ENGINE = {"hessian_ad": {"hessian": "ad"}}


def run_case(task, variant, overrides, case="box_9kg"):
    t0, c0 = time.perf_counter(), time.process_time()
    init = AssembledNLP.__init__
    if variant in ENGINE:
        AssembledNLP.__init__ = functools.partialmethod(init, **ENGINE[variant])
    try:
        setup = build_lifting_case(task, case, root=ROOT, overrides=overrides)
    finally:
        AssembledNLP.__init__ = init
    stages = solve_stages(setup)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    st = dict(stages)
    ok = all(r["success"] for _, r in stages)
    return setup, stages, {
        "case": case, "variant": variant, "n_variables": setup.nlp.n_variables, "n_constraints": setup.nlp.n_constraints,
        "build_s": setup.build_s, "solve_s": st["feasible"]["solve_s"] + st["optimal"]["solve_s"],
        "iterations": f"{st['feasible']['iterations']}+{st['optimal']['iterations']}",
        "status": st["optimal"]["status"] if ok else f"{st['feasible']['status']} / {st['optimal']['status']}", "wall_s": wall,
        "cpu_s": cpu, "objective": st["optimal"]["objective"],
        "optimal_t_hess_l_s": st["optimal"].get("timing", {}).get("t_hess_l_s", float("nan"))}


def pareto_point(setup, stages, w1=0.2):
    """The next point of the front: same build and normalisation, warm started from the
    default case's optimum; wall time against its own solve time."""
    st = dict(stages)
    params = cost_scales(setup, st["feasible"]["x"])
    start = named_trajectory(setup, st["optimal"]["x"])
    t0 = time.perf_counter()
    out = solve_stages(setup, {**params, "cost_weight:effort": w1, "cost_weight:stability": 1.0 - w1}, start=start)
    wall = time.perf_counter() - t0
    o = dict(out)
    return {"case": f"pareto_w1_{w1:g}", "variant": "warm_start", "n_variables": setup.nlp.n_variables,
            "n_constraints": setup.nlp.n_constraints, "build_s": 0.0, "solve_s": o["feasible"]["solve_s"] + o["optimal"]["solve_s"],
            "iterations": f"{o['feasible']['iterations']}+{o['optimal']['iterations']}", "status": o["optimal"]["status"], "wall_s": wall}


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--variants", default=",".join(VARIANTS))
    ap.add_argument("--task", default=str(TASK))
    ap.add_argument("--cases", default="box_9kg", help="lifting cases, comma-separated (the Pareto point after box_9kg's default)")
    ap.add_argument("--out", default=str(ROOT / "results" / "benchmarks" / "lifting.parquet"))
    args = ap.parse_args(argv)
    task = load_lifting_task(args.task)
    rows = []
    for case in args.cases.split(","):
        for variant in args.variants.split(","):
            runs = []
            for _ in range(args.repeats):
                setup, stages, row = run_case(task, variant, VARIANTS[variant], case)
                runs.append(row)
                print(f"[bench] {case} {variant}: {row['iterations']} its, {row['wall_s']:.1f} s, J {row['objective']:.4f}, {row['status']}",
                      flush=True)
                if variant == "default" and case == "box_9kg":
                    rows.append(pareto_point(setup, stages))
            med = dict(runs[0])
            for key in ("build_s", "solve_s", "wall_s", "cpu_s"):
                med[key] = statistics.median(r[key] for r in runs)
            rows.append(med)
    df = pd.DataFrame(rows)
    base = df[df["variant"] == "default"].groupby("case")["wall_s"].first()
    df["ratio"] = [r.wall_s / base[r.case] if r.case in base else float("nan") for r in df.itertuples()]
    pd.set_option("display.width", 200)
    report(df, args.out, "{:.2f}")


if __name__ == "__main__":
    main()
