"""Recursive kinematics and inverse dynamics as CasADi functions.

Two formulations of the same Functions (same names, signatures and semantics):
  - "lagrangian": `Dynamics`, the book's recursive Lagrangian (4x4 matrices; the reference);
  - "spatial": `SpatialDynamics`, a spatial-vector RNEA (about 2.5x fewer SX instructions
    for the 55-DOF model, and a smaller Jacobian), plus `joint_axes` and `wrench_tau`.
"""

from predyn.dynamics.protocol import DynamicsModel
from predyn.dynamics.recursive import Dynamics, ExternalLoad
from predyn.dynamics.spatial import SpatialDynamics

FORMULATIONS = {"spatial": SpatialDynamics, "lagrangian": Dynamics}


def make_dynamics(model, loads=(), gravity=None, formulation="spatial") -> DynamicsModel:
    """Dynamics Functions of `model` with one load layout in the chosen formulation
    ("spatial": SpatialDynamics, default; "lagrangian": Dynamics); both are a
    DynamicsModel (predyn.dynamics.protocol)."""
    try:
        cls = FORMULATIONS[formulation]
    except KeyError:
        raise ValueError(f"make_dynamics: formulation must be one of {sorted(FORMULATIONS)}, got {formulation!r}") from None
    return cls(model, loads=loads, gravity=gravity)


__all__ = ["Dynamics", "DynamicsModel", "ExternalLoad", "SpatialDynamics", "make_dynamics", "FORMULATIONS"]
