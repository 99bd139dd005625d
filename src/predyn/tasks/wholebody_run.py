"""Two-stage solve of a whole-body case and its tables (FORMULATION sec. 6, DESIGN contract).

Stage `feasible`: all constraints, J = constant, from the task's initial guess. Stage
`optimal`: the case's cost terms, warm started by name from the feasible trajectory. A
failed stage is an answer: its row says so, and the quantities that describe a motion
(T, peak torque) are NaN for it; the iterate stays in `feasible_x` for diagnosis.
"""

from __future__ import annotations

import time
from pathlib import Path

import casadi as ca
import numpy as np
import pandas as pd

from predyn.dynamics import ground
from predyn.predict.evaluation import NodeData
from predyn.tasks.case_tables import SUMMARY_UNITS, profiles_table, write_case_tables
from predyn.tasks.named import map_named, named_multipliers, named_trajectory
from predyn.tasks.phases import mirror_name


def stage_options(setup, stage):
    """IPOPT options of a stage: the case's `ipopt` and, over them, its `ipopt_<stage>`
    (e.g. a limited-memory Hessian for the feasibility stage), with the `ipopt.` prefix."""
    opts = dict(setup.case.get(f"ipopt_{stage}", {}))
    return {f"ipopt.{k}": v for k, v in opts.items()}


FEASIBLE_TOL = 1e-8  # constraint units (m, rad, N m / limit)
# A warm start this close to feasible (a neighbour's optimum: IPOPT's tolerance holds for its
# scaled rows, so in their own units its optima come to ~1e-9..1e-6) goes straight to the
# optimal stage; a constant-objective solve from it would only drift along the optimum's
# flat directions. 1e-5 m, rad or of a torque limit is below anything measured.
WARM_START_TOL = 1e-5
# IPOPT from a primal-dual warm start (the start's multipliers, same constraint rows): the
# barrier starts small and the point is not pushed off its active bounds. box_9kg, its
# effort weight times m and stability's over m (benchmarks/bench_warm_start.py): m = 1.05,
# 9 iterations instead of 63; 1.3, 44 instead of 80; 2, 37 against 34; the same J.
WARM_START_IPOPT = {"ipopt.warm_start_init_point": "yes", "ipopt.mu_init": 1e-4,
                    "ipopt.warm_start_bound_push": 1e-9, "ipopt.warm_start_bound_frac": 1e-9,
                    "ipopt.warm_start_slack_bound_push": 1e-9, "ipopt.warm_start_slack_bound_frac": 1e-9,
                    "ipopt.warm_start_mult_bound_push": 1e-9}


