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

from conftest import MODELS, assert_nlp_derivatives


def _problem(T=0.8, compiler="none", split=False, hessian="split"):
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
    split_fns = {}
    if split:  # the same node through its inverse dynamics z = tau: path(y, p) = outer(y, inner(y, p), p)
        z = ca.SX.sym("z", n)
        split_fns = {"inner": ca.Function("tau", [y, p], [tau]),
                     "outer": ca.Function("path_outer", [y, z, p], [ca.vertcat(z / 10.0, ca.sin(q[0]) * q[1] * s), p[0] * ca.sumsqr(z) + p[1] * s**2])}
    groups = [
        NodeGroup("path", u, path, -np.ones(3), np.ones(3), np.ones(3), np.full(7, T / 7), **split_fns),
        NodeGroup("pair", np.array([[0.0, 1.0]]), pair, np.zeros(4), np.zeros(4), np.ones(4), np.zeros(1)),
    ]
    nlp = AssembledNLP(lay, groups, 2, -np.full(lay.n_x, 5.0), np.full(lay.n_x, 5.0), compiler=compiler, hessian=hessian)
    return m, lay, nlp


def test_assembled_derivatives_match_casadi_ad_and_finite_differences():
    _, lay, nlp = _problem()
    rng = np.random.default_rng(0)
    for _ in range(3):
        xv = rng.uniform(-1, 1, lay.n_x)
        pv = rng.uniform(0.5, 2.0, 2)
        assert_nlp_derivatives(nlp, xv, pv, 0.7, rng.standard_normal(nlp.n_constraints))


@pytest.mark.parametrize("compiler", ["none", pytest.param("tcc", marks=pytest.mark.skipif(__import__("shutil").which("tcc") is None, reason="no tcc"))])
def test_split_hessian_equals_ad_of_the_node(compiler, monkeypatch):
    """The Lagrangian Hessian by the chain rule through the inverse dynamics (NodeGroup
    outer/inner) equals AD of the whole node function (hessian='ad') and CasADi's AD of
    the NLP's f and g; the split's functions are derived once and shared."""
    from predyn.predict import assembled

    if compiler == "tcc":
        monkeypatch.setattr(assembled.NativeFunctions, "MIN_INSTRUCTIONS", 0)
    _, lay, split = _problem(split=True, compiler=compiler)
    _, _, ad = _problem(split=True, hessian="ad")
    x, p = ca.MX.sym("x", lay.n_x), ca.MX.sym("p", 2)
    lf, lg = ca.MX.sym("lf"), ca.MX.sym("lg", split.n_constraints)
    f, g = split.fg(x, p)
    oracle = ca.Function("h", [x, p, lf, lg], [ca.triu(ca.hessian(lf * f + ca.dot(lg, g), x)[0])])
    rng = np.random.default_rng(5)
    for _ in range(3):
        args = (rng.uniform(-1, 1, lay.n_x), rng.uniform(0.5, 2.0, 2), 0.7, rng.standard_normal(split.n_constraints))
        hs, ha, ho = (np.asarray(ca.densify(fn(*args))) for fn in (split._hessian(), ad._hessian(), oracle))
        scale = np.abs(ho).max()
        np.testing.assert_allclose(hs, ho, rtol=0, atol=1e-13 * scale)
        np.testing.assert_allclose(ha, ho, rtol=0, atol=1e-13 * scale)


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


@pytest.fixture(autouse=True)
def _private_node_cache(tmp_path, monkeypatch):
    """Compiled node functions go to a cache of the test's own, not the checkout's."""
    monkeypatch.setenv("PREDYN_CACHE_DIR", str(tmp_path / "cache"))


needs_tcc = pytest.mark.skipif(__import__("shutil").which("tcc") is None, reason="tcc not on PATH (Debian package tcc)")


@needs_tcc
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
        assembled.NativeFunctions("clang")
    monkeypatch.setattr("shutil.which", lambda name: None)
    assert assembled.NativeFunctions("auto").compiler is None  # falls back to the virtual machine
    assert assembled.NativeFunctions("gcc").compiler is None
    with pytest.raises(RuntimeError, match="tcc"):
        assembled.NativeFunctions("tcc")


