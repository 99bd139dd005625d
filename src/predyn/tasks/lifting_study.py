"""Studies of the lifting task (issue 11 sec. 2 and 4; book ch. 8): the effort-stability
Pareto front, box mass against strength percentile, and repeated lifts with fatigue in
the loop.

- `pareto_front`: one build of a lifting case; for each w1 the weights w1 (effort) and
  w2 = 1 - w1 (stability) as the NLP parameters `cost_weight:effort`,
  `cost_weight:stability`; ONE normalisation for all points (`cost_scale:*` =
  wholebody_run.cost_scales at the first point's feasible solution), so that the weighted
  sums of all points are the same two functions; each point after the first warm started
  from its neighbour's optimum. The front's values are the raw (unnormalised) term values
  (wholebody_run.term_costs): effort = int sum_j (tau_j / tau_max_j)^2 dt [s] (the
  `joint_torques` cost, torques normalised by the task's torque limits), stability = int
  sum_edges m_e^2 dt [m^2 s] (the `zmp_support` cost, m_e the ZMP's signed distance to
  edge e of the support polygon, book eq. 8.19). Both are minimised.
- `mass_strength_study`: each (box mass, strength percentile) one build with a
  `strength_limits` path term at that percentile (surfaces from the strength stage's
  results/strength/fits.parquet); warm started along the mass axis; a point whose
  feasibility stage fails is the answer "cannot lift" with the binding constraint and
  joint, not an error.
- `repeated_lifts`: the predictor of predyn.fatigue.repeated.repeat_lifts: one build with
  a `strength_limits` term (50th percentile), the residual capacity per region passed
  through the NLP parameters `strength_capacity:<region>`, each lift warm started from the
  previous lift's solution, one normalisation (from the first lift) for all lifts.

Outputs (writers below): results/studies/_aggregate/lifting_pareto/pareto.parquet (+
pareto.png), results/studies/_aggregate/lifting_mass_strength/mass_strength.parquet (+
figure), results/fatigue/repeated/<case>.parquet (+ figure; predyn.fatigue.repeated).
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd

from predyn.errors import InputError
from predyn.studies import registry, runner

EFFORT, STABILITY = "effort", "stability"
#: w1 = 1, 0.9, ..., 0: solved from the effort-only end (measured: w1 = 0, stability only, from
#: the initial guess stopped at IPOPT's 500 iterations; from its neighbour it starts near its optimum)
DEFAULT_W1 = tuple(round(0.1 * k, 10) for k in range(10, -1, -1))
STRENGTH_SURFACES = "results/strength/fits.parquet"
PEAK_DOFS = {"hip": ("hip_flexion_r", "hip_flexion_l"), "knee": ("knee_flexion_r", "knee_flexion_l"),
             "ankle": ("ankle_dorsiflexion_r", "ankle_dorsiflexion_l"), "lumbar": ("spine1_flexion",)}
LUMBAR_DOF = "spine1_flexion"
CANNOT_LIFT, CAN_LIFT = "cannot lift", "can lift"

PARETO_UNITS = {"w1": "1", "w2": "1", EFFORT: "s", STABILITY: "m^2 s", "effort_normalised": "1", "stability_normalised": "1",
                "objective": "1", "status": "", "feasible_status": "", "success": "", "iterations": "1",
                "feasible_iterations": "1", "solve_s": "s", "wall_s": "s", "build_s": "s", "max_violation": "constraint units",
                "worst_constraint": "", "start_from_w1": "1", "solve_order": "1", "attempts": "1",
                "first_status": "", "first_wall_s": "s", "dominated": ""}
PARETO_DESCRIPTIONS = {
    "w1": "weight of the normalised effort (cost_weight:effort); w2 = 1 - w1 that of the normalised stability",
    EFFORT: "dynamic effort at the optimum: int sum_j (tau_j / tau_max_j)^2 dt (joint_torques cost, unnormalised) [s]",
    STABILITY: "stability at the optimum: int sum_e margin_e^2 dt (zmp_support cost, unnormalised) [m^2 s]",
    "effort_normalised": "effort / cost_scale:effort (the one normalisation shared by all points)",
    "stability_normalised": "stability / cost_scale:stability",
    "objective": "w1 N(effort) + w2 N(stability) at the optimum",
    "status": "the optimal stage's IPOPT status (or why it was skipped)",
    "iterations": "IPOPT iterations of the optimal stage",
    "feasible_iterations": "IPOPT iterations of the feasibility stage (from the start point)",
    "solve_s": "IPOPT time of both stages [s]",
    "wall_s": "wall time of the point's solve call, both stages (build excluded) [s]",
    "build_s": "the one build's time, on the first point only [s]",
    "start_from_w1": "w1 of the point whose optimum was the start (NaN: the task's initial guess)",
    "solve_order": "position of the point in the solve sequence (0: the first, from the task's initial guess)",
    "attempts": "2: the point failed in the sweep and was solved again from another neighbour (retry)",
    "first_status": "the optimal stage's status of the first attempt",
    "dominated": "dominated among the successful points (minimising both); NA for a failed point",
}


# -- Pareto front ------------------------------------------------------------------------
def dominated(points):
    """Which points are dominated, minimising every coordinate (pure function).

    points: sequence of coordinate tuples (e.g. (effort, stability)); a point that is None
    or has a non-finite coordinate is a failed point: its answer is None (not judged, and
    it dominates nothing). A point is dominated when another valid point is <= in every
    coordinate and < in at least one; equal points do not dominate each other.
    Returns a list of True / False / None, one per point.
    """
    pts = []
    for p in points:
        a = None if p is None else np.asarray(p, float).ravel()
        pts.append(a if a is not None and a.size and np.all(np.isfinite(a)) else None)
    out = []
    for i, a in enumerate(pts):
        if a is None:
            out.append(None)
            continue
        out.append(any(b is not None and j != i and np.all(b <= a) and np.any(b < a) for j, b in enumerate(pts)))
    return out


def monotonicity(w1, effort, stability, rtol=1e-6):
    """Along falling w1 (successful points only, sorted by w1 descending): is effort
    non-decreasing and stability non-increasing? Steps against the trend smaller than
    rtol x the value's range count as ties. Returns {monotone, effort_monotone,
    stability_monotone, violations: ['w1 a -> b: effort ...']}."""
    d = pd.DataFrame({"w1": w1, "e": effort, "s": stability}).dropna().sort_values("w1", ascending=False, kind="stable")
    out = {"effort_monotone": True, "stability_monotone": True, "violations": []}
    for col, name, sign in (("e", EFFORT, 1.0), ("s", STABILITY, -1.0)):
        v = d[col].to_numpy()
        tol = rtol * max(float(np.ptp(v)) if v.size else 0.0, 1e-300)
        for k in range(1, v.size):
            if sign * (v[k] - v[k - 1]) < -tol:
                out[f"{name}_monotone"] = False
                out["violations"].append(f"w1 {d.w1.iloc[k - 1]:g} -> {d.w1.iloc[k]:g}: {name} {v[k - 1]:.6g} -> {v[k]:.6g}")
    out["monotone"] = out["effort_monotone"] and out["stability_monotone"]
    return out


def _solver_defaults(build, solve, costs, scales):
    from predyn.tasks.lifting import build_lifting_case
    from predyn.tasks.wholebody_run import cost_scales, solve_stages, term_costs

    return build or build_lifting_case, solve or solve_stages, costs or term_costs, scales or cost_scales


def _check_w1(w1_values, where):
    w = [float(v) for v in w1_values]
    if not w or any(not (0.0 <= v <= 1.0) for v in w) or len(set(w)) != len(w):
        raise InputError(where, "w1_values", "distinct weights in [0, 1]", list(w1_values))
    return w


def pareto_front(task, case="box_9kg", w1_values=DEFAULT_W1, root=".", progress=None, *, retry=True, build=None, solve=None,
                 costs=None, scales=None):
    """The effort-stability front of a lifting case (module docstring).

    task: WholeBodyTask (load_lifting_task) or the task file's path; case: its case name;
    w1_values: effort weights in [0, 1], solved in this order, each from the previous
    successful point's optimum. retry: after the sweep, a point that failed is solved once
    more from the optimum of its nearest successful neighbour on the other side (or the
    nearest one it was not started from); its row is then that attempt's (`attempts` 2).
    build, solve, costs, scales: injectable for tests (defaults build_lifting_case,
    solve_stages, term_costs, cost_scales).
    Returns (DataFrame one row per w1, sorted by w1, `solve_order` the order solved;
    metadata dict: the shared normalisation, monotonicity, number of non-dominated
    points, build time).
    """
    say = progress or (lambda m: None)
    build, solve, costs, scales = _solver_defaults(build, solve, costs, scales)
    w1s = _check_w1(w1_values, getattr(task, "path", task))
    setup = build(task, case, root, progress)
    # the normalisation of every point: the first point's feasible solution (the same
    # reference solve_stages normalised that point by); the optima by w1
    cont = runner.Continuation(scales)
    weight = registry.REGISTRY["w1"]

    def point(k, w1, start_w1):
        start = None if np.isnan(start_w1) else cont.start(start_w1)
        stages, wall, params = runner.solve_point(cont, setup, weight.apply(setup, w1), solve, progress, start)
        feas, opt = stages["feasible"], stages["optimal"]
        ok = bool(opt["success"])
        vals = costs(setup, opt["x"], params) if ok else {}
        e, s = float(vals.get(EFFORT, np.nan)), float(vals.get(STABILITY, np.nan))
        sc = cont.shared or {}
        say(f"pareto w1 = {w1:g}: {opt['status']}, effort {e:.6g} s, stability {s:.6g} m^2 s, "
            f"{int(opt['iterations'])} iterations, {wall:.1f} s wall")
        if ok:
            cont.keep(setup, w1, opt["x"], opt)
        return {"w1": w1, "w2": 1.0 - w1, EFFORT: e, STABILITY: s,
                "effort_normalised": e / sc.get(f"cost_scale:{EFFORT}", np.nan),
                "stability_normalised": s / sc.get(f"cost_scale:{STABILITY}", np.nan),
                "objective": float(opt.get("objective", np.nan)) if ok else np.nan, "status": str(opt["status"]),
                "feasible_status": str(feas["status"]), "success": ok, "iterations": int(opt["iterations"]),
                "feasible_iterations": int(feas["iterations"]),
                "solve_s": float(feas["solve_s"]) + float(opt["solve_s"]), "wall_s": wall,
                "build_s": float(getattr(setup, "build_s", np.nan)) if k == 0 else np.nan,
                "max_violation": float(opt["max_violation"]), "worst_constraint": str(opt.get("worst_constraint", "")),
                "start_from_w1": start_w1, "solve_order": k, "attempts": 1, "first_status": str(opt["status"]),
                "first_wall_s": wall}

    rows, last = [], float("nan")
    for k, w1 in enumerate(w1s):
        rows.append(point(k, w1, last))
        if rows[-1]["success"]:
            last = w1
    if retry:
        n = len(rows)
        for i, r in enumerate(list(rows)):
            if r["success"] or not cont.optima:
                continue
            tried = r["start_from_w1"]
            cands = sorted((w for w in cont.optima if w != tried), key=lambda w: (abs(w - r["w1"]), w))
            other = [w for w in cands if not np.isnan(tried) and (w - r["w1"]) * (tried - r["w1"]) < 0]
            pick = (other or cands or [None])[0]
            if pick is None:
                continue
            new = point(n, r["w1"], pick)
            n += 1
            new.update(attempts=2, first_status=r["first_status"], first_wall_s=r["wall_s"], build_s=r["build_s"])
            rows[i] = new
    df = pd.DataFrame(rows).sort_values("w1", kind="stable").reset_index(drop=True)
    dom = dominated([(r[EFFORT], r[STABILITY]) if r["success"] else None for r in df.to_dict("records")])
    df["dominated"] = pd.array(dom, dtype="boolean")
    mono = monotonicity(df.w1, df[EFFORT].where(df.success), df[STABILITY].where(df.success))
    shared = cont.shared
    meta = {"task": getattr(setup.task, "name", str(task)), "case": case, "normalisation": shared or {},
            "normalisation_from": f"feasible solution of the first point (w1 = {w1s[0]:g})",
            "n_points": len(df), "n_success": int(df.success.sum()), "n_nondominated": int((df.dominated == False).sum()),  # noqa: E712
            "monotone": mono["monotone"], "effort_monotone": mono["effort_monotone"],
            "stability_monotone": mono["stability_monotone"], "monotonicity_violations": mono["violations"],
            "build_s": float(getattr(setup, "build_s", np.nan)), "columns": PARETO_DESCRIPTIONS}
    return df, meta


def write_pareto(path, df, meta, metadata=None):
    """results/studies/_aggregate/lifting_pareto/pareto.parquet (PARETO_UNITS)."""
    df = df.copy()
    df["dominated"] = df["dominated"].astype("boolean")
    return runner.write_rows(path, df, PARETO_UNITS, {"study": "lifting_pareto", **meta, **(metadata or {})})


def pareto_figure(df, meta=None):
    """Left: stability against effort, each point labelled with its w1; non-dominated,
    dominated and (listed in the legend) failed points marked apart. Right: both terms
    against w1. One legend outside the axes."""
    from matplotlib.figure import Figure

    from predyn.io.figures import legend_outside

    fig = Figure(figsize=(11, 4.5))
    ax, bx = fig.subplots(1, 2)
    ok = df[df.success]
    nd, dm = ok[ok.dominated == False], ok[ok.dominated == True]  # noqa: E712
    line = nd.sort_values(EFFORT)
    ax.plot(line[EFFORT], line[STABILITY], "-", color="C0", lw=1, label="front (non-dominated, joined)")
    ax.plot(nd[EFFORT], nd[STABILITY], "o", color="C0", label="non-dominated point")
    ax.plot(dm[EFFORT], dm[STABILITY], "s", mfc="none", color="C3", label="dominated point")
    for _, r in ok.iterrows():
        ax.annotate(f"{r.w1:g}", (r[EFFORT], r[STABILITY]), textcoords="offset points", xytext=(4, 4), fontsize=7)
    failed = df[~df.success]
    if len(failed):
        ax.plot([], [], "x", color="k", label="failed: w1 = " + ", ".join(f"{w:g}" for w in failed.w1))
    ax.set_xlabel("effort, int sum (tau / tau_max)^2 dt [s]")
    ax.set_ylabel("stability, int sum ZMP edge distance^2 dt [m^2 s]")
    title = "effort vs stability (labels: w1)"
    if meta is not None:
        title += f"\n{meta.get('n_nondominated', '?')} non-dominated, monotone: {meta.get('monotone', '?')}"
    ax.set_title(title, fontsize=9)
    bx.plot(ok.w1, ok["effort_normalised"], "o-", color="C1", label="effort / effort at the reference")
    bx.plot(ok.w1, ok["stability_normalised"], "^-", color="C2", label="stability / stability at the reference")
    bx.set_xlabel("effort weight w1 [-] (w2 = 1 - w1)")
    bx.set_ylabel("normalised term [-]")
    bx.set_title("terms against w1 (normalised by the shared reference)", fontsize=9)
    legend_outside(fig, [ax, bx])
    return fig


def plot_pareto(df, path, meta=None):
    from predyn.io.figures import save_figure

    return save_figure(pareto_figure(df, meta), path)


# -- box mass x strength percentile -------------------------------------------------------
def binding_joint(label):
    """The DOF named by a constraint row label: 'joint_torques@stance[5] hip_flexion_r' ->
    'hip_flexion_r'; 'strength_limits@stance[3] strength_limits:knee_flexion_r:extension'
    -> 'knee_flexion_r' (direction dropped); '' when the row names no DOF."""
    head, _, name = str(label or "").partition(" ")
    if "@" not in head or not name:
        return ""
    if name.startswith("strength_limits:"):
        name = name.split(":")[1]
    return name if "[" not in name else ""


def binding_direction(label):
    """'flexion' / 'extension' of a strength_limits row label, '' otherwise."""
    name = str(label or "").rsplit(" ", 1)[-1]
    return name.split(":")[2] if name.startswith("strength_limits:") and name.count(":") == 2 else ""


TORQUE_ROWS = ("strength_limits@", "joint_torques@")


def torque_binding(setup, x, p):
    """At an iterate x (a failed solve's), the torque or strength row nearest to binding:
    the `strength_limits` / `joint_torques` row with the largest violation [N m] (> 0:
    violated; <= 0: the smallest slack). Returns (row label, violation N m), ("", NaN)
    without such rows (or without an NLP: a fake setup)."""
    nlp = getattr(setup, "nlp", None)
    if nlp is None or not hasattr(nlp, "glabels"):
        return "", float("nan")
    idx = [i for i, lab in enumerate(nlp.glabels) if lab.startswith(TORQUE_ROWS)]
    if not idx:
        return "", float("nan")
    g = np.asarray(nlp.fg(x, p)[1]).ravel()
    with np.errstate(invalid="ignore"):
        v = np.maximum(nlp.lbg - g, g - nlp.ubg) * np.abs(nlp.gscale)
    k = max(idx, key=lambda i: v[i])
    return nlp.glabels[k], float(v[k])


def strength_term_spec(percentile, surfaces=STRENGTH_SURFACES, **extra):
    """The `strength_limits` path term of a lifting case at a strength percentile."""
    return registry.strength_term_spec(percentile, surfaces, **extra)


def strength_overrides(task, case, percentile, surfaces=STRENGTH_SURFACES, mass_kg=None):
    """Case overrides for build_lifting_case: the case's terms plus the strength term (and
    the box mass, kg, when given): the registry's `percentile` and `box_mass_kg`."""
    values = {"percentile": percentile} if mass_kg is None else {"percentile": percentile, "box_mass_kg": mass_kg}
    return runner.point_overrides(values, {"task": task, "case": case, "surfaces": surfaces})


