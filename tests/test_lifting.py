"""Box lifting (book ch. 8, FORMULATION sec. 10): the carried box's load model against
finite differences of its own pose, static equilibrium with the box, the lifting terms
against independent numpy evaluations, the foot placement and the task file's errors."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from predyn.errors import InputError
from predyn.predict.carried import box_inertia
from predyn.predict.evaluation import NodeData
from predyn.tasks.lifting import build_lifting_case, foot_targets, load_lifting_task, static_posture
from predyn.tasks.lifting_outputs import box_distance

ROOT = Path(__file__).resolve().parents[1]
TASK = ROOT / "config" / "tasks" / "lifting.yaml"
G = 9.8062


@pytest.fixture(scope="module")
def setup():
    return build_lifting_case(load_lifting_task(TASK), "box_9kg", root=ROOT)


def _node_functions(setup):
    """Functions of the node state y = [q_a, qd_a, qdd_a]: box pose, the box wrench, the
    virtual wrench (the ground's) and the point positions."""
    body = setup.body
    na = len(body.active)
    y = ca.SX.sym("y", 3 * na)
    p = ca.SX.sym("p", setup.params.size)
    d = NodeData(body, y, p, setup.phases[0])
    c, r = setup.box.pose(d)
    F, M = dataclasses.replace(setup.box, rotational=True).wrench(d)
    Fg, _ = d.wrench
    return ca.Function("f", [y, p], [c, ca.vec(r), F, M, Fg, d.tau[body.virtual]])


def _trajectory(setup, seed=1):
    """A smooth motion (control points: the neutral posture plus 0.2 rad / 5 cm noise)."""
    rng = np.random.default_rng(seed)
    lay = setup.layout
    names = lay.dof_names
    model = setup.model
    P = np.array([model.joints[model.joint_index(n)].neutral for n in names])[:, None] + 0.2 * rng.standard_normal((lay.n_active, lay.n_control))
    for k, n in enumerate(names):
        if not model.joints[model.joint_index(n)].revolute:
            P[k] = model.joints[model.joint_index(n)].neutral + 0.05 * rng.standard_normal(lay.n_control)
    return lay.pack({"P": P})


def test_box_inertia_closed_form_against_point_masses():
    """The solid box's inertia against a fine grid of point masses (midpoint rule)."""
    size = (0.37, 0.365, 0.525)
    n = 40
    axes = [(np.arange(n) + 0.5) / n * s - s / 2 for s in size]
    X, Y, Z = np.meshgrid(*axes, indexing="ij")
    pts = np.stack([X.ravel(), Y.ravel(), Z.ravel()])
    m = 9.0 / pts.shape[1]
    num = m * (np.sum(pts * pts) * np.eye(3) - pts @ pts.T)
    np.testing.assert_allclose(box_inertia(9.0, size), num, rtol=2e-3, atol=1e-6)


@pytest.mark.slow
def test_box_wrench_against_finite_differences_of_its_pose(setup):
    """F = m (a_c - g) and M = I_w alpha + omega x I_w omega, with a_c, omega, alpha from
    central differences of the numeric box pose along a spline motion."""
    fun = _node_functions(setup)
    x = _trajectory(setup)
    p = setup.params.pack()
    lay = setup.layout
    T = lay.duration
    h = 1e-4 * T

    def pose(t):
        out = fun(lay.node_matrix([t / T]) @ x, p)
        return np.asarray(out[0]).ravel(), np.asarray(out[1]).reshape(3, 3, order="F")

    def omega(t):
        (_, ra), (_, rb), (_, r0) = pose(t - h), pose(t + h), pose(t)
        w = (rb - ra) / (2 * h) @ r0.T
        return np.array([w[2, 1], w[0, 2], w[1, 0]])

    box = setup.box
    for u in (0.3, 0.55):
        t = u * T
        out = fun(lay.node_matrix([u]) @ x, p)
        F, M = np.asarray(out[2]).ravel(), np.asarray(out[3]).ravel()
        (ca_, _), (c0, r0), (cb, _) = pose(t - h), pose(t), pose(t + h)
        a_c = (cb - 2 * c0 + ca_) / h**2
        np.testing.assert_allclose(F, box.mass * (a_c - np.array([0.0, -G, 0.0])), rtol=1e-4, atol=1e-3)
        w0 = omega(t)
        alpha = (omega(t + h) - omega(t - h)) / (2 * h)
        i_w = r0 @ box.inertia @ r0.T
        expected = i_w @ alpha + np.cross(w0, i_w @ w0)
        assert np.linalg.norm(expected) > 1e-3  # the motion does turn the box
        np.testing.assert_allclose(M, expected, rtol=1e-3, atol=1e-4 * np.abs(expected).max())


@pytest.mark.slow
def test_static_posture_holds_the_box_and_the_ground_carries_body_and_box(setup):
    """At rest in the start posture: hands on the handles (numpy positions), palms along
    the box's width, the ground reaction = (body + box) weight, and with the GRF applied
    the six virtual generalized forces vanish."""
    lay = setup.layout
    lb = setup.nlp.lbx[: lay.n_active]
    ub = setup.nlp.ubx[: lay.n_active]
    guess = setup.initial_guess()["P"][:, 0]
    qa = static_posture(setup, 0.0, guess, lb, ub)
    fun = _node_functions(setup)
    y = np.concatenate([qa, np.zeros(2 * lay.n_active)])
    out = fun(y, setup.params.pack())
    Fg = np.asarray(out[4]).ravel()
    weight = (setup.body.mass + setup.box.mass) * G
    np.testing.assert_allclose(Fg, [0.0, weight, 0.0], atol=1e-9 * weight)
    assert np.max(np.abs(np.asarray(out[5]))) < 1e-8 * weight
    q = setup.body.frozen_values.copy()
    q[setup.body.active] = qa
    dyn, model = setup.body.dyn, setup.model
    n = model.ndof
    pos = np.asarray(dyn.points(q, np.zeros(n), np.zeros(n))[0])
    rots = np.asarray(dyn.frames(q)[1])
    names = [pt.name for pt in model.points]
    c = setup.box_positions["start"]
    for side, sign in (("r", 1.0), ("l", -1.0)):
        point = f"hand_{side}"
        np.testing.assert_allclose(pos[:, names.index(point)], c + sign * np.array([0.0, 0.0, setup.box.width / 2]), atol=1e-6)
        frame = model.point(point).frame
        normal = rots[:, frame].reshape(3, 3, order="F") @ np.asarray(setup.box.axes_local[side][0])
        np.testing.assert_allclose(normal, [0.0, 0.0, -sign], atol=1e-6)


@pytest.mark.slow
def test_hand_axes_at_neutral_are_medial_palms_and_downward_fingers(setup):
    model, dyn = setup.model, setup.body.dyn
    rots = np.asarray(dyn.frames(model.neutral)[1])
    for side, medial in (("r", -1.0), ("l", 1.0)):
        rot = rots[:, model.point(f"hand_{side}").frame].reshape(3, 3, order="F")
        n, t = (rot @ np.asarray(v) for v in setup.box.axes_local[side])
        np.testing.assert_allclose(n, [0.0, 0.0, medial], atol=1e-12)
        np.testing.assert_allclose(t, [0.0, -1.0, 0.0], atol=1e-12)
    # the fingers point from the wrist to the hand point at neutral
    names = [pt.name for pt in model.points]
    pos = np.asarray(dyn.points(model.neutral, np.zeros(model.ndof), np.zeros(model.ndof))[0])
    v = pos[:, names.index("hand_r")] - pos[:, names.index("wrist_r")]
    np.testing.assert_allclose(v / np.linalg.norm(v), [0.0, -1.0, 0.0], atol=1e-9)


@pytest.mark.slow
def test_vision_and_clearance_rows_against_numpy(setup):
    """The vision row is the cosine of the angle between the head's forward axis and the
    eye-to-box vector; each clearance row the softmax of the sphere's distances beyond the
    box's faces, never above its true clearance."""
    vision = next(t for t in setup.terms if t.kind == "vision")
    clear = next(t for t in setup.terms if t.kind == "box_clearance")
    body, lay = setup.body, setup.layout
    na = lay.n_active
    y = ca.SX.sym("y", 3 * na)
    p = ca.SX.sym("p", setup.params.size)
    d = NodeData(body, y, p, setup.phases[0])
    f = ca.Function("rows", [y, p], [vision.value([d]), clear.value([d])])
    x = _trajectory(setup, seed=3)
    yk = lay.node_matrix([0.4]) @ x
    v_row, c_rows = (np.asarray(o).ravel() for o in f(yk, setup.params.pack()))
    q = body.frozen_values.copy()
    q[body.active] = yk[:na]
    model, dyn = setup.model, body.dyn
    n = model.ndof
    pos = np.asarray(dyn.points(q, np.zeros(n), np.zeros(n))[0])
    names = [pt.name for pt in model.points]
    P = lambda k: pos[:, names.index(k)]  # noqa: E731
    centre = 0.5 * (P("hand_r") + P("hand_l"))
    head = np.asarray(dyn.frames(q)[1])[:, model.point("eye").frame].reshape(3, 3, order="F")
    fwd0 = np.asarray(dyn.frames(model.neutral)[1])[:, model.point("eye").frame].reshape(3, 3, order="F").T @ [1.0, 0.0, 0.0]
    e, v = head @ fwd0, centre - P("eye")
    assert v_row[0] == pytest.approx(e @ v / np.linalg.norm(e) / np.linalg.norm(v), abs=1e-12)
    z = (P("hand_r") - P("hand_l")) / np.linalg.norm(P("hand_r") - P("hand_l"))
    yb = np.array([0.0, 1.0, 0.0]) - z[1] * z
    yb /= np.linalg.norm(yb)
    rot = np.column_stack([np.cross(yb, z), yb, z])
    half = np.asarray(setup.box.size) / 2
    k = clear.sharpness
    from predyn.predict.lifting_terms import FACES

    for row, (_, points, r, faces) in zip(c_rows, clear.spheres):
        u = rot.T @ (np.mean([P(j) for j in points], axis=0) - centre)
        s = np.array([FACES[f][1] * u[FACES[f][0]] - half[FACES[f][0]] for f in faces])
        expected = s[0] - r if len(s) == 1 else np.log(np.sum(np.exp(k * s))) / k - np.log(len(s)) / k - r
        assert row == pytest.approx(expected, abs=1e-9)
        # a lower bound of the true clearance (distance from the box minus r) when outside
        assert row <= box_distance(u, np.zeros(3), np.eye(3), half) - r + 1e-12


def test_box_distance_against_sampled_surface():
    rng = np.random.default_rng(4)
    half = np.array([0.185, 0.1825, 0.2625])
    a = 0.4
    rot = np.array([[np.cos(a), -np.sin(a), 0.0], [np.sin(a), np.cos(a), 0.0], [0.0, 0.0, 1.0]])
    centre = np.array([0.4, 0.8, 0.0])
    g = np.linspace(-1, 1, 61)
    faces = []
    for axis in range(3):
        for s in (-1, 1):
            U, V = np.meshgrid(g, g)
            pts = np.zeros((3, U.size))
            others = [k for k in range(3) if k != axis]
            pts[axis] = s * half[axis]
            pts[others[0]] = U.ravel() * half[others[0]]
            pts[others[1]] = V.ravel() * half[others[1]]
            faces.append(pts)
    surf = centre[:, None] + rot @ np.hstack(faces)
    for _ in range(20):
        point = centre + rng.uniform(-0.8, 0.8, 3)
        u = rot.T @ (point - centre)
        if np.all(np.abs(u) < half):
            assert box_distance(point, centre, rot, half) == 0.0
            continue
        sampled = np.min(np.linalg.norm(surf - point[:, None], axis=0))
        assert box_distance(point, centre, rot, half) == pytest.approx(sampled, abs=0.01)


@pytest.mark.slow
def test_foot_targets_place_and_turn_the_feet(setup):
    from predyn.tasks.body_case import neutral_points

    npos = neutral_points(setup.model, setup.body.dyn)
    pts = ["heel_med_r", "heel_lat_r", "ball_med_r", "ball_lat_r", "heel_med_l", "heel_lat_l", "ball_med_l", "ball_lat_l"]
    same = foot_targets(setup.model, npos, pts)
    for p in pts:
        np.testing.assert_allclose(same[p], npos[p], atol=1e-12)
    turned = foot_targets(setup.model, npos, pts, distance_m=0.30, angle_deg=8.0)
    for side, sign in (("r", 1.0), ("l", -1.0)):
        v0 = npos[f"ball_med_{side}"] - npos[f"heel_med_{side}"]
        v1 = turned[f"ball_med_{side}"] - turned[f"heel_med_{side}"]
        turn = np.degrees(np.arctan2(v1[2], v1[0]) - np.arctan2(v0[2], v0[0]))
        assert turn == pytest.approx(sign * 8.0, abs=1e-9)  # toe-out: the toes turn outwards
        assert np.linalg.norm(v1) == pytest.approx(np.linalg.norm(v0), abs=1e-12)
    # the ankles (the rotation centres) end up 0.30 m apart
    zr = turned["heel_med_r"][2] - (np.cos(np.radians(8)) * (npos["heel_med_r"] - npos["ankle_r"])[2]
                                    + np.sin(np.radians(8)) * (npos["heel_med_r"] - npos["ankle_r"])[0])
    assert zr == pytest.approx(0.15, abs=1e-12)


def test_task_file_errors_name_the_field(tmp_path):
    text = TASK.read_text()
    bad = tmp_path / "lift.yaml"
    bad.write_text(text.replace("max_angle_deg: 50.0", "max_angle_deg: 50.0, colour: red"))
    k = [t["type"] for t in load_lifting_task(TASK).cases["box_9kg"]["terms"]].index("vision")
    with pytest.raises(InputError, match=rf"cases\.0\.terms\.{k}'.*colour"):
        load_lifting_task(bad)
    bad.write_text(text.replace("weights: {effort: 1.0, stability: 0.0}", "weights: {effrt: 1.0}"))
    task = load_lifting_task(bad)
    with pytest.raises(InputError, match="weights"):
        build_lifting_case(task, "effort", root=ROOT)


# -- the default case, solved (about 40-70 s) ------------------------------------------------
@pytest.fixture(scope="module")
def solved():
    from predyn.tasks.wholebody_run import evaluate_grid, solve_stages
    from predyn.tasks.lifting_outputs import add_box

    setup = build_lifting_case(load_lifting_task(TASK), "box_9kg", root=ROOT)
    stages = dict(solve_stages(setup))
    opt = stages["optimal"]
    ev = add_box(setup, evaluate_grid(setup, opt["x"], opt["p"], 201)) if opt["success"] else None
    return setup, stages, ev


@pytest.mark.slow
def test_default_lift_solves_both_stages(solved):
    setup, stages, ev = solved
    assert stages["feasible"]["success"], stages["feasible"]["status"]
    assert stages["optimal"]["success"], stages["optimal"]["status"]
    # the optimum improves on the feasible start (normalised objective 1 there)
    assert stages["optimal"]["f"] < 0.95


@pytest.mark.slow
def test_default_lift_physics_on_the_profile_grid(solved):
    """With the GRF applied the six virtual generalized forces vanish (< 1e-6 of body
    weight x stature); the body and the box start and end at rest, so the ground's
    vertical impulse is (body + box) weight x T and the fore-aft one zero; the ZMP stays
    inside the polygon, the hands are on the handles at the ends to 1 mm and no collision
    sphere enters the box, at every point of a 201-point grid."""
    from predyn.tasks.lifting_outputs import clearance, grip_errors

    setup, _, ev = solved
    bw = setup.body.mass * G
    names = setup.body.point_names
    q0 = setup.model.neutral
    n = setup.model.ndof
    stature = float(np.asarray(setup.body.dyn.points(q0, np.zeros(n), np.zeros(n))[0])[1, names.index("head_top")])
    assert np.max(np.abs(ev["tau"][setup.body.virtual])) < 1e-6 * bw * stature
    fy = ev["grf"]["r"][0][1] + ev["grf"]["l"][0][1]
    fx = ev["grf"]["r"][0][0] + ev["grf"]["l"][0][0]
    weight = (setup.body.mass + setup.box.mass) * G
    T = ev["t"][-1]
    assert np.trapezoid(fy, ev["t"]) / (weight * T) == pytest.approx(1.0, abs=2e-3)
    assert abs(np.trapezoid(fx, ev["t"])) / (weight * T) < 2e-3
    assert np.all(ev["margin"] >= 0.0), float(ev["margin"].min())
    assert grip_errors(setup, ev) < 1e-3
    # the clearance rows hold at the constraint points; between them the true distance
    # may dip by a fraction of a millimetre (measured: +0.02 mm at its closest)
    dist, where = clearance(setup, ev)
    assert dist >= -2e-4, where
    # both feet stay flat on their targets (within the between-knots tolerance, 1 mm, and
    # round-off): every sole point, not only those whose rows the rank test kept (the left
    # ball was once 13 cm under the floor, its height's row dropped)
    (feet,) = [t for t in setup.terms if t.kind == "point_position" and t.grid == "knots"]
    for k in range(ev["q"].shape[1]):
        pos = np.asarray(setup.body.dyn.points(ev["q"][:, k], np.zeros(n), np.zeros(n))[0])
        for p, target in feet.targets.items():
            assert np.abs(pos[:, names.index(p)] - np.asarray(target)).max() < 1.5e-3, (p, k)
    # the torque limits, held at the knots, between them too (within 2 %), as the summary
    # reports it: |tau| / limit from the task file's limits (no passive moments here)
    jt = next(t for t in setup.terms if t.kind == "joint_torques" and t.mode == "path")
    ratio = np.abs(ev["tau"][setup.body.actuated]) / np.asarray(jt.limits)[:, None]
    measures = setup.summary_measures(ev)
    assert measures["max_torque_limit_ratio"] == pytest.approx(ratio.max())
    assert measures["max_torque_limit_ratio_dof"] == jt.dof_names[int(np.argmax(ratio.max(axis=1)))]
    assert measures["max_torque_limit_ratio"] < 1.02
    # the box goes from its start to its end placement
    np.testing.assert_allclose(ev["box_centre"][:, 0], setup.box_positions["start"], atol=1e-3)
    np.testing.assert_allclose(ev["box_centre"][:, -1], setup.box_positions["end"], atol=1e-3)


@pytest.mark.slow
def test_primal_dual_warm_start_reaches_the_primal_warm_starts_optimum(solved):
    """Cost weights moved by +5 % / -5 % from the default optimum: started from that
    optimum with its multipliers, the optimal stage ends at the same J (to 1e-5) as the same
    start without them (IPOPT's default initialisation, the oracle), in far fewer
    iterations (measured 9 against 65; for larger moves the gain shrinks:
    benchmarks/bench_warm_start.py); both skip the feasibility stage (the optimum is
    feasible)."""
    from predyn.tasks.named import named_multipliers, named_trajectory
    from predyn.tasks.wholebody_run import cost_scales, normalises_objectives, solve_stages

    setup, stages, _ = solved
    feas, opt = stages["feasible"], stages["optimal"]
    P = setup.params
    params = cost_scales(setup, feas["x"]) if normalises_objectives(setup.case) else {}
    for name, factor in (("cost_weight:effort", 1.05), ("cost_weight:stability", 0.95)):
        params[name] = factor * float(opt["p"][P.slice(name)][0])
    with_lam = named_trajectory(setup, opt["x"], opt)
    assert named_multipliers(setup, with_lam, opt["p"]) is not None
    runs = {}
    for kind, start in (("primal", named_trajectory(setup, opt["x"])), ("primal-dual", with_lam)):
        st = dict(solve_stages(setup, params, start=start))
        assert st["feasible"]["iterations"] == 0 and st["feasible"]["status"] == "feasible (warm start)"
        assert st["optimal"]["success"], (kind, st["optimal"]["status"])
        assert st["optimal"]["warm_start"] == kind
        runs[kind] = st["optimal"]
    assert runs["primal-dual"]["objective"] == pytest.approx(runs["primal"]["objective"], rel=1e-5)
    assert runs["primal-dual"]["objective"] != pytest.approx(opt["objective"], rel=1e-3)  # the weights moved it
    assert runs["primal-dual"]["iterations"] < 0.5 * runs["primal"]["iterations"]
    assert runs["primal-dual"]["max_violation"] < 1e-6


@pytest.mark.slow
def test_a_failed_primal_dual_start_is_retried_from_the_primal_point(solved, monkeypatch):
    """When the optimal stage from the primal-dual point fails (forced here), it is solved
    again from the same point without the multipliers: the answer is the primal warm
    start's, its iterations and solve time include the failed try's."""
    from predyn.tasks.named import named_trajectory
    from predyn.tasks.wholebody_run import cost_scales, normalises_objectives, solve_stages

    setup, stages, _ = solved
    feas, opt = stages["feasible"], stages["optimal"]
    P = setup.params
    params = cost_scales(setup, feas["x"]) if normalises_objectives(setup.case) else {}
    params["cost_weight:effort"] = 1.05 * float(opt["p"][P.slice("cost_weight:effort")][0])
    real, calls = setup.nlp.solve, []

    def failing_with_multipliers(x0, p, stage, options=None, scale=None, lam=None):
        out = real(x0, p, stage, options, scale=scale, lam=lam)
        calls.append((lam is not None, out["iterations"]))
        return {**out, "success": False, "status": "Maximum_Iterations_Exceeded"} if lam is not None else out

    monkeypatch.setattr(setup.nlp, "solve", failing_with_multipliers)
    retried = dict(solve_stages(setup, params, start=named_trajectory(setup, opt["x"], opt)))["optimal"]
    primal = dict(solve_stages(setup, params, start=named_trajectory(setup, opt["x"])))["optimal"]
    assert [c[0] for c in calls] == [True, False, False]
    assert retried["success"] and retried["warm_start"] == "primal (primal-dual: Maximum_Iterations_Exceeded)"
    assert retried["iterations"] == calls[0][1] + calls[1][1] == calls[0][1] + primal["iterations"]
    assert retried["objective"] == pytest.approx(primal["objective"], rel=1e-12)


@pytest.mark.slow
def test_rest_ends_tie_exactly_the_released_control_points(setup):
    """A rest end (q' = 0; with accelerations q'' = 0 too) of the clamped spline involves
    only the end control point and the released ones (basis rows, independent of the
    builder), so their bounds are implied by the end point's; the NLP's bounds are released
    there and kept elsewhere."""
    from predyn.predict.bspline import ClampedBSpline
    from predyn.predict.lifting_terms import Rest
    from predyn.tasks.body_case import release_rest_bounds

    M = setup.layout.n_control
    sp = ClampedBSpline(M)
    for u, end, tied in ((0.0, 0, [1, 2]), (1.0, M - 1, [M - 2, M - 3])):
        d1, d2 = sp.basis([u], 1)[0], sp.basis([u], 2)[0]
        assert set(np.flatnonzero(np.abs(d1) > 1e-12)) == {end, tied[0]}
        assert set(np.flatnonzero(np.abs(d2) > 1e-12)) == {end, *tied}
        assert d1[end] == pytest.approx(-d1[tied[0]])  # q' = 0  <=>  P_tied = P_end
    na = setup.layout.n_active
    lbx, ubx = -np.ones(setup.layout.n_x), np.ones(setup.layout.n_x)
    release_rest_bounds([Rest(mode="endpoint", at=("start",), accelerations=True), Rest(mode="endpoint", at=("end",))],
                        setup.layout, lbx, ubx)
    free = sorted({i // na for i in np.flatnonzero(np.isinf(lbx) & np.isinf(ubx))})
    assert free == [1, 2, M - 2] and np.all(np.isfinite(lbx[:na]))
    # the built NLP: the default case's rest rows (velocities) released P1 and P_{M-2}
    assert np.all(np.isinf(setup.nlp.lbx[na : 2 * na])) and np.all(np.isfinite(setup.nlp.lbx[2 * na : 3 * na]))


@pytest.mark.slow
def test_hand_distance_is_held_at_the_inner_knots_only(setup):
    """At u = 0 and 1 the grips fix both hands; the distance rows there would repeat them."""
    knots = np.round(setup.layout.spline.breakpoints, 12)
    groups = [g for g in setup.nlp.groups if any(lab.startswith("hand_distance") for lab in g.labels)]
    times = np.concatenate([g.times[:, 0] for g in groups])
    on_knots = times[np.isin(np.round(times, 12), knots)]
    assert on_knots.size and np.all((on_knots > 0) & (on_knots < 1))
    assert set(np.round(on_knots, 12)) == set(knots[(knots > 0) & (knots < 1)])


@pytest.mark.slow
def test_upright_end_rows_at_neutral_and_with_the_pelvis_tilted(setup):
    """The task's upright end (segment_inclination at the end): the pelvis (midhip-spine1)
    and thorax (spine4-neck_lower) segments are vertical in the neutral posture (rows
    1 - cos^2 10 deg), and the pelvis tilted by theta (a rigid rotation of the pelvis, the
    spine carried with it) tilts both by theta: rows cos^2 theta - cos^2 10 deg (closed form)."""
    term = next(t for t in setup.terms if t.kind == "segment_inclination")
    assert term.mode == "endpoint" and term.max_deg == 10.0
    body = setup.body
    na = len(body.active)
    y = ca.SX.sym("y", 3 * na)
    p = ca.SX.sym("p", setup.params.size)
    f = ca.Function("f", [y, p], [term.value([NodeData(body, y, p, setup.phases[0])])])
    names = setup.layout.dof_names
    q0 = np.array([setup.model.joints[setup.model.joint_index(n)].neutral for n in names])
    c10 = np.cos(np.deg2rad(10.0)) ** 2
    for theta in (0.0, 8.0, -15.0):
        q = q0.copy()
        q[names.index("pelvis_tilt")] += np.deg2rad(theta)
        rows = np.asarray(f(np.concatenate([q, np.zeros(2 * na)]), setup.p_default)).ravel()
        assert rows == pytest.approx([np.cos(np.deg2rad(theta)) ** 2 - c10] * 2, abs=1e-9)


def test_case_add_terms_appends_to_the_task_terms(tmp_path):
    """A case's add_terms come after the task's terms (box_9kg_3d: the lateral
    discomfort); a bad added term is an error naming the case's entry."""
    task = load_lifting_task(TASK)
    base, three_d = task.cases["box_9kg"]["terms"], task.cases["box_9kg_3d"]["terms"]
    assert three_d[: len(base)] == base and len(three_d) == len(base) + 1
    assert three_d[-1]["type"] == "discomfort" and three_d[-1]["name"] == "lateral_discomfort"
    assert task.cases["box_9kg_3d"]["freeze"] == ["toe_*"]
    import yaml

    data = yaml.safe_load(TASK.read_text())
    data["cases"] = [{"name": "bad", "add_terms": [{"type": "discomfort", "mode": "cost", "G": -1.0}]}]
    bad = tmp_path / "lifting.yaml"
    bad.write_text(yaml.safe_dump(data))
    with pytest.raises(InputError, match="cases.0"):
        load_lifting_task(bad)


@pytest.mark.slow
def test_hand_distance_roll_row_against_numpy_kinematics(setup):
    """hand_distance's roll row is the hand line's vertical component over its length,
    from the hand points' numpy positions (predyn.model.anthropometry.point_positions),
    at random postures; its bounds are +-sin(max_roll_deg); the summary's max_box_roll_deg
    is the same angle on the grid."""
    from predyn.model.anthropometry import point_positions
    from predyn.tasks.lifting_outputs import add_box, summary_measures
    from predyn.tasks.wholebody_run import evaluate_grid

    term = next(t for t in setup.terms if t.kind == "hand_distance" and t.max_roll is not None)
    assert term.max_roll == 5.0
    lo, hi, _ = term.bounds(None)
    assert (lo[-1], hi[-1]) == pytest.approx((-np.sin(np.deg2rad(5.0)), np.sin(np.deg2rad(5.0))))
    body, lay = setup.body, setup.layout
    na = len(body.active)
    y = ca.SX.sym("y", 3 * na)
    p = ca.SX.sym("p", setup.params.size)
    f = ca.Function("f", [y, p], [term.value([NodeData(body, y, p, setup.phases[0])])])
    rng = np.random.default_rng(7)
    names = lay.dof_names
    for _ in range(3):
        qa = np.array([setup.model.joints[setup.model.joint_index(n)].neutral for n in names]) + 0.3 * rng.standard_normal(na)
        q = np.array(setup.body.frozen_values, float)
        q[body.active] = qa
        pos = point_positions(setup.model, q)
        line = pos[setup.box.hand_r] - pos[setup.box.hand_l]
        rows = np.asarray(f(np.concatenate([qa, np.zeros(2 * na)]), setup.p_default)).ravel()
        assert rows[0] == pytest.approx(np.linalg.norm(line), abs=1e-12)
        assert rows[-1] == pytest.approx(line[1] / np.linalg.norm(line), abs=1e-12)
    x = _trajectory(setup)
    ev = add_box(setup, evaluate_grid(setup, x, setup.p_default, 21))
    pos = [point_positions(setup.model, ev["q"][:, k]) for k in range(21)]
    roll = [np.rad2deg(np.arcsin(abs((p_[setup.box.hand_r] - p_[setup.box.hand_l])[1]) / np.linalg.norm(p_[setup.box.hand_r] - p_[setup.box.hand_l])))
            for p_ in pos]
    assert summary_measures(setup, ev)["max_box_roll_deg"] == pytest.approx(max(roll), abs=1e-9)


@pytest.mark.slow
def test_an_identification_started_from_the_guess_predicts_what_the_case_does(solved):
    """`inner_start: guess`: every inner solve starts from the task's feasible point (solved
    once), so a weight vector's prediction is the one a case with those weights makes (the
    oracle: solve_stages from the initial guess, the path of rule predict), whatever weights
    were evaluated before it; here after another weight vector, to 1e-8 deg."""
    from predyn.identify.wholebody import WholeBodyPredictor
    from predyn.tasks.wholebody_run import evaluate_grid, solve_stages

    setup, stages, _ = solved
    pred = WholeBodyPredictor(TASK, "box_9kg", ["effort", "stability"], root=ROOT, inner_start="guess")
    first, second = {"effort": 0.3, "stability": 0.7}, {"effort": 0.15, "stability": 0.85}
    pred.predict(first)
    curves, info = pred.predict(second)
    assert info["success"]
    cold = dict(solve_stages(setup, {f"cost_weight:{k}": v for k, v in second.items()}))["optimal"]
    assert cold["success"]
    expect = pred.curves(evaluate_grid(setup, cold["x"], cold["p"], 101))
    assert curves.keys() == expect.keys() and len(curves) == 6
    for d in curves:
        np.testing.assert_allclose(curves[d], expect[d], atol=1e-8, err_msg=d)
    # the weights moved the answer: not the default optimum's curves
    default = pred.curves(evaluate_grid(setup, stages["optimal"]["x"], stages["optimal"]["p"], 101))
    assert max(np.abs(curves[d] - default[d]).max() for d in curves) > 0.1


@pytest.mark.slow
def test_optimal_starts_keep_the_lowest_objective(solved):
    """`optimal_starts: {n: 3}`: the first start is the one-start answer (same J); the kept
    answer has the least objective among the starts that succeeded, its iterations the sum
    of all of them; the summary records the starts."""
    from predyn.tasks.wholebody_run import solve_stages, summary_rows

    setup, stages, _ = solved
    multi = build_lifting_case(load_lifting_task(TASK), "box_9kg", root=ROOT, overrides={"optimal_starts": {"n": 3, "sd": 0.02}})
    st = dict(solve_stages(multi))
    opt = st["optimal"]
    objs = np.array(opt["start_objectives"])
    assert opt["optimal_starts"] == 3 and objs.shape == (3,)
    # the feasible stage is the same problem: the first start reproduces the one-start solve
    assert objs[0] == pytest.approx(stages["optimal"]["objective"], rel=1e-9)
    assert opt["success"] and opt["objective"] == pytest.approx(np.nanmin(objs), rel=1e-9)
    assert opt["chosen_start"] == int(np.nanargmin(objs))
    assert opt["iterations"] >= stages["optimal"]["iterations"]
    row = summary_rows(multi, list(st.items()), {})[1]
    assert row["optimal_starts"] == 3 and row["chosen_start"] == opt["chosen_start"] and len(row["start_objectives"].split()) == 3
