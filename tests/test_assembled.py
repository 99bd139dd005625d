"""The assembled-derivative NLP (predyn.predict.assembled): its gradient, constraint
Jacobian and Lagrangian Hessian against CasADi's own AD of the same f, g and against
central finite differences; the named warm start; a solve against a closed form."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from predyn.dynamics import Dynamics
from predyn.model import load_model
from predyn.predict.assembled import AssembledNLP, Layout, NodeGroup

from conftest import MODELS


def _problem(T=0.8, compiler="none"):
    m = load_model(MODELS / "arm2.yaml")
    dyn = Dynamics(m)
    lay = Layout(tuple(m.dof_names), 6, T, aux_names=("s",))
    n = m.ndof
    y = ca.SX.sym("y", 3 * n + 1)
    p = ca.SX.sym("p", 2)
    q, qd, qdd, s = y[0:n], y[n : 2 * n], y[2 * n : 3 * n], y[3 * n]
    tau = dyn.inverse_dynamics(q, qd, qdd)
    path = ca.Function("path", [y, p], [ca.vertcat(tau / 10.0, ca.sin(q[0]) * q[1] * s), p[0] * ca.sumsqr(tau) + p[1] * s**2])
    ypair = ca.SX.sym("y2", 2 * 3 * n + 1)
    a, b = ypair[0:n], ypair[3 * n : 4 * n]
    pair = ca.Function("pair", [ypair, p], [ca.vertcat(b - a - 1.0, ypair[3 * n + n : 3 * n + 2 * n]), ca.SX(0)])
    u = np.linspace(0.0, 1.0, 7)[:, None]
    groups = [
        NodeGroup("path", u, path, -np.ones(3), np.ones(3), np.ones(3), np.full(7, T / 7)),
        NodeGroup("pair", np.array([[0.0, 1.0]]), pair, np.zeros(4), np.zeros(4), np.ones(4), np.zeros(1)),
    ]
    nlp = AssembledNLP(lay, groups, 2, -np.full(lay.n_x, 5.0), np.full(lay.n_x, 5.0), compiler=compiler)
    return m, lay, nlp


def test_assembled_derivatives_match_casadi_ad_and_finite_differences():
    _, lay, nlp = _problem()
    x = ca.MX.sym("x", lay.n_x)
    p = ca.MX.sym("p", 2)
    lf, lg = ca.MX.sym("lf"), ca.MX.sym("lg", nlp.n_constraints)
    f, g = nlp.fg(x, p)
    ad_grad = ca.Function("g", [x, p], [ca.gradient(f, x)])
    ad_jac = ca.Function("j", [x, p], [ca.jacobian(g, x)])
    ad_hess = ca.Function("h", [x, p, lf, lg], [ca.hessian(lf * f + ca.dot(lg, g), x)[0]])
    rng = np.random.default_rng(0)
    for _ in range(3):
        xv = rng.uniform(-1, 1, lay.n_x)
        pv = rng.uniform(0.5, 2.0, 2)
        lfv, lgv = 0.7, rng.standard_normal(nlp.n_constraints)
        gf = np.asarray(nlp.derivatives["grad_f"](xv, pv)[1]).ravel()
        jg = np.asarray(ca.densify(nlp.derivatives["jac_g"](xv, pv)[1]))
        H = np.asarray(ca.densify(nlp._hessian()(xv, pv, lfv, lgv)))
        H = np.triu(H) + np.triu(H, 1).T
        np.testing.assert_allclose(gf, np.asarray(ad_grad(xv, pv)).ravel(), rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(jg, np.asarray(ca.densify(ad_jac(xv, pv))), rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(H, np.asarray(ca.densify(ad_hess(xv, pv, lfv, lgv))), rtol=1e-9, atol=1e-9)
        # and central differences of the (numeric) f and g
        e, fd_grad, fd_jac = 1e-6, np.zeros(lay.n_x), np.zeros_like(jg)
        for k in range(lay.n_x):
            d = np.zeros(lay.n_x)
            d[k] = e
            fp, gp = (np.asarray(v).ravel() for v in nlp.fg(xv + d, pv))
            fm, gm = (np.asarray(v).ravel() for v in nlp.fg(xv - d, pv))
            fd_grad[k] = (fp - fm)[0] / (2 * e)
            fd_jac[:, k] = (gp - gm) / (2 * e)
        np.testing.assert_allclose(gf, fd_grad, rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(jg, fd_jac, rtol=1e-6, atol=1e-6)


def test_node_matrix_gives_spline_states():
    _, lay, _ = _problem()
    rng = np.random.default_rng(2)
    P = rng.standard_normal((lay.n_active, lay.n_control))
    x = lay.pack({"P": P, "s": 0.3})
    for u in (0.0, 0.37, 1.0):
        y = lay.node_matrix([u]) @ x
        sp = lay.spline
        for d in range(3):
            np.testing.assert_allclose(y[d * lay.n_active : (d + 1) * lay.n_active], P @ sp.basis([u], d)[0] / lay.duration**d, atol=1e-12)
        assert y[-1] == pytest.approx(0.3)
    back = lay.unpack(x)
    np.testing.assert_array_equal(back["P"], P)


def test_solve_reaches_the_pair_condition():
    _, lay, nlp = _problem()
    x0 = lay.pack({"P": np.zeros((lay.n_active, lay.n_control)), "s": 0.1})
    r = nlp.solve(x0, np.array([1.0, 1.0]), "optimal")
    assert r["success"], r["status"]
    P = lay.unpack(r["x"])["P"]
    np.testing.assert_allclose(P[:, -1] - P[:, 0], 1.0, atol=1e-7)  # q(T) - q(0) = 1, clamped spline ends
    assert r["max_violation"] < 1e-7


@pytest.mark.skipif(__import__("shutil").which("tcc") is None, reason="tcc not on PATH (Debian package tcc)")
def test_compiled_node_functions_give_the_virtual_machines_numbers(monkeypatch):
    """With the node functions compiled by tcc (every one: thresholds lowered), f, g and
    the assembled derivatives equal those of CasADi's virtual machine."""
    from predyn.predict import assembled

    _, lay, vm = _problem()
    assert _problem(compiler="tcc")[2]._native.compiled == 0  # arm2's functions are below the size threshold
    monkeypatch.setattr(assembled.NativeFunctions, "MIN_INSTRUCTIONS", 0)
    monkeypatch.setattr(assembled.NativeFunctions, "MIN_NODES", 1)
    _, _, cc = _problem(compiler="tcc")
    assert cc._native.compiler == "tcc" and cc._native.compiled == 5  # the path's cost gradient, both groups' Jacobians and Hessians
    rng = np.random.default_rng(1)
    for _ in range(3):
        xv, pv = rng.uniform(-1, 1, lay.n_x), rng.uniform(0.5, 2.0, 2)
        lgv = rng.standard_normal(vm.n_constraints)
        for name in ("grad_f", "jac_g"):
            for a, b in zip(vm.derivatives[name](xv, pv), cc.derivatives[name](xv, pv)):
                np.testing.assert_allclose(np.asarray(ca.densify(b)), np.asarray(ca.densify(a)), rtol=1e-14, atol=1e-14)
        np.testing.assert_allclose(np.asarray(ca.densify(cc._hessian()(xv, pv, 0.7, lgv))),
                                   np.asarray(ca.densify(vm._hessian()(xv, pv, 0.7, lgv))), rtol=1e-14, atol=1e-14)


def test_compiler_option_is_checked(monkeypatch):
    from predyn.predict import assembled

    with pytest.raises(ValueError, match="compiler"):
        assembled.NativeFunctions("gcc")
    monkeypatch.setattr("shutil.which", lambda name: None)
    assert assembled.NativeFunctions("auto").compiler is None  # falls back to the virtual machine
    with pytest.raises(RuntimeError, match="tcc"):
        assembled.NativeFunctions("tcc")