def lift_measures(setup, ev):
    """Strategy numbers of a solved lift on its profile grid: hip and knee flexion [deg]
    (right side) at the box's lowest point (minimum of the box centre's height, as in
    box.parquet), peak |tau| [N m] of hip, knee, ankle (larger side) and lumbar
    (spine1_flexion), and the box's lowest height [m] and its time [s]."""
    from predyn.tasks.lifting_outputs import add_box

    ev = add_box(setup, ev)
    names = setup.model.dof_names
    k = int(np.argmin(ev["box_centre"][1]))
    out = {"hip_flexion_deg": float(np.rad2deg(ev["q"][names.index("hip_flexion_r"), k])),
           "knee_flexion_deg": float(np.rad2deg(ev["q"][names.index("knee_flexion_r"), k])),
           "box_lowest_m": float(ev["box_centre"][1, k]), "box_lowest_t_s": float(ev["t"][k])}
    for key, dofs in PEAK_DOFS.items():
        out[f"peak_tau_{key}_Nm"] = float(max(np.max(np.abs(ev["tau"][names.index(d)])) for d in dofs))
    return out


MASS_STRENGTH_UNITS = {"box_mass_kg": "kg", "percentile": "%", "status": "", "success": "", "solver_status": "",
                       "feasible_status": "", "optimal_success": "", "binding": "", "binding_joint": "", "binding_direction": "",
                       "binding_torque_row": "", "binding_torque_violation_Nm": "N m", "max_violation": "constraint units", "hip_flexion_deg": "deg", "knee_flexion_deg": "deg",
                       "box_lowest_m": "m", "box_lowest_t_s": "s", "peak_tau_hip_Nm": "N m", "peak_tau_knee_Nm": "N m",
                       "peak_tau_ankle_Nm": "N m", "peak_tau_lumbar_Nm": "N m", "solution_stage": "", "iterations": "1",
                       "build_s": "s", "solve_s": "s", "wall_s": "s", "start_from_kg": "kg"}


