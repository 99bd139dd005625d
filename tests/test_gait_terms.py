"""The realism terms (predyn.predict.gait_terms) against closed forms on hand-built nodes,
and their catalogue entries (schema, errors)."""

from __future__ import annotations

from types import SimpleNamespace

import casadi as ca
import numpy as np
import pytest

from predyn.errors import InputError
from predyn.model import load_model
from predyn.predict.gait_terms import FreeMoment, PointDistance
from predyn.predict.catalogue import TERMS, term_from_spec, term_schema
from predyn.predict.term_base import TermContext

from conftest import REPO


def _node(grf, supports=("l",), positions=None):
    phase = SimpleNamespace(supports=tuple(SimpleNamespace(side=s) for s in supports))
    body = SimpleNamespace(mass=70.0, gravity=9.81)
    return SimpleNamespace(phase=phase, grf=grf, body=body, position=lambda n: ca.DM(positions[n]))


def test_free_moment_rows_are_the_torsional_friction_cone():
    c = 0.01
    term = FreeMoment(mode="path", ratio=c)
    fy = 650.0
    for my, inside in ((0.0, True), (0.5 * c * fy, True), (-0.99 * c * fy, True), (1.2 * c * fy, False), (-1.5 * c * fy, False)):
        node = _node({"l": (np.array([10.0, fy, -5.0]), (0.1, 0.0), my)})
        v, lo, hi, sc = (np.asarray(a, float).ravel() for a in term.rows([node]))
        np.testing.assert_allclose(v * sc, [c * fy - my, c * fy + my], rtol=1e-12)
        assert bool(np.all(v >= lo)) is inside
        np.testing.assert_allclose(sc, 70.0 * 9.81)


def test_free_moment_has_two_rows_per_supporting_foot():
    node = _node({"l": (np.array([0, 300.0, 0]), (0, 0), 1.0), "r": (np.array([0, 350.0, 0]), (0, 0), -2.0)}, ("l", "r"))
    v = np.asarray(ca.DM(FreeMoment(ratio=0.005).value([node]))).ravel()
    np.testing.assert_allclose(v, [1.5 - 1.0, 1.5 + 1.0, 1.75 + 2.0, 1.75 - 2.0])


def test_point_distance_in_the_ground_plane():
    pos = {"heel_r": [0.10, 0.02, 0.05], "heel_l": [0.13, 0.30, -0.02], "toe_r": [0.3, 0.0, 0.06], "toe_l": [0.3, 0.0, -0.06]}
    term = PointDistance(pairs=(("heel_r", "heel_l", 0.09), ("toe_r", "toe_l", 0.10)), axes=(0, 2))
    v = np.asarray(ca.DM(term.value([_node({}, positions=pos)]))).ravel()
    # the vertical offset (y) does not count: a swing heel above the stance heel is not apart
    expect = [np.hypot(0.03, 0.07) - 0.09, 0.12 - 0.10]
    np.testing.assert_allclose(v, expect, atol=1e-5)


def test_catalogue_entries_and_a_point_not_on_the_model():
    assert TERMS["free_moment"] is FreeMoment and TERMS["point_distance"] is PointDistance
    import jsonschema

    schema = term_schema()
    jsonschema.validate({"type": "free_moment", "mode": "path", "max_ratio_m": 0.01}, schema)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"type": "free_moment", "mode": "path", "max_ratio_m": -1}, schema)
    model = load_model(REPO / "config" / "models" / "wholebody.yaml")
    ctx = TermContext(model=model, body=None, params=None, task={}, path="walking.yaml", actuated_names=[])
    with pytest.raises(InputError, match=r"walking\.yaml.*pairs\.0\.b.*heal_l"):
        PointDistance.from_spec({"type": "point_distance", "pairs": [{"a": "heel_r", "b": "heal_l", "min_m": 0.09}]}, ctx)


def _rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def _rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def test_joint_moments_recover_the_moment_vector_whatever_the_gimbal():
    """A joint of three Euler DOFs (z, then x, then y axes) carrying a known moment M: its
    generalized torques tau = A^T M depend on the posture, the term's rows must not (they
    are M on the neutral axes), and sum(tau^2) != |M|^2 once the gimbal is skewed."""
    from predyn.predict.gait_terms import JointMoments

    M = np.array([10.0, -20.0, 5.0])
    term = JointMoments(groups=(((0, 1, 2), -1, np.eye(3)[:, [2, 0, 1]]),))
    for q1, q2 in ((0.0, 0.0), (0.4, 0.6), (-0.8, -0.5)):
        A = np.column_stack([[0, 0, 1.0], _rz(q1) @ [1.0, 0, 0], _rz(q1) @ _rx(q2) @ [0, 1.0, 0]])
        tau = A.T @ M
        node = SimpleNamespace(tau_active=ca.DM(tau), axes=(ca.DM(A), None), rotation=lambda f: ca.DM.eye(3),
                               body=SimpleNamespace(actuated=[0, 1, 2]))
        rows = np.asarray(ca.DM(term.value([node]))).ravel()
        np.testing.assert_allclose(rows, M[[2, 0, 1]], rtol=1e-10, atol=1e-10)
        if q2 != 0.0:
            assert abs(np.sum(tau**2) - M @ M) > 0.02 * (M @ M)