@pytest.mark.skipif(__import__("shutil").which("gcc") is None, reason="gcc not on PATH")
def test_gcc_compiles_the_shared_inverse_dynamics_functions(monkeypatch, tmp_path):
    """compiler "gcc": the inverse dynamics' Jacobian and Hessian (shared by the split
    groups) are compiled with gcc -O1 into the persistent cache, the other functions with
    tcc where it is on PATH; f, g and the assembled derivatives are bit for bit those of
    the virtual machine; a second build loads every library; with the cache off the shared
    functions are not compiled."""
    import json
    import shutil

    from predyn.predict import assembled

    monkeypatch.setattr(assembled.NativeFunctions, "MIN_INSTRUCTIONS", 0)
    monkeypatch.setattr(assembled.NativeFunctions, "MIN_NODES", 1)
    has_tcc = shutil.which("tcc") is not None
    _, lay, vm = _problem(split=True)
    vm._hessian()
    _, _, cold = _problem(split=True, compiler="gcc")
    cold._hessian()
    assert cold._native.compiler == ("gcc+tcc" if has_tcc else "gcc") and cold._native.cache_hits == 0
    used = {p.name.rsplit("_", 1)[0]: json.loads(p.read_text())["compiler"] for p in (tmp_path / "cache" / "node_functions").glob("*.json")}
    assert {n: c for n, c in used.items() if c == "gcc"} == {"tau_raw_jac": "gcc", "tau_raw_hess": "gcc"}
    assert len(used) == cold._native.compiled == (2 + 5 if has_tcc else 2)  # tcc: the path's gradient, Jacobians and Hessians
    _, _, warm = _problem(split=True, compiler="gcc")
    warm._hessian()
    assert warm._native.cache_hits == cold._native.compiled
    if has_tcc:  # without tcc the functions gcc does not compile are derived again (AD, in derive_s)
        assert warm._native.derive_s == 0.0
    rng = np.random.default_rng(4)
    for _ in range(2):
        xv, pv = rng.uniform(-1, 1, lay.n_x), rng.uniform(0.5, 2.0, 2)
        lgv = rng.standard_normal(vm.n_constraints)
        for nlp in (cold, warm):
            for name in ("grad_f", "jac_g"):
                for a, b in zip(vm.derivatives[name](xv, pv), nlp.derivatives[name](xv, pv)):
                    np.testing.assert_array_equal(np.asarray(ca.densify(b)), np.asarray(ca.densify(a)))
            np.testing.assert_array_equal(np.asarray(ca.densify(nlp._hessian()(xv, pv, 0.7, lgv))),
                                          np.asarray(ca.densify(vm._hessian()(xv, pv, 0.7, lgv))))
    if has_tcc:  # shared functions above gcc's size limit go to tcc, and are found there again
        monkeypatch.setattr(assembled.NativeFunctions, "GCC_MAX_INSTRUCTIONS", 0)
        monkeypatch.setenv("PREDYN_CACHE_DIR", str(tmp_path / "big"))
        for k in range(2):
            _, _, big = _problem(split=True, compiler="gcc")
            big._hessian()
            assert big._native.cache_hits == (big._native.compiled if k else 0)
        used = {json.loads(p.read_text())["compiler"] for p in (tmp_path / "big" / "node_functions").glob("*.json")}
        assert used == {"tcc"} and big._native.derive_s == 0.0
        np.testing.assert_array_equal(np.asarray(ca.densify(big._hessian()(xv, pv, 0.7, lgv))),
                                      np.asarray(ca.densify(vm._hessian()(xv, pv, 0.7, lgv))))
    monkeypatch.setenv("PREDYN_CACHE_DIR", "off")
    _, _, off = _problem(split=True, compiler="gcc")
    off._hessian()
    if has_tcc:
        _, _, off_tcc = _problem(split=True, compiler="tcc")
        off_tcc._hessian()
        assert off._native.compiled == off_tcc._native.compiled - 2
    else:
        assert off._native.compiled == 0


