"""ZMP and ground reactions (FORMULATION sec. 4) against independent oracles: statics,
the recursive Lagrangian's own external-load terms, and hand-made support polygons."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from predyn.dynamics import Dynamics, ExternalLoad, ground
from predyn.model import load_model
from predyn.predict.evaluation import Body, NodeData, Parameters, Phase, Support

from conftest import MODELS

G = 9.8062


@pytest.fixture(scope="module")
def wholebody():
    m = load_model(MODELS / "wholebody.yaml")
    return m, Dynamics(m)


def _node_function(m, dyn, phase):
    body = Body(m, dyn, list(range(m.ndof)), m.neutral, Parameters())
    y = ca.SX.sym("y", 3 * m.ndof)
    d = NodeData(body, y, ca.SX.sym("p", 0), phase)
    F, M0 = d.wrench
    zx, zz, my = d.zmp
    grf = [ca.vertcat(d.grf[s.side][0], d.grf[s.side][1][0], d.grf[s.side][1][1], d.grf[s.side][2]) for s in phase.supports]
    return body, ca.Function("f", [y], [F, M0, ca.vertcat(zx, zz, my), d.com, d.tau, d.tau_raw, ca.vertcat(*grf)])


def _phases(m):
    ds = Phase("ds", 0.0, 1.0, (Support("l", ("heel_med_l", "heel_lat_l"), m.joint_index("ankle_inversion_l")),
                                 Support("r", ("toe_r",), m.joint_index("toe_flexion_r"))))
    ss = Phase("ss", 0.0, 1.0, (Support("l", ("ball_med_l", "ball_lat_l", "toe_l"), m.joint_index("ankle_inversion_l")),))
    return ds, ss


def test_standing_still_zmp_under_com_and_body_weight(wholebody):
    m, dyn = wholebody
    _, f = _node_function(m, dyn, _phases(m)[0])
    n = m.ndof
    F, M0, z, com, tau, tau_raw, grf = (np.asarray(v).ravel() for v in f(np.concatenate([m.neutral, np.zeros(2 * n)])))
    weight = m.total_mass * G
    np.testing.assert_allclose(F, [0.0, weight, 0.0], atol=1e-9 * weight)
    np.testing.assert_allclose(z[:2], [com[0], com[2]], atol=1e-12)
    assert abs(z[2]) < 1e-9
    # the two feet together carry the body weight
    np.testing.assert_allclose(grf[1] + grf[7], weight, rtol=1e-12)


@pytest.mark.parametrize("which", [0, 1])
def test_virtual_forces_vanish_with_ground_reaction(wholebody, which):
    m, dyn = wholebody
    body, f = _node_function(m, dyn, _phases(m)[which])
    rng = np.random.default_rng(3 + which)
    n = m.ndof
    weight, leg = m.total_mass * G, 0.9
    for _ in range(5):
        q = m.neutral + 0.2 * rng.standard_normal(n)
        y = np.concatenate([q, rng.standard_normal(n), 2 * rng.standard_normal(n)])
        F, M0, z, com, tau, tau_raw, grf = (np.asarray(v).ravel() for v in f(y))
        assert np.max(np.abs(tau_raw[:6])) > 1.0  # nothing to cancel would prove nothing
        assert np.max(np.abs(tau[body.virtual])) < 1e-8 * weight * leg


def test_ground_wrench_equals_point_load_through_lagrangian_terms(wholebody):
    """The GRF applied by J^T equals the recursive Lagrangian's own external-force terms
    (F, G recursions) of a load at the same point on the same body."""
    m, _ = wholebody
    frame = m.joint_index("ankle_inversion_l")
    point_local = np.array([0.05, -0.02, 0.01])
    dyn = Dynamics(m, [ExternalLoad("x", frame, tuple(point_local))])
    rng = np.random.default_rng(1)
    n = m.ndof
    q = m.neutral + 0.3 * rng.standard_normal(n)
    f = np.array([30.0, 700.0, -20.0])
    h = np.array([1.5, -4.0, 2.0])
    tau_load = dyn.tau(q, np.zeros(n), np.zeros(n), f[:, None], h[:, None]) - dyn.tau(q, np.zeros(n), np.zeros(n))
    A = np.asarray(dyn.frames(q)[0])[:, frame]
    R = np.asarray(dyn.frames(q)[1])[:, frame].reshape(3, 3, order="F")
    point = A + R @ point_local
    # the ground reaction's path (predyn.predict.evaluation.NodeData.tau)
    gf = -np.asarray(dyn.wrench_tau(frame, point, f, h, q=q)).ravel()
    np.testing.assert_allclose(-gf, tau_load, rtol=1e-10, atol=1e-9)


def test_support_margins_on_hand_made_polygons():
    # unit square seen from above, counter-clockwise from +Y: X forward, Z right
    square = [(0.0, 0.0), (1.0, 0.0), (1.0, -1.0), (0.0, -1.0)]
    idx = ground.order_counter_clockwise([(1.0, -1.0), (0.0, 0.0), (0.0, -1.0), (1.0, 0.0)])
    ordered = [[(1.0, -1.0), (0.0, 0.0), (0.0, -1.0), (1.0, 0.0)][i] for i in idx]
    # the ordering is a rotation of the square's counter-clockwise order
    k = ordered.index(square[0])
    assert ordered[k:] + ordered[:k] == square
    m = ground.support_margins(0.25, -0.5, square)
    np.testing.assert_allclose(sorted(m), sorted([0.5, 0.75, 0.5, 0.25]), atol=1e-14)
    outside = ground.support_margins(1.5, -0.5, square)
    assert min(outside) == pytest.approx(-0.5)
    # a triangle: the centroid is inside by its inradius-type distances
    tri = [(0.0, 0.0), (2.0, 0.0), (0.0, -2.0)]
    tri = [tri[i] for i in ground.order_counter_clockwise(tri)]
    assert min(ground.support_margins(0.5, -0.5, tri)) == pytest.approx(0.5)
    assert min(ground.support_margins(1.5, -1.5, tri)) < 0


def _boundary_distance(q, hull_xz, n=20001):
    """Distance of q to a closed polygon's boundary, by sampling each edge finely."""
    pts = []
    for a, b in zip(hull_xz, np.roll(hull_xz, -1, axis=0)):
        s = np.linspace(0.0, 1.0, n)[:, None]
        pts.append(a + s * (b - a))
    return float(np.min(np.linalg.norm(np.vstack(pts) - q, axis=1)))