def _point_row(setup, stages, evaluate, measures):
    """The outcome columns of one solved point (see mass_strength_study)."""
    feas, opt = stages["feasible"], stages["optimal"]
    row = {"feasible_status": str(feas["status"]), "optimal_success": bool(opt["success"]),
           "iterations": int(feas["iterations"]) + int(opt["iterations"]),
           "solve_s": float(feas["solve_s"]) + float(opt["solve_s"])}
    nan = float("nan")
    empty = {"hip_flexion_deg": nan, "knee_flexion_deg": nan, "box_lowest_m": nan, "box_lowest_t_s": nan,
             **{f"peak_tau_{k}_Nm": nan for k in PEAK_DOFS}}
    if not feas["success"]:
        label = str(feas.get("worst_constraint", ""))
        trow, tviol = torque_binding(setup, feas["x"], feas["p"])
        # the worst row names the joint when it is a torque or strength row; else the
        # torque/strength row nearest to binding at the failed iterate does
        named = label if binding_joint(label) else trow
        row.update(status=CANNOT_LIFT, success=False, solver_status=str(feas["status"]), binding=label,
                   binding_joint=binding_joint(named), binding_direction=binding_direction(named),
                   binding_torque_row=trow, binding_torque_violation_Nm=tviol,
                   max_violation=float(feas["max_violation"]), solution_stage="", **empty)
        return row, None
    use = opt if opt["success"] else feas
    row.update(status=CAN_LIFT, success=True, solver_status=str(opt["status"]), binding="", binding_joint="",
               binding_direction="", binding_torque_row="", binding_torque_violation_Nm=nan, max_violation=float(use["max_violation"]),
               solution_stage="optimal" if opt["success"] else "feasible (optimal stage failed)")
    row.update(measures(setup, evaluate(setup, use["x"], use["p"])))
    return row, use["x"]


