"""Assemble one case of a task into its NLP: model, dynamics with the task's loads,
transcription, objective terms and constraints, and the initial guess."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from predyn.dynamics import Dynamics, ExternalLoad
from predyn.errors import InputError
from predyn.model import load_model
from predyn.predict import constraints as C
from predyn.predict import objectives as O
from predyn.predict.node_problem import NodeProblem
from predyn.predict.transcription import LoadSpec, Transcription
from predyn.tasks.spec import angle_factor, load_task
from predyn.tasks.reference import task_truth


@dataclass
class CaseSetup:
    spec: object
    case: dict
    model: object
    problem: NodeProblem
    transcription: Transcription
    truth: object | None
    nominal_T: float
    torque_limits: np.ndarray | None
    q_start: np.ndarray | None = None  # full boundary postures when the case gives them (SI)
    q_end: np.ndarray | None = None
    angle_scale: np.ndarray | None = None  # file units -> SI per DOF

    @property
    def name(self):
        return self.case["name"]


def _duration(case):
    d = case["duration"]
    if isinstance(d, (int, float)):
        return float(d), None, float(d)
    lo, hi = d.get("bounds", (0.01, 10.0))
    init = d.get("initial", 1.0)
    return None, (lo, hi, init), float(d.get("nominal", init))


def _resolve(value, truth, t, rows, what, scale):
    """A state value in SI: the truth's, or the file's numbers times `scale` (per DOF: the
    file's angle unit to rad for revolute joints, 1 for prismatic ones)."""
    if isinstance(value, str):  # "truth"
        return (truth.q(t) if what == "q" else truth.qd(t))[rows, 0]
    return np.asarray(value, float) * scale[rows]


def _terms(case, torque_limits, path, weight_parameters=False):
    """(weight, Objective) per term of the case; with weight_parameters, each term's weight
    is the NLP parameter `cost_weight:<type>` (default the file's weight; O.ParameterWeighted)
    and a type listed twice is an error (its parameter would be ambiguous)."""
    out = []
    for t in case["terms"]:
        w = float(t.get("weight", 1.0))
        kind = t["type"]
        if kind == "effort":
            if t.get("normalise") and torque_limits is None:
                raise InputError(path, f"cases.{case['name']}.terms", "torque_limits for a normalised effort")
            out.append((w, O.DynamicEffort(normalise=tuple(torque_limits) if t.get("normalise") else None)))
        elif kind == "minmax":
            out.append((w, O.MinMaxTorque(scale=float(np.max(torque_limits)) if torque_limits is not None else 1.0)))
        elif kind == "time_energy":
            out.append((w, O.TimeEnergy(u=float(t.get("u", 0.01)))))
        else:
            out.append((w, O.OBJECTIVES[kind]()))
    if weight_parameters:
        kinds = [t["type"] for t in case["terms"]]
        dup = sorted({k for k in kinds if kinds.count(k) > 1})
        if dup:
            raise InputError(path, f"cases.{case['name']}.terms", "each term type once when weights are NLP parameters", dup)
        out = [(1.0, O.ParameterWeighted(inner=o, term_name=kind, default=w)) for (w, o), kind in zip(out, kinds)]
    return out


def build_case(task, case_name, root=".", progress=None, overrides=None, weight_parameters=False, nlp=NodeProblem):
    """Build the NLP of one case on the assembled per-node engine
    (predyn.predict.node_problem.NodeProblem). task: a TaskSpec or a task file path; root:
    project directory the model path is relative to; overrides: dict merged over the case
    (e.g. {"transcription": {...}} for a convergence study); weight_parameters: each term's
    weight an NLP parameter `cost_weight:<type>` (predyn.identify's inner solves). nlp:
    the class built over the Transcription, objectives and constraints (the tests pass a
    second, independent build of the same NLP as their oracle)."""
    spec = task if hasattr(task, "cases") else load_task(task, root=root)
    case = dict(spec.case(case_name))
    for k, v in (overrides or {}).items():
        case[k] = {**case.get(k, {}), **v} if isinstance(v, dict) and isinstance(case.get(k), dict) else v
    data = spec.data
    model = load_model(Path(root) / data["model"])
    names = [p.name for p in model.points]
    loads = []
    for k, ld in enumerate(data.get("loads", [])):
        if ld["point"] not in names:
            raise InputError(spec.path, f"loads.{k}.point", f"a point of model {model.name} ({names})", ld["point"])
        loads.append(LoadSpec(ld["name"], ld["point"], tuple(ld["force"])))
    ext = [ExternalLoad(ld.name, model.point(ld.point).frame, model.point(ld.point).position) for ld in loads]
    dyn = Dynamics(model, ext, gravity=data.get("gravity"))
    T_fixed, free, nominal = _duration(case)
    trc = case["transcription"]
    kw = {"duration": T_fixed, "between": trc["between"], "n_gauss": trc["gauss"], "loads": loads,
          "torque_variables": bool(trc.get("torque_variables", False))}
    if free:
        kw.update(t_bounds=free[:2], t_init=free[2])
    tr = Transcription(dyn, trc["control_points"], **kw)
    truth, _ = task_truth(spec, root)

    n = model.ndof
    scale = np.array([angle_factor(data) if j.revolute else 1.0 for j in model.joints])
    tl = case.get("torque_limits")
    torque_limits = None if tl is None else np.broadcast_to(np.asarray(tl, float), (n,)).copy()
    cons, q_start, q_end = [], None, None
    for c in case["constraints"]:
        if c["type"] == "joint_limits":
            lo, hi = (None if c.get(k) is None else np.asarray(c[k], float) * scale for k in ("lower", "upper"))
            cons.append(C.JointLimits(lower=lo, upper=hi))
        elif c["type"] == "state":
            rows = [model.joint_index(d) for d in c["dofs"]] if "dofs" in c else list(range(n))
            at = c["at"]
            t = 0.0 if at == "start" else (nominal if at == "end" else float(at))
            u = 0.0 if at == "start" else (1.0 if at == "end" else None)
            q = _resolve(c["q"], truth, t, rows, "q", scale) if "q" in c else None
            qd = _resolve(c["qd"], truth, t, rows, "qd", scale) if "qd" in c else None
            label = at if isinstance(at, str) else f"t{at:g}"
            cons.append(C.StateAt(u=u, time=None if u is not None else t, q=q, qd=qd, dofs=tuple(rows), label=label))
            if q is not None and len(rows) == n:
                q_start, q_end = (q, q_end) if at == "start" else ((q_start, q) if at == "end" else (q_start, q_end))
        elif c["type"] == "point":
            at = c["at"]
            u = 0.0 if at == "start" else (1.0 if at == "end" else tr.time_of(float(at)))
            cons.append(C.PointPosition(point=c["point"], u=u, target=tuple(c["target"]), axes=tuple(c.get("axes", (0, 1, 2))),
                                        tolerance=float(c.get("tolerance", 0.0)), velocity=bool(c.get("velocity", False))))
    if torque_limits is not None:
        cons.append(C.TorqueLimits(magnitude=tuple(torque_limits)))
    terms = _terms(case, torque_limits, spec.path, weight_parameters)
    problem = nlp(tr, terms, cons, progress=progress)
    setup = CaseSetup(spec, case, model, problem, tr, truth, nominal, torque_limits, q_start, q_end, scale)
    set_initial_guess(setup, case.get("initial", {}))
    return setup


def set_initial_guess(setup, initial):
    """Fill the transcription's initial values: a straight line between the boundary
    postures (default when both are given), the neutral posture, or the truth; plus an
    optional sin(pi u) bump per DOF (file angle unit) and an initial T. Returns the kind
    actually used ('linear' falls back to 'neutral' without both boundary postures)."""
    tr, model = setup.transcription, setup.model
    q_start, q_end = setup.q_start, setup.q_end
    have_line = q_start is not None and q_end is not None
    kind = initial.get("type", "linear" if have_line else "neutral")
    if (kind == "linear" and not have_line) or (kind == "truth" and setup.truth is None):
        kind = "neutral"
    P = tr.variable("P").init
    if kind == "linear":
        P[:] = tr.spline.interpolate_linear(q_start, q_end)
    elif kind == "truth":
        u = np.linspace(0, 1, 4 * tr.spline.n_control)
        P[:] = tr.spline.fit(u, setup.truth.q(u * setup.nominal_T))
    else:
        P[:] = model.neutral[:, None]
    if "bump" in initial:
        s = np.linspace(0, 1, tr.spline.n_control)
        P[:] += np.outer(np.asarray(initial["bump"], float) * setup.angle_scale, np.sin(np.pi * s))
    P[:] = np.clip(P, tr.variable("P").lb, tr.variable("P").ub)
    if tr.free_time and "T" in initial:
        tr.variable("T").init[:] = initial["T"]
    if tr.Ptau is not None:
        # torque control points: the inverse dynamics of the initial motion
        pb = setup.problem
        u = np.linspace(0.0, 1.0, 4 * tr.spline.n_control)
        tau = ca.Function("tau_init", [pb.x, pb.p], [tr.grid(u).tau_id])(pb.pack_x(), pb.pack_p())
        tr.variable("Ptau").init[:] = tr.spline.fit(u, np.asarray(tau))
    return kind
