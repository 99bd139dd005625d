"""Motion along a Cartesian path (book 3.8-3.13): minimum-jerk hand path, B-spline joint
profiles, the distance to the path at sample times as constraints.

    x_path(u) = x0 + (x1 - x0) (10 u^3 - 15 u^4 + 6 u^5),  u = t / T     (Flash & Hogan 1985)
    q_i(u) = sum_k N_k,3(u) P_ik  (clamped cubic, predyn.predict.bspline)
    find P (interior control points; P_0, P_last = the postures predicted at the path's ends)
    min  w_obj * mean_j f(q(u_j)) + w_smooth * f_nonsmoothness + w_inc * f_inconsistency~
    s.t. |x_i(q(u_j)) - x_path,i(u_j)| <= tol   at the interior samples u_j
         q_L <= P_ik <= q_U  (the B-spline lies in the convex hull of its control points)

The book had to move the path constraint into the objective with a weight of 1000 (eq. 3.24)
because its solver violated it; here it stays a constraint. Measures (eqs. 3.25-3.28, with
derivatives with respect to t, T = duration_s):

    f_inconsistency = sum_j sum_i (|sign(qd_i(t_j)) - trend_i| + 1) |qd_i(t_j)|
    f_nonsmoothness = sum_j sum_i qdd_i(t_j)^2

trend_i = sign(q_i(T) - q_i(0)) (+1 for no change). f_inconsistency is not differentiable;
in the objective (w_inc > 0) |v| is smoothed as sqrt(v^2 + 1e-6) and sign(v) as
v / sqrt(v^2 + 1e-6); the reported value is the exact one.
"""

from __future__ import annotations

import time

import casadi as ca
import numpy as np

from predyn.predict.bspline import ClampedBSpline
from predyn.predict.solver import ipopt_options, nlp_solver

PATH_UNITS = {"time": "s", "dof": "", "q": "rad", "qd": "rad/s", "qdd": "rad/s^2"}
TRACE_UNITS = {"time": "s", "path_x": "m", "path_y": "m", "path_z": "m", "hand_x": "m", "hand_y": "m", "hand_z": "m", "distance_m": "m"}
PATH_SUMMARY_UNITS = {
    "objective": "",
    "status": "",
    "success": "",
    "solver_status": "",
    "iterations": "",
    "solve_s": "s",
    "build_s": "s",
    "duration_s": "s",
    "control_points": "",
    "samples": "",
    "max_distance_m": "m",
    "objective_mean": "",
    "inconsistency": "rad/s",
    "nonsmoothness": "rad^2/s^4",
    "n_variables": "",
    "n_constraints": "",
}


def minimum_jerk(x0, x1, u):
    """(len(u), 3) minimum-jerk points from x0 to x1 at normalised times u in [0, 1]."""
    u = np.asarray(u, float)[:, None]
    s = 10 * u**3 - 15 * u**4 + 6 * u**5
    return np.asarray(x0, float) + (np.asarray(x1, float) - np.asarray(x0, float)) * s


def inconsistency(qd, trend):
    """Eq. 3.25: qd (n_samples, nf) rad/s, trend (nf,) in {-1, 1}."""
    sgn = np.where(qd >= 0, 1.0, -1.0)
    return float(np.sum((np.abs(sgn - trend) + 1.0) * np.abs(qd)))


def nonsmoothness(qdd):
    """Eq. 3.28: qdd (n_samples, nf) rad/s^2."""
    return float(np.sum(np.asarray(qdd) ** 2))


