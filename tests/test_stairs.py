"""Stairs (config/tasks/stairs.yaml): contacts on treads at two heights. The ground
reaction split for feet at two heights reproduces the wrench the inverse dynamics asks
for and is the book's split on level ground; the stair profile of the swing foot's
clearance; and (slow) the solved ascent: the pelvis rises one riser per step, the
vertical impulse balances the weight, each foot's centre of pressure stays in its foot,
and the feet stand on their treads."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from predyn.dynamics import ground, make_dynamics
from predyn.model import load_model
from predyn.predict.evaluation import Body, NodeData, Parameters, Phase, Support
from predyn.predict.gait_terms import StairClearance
from predyn.tasks.wholebody import build_wholebody_case, load_wholebody_task
from predyn.tasks.wholebody_run import evaluate_grid, gait_checks, grf_table, mirror_full, solve_stages

from conftest import REPO

STAIRS = REPO / "config" / "tasks" / "stairs.yaml"


@pytest.fixture(scope="module")
def body():
    model = load_model(REPO / "config" / "models" / "wholebody.yaml")
    return Body(model, make_dynamics(model), list(range(model.ndof)), model.neutral, Parameters())


def _reaction(body, heights, state):
    """Per side (force, cop (x, z), m_y) and (F, M_0) of a double support at `heights`."""
    n = body.model.ndof
    y = ca.SX.sym("y", 3 * n)
    m = body.model
    sup = (Support("l", ("heel_med_l", "heel_lat_l", "ball_med_l", "ball_lat_l"), m.point("heel_med_l").frame),
           Support("r", ("ball_med_r", "ball_lat_r", "toe_r"), m.point("ball_med_r").frame))
    d = NodeData(body, y, ca.SX.sym("p", 0), Phase("ds", 0.0, 0.3, sup, (), "zmp", heights))
    outs = [d.grf["l"][0], ca.vertcat(*d.grf["l"][1]), d.grf["l"][2], d.grf["r"][0], ca.vertcat(*d.grf["r"][1]), d.grf["r"][2], *d.wrench]
    vals = [np.asarray(v).ravel() for v in ca.Function("r", [y], outs)(state)]
    return {"l": (vals[0], vals[1], vals[2][0]), "r": (vals[3], vals[4], vals[5][0])}, (vals[6], vals[7])


def _state(body, seed):
    rng = np.random.default_rng(seed)
    n = body.model.ndof
    return np.concatenate([body.model.neutral + 0.1 * rng.standard_normal(n), 0.3 * rng.standard_normal(n), 0.3 * rng.standard_normal(n)])


@pytest.mark.parametrize("heights", [(("l", 0.18),), (("l", 0.18), ("r", 0.05)), ()])
def test_the_split_reproduces_the_ground_wrench(body, heights):
    """sum_i p_i x F_i + m_i e_y = M_0 and sum F_i = F, with each p_i on its own tread."""
    h = dict(heights)
    for seed in (1, 2):
        feet, (F, M0) = _reaction(body, heights, _state(body, seed))
        Fs = sum(f for f, _, _ in feet.values())
        M = sum(np.cross([c[0], h.get(s, 0.0), c[1]], f) + np.array([0.0, my, 0.0]) for s, (f, c, my) in feet.items())
        np.testing.assert_allclose(Fs, F, rtol=1e-9, atol=1e-6)
        np.testing.assert_allclose(M, M0, rtol=1e-9, atol=1e-6)


def test_on_level_ground_the_split_is_the_books(body):
    """Heights that tend to zero give the book's two-step split (ZMP on y = 0, shares by
    distance, both points moved by one offset), and the share-weighted centres of
    pressure are the book's ZMP."""
    state = _state(body, 3)
    level, (F, M0) = _reaction(body, (), state)
    near, _ = _reaction(body, (("l", 1e-9),), state)
    for s in ("l", "r"):
        np.testing.assert_allclose(near[s][0], level[s][0], rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(near[s][1], level[s][1], rtol=1e-6, atol=1e-6)
    zx, zz, _ = ground.zmp(F, M0)
    w = {s: level[s][0][1] / F[1] for s in ("l", "r")}
    cop = sum(w[s] * level[s][1] for s in ("l", "r"))
    np.testing.assert_allclose(cop, [zx, zz], rtol=1e-9, atol=1e-9)


def test_stair_profile_closed_form():
    t = StairClearance(mode="path", risers=(0.0, 0.28), rise=0.18, width=0.005)
    f = lambda x: float(t.profile(ca.DM(x)))  # noqa: E731
    assert f(-0.2) == pytest.approx(0.0, abs=1e-12)
    assert f(0.14) == pytest.approx(0.18, rel=1e-9)
    assert f(0.6) == pytest.approx(0.36, rel=1e-9)
    assert f(0.0) == pytest.approx(0.09, rel=1e-12)  # half way up the nosing's rounding


@pytest.mark.slow
def test_stair_ascent_physics():
    setup = build_wholebody_case(load_wholebody_task(STAIRS), "ascent", root=REPO)
    st = dict(solve_stages(setup))
    for name in ("feasible", "optimal"):
        assert st[name]["success"], (name, st[name]["status"])
    ev = evaluate_grid(setup, st["optimal"]["x"], st["optimal"]["p"], 101)
    rise = float(setup.gait["rise_m"])
    names = setup.model.dof_names
    y = ev["q"][names.index("pelvis_ty")]
    assert y[-1] - y[0] == pytest.approx(rise, abs=1e-6)
    np.testing.assert_allclose(mirror_full(setup, ev["q"][:, [0]]), ev["q"][:, [-1]], atol=1e-6)
    checks = gait_checks(setup, ev)
    assert checks["vertical_impulse_ratio"] == pytest.approx(1.0, abs=0.02)
    # each foot's centre of pressure inside its own polygon at every profile point
    assert np.all(ev["margin"] >= -1e-6), np.min(ev["margin"])
    # the left foot stands on the upper tread: its heel points at one riser's height
    pos = np.asarray(setup.body.dyn.points(ev["q"][:, 0], ev["qd"][:, 0], ev["qdd"][:, 0])[0])
    k = setup.body.point_names.index("heel_med_l")
    assert pos[1, k] == pytest.approx(rise, abs=1e-6)
    g = grf_table(ev)
    assert np.all(g["fy"] >= -1e-6 * setup.body.mass * setup.body.gravity)
