"""Zero-moment point and ground reaction forces: the book's two-step algorithm
(FORMULATION sec. 4, book 7.7-7.8), written once for CasADi SX and numpy alike.

Global frame X forward, Y up, Z right; level ground at y = 0.

Step 1: inverse dynamics without ground reaction gives the generalized forces of the six
virtual DOFs (3 prismatic, then 3 revolute whose axes meet at the pelvis origin o). They
are the wrench the ground has to supply: the force F with a_k . F = tau_k along the
prismatic axes, the moment M_o about o with a_k . M_o = tau_k about the revolute axes.
Step 2: moved to the global origin (M_0 = M_o + o x F), the wrench acts at the ZMP
r = (x, 0, z) with only a vertical free moment m_y:

    M_0 = r x F + (0, m_y, 0)  =>  x = M_0z / F_y,  z = -M_0x / F_y,
                                   m_y = M_0y - z F_x + x F_z.

In double support the wrench is split between the feet' reference points A and B by
distance (share_A = d_B / (d_A + d_B)); each share acts at its point, both points moved by
the ZMP's offset from the line (share_A A + share_B B), so the two shares are together
exactly the wrench at the ZMP (the book moves them unchanged, which leaves a moment error
whenever the ZMP is off the segment AB). Each foot's share is applied as an external load
(the dynamics' `wrench_tau`, -J^T w) to get the real joint torques; the six virtual ones
are then 0.
"""

from __future__ import annotations

import casadi as ca
import numpy as np


def _symbolic(*xs):
    return any(isinstance(x, (ca.SX, ca.MX)) for x in xs)


def virtual_wrench(tau_virtual, axes, pelvis_origin):
    """Force F (N) and moment M_0 (N m, about the global origin) the ground must supply,
    from the six virtual generalized forces (N, N, N, N m, N m, N m).

    axes: (3, 6) global axes of the virtual DOFs at the state (prismatic: direction;
    revolute: axis through `pelvis_origin` (3,)): a_k . F = tau_k, a_k . M_o = tau_k."""
    if _symbolic(tau_virtual, axes, pelvis_origin):
        F = ca.solve(axes[:, 0:3].T, tau_virtual[0:3])
        M_o = ca.solve(axes[:, 3:6].T, tau_virtual[3:6])
        return F, M_o + ca.cross(pelvis_origin, F)
    axes, tv, o = np.asarray(axes, float), np.asarray(tau_virtual, float).ravel(), np.asarray(pelvis_origin, float).ravel()
    F = np.linalg.solve(axes[:, 0:3].T, tv[0:3])
    M_o = np.linalg.solve(axes[:, 3:6].T, tv[3:6])
    return F, M_o + np.cross(o, F)


def zmp(F, M_0, height=0.0):
    """ZMP (x, z) on the plane y = height (m; the ground, or a stair's tread) and the
    vertical free moment m_y (N m) of the wrench (F, M_0): the point p = (x, height, z)
    with M_0 = p x F + m_y e_y."""
    if isinstance(height, (int, float)) and height == 0.0:
        x = M_0[2] / F[1]
        z = -M_0[0] / F[1]
    else:
        x = (M_0[2] + height * F[0]) / F[1]
        z = (height * F[2] - M_0[0]) / F[1]
    m_y = M_0[1] - z * F[0] + x * F[2]
    return x, z, m_y


def split_shares(zx, zz, a, b, eps=1e-9):
    """Shares of feet A and B (sum 1) by distance from the ZMP (zx, zz) to their reference
    points a, b ((x, z) pairs): share_A = d_B / (d_A + d_B)."""
    lib = ca if any(isinstance(v, (ca.SX, ca.MX)) for v in (zx, zz, *a, *b)) else np
    d_a = lib.sqrt((zx - a[0]) ** 2 + (zz - a[1]) ** 2 + eps**2)
    d_b = lib.sqrt((zx - b[0]) ** 2 + (zz - b[1]) ** 2 + eps**2)
    return d_b / (d_a + d_b), d_a / (d_a + d_b)


def split_points(zx, zz, a, b, share_a, share_b):
    """Application points (x, z) of the two shares: A and B moved by the ZMP's offset
    from share_A A + share_B B, so share_A A' + share_B B' = ZMP exactly."""
    ox = zx - (share_a * a[0] + share_b * b[0])
    oz = zz - (share_a * a[1] + share_b * b[1])
    return (a[0] + ox, a[1] + oz), (b[0] + ox, b[1] + oz)


