"""The walking step (config/tasks/walking.yaml, case `step`): both stages solve and the
answer passes the physics checks of issue 8, on the written tables' grid. One solve for
the module (about a minute)."""

from __future__ import annotations

import numpy as np
import pytest

from predyn.tasks.named import map_named, named_trajectory
from predyn.tasks.wholebody import build_wholebody_case, load_wholebody_task
from predyn.tasks.wholebody_run import evaluate_grid, grf_table, mirror_full, solve_stages, summary_rows, zmp_table

from conftest import REPO

# every test reads the module's whole-body walking solve
pytestmark = pytest.mark.slow

DATA = REPO.parent / "shared" / "data"
G = 9.8062


@pytest.fixture(scope="module")
def step():
    task = load_wholebody_task(REPO / "config" / "tasks" / "walking.yaml")
    setup = build_wholebody_case(task, "step", root=REPO, data_dir=DATA if DATA.is_dir() else None)
    stages = solve_stages(setup)
    st = dict(stages)
    ev = evaluate_grid(setup, st["optimal"]["x"], st["optimal"]["p"], 101)
    return setup, st, ev


def test_both_stages_solve(step):
    """Both stages succeed and every row holds in its own units: 1e-6 (m, rad, N / body
    weight, ...), the symmetry's acceleration rows 1e-5 rad/s^2 (their largest violation
    at the 12-point step's optimum: 2e-6 rad/s^2, against accelerations of tens of rad/s^2)."""
    setup, st, _ = step
    for name in ("feasible", "optimal"):
        assert st[name]["success"], (name, st[name]["status"])
        _assert_rows_hold(setup, st[name]["x"], st[name]["p"])
    assert len(setup.body.active) == 38


def _assert_rows_hold(setup, x, p):
    """Every constraint row at x within 1e-6 in its own units, the symmetry's (or the
    cycle's) acceleration rows within 1e-5 rad/s^2."""
    nlp, na = setup.nlp, len(setup.body.active)
    g = np.asarray(nlp.fg(x, p)[1]).ravel()
    v = np.maximum(np.maximum(nlp.lbg - g, g - nlp.ubg), 0.0) * np.abs(nlp.gscale)
    acc = np.array([lb.startswith("symmetry@") and int(lb.split("[")[1].split("]")[0]) >= 2 * na for lb in nlp.glabels])
    assert v[~acc].max() < 1e-6, nlp.glabels[int(np.argmax(np.where(acc, 0.0, v)))]
    assert v[acc].max(initial=0.0) < 1e-5


def test_virtual_residuals_vanish_with_ground_reaction(step):
    setup, _, ev = step
    m = setup.model
    n = m.ndof
    pos = np.asarray(setup.body.dyn.points(m.neutral, np.zeros(n), np.zeros(n))[0])
    names = setup.body.point_names
    leg = np.linalg.norm(pos[:, names.index("hip_r")] - pos[:, names.index("ankle_r")])
    bw = setup.body.mass * G
    assert np.max(np.abs(ev["tau"][setup.body.virtual])) < 1e-6 * bw * leg
    # without the ground reaction they carry the body: a check that the test can fail
    assert np.max(np.abs(ev["tau_raw"][1])) > 0.5 * bw


def test_ground_reaction_shape_and_momentum(step):
    setup, _, ev = step
    bw = setup.body.mass * G
    g = grf_table(ev)
    t = np.unique(g["time"])
    fy = g.groupby("time")["fy"].sum().to_numpy()
    fx = g.groupby("time")["fx"].sum().to_numpy()
    assert np.all(g["fy"] >= -1e-6 * bw)
    T = setup.layout.duration
    # steady walking over a symmetric step: the impulse balances the weight, no net push
    assert abs(np.trapezoid(fy, t) - bw * T) < 0.02 * bw * T
    assert abs(np.trapezoid(fx, t)) < 0.02 * bw * T
    # two peaks above body weight with a valley below it between them (over the stride:
    # the left foot's force in this step, the right foot's mirrored in the next)
    fl = g[g.foot == "l"]["fy"].to_numpy()
    fr = g[g.foot == "r"]["fy"].to_numpy()
    stride = np.concatenate([fl, fr[1:]]) / bw
    # the left stance: from heel strike to toe-off, the first unloaded point after the
    # largest force (the split can leave the striking heel nearly unloaded, 0.01-0.05 BW,
    # through the first points of double support)
    top = int(np.argmax(stride))
    off = top + int(np.argmax(stride[top:] < 0.02))
    on = 0
    stance = stride[on:off]
    from scipy.signal import find_peaks

    peaks, _ = find_peaks(stance)
    high = [k for k in peaks if stance[k] > 1.0]
    assert len(high) >= 2, stance.round(2)
    assert stance[high[0] : high[-1] + 1].min() < 1.0, stance.round(2)
    # the stance lasts about 60 % of the stride (double supports of 20 % of a step each)
    assert 0.5 < (off - on) / len(stride) < 0.7


