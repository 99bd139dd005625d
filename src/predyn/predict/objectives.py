"""Performance measures as composable objects (FORMULATION sec. 6, book 5.4).

Each objective returns a scalar MX from a Transcription in physical units (the Problem
scales the total); some add auxiliary variables and constraints (min-max).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from predyn.predict.constraints import ConstraintRows


class Objective:
    name = "objective"
    unit = ""

    def expression(self, tr):  # pragma: no cover - interface
        raise NotImplementedError

    def constraints(self, tr):
        """Extra constraint rows the objective needs (default none)."""
        return []

    def warm_start(self, tr, values):
        """Adjust auxiliary variables' initial values from evaluated quantities (default none)."""


@dataclass
class Constant(Objective):
    """J = c: the feasibility stage."""

    name = "constant"
    value: float = 0.0

    def expression(self, tr):
        return ca.MX(self.value)


@dataclass
class DynamicEffort(Objective):
    """J = integral of sum_i (tau_i / s_i)^2 dt, s_i = 1 (plain, N^2 m^2 s) or |tau|max_i
    per DOF (normalised, eq. 7.26, s)."""

    name = "effort"
    normalise: tuple | None = None

    @property
    def unit(self):
        return "s" if self.normalise is not None else "N^2 m^2 s"

    def expression(self, tr):
        tau = tr.quadrature_grid.tau
        if self.normalise is not None:
            tau = tau / ca.DM(np.asarray(self.normalise, float))
        return tr.integral(ca.sum1(tau**2))


@dataclass
class MinTime(Objective):
    """J = T (s); needs a free duration."""

    name = "mintime"
    unit = "s"

    def expression(self, tr):
        if not tr.free_time:
            raise ValueError("min-time objective needs a free duration")
        return tr.T


@dataclass
class MinMaxTorque(Objective):
    """min lambda s.t. -lambda <= tau_i(t) <= lambda at the constraint points (N m).

    `scale` (N m) is the typical torque used to scale the auxiliary constraints."""

    name = "minmax"
    unit = "N m"
    scale: float = 1.0

    def _lam(self, tr):
        if not any(v.name == "lambda" for v in tr.variables):
            tr.add_variable("lambda", (1, 1), 0.0, np.inf, self.scale)
        return tr.variable("lambda").sym

    def expression(self, tr):
        return self._lam(tr)

    def constraints(self, tr):
        lam, tau = self._lam(tr), tr.constraint_grid.tau
        n = tau.numel()
        upper = ca.vec(tau) - lam
        lower = ca.vec(tau) + lam
        return [
            ConstraintRows("minmax_upper", upper / self.scale, -np.inf, 0.0, self.scale, n),
            ConstraintRows("minmax_lower", lower / self.scale, 0.0, np.inf, self.scale, n),
        ]

    def warm_start(self, tr, values):
        tr.variable("lambda").init[:] = float(np.max(np.abs(values["tau_constraint"])))


@dataclass
class TimeEnergy(Objective):
    """J = integral of [(1 - u) + u sum tau^2] dt (book 4.8 lifting; u in [0, 1])."""

    name = "time_energy"
    unit = "mixed (s, N^2 m^2 s)"
    u: float = 0.01

    def expression(self, tr):
        effort = tr.integral(ca.sum1(tr.quadrature_grid.tau**2))
        return (1.0 - self.u) * tr.T + self.u * effort


@dataclass
class ParameterWeighted(Objective):
    """w * J_inner with w the NLP parameter `cost_weight:<name>` (default `default`): the
    weight of one term of a weighted sum changes without a rebuild (an identification's
    inner solves, a study over weights). The Problem's own weight of this entry is 1."""

    inner: Objective = None
    term_name: str = ""
    default: float = 1.0

    @property
    def name(self):
        return self.term_name or self.inner.name

    @property
    def unit(self):
        return self.inner.unit

    def weight_parameter(self, tr):
        return tr.add_parameter(f"cost_weight:{self.name}", (1, 1), float(self.default))

    def expression(self, tr):
        return self.weight_parameter(tr) * self.inner.expression(tr)

    def constraints(self, tr):
        return self.inner.constraints(tr)

    def warm_start(self, tr, values):
        self.inner.warm_start(tr, values)


OBJECTIVES = {
    "constant": Constant,
    "effort": DynamicEffort,
    "mintime": MinTime,
    "minmax": MinMaxTorque,
    "time_energy": TimeEnergy,
}
