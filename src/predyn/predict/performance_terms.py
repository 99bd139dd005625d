"""The book's other performance measures as cost terms (sec. 5.4, FORMULATION sec. 6;
issue 17 sec. 2): `mechanical_energy` (eq. 5.8, the integral of sum |tau_i qd_i|) and
`joint_acceleration` (the smoothness alternative the book gives next to jerk, eq. 5.10:
the integral of the squared joint accelerations). Registers itself in the catalogue
(predyn.predict.catalogue).

A cost term's integrand is sum ((value - target) / normaliser)^2 (predyn.predict
.term_base), so mechanical_energy's value is sqrt(|tau qd|) per DOF, smoothed:
value_i^2 = sqrt((tau_i qd_i)^2 + eps^2), with eps = 1e-3 of the normalising power.
"""

from __future__ import annotations

import fnmatch
from dataclasses import dataclass

import casadi as ca
import numpy as np

from predyn.errors import InputError
from predyn.predict.term_base import Term, _common, register

__all__ = ["MechanicalEnergy", "JointAcceleration"]


def _select(spec, ctx, kind):
    """Indices (into the model's DOFs) of the actuated DOFs matching spec['dofs']
    (default: all actuated), with an InputError naming a pattern that matches none."""
    names = list(ctx.actuated_names) if ctx.actuated_names else [j.name for j in ctx.model.joints]
    chosen = []
    for k, pat in enumerate(spec.get("dofs", ["*"])):
        hits = [n for n in names if fnmatch.fnmatch(n, pat)]
        if not hits:
            raise InputError(ctx.path, f"terms.{kind}.dofs.{k}", "a pattern matching actuated DOFs", pat)
        chosen += [n for n in hits if n not in chosen]
    all_names = [j.name for j in ctx.model.joints]
    return tuple(sorted(all_names.index(n) for n in chosen))


DOFS_SCHEMA = {"type": "array", "items": {"type": "string"}, "minItems": 1}


@register
@dataclass
class MechanicalEnergy(Term):
    """Book eq. 5.8: integral over T of sum_i |tau_i qd_i| (the active torques' power,
    absolute, so negative work costs as positive), over body weight x 1 m/s: the cost is
    in (m g x 1 m/s) x s."""

    kind = "mechanical_energy"
    modes = ("cost",)
    needs_dynamics = True
    schema_props = {"dofs": DOFS_SCHEMA}
    index: tuple = ()
    power_scale: float = 1.0  # W

    @classmethod
    def from_spec(cls, spec, ctx):
        return cls(**_common(spec), index=_select(spec, ctx, "mechanical_energy"),
                   power_scale=float(ctx.body.mass * ctx.body.gravity * 1.0))

    def value(self, nodes):
        d = nodes[0]
        tau = d.tau_active
        eps = 1e-3 * self.power_scale
        return ca.vertcat(*[(((tau[i] * d.qd[i]) ** 2 + eps ** 2) ** 0.25) for i in self.index])

    def normaliser(self):
        return float(np.sqrt(self.power_scale))


@register
@dataclass
class JointAcceleration(Term):
    """Integral over T of sum_i (qdd_i / a_ref)^2 on the chosen DOFs (rad/s^2 or m/s^2):
    smoothness (book sec. 5.4's alternative to the torque jerk)."""

    kind = "joint_acceleration"
    modes = ("cost",)
    schema_props = {"dofs": DOFS_SCHEMA,
                    "reference_rad_s2": {"type": "number", "exclusiveMinimum": 0, "description": "a_ref (default 10)"}}
    index: tuple = ()
    reference: float = 10.0

    @classmethod
    def from_spec(cls, spec, ctx):
        return cls(**_common(spec), index=_select(spec, ctx, "joint_acceleration"),
                   reference=float(spec.get("reference_rad_s2", 10.0)))

    def value(self, nodes):
        d = nodes[0]
        return ca.vertcat(*[d.qdd[i] for i in self.index])

    def normaliser(self):
        return self.reference