def solve_stages(setup, params=None, progress=None, start=None):
    """Run both stages; returns [(stage, result dict)].

    start: a named trajectory to start from instead of the task's initial guess. One
    within WARM_START_TOL of feasible skips the feasibility stage; if it also carries its
    solution's multipliers (named_trajectory(setup, x, result)) for these constraint rows,
    the optimal stage starts from that primal-dual point (the case's options, WARM_START_IPOPT
    over them)."""
    progress = progress or (lambda m: None)
    nlp, P = setup.nlp, setup.params
    params = dict(params or {})
    t0 = time.perf_counter()  # the initial guess (lifting: two static postures) counts as the stage's time
    x0 = setup.layout.pack(setup.initial_guess()) if start is None else map_named(setup, start)
    p_feas = P.pack({**params, "objective_weight": 0.0})
    viol0, where0 = nlp.violation(np.clip(x0, nlp.lbx, nlp.ubx), p_feas) if start is not None else (np.inf, "")
    warm = viol0 < WARM_START_TOL
    if warm:
        # a warm start that meets every constraint (a Pareto point from its neighbour's
        # optimum, an identification's previous solve) is the feasible stage's answer
        feas = {"status": "feasible (warm start)", "success": True, "iterations": 0, "solve_s": 0.0,
                "x": np.clip(x0, nlp.lbx, nlp.ubx), "f": 0.0, "max_violation": viol0, "worst_constraint": where0}
    else:
        feas = nlp.solve(x0, p_feas, "feasible", stage_options(setup, "feasible"))
    if not feas["success"] and feas["max_violation"] < FEASIBLE_TOL:
        # a constant objective leaves IPOPT nothing to minimise once the point is feasible
        # (a degenerate search may then stall): a feasible iterate is this stage's answer
        feas["success"] = True
        feas["status"] = f"feasible ({feas['status']})"
    feas["wall_s"] = setup.build_s + time.perf_counter() - t0
    feas["objective"] = 0.0
    feas["p"] = p_feas
    out = [("feasible", feas)]
    if not feas["success"]:
        opt = {"status": f"skipped: feasibility stage failed ({feas['status']})", "success": False, "iterations": 0,
               "solve_s": 0.0, "x": feas["x"], "f": float("nan"), "max_violation": feas["max_violation"],
               "worst_constraint": feas["worst_constraint"], "wall_s": 0.0, "objective": float("nan"), "p": p_feas}
        out.append(("optimal", opt))
        return out
    named = named_trajectory(setup, feas["x"])
    x1 = map_named(setup, named)
    if normalises_objectives(setup.case):
        params = {**cost_scales(setup, x1, params), **params}
    p_one = P.pack({**params, "objective_weight": 1.0})
    j0 = float(nlp.fg(x1, p_one)[0])
    p_opt = P.pack({**params, "objective_weight": 1.0, "objective_scale": max(abs(j0), 1e-9)})
    t0 = time.perf_counter()
    scale = nlp.jacobi_scale(x1, p_opt) if setup.case.get("transcription", {}).get("scaling", "jacobi") == "jacobi" else None
    lam = named_multipliers(setup, start, p_opt) if warm else None
    # over the case's options: its mu_init is for a cold start (lifting's 1e-3: 44 iterations
    # where 1e-4 takes 7-9 from the same primal-dual point)
    options = {**stage_options(setup, "optimal"), **(WARM_START_IPOPT if lam is not None else {})}
    opt = nlp.solve(x1, p_opt, "optimal", options, scale=scale, lam=lam)
    opt["warm_start"] = "primal-dual" if lam is not None else ("primal" if start is not None else "none")
    starts = dict(setup.case.get("optimal_starts") or {})
    if start is None and int(starts.get("n", 1)) > 1:
        opt = _best_of_starts(setup, opt, x1, p_opt, options, scale, starts, max(abs(j0), 1e-9), progress)
    if lam is not None and not opt["success"]:
        # the start's multipliers can mislead after a large change of the weights (an
        # identification's simplex step: 800 iterations measured where the primal start
        # converges): again from the same point with IPOPT's own initialisation
        progress(f"[optimal] primal-dual warm start: {opt['status']}; again from the primal point")
        first = opt
        opt = nlp.solve(x1, p_opt, "optimal", stage_options(setup, "optimal"), scale=scale)
        opt["warm_start"] = f"primal (primal-dual: {first['status']})"
        opt["iterations"] += first["iterations"]
        opt["solve_s"] += first["solve_s"]
    opt["wall_s"] = time.perf_counter() - t0
    opt["objective"] = float(nlp.fg(opt["x"], p_one)[0])
    opt["p"] = p_opt
    out.append(("optimal", opt))
    return out


