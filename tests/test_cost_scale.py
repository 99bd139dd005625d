"""A cost term's fixed normaliser (`cost_scale` in the task file): the optimal stage divides the
term by it instead of by its value at the case's feasible solution, so the weighted sum is
one function whichever feasible point the first stage finds."""

from __future__ import annotations

import numpy as np
import pytest

from predyn.tasks.wholebody import build_wholebody_case, load_wholebody_task
from predyn.tasks.wholebody_run import cost_scales, term_costs

from conftest import REPO


@pytest.fixture(scope="module")
def step():
    task = load_wholebody_task(REPO / "config" / "tasks" / "walking.yaml")
    # the task's terms, one of them (the pelvis's tilt) without its fixed scale; the
    # virtual machine (no compile): only the objective's value is read
    terms = [{k: v for k, v in t.items() if not (t.get("name") == "pelvis_tilt" and k == "cost_scale")}
             for t in task.case("step")["terms"]]
    return build_wholebody_case(task, "step", root=REPO, overrides={"terms": terms, "transcription": {"compile": "none"}})


def test_fixed_scales_are_kept_and_the_objective_is_the_weighted_sum_of_scaled_terms(step):
    s = step
    cost = {t.name: t for t in s.terms if t.mode == "cost"}
    fixed = {n: t.cost_scale for n, t in cost.items() if t.cost_scale is not None}
    assert set(fixed) == {"joint_torques", "effort_hip", "effort_knee", "effort_trunk", "pelvis_rotation", "pelvis_obliquity"}
    assert cost["pelvis_tilt"].cost_scale is None
    x = s.layout.pack(s.initial_guess())
    f = term_costs(s, x)
    # only the term without a fixed scale is normalised at the point given
    sc = cost_scales(s, x)
    assert set(sc) == {"cost_scale:pelvis_tilt"} and sc["cost_scale:pelvis_tilt"] == pytest.approx(f["pelvis_tilt"])
    # the objective with the parameters' defaults: sum w f / scale, the fixed scales as defaults
    p = s.params.pack({**sc, "objective_weight": 1.0})
    want = sum(t.weight * f[n] / (t.cost_scale if t.cost_scale is not None else sc[f"cost_scale:{n}"]) for n, t in cost.items())
    assert float(s.nlp.fg(x, p)[0]) == pytest.approx(want, rel=1e-9)
    # another point: the fixed terms' normalisers do not move with it
    x2 = x + 0.01 * np.cos(np.arange(x.size))
    assert set(cost_scales(s, x2)) == {"cost_scale:pelvis_tilt"}


def test_a_scale_on_a_path_term_is_an_error():
    from predyn.predict.term_base import _common

    with pytest.raises(ValueError, match="cost_scale .* on a path term"):
        _common({"type": "joint_torques", "mode": "path", "cost_scale": 2.0})
    assert _common({"type": "joint_torques", "mode": "cost", "cost_scale": 2.0})["cost_scale"] == 2.0
