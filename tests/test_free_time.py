"""Free final time in the assembled engine (predyn.predict.assembled, Layout.free_time):
T is an NLP variable in every node's inputs; checked against closed forms of the double
integrator q'' = a (rest to rest over distance 1) and against AD / finite differences."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from predyn.predict.assembled import AssembledNLP, Layout, NodeGroup, time_inputs

from conftest import assert_nlp_derivatives


def _double_integrator(objective, n_control=12, between=3, a_max=None, T0=1.5):
    lay = Layout(("x",), n_control, T0, aux_names=("T",), free_time=True)
    sp = lay.spline
    y1, y2, p = ca.SX.sym("y", 4), ca.SX.sym("y2", 7), ca.SX.sym("p", 1)
    q, qd, qdd, T = y1[0], y1[1], y1[2], y1[3]
    groups = []
    # boundary: q(0) = 0, qd(0) = 0, q(T) = 1, qd(T) = 0 (the pair node's y: q, qd, qdd at 0 and 1, then T)
    bnd = ca.Function("bnd", [y2, p], [ca.vertcat(y2[0], y2[1], y2[3] - 1.0, y2[4]), ca.SX(0)])
    groups.append(NodeGroup("boundary", np.array([[0.0, 1.0]]), bnd, np.zeros(4), np.zeros(4), np.ones(4), np.zeros(1)))
    if a_max is not None:
        u = sp.constraint_grid(between)[:, None]
        acc = ca.Function("acc", [y1, p], [qdd / a_max, ca.SX(0)])
        groups.append(NodeGroup("acc", u, acc, -np.ones(1), np.ones(1), np.full(1, a_max), np.zeros(len(u))))
    if objective in ("mintime", "time_effort"):
        groups.append(NodeGroup("time", np.array([[0.0]]), ca.Function("t", [y1, p], [ca.SX(0, 1), T]), np.zeros(0), np.zeros(0), np.zeros(0), np.ones(1)))
    if objective == "time_effort":
        ug, wg = sp.gauss_grid(4)
        eff = ca.Function("eff", [y1, p], [ca.SX(0, 1), p[0] * qdd**2])
        groups.append(NodeGroup("effort", ug[:, None], eff, np.zeros(0), np.zeros(0), np.zeros(0), wg, time_weighted=True))
    lbx = np.full(lay.n_x, -50.0)
    ubx = np.full(lay.n_x, 50.0)
    lbx[lay.t_index()], ubx[lay.t_index()] = 0.1, 10.0
    nlp = AssembledNLP(lay, groups, 1, lbx, ubx)
    x0 = lay.pack({"P": np.linspace(0.0, 1.0, n_control)[None, :], "T": T0})
    return lay, nlp, x0


def test_time_effort_optimum_is_the_closed_form():
    # min T + integral a^2 dt: the best a for a given T is linear (J_e = 12 / T^3, a cubic q,
    # in the spline space, integrated exactly by 4-point Gauss), so T* = 36^(1/4) = sqrt(6)
    lay, nlp, x0 = _double_integrator("time_effort")
    res = nlp.solve(x0, np.array([1.0]), "optimal", options={"ipopt.tol": 1e-10})
    assert res["success"]
    T = lay.unpack(res["x"])["T"]
    assert T == pytest.approx(np.sqrt(6.0), rel=1e-7)
    assert res["f"] == pytest.approx(np.sqrt(6.0) + 12.0 / 6.0**1.5, rel=1e-7)
    # and with the effort weighted by k: 1 = 36 k / T^4
    res = nlp.solve(x0, np.array([4.0]), "optimal", options={"ipopt.tol": 1e-10})
    assert lay.unpack(res["x"])["T"] == pytest.approx(144.0**0.25, rel=1e-7)


def test_min_time_with_bounded_acceleration_approaches_bang_bang():
    # bang-bang: |a| <= 1 gives T = 2 s; the cubic spline, bounded at its constraint points
    # only, comes within a few per cent and converges with the control points
    Ts = []
    for n in (10, 20):
        lay, nlp, x0 = _double_integrator("mintime", n_control=n, a_max=1.0)
        res = nlp.solve(x0, np.array([1.0]), "optimal")
        assert res["success"]
        Ts.append(lay.unpack(res["x"])["T"])
    assert abs(Ts[1] - 2.0) < abs(Ts[0] - 2.0) < 0.1
    assert abs(Ts[1] - 2.0) < 0.05


def test_free_time_derivatives_match_ad_and_finite_differences():
    lay, nlp, _ = _double_integrator("time_effort", n_control=7, a_max=2.0)
    rng = np.random.default_rng(1)
    for _ in range(3):
        xv = rng.uniform(-1, 1, lay.n_x)
        xv[lay.t_index()] = rng.uniform(0.5, 2.0)  # central differences in every variable, T included
        assert_nlp_derivatives(nlp, xv, np.array([1.3]), 0.7, rng.standard_normal(nlp.n_constraints))


def test_free_time_node_equals_fixed_time_node_at_that_T():
    # the wrapped node at T equals the fixed-T layout's node at duration T (states scaled
    # by 1/T, 1/T^2; a time-weighted cost times T)
    T = 0.7
    free = Layout(("a", "b"), 6, 1.0, aux_names=("T",), free_time=True)
    fixed = Layout(("a", "b"), 6, T, aux_names=("T",))
    y, p = ca.SX.sym("y", 7), ca.SX.sym("p", 1)
    fun = ca.Function("h", [y, p], [ca.vertcat(y[2] * y[4], y[3] + y[5] ** 2), p[0] * ca.sumsqr(y[:6])])
    grp = NodeGroup("h", np.array([[0.3], [0.8]]), fun, -np.ones(2), np.ones(2), np.ones(2), np.array([0.5, 0.5]), time_weighted=True)
    gf, gx = time_inputs(free, grp), time_inputs(fixed, grp)
    np.testing.assert_allclose(gx.weights, 0.5 * T)
    x = np.random.default_rng(3).standard_normal(free.n_x)
    x[free.t_index()] = T
    for k in range(2):
        yf = free.node_matrix(grp.times[k]) @ x
        yx = fixed.node_matrix(grp.times[k]) @ x
        a, b = gf.function(yf, 2.0), gx.function(yx, 2.0)
        np.testing.assert_allclose(np.asarray(a[0]), np.asarray(b[0]), rtol=1e-12)
        assert float(a[1]) * gf.weights[k] == pytest.approx(float(b[1]) * gx.weights[k], rel=1e-12)


def _kron_node_matrix(lay, times):
    """The per-node construction node_matrices replaced: basis row / T^d kron I per time."""
    import scipy.sparse as sp

    na, M, T = lay.n_active, lay.n_control, 1.0 if lay.free_time else lay.duration
    blocks = []
    for u in times:
        for d in range(3):
            row = lay.spline.basis([u], d)[0] / T**d
            row[np.abs(row) < 1e-15] = 0.0
            blocks.append(sp.kron(sp.csr_matrix(row[None, :]), sp.identity(na, format="csr")))
    states = sp.vstack(blocks)
    naux = len(lay.aux_names)
    a = sp.hstack([states, sp.csr_matrix((states.shape[0], naux))])
    if naux:
        a = sp.vstack([a, sp.hstack([sp.csr_matrix((naux, na * M)), sp.identity(naux)])])
    return a.tocsr()


@pytest.mark.parametrize("free", [False, True])
def test_node_matrices_equal_the_per_node_construction(free):
    import scipy.sparse as sp

    lay = Layout(("a", "b", "c"), 9, 0.83, aux_names=("T", "s"), free_time=free, breakpoints=(0.1, 0.25, 0.5, 0.6, 0.9))
    rng = np.random.default_rng(4)
    for m in (1, 2):
        times = np.sort(rng.uniform(0, 1, (7, m)), axis=1)
        times[0] = 0.0
        times[-1] = 1.0
        ref = sp.vstack([_kron_node_matrix(lay, t) for t in times]).tocsr()
        got = lay.node_matrices(times)
        assert got.shape == ref.shape
        assert abs(got - ref).max() == 0.0  # the same values, bit for bit
        np.testing.assert_array_equal((got != 0).toarray(), (ref != 0).toarray())


@pytest.mark.parametrize("free", [False, True])
def test_extra_splines_in_the_node_inputs(free):
    """Layout with extra spline channels (torque variables, book sec. 5.2; a double
    support's reaction): a node's y is q, qd, qdd per time, the auxiliaries, then the
    channels per time, each the spline of its own control points (q's derivatives in u
    with a free T, the channels never scaled); pack/unpack invert."""
    lay = Layout(("a", "b"), 7, 0.6, aux_names=("T", "s"), free_time=free, extra_channels=3)
    rng = np.random.default_rng(5)
    P, E = rng.normal(size=(2, 7)), rng.normal(size=(3, 7))
    x = lay.pack({"P": P, "T": 0.6, "s": -0.3, "E": E})
    assert x.size == lay.n_x == 2 * 7 + 3 * 7 + 2
    back = lay.unpack(x)
    np.testing.assert_array_equal(back["P"], P)
    np.testing.assert_array_equal(back["E"], E)
    times = np.array([[0.0, 0.31], [0.5, 0.77], [0.9, 1.0]])
    assert lay.n_y(2) == 2 * (3 * 2 + 3) + 2 and lay.extra_offset(2) == 14
    y = (lay.node_matrices(times) @ x).reshape(len(times), lay.n_y(2))
    T = 1.0 if free else 0.6
    for k, t in enumerate(times):
        B = [lay.spline.basis(t, d) for d in range(3)]  # (2 times, 7)
        for j in range(2):
            for d in range(3):
                np.testing.assert_allclose(y[k, (3 * j + d) * 2 : (3 * j + d + 1) * 2], P @ B[d][j] / T**d, atol=1e-12)
            np.testing.assert_allclose(y[k, 14 + 3 * j : 17 + 3 * j], E @ B[0][j], atol=1e-12)
        np.testing.assert_array_equal(y[k, 12:14], [0.6, -0.3])