def test_zmp_inside_support_polygon_at_the_constraint_points(step):
    """At every point where the balance constraint is imposed, the ZMP recomputed from the
    motion (not read from the NLP's rows) is inside its phase's polygon by the margin, and
    inside both polygons at a contact switch."""
    setup, st, _ = step
    term = next(t for t in setup.terms if t.kind == "zmp_support")
    phases = {ph.name: ph for ph in setup.phases}
    from predyn.tasks.wholebody_run import _output_function, output_margin

    checked = set()
    for g in setup.nlp.groups:
        labels = [lab for lab in g.labels if lab.startswith("zmp_support@")]
        if not labels:
            continue
        # a switch's rows name both phases ("switch <ending>/<starting>"): inside both
        # polygons there, by 0; elsewhere inside the node's own by the margin
        own = labels[0].split("@")[1].split("[")[0]
        sw = labels[0].split("switch ")[1].split()[0].split("/") if "switch " in labels[0] else None
        for name in sw or [own]:
            out = _output_function(setup, phases[name])
            for uk in g.times[:, 0]:
                y = setup.layout.node_matrix([uk]) @ st["optimal"]["x"]
                margin = output_margin([np.asarray(v) for v in out(y, st["optimal"]["p"])])
                assert margin >= (0.0 if sw else term.min_margin) - 1e-7, (uk, name, margin)
                checked.add((name, round(float(uk), 9)))
    # every phase is held at both ends (the ZMP is continuous, the polygon jumps); the
    # start's double support at the heel strike u = 1, its mirror
    ends = {(ph.name, round(u, 9)) for ph in setup.phases[:3] for u in (ph.start, ph.end)} - {(setup.phases[0].name, 0.0)}
    assert ends | {("heel_strike", 1.0)} <= checked, sorted(ends - checked)


def test_zmp_inside_support_polygon_on_the_profile_grid(step):
    """The issue's check on the written table: the ZMP inside its phase's polygon at every
    point of the 101-point grid, the contact switches (the end of double support, the heel-off) among them."""
    setup, st, ev = step
    z = zmp_table(ev)
    assert z["inside"].all(), z[~z["inside"]].to_string()
    u = z["time"].to_numpy() / setup.layout.duration
    for ph in setup.phases[1:3]:
        assert np.isclose(u, ph.start, atol=1e-9).any(), ph.name


def test_knee_at_mid_swing_and_symmetry(step):
    setup, st, ev = step
    m = setup.model
    lay = setup.layout
    x = st["optimal"]["x"]
    u = (setup.phases[0].end + 1) / 2  # the right foot swings from the end of double support
    y = lay.node_matrix([u]) @ x
    knee = y[list(lay.dof_names).index("knee_flexion_r")]
    assert 55.0 - 1e-6 <= np.rad2deg(knee) <= 65.0 + 1e-6
    # the state at T is the mirror of the state at 0 (all 55 DOFs, frozen ones included)
    q0, qT = ev["q"][:, [0]], ev["q"][:, [-1]]
    qd0, qdT = ev["qd"][:, [0]], ev["qd"][:, [-1]]
    np.testing.assert_allclose(mirror_full(setup, q0), qT, atol=1e-6)
    np.testing.assert_allclose(mirror_full(setup, qd0, advance=False), qdT, atol=1e-6)
    assert m.dof_names.index("pelvis_tx") >= 0


