"""Whole-body (centroidal) angular momentum about the centre of mass.

    H_G = sum_i [ m_i (c_i - G) x dc_i/dt + R_i I_i R_i^T w_i ]

over the links i with mass: c_i the link's COM (global), G the whole-body COM, I_i the
link's inertia about its COM in its joint frame (model.joints[i].link), R_i the frame's
global rotation and w_i its angular velocity from [w_i]x = dR_i/dt R_i^T. Built from the
dynamics' `frames(q)` only (forward-mode derivatives along qd), so it is the same
function for either formulation and independent of the RNEA's velocity recursion.

Herr & Popovic (2008, J Exp Biol 211:467) normalise H by M V H (body mass, walking
speed, stature) and report it within about +-0.05 in all three directions in walking.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

def angular_momentum_function(dyn):
    """CasADi Function (q[n], qd[n]) -> (H[3] kg m^2/s about the whole-body COM, global
    axes; G[3] m the COM) of a dynamics object (anything with `model` and `frames`),
    built once per object and kept on it."""
    hit = getattr(dyn, "_angular_momentum_function", None)
    if hit is not None:
        return hit
    model = dyn.model
    n = model.ndof
    q, qd = ca.SX.sym("q", n), ca.SX.sym("qd", n)
    origins, rots = dyn.frames(q)
    links = [(j.index, j.link) for j in model.joints if j.link.mass > 0]
    mtot = sum(lk.mass for _, lk in links)
    cs, terms_rot = [], ca.SX.zeros(3)
    for i, lk in links:
        R = ca.reshape(rots[:, i], 3, 3)
        cs.append(origins[:, i] + R @ ca.DM(np.asarray(lk.com, float)))
        Rd = ca.reshape(ca.jtimes(rots[:, i], q, qd), 3, 3)
        W = Rd @ R.T  # skew-symmetric: the frame's angular velocity
        w = ca.vertcat(W[2, 1], W[0, 2], W[1, 0])
        terms_rot = terms_rot + R @ (ca.DM(np.asarray(lk.inertia_com, float)) @ (R.T @ w))
    G = sum((lk.mass * c for (_, lk), c in zip(links, cs)), ca.SX.zeros(3)) / mtot
    H = terms_rot
    for (_, lk), c in zip(links, cs):
        H = H + lk.mass * ca.cross(c - G, ca.jtimes(c, q, qd))
    f = ca.Function("angular_momentum", [q, qd], [H, G], ["q", "qd"], ["H", "G"])
    dyn._angular_momentum_function = f
    return f


def normalised_angular_momentum(H, mass_kg, speed_m_s, stature_m):
    """H / (M V H_stature): Herr & Popovic's (2008) dimensionless angular momentum."""
    return np.asarray(H, float) / (float(mass_kg) * float(speed_m_s) * float(stature_m))
