"""Box lifting with the whole-body model (book ch. 8, FORMULATION sec. 10): a task file
(schema `lifting_task.schema.yaml`), the lifting plug-in of the one builder
(predyn.tasks.body_case): one phase with both feet flat and held in
place, a box carried by the hands (predyn.predict.carried.CarriedBox, its reaction on the
hands an external load of the dynamics), the terms of the catalogue and an AssembledNLP
over the spline layout of the active DOFs; solved as feasibility then optimal like walking
(predyn.tasks.wholebody_run.solve_stages).

Coordinates: X forward, Y up, Z right; the origin on the ground below the midpoint of the
ankles in the neutral stance. A box placement (h, d) puts the box centre h above the
ground and d in front of that origin, level, in the sagittal plane.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from predyn.dynamics import ExternalLoad
from predyn.dynamics import ground
from predyn.errors import InputError
from predyn.predict.carried import CarriedBox
from predyn.predict.evaluation import independent_rows
from predyn.predict.solver import ipopt_options, nlp_solver
from predyn.predict.term_base import TaskData
from predyn.tasks.body_case import TaskKind, WholeBodySetup, build_body_case, ramped_values
from predyn.tasks.body_task import load_task_cases
from predyn.tasks.phases import make_phase, support

CASE_KEYS = ("freeze", "body", "box", "feet", "duration_s", "transcription", "terms", "initial", "ipopt", "ipopt_feasible", "ipopt_optimal",
             "normalise_objectives", "weights", "term_options", "weights_from", "passive_moments", "optimal_starts")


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


class Lifting(TaskKind):
    """The lifting plug-in: one phase with both feet flat and held at their targets (the
    neutral stance, turned out and spread as the case's `feet` ask), the box carried by the
    hands (its reaction on each hand a load of the dynamics), the duration the case's."""

    def load(self, path):
        return load_lifting_task(path)

    def duration(self, task, case):
        return float(case["duration_s"])

    def loads(self, b):
        # the box's reaction on each hand, at the hand point, computed from the node's motion
        return [ExternalLoad(f"box_{s}", b.model.point(p).frame, b.model.point(p).position) for s, p in HANDS.items()]

    def load_models(self, b):
        bx = b.case["box"]
        size = (float(bx["size_m"]["depth"]), float(bx["size_m"]["height"]), float(bx["size_m"]["width"]))
        box = CarriedBox.for_model(b.model, b.dyn, float(bx["mass_kg"]), size, HANDS["r"], HANDS["l"],
                                   rotational=bool(bx.get("rotational_inertia", False)), handle_height=float(bx.get("handle_height_m", 0.0)))
        b.extra["box"] = box
        b.extra["box_positions"] = {w: _box_position(bx[w], w, b.path) for w in ("start", "end")}
        return {f"box_{s}": box.hand_load for s in HANDS}

    def phases(self, b):
        feet = b.case["feet"]
        foot_points = feet["points"]
        targets = foot_targets(b.model, b.npos, foot_points, feet.get("distance_m"), float(feet.get("angle_deg", 0.0)))
        jacs = {p: b.jacs[p] for p in foot_points}
        supports = [support(b.model, s, [p for p in foot_points if p.endswith("_" + s)]) for s in ("l", "r")]
        # the heights first (y: they keep each sole flat on the floor, its pitch included),
        # then the horizontal rows; a row dependent on earlier ones is dropped (the constraint
        # Jacobian would be singular). In the order point by point, the left heel's two
        # corners took the rank that the left ball's height needed, and the left sole pitched
        # its ball 11-14 cm into the floor through every lift (box_9kg: measured)
        keep = independent_rows({(p, c): jacs[p][c] for c in (1, 0, 2) for p in foot_points})
        b.extra["targets"] = targets
        b.extra["per_point_axes"] = {p: [c for (q, c) in keep if q == p] for p in foot_points}
        return [make_phase("stance", 0.0, 1.0, supports, jacs)]

    def task_data(self, b):
        return TaskData(polygon_order={"stance": _hull_order(b.extra["targets"])}, box=b.extra["box"],
                        box_positions=b.extra["box_positions"], root=b.root)

    def term_specs(self, b, spec):
        if spec["type"] == "point_position" and spec.get("targets") == "feet":
            spec["targets"] = {p: v.tolist() for p, v in b.extra["targets"].items()}
            spec["per_point_axes"] = b.extra["per_point_axes"]
        return [spec]

    def setup(self, b, layout, nlp, terms, data_dir):
        return LiftingSetup(b.task, b.case, b.model, b.body, layout, list(b.phases), b.params, nlp, terms, {}, b.case.get("initial", {}),
                            b.params.pack(), 0.0, data_dir, box=b.extra["box"], box_positions=b.extra["box_positions"])


HANDS = {"r": "hand_r", "l": "hand_l"}
LIFTING = Lifting()


def build_lifting_case(task, case_name, root=".", progress=None, overrides=None, data_dir=None):
    """Build the AssembledNLP of one lifting case (task: WholeBodyTask from
    load_lifting_task, or a path)."""
    return build_body_case(task, case_name, LIFTING, root=root, progress=progress, overrides=overrides, data_dir=data_dir)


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
    P = ramped_values(setup, np.linspace(0.0, 1.0, M))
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