def test_summary_and_warm_start_by_name(step):
    setup, st, ev = step
    rows = summary_rows(setup, list(st.items()), {"optimal": ev})
    opt = rows[1]
    assert opt["body_mass_kg"] == pytest.approx(setup.model.total_mass)
    assert opt["speed_m_s"] == 1.2 and opt["step_length_m"] == 0.6 and opt["T"] == pytest.approx(0.5)
    # the grid checks: ZMP share as the table's, |tau| / limit from the task file's limits
    assert opt["zmp_inside_share"] == pytest.approx(zmp_table(ev)["inside"].mean())
    jt = next(t for t in setup.terms if t.kind == "joint_torques" and t.mode == "path")
    # the limits bound the active torques: net less passive (the numeric passive model)
    passive = np.column_stack([setup.body.passive.torque(ev["q"][:, k], ev["qd"][:, k]) for k in range(ev["q"].shape[1])])
    ratio = np.abs((ev["tau"] - passive)[setup.body.actuated]) / np.asarray(jt.limits)[:, None]
    assert opt["max_torque_limit_ratio"] == pytest.approx(ratio.max())
    assert opt["max_torque_limit_ratio_dof"] == jt.dof_names[int(np.argmax(ratio.max(axis=1)))]
    # held at the constraint points (the legs' at every quadrature point, 11 ms apart; the
    # other DOFs' at the knots): between them on the output grid the active torque passes a
    # limit by 2.5 % at most in the four walking cases (the ankle at push-off, 2026-12-21)
    assert opt["max_torque_limit_ratio"] < 1.03
    named = named_trajectory(setup, st["feasible"]["x"])
    np.testing.assert_array_equal(map_named(setup, named), st["feasible"]["x"])
    bad = dict(named, dof_names=list(named["dof_names"])[:-1] + ["elbow_flexion_x"])
    with pytest.raises(ValueError, match="active DOFs differ"):
        map_named(setup, bad)
    with pytest.raises(ValueError, match="control points"):
        map_named(setup, dict(named, P=named["P"][:, :-1]))


def test_written_tables_follow_the_contract(step, tmp_path):
    from predyn.io import read_table
    from predyn.io.recording import read_recording_scalars
    from predyn.tasks.wholebody_run import case_metadata, write_case

    setup, st, _ = step
    out = {k: tmp_path / f"{k}.parquet" for k in ("summary", "profiles", "grf", "zmp", "feasible_x")}
    out["recording"] = tmp_path / "recording.rrd"
    write_case(setup, list(st.items()), out, case_metadata(setup, {}, "config/tasks/walking.yaml"))
    summary, units, meta = read_table(out["summary"])
    assert list(summary["stage"]) == ["feasible", "optimal"] and summary["success"].all()
    for col in ("body_mass_kg", "speed_m_s", "step_length_m", "T", "max_violation", "build_s", "solve_s"):
        assert col in summary.columns
    prof, _, _ = read_table(out["profiles"])
    assert sorted(prof["dof"].unique()) == sorted(setup.model.dof_names) and prof["time"].nunique() == 101
    grf, gu, _ = read_table(out["grf"])
    assert set(grf["foot"]) == {"r", "l"} and gu["fy"] == "N" and gu["cop_x"] == "m"
    # a foot off the ground has zero force; the right foot is off in single support
    off = grf[(grf.foot == "r") & (grf.time > 0.3) & (grf.time < 0.45)]
    assert len(off) and (off[["fx", "fy", "fz"]].to_numpy() == 0.0).all()
    zmp, zu, _ = read_table(out["zmp"])
    assert {"time", "x", "z", "inside", "margin"} <= set(zmp.columns) and zu["margin"] == "m"
    scal = read_recording_scalars(out["recording"], contents="/plots/zmp/**")
    assert len(scal) >= 2 * 101 - 1  # two steps on one timeline