def _best_of_starts(setup, first, x1, p_opt, options, scale, starts, j_scale, progress):
    """The optimal stage from n starts, the lowest objective among those that succeed: the
    feasible point, then n - 1 copies of it with every variable moved by N(0, sd) (rad, m;
    free phase durations' rates in s per unit u; seeds seed + 1, ...; clipped to the bounds). A whole-body step's optimal stage ends in
    one of several local optima, chosen by its path (a weight changed by 1e-14 of itself
    moved the walking step's hip flexion by 26 deg: docs/realism.md, "Heel rise adopted");
    the best of a few starts is an answer less at the mercy of rounding. Records
    `optimal_starts` (n), `start_objectives` (each start's J, unscaled: IPOPT's objective
    times j_scale, the stage's objective_scale; NaN where it failed) and
    `chosen_start` (0: the feasible point itself); iterations and solve time are summed."""
    nlp = setup.nlp
    n, sd, seed = int(starts["n"]), float(starts.get("sd", 1e-3)), int(starts.get("seed", 0))
    runs = [first]
    for k in range(1, n):
        rng = np.random.default_rng(seed + k)
        x = np.clip(x1 + sd * rng.standard_normal(x1.shape), nlp.lbx, nlp.ubx)
        runs.append(nlp.solve(x, p_opt, "optimal", options, scale=scale))
        progress(f"[optimal] start {k + 1} of {n}: {runs[-1]['status']} after {runs[-1]['iterations']} iterations, "
                 f"J {runs[-1]['f'] * j_scale:.6g} (first start {first['f'] * j_scale:.6g})")
    objs = [float(r["f"]) * j_scale if r["success"] else float("nan") for r in runs]
    ok = [k for k in range(n) if runs[k]["success"]]
    best = min(ok, key=lambda k: objs[k]) if ok else 0
    out = dict(runs[best])
    out.update(optimal_starts=n, start_objectives=objs, chosen_start=best, warm_start=first["warm_start"],
               iterations=int(sum(r["iterations"] for r in runs)), solve_s=float(sum(r["solve_s"] for r in runs)))
    return out


def normalises_objectives(case):
    """Whether the optimal stage divides each cost term by its value at the feasible
    solution: the case's `normalise_objectives`, by default true exactly when it takes its
    weights from an identification (`weights_from`), whose weights are for terms so
    normalised (predyn.identify)."""
    return bool(case.get("normalise_objectives", bool(case.get("weights_from"))))


def term_costs(setup, x, params=None):
    """{cost term name: its value at x} (each term alone, weight 1, unscaled)."""
    names = [t.name for t in setup.terms if t.mode == "cost"]
    base = {k: v for k, v in dict(params or {}).items() if not k.startswith(("cost_weight:", "cost_scale:"))}
    out = {}
    for n in names:
        p = setup.params.pack({**base, "objective_weight": 1.0, **{f"cost_weight:{m}": float(m == n) for m in names},
                               **{f"cost_scale:{m}": 1.0 for m in names}})
        out[n] = float(setup.nlp.fg(x, p)[0])
    return out


def cost_scales(setup, x, params=None):
    """The normalisation N(f) = f / f(x) of each cost term at a reference point x (the
    feasible solution): {'cost_scale:<name>': value}. A weighted sum of normalised terms
    compares objectives of different units (book eq. 8.19, after Marler and Arora 2005's
    normalisation by a reference value). Terms with a fixed `cost_scale` in the task file keep
    it (their parameter's default), so their weights mean the same whichever feasible point
    a case's first stage finds (another guess, another body, a study's condition)."""
    fixed = {t.name for t in setup.terms if t.mode == "cost" and t.cost_scale is not None}
    return {f"cost_scale:{n}": max(v, 1e-12) for n, v in term_costs(setup, x, params).items() if n not in fixed}


# -- evaluation on the profile grid -----------------------------------------------------
def _phase_of(setup, u):
    """The phase of a time on the profile grid: [start, end) as the NLP's nodes, and u = 1
    the heel-strike instant."""
    if u >= 1.0:
        return setup.phases[-1]
    for ph in setup.phases:
        if ph.start <= u < ph.end:
            return ph
    return setup.phases[-2]