def test_hull_margin_against_scipy_hull_and_sampled_distances():
    from scipy.spatial import ConvexHull, Delaunay

    rng = np.random.default_rng(3)
    # a two-foot double support: a heel line and a forefoot triangle, points in any order
    # and with interior points that are no hull vertex
    pts = np.array([[0.0, 0.05], [0.0, 0.12], [-0.45, -0.10], [-0.47, -0.16], [-0.40, -0.13], [-0.30, -0.12], [-0.2, -0.05]])
    hull = ConvexHull(pts)
    tri = Delaunay(pts[hull.vertices])
    for q in rng.uniform([-0.6, -0.3], [0.15, 0.25], size=(200, 2)):
        m = ground.hull_margin(q[0], q[1], pts[rng.permutation(len(pts))])
        inside = tri.find_simplex(q) >= 0
        assert (m > 0) == inside
        if inside:
            # inside: the smallest distance to a facet (scipy's unit outward normals)
            expected = float(np.min(-(hull.equations[:, :2] @ q + hull.equations[:, 2])))
        else:
            expected = -_boundary_distance(q, pts[hull.vertices])
        assert m == pytest.approx(expected, abs=1e-5)
    # a line contact (two points) has no inside: minus the distance to the segment
    assert ground.hull_margin(0.5, 0.2, [(0.0, 0.0), (1.0, 0.0)]) == pytest.approx(-0.2)
    assert ground.hull_margin(2.0, 0.0, [(0.0, 0.0), (1.0, 0.0)]) == pytest.approx(-1.0)
    # the hull's margin agrees with the ordered edges' where the order is the hull's
    square = [(0.0, 0.0), (1.0, 0.0), (1.0, -1.0), (0.0, -1.0)]
    assert ground.hull_margin(0.25, -0.5, square) == pytest.approx(min(ground.support_margins(0.25, -0.5, square)))