def _evaluate(setup, x, p):
    from predyn.tasks.wholebody_run import evaluate_grid

    return evaluate_grid(setup, x, p, int(setup.task.data.get("output", {}).get("profile_points", 101)))


def mass_strength_study(task, masses, percentiles, case="box_9kg", root=".", surfaces=STRENGTH_SURFACES, progress=None, *,
                        build=None, solve=None, scales=None, evaluate=None, measures=None):
    """Box mass [kg] x strength percentile [%] of a lifting case (module docstring).

    Each point: build_lifting_case with overrides (box.mass_kg, the case's terms plus a
    `strength_limits` term at the percentile, `surfaces` relative to `root`); the masses
    of one percentile in ascending order, each warm started from the previous successful
    mass's solution. One normalisation for the whole study (cost_scale:* from the first
    point whose feasibility stage succeeds), so that all points weigh effort and stability
    alike. A point whose feasibility stage fails is the answer "cannot lift": status
    'cannot lift', `binding` the worst constraint's row label and `binding_joint` its DOF.
    Returns (DataFrame, metadata dict).
    """
    from predyn.tasks.lifting import load_lifting_task

    say = progress or (lambda m: None)
    build, solve, _, scales = _solver_defaults(build, solve, None, scales)
    evaluate, measures = evaluate or _evaluate, measures or lift_measures
    task = task if hasattr(task, "case") else load_lifting_task(task)
    masses = sorted(float(m) for m in masses)
    pcts = [float(p) for p in percentiles]
    if not masses or not pcts:
        raise InputError(task.path, "masses, percentiles", "at least one box mass and one percentile", (masses, pcts))
    cont, rows = runner.Continuation(scales), []
    for pct in pcts:
        start, start_kg = None, float("nan")
        for m in masses:
            t0 = time.perf_counter()
            setup = build(task, case, root, progress, strength_overrides(task, case, pct, surfaces, m))
            stages, _, _ = runner.solve_point(cont, setup, {}, solve, progress, start)
            row, x = _point_row(setup, stages, evaluate, measures)
            rows.append({"box_mass_kg": m, "percentile": pct, **row, "build_s": float(getattr(setup, "build_s", np.nan)),
                         "wall_s": time.perf_counter() - t0, "start_from_kg": start_kg})
            say(f"mass {m:g} kg, percentile {pct:g}: {row['status']} ({row['solver_status']})"
                + (f", binding {row['binding']}" if row["binding"] else ""))
            if x is not None:
                start, start_kg = cont.keep(setup, (pct, m), x), m
    df = pd.DataFrame(rows)
    cols = ["box_mass_kg", "percentile", "status", "success", "binding_joint", "binding_direction", "binding", "binding_torque_row"]
    df = df[cols + [c for c in df.columns if c not in cols]]
    meta = {"study": "lifting_mass_strength", "task": task.name, "case": case, "surfaces": str(surfaces),
            "normalisation": cont.shared or {}, "n_cannot_lift": int((df.status == CANNOT_LIFT).sum()),
            "cannot_lift": [f"{r.box_mass_kg:g} kg at P{r.percentile:g}: {r.binding_joint or r.binding}"
                            + (f" ({r.binding_direction})" if r.binding_direction else "")
                            for r in df[df.status == CANNOT_LIFT].itertuples()]}
    return df, meta


