"""Whole-body angular momentum and point accelerations as terms (issue 17 sec. 2):
`angular_momentum`, cost or path, on chosen global axes, normalised as Herr & Popovic
(2008, J Exp Biol 211:467) do, by M V H: body mass, walking speed and the COM's height
(here the model's standing COM height). They found it small in all three directions
throughout normal walking ("highly regulated", large segment-to-segment cancellations);
a torque-squared effort does not reward that by itself.

`point_acceleration` (cost): chosen points' accelerations over g, e.g. head stability.

The angular momentum is predyn.dynamics.momentum (Pinocchio's centroidal momentum in the tests).
Registers itself in the catalogue (predyn.predict.catalogue)."""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from predyn.errors import InputError
from predyn.predict.gait_terms import _check_points
from predyn.predict.term_base import Term, _common, register

__all__ = ["AngularMomentum", "PointAcceleration", "standing_com_height"]

AXES = {"x": 0, "y": 1, "z": 2}


def standing_com_height(model, dyn):
    """Height (m) of the whole-body COM above the lowest model point at the neutral
    posture (the model's feet on the ground)."""
    n = model.ndof
    z = np.zeros(n)
    pos = np.asarray(dyn.points(model.neutral, z, z)[0])
    com = np.asarray(dyn.com(model.neutral, z, z)[0]).ravel()
    return float(com[1] - pos[1].min())


@register
@dataclass
class AngularMomentum(Term):
    """H_G (kg m^2/s, global axes: x forward, y up, z lateral) on `axes`, divided by
    M V H. cost: integral of sum (H / MVH)^2 dt; path: |H / MVH| <= max_normalised."""

    kind = "angular_momentum"
    modes = ("cost", "path")
    schema_props = {
        "axes": {"type": "array", "items": {"enum": list(AXES)}, "minItems": 1, "uniqueItems": True},
        "speed_m_s": {"type": "number", "exclusiveMinimum": 0,
                      "description": "V of the normaliser M V H (default: the gait's speed)"},
        "max_normalised": {"type": "number", "exclusiveMinimum": 0, "description": "path: the bound on |H| / (M V H)"},
    }
    axes: tuple = (0, 1, 2)
    scale: float = 1.0  # M V H, kg m^2/s
    max_normalised: float = np.inf

    @classmethod
    def from_spec(cls, spec, ctx):
        speed = spec.get("speed_m_s", ctx.task.speed_m_s)
        if speed is None:
            raise InputError(ctx.path, "terms.angular_momentum.speed_m_s", "a speed (m/s) for the normaliser M V H (the task has no gait speed)")
        if spec.get("mode") == "path" and "max_normalised" not in spec:
            raise InputError(ctx.path, "terms.angular_momentum.max_normalised", "the bound on |H| / (M V H) of a path term")
        height = standing_com_height(ctx.model, ctx.body.dyn)
        axes = tuple(AXES[a] for a in spec.get("axes", ["x", "y", "z"]))
        return cls(**_common(spec), axes=axes, scale=float(ctx.body.mass * float(speed) * height),
                   max_normalised=float(spec.get("max_normalised", np.inf)))

    def value(self, nodes):
        H = nodes[0].angular_momentum
        return H[list(self.axes)]

    def normaliser(self):
        return self.scale

    def bounds(self, nodes):
        return -self.max_normalised * self.scale, self.max_normalised * self.scale, self.scale

    def labels(self, n):
        return [f"H_{'xyz'[a]}" for a in self.axes][:n]


@register
@dataclass
class PointAcceleration(Term):
    """Global accelerations (m/s^2) of model points, each divided by g: as a cost, head
    stability (the head's accelerations; one of the criteria Veerkamp et al. 2021, J
    Biomech 123:110530, weigh in their combined cost of predicted gait); points spread over
    the head (front and back) carry its angular acceleration too."""

    kind = "point_acceleration"
    modes = ("cost",)
    schema_props = {"points": {"type": "array", "items": {"type": "string"}, "minItems": 1},
                    "axes": {"type": "array", "items": {"enum": list(AXES)}, "minItems": 1, "uniqueItems": True}}
    points: tuple = ()
    axes: tuple = (0, 1, 2)
    gravity: float = 9.81

    @classmethod
    def from_spec(cls, spec, ctx):
        _check_points(ctx, {f"points.{k}": n for k, n in enumerate(spec.get("points", []))}, "point_acceleration")
        if not spec.get("points"):
            raise InputError(ctx.path, "terms.point_acceleration.points", "a list of model points (e.g. the head's)")
        return cls(**_common(spec), points=tuple(spec["points"]), axes=tuple(AXES[a] for a in spec.get("axes", ["x", "y", "z"])),
                   gravity=float(ctx.body.gravity))

    def value(self, nodes):
        d = nodes[0]
        return ca.vertcat(*[d.acceleration(p)[list(self.axes)] for p in self.points])

    def normaliser(self):
        return self.gravity

    def labels(self, n):
        return [f"{p}:{'xyz'[a]}" for p in self.points for a in self.axes][:n]