def solve_path(problem, start, end, objective, duration_s=1.0, control_points=8, samples=21, weights=None, q_start=None, q_end=None):
    """Solve the path problem; returns a dict (profiles, trace, summary row, postures)."""
    task = problem.task
    nf = task.nf
    w = {"objective": 1.0, "nonsmoothness": 1e-4, "inconsistency": 0.0, **(weights or {})}
    start, end = np.asarray(start, float), np.asarray(end, float)
    t0 = time.perf_counter()
    # end postures: posture prediction at both ends of the path (3.8)
    ends = []
    for x, q0 in ((start, q_start), (end, q_end)):
        if q0 is None:
            r = problem.solve(x, objective=objective, q0=task.neutral)
            if r.status != "reached":
                return {"summary": {"objective": objective, "status": f"end point {r.status}", "success": False}, "ends": r}
            q0 = r.q
        ends.append(np.asarray(q0, float))
    qa, qb = ends
    trend = np.where(qb - qa >= 0, 1.0, -1.0)
    sp = ClampedBSpline(control_points)
    u = np.linspace(0.0, 1.0, samples)
    N0, N1, N2 = (ca.DM(sp.basis(u, d)) for d in (0, 1, 2))
    M = control_points
    X = ca.SX.sym("P", nf, M - 2)
    P = ca.horzcat(ca.DM(qa), X, ca.DM(qb))
    Q = P @ N0.T  # (nf, samples)
    Qd = P @ N1.T / duration_s
    Qdd = P @ N2.T / duration_s**2
    path = minimum_jerk(start, end, u)
    pnum = problem.parameters(end, objective=objective)
    fvals, gs = [], []
    rows = problem.pos_rows
    for j in range(samples):
        fvals.append(ca.dot(ca.DM(pnum[-4:]), problem.measures_fn(Q[:, j], pnum)))
        if 0 < j < samples - 1:
            x, _ = problem.hand_fn(Q[:, j])
            gs.append(ca.vertcat(*[x[i] - path[j, i] for i in rows]))
    f = w["objective"] * ca.sum1(ca.vertcat(*fvals)) / samples + w["nonsmoothness"] * ca.sumsqr(Qdd)
    if w["inconsistency"] > 0:
        av = ca.sqrt(Qd**2 + 1e-6)
        f = f + w["inconsistency"] * ca.sum1(ca.sum2((ca.fabs(Qd / av - ca.DM(trend) @ ca.DM.ones(1, samples)) + 1) * av))
    g = ca.vertcat(*gs)
    opts = ipopt_options(problem.options, max_iter=500)  # the posture problem's, more iterations
    solver = nlp_solver("posture_path", {"x": ca.vec(X), "f": f, "g": g}, opts)
    build_s = time.perf_counter() - t0
    x0 = sp.interpolate_linear(qa, qb)[:, 1:-1]  # eq. 3.23
    lb = np.repeat(task.lower[:, None], M - 2, axis=1)
    ub = np.repeat(task.upper[:, None], M - 2, axis=1)
    tol = task.tolerance_m
    t1 = time.perf_counter()
    sol = solver(x0=x0.ravel(order="F"), lbx=lb.ravel(order="F"), ubx=ub.ravel(order="F"), lbg=-tol, ubg=tol)
    solve_s = time.perf_counter() - t1
    st = solver.stats()
    Pn = np.column_stack([qa, np.asarray(sol["x"]).reshape(nf, M - 2, order="F"), qb])
    # dense output grid
    ug = np.linspace(0.0, 1.0, 101)
    q = Pn @ sp.basis(ug).T
    qd = Pn @ sp.basis(ug, 1).T / duration_s
    qdd = Pn @ sp.basis(ug, 2).T / duration_s**2
    hand = np.asarray(problem.hand_fn.map(len(ug))(q)[0]).T
    pg = minimum_jerk(start, end, ug)
    dist = np.linalg.norm(hand - pg, axis=1)
    # measures at the constraint samples (the book's t_j)
    qs, qds, qdds = Pn @ sp.basis(u).T, Pn @ sp.basis(u, 1).T / duration_s, Pn @ sp.basis(u, 2).T / duration_s**2
    hs = np.asarray(problem.hand_fn.map(samples)(qs)[0]).T
    fmean = float(np.mean([pnum[-4:] @ np.asarray(problem.measures_fn(qs[:, j], pnum)).ravel() for j in range(samples)]))
    ok = bool(st["success"]) and float(np.max(np.abs(hs - path)[:, rows])) <= tol * (1 + 1e-6) + 1e-9
    summary = {
        "objective": objective,
        "status": "reached" if ok else "failed",
        "success": ok,
        "solver_status": st["return_status"],
        "iterations": int(st.get("iter_count", 0)),
        "solve_s": solve_s,
        "build_s": build_s,
        "duration_s": float(duration_s),
        "control_points": int(M),
        "samples": int(samples),
        "max_distance_m": float(np.max(np.linalg.norm(hs - path, axis=1))),
        "objective_mean": fmean,
        "inconsistency": inconsistency(qds.T, trend),
        "nonsmoothness": nonsmoothness(qdds.T),
        "n_variables": int(nf * (M - 2)),
        "n_constraints": int(g.numel()),
    }
    times = ug * duration_s
    return {
        "summary": summary,
        "control_points": Pn,
        "times": times,
        "q": q.T,
        "qd": qd.T,
        "qdd": qdd.T,
        "hand": hand,
        "path": pg,
        "distance": dist,
        "ends": (qa, qb),
    }


