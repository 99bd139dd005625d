"""Prediction engine on the book's benchmarks, checked against closed forms and the truth."""

import numpy as np
import pytest
from scipy.integrate import simpson

from predyn.errors import InputError
from predyn.tasks import build_case, load_task
from predyn.tasks.reference import reference_errors
from predyn.tasks.run import run_feasible, run_optimal, solution_profiles

from conftest import REPO

TASKS = REPO / "config" / "tasks"
G = 9.8062


def solve(spec, case, **kw):
    setup = build_case(spec, case, root=REPO, **kw)
    first, row1 = run_feasible(setup)
    sol, row2 = run_optimal(setup, first.x_flat, first.success, first.status)
    return setup, sol, row1, row2


def wide(prof, col, names):
    return prof.pivot(index="time", columns="dof", values=col)[names].to_numpy().T


@pytest.fixture(scope="module")
def pendulum():
    return load_task(TASKS / "pendulum.yaml")


@pytest.fixture(scope="module")
def pendulum_case1(pendulum):
    out = {}
    for obj in ("effort", "minmax", "mintime", "constant"):
        setup, sol, r1, r2 = solve(pendulum, f"case1_{obj}")
        out[obj] = (setup, sol, r1, r2, solution_profiles(setup, sol, 201))
    return out


def test_pendulum_truth_matches_book_boundary_values(pendulum_case1):
    # book 5.9.2: q(0.43) = -2.40 rad, qd(0.43) = -5.86 rad/s from its ADAMS integration
    truth = pendulum_case1["effort"][0].truth
    assert truth.q(0.43)[0, 0] == pytest.approx(-2.40, abs=0.01)
    assert truth.qd(0.43)[0, 0] == pytest.approx(-5.86, abs=0.01)
    # book prints qd(1.79) = -2.85; the integration gives +2.85 (FORMULATION sec. 7)
    assert truth.qd(1.79)[0, 0] == pytest.approx(2.85, abs=0.01)


def test_pendulum_torques_satisfy_closed_form_equation_of_motion(pendulum_case1):
    # I q'' + m g (l/2) cos q = tau, I = 0.0267 about the pivot (book eq. 5.32)
    for obj, (setup, sol, *_, prof) in pendulum_case1.items():
        q, qdd, tau = (wide(prof, c, ["q1"])[0] for c in ("q", "qdd", "tau"))
        np.testing.assert_allclose(tau, 0.0267 * qdd + 0.5 * G * 0.2 * np.cos(q), atol=1e-9, err_msg=obj)


def test_pendulum_case1_effort_recovers_truth_mintime_and_constant_do_not(pendulum_case1):
    eps = {}
    for obj, (setup, sol, r1, r2, prof) in pendulum_case1.items():
        assert r1["success"] and r2["success"], obj
        eps[obj] = reference_errors(prof, setup.truth, ["q1"])
    assert eps["effort"]["eps"] < 0.05
    assert eps["effort"]["eps_tau"] < 0.10
    for obj in ("mintime", "constant"):
        assert eps[obj]["eps"] > 0.05, obj
        assert eps[obj]["eps_tau"] > 0.3, obj


def test_pendulum_effort_value_matches_truth_integral(pendulum_case1):
    # the truth's own effort, integral of (0.1 sin 5t)^2 over [0, 0.43]; the truth is not in the
    # spline space, so the discrete optimum may lie slightly above it
    T = 0.43
    j_truth = 0.01 * (T / 2 - np.sin(10 * T) / 20)
    assert pendulum_case1["effort"][1].objective == pytest.approx(j_truth, rel=0.01)


def test_minmax_lambda_is_peak_torque(pendulum_case1):
    setup, sol, *_ = pendulum_case1["minmax"]
    vals = setup.problem.values(sol.x_flat, sol.p_flat)
    # equal up to the constraint tolerance (1e-8 in units of the 10 N m scale)
    assert sol.x["lambda"].item() == pytest.approx(np.abs(vals["tau_constraint"]).max(), abs=1e-6)


def test_mintime_respects_torque_bound_and_is_shorter(pendulum_case1):
    setup, sol, *_ = pendulum_case1["mintime"]
    vals = setup.problem.values(sol.x_flat, sol.p_flat)
    assert np.abs(vals["tau_constraint"]).max() <= 0.1 + 1e-7
    assert sol.T < 0.43


