"""Free phase durations (predyn.predict.time_warp, Layout.warp): the clock s(u) against
numeric integration and differentiation, the physical derivatives a warped node hands to
its terms against finite differences of q(t), the assembled derivatives of a warped NLP
against AD and finite differences, and equal rates against the fixed-duration NLP."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from predyn.dynamics import Dynamics
from predyn.model import load_model
from predyn.predict.assembled import AssembledNLP, Layout, NodeGroup
from predyn.predict.time_warp import TimeWarp

from conftest import MODELS, assert_nlp_derivatives

BOUNDS = (0.0, 0.2, 0.6, 1.0)
RATES = np.array([0.35, 0.6, 0.45])  # s per unit u: phase durations about 0.07, 0.24, 0.18 s


def test_clock_is_a_smooth_partition_and_integrates_to_its_durations():
    w = TimeWarp.for_phases(BOUNDS)
    np.testing.assert_allclose(w.blends, [(0.15, 0.25), (0.55, 0.65)])
    u = np.linspace(0.0, 1.0, 40001)
    B = w.basis(u)
    np.testing.assert_allclose(B.sum(axis=1), 1.0, atol=1e-14)
    assert B.min() >= -1e-15 and B.max() <= 1 + 1e-15
    # dw/du and W = int w against central differences and the trapezoid rule
    h = 1e-7  # (the second derivative jumps at a blend's ends: an error of h |H''| / 4 there)
    inner = u[(u > h) & (u < 1 - h)]
    np.testing.assert_allclose(w.basis(inner, 1), (w.basis(inner + h) - w.basis(inner - h)) / (2 * h), atol=3e-5)
    cum = np.concatenate([np.zeros((1, 3)), np.cumsum((B[1:] + B[:-1]) / 2 * np.diff(u)[:, None], axis=0)])
    np.testing.assert_allclose(w.basis(u, -1), cum, atol=1e-9)
    # the durations: the time spent in each phase's u-interval
    t = w.time(u, RATES)
    D = [np.interp(b1, u, t) - np.interp(b0, u, t) for b0, b1 in zip(BOUNDS[:-1], BOUNDS[1:])]
    np.testing.assert_allclose(w.durations_matrix @ RATES, D, atol=1e-12)
    np.testing.assert_allclose(w.rates(D), RATES, atol=1e-12)
    # s is C1: no jump of ds/du at the blend's ends; equal rates: the uniform clock t = T u
    e = np.array(w.blends).ravel()
    np.testing.assert_allclose(w.basis(e - 1e-9, 1) @ RATES, w.basis(e + 1e-9, 1) @ RATES, atol=1e-6)
    np.testing.assert_allclose(w.time(u, np.full(3, 0.5)), 0.5 * u, atol=1e-14)
    # the inverse clock
    np.testing.assert_allclose(w.inverse(t[::400], RATES), u[::400], atol=1e-12)


def test_bad_warp_is_refused():
    with pytest.raises(ValueError, match="increase from 0 to 1"):
        TimeWarp((0.0, 0.5, 0.4, 1.0), ((0.4, 0.45), (0.5, 0.55)))
    with pytest.raises(ValueError, match="not overlap"):
        TimeWarp(BOUNDS, ((0.15, 0.4), (0.3, 0.65)))
    with pytest.raises(ValueError, match="inside the two phases"):
        TimeWarp(BOUNDS, ((0.15, 0.7), (0.75, 0.8)))


def test_the_clock_is_constant_through_a_flight():
    """Into and out of a flight (phase 1 here) the rate changes on the contact side only."""
    w = TimeWarp.for_phases(BOUNDS, flights=[1])
    np.testing.assert_allclose(w.blends, [(0.1, 0.2), (0.6, 0.7)])
    u = np.linspace(0.2, 0.6, 101)
    s = w.rate(u, RATES)
    np.testing.assert_allclose(s, RATES[1], atol=1e-15)
    np.testing.assert_allclose(w.basis(u, 1) @ RATES, 0.0, atol=1e-15)
    np.testing.assert_allclose(w.durations_matrix @ RATES, [w.time(b, RATES)[0] - w.time(a, RATES)[0]
                                                            for a, b in zip(BOUNDS[:-1], BOUNDS[1:])], atol=1e-14)


def _layout(n=2, warp=True, T=0.8):
    return Layout(tuple(f"q{i}" for i in range(n)), 7, T, warp=TimeWarp.for_phases(BOUNDS) if warp else None)


def test_warped_node_gives_the_physical_derivatives_of_q_of_t():
    """q(u) a spline, t(u) the clock: the node's qd, qdd equal central differences of
    q(t(u)) in t (the oracle evaluates q at u(t +- h) through the inverse clock)."""
    lay = _layout()
    rng = np.random.default_rng(3)
    x = np.concatenate([rng.uniform(-1, 1, lay.n_active * lay.n_control), RATES])
    na, h = lay.n_active, 1e-5
    q_of_t = lambda t: np.array([(lay.node_matrix([u]) @ x)[:na] for u in lay.warp.inverse(t, RATES)])  # noqa: E731
    for u0 in (0.1, 0.19, 0.21, 0.4, 0.62, 0.9):  # inside phases and inside the blends
        y = lay.physical(lay.node_matrix([u0]) @ x, 1)
        t0 = lay.warp.time(u0, RATES)[0]
        qm, q0, qp = q_of_t(np.array([t0 - h, t0, t0 + h]))
        np.testing.assert_allclose(y[:na], q0, atol=1e-12)
        np.testing.assert_allclose(y[na : 2 * na], (qp - qm) / (2 * h), rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(y[2 * na : 3 * na], (qp - 2 * q0 + qm) / h**2, rtol=2e-3, atol=2e-3)
        # the node's tail: t, s, ds/du
        yt = lay.node_matrix([u0]) @ x
        assert yt[lay.n_y_terms(1)] == pytest.approx(t0, abs=1e-14)


def _arm_problem(warp, split=False, cheap_middle=False):
    """arm2's inverse dynamics on a path group (a time-weighted effort) and an endpoint
    pair group; with `warp` the phase rates are NLP variables (their durations rows);
    `split`: the path group through its inverse dynamics (the engine's Hessian by the chain
    rule, as the whole-body nodes); `cheap_middle`: a cost of 1 per second beside the effort,
    the middle phase's cost weighted 0.1, the phases' durations in 0.05..0.5 s summing to
    the 0.8 s (a problem whose best split is not the initial one)."""
    m = load_model(MODELS / "arm2.yaml")
    dyn = Dynamics(m)
    n = m.ndof
    lay = Layout(tuple(m.dof_names), 7, 0.8, warp=TimeWarp.for_phases(BOUNDS) if warp else None)
    y, p = ca.SX.sym("y", 3 * n), ca.SX.sym("p", 1)
    tau = dyn.inverse_dynamics(y[:n], y[n : 2 * n], y[2 * n :])
    rate = 1.0 if cheap_middle else 0.0
    path = ca.Function("path", [y, p], [tau / 10.0, p[0] * (ca.sumsqr(tau) + rate)])
    parts = {}
    if split:
        z = ca.SX.sym("z", n)
        parts = {"inner": ca.Function("tau", [y, p], [tau]),
                 "outer": ca.Function("path_outer", [y, z, p], [z / 10.0, p[0] * (ca.sumsqr(z) + rate)])}
    y2 = ca.SX.sym("y2", 6 * n)
    pair = ca.Function("pair", [y2, p], [ca.vertcat(y2[3 * n : 4 * n] - y2[:n] - 1.0, y2[4 * n : 5 * n]), ca.SX(0)])
    ug, wg = lay.spline.gauss_grid(3)
    if cheap_middle:
        wg = wg * np.where((ug > BOUNDS[1]) & (ug < BOUNDS[2]), 0.1, 1.0)
    groups = [NodeGroup("path", ug[:, None], path, -np.ones(n), np.ones(n), np.ones(n), wg, time_weighted=True, **parts),
              NodeGroup("pair", np.array([[0.0, 1.0]]), pair, np.zeros(2 * n), np.zeros(2 * n), np.ones(2 * n), np.zeros(1))]
    if warp:
        yd = ca.SX.sym("yd", lay.n_y(2))
        b = lay.n_y_terms(2)
        dur = ca.Function("dur", [yd, p], [yd[b + 3] - yd[b], ca.SX(0)])
        groups.append(NodeGroup("durations", np.array([[0.0, 0.2], [0.2, 0.6], [0.6, 1.0]]), dur, np.array([0.05]),
                                np.array([0.5]), np.ones(1), np.zeros(3), engine_inputs=True))
        if cheap_middle:
            groups.append(NodeGroup("total", np.array([[0.0, 1.0]]), dur, np.array([0.8]), np.array([0.8]), np.ones(1),
                                    np.zeros(1), engine_inputs=True))
    nx = lay.n_x
    lo, hi = -np.full(nx, 3.0), np.full(nx, 3.0)
    if warp:
        lo[lay.rates_offset :], hi[lay.rates_offset :] = 0.1, 3.0
    return lay, AssembledNLP(lay, groups, 1, lo, hi)


@pytest.mark.parametrize("split", [False, True])
def test_warped_nlp_derivatives_match_ad_and_finite_differences(split):
    lay, nlp = _arm_problem(warp=True, split=split)
    if split:  # the inverse dynamics' own functions, the clock chained outside them
        assert nlp.groups[0].inner_map is not None and nlp.groups[0].inner.size1_in(0) == 3 * lay.n_active
    rng = np.random.default_rng(1)
    for _ in range(2):
        xv = np.concatenate([rng.uniform(-1, 1, lay.rates_offset), rng.uniform(0.4, 1.2, 3)])
        assert_nlp_derivatives(nlp, xv, np.array([1.3]), 0.7, rng.standard_normal(nlp.n_constraints))


def test_equal_rates_are_the_fixed_duration_nlp():
    """Rates all T: the same objective and rows as the fixed-T build (plus the durations
    rows, then T times the phases' u-lengths); the effort integral is over physical time."""
    lay_w, nlp_w = _arm_problem(warp=True)
    lay_f, nlp_f = _arm_problem(warp=False)
    rng = np.random.default_rng(2)
    xf = rng.uniform(-1, 1, lay_f.n_x)
    xw = np.concatenate([xf, np.full(3, 0.8)])
    fw, gw = (np.asarray(v).ravel() for v in nlp_w.fg(xw, [1.0]))
    ff, gf = (np.asarray(v).ravel() for v in nlp_f.fg(xf, [1.0]))
    assert fw == pytest.approx(ff[0], rel=1e-12)
    np.testing.assert_allclose(gw[: gf.size], gf, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(gw[gf.size :], 0.8 * np.diff(BOUNDS), atol=1e-12)


def test_free_durations_are_no_worse_than_any_fixed_split():
    """The oracle is the fixed-duration problem itself: the free split's optimum against
    the same problem with its rates held at other splits (same total), each solved on its
    own. A cost of 1 per second, ten times cheaper in the middle phase, moves the split
    away from the initial 0.16 / 0.32 / 0.32 s; no held split does better, and the free
    one is the best of them to the solver's tolerance."""
    lay, nlp = _arm_problem(warp=True, split=True, cheap_middle=True)
    k, M = lay.rates_offset, lay.warp.durations_matrix
    x0 = np.concatenate([np.zeros(k), lay.nominal_rates()])
    free = nlp.solve(x0, np.array([1.0]), "optimal", {"ipopt.print_level": 0})
    assert free["success"]
    D = M @ free["x"][k:]
    assert D.sum() == pytest.approx(0.8, abs=1e-8)
    assert np.abs(D - M @ lay.nominal_rates()).max() > 0.02  # it moved
    lo, hi = nlp.lbx.copy(), nlp.ubx.copy()
    for shift in ([0.0, 0.05, -0.05], [0.0, -0.05, 0.05], [0.03, -0.03, 0.0], [-0.03, 0.0, 0.03]):
        r = lay.warp.rates(D + np.array(shift))
        nlp.lbx[k:], nlp.ubx[k:] = r, r
        x1 = free["x"].copy()
        x1[k:] = r
        held = nlp.solve(x1, np.array([1.0]), "optimal", {"ipopt.print_level": 0})
        nlp.lbx, nlp.ubx = lo.copy(), hi.copy()
        assert held["success"]
        assert held["f"] > free["f"] - 1e-9, (shift, held["f"], free["f"])
