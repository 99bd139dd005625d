"""The transcription: B-spline control points (and T) as NLP variables, torques by inverse
dynamics on an evaluation grid, study knobs as NLP parameters (FORMULATION sec. 5).

Expressions are CasADi MX over one mapped inverse-dynamics Function; the solver may expand
them to SX. Shapes: q, qd, qdd, tau on a grid of N points are (n_dof, N).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from predyn.dynamics.protocol import DynamicsModel
from predyn.predict.bspline import ClampedBSpline


def _full(value, shape):
    """value broadcast to `shape`: a scalar, an array of that shape, or its column-major ravel."""
    v = np.asarray(value, float)
    if v.shape == tuple(shape):
        return v.copy()
    if v.size == int(np.prod(shape)):
        return v.reshape(shape, order="F").copy()
    return np.broadcast_to(v, shape).copy()


@dataclass
class Variable:
    name: str
    sym: ca.MX
    lb: np.ndarray
    ub: np.ndarray
    init: np.ndarray


@dataclass
class Parameter:
    name: str
    sym: ca.MX
    default: np.ndarray
    unit: str = ""


@dataclass
class Grid:
    """Evaluation points u in [0, 1] with their quantities (MX, (n_dof, N))."""

    u: np.ndarray
    weights: np.ndarray | None
    q: ca.MX
    qd: ca.MX
    qdd: ca.MX
    tau: ca.MX = field(default=None)  # the torques the objectives and limits see
    tau_id: ca.MX = field(default=None)  # inverse dynamics of (q, qd, qdd); equal to tau by default


@dataclass(frozen=True)
class LoadSpec:
    """A constant external point force (N, global axes) at a model point; its value is an
    NLP parameter named `load:<name>` so a study can vary it without rebuilding."""

    name: str
    point: str
    force: tuple


class Transcription:
    """Variables, parameters and grids of one predictive-dynamics problem.

    dynamics: a DynamicsModel (predyn.dynamics.protocol) built with one ExternalLoad per LoadSpec, same order.
    duration: float (fixed T, s) or None for free T with bounds `t_bounds` and guess `t_init`.
    between: constraint points strictly inside each knot interval; n_gauss: quadrature nodes
    per interval for integral objectives.
    torque_variables: torques as B-spline control points of their own (book 5.2), tied to
    the motion by tau - ID(q, qd, qdd) = 0 at the Greville abscissae; default False: torques
    are the inverse dynamics of the joint profiles wherever they are evaluated.
    """

    def __init__(self, dynamics: DynamicsModel, n_control, duration=None, t_bounds=(0.01, 10.0), t_init=1.0, between=3, n_gauss=4, loads=(),
                 torque_variables=False):
        self.dynamics = dynamics
        self.model = dynamics.model
        self.spline = ClampedBSpline(n_control)
        self.loads = tuple(loads)
        if len(self.loads) != len(dynamics.loads):
            raise ValueError("one ExternalLoad in the dynamics per LoadSpec is required")
        self.variables: list[Variable] = []
        self.parameters: list[Parameter] = []
        n = self.model.ndof
        self.P = self.add_variable("P", (n, n_control), np.tile(self.model.lower[:, None], n_control),
                                   np.tile(self.model.upper[:, None], n_control),
                                   np.tile(self.model.neutral[:, None], n_control))
        self.free_time = duration is None
        if self.free_time:
            self.T = self.add_variable("T", (1, 1), t_bounds[0], t_bounds[1], t_init)
        else:
            self.T = ca.MX(float(duration))
        self.Ptau = self.add_variable("Ptau", (n, n_control), -np.inf, np.inf, 0.0) if torque_variables else None
        self.load_params = [self.add_parameter(f"load:{ld.name}", (3, 1), np.asarray(ld.force, float), "N") for ld in self.loads]
        self.between, self.n_gauss = between, n_gauss
        self.constraint_grid = self.grid(self.spline.constraint_grid(between))
        ug, wg = self.spline.gauss_grid(n_gauss)
        self.quadrature_grid = self.grid(ug, wg)

    # -- declarations -------------------------------------------------------------------
    def add_variable(self, name, shape, lb, ub, init):
        if any(v.name == name for v in self.variables):
            raise ValueError(f"variable {name!r} declared twice")
        sym = ca.MX.sym(name, *shape)
        self.variables.append(Variable(name, sym, _full(lb, shape), _full(ub, shape), _full(init, shape)))
        return sym

    def add_parameter(self, name, shape, default, unit=""):
        for p in self.parameters:
            if p.name == name:
                return p.sym
        sym = ca.MX.sym(name, *shape)
        self.parameters.append(Parameter(name, sym, _full(default, shape), unit))
        return sym

    def variable(self, name):
        return next(v for v in self.variables if v.name == name)

    # -- evaluation ---------------------------------------------------------------------
    def states(self, u):
        """q, qd, qdd (MX, (n_dof, len(u))) at normalised times u."""
        u = np.atleast_1d(np.asarray(u, float))
        # sparse basis: each u touches at most 4 control points
        n0, n1, n2 = (ca.sparsify(ca.DM(self.spline.basis(u, k).T)) for k in range(3))
        return self.P @ n0, (self.P @ n1) / self.T, (self.P @ n2) / self.T**2

    def torques(self, q, qd, qdd):
        """Inverse-dynamics torques (n_dof, N) with the task's loads, one mapped Function."""
        npts = q.shape[1]
        fid = self.dynamics.inverse_dynamics
        if not self.loads:
            return fid.map(npts)(q, qd, qdd)
        f = ca.horzcat(*self.load_params)
        h = ca.DM.zeros(3, len(self.loads))
        mapped = fid.map(npts)
        return mapped(q, qd, qdd, ca.repmat(f, 1, npts), ca.repmat(h, 1, npts))

    def grid(self, u, weights=None):
        q, qd, qdd = self.states(u)
        tau_id = self.torques(q, qd, qdd)
        tau = tau_id if self.Ptau is None else self.Ptau @ ca.sparsify(ca.DM(self.spline.basis(u).T))
        return Grid(np.asarray(u), weights, q, qd, qdd, tau, tau_id)

    def dynamics_rows(self):
        """Equality rows tau - ID(q, qd, qdd) = 0 (N m) at the Greville abscissae when the
        torques are variables; none otherwise."""
        from predyn.predict.constraints import ConstraintRows

        if self.Ptau is None:
            return []
        # one collocation point per torque control point (the Greville abscissae), so the
        # torque spline can match the inverse dynamics there exactly
        g = self.grid(self.spline.greville)
        d = ca.vec(g.tau - g.tau_id)
        return [ConstraintRows("dynamics", d, 0.0, 0.0, 1.0, d.numel())]

    def integral(self, integrand):
        """Integral over [0, T] of a (1, N) expression on the quadrature grid: T sum w f."""
        w = ca.DM(self.quadrature_grid.weights).T
        return self.T * ca.sum2(w * integrand)

    def time_of(self, t):
        """Normalised time u of an absolute time t (s); requires a fixed duration."""
        if self.free_time:
            raise ValueError("a state at an absolute time needs a fixed duration")
        T = float(self.T)
        if not 0.0 <= t <= T + 1e-12:
            raise ValueError(f"time {t} s outside [0, {T}] s")
        return t / T