def test_ball_joint_groups_of_the_whole_body_model():
    from predyn.dynamics import make_dynamics
    from predyn.predict.gait_terms import ball_joint_groups

    model = load_model(REPO / "config" / "models" / "wholebody.yaml")
    groups = {tuple(model.dof_names[i] for i in g): model.dof_names[p] for g, p, _ in
              ball_joint_groups(model, make_dynamics(model, []), list(range(6, model.ndof)))}
    assert groups[("hip_flexion_r", "hip_adduction_r", "hip_rotation_r")] == "pelvis_rotation"
    assert groups[("ankle_dorsiflexion_l", "ankle_inversion_l")] == "knee_flexion_l"
    assert ("knee_flexion_r",) not in groups and not any("knee_flexion_r" in g for g in groups)


def test_segment_inclination_rows_against_the_angle():
    from predyn.predict.gait_terms import SegmentInclination

    term = SegmentInclination(segments=(("a", "b"),), max_deg=10.0)
    for angle, inside in ((0.0, True), (9.0, True), (-9.5, True), (11.0, False), (170.0, True), (60.0, False)):
        r = np.deg2rad(angle)
        pos = {"a": [0.1, 0.2, 0.0], "b": [0.1 + 0.5 * np.sin(r), 0.2 + 0.5 * np.cos(r), 0.0]}
        v = float(np.asarray(ca.DM(term.value([_node({}, positions=pos)]))).ravel()[0])
        assert v == pytest.approx(np.cos(r) ** 2 - np.cos(np.deg2rad(10.0)) ** 2, abs=1e-12)
        assert (v >= 0) is inside


def test_cubic_effort_squares_to_the_cube_of_the_normalised_torque():
    """joint_torques with exponent 3: the cost's (value / normaliser)^2 is |tau / limit|^3
    (Ackermann & van den Bogert 2010), for either sign of tau."""
    from predyn.predict.terms import JointTorques

    lim = np.array([100.0, 50.0, 30.0])
    tau = np.array([-40.0, 25.0, 0.0])
    term = JointTorques(mode="cost", normalise=True, limits=lim, exponent=3.0)
    node = SimpleNamespace(tau_active=ca.DM(tau), body=SimpleNamespace(actuated=[0, 1, 2]), param=lambda n: ca.DM(lim))
    v = np.asarray(ca.DM(term.value([node]))).ravel()
    np.testing.assert_allclose((v / lim) ** 2, np.abs(tau / lim) ** 3, atol=1e-9)
    # exponent 2 (the book's) leaves the torques as they are
    np.testing.assert_allclose(np.asarray(ca.DM(JointTorques(mode="cost", normalise=True, limits=lim).value([node]))).ravel(), tau)


def test_carried_box_with_handles_above_its_centre():
    """Handles h above the centre: the centre lies h below the hands' midpoint along the
    box's y axis, the grip targets h above a placement's centre, and the force at the
    centre has the moment (c - mid) x F about the midpoint (a box accelerating forward
    under a grip above it pitches unless the hands hold it: M_z = h F_x)."""
    from predyn.predict.carried import CarriedBox

    h, m = 0.14, 15.0
    box = CarriedBox(m, (0.25, 0.35, 0.30), "hand_r", "hand_l", 0, 0, {}, (0.0, -9.81, 0.0), handle_height=h)
    pos = {"hand_r": np.array([0.3, 0.8, 0.15]), "hand_l": np.array([0.3, 0.8, -0.15])}
    acc = {"hand_r": np.array([2.0, 0.5, 0.0]), "hand_l": np.array([2.0, 0.5, 0.0])}
    memo = {}
    node = SimpleNamespace(position=lambda n: ca.DM(pos[n]), acceleration=lambda n: ca.DM(acc[n]),
                           memo=lambda k, f: memo.setdefault(k, f()))
    centre, rot = box.pose(node)
    np.testing.assert_allclose(np.asarray(centre).ravel(), [0.3, 0.8 - h, 0.0], atol=1e-12)
    F, M = box.wrench(node)
    F, M = np.asarray(ca.DM(F)).ravel(), np.asarray(ca.DM(M)).ravel()
    np.testing.assert_allclose(F, m * np.array([2.0, 0.5 + 9.81, 0.0]))
    np.testing.assert_allclose(M, np.cross([0.0, -h, 0.0], F), atol=1e-12)
    t = box.handle_targets([0.3, 0.66, 0.0])
    np.testing.assert_allclose(t["r"], [0.3, 0.66 + h, 0.15])
    np.testing.assert_allclose(t["l"], [0.3, 0.66 + h, -0.15])