def support_margins(zx, zz, vertices):
    """Signed distances (m) of the ZMP inside each edge of a convex polygon (vertices:
    list of (x, z) in counter-clockwise order seen from above, i.e. from +Y, for which the
    book's test (r_i x Gamma_i) . n_up <= 0 holds inside). Positive inside."""
    n = len(vertices)
    return [edge_margin(zx, zz, vertices[i], vertices[(i + 1) % n]) for i in range(n)]


def edge_margin(zx, zz, a, b):
    """Signed distance (m) of the point (zx, zz) to the left of the edge a -> b (each
    (x, z)) seen from +Y: positive inside a counter-clockwise polygon with that edge."""
    (x0, z0), (x1, z1) = a, b
    lib = ca if any(isinstance(v, (ca.SX, ca.MX)) for v in (zx, zz, x0, z0, x1, z1)) else np
    gx, gz = x1 - x0, z1 - z0
    rx, rz = zx - x0, zz - z0
    # (r x Gamma) . y = r_z Gamma_x - r_x Gamma_z ; <= 0 inside  ->  margin = -that / |Gamma|
    return -(rz * gx - rx * gz) / lib.sqrt(gx**2 + gz**2)


def edge_moment(F, M_0, a, b):
    """F_y x edge_margin of the ZMP of (F, M_0) (N m): the same sign as the margin while
    F_y > 0, without the division by F_y (zero at a touch-down from flight, where the ZMP
    is undefined and the margin's derivatives unbounded). F_y x_zmp = M_z, F_y z_zmp = -M_x."""
    (x0, z0), (x1, z1) = a, b
    lib = ca if _symbolic(F, M_0, x0, z0, x1, z1) else np
    gx, gz = x1 - x0, z1 - z0
    rx, rz = M_0[2] - x0 * F[1], -M_0[0] - z0 * F[1]
    return -(rz * gx - rx * gz) / lib.sqrt(gx**2 + gz**2)


def free_moment_times_fy(F, M_0):
    """F_y x m_y (N^2 m), m_y the vertical free moment of (F, M_0) at its ZMP (see zmp):
    M_y F_y + M_x F_x + M_z F_z, finite where F_y = 0."""
    return M_0[1] * F[1] + M_0[0] * F[0] + M_0[2] * F[2]


def order_counter_clockwise(points_xz):
    """Indices ordering 2-D points (x, z) counter-clockwise seen from +Y (looking down)
    around their centroid. Seen from above with X forward and Z right, counter-clockwise
    is from +X towards -Z, i.e. decreasing atan2(z, x)."""
    p = np.asarray(points_xz, float)
    c = p.mean(axis=0)
    ang = np.arctan2(p[:, 1] - c[1], p[:, 0] - c[0])
    return list(np.argsort(-ang))


def hull_margin(zx, zz, points_xz):
    """Signed distance (m) of the point (zx, zz) inside the convex hull of the contact
    points `points_xz` ((K, 2) x, z in m; numpy): the support polygon by its definition,
    whatever order a task fixed for its edges. Positive inside: the smallest distance to
    a hull edge; negative outside: minus the distance to the hull. A hull of two points
    (a line contact) or one has no inside: minus the distance to that segment or point."""
    p = np.unique(np.asarray(points_xz, float).reshape(-1, 2), axis=0)
    hull = _hull_counter_clockwise(p)
    edges = list(zip(hull, hull[1:] + hull[:1]))  # one point: the edge (p, p)
    if len(hull) >= 3:
        m = min(edge_margin(zx, zz, a, b) for a, b in edges)
        if m >= 0.0:
            return float(m)
    # outside (or no area): the distance to the nearest point of the hull's boundary
    q = np.array([zx, zz], float)
    return -min(_segment_distance(q, a, b) for a, b in edges)


def _segment_distance(q, a, b):
    ab = b - a
    s = 0.0 if not ab.any() else float(np.clip((q - a) @ ab / (ab @ ab), 0.0, 1.0))
    return float(np.linalg.norm(q - (a + s * ab)))


def _hull_counter_clockwise(p):
    """Convex hull of 2-D points (K, 2), counter-clockwise seen from +Y (Andrew's
    monotone chain; collinear points dropped)."""
    if len(p) <= 2:
        return list(p)
    p = p[np.lexsort((p[:, 1], p[:, 0]))]
    # cross > 0: a left turn in (x, z) axes, which seen from +Y (Z right, X forward) is
    # clockwise; build the (x, z)-counter-clockwise hull, then reverse it
    cross = lambda o, a, b: (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])  # noqa: E731
    lower, upper = [], []
    for pt in p:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], pt) <= 0:
            lower.pop()
        lower.append(pt)
    for pt in p[::-1]:
        while len(upper) >= 2 and cross(upper[-2], upper[-1], pt) <= 0:
            upper.pop()
        upper.append(pt)
    return (lower[:-1] + upper[:-1])[::-1]
