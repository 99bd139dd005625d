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
  hessian_ad        the node Hessians and Jacobians by AD of the whole node function (the
                    engine before issue 19) instead of the chain rule through the inverse
                    dynamics
  opt_monotone      monotone barrier update in the optimal stage
  mumps_amf         MUMPS's AMF ordering instead of METIS
  mumps_pivtol      MUMPS pivot tolerance 1e-8 instead of 1e-6
  mumps_pivtol_noperm  and no permuting scaling (mumps_permuting_scaling 0)
  id_jacobian_closed_form  the inverse dynamics' Jacobian in closed form
                    (SpatialDynamics.id_derivatives) instead of AD, in the split Hessian
                    and, through the chain rule, in the constraint Jacobian
Compiled variants run twice: into an empty node-function cache (cache = cold) and from
it (warm). Timing columns: graph_s (model, dynamics, node graphs), build_derive_s (AD of
the node functions), build_compile_s; per stage t_<function>_s (CPU s in f, g, grad_f,
jac_g, hess_l), n_<function> (calls), linsys_s (IPOPT's linear-solver CPU s: symbolic and
numeric factorization and back solves, from print_timing_statistics), solve_cpu_s.
The old MX/SX `Problem` path (expanded SX, MX autodiff) is not run: at walking size its
build was killed at 16 GB after 209 s (PERFORMANCE.md, walking-size proxy).
Prints a table and writes results/benchmarks/walking.parquet (one row per case and
variant; wall_s = build + both solves, one process, OPENBLAS_NUM_THREADS=1 recommended).
"""

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from predyn.io import write_table  # noqa: E402
from predyn.predict.assembled import AssembledNLP  # noqa: E402
from predyn.tasks.wholebody import build_wholebody_case, load_wholebody_task  # noqa: E402
from predyn.tasks.wholebody_run import evaluate_grid, solve_stages  # noqa: E402

VARIANTS = {
    "default": {},
    "exact_feasible": {"ipopt_feasible": {"hessian_approximation": "exact"}},
    "limited_memory": {"ipopt_optimal": {"hessian_approximation": "limited-memory"}},
    "frozen_as_bounds": {"frozen_as_bounds": True},
    "lagrangian": {"dynamics": "lagrangian"},
    "compiled": {"transcription": {"compile": "tcc"}},  # Jacobians and Hessians compiled with tcc
    "virtual_machine": {"transcription": {"compile": "none"}},  # not compiled (the task's default before issue 19's cache)
    # the dynamics' path terms on the constraint grid (3 points per phase, the knots and
    # phase bounds) instead of the quadrature points: the ZMP then leaves the polygon
    # between them
    "constraint_grid": {"transcription": {"dynamic_constraints": "grid", "gauss": 2}},
    "mumps_default_order": {"ipopt": {"mumps_pivot_order": 7}},  # MUMPS chooses its ordering
    # the Lagrangian Hessian by AD of each whole node function (before issue 19) instead of
    # the chain rule through the inverse dynamics
    "hessian_ad": {"transcription": {"hessian": "ad", "id_jacobian": "ad"}},
    # the inverse dynamics' Jacobian in closed form (id_derivatives) instead of AD
    "id_jacobian_closed_form": {"transcription": {"id_jacobian": "closed_form"}},
    # fewer optimal iterations, measured on another local optimum (issue 19: 61 -> 49
    # iterations, J +1.6 %); AMF ordering: cheaper factorizations, also another optimum
    "opt_monotone": {"ipopt_optimal": {"mu_strategy": "monotone"}},
    "mumps_amf": {"ipopt": {"mumps_pivot_order": 2}},
    # MUMPS's pivot tolerance 1e-8 (IPOPT's default 1e-6): measured (issue 19) the same
    # optimum (1.5e-10) with 25 instead of 39 feasibility iterations; without the
    # permuting scaling as well
    "mumps_pivtol": {"ipopt": {"mumps_pivtol": 1.0e-8}},
    "mumps_pivtol_noperm": {"ipopt": {"mumps_pivtol": 1.0e-8, "mumps_permuting_scaling": 0}},
    # SPRAL (in CasADi's IPOPT here) instead of MUMPS: IPOPT's time outside the function
    # evaluations is most of the solve (optimal stage: 9.9 of 16.9 s)
    "spral": {"ipopt": {"linear_solver": "spral"}},
    # MUMPS orderings not tried before (0 AMD, 4 PORD, 6 QAMD) and MUMPS without its scaling
    # or its permutation (both recomputed at each factorization)
    "mumps_amd": {"ipopt": {"mumps_pivot_order": 0}},
    "mumps_pord": {"ipopt": {"mumps_pivot_order": 4}},
    "mumps_qamd": {"ipopt": {"mumps_pivot_order": 6}},
    "mumps_noscale": {"ipopt": {"mumps_scaling": 0}},
    "mumps_noperm": {"ipopt": {"mumps_permuting_scaling": 0}},
    # the cost's Gauss-Newton Hessian (as lifting: J_r^T J_r of the effort's residuals,
    # the constraints' curvature kept exact)
    "gauss_newton": {"transcription": {"cost_hessian": "gauss_newton"}},
    # the optimal stage's tolerance 1e-8 -> 1e-6 (the tail of its iterations)
    "opt_tol_1e-6": {"ipopt_optimal": {"tol": 1.0e-6, "constr_viol_tol": 1.0e-8}},
    # the feasibility stage stopped at its first iterate within 1e-8 of every constraint
    # (its objective is zero: the iterations after that only converge its multipliers)
    "feasible_exit": {"ipopt_feasible": {"hessian_approximation": "limited-memory", "acceptable_iter": 1, "acceptable_tol": 1.0e10,
                                         "acceptable_constr_viol_tol": 1.0e-8, "acceptable_dual_inf_tol": 1.0e10,
                                         "acceptable_compl_inf_tol": 1.0e10, "acceptable_obj_change_tol": 1.0e20}},
    # lifting's exit (config/tasks/lifting.yaml): acceptable once the objective's relative
    # change stays below 1e-6 over 5 iterations with the constraints met to 1e-8
    "opt_acceptable_obj": {"ipopt_optimal": {"acceptable_iter": 5, "acceptable_obj_change_tol": 1.0e-6, "acceptable_constr_viol_tol": 1.0e-8,
                                             "acceptable_compl_inf_tol": 1.0e-6, "acceptable_tol": 1.0e-2, "acceptable_dual_inf_tol": 1.0e10}},
}
_TERMS = yaml.safe_load((REPO / "config" / "tasks" / "walking.yaml").read_text())["terms"]
_LIMITS = lambda t: t["type"] == "joint_torques" and t.get("mode") == "path"  # noqa: E731
# a measurement, not a model: without the torque-limit rows, what an iteration costs (and
# which optimum the step finds then)
VARIANTS["no_torque_limit_rows"] = {"terms": [t for t in _TERMS if not _LIMITS(t)]}


def _limits_as(term):
    """The task's terms with its torque-limit terms (the legs' held everywhere, the
    others' at the knots) replaced by one `term` for every DOF, in the first one's place."""
    first = next(k for k, t in enumerate(_TERMS) if _LIMITS(t))
    return [term if k == first else t for k, t in enumerate(_TERMS) if k == first or not _LIMITS(t)]


# every DOF's limits at the knots and phase ends only (the task's setting until 2026-12-21:
# 908 rows), or at every quadrature point (1888 rows)
VARIANTS["knots_only_torque_limits"] = {"terms": _limits_as({"type": "joint_torques", "mode": "path", "grid": "knots"})}
VARIANTS["torque_limits_everywhere"] = {"terms": _limits_as({"type": "joint_torques", "mode": "path"})}


STAGE_KEYS = ("solve_cpu_s", "t_f_s", "t_g_s", "t_grad_f_s", "t_jac_g_s", "t_hess_l_s", "t_functions_s", "n_f", "n_g", "n_grad_f",
              "n_jac_g", "n_hess_l", "linsys_s", "linsys_factor_s", "linsys_backsolve_s", "ipopt_wo_functions_s")
BUILD_KEYS = ("nodes_s", "hessian_s", "nlpsol_s", "derive_s", "compile_s", "compiled", "cache_hits")


def run_once(task, case, variant, data_dir, cache):
    """One build and both stages; `cache`: "cold" (an empty node-function cache), "warm"
    (the one the cold run filled) or "" (the environment's)."""
    t0, c0 = time.perf_counter(), time.process_time()
    setup = build_wholebody_case(task, case, root=REPO, overrides=VARIANTS[variant], data_dir=data_dir)
    build_cpu = time.process_time() - c0
    stages = solve_stages(setup)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    st = dict(stages)
    # the answer's checks on the output grid (not timed), as the summary has them: ZMP
    # inside its polygon, largest |active torque| / limit
    zmp = setup.summary_measures(evaluate_grid(setup, st["optimal"]["x"], st["optimal"]["p"], 101))
    nt = setup.nlp.timing
    row = {"case": case, "variant": variant, "cache": cache, "n_variables": setup.nlp.n_variables,
           "n_constraints": setup.nlp.n_constraints, "build_s": setup.build_s, "build_cpu_s": build_cpu,
           # the model, its dynamics and the node groups' SX graphs (before the NLP's own build)
           "graph_s": setup.build_s - setup.nlp.build_s, **{f"build_{k}": nt.get(k, 0.0) for k in BUILD_KEYS},
           "solve_s": st["feasible"]["solve_s"] + st["optimal"]["solve_s"],
           "feasible_solve_s": st["feasible"]["solve_s"], "optimal_solve_s": st["optimal"]["solve_s"],
           "iterations": st["feasible"]["iterations"] + st["optimal"]["iterations"],
           "feasible_iterations": st["feasible"]["iterations"], "optimal_iterations": st["optimal"]["iterations"],
           "status": st["optimal"]["status"], "feasible_status": st["feasible"]["status"],
           "objective": st["optimal"]["objective"], "wall_s": wall, "cpu_s": cpu,
           "zmp_inside_share": zmp["zmp_inside_share"], "max_torque_limit_ratio": zmp["max_torque_limit_ratio"], "max_violation": st["optimal"]["max_violation"]}
    for stage in ("feasible", "optimal"):
        tm = st[stage].get("timing", {})
        row.update({f"{stage}_{k}": tm.get(k, np.nan) for k in STAGE_KEYS})
    return row


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--task", default=str(REPO / "config" / "tasks" / "walking.yaml"))
    ap.add_argument("--cases", default="step")
    ap.add_argument("--variants", default=",".join(VARIANTS))
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--data-dir", default=str(REPO.parent / "shared" / "data"))
    ap.add_argument("--no-ipopt-timing", action="store_true", help="without IPOPT's timing statistics (linear-solver time)")
    ap.add_argument("--output", default=str(REPO / "results" / "benchmarks" / "walking.parquet"))
    args = ap.parse_args()
    AssembledNLP.ipopt_timing = not args.no_ipopt_timing
    task = load_wholebody_task(args.task)
    data_dir = args.data_dir if Path(args.data_dir).is_dir() else None
    rows = []
    env_cache = os.environ.get("PREDYN_CACHE_DIR")
    for case in args.cases.split(","):
        for rep in range(args.repeats):
            for variant in args.variants.split(","):  # variants interleaved within a repeat
                task_compile = task.case(case).get("transcription", {}).get("compile", "none")
                compiled = VARIANTS[variant].get("transcription", {}).get("compile", task_compile) != "none"
                with tempfile.TemporaryDirectory(prefix="predyn_bench_cache_") as tmp:
                    # compiled variants: a cold build into an empty cache, then a warm one from it
                    for cache in (("cold", "warm") if compiled else ("",)):
                        os.environ["PREDYN_CACHE_DIR"] = tmp
                        try:
                            row = run_once(task, case, variant, data_dir, cache)
                        finally:
                            if env_cache is None:
                                os.environ.pop("PREDYN_CACHE_DIR", None)
                            else:
                                os.environ["PREDYN_CACHE_DIR"] = env_cache
                        row["repeat"] = rep
                        rows.append(row)
                        label = f"{variant}{'/' + cache if cache else ''}"
                        print(f"{case:8} {label:24} build {row['build_s']:5.1f} s (graph {row['graph_s']:.1f}, derive {row['build_derive_s']:.1f}, "
                              f"compile {row['build_compile_s']:.1f}, hits {row['build_cache_hits']})  solve {row['solve_s']:5.1f} s "
                              f"({row['feasible_iterations']}+{row['optimal_iterations']} it; opt: hess {row['optimal_t_hess_l_s']:.1f}, "
                              f"jac {row['optimal_t_jac_g_s']:.1f}, linsys {row['optimal_linsys_s']:.1f} s)  wall {row['wall_s']:5.1f} s  "
                              f"cpu {row['cpu_s']:5.1f} s  J {row['objective']:.10g}  ZMP in {row['zmp_inside_share']:.0%}  {row['status']}", flush=True)
    df = pd.DataFrame(rows)
    med = df.groupby(["case", "variant", "cache"], sort=False).median(numeric_only=True).reset_index()
    # the baseline: the default variant, warm where it compiles (one row per case)
    base = med[(med.variant == "default") & (med.cache != "cold")].set_index("case")
    for col in ("wall_s", "cpu_s"):
        med[f"{col[:-2]}_ratio_to_default"] = [v / base[col].get(c, np.nan) for c, v in zip(med["case"], med[col])]
    med["objective_rel_to_default"] = [v / base["objective"].get(c, np.nan) - 1.0 for c, v in zip(med["case"], med["objective"])]
    pd.set_option("display.width", 250)
    cols = ["case", "variant", "cache", "build_s", "graph_s", "build_derive_s", "build_compile_s", "solve_s", "feasible_iterations",
            "optimal_iterations", "optimal_t_hess_l_s", "optimal_t_jac_g_s", "optimal_linsys_s", "wall_s", "cpu_s", "wall_ratio_to_default",
            "cpu_ratio_to_default", "objective", "objective_rel_to_default", "zmp_inside_share"]
    print(med[cols].to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    out = Path(args.output)
    out.parent.mkdir(parents=True, exist_ok=True)
    units = {c: ("s" if c.endswith("_s") else "") for c in df.columns}
    write_table(out, df, units, {"benchmark": "walking", "cpu_count": os.cpu_count(), "openblas_threads": os.environ.get("OPENBLAS_NUM_THREADS", "")})
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
