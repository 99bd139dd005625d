"""`grid: knots` on a path term that reads the dynamics (the whole-body builder): its rows
sit at the spline's knots inside each phase and at the phase ends only, not at the
quadrature points; the cost and the other dynamics terms keep theirs. Builds only."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from predyn.tasks.wholebody import build_wholebody_case, load_wholebody_task

from conftest import REPO

pytestmark = pytest.mark.slow  # two builds of the walking step (about 10 s)

TASK = REPO / "config" / "tasks" / "walking.yaml"


def _row_times(setup, kind):
    """{group name: (times, rows per node)} of the node groups with rows of term `kind`."""
    out = {}
    for g in setup.nlp.groups:
        k = sum(1 for lab in g.labels if lab.startswith(f"{kind}@"))
        if k:
            out[g.name] = (np.asarray(g.times)[:, 0], k)
    return out


def test_torque_limits_at_the_knots_only():
    task = load_wholebody_task(TASK)
    terms = yaml.safe_load(TASK.read_text())["terms"]
    limits = lambda t: t["type"] == "joint_torques" and t.get("mode") == "path"  # noqa: E731
    full = build_wholebody_case(task, "step", root=REPO, overrides={"terms": [dict(t, grid="all") if limits(t) else t for t in terms]})
    knot = build_wholebody_case(task, "step", root=REPO, overrides={"terms": [dict(t, grid="knots") if limits(t) else t for t in terms]})
    knots = np.round(np.asarray(knot.layout.spline.breakpoints, float), 12)
    ends = {round(p.start, 12) for p in knot.phases} | {round(p.end, 12) for p in knot.phases}
    n_act = len(knot.body.actuated)
    t_full = _row_times(full, "joint_torques")
    t_knot = _row_times(knot, "joint_torques")
    n_full = sum(len(t) * k for t, k in t_full.values())
    n_knot = sum(len(t) * k for t, k in t_knot.values())
    # every torque-limit row is one actuated DOF at one node
    assert all(k == n_act for _, k in t_knot.values()) and all(k == n_act for _, k in t_full.values())
    times = np.concatenate([t for t, _ in t_knot.values()])
    allowed = set(np.round(knots, 12)) | ends
    assert allowed, "no knots found on the layout"
    assert {round(float(u), 12) for u in times} <= allowed
    assert n_knot < n_full / 2
    # nothing else moved: the NLP lost exactly the torque-limit rows
    assert full.nlp.n_constraints - knot.nlp.n_constraints == n_full - n_knot
    assert full.nlp.n_variables == knot.nlp.n_variables
    # the ZMP (another dynamics term) keeps its quadrature points
    assert sum(len(t) * k for t, k in _row_times(knot, "zmp_support").values()) == \
        sum(len(t) * k for t, k in _row_times(full, "zmp_support").values())