def write_mass_strength(path, df, meta, metadata=None):
    return runner.write_rows(path, df, MASS_STRENGTH_UNITS, {**meta, **(metadata or {})})


def mass_strength_figure(df):
    """Per percentile against box mass [kg]: peak hip, knee, lumbar torque [N m] and hip,
    knee flexion at the lowest point [deg]; cannot-lift points marked x at the bottom
    (shifted 0.3 kg per percentile so that they do not hide each other)."""
    from matplotlib.figure import Figure

    from predyn.io.figures import legend_outside

    fig = Figure(figsize=(11, 6.5))
    axs = fig.subplots(2, 3, sharex=True).ravel()
    panels = [("peak_tau_hip_Nm", "peak hip torque [N m]"), ("peak_tau_knee_Nm", "peak knee torque [N m]"),
              ("peak_tau_lumbar_Nm", "peak lumbar torque [N m]"), ("peak_tau_ankle_Nm", "peak ankle torque [N m]"),
              ("hip_flexion_deg", "hip flexion at lowest point [deg]"), ("knee_flexion_deg", "knee flexion at lowest point [deg]")]
    for j, (pct, g) in enumerate(df.groupby("percentile", sort=True)):
        g = g.sort_values("box_mass_kg")
        ok, bad = g[g.success], g[~g.success]
        for ax, (col, label) in zip(axs, panels):
            ax.plot(ok.box_mass_kg, ok[col], "o-", color=f"C{j}", label=f"P{pct:g} strength")
            if len(bad):
                y0 = np.nanmin(df[col]) if np.isfinite(np.nanmin(df[col].to_numpy(float))) else 0.0
                # side by side (0.3 kg apart) where several percentiles fail at one mass
                ax.plot(bad.box_mass_kg + 0.3 * (j - 1), np.full(len(bad), y0), "x", color=f"C{j}", ms=9, mew=2,
                        label=f"P{pct:g}: cannot lift")
            ax.set_ylabel(label)
    for ax in axs[3:]:
        ax.set_xlabel("box mass [kg]")
    fig.suptitle("lifting: box mass x strength percentile (x: cannot lift)")
    legend_outside(fig, axs)
    return fig


