"""A second build of the small tasks' NLP, for the tests only: the whole NLP as one CasADi
MX graph (the objectives' and constraints' own expressions over the Transcription),
expanded to SX, solved by IPOPT. predyn builds every NLP on the assembled per-node engine
(predyn.predict.node_problem); this independent build of the same transcription is the
oracle its tests compare variables, rows, optimum and profiles with.

    setup = build_case(spec, case, root=REPO, nlp=MXProblem)
"""

from __future__ import annotations

import time

import casadi as ca
import numpy as np

from predyn.predict.problem import TranscriptionPacking
from predyn.predict.solver import ipopt_options, nlp_solver


def _scale_column(rows):
    """(n, 1) MX of a ConstraintRows' scale (a number, a DM or an MX of parameters)."""
    sc = rows.scale if isinstance(rows.scale, ca.MX) else ca.MX(ca.DM(rows.scale))
    sc = ca.vec(sc)
    return ca.repmat(sc, rows.n, 1) if sc.numel() == 1 and rows.n != 1 else sc


class MXProblem(TranscriptionPacking):
    """min sum_k w_k J_k  s.t. constraints, over one transcription, as one MX graph.

    objectives: list of (weight, Objective); constraints: list of Constraint objects.
    options: extra CasADi/IPOPT options (merged over predict.solver.IPOPT_DEFAULTS);
    `expand` (default True) turns the MX graph into SX before the solver is created.
    """

    def __init__(self, tr, objectives, constraints, options=None, expand=True, progress=None):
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
        self.solver, self.cache_info = nlp_solver("predyn", nlp, opts), None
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
