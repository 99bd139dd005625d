"""The dynamics interface the engines use (issue 18): what both formulations provide,
`predyn.dynamics.Dynamics` (recursive Lagrangian, "lagrangian") and
`predyn.dynamics.SpatialDynamics` (spatial RNEA, "spatial"), as a typing Protocol.

A class need not inherit from it; `isinstance(obj, DynamicsModel)` checks that every
member below exists (runtime_checkable checks names, not signatures; the shapes are
tested in tests/test_dynamics_protocol.py). Extras of one formulation (e.g.
SpatialDynamics.id_derivatives) are not part of it: the engine asks with hasattr.
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

import casadi as ca

__all__ = ["DynamicsModel"]


@runtime_checkable
class DynamicsModel(Protocol):
    """Kinematics and inverse dynamics Functions of one model with one load layout
    (n = model.ndof, K = len(loads), P = len(model.points)).

    model: the predyn.model Model; loads: tuple of ExternalLoad (K); gravity: (3,) m/s^2;
    formulation: "lagrangian" or "spatial" (the make_dynamics name).
    inverse_dynamics(q[n], qd[n], qdd[n], f[3,K], h[3,K]) -> tau[n] (only q, qd, qdd if K = 0)
    frames(q[n]) -> origins[3,n], rotations[9,n]
    points(q[n], qd[n], qdd[n]) -> pos[3,P], vel[3,P], acc[3,P]
    com(q[n], qd[n], qdd[n]) -> c[3], cd[3], cdd[3]
    joint_axes(q[n]) -> axes[3,n], origins[3,n]
    """

    model: Any
    loads: tuple
    gravity: tuple
    formulation: str
    inverse_dynamics: ca.Function
    frames: ca.Function
    points: ca.Function
    com: ca.Function
    joint_axes: ca.Function

    def wrench_tau(self, frame, c, f, m=None, q=None):
        """Generalized forces (n,) of a global force f at the global point c (plus a free
        moment m) on the body of joint `frame`."""
        ...

    def tau(self, q, qd, qdd, f=None, h=None):
        """Numeric inverse dynamics (n,) for one state; f, h (3, K) global."""
        ...