def plot_mass_strength(df, path):
    from predyn.io.figures import save_figure

    return save_figure(mass_strength_figure(df), path)


# -- repeated lifts with fatigue in the loop ---------------------------------------------
class LiftPredictor:
    """predict(capacity) for predyn.fatigue.repeated.repeat_lifts over one build of a
    lifting case with a `strength_limits` term (module docstring). Calls: {region:
    residual capacity 0-1} -> LiftOutcome. Keeps the previous lift's solution (warm start)
    and the normalisation of the first lift."""

    def __init__(self, setup, progress=None, *, solve=None, scales=None, evaluate=None, measures=None):
        _, self.solve, _, self.scales = _solver_defaults(None, solve, None, scales)
        self.evaluate, self.measures = evaluate or _evaluate, measures or lift_measures
        self.setup, self.progress = setup, progress
        self.term = next((t for t in setup.terms if t.kind == "strength_limits"), None)
        if self.term is None:
            raise InputError(setup.task.path, f"cases.{setup.name}.terms", "a strength_limits term for the fatigue loop")
        self.cont, self.start, self.calls = runner.Continuation(self.scales), None, []

    @property
    def shared(self):
        """The one normalisation (from the first lift's feasible solution), None before."""
        return self.cont.shared

    @property
    def regions(self):
        return self.term.regions

    def __call__(self, capacity):
        from predyn.fatigue.repeated import LiftOutcome

        setup = self.setup
        capacities = registry.REGISTRY["strength_capacity"].apply(setup, capacity, {"regions": self.regions})
        stages, wall, params = runner.solve_point(self.cont, setup, capacities, self.solve, self.progress, self.start)
        feas, opt = stages["feasible"], stages["optimal"]
        self.calls.append({"capacity": dict(capacity), "wall_s": wall,
                           "solve_s": float(feas["solve_s"]) + float(opt["solve_s"]), "status": str(opt["status"]),
                           "feasible_status": str(feas["status"]), "warm": self.start is not None})
        if not feas["success"]:
            label = str(feas.get("worst_constraint", ""))
            trow, tviol = torque_binding(setup, feas["x"], feas.get("p", params))
            self.calls[-1].update(binding_torque_row=trow, binding_torque_violation_Nm=tviol)
            if not binding_joint(label) and trow:
                label = f"{label} (torque row nearest to binding: {trow}, {tviol:.3g} N m)"
            return LiftOutcome(False, f"cannot lift: {feas['status']}", binding=label)
        use = opt if opt["success"] else feas
        ev = self.evaluate(setup, use["x"], use["p"])
        m = self.measures(setup, ev)
        tl = self.term.intensity(ev["q"].T, ev["qd"].T, ev["tau"].T)
        # between the NLP's nodes the profile may exceed the bound by round-off: the fatigue
        # model takes target loads in [0, 1]
        self.calls[-1]["max_raw_intensity"] = float(max(np.max(v) for v in tl.values()))
        tl = {r: np.clip(v, 0.0, 1.0) for r, v in tl.items()}
        self.start = self.cont.keep(setup, "previous lift", use["x"], use if use is opt else None)
        status = str(opt["status"]) if opt["success"] else f"feasible only (optimal: {opt['status']})"
        return LiftOutcome(True, status, np.asarray(ev["t"], float), tl, m["hip_flexion_deg"], m["knee_flexion_deg"],
                           m["peak_tau_lumbar_Nm"])