def _output_function(setup, phase):
    body = setup.body
    na = len(body.active)
    y = ca.SX.sym("y", 3 * na + body.extra_channels)
    p = ca.SX.sym("p", setup.params.size)
    d = NodeData(body, y[: 3 * na], p, phase, y[3 * na :] if body.extra_channels else None)
    # a flight phase has no ZMP (no ground reaction): NaN there
    zx, zz, my = d.zmp if phase.supports else (ca.SX(np.nan), ca.SX(np.nan), ca.SX(np.nan))
    rows = []
    for side in ("r", "l"):
        if side in d.grf:
            f, cop, _ = d.grf[side]
            rows += [f, ca.vertcat(cop[0], cop[1])]
        else:
            rows += [ca.SX.zeros(3), ca.SX.zeros(2) * np.nan]
    has_zmp = any(t.kind == "zmp_support" for t in setup.terms)
    cop = next((t for t in setup.terms if t.kind == "foot_cop"), None)
    hull = ca.SX(0, 1)  # the contact points' (x, z), where the margin is the ZMP's in their hull
    if cop is not None and phase.free_reaction:
        # a free double support: each loaded foot's centre of pressure in its own contact
        # (the union polygon's vertex order, fixed at the nominal stance, need not be its
        # hull when the feet turn)
        margin = cop.margin_m(d)
    elif has_zmp and phase.supports:
        # the check is against the support polygon by its definition, the convex hull of
        # the phase's contact points (evaluate_grid): the NLP's edges, in an order fixed at
        # the nominal stance, bound a region inside it (and at a heel strike the ZMP is
        # held in the smaller polygon of the phase that ends)
        margin = ca.SX(np.nan)
        hull = ca.vertcat(*[ca.vertcat(d.position(n)[0], d.position(n)[2]) for n in phase.contact_points])
    elif cop is not None and phase.supports:
        # feet at two heights: the smallest margin of a foot's centre of pressure in its foot
        margin = ca.mmin(cop.value([d]))
    else:
        margin = ca.SX(np.nan)
    outs = [d.q, d.qd, d.qdd, d.tau, d.tau_raw, *rows, ca.vertcat(zx, zz), margin, d.com, d.tau_passive, d.zmp_plane, hull]
    return ca.Function(f"out_{phase.name}", [y, p], outs)


def output_margin(vals):
    """The balance margin (m) of one node from the values of its _output_function: the
    ZMP's in the convex hull of the phase's contact points where the phase has a ZMP
    polygon, else the function's own margin (a foot's centre of pressure in its foot)."""
    if vals[14].size:
        return ground.hull_margin(float(vals[9][0, 0]), float(vals[9][1, 0]), np.asarray(vals[14]).reshape(-1, 2))
    return float(np.asarray(vals[10]).item())


NO_ZMP_BELOW_BW = 0.01  # vertical reaction (body weights) below which a point has no ZMP


def evaluate_grid(setup, x, p, n_points):
    """Dict of arrays on a uniform grid of n_points over [0, T] (in physical time where the
    phase durations are free): t (N,), phase_durations {phase: s}, q, qd, qdd, tau,
    tau_raw, tau_passive, tau_active (n, N), grf {side: (force (3, N), cop (2, N))}, zmp (2, N), margin (N,)
    (NaN where the vertical reaction is below NO_ZMP_BELOW_BW), com,
    the node states y (3 n_a, N) and the parameters p."""
    lay = setup.layout
    u, t = np.linspace(0.0, 1.0, n_points), np.linspace(0.0, lay.duration, n_points)
    rates = lay.unpack(x).get("rates")
    if rates is not None:
        # free phase durations: the grid uniform in physical time, the phases' clocks
        t = np.linspace(0.0, float(lay.warp.time(1.0, rates)[0]), n_points)
        u = lay.warp.inverse(t, rates)
        u[0], u[-1] = 0.0, 1.0
    funs = {ph.name: _output_function(setup, ph) for ph in setup.phases}
    cols, ys = [], []
    for uk in u:
        y = lay.physical(lay.node_matrix([uk]) @ x, 1)
        ys.append(y)
        cols.append([np.asarray(v) for v in funs[_phase_of(setup, uk).name](y, p)])
    stack = lambda k: np.hstack([c[k] for c in cols])  # noqa: E731
    # a ZMP needs a vertical reaction: below 1 % of body weight (a flight, the instant of
    # touch-down from one) it is undefined, NaN
    fy = stack(5)[1] + stack(7)[1]
    zmp, margin = stack(9), np.array([output_margin(c) for c in cols])
    off = fy < NO_ZMP_BELOW_BW * setup.body.mass * setup.body.gravity
    zmp[:, off], margin[off] = np.nan, np.nan
    spans = [ph for ph in setup.phases if ph.end > ph.start]
    durations = (lay.warp.durations_matrix @ rates if rates is not None
                 else np.array([(ph.end - ph.start) * lay.duration for ph in spans]))
    return {"t": t, "phase_durations": dict(zip([ph.name for ph in spans], map(float, durations))), "q": stack(0), "qd": stack(1), "qdd": stack(2), "tau": stack(3), "tau_raw": stack(4),
            "grf": {"r": (stack(5), stack(6)), "l": (stack(7), stack(8))}, "zmp": zmp, "margin": margin,
            "com": stack(11), "tau_passive": stack(12), "zmp_height": stack(13).ravel(), "tau_active": stack(3) - stack(12), "phase": [_phase_of(setup, uk).name for uk in u], "y": np.column_stack(ys), "p": np.asarray(p, float)}


