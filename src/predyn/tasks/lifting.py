"""Box lifting with the whole-body model (book ch. 8, FORMULATION sec. 10): a task file
(schema `lifting_task.schema.yaml`) becomes one phase with both feet flat and held in
place, a box carried by the hands (predyn.predict.carried.CarriedBox, its reaction on the
hands an external load of the dynamics), the terms of the catalogue and an AssembledNLP
over the spline layout of the active DOFs; solved as feasibility then optimal like walking
(predyn.tasks.wholebody_run.solve_stages).

Coordinates: X forward, Y up, Z right; the origin on the ground below the midpoint of the
ankles in the neutral stance. A box placement (h, d) puts the box centre h above the
ground and d in front of that origin, level, in the sagittal plane.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from predyn.dynamics import ExternalLoad, make_dynamics
from predyn.dynamics import ground
from predyn.errors import InputError
from predyn.predict.assembled import AssembledNLP, Layout
from predyn.predict.carried import CarriedBox
from predyn.predict.evaluation import Body, Parameters, generic_posture, independent_rows, point_jacobians
from predyn.predict.catalogue import term_from_spec
from predyn.predict.solver import ipopt_options, nlp_solver
from predyn.predict.term_base import TaskData, TermContext
from predyn.predict.terms import glob_match
from predyn.schemas import read_yaml, validate
from predyn.tasks.phases import make_phase, support
from predyn.tasks.wholebody import (WholeBodySetup, WholeBodyTask, merge_over, case_model, case_passive, case_term_specs, load_task_cases, ramped_guess, neutral_points, per_dof_patterns,
                                    assemble_groups, control_point_bounds)

CASE_KEYS = ("freeze", "body", "box", "feet", "duration_s", "transcription", "terms", "initial", "ipopt", "ipopt_feasible", "ipopt_optimal",
             "normalise_objectives", "weights", "term_options", "weights_from", "passive_moments")


def load_lifting_task(path):
    return load_task_cases(path, "lifting_task", CASE_KEYS)


@dataclass
class LiftingSetup(WholeBodySetup):
    box: CarriedBox | None = None
    box_positions: dict | None = None  # 'start' / 'end' -> (3,) box centre, m

    @property
    def summary_columns(self):
        return {"box_mass_kg": self.box.mass, "duration_s": self.layout.duration,
                "box_start_height_m": float(self.box_positions["start"][1]), "box_end_height_m": float(self.box_positions["end"][1])}

    def initial_guess(self):
        return lifting_initial_guess(self)

    @property
    def summary_units(self):
        from predyn.tasks.lifting_outputs import SUMMARY_UNITS

        return SUMMARY_UNITS

    def summary_measures(self, ev):
        from predyn.tasks.lifting_outputs import add_box, summary_measures

        return summary_measures(self, add_box(self, ev))

    def extra_tables(self, ev):
        from predyn.tasks.lifting_outputs import add_box, box_table

        return {"box": (box_table(add_box(self, ev)), {"time": "s", "x": "m", "y": "m", "z": "m", "pitch": "rad"})}

    def write_recording(self, ev, path, properties):
        from predyn.tasks.lifting_outputs import add_box, write_lifting_recording

        write_lifting_recording(self, add_box(self, ev), path, properties)

    def write_figures(self, ev, rows, directory):
        from predyn.tasks.lifting_outputs import add_box, lifting_figures

        lifting_figures(self, add_box(self, ev), rows, directory)


def release_rest_bounds(terms, layout, lbx, ubx):
    """Drop the joint-limit bounds of the control points a rest end ties to the end one (a
    clamped spline's q' = 0 at u = 0 is P1 = P0, q'' = 0 then P2 = P1; mirrored at u = 1):
    the end point's bounds hold them already, and a DOF starting at its limit then made the
    rest rows and both bounds dependent active constraints (measured: 17 dependent
    combinations at the Millard case's optimum). In place on lbx, ubx (n_x,)."""
    na, M = layout.n_active, layout.n_control
    for t in terms:
        if t.kind != "rest":
            continue
        k = 2 if t.accelerations else 1
        for at in t.at:
            if at in ("start", 0.0):
                cps = range(1, k + 1)
            elif at in ("end", 1.0):
                cps = range(M - 1 - k, M - 1)
            else:
                continue  # at an inner time no control point is tied
            for c in cps:
                lbx[c * na : (c + 1) * na] = -np.inf
                ubx[c * na : (c + 1) * na] = np.inf


def _box_position(place, name, path):
    h, d = float(place["height_m"]), float(place["distance_m"])
    if h <= 0:
        raise InputError(path, f"box.{name}.height_m", "a height above the ground (> 0 m)", h)
    return np.array([d, h, float(place.get("lateral_m", 0.0))])


def foot_targets(model, npos, points, distance_m=None, angle_deg=0.0):
    """Global targets (m) of the feet's contact points: the neutral stance, each foot
    turned out by angle_deg about the vertical through its ankle and moved sideways so
    the ankles are distance_m apart (default: the neutral stance width)."""
    out = {}
    for side, sign in (("r", 1.0), ("l", -1.0)):
        ankle = npos[f"ankle_{side}"]
        half = 0.5 * distance_m if distance_m is not None else abs(ankle[2])
        # toe-out: forward (+x) turns towards the foot's own side (+z right, -z left)
        c, s = np.cos(np.deg2rad(angle_deg) * sign), np.sin(np.deg2rad(angle_deg) * sign)
        for p in points:
            if not p.endswith("_" + side):
                continue
            rel = npos[p] - ankle
            out[p] = np.array([ankle[0] + c * rel[0] - s * rel[2], npos[p][1], sign * half + s * rel[0] + c * rel[2]])
    return out


def build_lifting_case(task, case_name, root=".", progress=None, overrides=None, data_dir=None):
    """Build the AssembledNLP of one lifting case (task: WholeBodyTask from
    load_lifting_task, or a path)."""
    t_build = time.perf_counter()
    task = task if isinstance(task, WholeBodyTask) else load_lifting_task(task)
    case = merge_over(task.case(case_name), overrides or {})
    data, path = task.data, task.path
    model = case_model(task, case, root)
    T = float(case["duration_s"])
    names = model.dof_names
    frozen = set(glob_match(names, case.get("freeze", [])))
    active = [i for i, n in enumerate(names) if n not in frozen and model.joints[i].upper > model.joints[i].lower]
    params = Parameters()
    params.add("objective_weight", 1.0)
    params.add("objective_scale", 1.0)

    bx = case["box"]
    size = (float(bx["size_m"]["depth"]), float(bx["size_m"]["height"]), float(bx["size_m"]["width"]))
    # the box's reaction on each hand, at the hand point, computed from the node's motion
    hands = {"r": "hand_r", "l": "hand_l"}
    loads = [ExternalLoad(f"box_{s}", model.point(p).frame, model.point(p).position) for s, p in hands.items()]
    dyn = make_dynamics(model, loads, formulation="spatial")
    box = CarriedBox.for_model(model, dyn, float(bx["mass_kg"]), size, hands["r"], hands["l"],
                               rotational=bool(bx.get("rotational_inertia", False)), handle_height=float(bx.get("handle_height_m", 0.0)))
    positions = {w: _box_position(bx[w], w, path) for w in ("start", "end")}
    load_models = {"box_r": box.hand_load, "box_l": box.hand_load}
    body = Body(model, dyn, active, model.neutral, params, [ld.name for ld in loads], load_models,
                passive=case_passive(case, model, path, root))
    npos = neutral_points(model, dyn)

    feet = case["feet"]
    foot_points = feet["points"]
    targets = foot_targets(model, npos, foot_points, feet.get("distance_m"), float(feet.get("angle_deg", 0.0)))
    # rank tests at a generic posture near neutral (fixed seed). At the neutral one (feet
    # flat, as walking's) the rows differ, and so does the path: the feasible stage ended
    # after 9 iterations at a point from which the optimal stage found a worse optimum
    # (box_9kg: effort 1.50 s, stability 0.0671 m^2 s, dominated by the effort case's
    # 1.42 s, 0.0670; against 1.59 s, 0.0592 from here: measured)
    q_generic = generic_posture(model, active)
    jacs = point_jacobians(dyn, active, q_generic, foot_points)
    supports = [support(model, s, [p for p in foot_points if p.endswith("_" + s)]) for s in ("l", "r")]
    phase = make_phase("stance", 0.0, 1.0, supports, jacs)
    # the heights first (y: they keep each sole flat on the floor, its pitch included),
    # then the horizontal rows; a row dependent on earlier ones is dropped (the constraint
    # Jacobian would be singular). In the order point by point, the left heel's two
    # corners took the rank that the left ball's height needed, and the left sole pitched
    # its ball 11-14 cm into the floor through every lift (box_9kg: measured)
    keep = independent_rows({(p, c): jacs[p][c] for c in (1, 0, 2) for p in foot_points})
    per_point_axes = {p: [c for (q, c) in keep if q == p] for p in foot_points}
    hull = _hull_order(targets)

    act_names = [names[i] for i in active]
    actuated_names = [names[i] for i in body.actuated]
    tl = per_dof_patterns(data["torque_limits_Nm"], actuated_names, None, "torque_limits_Nm", path)
    task_data = TaskData(polygon_order={"stance": hull}, box=box, box_positions=positions, root=str(root))
    ctx = TermContext(model, body, params, task_data, str(path), actuated_names, tl)
    terms = []
    for k, spec in case_term_specs(case, path, root):
        if spec["type"] == "point_position" and spec.get("targets") == "feet":
            spec["targets"] = {p: v.tolist() for p, v in targets.items()}
            spec["per_point_axes"] = per_point_axes
        try:
            terms.append(term_from_spec(spec, ctx))
        except (ValueError, KeyError) as err:
            raise InputError(path, f"cases.{case['name']}.terms.{k}", str(err), spec.get("type")) from None

    trc = case["transcription"]
    layout = Layout(tuple(act_names), int(trc["control_points"]), T)
    groups = assemble_groups(body, layout, [phase], terms, trc, params, closed_end=True)
    lbx, ubx = control_point_bounds(model, active, frozen, layout)
    release_rest_bounds(terms, layout, lbx, ubx)
    opts = {f"ipopt.{k}": v for k, v in case.get("ipopt", {}).items()}
    nlp = AssembledNLP(layout, groups, params.size, lbx, ubx, options=opts, progress=progress,
                       cost_hessian=trc.get("cost_hessian", "exact"), compiler=trc.get("compile", "none"))
    setup = LiftingSetup(task, case, model, body, layout, [phase], params, nlp, terms, {}, case.get("initial", {}), params.pack(), 0.0,
                         None if data_dir is None else Path(data_dir), box=box, box_positions=positions)
    setup.build_s = time.perf_counter() - t_build
    return setup


def _hull_order(targets):
    """The support polygon of both feet: the convex hull of the contact points' targets
    (x, z), counter-clockwise seen from above, as point names."""
    from scipy.spatial import ConvexHull

    names = list(targets)
    xz = np.array([[targets[n][0], targets[n][2]] for n in names])
    hull = [names[i] for i in ConvexHull(xz).vertices]
    order = ground.order_counter_clockwise([(targets[n][0], targets[n][2]) for n in hull])
    return [hull[i] for i in order]


# -- initial guess ----------------------------------------------------------------------
def lifting_initial_guess(setup):
    """Named trajectory {'P': (n_a, M)}: the neutral posture plus the task's ramps (from
    the start value to the end value over the lift) and sin(pi u) bumps, in degrees (m for
    translations), clipped to the joint limits."""
    M = setup.layout.n_control
    ini = setup.initial
    P = ramped_guess(setup)
    lb = setup.nlp.lbx[: P.size].reshape(P.shape, order="F")
    ub = setup.nlp.ubx[: P.size].reshape(P.shape, order="F")
    P = np.clip(P, lb, ub)
    if ini.get("static_ends", True):
        # the start and end postures solved as static problems (below), joined by a smooth
        # blend with zero slope at both ends (the rest conditions)
        q0 = static_posture(setup, 0.0, P[:, 0], lb[:, 0], ub[:, 0])
        q1 = static_posture(setup, 1.0, P[:, -1], lb[:, -1], ub[:, -1])
        blend = np.clip((np.linspace(0.0, 1.0, M) - 1.0 / (M - 1)) / (1.0 - 2.0 / (M - 1)), 0.0, 1.0)
        blend = blend * blend * (3.0 - 2.0 * blend)
        P = q0[:, None] + (q1 - q0)[:, None] * blend[None, :]
    return {"P": P}


def static_posture(setup, u, guess, lb, ub):
    """The posture (n_a,) nearest `guess` (rad, m) that satisfies, at rest, every path term
    and every endpoint term at time u (0 or 1) of the lift: the feet in place, the hands
    on the box at its placement, the ZMP (then the COM's projection) inside the polygon,
    torque limits with the box's weight. A small NLP over the active joint values, solved
    by IPOPT with the exact Hessian; a failed solve returns its iterate (the feasibility
    stage starts from it all the same)."""
    import casadi as ca

    from predyn.predict.evaluation import NodeData

    body, na = setup.body, len(setup.body.active)
    q = ca.SX.sym("q", na)
    y = ca.vertcat(q, ca.SX.zeros(2 * na))
    d = NodeData(body, y, ca.DM(setup.p_default), setup.phases[0])
    named = {"start": 0.0, "end": 1.0}
    rows, lo, hi = [], [], []
    for t in setup.terms:
        at = [named.get(a, a) for a in t.at] if t.at else None
        if t.mode == "path" or (t.mode == "endpoint" and at is not None and len(at) == 1 and abs(at[0] - u) < 1e-12):
            if t.kind in ("rest", "contact"):
                continue
            v, a, b, _ = t.rows([d])
            rows.append(v)
            lo.append(a)
            hi.append(b)
    g = ca.vertcat(*rows)
    w = 1.0 / np.maximum(ub - lb, 1e-3) ** 2  # distance in units of each joint's range
    f = ca.sumsqr(ca.sqrt(ca.DM(w)) * (q - ca.DM(guess)))
    # the shared defaults with 300 iterations and IPOPT's own constr_viol_tol, Hessian and
    # barrier strategy (this solve's settings before the shared defaults existed)
    opts = ipopt_options(max_iter=300, constr_viol_tol=None, hessian_approximation=None, mu_strategy=None)
    solver = nlp_solver("static_posture", {"x": q, "f": f, "g": g}, opts)
    res = solver(x0=np.clip(guess, lb, ub), lbx=lb, ubx=ub, lbg=np.concatenate(lo), ubg=np.concatenate(hi))
    if setup.nlp.progress:
        setup.nlp.progress(f"static posture at u = {u:g}: {solver.stats()['return_status']} ({solver.stats()['iter_count']} iterations)")
    return np.asarray(res["x"]).ravel()

