"""Running (config/tasks/running.yaml): a stance and a flight phase written as data. The
physics checks of the issue on a solved 3 m/s step: the vertical impulse balances the
weight over the periodic step, the ground reaction is zero through the flight (the six
virtual forces of the inverse dynamics vanish there: Newton's law for the free body), and
the vertical peak is 2-3 body weights (Munro, Miller & Fuglevand 1987, J Biomech 20:147:
2.5-2.8 BW at 3-5 m/s)."""

from __future__ import annotations

import numpy as np
import pytest

from predyn.tasks.wholebody import build_wholebody_case, load_wholebody_task
from predyn.tasks.wholebody_run import evaluate_grid, gait_checks, grf_table, mirror_full, solve_stages, zmp_table

from conftest import REPO

RUNNING = REPO / "config" / "tasks" / "running.yaml"


@pytest.fixture(scope="module")
def task():
    return load_wholebody_task(RUNNING)


def test_the_flight_phase_in_the_nlp(task):
    """The built NLP holds the flight rows in the flight phase only, and no ZMP, friction
    or contact rows there."""
    setup = build_wholebody_case(task, "3_m_s", root=REPO)
    flight = next(ph for ph in setup.phases if ph.name == "flight")
    assert flight.supports == () and flight.balance == "flight"
    labels = [lab for g in setup.nlp.groups for lab in g.labels]
    assert any(lab.startswith("flight@flight") for lab in labels)
    assert not any(lab.startswith("flight@") and "@flight" not in lab for lab in labels)
    assert not any(lab.startswith(("zmp_support@flight", "friction@flight", "contact@flight")) for lab in labels)
    # a knot at each phase switch
    knots = setup.layout.spline.breakpoints
    for ph in setup.phases[1:-1]:
        assert np.isclose(knots, ph.start).any(), ph.name
    assert setup.body.reaction_as_wrench


@pytest.mark.slow
def test_running_step_physics(task):
    setup = build_wholebody_case(task, "3_m_s", root=REPO)
    st = dict(solve_stages(setup))
    for name in ("feasible", "optimal"):
        assert st[name]["success"], (name, st[name]["status"])
    ev = evaluate_grid(setup, st["optimal"]["x"], st["optimal"]["p"], 201)
    bw = setup.body.mass * setup.body.gravity
    T = setup.layout.duration
    g = grf_table(ev)
    t = np.unique(g["time"])
    fy = g.groupby("time")["fy"].sum().to_numpy()
    # a periodic step: the vertical momentum returns, so the impulse is the weight's
    assert abs(np.trapezoid(fy, t) - bw * T) < 0.01 * bw * T
    checks = gait_checks(setup, ev)
    assert checks["vertical_impulse_ratio"] == pytest.approx(1.0, abs=0.01)
    assert 2.0 <= checks["peak_vertical_grf_bw"] <= 3.2
    # the flight: the virtual forces vanish on the dense grid, not only at the NLP's nodes
    assert 0.2 < checks["flight_share"] < 0.35
    assert checks["max_flight_reaction_rel"] < 0.01
    u = ev["t"] / T
    flight = next(ph for ph in setup.phases if ph.name == "flight")
    inside = (u > flight.start) & (u < flight.end)
    assert np.all(fy[inside] == 0.0)
    # ... and the centre of mass falls at g there (an oracle outside the inverse dynamics)
    com_y = ev["com"][1][inside]
    acc = np.gradient(np.gradient(com_y, ev["t"][inside]), ev["t"][inside])[2:-2]
    np.testing.assert_allclose(acc, -setup.body.gravity, atol=0.05 * setup.body.gravity)
    # the stance: the ZMP inside the foot wherever there is a vertical reaction
    z = zmp_table(ev)
    assert z["inside"].all(), z[~z["inside"]].to_string()
    # the step is symmetric: the state at T is the start mirrored one step ahead
    np.testing.assert_allclose(mirror_full(setup, ev["q"][:, [0]]), ev["q"][:, [-1]], atol=1e-6)


def test_free_phase_durations_at_their_initial_clock_are_the_fixed_step(task):
    """3_m_s_free_phases at its initial rates (equal: the uniform clock) is the 3_m_s NLP:
    the same objective and rows at the same control points, and its extra rows are the
    phases' durations (fractions of T) and their sum. The profiles then agree too."""
    lm = {"ipopt": {"hessian_approximation": "limited-memory"}}  # no Hessian built: values only
    fixed = build_wholebody_case(task, "3_m_s", root=REPO, overrides=lm)
    free = build_wholebody_case(task, "3_m_s_free_phases", root=REPO, overrides=lm)
    assert free.layout.n_x == fixed.layout.n_x + 3
    xf = fixed.layout.pack(fixed.initial_guess())
    xw = free.layout.pack(free.initial_guess())
    np.testing.assert_array_equal(xw[: xf.size], xf)
    np.testing.assert_allclose(xw[xf.size :], fixed.layout.duration)
    ff, gf = (np.asarray(v).ravel() for v in fixed.nlp.fg(xf, fixed.params.pack()))
    fw, gw = (np.asarray(v).ravel() for v in free.nlp.fg(xw, free.params.pack()))
    assert fw[0] == pytest.approx(ff[0], rel=1e-12)
    np.testing.assert_allclose(gw[: gf.size], gf, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(gw[gf.size :], [0.36, 0.36, 0.28, 1.0], atol=1e-12)
    assert free.nlp.glabels[gf.size :] == [f"duration@{n} / T" for n in ("foot_flat", "fore_foot", "flight", "step")]
    ew, ef = evaluate_grid(free, xw, free.params.pack(), 21), evaluate_grid(fixed, xf, fixed.params.pack(), 21)
    np.testing.assert_allclose(ew["t"], ef["t"], atol=1e-14)
    for k in ("q", "qd", "qdd", "tau"):
        np.testing.assert_allclose(ew[k], ef[k], rtol=1e-9, atol=1e-9)
    assert ew["phase_durations"] == pytest.approx({"foot_flat": 0.126, "fore_foot": 0.126, "flight": 0.098})