def test_pendulum_case4_recovers_q_and_qd(pendulum):
    for obj in ("effort", "minmax"):
        setup, sol, _, row = solve(pendulum, f"case4_{obj}")
        assert row["success"]
        err = reference_errors(solution_profiles(setup, sol, 201), setup.truth, ["q1"])
        assert err["eps_q"] < 0.02 and err["eps_qd"] < 0.04, (obj, err)


@pytest.fixture(scope="module")
def time_optimal():
    return load_task(TASKS / "arm2_time_optimal.yaml")


@pytest.mark.parametrize("initial", [{"type": "linear", "T": 0.2}, {"type": "linear", "T": 3.0}, {"type": "linear", "T": 0.6, "bump": [1.0, -1.0]}])
def test_time_optimal_T_from_different_starts(time_optimal, initial):
    setup, sol, _, row = solve(time_optimal, "time_optimal", overrides={"initial": initial, "transcription": {"control_points": 24, "between": 2}})
    assert row["success"]
    assert 0.390 <= row["T"] <= 0.395


def test_time_scales_with_inverse_sqrt_of_torque_limit(time_optimal):
    # without gravity tau is proportional to 1/T^2 along a fixed path, so T(k tau_max) = T / sqrt(k),
    # exactly; the limit is an NLP parameter, so the same build answers both
    setup = build_case(time_optimal, "time_optimal", root=REPO, overrides={"transcription": {"control_points": 12, "between": 2}})
    first, _ = run_feasible(setup)
    sol10, _ = run_optimal(setup, first.x_flat, True)
    n = setup.model.ndof
    params = {"torque_lower": -2.5 * np.ones(n), "torque_upper": 2.5 * np.ones(n)}
    first, _ = run_feasible(setup, params)
    sol25, row = run_optimal(setup, first.x_flat, True, params=params)
    assert row["success"]
    assert sol25.T == pytest.approx(2.0 * sol10.T, rel=1e-5)


@pytest.fixture(scope="module")
def lift():
    spec = load_task(TASKS / "arm2_lift.yaml")
    setup, sol, r1, r2 = solve(spec, "lift")
    return spec, setup, sol, r1, r2, solution_profiles(setup, sol, 201)


def test_lift_torques_satisfy_closed_form_two_link_equations(lift):
    spec, setup, sol, r1, r2, prof = lift
    assert r1["success"] and r2["success"]
    names = setup.model.dof_names
    q, qd, qdd, tau = (wide(prof, c, names) for c in ("q", "qd", "qdd", "tau"))
    I, m, L, lc, f = 0.1, 0.5, 0.4, 0.2, 10.0
    c2, s2 = np.cos(q[1]), np.sin(q[1])
    c1, c12 = np.cos(q[0]), np.cos(q[0] + q[1])
    t1 = ((I + I + m * lc**2 + m * (L**2 + lc**2 + 2 * L * lc * c2)) * qdd[0] + (I + m * lc**2 + m * L * lc * c2) * qdd[1]
          - 2 * m * L * lc * qd[0] * qd[1] * s2 - m * L * lc * qd[1] ** 2 * s2
          + m * G * lc * c12 + (m * lc + m * L) * G * c1 + f * (L * c1 + L * c12))
    t2 = (I + m * lc**2 + m * L * lc * c2) * qdd[0] + (I + m * lc**2) * qdd[1] + m * L * lc * qd[0] ** 2 * s2 + m * G * lc * c12 + f * L * c12
    np.testing.assert_allclose(tau[0], t1, atol=1e-9)
    np.testing.assert_allclose(tau[1], t2, atol=1e-9)


def test_lift_boundary_and_torque_limits(lift):
    spec, setup, sol, r1, r2, prof = lift
    names = setup.model.dof_names
    q, qd = wide(prof, "q", names), wide(prof, "qd", names)
    np.testing.assert_allclose(q[:, 0], [1.32, -2.37], atol=1e-8)
    np.testing.assert_allclose(q[:, -1], [2.80, -2.37], atol=1e-8)
    np.testing.assert_allclose(qd[:, [0, -1]], 0.0, atol=1e-8)
    vals = setup.problem.values(sol.x_flat, sol.p_flat)
    assert np.abs(vals["tau_constraint"]).max() <= 10.0 + 1e-6
    assert r2["max_violation"] < 1e-6
    # the objective is the time-energy measure, here integrated independently from the profiles
    t = np.unique(prof["time"])
    effort = simpson((wide(prof, "tau", names) ** 2).sum(axis=0), x=t)
    assert r2["objective"] == pytest.approx(0.99 * sol.T + 0.01 * effort, rel=1e-5)


