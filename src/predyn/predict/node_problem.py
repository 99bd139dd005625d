"""The small tasks' NLP on the assembled per-node engine (issue 18, "one engine").

A Transcription declares the variables (control points P, free T, min-max lambda) and the
NLP parameters (loads, torque limits, objective weight and scale, term weights); its
objectives and constraints (predyn.predict.objectives, predyn.predict.constraints) become
node groups of SX functions of one node's q, qd, qdd (and T, lambda) over a Layout with
the same variable order, assembled by predyn.predict.assembled.AssembledNLP:

    path      at the constraint points: joint limits, torque limits, min-max rows
    integral  at the quadrature points (time-weighted): effort, time-energy's effort part
    once      one node: min T, min-max lambda, time-energy's time part, constant
    state / point  one node each at its time

Free final time is the Layout's (T in every node's inputs). Torque variables (book
sec. 5.2: torque control points tied to the inverse dynamics by tau - ID(q, qd, qdd) = 0
at the Greville abscissae) are splines in the Layout (the torques in every node's
inputs: the Layout's extra channels; the Transcription's Ptau moved after the auxiliaries). The Problem API (solve,
values, packing, warm starts) is that of predyn.predict.problem (TranscriptionPacking),
so the small tasks' runner and writers use either build unchanged.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from predyn.predict import constraints as C
from predyn.predict import objectives as O
from predyn.predict.assembled import AssembledNLP, Layout, NodeGroup
from predyn.predict.problem import TranscriptionPacking
from predyn.predict.solver import ipopt_options

__all__ = ["NodeProblem"]


@dataclass
class GroupRows:
    """Name and row count of one constraint group (the Problem's `rows` entries)."""

    name: str
    n: int


class _Node:
    """One node's symbols: q, qd, qdd (n,) in SI, the auxiliaries, the torque variables
    (with torque splines), the parameters by name."""

    def __init__(self, tr, layout, params):
        n, m = tr.model.ndof, 1
        self.y = ca.SX.sym("y", layout.n_y(m))
        self.p = params.sym
        self.q, self.qd, self.qdd = self.y[:n], self.y[n : 2 * n], self.y[2 * n : 3 * n]
        naux = len(layout.aux_names)
        aux = {name: self.y[3 * n + k] for k, name in enumerate(layout.aux_names)}
        self.T = aux.get("T", ca.SX(float(layout.duration)))
        self.aux, self.tr, self.params = aux, tr, params
        self.tau_var = self.y[3 * n + naux : 4 * n + naux] if layout.extra_channels else None
        self._tau = None

    @property
    def tau(self):
        """The torques (n,, N m): the torque variables, else the inverse dynamics."""
        return self.tau_id if self.tau_var is None else self.tau_var

    @property
    def tau_id(self):
        """Inverse-dynamics torques (n,) with the task's loads (NLP parameters)."""
        if self._tau is None:
            tr = self.tr
            fid = tr.dynamics.inverse_dynamics
            if tr.loads:
                f = ca.horzcat(*[self.params[f"load:{ld.name}"] for ld in tr.loads])
                self._tau = fid(self.q, self.qd, self.qdd, f, ca.SX.zeros(3, len(tr.loads)))
            else:
                self._tau = fid(self.q, self.qd, self.qdd)
        return self._tau


class _Params:
    """The flat parameter vector of a Transcription's parameters, as SX slices by name."""

    def __init__(self, tr):
        self.names, self.slices, k = [], {}, 0
        for par in tr.parameters:
            n = par.sym.numel()
            self.slices[par.name] = (k, n, par.sym.shape)
            k += n
        self.n = k
        self.sym = ca.SX.sym("p", k)

    def __getitem__(self, name):
        k, n, shape = self.slices[name]
        return ca.reshape(self.sym[k : k + n], *shape)

    def index(self, name):
        return self.slices[name][0]


def _cost_parts(obj, node):
    """(once, integrand) SX costs of an objective at a node (physical units, unweighted);
    integrand is integrated over [0, T] (the group is time-weighted)."""
    if isinstance(obj, O.ParameterWeighted):
        w = node.params[f"cost_weight:{obj.name}"]
        once, integ = _cost_parts(obj.inner, node)
        return w * once, w * integ
    if isinstance(obj, O.Constant):
        return ca.SX(obj.value), ca.SX(0)
    if isinstance(obj, O.DynamicEffort):
        tau = node.tau if obj.normalise is None else node.tau / ca.DM(np.asarray(obj.normalise, float))
        return ca.SX(0), ca.sumsqr(tau)
    if isinstance(obj, O.MinTime):
        if "T" not in node.aux:
            raise ValueError("min-time objective needs a free duration")
        return node.T, ca.SX(0)
    if isinstance(obj, O.MinMaxTorque):
        return node.aux["lambda"], ca.SX(0)
    if isinstance(obj, O.TimeEnergy):
        return (1.0 - obj.u) * node.T, obj.u * ca.sumsqr(node.tau)
    raise ValueError(f"objective {type(obj).__name__} has no node form")


def _path_rows(obj_or_con, node, model):
    """[(label, expr, lb, ub, scale)] of path rows (at every constraint point)."""
    out = []
    if isinstance(obj_or_con, O.MinMaxTorque):
        lam, s = node.aux["lambda"], obj_or_con.scale
        out.append(("minmax_upper", (node.tau - lam) / s, -np.inf, 0.0, ca.DM.ones(model.ndof) * s))
        out.append(("minmax_lower", (node.tau + lam) / s, 0.0, np.inf, ca.DM.ones(model.ndof) * s))
    elif isinstance(obj_or_con, C.JointLimits):
        lo = model.lower if obj_or_con.lower is None else np.asarray(obj_or_con.lower, float)
        hi = model.upper if obj_or_con.upper is None else np.asarray(obj_or_con.upper, float)
        act = [i for i in range(model.ndof) if hi[i] > lo[i]]
        if act:
            mid, half = (hi + lo)[act] / 2, (hi - lo)[act] / 2
            out.append(("joint_limits", (node.q[act] - ca.DM(mid)) / ca.DM(half), -1.0, 1.0, ca.DM(half)))
    elif isinstance(obj_or_con, C.TorqueLimits):
        plo, phi = node.params["torque_lower"], node.params["torque_upper"]
        mid, half = (phi + plo) / 2, (phi - plo) / 2
        out.append(("torque_limits", (node.tau - mid) / half, -1.0, 1.0, half))
    return out


def _point_rows(con, node, tr):
    """[(label, expr, lb, ub, scale)] of a one-node constraint (state, point)."""
    if isinstance(con, C.StateAt):
        idx = C._dof_rows(tr, con.dofs)
        rows = []
        if con.q is not None:
            rows.append((f"{con.label}_q", node.q[idx] - ca.DM(con.q), 0.0, 0.0, ca.DM.ones(len(idx))))
        if con.qd is not None:
            rows.append((f"{con.label}_qd", node.qd[idx] - ca.DM(con.qd), 0.0, 0.0, ca.DM.ones(len(idx))))
        return rows
    if isinstance(con, C.PointPosition):
        k = [p.name for p in tr.model.points].index(con.point)
        pos, vel, _ = tr.dynamics.points(node.q, node.qd, node.qdd)
        d = (vel if con.velocity else pos)[list(con.axes), k] - ca.DM(np.asarray(con.target, float)[list(con.axes)])
        if con.tolerance > 0:
            return [(con.name, ca.sumsqr(d) / con.tolerance**2, -np.inf, 1.0, ca.DM(con.tolerance**2))]
        return [(con.name, d, 0.0, 0.0, ca.DM.ones(len(con.axes)))]
    raise ValueError(f"constraint {type(con).__name__} has no node form")


def _node_time(con, tr):
    return tr.time_of(con.time) if isinstance(con, C.StateAt) and con.time is not None else con.u


class NodeProblem(TranscriptionPacking):
    """min w sum_k w_k J_k / s  s.t. constraints, over one Transcription, assembled per node.

    objectives: list of (weight, Objective); constraints: list of Constraint objects;
    options: CasADi/IPOPT options over the shared defaults (predict.solver.IPOPT_DEFAULTS:
    the small engine's settings, so the bars are solved to the same tolerances)."""

    def __init__(self, tr, objectives, constraints, options=None, progress=None):
        t0 = time.perf_counter()
        self.tr, self.objectives, self.constraints = tr, list(objectives), list(constraints)
        self.progress = progress or (lambda msg: None)
        self.cache_info = None
        tr.add_parameter("objective_weight", (1, 1), 1.0)
        tr.add_parameter("objective_scale", (1, 1), 1.0)
        for _, obj in self.objectives:  # the term-weight parameters, as Problem declares them
            if isinstance(obj, O.ParameterWeighted):
                obj.weight_parameter(tr)
            if isinstance(obj, O.MinMaxTorque):
                obj._lam(tr)
        for con in self.constraints:
            if isinstance(con, C.TorqueLimits):
                n = tr.model.ndof
                hi = np.broadcast_to(np.asarray(con.magnitude, float), (n,)) if con.magnitude is not None else np.asarray(con.upper, float)
                lo = -hi if con.magnitude is not None else np.asarray(con.lower, float)
                tr.add_parameter("torque_lower", (n, 1), lo, "N m")
                tr.add_parameter("torque_upper", (n, 1), hi, "N m")
        # the Layout's order: P, the auxiliaries, the torque control points
        torque = tr.Ptau is not None
        if torque:
            tr.variables.append(tr.variables.pop([v.name for v in tr.variables].index("Ptau")))
        names = [v.name for v in tr.variables]
        aux = tuple(names[1 : len(names) - torque])
        if set(aux) - {"T", "lambda"}:
            raise ValueError(f"NodeProblem: variables {aux} beyond P, T, lambda (and Ptau)")
        T0 = float(tr.variable("T").init.item()) if tr.free_time else float(tr.T)
        self.layout = Layout(tuple(tr.model.dof_names), tr.spline.n_control, T0, aux_names=aux, free_time=tr.free_time,
                             extra_channels=tr.model.ndof if torque else 0)
        params = _Params(tr)
        self._params = params
        groups, scales = self._groups(params)
        lbx, ubx = self.pack_x(field="lb"), self.pack_x(field="ub")
        opts = ipopt_options(options or {})
        self.nlp = AssembledNLP(self.layout, groups, params.n, lbx, ubx, options=opts, progress=self.progress, hessian="ad")
        self.lbg, self.ubg = self.nlp.lbg, self.nlp.ubg
        self.n_variables, self.n_constraints = self.nlp.n_variables, self.nlp.n_constraints
        self.x = ca.vertcat(*[ca.vec(v.sym) for v in tr.variables])
        self.p = ca.vertcat(*[ca.vec(par.sym) for par in tr.parameters])
        # the physical objective: f with objective weight and scale 1
        mask, one = np.ones(params.n), np.zeros(params.n)
        for k in (params.index("objective_weight"), params.index("objective_scale")):
            mask[k], one[k] = 0.0, 1.0
        j_phys = self.nlp.fg(self.x, ca.DM(mask) * self.p + ca.DM(one))[0]
        g = self.nlp.fg(self.x, self.p)[1]
        scale = ca.Function("scale", [params.sym], [scales])(self.p) if scales.numel() else ca.MX(0, 1)
        T = self.x[self.layout.t_index()] if tr.free_time else ca.MX(T0)
        cg, cc = tr.constraint_grid, tr.quadrature_grid
        self.evaluate = ca.Function("evaluate", [self.x, self.p], [j_phys, g, scale, T, cg.tau, cc.tau], ["x", "p"],
                                    ["J", "g", "scale", "T", "tau_constraint", "tau_quadrature"])
        self.build_s = time.perf_counter() - t0
        self.progress(f"built in {self.build_s:.2f} s")

    def _groups(self, params):
        """The node groups, the rows' (constraint units per scaled unit) SX of p in g's
        order, and the Problem-style `rows` (name, n) of each group."""
        tr, model, lay = self.tr, self.tr.model, self.layout
        groups, scales, self.rows = [], [], []
        factor = params["objective_weight"] / params["objective_scale"]

        def group(name, times, node, rows, cost, weights, time_weighted=False):
            g = ca.vertcat(*[ca.vec(r[1]) for r in rows]) if rows else ca.SX(0, 1)
            lb = np.concatenate([np.broadcast_to(float(r[2]), (ca.vec(r[1]).numel(),)) for r in rows]) if rows else np.zeros(0)
            ub = np.concatenate([np.broadcast_to(float(r[3]), (ca.vec(r[1]).numel(),)) for r in rows]) if rows else np.zeros(0)
            labels = [f"{r[0]}[{i}]" for r in rows for i in range(ca.vec(r[1]).numel())]
            fun = ca.Function(name, [node.y, params.sym], [g, factor * cost])
            sc = ca.vertcat(*[ca.vec(r[4]) for r in rows]) if rows else ca.SX(0, 1)
            sc_num = np.abs(np.asarray(ca.Function("s", [params.sym], [sc])(tr_defaults)).ravel()) if rows else np.zeros(0)
            groups.append(NodeGroup(name, np.asarray(times, float).reshape(-1, 1), fun, lb, ub, sc_num, np.asarray(weights, float),
                                    labels, time_weighted=time_weighted))
            if rows:
                scales.append(ca.repmat(sc, len(weights), 1))
                self.rows.append(GroupRows(name, int(g.numel()) * len(weights)))

        tr_defaults = np.concatenate([np.asarray(par.default, float).ravel(order="F") for par in tr.parameters])
        if lay.extra_channels:
            # the torque spline tied to the inverse dynamics at the Greville abscissae (as
            # Transcription.dynamics_rows: one point per torque control point), rows first
            nd = _Node(tr, lay, params)
            group("dynamics", tr.spline.greville, nd, [("dynamics", nd.tau_var - nd.tau_id, 0.0, 0.0, ca.DM.ones(model.ndof))],
                  ca.SX(0), np.zeros(len(tr.spline.greville)))
        # path: the constraint points
        node = _Node(tr, lay, params)
        rows = [r for _, obj in self.objectives for r in _path_rows(obj.inner if isinstance(obj, O.ParameterWeighted) else obj, node, model)]
        rows += [r for con in self.constraints for r in _path_rows(con, node, model)]
        ucon = tr.constraint_grid.u
        if rows:
            group("path", ucon, node, rows, ca.SX(0), np.zeros(len(ucon)))
        # costs: one node and the quadrature
        once, integ = _Node(tr, lay, params), _Node(tr, lay, params)
        c_once, c_int = ca.SX(0), ca.SX(0)
        for w, obj in self.objectives:
            a, _ = _cost_parts(obj, once)
            _, b = _cost_parts(obj, integ)
            c_once, c_int = c_once + w * a, c_int + w * b
        if not ca.SX(c_once).is_zero():
            group("once", [0.0], once, [], c_once, np.ones(1))
        if not ca.SX(c_int).is_zero():
            ug, wg = tr.spline.gauss_grid(tr.n_gauss)
            group("integral", ug, integ, [], c_int, wg, time_weighted=True)
        # one-node constraints
        for k, con in enumerate(self.constraints):
            if isinstance(con, (C.StateAt, C.PointPosition)):
                nd = _Node(tr, lay, params)
                group(f"node{k}_" + "".join(ch if ch.isalnum() else "_" for ch in con.name).strip("_"), [_node_time(con, tr)], nd, _point_rows(con, nd, tr), ca.SX(0), np.zeros(1))
        return groups, (ca.vertcat(*scales) if scales else ca.SX(0, 1))

    def _run_solver(self, x0f, pf, lbx, ubx, stage):
        out = self.nlp.solve(x0f, pf, stage)
        return out["x"], {"return_status": out["status"], "success": out["success"], "iter_count": out["iterations"]}