def grid_profiles(setup, ev):
    """The profiles table (predyn.tasks.case_tables.profiles_table) of an evaluated grid."""
    return profiles_table(setup.model, ev["t"], ev["q"], ev["qd"], ev["qdd"], ev["tau"])


def grf_table(ev):
    frames = []
    for side in ("r", "l"):
        f, cop = ev["grf"][side]
        on = np.any(f != 0.0, axis=0)
        frames.append(pd.DataFrame({"time": ev["t"], "foot": side, "fx": f[0], "fy": f[1], "fz": f[2],
                                    "cop_x": np.where(on, cop[0], np.nan), "cop_z": np.where(on, cop[1], np.nan)}))
    return pd.concat(frames, ignore_index=True).sort_values(["time", "foot"], kind="stable").reset_index(drop=True)


ZMP_INSIDE_TOL = 1e-6  # m: a grid point's ZMP counts as inside within this of an edge


def _with_zmp(ev):
    """The grid points that have a ZMP (not those of a flight phase)."""
    return np.isfinite(ev["zmp"][0])


def zmp_table(ev, tol=ZMP_INSIDE_TOL):
    """The ZMP at the grid points in contact (a flight has none: its points are left out)."""
    k = _with_zmp(ev)
    return pd.DataFrame({"time": ev["t"][k], "x": ev["zmp"][0][k], "z": ev["zmp"][1][k], "inside": ev["margin"][k] >= -tol,
                         "margin": ev["margin"][k], "phase": np.asarray(ev["phase"])[k]})


def zmp_checks(ev):
    """Summary columns of the ZMP on an evaluated grid: the share of points (in contact)
    inside their phase's polygon and the smallest margin (m)."""
    m = ev["margin"][_with_zmp(ev)]
    return {"zmp_inside_share": float(np.mean(m >= -ZMP_INSIDE_TOL)), "min_zmp_margin_m": float(np.min(m))}


def gait_checks(setup, ev):
    """Physics checks of a periodic step on the grid (summary columns): the vertical
    impulse over the step / (m g T) (1 for a periodic gait: the vertical momentum returns),
    the peak vertical ground reaction (body weights), and the largest virtual force or
    moment over the flight phases' points (body weights, body weight x leg length; 0 when
    the gait has no flight)."""
    bw = setup.body.mass * setup.body.gravity
    fy = ev["grf"]["l"][0][1] + ev["grf"]["r"][0][1]
    flight = np.array([not _phase_named(setup, ph).supports for ph in ev["phase"]])
    v = setup.body.virtual
    scale = np.r_[np.full(3, bw), np.full(3, bw * _leg_length(setup))][:, None]
    resid = np.abs(ev["tau_raw"][v][:, flight]) / scale if flight.any() else np.zeros((6, 1))
    return {"vertical_impulse_ratio": float(np.trapezoid(fy, ev["t"]) / (bw * (ev["t"][-1] - ev["t"][0]))),
            **{f"duration_{name}_s": d for name, d in ev["phase_durations"].items()},
            "peak_vertical_grf_bw": float(fy.max() / bw), "flight_share": float(flight.mean()),
            "max_flight_reaction_rel": float(resid.max())}