@needs_tcc
@pytest.mark.parametrize("persistent", [True, False])
def test_node_cache_second_build_compiles_nothing(monkeypatch, tmp_path, persistent):
    """A second build of the same problem loads every compiled node function from the
    persistent cache without deriving or compiling it, with the same numbers; another
    problem (other node functions) gets entries of its own; with the cache off
    (PREDYN_CACHE_DIR=off) every build compiles into a private directory."""
    from predyn.predict import assembled

    monkeypatch.setattr(assembled.NativeFunctions, "MIN_INSTRUCTIONS", 0)
    monkeypatch.setattr(assembled.NativeFunctions, "MIN_NODES", 1)
    if not persistent:
        monkeypatch.setenv("PREDYN_CACHE_DIR", "off")
    _, lay, cold = _problem(compiler="tcc")
    cold._hessian()
    _, _, warm = _problem(compiler="tcc")
    warm._hessian()
    assert cold._native.compiled == warm._native.compiled == 5
    if persistent:
        assert cold._native.cache_hits == 0 and warm._native.cache_hits == 5
        assert warm._native.derive_s == 0.0 and warm._native.compile_s < cold._native.compile_s
        assert len(list((tmp_path / "cache" / "node_functions").glob("*.so"))) == 5
        _, _, other = _problem(T=0.9, compiler="tcc")  # T enters the node matrices only: same node functions
        assert other._native.cache_hits == 5
    else:
        assert warm._native.cache_hits == 0 and not (tmp_path / "cache").exists()
    rng = np.random.default_rng(3)
    xv, pv = rng.uniform(-1, 1, lay.n_x), rng.uniform(0.5, 2.0, 2)
    lgv = rng.standard_normal(cold.n_constraints)
    for name in ("grad_f", "jac_g"):
        for a, b in zip(cold.derivatives[name](xv, pv), warm.derivatives[name](xv, pv)):
            np.testing.assert_array_equal(np.asarray(ca.densify(b)), np.asarray(ca.densify(a)))
    np.testing.assert_array_equal(np.asarray(ca.densify(cold._hessian()(xv, pv, 0.7, lgv))),
                                  np.asarray(ca.densify(warm._hessian()(xv, pv, 0.7, lgv))))


@needs_tcc
def test_node_cache_key_follows_function_recipe_and_compiler():
    from predyn.predict.node_cache import derived_key

    y = ca.SX.sym("y", 2)
    f1 = ca.Function("f", [y], [ca.sin(y[0]) * y[1]])
    f2 = ca.Function("f", [y], [ca.cos(y[0]) * y[1]])
    k = derived_key(f1, "f_hess", "exact", "tcc")
    assert k == derived_key(ca.Function("f", [y], [ca.sin(y[0]) * y[1]]), "f_hess", "exact", "tcc")
    assert len({k, derived_key(f2, "f_hess", "exact", "tcc"), derived_key(f1, "f_hess", "gauss_newton", "tcc"),
                derived_key(f1, "f_jac", "exact", "tcc"), derived_key(f1, "f_hess", "exact", "tcc", ("-O1",))}) == 5


def test_node_cache_directory(monkeypatch, tmp_path):
    from predyn.predict.cache import nlp_cache
    from predyn.predict.node_cache import cache_root

    monkeypatch.setenv("PREDYN_CACHE_DIR", str(tmp_path))
    assert cache_root() == tmp_path / "node_functions"
    for off in ("", "off", "none", "0"):
        monkeypatch.setenv("PREDYN_CACHE_DIR", off)
        assert cache_root() is None
    monkeypatch.delenv("PREDYN_CACHE_DIR")
    with nlp_cache(tmp_path / "nlp"):
        assert cache_root() == tmp_path / "nlp" / "node_functions"
    root = cache_root()  # a source checkout: its git-ignored .cache/
    assert root.parts[-3:] == (".cache", "predyn", "node_functions")