def repeated_lifts(task, case, period_s, n_lifts, root=".", percentile=50.0, surfaces=STRENGTH_SURFACES,
                   constants="config/fatigue/constants.yaml", fatigue_fit="results/fatigue/fit.parquet", fatigue_params=None,
                   progress=None, *, build=None, solve=None, source="published", fit="abs_10_90"):
    """The same lift repeated every period_s [s], n_lifts times, fatigue in the loop.

    One build of `case` with a `strength_limits` term at `percentile`; lift duration =
    the case's duration_s; F, R, L per region from the fatigue stage (fatigue_models:
    published where available, else fitted; `fatigue_params` overrides). Returns
    (predyn.fatigue.repeated.RepeatedLifts, LiftPredictor: its `calls` hold per-lift
    timings and the largest raw intensity before clipping to 1).
    """
    from pathlib import Path

    from predyn.fatigue.repeated import fatigue_models, repeat_lifts
    from predyn.tasks.lifting import load_lifting_task

    build = build or _solver_defaults(None, None, None, None)[0]
    task = task if hasattr(task, "case") else load_lifting_task(task)
    setup = build(task, case, root, progress, strength_overrides(task, case, percentile, surfaces))
    pred = LiftPredictor(setup, progress, solve=solve)
    regions = pred.regions
    if fatigue_params is None:
        fatigue_params = fatigue_models(regions, Path(root) / constants, Path(root) / fatigue_fit, source, fit)
    res = repeat_lifts(pred, regions, fatigue_params, period_s, float(setup.layout.duration), n_lifts, progress)
    return res, pred


def write_repeated_case(path, result, predictor, case, metadata=None):
    """results/fatigue/repeated/<case>.parquet (predyn.fatigue.repeated.write_repeated), with
    the predictor's per-lift record (capacities given, wall and IPOPT time [s], warm start,
    largest raw intensity before clipping) in the metadata."""
    from predyn.fatigue.repeated import write_repeated

    calls = [{k: v for k, v in c.items()} for c in predictor.calls]
    meta = {"lifts": calls, "percentile": getattr(predictor.term, "percentile", None),
            "surfaces": getattr(predictor.term, "surfaces_file", ""), "normalisation": predictor.shared or {},
            "normalisation_from": "feasible solution of lift 1", **(metadata or {})}
    return write_repeated(path, result, case, meta)
