"""The NLP: objectives and constraints over one Transcription, built once and solved with
IPOPT (exact derivatives). The physical objective is multiplied by an NLP parameter
`objective_weight` (0 in the feasibility stage) and divided by `objective_scale`
(its value at the warm start), so both stages share one build.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from predyn.predict.cache import active_cache
from predyn.predict.solver import cached_solver, ipopt_options, nlp_solver


@dataclass
class Solution:
    """One solve's outcome. x: dict variable name -> array; values: evaluated quantities."""

    status: str
    success: bool
    objective: float
    iterations: int
    solve_s: float
    max_violation: float
    x: dict
    x_flat: np.ndarray
    p_flat: np.ndarray
    stage: str = ""
    extra: dict = field(default_factory=dict)

    @property
    def T(self):
        return float(self.extra["T"])


def _scale_column(rows):
    """(n, 1) MX of a ConstraintRows' scale (a number, a DM or an MX of parameters)."""
    sc = rows.scale if isinstance(rows.scale, ca.MX) else ca.MX(ca.DM(rows.scale))
    sc = ca.vec(sc)
    return ca.repmat(sc, rows.n, 1) if sc.numel() == 1 and rows.n != 1 else sc


class TranscriptionPacking:
    """Packing of a Transcription's variables and parameters into the flat vectors of an
    NLP, and warm starts from a solution: shared by both NLP builds over a Transcription
    (Problem here; predyn.predict.node_problem.NodeProblem, the assembled per-node NLP).
    Needs `tr`, `objectives`, `lbg`, `ubg`, `progress`, `values(x_flat, p_flat)` and
    `_run_solver(x0, p, lbx, ubx, stage)` -> (x, stats with return_status, success,
    iter_count)."""

    # -- packing ------------------------------------------------------------------------
    def pack_x(self, x=None, field="init"):
        parts = []
        for v in self.tr.variables:
            val = getattr(v, field) if x is None or v.name not in x else np.asarray(x[v.name], float)
            parts.append(np.asarray(val, float).reshape(v.sym.shape, order="F").ravel(order="F"))
        return np.concatenate(parts)

    def unpack_x(self, flat):
        out, k = {}, 0
        for v in self.tr.variables:
            n = v.sym.numel()
            out[v.name] = np.asarray(flat[k : k + n]).reshape(v.sym.shape, order="F")
            k += n
        return out

    def pack_p(self, values=None):
        values = values or {}
        unknown = set(values) - {p.name for p in self.tr.parameters}
        if unknown:
            raise KeyError(f"unknown NLP parameters {sorted(unknown)}; known: {[p.name for p in self.tr.parameters]}")
        return np.concatenate([np.asarray(values.get(p.name, p.default), float).reshape(p.sym.shape, order="F").ravel(order="F") for p in self.tr.parameters])

    def values(self, x_flat, p_flat):
        out = self.evaluate(x=x_flat, p=p_flat)
        return {k: np.asarray(v) for k, v in out.items()}

    def max_violation(self, x_flat, p_flat):
        """Largest constraint violation in each constraint's own units (and variable bounds)."""
        v = self.values(x_flat, p_flat)
        g, scale = v["g"].ravel(), np.abs(v["scale"].ravel())
        viol = np.maximum(np.maximum(self.lbg - g, g - self.ubg), 0.0) * scale if g.size else np.zeros(1)
        lbx, ubx = self.pack_x(field="lb"), self.pack_x(field="ub")
        vx = np.maximum(np.maximum(lbx - x_flat, x_flat - ubx), 0.0)
        return float(max(viol.max(initial=0.0), vx.max(initial=0.0)))

    # -- solving ------------------------------------------------------------------------
    def solve(self, x0=None, params=None, weight=1.0, stage="optimal"):
        """Solve from x0 (dict of variable values, or a flat array; default the inits).

        weight: 0 for the feasibility stage (J = constant), 1 for the physical objective,
        which is then scaled by its value at x0 so the solver sees O(1)."""
        p = dict(params or {})
        x0f = x0 if isinstance(x0, np.ndarray) else self.pack_x(x0)
        p["objective_weight"] = weight
        if weight:
            j0 = self.values(x0f, self.pack_p({**p, "objective_weight": 1.0}))["J"].item()
            p.setdefault("objective_scale", max(abs(j0), 1e-6))
        pf = self.pack_p(p)
        lbx, ubx = self.pack_x(field="lb"), self.pack_x(field="ub")
        x0f = np.clip(x0f, lbx, ubx)
        self.progress(f"[{stage}] solving with IPOPT")
        t0 = time.perf_counter()
        xf, st = self._run_solver(x0f, pf, lbx, ubx, stage)
        solve_s = time.perf_counter() - t0
        vals = self.values(xf, pf)
        sol = Solution(
            status=st["return_status"],
            success=bool(st["success"]),
            objective=vals["J"].item() if weight else 0.0,
            iterations=int(st["iter_count"]),
            solve_s=solve_s,
            max_violation=self.max_violation(xf, pf),
            x=self.unpack_x(xf),
            x_flat=xf,
            p_flat=pf,
            stage=stage,
            extra={"T": vals["T"].item(), "J_physical": vals["J"].item()},
        )
        self.progress(f"[{stage}] {sol.status} after {sol.iterations} iterations, {solve_s:.2f} s")
        return sol

    def warm_start_from(self, sol):
        """Initial values for a later stage from a solution (objectives adjust auxiliaries)."""
        return self.warm_start_from_flat(sol.x_flat, sol.p_flat)

    def warm_start_from_flat(self, x_flat, p_flat):
        """Initial values from a flat variable vector (objectives adjust auxiliaries)."""
        x = self.unpack_x(np.asarray(x_flat, float))
        for v in self.tr.variables:
            v.init[:] = x[v.name]
        vals = self.values(x_flat, p_flat)
        for _, obj in self.objectives:
            obj.warm_start(self.tr, vals)
        return self.pack_x()


