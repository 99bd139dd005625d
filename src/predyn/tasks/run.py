"""Running the two-stage procedure of FORMULATION sec. 6 on one case and turning solutions
into the contract's tables (as pandas DataFrames; writing is the scripts' job via predyn.io).

Stage 1 `feasible`: J = constant from the case's initial guess. Stage 2 `optimal`: the
physical objective, warm started from stage 1. A failed stage is an answer (its status is
recorded), not an exception.
"""

from __future__ import annotations

import time

import casadi as ca
import numpy as np
import pandas as pd

from predyn.predict.problem import Solution
from predyn.tasks.case_tables import SUMMARY_UNITS as CASE_SUMMARY_UNITS
from predyn.tasks.case_tables import profiles_table

# units of the columns the contract leaves open (objective: that of the objective terms)
SUMMARY_UNITS = {**CASE_SUMMARY_UNITS, "iterate_T": "s"}


def summary_row(setup, sol, stage, build_s, wall_s, status=None, success=None):
    """One row of summary.parquet for a solve stage. A stage that did not succeed has no
    result: T (and objective) are NaN; the last iterate's T is kept as `iterate_T` for
    diagnosis (NaN on success), with max_violation saying how far it is from feasible."""
    pb = setup.problem
    ok = bool(sol.success if success is None else success)
    nan = float("nan")
    return {
        "task": setup.spec.name,
        "case": setup.name,
        "stage": stage,
        "status": status or sol.status,
        "success": ok,
        "objective": float(sol.objective) if ok else nan,
        "T": float(sol.T) if ok else nan,
        "iterate_T": nan if ok else float(sol.T),
        "iterations": int(sol.iterations),
        "wall_s": float(wall_s),
        "n_variables": pb.n_variables,
        "n_constraints": pb.n_constraints,
        "max_violation": float(sol.max_violation),
        "build_s": float(build_s),
        "solve_s": float(sol.solve_s),
        "objective_terms": "+".join(f"{w:g}*{o.name}" for w, o in pb.objectives) if stage != "feasible" else "constant",
    }


def run_feasible(setup, params=None):
    """Stage 1 from the case's initial guess; returns (Solution, summary row)."""
    t0 = time.perf_counter()
    sol = setup.problem.solve(weight=0.0, params=params, stage="feasible")
    return sol, summary_row(setup, sol, "feasible", setup.problem.build_s, setup.problem.build_s + time.perf_counter() - t0)


def run_optimal(setup, feasible_x, feasible_success, feasible_status="", params=None):
    """Stage 2 warm started from the stage-1 variables (flat array). When stage 1 failed,
    the optimal solve is skipped and recorded as such (the person cannot do the task)."""
    pb = setup.problem
    t0 = time.perf_counter()
    pf = pb.pack_p(dict(params or {}, objective_weight=0.0))
    if not feasible_success:
        # evaluate the stage-1 iterate so the row still carries T and violations
        sol = Solution("skipped: feasibility stage failed" + (f" ({feasible_status})" if feasible_status else ""), False,
                       float("nan"), 0, 0.0, pb.max_violation(feasible_x, pf), pb.unpack_x(feasible_x), feasible_x, pf,
                       "optimal", {"T": float(pb.values(feasible_x, pf)["T"].item())})
        return sol, summary_row(setup, sol, "optimal", pb.build_s, pb.build_s + time.perf_counter() - t0)
    x0 = pb.warm_start_from_flat(feasible_x, pf)
    sol = pb.solve(x0, params=params, weight=1.0, stage="optimal")
    return sol, summary_row(setup, sol, "optimal", pb.build_s, pb.build_s + time.perf_counter() - t0)


def profile_function(setup, n_points):
    """CasADi Function (x, p) -> t, q, qd, qdd, tau on a uniform grid of n_points."""
    tr, pb = setup.transcription, setup.problem
    u = np.linspace(0.0, 1.0, n_points)
    g = tr.grid(u)
    t = ca.MX(tr.T) * ca.DM(u).T
    # inverse-dynamics torques of the motion (with torque variables, those equal the torque
    # spline at the constraint points only)
    return ca.Function("profiles", [pb.x, pb.p], [t, g.q, g.qd, g.qdd, g.tau_id], ["x", "p"], ["t", "q", "qd", "qdd", "tau"])


def solution_profiles(setup, sol, n_points=101):
    """The profiles table (predyn.tasks.case_tables.profiles_table) of a solution on a
    uniform time grid of n_points."""
    out = profile_function(setup, n_points)(x=sol.x_flat, p=sol.p_flat)
    return profiles_table(setup.model, out["t"], *(np.asarray(out[k]) for k in ("q", "qd", "qdd", "tau")))


def load_point_table(setup, sol, q):
    """Global positions (m) and forces (N) of the task's external loads over time, for the
    recording: [{name, point (N, 3), force (N, 3)}]. q: (n_dof, N) joint values on the
    profile grid (those of solution_profiles, so the solution is evaluated once)."""
    tr = setup.transcription
    if not tr.loads:
        return []
    q = np.asarray(q, float)
    n_points = q.shape[1]
    pos = tr.dynamics.points.map(n_points)(q, np.zeros_like(q), np.zeros_like(q))[0]
    pos = np.asarray(pos)
    names = [p.name for p in setup.model.points]
    loads = []
    for ld in tr.loads:
        k = names.index(ld.point)
        idx = [i for i, p in enumerate(tr.parameters) if p.name == f"load:{ld.name}"][0]
        force = _param_value(setup, sol, idx)
        # the mapped points Function stacks one (3, n_points_model) block per time
        loads.append({"name": ld.name, "point": pos[:, k :: len(names)].T, "force": np.tile(force, (n_points, 1))})
    return loads


def _param_value(setup, sol, idx):
    k = 0
    for i, p in enumerate(setup.transcription.parameters):
        n = p.sym.numel()
        if i == idx:
            return np.asarray(sol.p_flat[k : k + n]).ravel()
        k += n
    raise IndexError(idx)


def truth_table(truth, dof_names, times):
    """A truth's long table on given times (s), same columns as profiles."""
    q, qd, qdd, tau = truth.q(times), truth.qd(times), truth.qdd(times), truth.tau(times)
    frames = [pd.DataFrame({"time": times, "dof": n, "q": q[i], "qd": qd[i], "qdd": qdd[i], "tau": tau[i]}) for i, n in enumerate(dof_names)]
    return pd.concat(frames, ignore_index=True)