def path_outputs(problem, case, out_dir, meta, progress=print):
    """Solve a case's path and write path.parquet (profiles), path_trace.parquet (hand vs
    path), path_summary.parquet and path_recording.rrd under out_dir."""
    from predyn.io import write_recording, write_table
    from predyn.posture.spec import LENGTH_UNITS

    task = problem.task
    spec = case["path"]
    s = LENGTH_UNITS[case["unit"]]
    start = np.zeros(3)
    end = np.zeros(3)
    start[: len(spec["start"])] = np.asarray(spec["start"], float) * s
    end[: len(spec["end"])] = np.asarray(spec["end"], float) * s
    objective = spec.get("objective", next(iter(task.objectives)))
    res = solve_path(
        problem,
        start,
        end,
        objective,
        duration_s=spec.get("duration_s", 1.0),
        control_points=spec.get("control_points", 8),
        samples=spec.get("samples", 21),
        weights=spec.get("weights"),
    )
    row = res["summary"]
    progress(f"path: {row['status']} ({row.get('solver_status', '')}) in {row.get('solve_s', float('nan')):.2f} s")
    out = {}
    summ = {k: [row.get(k, np.nan if PATH_SUMMARY_UNITS[k] else "")] for k in PATH_SUMMARY_UNITS}
    for k in ("status", "objective", "solver_status"):
        summ[k] = [str(row.get(k, ""))]
    summ["success"] = [bool(row.get("success", False))]
    for k in ("iterations", "control_points", "samples", "n_variables", "n_constraints"):
        summ[k] = [int(row.get(k, 0))]
    out["path_summary"] = write_table(out_dir / "path_summary.parquet", summ, PATH_SUMMARY_UNITS, meta)
    if "q" in res:
        times, names = res["times"], task.dof_names
        prof = {"time": np.repeat(times, len(names)), "dof": names * len(times)}
        for k in ("q", "qd", "qdd"):
            prof[k] = res[k].ravel()
        out["path"] = write_table(out_dir / "path.parquet", prof, PATH_UNITS, meta)
        trace = {"time": times, "distance_m": res["distance"]}
        for c, a in enumerate("xyz"):
            trace[f"path_{a}"] = res["path"][:, c]
            trace[f"hand_{a}"] = res["hand"][:, c]
        out["path_trace"] = write_table(out_dir / "path_trace.parquet", trace, TRACE_UNITS, meta)
        qfull = np.array([task.full(q) for q in res["q"]])
        out["path_recording"] = write_recording(
            out_dir / "path_recording.rrd",
            task.model,
            times,
            qfull,
            extra_scalars={"distance_to_path_m": res["distance"]},
            properties={"task": task.name, "case": "path", "name": f"posture path {task.name}"},
            dynamics=problem.dyn,
        )
    return out, res