def test_double_support_split_keeps_the_wrench():
    a, b = (0.1, -0.1), (0.7, 0.12)
    for zx, zz in [(0.3, 0.0), (0.65, 0.05), (0.2, -0.3)]:
        sa, sb = ground.split_shares(zx, zz, a, b)
        assert sa + sb == pytest.approx(1.0)
        pa, pb = ground.split_points(zx, zz, a, b, sa, sb)
        np.testing.assert_allclose([sa * pa[0] + sb * pb[0], sa * pa[1] + sb * pb[1]], [zx, zz], atol=1e-15)
    # nearer foot carries more
    sa, sb = ground.split_shares(0.15, -0.08, a, b)
    assert sa > 0.8


def test_zmp_rows_at_a_contact_switch():
    """A switch's rows hold the ZMP in both polygons: an edge the two share in opposite
    directions becomes one equality, the others stay inequalities, and where the new
    phase only adds contacts the ending polygon's own edges are the rows."""
    from predyn.predict.terms import ZmpSupport

    # rear: heel edge h1-h2 behind, ball edge b1-b2 in front; heel strike side: a polygon
    # behind the heel edge (t: the trailing toe), counter-clockwise seen from +Y
    order = {"rear": ["h1", "b1", "b2", "h2"], "ds": ["t1", "t2", "h1", "h2"], "ds_more": ["h1", "b1", "b2", "h2", "x"]}
    term = ZmpSupport(order=order)
    rows = term.at_switch("ds", "rear").switch_rows()
    shared = [e for e, eq in rows if eq]
    assert shared == [("h1", "h2")]  # ds's h1 -> h2 is rear's h2 -> h1
    edges = [e for e, _ in rows]
    assert len(edges) == len(set(edges)) == 4 + 4 - 1 and ("h2", "h1") not in edges
    # contacts only added (rear's points inside ds_more's): rear's edges alone
    assert [e for e, _ in term.at_switch("rear", "ds_more").switch_rows()] == term._edges("rear")
    assert [e for e, _ in term.at_switch("ds_more", "rear").switch_rows()] == term._edges("rear")
    # the bounds: the equality is [0, 0], the rest [0, inf)
    lo, hi, _ = term.at_switch("ds", "rear").bounds(None)
    assert np.all(lo == 0.0) and np.sum(hi == 0.0) == 1 and np.sum(np.isinf(hi)) == len(rows) - 1


def test_force_forms_are_the_zmp_forms_times_the_vertical_force():
    """edge_moment = F_y x edge_margin and free_moment_times_fy = F_y x m_y for random
    wrenches with F_y > 0 (the forms running uses where F_y reaches zero)."""
    rng = np.random.default_rng(7)
    for _ in range(20):
        F = rng.normal(size=3) * 100.0
        F[1] = abs(F[1]) + 1.0
        M0 = rng.normal(size=3) * 50.0
        a, b = tuple(rng.normal(size=2)), tuple(rng.normal(size=2))
        zx, zz, my = ground.zmp(F, M0)
        assert ground.edge_moment(F, M0, a, b) == pytest.approx(F[1] * ground.edge_margin(zx, zz, a, b), rel=1e-9, abs=1e-9)
        assert ground.free_moment_times_fy(F, M0) == pytest.approx(F[1] * my, rel=1e-9, abs=1e-9)