def _phase_named(setup, name):
    return next(ph for ph in setup.phases if ph.name == name)


def summary_rows(setup, stages, ev_by_stage):
    """One row per stage (the contract's columns plus body and gait numbers)."""
    rows = []
    bw = setup.body.mass * setup.body.gravity
    for stage, r in stages:
        ok = bool(r["success"])
        ev = ev_by_stage.get(stage)
        act = setup.body.actuated
        peak = float(np.max(np.abs(ev["tau"][act]))) if ok and ev is not None else float("nan")
        rows.append({
            "task": setup.task.name, "case": setup.name, "stage": stage, "status": r["status"], "success": ok,
            "objective": float(r["objective"]) if ok else float("nan"), "T": setup.layout.duration if ok else float("nan"),
            "iterations": int(r["iterations"]), "wall_s": float(r["wall_s"]), "n_variables": setup.nlp.n_variables,
            "n_constraints": setup.nlp.n_constraints, "max_violation": float(r["max_violation"]),
            "worst_constraint": r["worst_constraint"], "build_s": float(setup.build_s), "solve_s": float(r["solve_s"]),
            "peak_tau_Nm": peak, "body_mass_kg": setup.body.mass, **setup.summary_columns, "n_active_dofs": len(setup.body.active),
            "max_virtual_residual_rel": float(np.max(np.abs(ev["tau"][setup.body.virtual])) / (bw * _leg_length(setup)))
            if ok and ev is not None else float("nan"),
            "objective_terms": "constant" if stage == "feasible" else "+".join(f"{t.weight:g}*{t.name}" for t in setup.terms if t.mode == "cost"),
            # the optimal stage's starts (optimal_starts): how many, the objective of each
            # (NaN: failed) and the one kept (0: the feasible point)
            "optimal_starts": int(r.get("optimal_starts", 1)), "chosen_start": int(r.get("chosen_start", 0)),
            "start_objectives": " ".join(f"{v:.8g}" for v in r.get("start_objectives", [])),
            **(setup.summary_measures(ev) if ok and ev is not None else {}),
        })
        # a failed stage has no grid checks: the columns stay, empty
        for k in setup.summary_units:
            rows[-1].setdefault(k, float("nan"))
    return rows


def _leg_length(setup):
    m = setup.model
    n = m.ndof
    pos = np.asarray(setup.body.dyn.points(m.neutral, np.zeros(n), np.zeros(n))[0])
    names = setup.body.point_names
    return float(np.linalg.norm(pos[:, names.index("hip_r")] - pos[:, names.index("ankle_r")]))


# -- writing a case ---------------------------------------------------------------------
def mirror_full(setup, q, advance=True):
    """(n, N) joint values of the next step: sides swapped, lateral/rotational DOFs
    negated, pelvis_tx advanced by one step length (all 55 DOFs, frozen ones included)."""
    m = setup.model
    names = m.dof_names
    neg = setup.task.data.get("symmetry", {}).get("negate", [])
    from predyn.predict.terms import glob_match

    out = np.empty_like(q)
    for i, n in enumerate(names):
        k = names.index(mirror_name(n))
        sign = -1.0 if glob_match([n], neg) else 1.0
        out[i] = sign * q[k]
    if advance:
        out[names.index("pelvis_tx")] += float(setup.gait["step_length_m"])
        out[names.index("pelvis_ty")] += float(setup.gait.get("rise_m", 0.0))
    return out