def test_infeasible_task_is_recorded_not_raised():
    # 1 N m cannot even hold the loaded arm up: stage 1 fails, stage 2 is skipped, both recorded
    spec = load_task(TASKS / "arm2_lift.yaml")
    setup = build_case(spec, "lift", root=REPO, overrides={"torque_limits": 1.0, "transcription": {"control_points": 8}})
    first, row1 = run_feasible(setup)
    assert not row1["success"]
    assert row1["status"] != "Solve_Succeeded"
    sol, row2 = run_optimal(setup, first.x_flat, first.success, first.status)
    assert not row2["success"] and row2["status"].startswith("skipped")
    assert row2["max_violation"] > 0.1


def test_malformed_task_file_names_file_and_field(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text((TASKS / "arm2_lift.yaml").read_text().replace("type: time_energy", "type: time_energy_typo"))
    with pytest.raises(InputError, match=r"bad.yaml: field 'cases.0.terms.0.type'"):
        load_task(bad)
    bad.write_text("task: x\nmodel: m.yaml\n")
    with pytest.raises(InputError, match=r"bad.yaml: field '<top level>'.*cases"):
        load_task(bad)
    bad.write_text("task: [unclosed\n")
    with pytest.raises(InputError, match=r"bad.yaml: field '<syntax>'"):
        load_task(bad)


def test_state_at_absolute_time_needs_fixed_duration(tmp_path):
    text = (TASKS / "arm2_lift.yaml").read_text().replace("- {type: state, at: end,", "- {type: state, at: 0.3, q: [2.0, -2.37]}\n      - {type: state, at: end,")
    bad = tmp_path / "t.yaml"
    bad.write_text(text)
    with pytest.raises(InputError, match="fixed duration"):
        load_task(bad)


def test_torque_variables_transcription_agrees_with_inverse_dynamics_one(lift):
    # book 5.2's alternative: torque control points tied by tau - ID(q) = 0 at the Greville points
    spec, setup, sol, r1, r2, prof = lift
    tv, sol_tv, _, row = solve(spec, "lift", overrides={"transcription": {"torque_variables": True}})
    assert row["success"]
    assert row["n_variables"] == r2["n_variables"] + setup.model.ndof * setup.transcription.spline.n_control
    assert sol_tv.T == pytest.approx(sol.T, rel=0.01)
    assert row["objective"] == pytest.approx(r2["objective"], rel=0.01)
    vals = tv.problem.values(sol_tv.x_flat, sol_tv.p_flat)
    g = tv.problem.rows[0]
    assert g.name == "dynamics" and np.abs(vals["g"][: g.n]).max() < 1e-7


def test_task_in_degrees_equals_task_in_radians(tmp_path):
    # angle_unit: deg converts revolute values (states, limits, bumps) per DOF, nothing else
    spec = load_task(TASKS / "arm2_lift.yaml")
    text = (TASKS / "arm2_lift.yaml").read_text().replace("angle_unit: rad", "angle_unit: deg")
    deg = lambda v: f"{np.degrees(v):.12f}"  # noqa: E731
    text = text.replace("q: [1.32, -2.37]", f"q: [{deg(1.32)}, {deg(-2.37)}]").replace("q: [2.80, -2.37]", f"q: [{deg(2.80)}, {deg(-2.37)}]")
    text = text.replace("model: config/models/arm2.yaml", f"model: {REPO / 'config/models/arm2.yaml'}")
    f = tmp_path / "lift_deg.yaml"
    f.write_text(text)
    over = {"transcription": {"control_points": 8}}
    _, sol_rad, _, row_rad = solve(spec, "lift", overrides=over)
    _, sol_deg, _, row_deg = solve(load_task(f), "lift", overrides=over)
    assert row_deg["success"]
    assert sol_deg.T == pytest.approx(sol_rad.T, rel=1e-6)


def test_variant_cases_record_base_and_variant(pendulum):
    c = pendulum.case("case1_mintime")
    assert (c["base"], c["variant"]) == ("case1", "mintime")
    assert pendulum.case("case2_effort")["transcription"]["control_points"] == 20
