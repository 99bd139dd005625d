"""Whole-body angular momentum about the COM (predyn.dynamics.momentum) against
Pinocchio's centroidal momentum (independent library), a closed form for one spinning
body, and its time derivative against the ground-free moment balance of the RNEA."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import MODELS, PinocchioTwin, humanoid_tree_dict, random_state, random_tree_dict

from predyn.dynamics import make_dynamics
from predyn.dynamics.momentum import angular_momentum_function
from predyn.model.skeleton import load_model, model_from_dict

pin = pytest.importorskip("pinocchio")


def _pin_h(model, q, qd):
    twin = PinocchioTwin(model)
    hg = pin.computeCentroidalMomentum(twin.model, twin.data, twin.to_pin(q), twin.to_pin(qd))
    pin.centerOfMass(twin.model, twin.data, twin.to_pin(q))
    return np.asarray(hg.angular).copy(), np.asarray(twin.data.com[0]).copy()


@pytest.mark.parametrize("formulation", ["spatial", "lagrangian"])
@pytest.mark.parametrize("seed,n", [(61, 6), (62, 15), (63, "humanoid")])
def test_matches_pinocchio_centroidal(seed, n, formulation):
    rng = np.random.default_rng(seed)
    data = humanoid_tree_dict(rng) if n == "humanoid" else random_tree_dict(rng, n, floating=True, n_points=1)
    model = model_from_dict(data)
    f = angular_momentum_function(make_dynamics(model, formulation=formulation))
    for _ in range(3):
        q, qd, _ = random_state(rng, model.ndof)
        H, G = (np.asarray(x).ravel() for x in f(q, qd))
        H_ref, G_ref = _pin_h(model, q, qd)
        np.testing.assert_allclose(G, G_ref, atol=1e-12)
        np.testing.assert_allclose(H, H_ref, rtol=1e-9, atol=1e-9 * max(1.0, np.abs(H_ref).max()))


def test_wholebody_model():
    model = load_model(MODELS / "wholebody.yaml")
    rng = np.random.default_rng(64)
    f = angular_momentum_function(make_dynamics(model))
    q = model.neutral + rng.uniform(-0.4, 0.4, model.ndof)
    qd = rng.uniform(-2, 2, model.ndof)
    H, _ = (np.asarray(x).ravel() for x in f(q, qd))
    H_ref, _ = _pin_h(model, q, qd)
    np.testing.assert_allclose(H, H_ref, rtol=1e-9, atol=1e-9 * np.abs(H_ref).max())
    # standing still: no momentum; a pure translation of the whole body: none either
    zero = np.zeros(model.ndof)
    assert np.abs(np.asarray(f(q, zero)[0])).max() < 1e-12
    trans = np.zeros(model.ndof)
    trans[[model.dof_names.index(n) for n in ("pelvis_tx", "pelvis_ty", "pelvis_tz")]] = [1.2, -0.3, 0.4]
    assert np.abs(np.asarray(f(q, trans)[0])).max() < 1e-10


def test_rate_equals_external_moment_about_com():
    """dH/dt (finite difference along a motion) = the moment about the COM of the forces
    the virtual branch needs (no ground: the resultant wrench that the RNEA's root carries,
    gravity gives none about the COM), here from Pinocchio's centroidal momentum rate."""
    rng = np.random.default_rng(65)
    model = model_from_dict(humanoid_tree_dict(rng))
    f = angular_momentum_function(make_dynamics(model))
    twin = PinocchioTwin(model)
    q0, qd0, qdd0 = random_state(rng, model.ndof)
    h = 1e-5
    Hp = np.asarray(f(q0 + h * qd0 + 0.5 * h * h * qdd0, qd0 + h * qdd0)[0]).ravel()
    Hm = np.asarray(f(q0 - h * qd0 + 0.5 * h * h * qdd0, qd0 - h * qdd0)[0]).ravel()
    dH = (Hp - Hm) / (2 * h)
    ref = pin.computeCentroidalMomentumTimeVariation(twin.model, twin.data, twin.to_pin(q0), twin.to_pin(qd0), twin.to_pin(qdd0))
    np.testing.assert_allclose(dH, np.asarray(ref.angular), rtol=1e-5, atol=1e-5 * np.abs(ref.angular).max())


def test_single_spinning_body_closed_form():
    """One free body (6-DOF virtual branch then one link) spun about the last axis: H =
    I_zz(world) * omega about its COM, whatever the COM offset."""
    rng = np.random.default_rng(66)
    data = random_tree_dict(rng, 1, floating=True, n_points=0)
    model = model_from_dict(data)
    f = angular_momentum_function(make_dynamics(model))
    q = rng.uniform(-1, 1, model.ndof)
    qd = np.zeros(model.ndof)
    k = model.ndof - 1
    qd[k] = 2.5
    dyn = make_dynamics(model)
    origins, rots = (np.asarray(x) for x in dyn.frames(q))
    axes = np.asarray(dyn.joint_axes(q)[0])
    heavy = [j for j in model.joints if j.link.mass > 0]
    if len(heavy) != 1 or heavy[0].index != k:
        pytest.skip("random tree has more than one massive link")
    R = rots[:, k].reshape(3, 3, order="F")
    I_world = R @ np.asarray(heavy[0].link.inertia_com) @ R.T
    H = np.asarray(f(q, qd)[0]).ravel()
    np.testing.assert_allclose(H, I_world @ (axes[:, k] * 2.5), rtol=1e-10, atol=1e-12)


