"""gait.step_width_m: the start's foot targets sideways (the lateral distance between the
heels' centres), nothing else of the step."""

from __future__ import annotations

import numpy as np

from predyn.tasks.wholebody import build_wholebody_case

from conftest import REPO

TASK = REPO / "config" / "tasks" / "walking.yaml"


def _step_start_targets(setup):
    (term,) = [t for t in setup.terms if t.kind == "point_position" and t.mode == "endpoint"]
    return {p: np.asarray(v, float) for p, v in term.targets.items()}


def test_step_width_moves_the_feet_sideways_only():
    base = build_wholebody_case(TASK, "step", root=REPO)
    narrow = build_wholebody_case(TASK, "step", root=REPO, overrides={"gait": {"step_width_m": 0.142}})
    a, b = _step_start_targets(base), _step_start_targets(narrow)
    assert a.keys() == b.keys()
    # the start's contacts: the left heel, the right ball and toe; the model is symmetric
    # about z = 0, so each heel's centre is half the width from it
    heel_l = [p for p in a if p.startswith("heel_") and p.endswith("_l")]
    z0, z = (abs(np.mean([t[p][2] for p in heel_l])) for t in (a, b))
    assert abs(z - 0.071) < 1e-12 and z0 > 0.085  # the neutral stance: hip width
    # every foot point moves toward the midline by the same amount; x and y stay
    for p in a:
        d = b[p] - a[p]
        assert abs(d[0]) < 1e-15 and abs(d[1]) < 1e-15
        assert abs(abs(d[2]) - (z0 - 0.071)) < 1e-12 and np.sign(d[2]) == -np.sign(a[p][2])
    assert narrow.nlp.n_constraints == base.nlp.n_constraints and narrow.nlp.n_variables == base.nlp.n_variables


def test_trailing_heel_at_each_heel_strike_of_a_stride():
    """`at: heel_strike, points: trailing_heel` resolves to the foot on the ground at the
    end of each step: the left heel at u = 1 of a step; a stride's right heel at its end
    (2T, u = 1) and the left one at u = 1/2; the point_position rows' bounds are the
    trailing ball points' 5 mm and 0 for the others."""
    step = build_wholebody_case(TASK, "step", root=REPO)
    stride = build_wholebody_case(TASK, "stride", root=REPO)
    heels = lambda s: sorted((t.at, tuple(sorted(t.points))) for t in s.terms if t.kind == "foot_clearance" and t.mode == "endpoint")  # noqa: E731
    assert heels(step) == [((1.0,), ("heel_lat_l", "heel_med_l"))]
    assert heels(stride) == [((0.5,), ("heel_lat_l", "heel_med_l")), ((1.0,), ("heel_lat_r", "heel_med_r"))]
    (term,) = [t for t in step.terms if t.kind == "point_position"]
    lo, hi, _ = term.bounds(None)
    expect = np.concatenate([np.full(len(term.per_point_axes[p]), 0.005 if p in ("ball_med_r", "ball_lat_r") else 0.0)
                             for p in term.targets])
    np.testing.assert_array_equal(hi, expect)
    np.testing.assert_array_equal(lo, -expect)
    assert expect.max() == 0.005 and (expect == 0).sum() >= 3