def write_case(setup, stages, out, metadata, progress=None):
    """Write summary, profiles, grf, zmp, feasible_x (and solution_x, the setup's extra
    tables, recording, figures when their paths are in `out`) for a solved case, through
    predyn.tasks.case_tables.write_case_tables. out: {name: path}."""
    progress = progress or (lambda m: None)
    n_points = int(setup.task.data.get("output", {}).get("profile_points", 101))
    by_stage = dict(stages)
    use = "optimal" if by_stage["optimal"]["success"] else "feasible"
    sol = by_stage[use]
    ev = evaluate_grid(setup, sol["x"], sol["p"], n_points)
    evs = {s: (ev if s == use else evaluate_grid(setup, r["x"], r["p"], n_points)) for s, r in stages if r["success"]}
    rows = summary_rows(setup, stages, evs)
    meta = dict(metadata, solution_stage=use if sol["success"] else f"{use} (failed; the iterate, for diagnosis)")
    units = {**setup.summary_units, **SUMMARY_UNITS, "optimal_starts": "", "chosen_start": "", "start_objectives": "objective units",
             "objective": "", "worst_constraint": "", "peak_tau_Nm": "N m",
             "body_mass_kg": "kg", "n_active_dofs": "", "max_virtual_residual_rel": ""}
    g = grf_table(ev)
    # each foot's centre of pressure lies on the ground (or tread) under it
    tread = np.concatenate([[_phase_named(setup, ph).height(side) for side in ("l", "r")] for ph in ev["phase"]])  # grf_table: l, r per time
    g.insert(g.columns.get_loc("cop_z"), "cop_y", np.where(np.isnan(g["cop_x"]), np.nan, tread))
    z = zmp_table(ev)
    z.insert(2, "y", ev["zmp_height"][_with_zmp(ev)])  # the ground, or the plane of a stair's support
    tables = {"grf": (g, {}, "grf", None), "zmp": (z, {"margin": "m", "inside": "", "phase": ""}, "zmp", None),
              "feasible_x": named_table(setup, by_stage["feasible"], "feasible")}
    if "solution_x" in out:
        tables["solution_x"] = named_table(setup, sol, use)
    for name, (table, table_units) in setup.extra_tables(ev).items():
        if name in out:
            tables[name] = (table, table_units, None, None)
    files = {}
    if "recording" in out:
        files["recording"] = lambda path: setup.write_recording(ev, path, {k: str(v) for k, v in meta.items()})
    if "figures" in out:
        files["figures"] = lambda path: setup.write_figures(ev, rows, path)
    write_case_tables(out, meta, summary=rows, summary_units=units,
                      profiles=grid_profiles(setup, ev),
                      tables=tables, files=files)
    progress(f"wrote {Path(out['summary']).parent}")
    return ev, rows


def named_table(setup, result, stage):
    """A stage's solution as a named trajectory table, as write_case_tables' table entry
    (data, units, schema, metadata): one row per active DOF (`dof`), its control points
    P0..P{M-1} (rad or m); T, the stage and its success, and the auxiliary variables
    (JSON) in the metadata. `read_named` reads it back."""
    import json

    named = named_trajectory(setup, result["x"])
    P = named["P"]
    aux = {n: float(np.atleast_1d(named[n])[0]) for n in setup.layout.aux_names}
    return ({"dof": list(named["dof_names"]), **{f"P{k}": P[:, k] for k in range(P.shape[1])}},
            {f"P{k}": "rad or m" for k in range(P.shape[1])}, None,
            {"T_s": named["T"], "stage": stage, "success": str(bool(result["success"])), "aux": json.dumps(aux)})


def write_named(path, setup, result, meta, stage):
    """Write a stage's solution as a named trajectory table (`named_table`) at `path`,
    with the metadata `meta`."""
    write_case_tables({"x": path}, meta, tables={"x": named_table(setup, result, stage)})


def read_named(path):
    """(named trajectory for `map_named`, success) from a table of `write_named`."""
    import json

    from predyn.errors import InputError
    from predyn.io.tables import read_table

    df, _, meta = read_table(path)
    cols = sorted((c for c in df.columns if c.startswith("P") and c[1:].isdigit()), key=lambda c: int(c[1:]))
    if "dof" not in df.columns or not cols:
        raise InputError(path, "columns", "dof and control points P0, P1, ... (a table of write_named)", list(df.columns))
    named = {"dof_names": list(df["dof"]), "P": df[cols].to_numpy(float), "n_control": len(cols), **json.loads(meta.get("aux", "{}"))}
    return named, meta.get("success") == "True"