@pytest.mark.slow
def test_walking_split_nodes_compose_and_match_ad():
    """Walking's dynamics nodes: outer(y, inner(y, p), p) = the node function, and the
    split Hessian of a group equals AD of its node function (a rear-foot quadrature group
    at a random point with random multipliers)."""
    from pathlib import Path

    from predyn.tasks.wholebody import build_wholebody_case, load_wholebody_task

    root = Path(__file__).resolve().parents[1]
    setup = build_wholebody_case(load_wholebody_task(root / "config" / "tasks" / "walking.yaml"), "step", root=root)
    nlp = setup.nlp
    split = [g for g in nlp.groups if g.outer is not None]
    assert any(g.name.startswith("dynamics_") for g in split)
    assert all(g.inner.size1_out(0) == setup.model.ndof * g.times.shape[1] for g in split)
    rng = np.random.default_rng(7)
    x = setup.layout.pack(setup.initial_guess()) + 0.01 * rng.standard_normal(setup.layout.n_x)
    p = setup.params.pack({"objective_weight": 1.0})
    for grp in split:
        A = nlp.A[nlp.groups.index(grp)]
        yv = np.asarray(A @ x)[: grp.function.size1_in(0)]
        ref = grp.function(yv, p)
        out = grp.outer(yv, grp.inner(yv, p), p)
        for a, b in zip(ref[:2], out[:2]):
            np.testing.assert_allclose(np.asarray(b), np.asarray(a), rtol=1e-12, atol=1e-12)
    # the closed-form Jacobian of the inverse dynamics against AD of it (random loads)
    pl = np.array(p, float)
    for name in setup.body.load_names:
        sl = setup.params.slice(f"load:{name}")
        pl[sl] = rng.standard_normal(pl[sl].size) * 100.0
    for grp in split[:3]:
        assert grp.inner_jac is not None
        n_y = grp.function.size1_in(0)
        ys, ps = ca.SX.sym("y", n_y), ca.SX.sym("p", nlp.n_p)
        ad = ca.Function("j", [ys, ps], [ca.jacobian(grp.inner(ys, ps), ys)])
        yv = np.asarray(nlp.A[nlp.groups.index(grp)] @ x)[:n_y]
        ref = np.asarray(ca.densify(ad(yv, pl)))
        np.testing.assert_allclose(np.asarray(ca.densify(grp.inner_jac()(yv, pl)[1])), ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    # and the NLP's constraint Jacobian through it against AD of each node function
    cf_nlp = AssembledNLP(setup.layout, nlp.groups, nlp.n_p, nlp.lbx, nlp.ubx, id_jacobian="closed_form",
                          options={"ipopt.hessian_approximation": "limited-memory"})
    ja, jc = (np.asarray(ca.densify(n.derivatives["jac_g"](x, pl)[1])) for n in (nlp, cf_nlp))
    np.testing.assert_allclose(jc, ja, rtol=0, atol=1e-12 * np.abs(ja).max())
    grp = next(g for g in split if g.name == "dynamics_rear_foot")
    n_y = grp.function.size1_in(0)
    y, ps, sig, lam = ca.SX.sym("y", n_y), ca.SX.sym("p", nlp.n_p), ca.SX.sym("s"), ca.SX.sym("l", grp.n_g)
    g1, c1 = grp.function(y, ps)[:2]
    ad = ca.Function("h", [y, ps, sig, lam], [ca.hessian(sig * c1 + ca.dot(lam, g1), y)[0]])
    Y = ca.MX.sym("Y", n_y, grp.n)
    P = ca.repmat(ca.MX(ca.DM(p)), 1, grp.n)
    S, L = ca.MX.sym("S", 1, grp.n), ca.MX.sym("L", grp.n_g, grp.n)
    fs = ca.Function("hs", [Y, S, L], [nlp._split_hessian(grp, Y, P, S, L)])
    Yv = np.asarray(nlp.A[nlp.groups.index(grp)] @ x).reshape(grp.n, n_y).T
    Sv, Lv = rng.uniform(0.5, 1.0, (1, grp.n)), rng.standard_normal((grp.n_g, grp.n))
    hs = np.asarray(ca.densify(fs(Yv, Sv, Lv)))
    for k in range(grp.n):
        blk = hs[k * n_y : (k + 1) * n_y, k * n_y : (k + 1) * n_y]
        ref = np.asarray(ca.densify(ad(Yv[:, k], p, Sv[0, k], Lv[:, k])))
        np.testing.assert_allclose(blk, ref, rtol=0, atol=1e-11 * np.abs(ref).max())


def test_node_cache_prunes_least_recently_used(tmp_path):
    import os

    from predyn.predict.node_cache import prune

    for k in range(5):
        lib = tmp_path / f"f{k}_key.so"
        lib.write_bytes(b"x" * 300_000)
        lib.with_suffix(".json").write_text("{}")
        os.utime(lib, (1000.0 + k, 1000.0 + k))
    assert prune(tmp_path, max_mb=2.0) == 0  # 1.5 MB: under the limit
    assert prune(tmp_path, max_mb=1.25) == 2  # to at most 1 MB: the two oldest go
    assert sorted(p.name for p in tmp_path.glob("*.so")) == ["f2_key.so", "f3_key.so", "f4_key.so"]
    assert not (tmp_path / "f0_key.json").exists()


def test_serialized_function_cache(monkeypatch, tmp_path):
    """cached_function: the first call builds and keeps the function, the second loads it
    (build not called) and evaluates to the same numbers; another source function is
    another entry; a damaged entry is rebuilt; with the cache off nothing is written."""
    from predyn.predict.node_cache import cached_function

    x = ca.SX.sym("x", 3)
    src = ca.Function("src", [x], [ca.sin(x) * x[0]])
    calls = []

    def build(f=src):
        calls.append(1)
        return ca.Function("der", [x], [ca.jacobian(f(x), x)])

    d1 = cached_function("der", src, build, deriver=__file__)
    entries = list((tmp_path / "cache" / "node_functions").glob("der_*.casadi"))
    assert len(calls) == 1 and len(entries) == 1
    d2 = cached_function("der", src, build, deriver=__file__)
    assert len(calls) == 1  # loaded, not built
    v = np.array([0.3, -1.2, 2.0])
    np.testing.assert_array_equal(np.asarray(d1(v)), np.asarray(d2(v)))
    jac = np.diag(np.cos(v) * v[0]) + np.outer(np.sin(v), [1.0, 0.0, 0.0])  # d/dx of sin(x) x0, closed form
    np.testing.assert_allclose(np.asarray(d2(v)), jac, rtol=0, atol=1e-14)
    other = ca.Function("src", [x], [ca.cos(x) * x[1]])
    cached_function("der", other, lambda: build(other), deriver=__file__)
    assert len(calls) == 2 and len(list(entries[0].parent.glob("der_*.casadi"))) == 2
    entries[0].write_bytes(b"damaged")
    d3 = cached_function("der", src, build, deriver=__file__)
    assert len(calls) == 3
    np.testing.assert_array_equal(np.asarray(d3(v)), np.asarray(d1(v)))
    monkeypatch.setenv("PREDYN_CACHE_DIR", "off")
    cached_function("der", src, build, deriver=__file__)
    assert len(calls) == 4


def test_closed_form_availability_does_not_build_it():
    """Asking whether the closed-form ID derivatives exist must not build them (1.7-2.5 s
    of SX for the 55-DOF model, for nothing when the engine uses AD); the cached getter
    gives the same function as the property."""
    from types import SimpleNamespace

    from predyn.dynamics.spatial import SpatialDynamics
    from predyn.predict.dynamics_split import closed_form_available, id_derivatives

    dyn = SpatialDynamics(load_model(MODELS / "arm2.yaml"))
    body = SimpleNamespace(dyn=dyn, load_models={})
    assert closed_form_available(body)
    assert getattr(dyn, "_id_derivatives", None) is None
    assert not closed_form_available(SimpleNamespace(dyn=Dynamics(load_model(MODELS / "arm2.yaml")), load_models={}))
    f = id_derivatives(dyn)
    q = [np.array([0.4, -0.7]), np.array([1.1, 0.3]), np.array([-0.5, 2.0])]
    for a, b in zip(f(*q), dyn.id_derivatives(*q)):
        np.testing.assert_allclose(np.asarray(a), np.asarray(b), rtol=0, atol=1e-12)
    assert id_derivatives(dyn) is f
