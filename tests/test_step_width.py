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