def test_effort_of_a_joint_group():
    """joint_torques cost with `dofs`: only those DOFs' torques, normalised by their own
    limits (an effort per joint group, each with its weight)."""
    from predyn.predict.terms import JointTorques

    model = load_model(REPO / "config" / "models" / "wholebody.yaml")
    names = model.dof_names[6:]
    lim = np.linspace(20.0, 200.0, len(names))
    ctx = TermContext(model=model, body=None, params=SimpleNamespace(add=lambda *a, **k: None), task={}, path="w.yaml",
                      actuated_names=names, torque_limits=lim)
    term = JointTorques.from_spec({"type": "joint_torques", "mode": "cost", "normalise": True, "exponent": 3,
                                   "dofs": ["hip_adduction_*", "hip_rotation_r"]}, ctx)
    sel = [names.index(n) for n in ("hip_adduction_r", "hip_rotation_r", "hip_adduction_l")]
    assert list(term.select) == sorted(sel) and term.labels(3) == [names[k] for k in sorted(sel)]
    tau = np.arange(1.0, len(names) + 1.0) * 3.0
    node = SimpleNamespace(tau_active=ca.DM(tau), body=SimpleNamespace(actuated=list(range(len(names)))), param=lambda n: ca.DM(lim))
    v = np.asarray(ca.DM(term.value([node]))).ravel()
    norm = np.asarray(term.normaliser()).ravel()
    k = sorted(sel)
    np.testing.assert_allclose(norm, lim[k])
    np.testing.assert_allclose((v / norm) ** 2, np.abs(tau[k] / lim[k]) ** 3, rtol=1e-9)
    with pytest.raises(ValueError, match="hip_abduction"):
        JointTorques.from_spec({"type": "joint_torques", "mode": "cost", "normalise": True, "dofs": ["hip_abduction_*"]}, ctx)


def test_torque_limits_of_a_joint_group_and_of_the_rest():
    """joint_torques path rows with `dofs` / `exclude_dofs`: the two terms' rows are the
    full term's rows of their DOFs (tau / limit with bounds +-1, scaled by the limits),
    together each DOF once; a pattern matching nothing, or nothing left, is an error."""
    from predyn.predict.terms import JointTorques

    model = load_model(REPO / "config" / "models" / "wholebody.yaml")
    names = model.dof_names[6:]
    lim = np.linspace(20.0, 200.0, len(names))
    ctx = TermContext(model=model, body=None, params=SimpleNamespace(add=lambda *a, **k: None), task={}, path="w.yaml",
                      actuated_names=names, torque_limits=lim)
    legs = ["hip_*", "knee_*", "ankle_*"]
    spec = {"type": "joint_torques", "mode": "path"}
    full, part, rest = (JointTorques.from_spec(dict(spec, **extra), ctx)
                        for extra in ({}, {"dofs": legs}, {"grid": "knots", "exclude_dofs": legs}))
    tau = np.sin(np.arange(len(names))) * 150.0
    node = SimpleNamespace(tau_active=ca.DM(tau), body=SimpleNamespace(actuated=list(range(len(names)))), param=lambda n: ca.DM(lim))
    g_full, lb, ub, sc = full.rows([node])
    np.testing.assert_allclose(np.asarray(ca.DM(g_full)).ravel(), tau / lim, rtol=1e-12)
    assert rest.grid == "knots" and sorted(part.select + rest.select) == list(range(len(names)))
    assert [names[k] for k in part.select] == [n for n in names if n.split("_")[0] in ("hip", "knee", "ankle")]
    for term in (part, rest):
        g, lb, ub, sc = term.rows([node])
        k = list(term.select)
        np.testing.assert_allclose(np.asarray(ca.DM(g)).ravel(), tau[k] / lim[k], rtol=1e-12)
        np.testing.assert_allclose(sc, lim[k])
        assert (lb == -1).all() and (ub == 1).all() and len(lb) == len(k)
    with pytest.raises(ValueError, match="exclude_dofs pattern 'hips_\\*'"):
        JointTorques.from_spec(dict(spec, exclude_dofs=["hips_*"]), ctx)
    with pytest.raises(ValueError, match="leave no actuated DOF"):
        JointTorques.from_spec(dict(spec, dofs=["knee_*"], exclude_dofs=["knee_flexion_*"]), ctx)


def test_task_data_is_typed_and_names_what_a_term_lacks():
    """Terms read the task's data as TaskData fields: a dict of them is converted, an
    unknown field is an error, and a term that needs data its task kind does not give
    (a carried box in a walking task) is a ValueError naming the term and the field (the
    builders turn it into an InputError naming the file and the term's entry)."""
    from predyn.predict.term_base import TaskData

    model = load_model(REPO / "config" / "models" / "wholebody.yaml")
    ctx = TermContext(model=model, body=None, params=None, task={"speed_m_s": 1.2}, path="walking.yaml", actuated_names=[])
    assert isinstance(ctx.task, TaskData) and ctx.task.speed_m_s == 1.2 and ctx.task.box is None and ctx.task.rise == 0.0
    with pytest.raises(TypeError):
        TaskData(boxes=1)
    with pytest.raises(ValueError, match="hand_distance needs the task's box"):
        term_from_spec({"type": "hand_distance", "mode": "path"}, ctx)
