"""What the small tasks' NLP (predyn.predict.node_problem.NodeProblem) shares with any
build over one Transcription: the packing of its variables and parameters, the two-stage
solve and warm starts, and the Solution of one solve. The physical objective is multiplied
by an NLP parameter `objective_weight` (0 in the feasibility stage) and divided by
`objective_scale` (its value at the warm start), so both stages share one build.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np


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


class TranscriptionPacking:
    """Packing of a Transcription's variables and parameters into the flat vectors of an
    NLP, and warm starts from a solution: the base of predyn.predict.node_problem.NodeProblem
    (the assembled per-node NLP) and of the tests' one-graph MX build (tests/mx_problem.py).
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