def test_a_failed_case_is_written_as_an_answer(step, tmp_path):
    """Both stages failed (an infeasible brace): the tables are written, the grid checks'
    columns present and empty, the summary saying which stage failed."""
    from predyn.io import read_table
    from predyn.tasks.wholebody_run import case_metadata, write_case

    setup, st, _ = step
    failed = [(name, dict(r, success=False, status="Infeasible_Problem_Detected")) for name, r in st.items()]
    out = {k: tmp_path / f"{k}.parquet" for k in ("summary", "profiles", "grf", "zmp", "feasible_x")}
    write_case(setup, failed, out, case_metadata(setup, {}, "config/tasks/walking.yaml"))
    summary, units, meta = read_table(out["summary"])
    assert not summary["success"].any() and "failed" in meta["solution_stage"]
    for col in setup.summary_units:
        assert col in summary.columns and col in units
    assert summary["zmp_inside_share"].isna().all() and summary["objective"].isna().all()


def test_the_symmetric_step_is_a_solution_of_the_stride(step):
    """Case `stride` (two steps, cyclic, no mirror symmetry): the optimal step followed by
    its mirror image is exactly a spline of the stride's (knots twice the step's; C2 at T
    by the acceleration symmetry) and satisfies every stride constraint."""
    setup, st, _ = step
    stride = build_wholebody_case(setup.task, "stride", root=REPO, data_dir=setup.data_dir)
    assert stride.layout.duration == pytest.approx(2 * setup.layout.duration)
    n = 201
    ev = evaluate_grid(setup, st["optimal"]["x"], st["optimal"]["p"], n)
    q2 = mirror_full(setup, ev["q"])
    rows = [setup.model.dof_names.index(d) for d in stride.layout.dof_names]
    q = np.hstack([ev["q"][rows], q2[rows, 1:]])
    u = np.linspace(0.0, 1.0, 2 * n - 1)
    P = stride.layout.spline.fit(u, q)
    fit_error = np.abs(P @ stride.layout.spline.basis(u).T - q).max()
    assert fit_error < 1e-9
    x = stride.layout.pack({"P": P})
    p = stride.params.pack({"objective_weight": 0.0})
    _assert_rows_hold(stride, x, p)
    # the curve respects the joint limits everywhere (the NLP's control-point bounds, a
    # sufficient form of them, exclude the control point at the junction T: see the note)
    lo = np.array([stride.model.joints[stride.model.joint_index(d)].lower for d in stride.layout.dof_names])
    hi = np.array([stride.model.joints[stride.model.joint_index(d)].upper for d in stride.layout.dof_names])
    assert np.all(q >= lo[:, None] - 1e-9) and np.all(q <= hi[:, None] + 1e-9)
    # and its effort is the step's twice over
    j_step = float(setup.nlp.fg(st["optimal"]["x"], setup.params.pack({"objective_weight": 1.0}))[0])
    j_stride = float(stride.nlp.fg(x, stride.params.pack({"objective_weight": 1.0}))[0])
    assert j_stride == pytest.approx(2 * j_step, rel=1e-6)


def test_case_term_options_and_weights(tmp_path):
    """A walking case's term_options set fields of the task's terms (by type or name) and
    its weights set named cost terms' weights, as lifting cases do; unknown names are
    errors naming the case's field."""
    import yaml

    from predyn.errors import InputError

    data = yaml.safe_load((REPO / "config" / "tasks" / "walking.yaml").read_text())
    data["terms"][0]["name"] = "effort"
    data["cases"] = [{"name": "opts", "term_options": {"free_moment": {"max_ratio_m": 0.02}}, "weights": {"effort": 0.5}}]
    path = tmp_path / "walking.yaml"
    path.write_text(yaml.safe_dump(data))
    setup = build_wholebody_case(load_wholebody_task(path), "opts", root=REPO)
    fm = next(t for t in setup.terms if t.kind == "free_moment")
    effort = next(t for t in setup.terms if t.name == "effort")
    assert fm.ratio == pytest.approx(0.02) and effort.weight == pytest.approx(0.5)
    for bad in ({"term_options": {"no_such_term": {}}}, {"weights": {"no_such_cost": 1.0}}):
        data["cases"] = [{"name": "bad", **bad}]
        path.write_text(yaml.safe_dump(data))
        with pytest.raises(InputError, match="cases.bad." + next(iter(bad))):
            build_wholebody_case(load_wholebody_task(path), "bad", root=REPO)


