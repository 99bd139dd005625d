"""The inverse dynamics of a node group as its own function (issue 19): z = tau_raw(y, p)
and, where the closed form exists, its Jacobian dz/dy from SpatialDynamics.id_derivatives
(Carpentier & Mansard's derivatives of the RNEA) instead of AD through the RNEA.

tau_raw(q, qd, qdd, f, h) = ID_0(q, qd, qdd) + L(q) [f; h]: the load-free part by the
closed form (64.6 k instead of 100.5 k SX instructions for the 38 active DOFs of walking;
0.46 vs 0.77 ms per evaluation), the loads' part (linear in f, h) by AD of the same RNEA
with zero gravity at rest, where only the load terms remain. A body whose loads come from
load models (a carried box: f depends on the node) keeps AD for all of it.
"""

from __future__ import annotations

import casadi as ca

from predyn.dynamics.protocol import DynamicsModel


def _zero_gravity(dyn: DynamicsModel) -> DynamicsModel:
    """The same dynamics with zero gravity (built once per dynamics object)."""
    zg = getattr(dyn, "_predyn_zero_gravity", None)
    if zg is None:
        zg = type(dyn)(dyn.model, dyn.loads, gravity=(0.0, 0.0, 0.0))
        dyn._predyn_zero_gravity = zg
    return zg


def closed_form_available(body):
    # asked of the class: on an instance the property would build the function
    return hasattr(type(body.dyn), "id_derivatives") and not body.load_models


def id_derivatives(dyn: DynamicsModel) -> ca.Function:
    """dyn.id_derivatives, through the persistent cache (predyn.predict.node_cache): the
    55-DOF model's takes 1.7-2.5 s to build and 0.13 s to load. Kept on dyn, once."""
    fun = getattr(dyn, "_predyn_id_derivatives", None)
    if fun is None:
        import inspect

        from predyn.predict.node_cache import cached_function

        fun = cached_function("id_derivatives", dyn.inverse_dynamics, lambda: dyn.id_derivatives, deriver=inspect.getfile(type(dyn)))
        dyn._predyn_id_derivatives = fun
    return fun


def inner_jacobian(body, nodes, y, p):
    """Function (y, p) -> (z, dz/dy) of the nodes' tau_raw (stacked per node time), with
    the closed-form derivatives of the load-free RNEA; None where they do not apply."""
    if not closed_form_available(body):
        return None
    dyn, act = body.dyn, body.active
    n = body.model.ndof
    zs, blocks = [], []
    for d in nodes:
        zs.append(d.tau_raw)
        D = id_derivatives(dyn)(d.q, d.qd, d.qdd)
        # y of this node: [q_a, qd_a, qdd_a] (the frozen DOFs are constants)
        jac = ca.horzcat(D[0][:, act], D[1][:, act], D[2][:, act])
        if dyn.loads:
            fs = ca.horzcat(*[d.param(f"load:{name}") for name in body.load_names])
            zero = ca.SX.zeros(n)
            loads = _zero_gravity(dyn).inverse_dynamics(d.q, zero, zero, fs, ca.SX.zeros(3, len(body.load_names)))
            jac = jac + ca.jacobian(loads, d.y)
        blocks.append(jac)
    m = len(nodes)
    na3 = blocks[0].shape[1]
    rows = []
    pad = y.numel() - na3 * m  # the Layout's extra channels after the states: z does not depend on them
    for j, b in enumerate(blocks):  # node j's z depends on its own slice of y only
        rows.append(ca.horzcat(ca.SX(n, na3 * j), b, ca.SX(n, na3 * (m - 1 - j) + pad)))
    return ca.Function("tau_raw_jac", [y, p], [ca.vertcat(*zs), ca.vertcat(*rows)], ["y", "p"], ["z", "dz_dy"], {"cse": True})