def test_term_rows_and_normaliser_on_the_wholebody_model():
    """The catalogue's angular_momentum term: value = H on its axes at a node (numeric
    state through NodeData), normaliser M V H with the standing COM height, path bounds
    +-max x MVH; a task without a speed is refused naming the field."""
    import casadi as ca

    from predyn.errors import InputError
    from predyn.predict.catalogue import term_from_spec
    from predyn.predict.evaluation import Body, NodeData, Parameters
    from predyn.predict.momentum_terms import standing_com_height
    from predyn.predict.term_base import TermContext

    model = load_model(MODELS / "wholebody.yaml")
    dyn = make_dynamics(model)
    n = model.ndof
    body = Body(model, dyn, list(range(n)), model.neutral, Parameters())
    ctx = TermContext(model, body, body.params, {"speed_m_s": 1.2}, "walking.yaml", [])
    term = term_from_spec({"type": "angular_momentum", "mode": "path", "axes": ["z", "y"], "max_normalised": 0.05}, ctx)
    h = standing_com_height(model, dyn)
    pos = np.asarray(dyn.points(model.neutral, np.zeros(n), np.zeros(n))[0])
    assert 0.8 < h < 1.2 and abs(h - (np.asarray(dyn.com(model.neutral, np.zeros(n), np.zeros(n))[0]).ravel()[1] - pos[1].min())) < 1e-12
    mvh = body.mass * 1.2 * h
    assert term.normaliser() == pytest.approx(mvh)
    lo, hi, sc = term.bounds(None)
    assert (lo, hi, sc) == (pytest.approx(-0.05 * mvh), pytest.approx(0.05 * mvh), pytest.approx(mvh))
    rng = np.random.default_rng(67)
    q = model.neutral + rng.uniform(-0.3, 0.3, n)
    qd = rng.uniform(-1.5, 1.5, n)
    y = ca.DM(np.concatenate([q, qd, np.zeros(n)]))
    v = np.asarray(ca.evalf(term.value([NodeData(body, y, ca.DM.zeros(0))]))).ravel()
    H_ref, _ = _pin_h(model, q, qd)
    np.testing.assert_allclose(v, H_ref[[2, 1]], rtol=1e-9, atol=1e-9 * np.abs(H_ref).max())
    with pytest.raises(InputError, match="speed_m_s"):
        term_from_spec({"type": "angular_momentum", "mode": "cost"}, TermContext(model, body, body.params, {}, "lift.yaml", []))
    with pytest.raises(InputError, match="max_normalised"):
        term_from_spec({"type": "angular_momentum", "mode": "path"}, ctx)


def test_point_acceleration_term_against_finite_differences():
    """point_acceleration's value = the second time derivative of the points' positions
    along q(t) = q0 + qd0 t + qdd0 t^2 / 2 (central difference), normaliser g; an unknown
    point is refused naming its entry."""
    import casadi as ca

    from predyn.errors import InputError
    from predyn.predict.catalogue import term_from_spec
    from predyn.predict.evaluation import Body, NodeData, Parameters
    from predyn.predict.term_base import TermContext

    model = load_model(MODELS / "wholebody.yaml")
    dyn = make_dynamics(model)
    n = model.ndof
    body = Body(model, dyn, list(range(n)), model.neutral, Parameters())
    ctx = TermContext(model, body, body.params, {}, "walking.yaml", [])
    pts = ["head_front_r", "head_back_l", "eye"]
    term = term_from_spec({"type": "point_acceleration", "mode": "cost", "points": pts}, ctx)
    assert term.normaliser() == pytest.approx(model.gravity_magnitude)
    rng = np.random.default_rng(68)
    q0 = model.neutral + rng.uniform(-0.3, 0.3, n)
    qd0, qdd0 = rng.uniform(-1, 1, n), rng.uniform(-3, 3, n)
    y = ca.DM(np.concatenate([q0, qd0, qdd0]))
    v = np.asarray(ca.evalf(term.value([NodeData(body, y, ca.DM.zeros(0))]))).ravel()
    names = [p.name for p in model.points]
    cols = [names.index(p) for p in pts]
    pos = lambda t: np.asarray(dyn.points(q0 + qd0 * t + 0.5 * qdd0 * t * t, np.zeros(n), np.zeros(n))[0])[:, cols]  # noqa: E731
    h = 1e-4
    fd = ((pos(h) - 2 * pos(0.0) + pos(-h)) / (h * h)).T.ravel()
    np.testing.assert_allclose(v, fd, rtol=1e-5, atol=1e-4)
    with pytest.raises(InputError, match="points.1"):
        term_from_spec({"type": "point_acceleration", "mode": "cost", "points": ["eye", "no_such_point"]}, ctx)