def test_zmp_speed_rows_are_the_zmps_difference_quotient(tmp_path):
    """zmp_speed (predyn.predict.terms.ZmpSpeed) at a generic trajectory (the initial
    guess): at every pair of times (u, u + step) of its groups, its rows are
    (ZMP(u + step) - ZMP(u)) / (step T) of the output grid's functions (another code
    path: wholebody_run's output function at each time alone), bounded by +-max_m_s; the
    pairs cover each supported phase's constraint and quadrature points."""
    import yaml

    from predyn.tasks.wholebody_run import _output_function, _phase_of

    data = yaml.safe_load((REPO / "config" / "tasks" / "walking.yaml").read_text())
    data["terms"].append({"type": "zmp_speed", "mode": "path", "max_m_s": 4.0, "step": 0.02})
    data["transcription"]["compile"] = "none"
    path = tmp_path / "walking.yaml"
    path.write_text(yaml.safe_dump(data))
    setup = build_wholebody_case(load_wholebody_task(path), "step", root=REPO)
    nlp, lay = setup.nlp, setup.layout
    x, p = lay.pack(setup.initial_guess()), setup.params.pack({})
    g = np.asarray(nlp.fg(x, p)[1]).ravel() * np.abs(nlp.gscale)
    groups, k0, checked = [], 0, 0
    for grp in nlp.groups:
        if grp.name.startswith("zmp_speed_"):
            groups.append(grp.name)
            rows = g[k0 : k0 + grp.n * grp.n_g].reshape(grp.n, grp.n_g)
            np.testing.assert_array_equal(grp.lb, -4.0)
            np.testing.assert_array_equal(grp.ub, 4.0)
            for (u0, u1), r in zip(grp.times, rows):
                assert u1 - u0 == pytest.approx(0.02)
                z = [np.asarray(_output_function(setup, _phase_of(setup, u))(lay.node_matrix([u]) @ x, p)[9]).ravel() for u in (u0, u1)]
                np.testing.assert_allclose(r, (z[1] - z[0]) / (0.02 * lay.duration), rtol=1e-9, atol=1e-9)
                checked += 1
        k0 += grp.n * grp.n_g
    assert groups == [f"zmp_speed_{ph.name}" for ph in setup.phases if ph.end > ph.start] and checked >= 20


def test_start_targets_and_trailing_heel_off(step):
    """The start's foot targets on the written grid, from numpy kinematics
    (predyn.model.anthropometry.point_positions): the leading heel and the trailing toe
    where the targets put them (x, z: the step length and width), the trailing ball points
    within their 5 mm, and the trailing (left) heel at least 1 cm up when the right foot
    strikes (u = 1: the foot_clearance endpoint `at: heel_strike, points: trailing_heel`)."""
    from predyn.model.anthropometry import point_positions

    setup, _, ev = step
    (term,) = [t for t in setup.terms if t.kind == "point_position"]
    assert term.point_tolerance == {"ball_med_r": 0.005, "ball_lat_r": 0.005}
    start, end = point_positions(setup.model, ev["q"][:, 0]), point_positions(setup.model, ev["q"][:, -1])
    held = 0
    for p, target in term.targets.items():
        # the axes the term holds for this point (those the start's contact heights do not
        # already fix)
        axes = list(term.per_point_axes.get(p, term.axes))
        d = np.abs(start[p] - np.asarray(target))[axes]
        held += len(axes)
        if p.startswith("ball_") and p.endswith("_r"):
            assert d.max(initial=0.0) <= 0.005 + 1e-6, (p, axes, d)
        else:
            assert d.max(initial=0.0) < 1e-6, (p, axes, d)
    assert held >= 5
    assert {"heel_med_l", "heel_lat_l", "toe_r"} <= set(term.targets)
    assert min(end["heel_med_l"][1], end["heel_lat_l"][1]) >= 0.01 - 1e-6
    (heel,) = [t for t in setup.terms if t.kind == "foot_clearance" and t.mode == "endpoint"]
    assert heel.at == (1.0,) and set(heel.points) == {"heel_med_l", "heel_lat_l"}