def _two_steps(setup, ev):
    """The step and its mirror image on one timeline, as `evaluate_grid`'s dict plus
    `mirrored` (per point: whether it belongs to the mirrored step). A stride is returned
    as it is."""
    n = ev["q"].shape[1]
    if int(setup.gait.get("steps", 1)) == 2:
        return dict(ev, mirrored=[False] * n)
    T, L = setup.layout.duration, float(setup.gait["step_length_m"])
    flip = np.array([[1.0], [1.0], [-1.0]])
    cat = lambda a, b: np.concatenate([a, b[..., 1:]], axis=-1)  # noqa: E731
    grf = {}
    for side, other in (("r", "l"), ("l", "r")):
        f2, c2 = ev["grf"][other]
        grf[side] = (cat(ev["grf"][side][0], f2 * flip), cat(ev["grf"][side][1], np.vstack([c2[0] + L, -c2[1]])))
    return {"t": cat(ev["t"], ev["t"] + T), "q": cat(ev["q"], mirror_full(setup, ev["q"])),
            "tau": cat(ev["tau"], mirror_full(setup, ev["tau"], advance=False)), "grf": grf,
            "zmp": cat(ev["zmp"], np.vstack([ev["zmp"][0] + L, -ev["zmp"][1]])), "margin": cat(ev["margin"], ev["margin"]),
            "phase": ev["phase"] + ev["phase"][1:], "mirrored": [False] * n + [True] * (n - 1)}


def grf_loads(grf):
    """The recording's GRF arrows: per foot {name, point (N, 3) at the COP on the ground
    (the origin while the foot is off it), force (N, 3)} from {side: (force, cop)}."""
    loads = []
    for side in ("r", "l"):
        f, c = grf[side]
        c = np.where(np.isnan(c), 0.0, c)
        loads.append({"name": f"grf_{side}", "point": np.vstack([c[0], np.zeros(c.shape[1]), c[1]]).T, "force": f.T})
    return loads


def write_walking_recording(setup, ev, path, properties):
    """Two steps on one timeline (the second mirrored; a stride as predicted), GRF arrows at
    the centres of pressure, the ZMP, and the support polygon of each time."""
    from predyn.io.recording import write_recording

    tl = _two_steps(setup, ev)
    loads = grf_loads(tl["grf"])
    zx, zz = tl["zmp"]
    zmp_pts = np.vstack([zx, np.zeros_like(zx), zz]).T
    write_recording(path, setup.model, tl["t"], tl["q"].T, tl["tau"].T, loads=loads, properties=properties, dynamics=setup.body.dyn,
                    extra_scalars={"zmp/margin_m": tl["margin"], "zmp/x_m": zx, "zmp/z_m": zz},
                    markers={"zmp": zmp_pts[:, None, :]}, polygons={"support_polygon": _polygons(setup, tl)})


def _polygons(setup, tl):
    """Per time point of a timeline (_two_steps): the support polygon's vertices (k, 3)."""

    order = next((t.order for t in setup.terms if t.kind == "zmp_support"), {})
    q = tl["q"]
    pos = np.asarray(setup.body.dyn.points.map(q.shape[1])(q, np.zeros_like(q), np.zeros_like(q))[0])
    names = setup.body.point_names
    npts = len(names)
    out = []
    for k, (ph, mirrored) in enumerate(zip(tl["phase"], tl["mirrored"])):
        block = pos[:, k * npts : (k + 1) * npts]
        verts = [mirror_name(v) if mirrored else v for v in order.get(ph, [])]
        out.append(np.array([block[:, names.index(v)] * np.array([1.0, 0.0, 1.0]) for v in verts]).reshape(-1, 3))
    return out


def case_metadata(setup, params, task_file, **extra):
    """Provenance for a whole-body case's tables (predyn.tasks.outputs.case_metadata, plus
    the active DOF count and the phases)."""
    from predyn.tasks.outputs import case_metadata as prediction_metadata

    return prediction_metadata(setup.task, setup, params, task_file, active_dofs=len(setup.body.active),
                               phases=[ph.name for ph in setup.phases], **extra)