class Problem(TranscriptionPacking):
    """min sum_k w_k J_k  s.t. constraints, over one transcription.

    objectives: list of (weight, Objective); constraints: list of Constraint objects.
    options: extra CasADi/IPOPT options (merged over predict.solver.IPOPT_DEFAULTS); `expand` (default True)
    turns the MX graph into SX before the solver is created (faster evaluation for small
    models, slower build for large ones). cache_dir: reuse a compiled solver of the same
    NLP from that directory (predyn.predict.cache; default: the enclosing
    `nlp_cache(...)` block, else none); `cache_info` tells hit / miss.
    """

    def __init__(self, tr, objectives, constraints, options=None, expand=True, progress=None, cache_dir=None):
        t0 = time.perf_counter()
        self.tr, self.objectives, self.constraints = tr, list(objectives), list(constraints)
        self.progress = progress or (lambda msg: None)
        w = tr.add_parameter("objective_weight", (1, 1), 1.0)
        s = tr.add_parameter("objective_scale", (1, 1), 1.0)
        j_phys = ca.MX(0.0)
        rows = list(tr.dynamics_rows())
        for weight, obj in self.objectives:
            j_phys = j_phys + weight * obj.expression(tr)
            rows.extend(obj.constraints(tr))
        for con in self.constraints:
            rows.extend(con.rows(tr))
        self.rows = rows
        self.x = ca.vertcat(*[ca.vec(v.sym) for v in tr.variables])
        self.p = ca.vertcat(*[ca.vec(p.sym) for p in tr.parameters])
        g = ca.vertcat(*[r.expr for r in rows]) if rows else ca.MX(0, 1)
        scale = ca.vertcat(*[_scale_column(r) for r in rows]) if rows else ca.MX(0, 1)
        self.lbg = np.concatenate([r.bounds()[0] for r in rows]) if rows else np.zeros(0)
        self.ubg = np.concatenate([r.bounds()[1] for r in rows]) if rows else np.zeros(0)
        self.n_variables, self.n_constraints = int(self.x.numel()), int(g.numel())
        opts = ipopt_options(options or {}, {"expand": expand})  # the shared defaults as they are
        nlp = {"x": self.x, "p": self.p, "f": w * j_phys / s, "g": g}
        self.progress(f"building NLP: {self.n_variables} variables, {self.n_constraints} constraints")
        cache = cache_dir if cache_dir is not None else active_cache()
        if cache is None:
            self.solver, self.cache_info = nlp_solver("predyn", nlp, opts), None
        else:
            self.solver, self.cache_info = cached_solver("predyn", nlp, opts, cache, self.progress)
        cg, cc = tr.constraint_grid, tr.quadrature_grid
        self.evaluate = ca.Function(
            "evaluate",
            [self.x, self.p],
            [j_phys, g, scale, ca.MX(tr.T), cg.tau, cc.tau],
            ["x", "p"],
            ["J", "g", "scale", "T", "tau_constraint", "tau_quadrature"],
        )
        self.build_s = time.perf_counter() - t0
        self.progress(f"built in {self.build_s:.2f} s")

    def _run_solver(self, x0f, pf, lbx, ubx, stage):
        """One IPOPT run: (final flat x, solver stats)."""
        res = self.solver(x0=x0f, p=pf, lbx=lbx, ubx=ubx, lbg=self.lbg, ubg=self.ubg)
        return np.asarray(res["x"]).ravel(), self.solver.stats()
