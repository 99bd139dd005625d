"""Phases as data (predyn.tasks.phases) and the flight phase (gait_terms.Flight): the
walking table gives the book's Table 7.2 phases, a stride doubles them mirrored, and in
flight the ground-reaction rows are Newton's law for the centre of mass."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from predyn.dynamics import make_dynamics
from predyn.errors import InputError
from predyn.model import load_model
from predyn.predict.evaluation import Body, NodeData, Parameters, Phase
from predyn.predict.gait_terms import Flight
from predyn.schemas import read_yaml
from predyn.tasks.phases import build_phases, duration_bounds, end_instant, phase_table, swing_start

from conftest import REPO

WALKING = REPO / "config" / "tasks" / "walking.yaml"
RUNNING = REPO / "config" / "tasks" / "running.yaml"


@pytest.fixture(scope="module")
def wholebody():
    model = load_model(REPO / "config" / "models" / "wholebody.yaml")
    return model, make_dynamics(model)


def _task_phases(model, path, **gait):
    """(phases, groups, gait, jacobians) of a task file's table (gait fields overridden)."""
    data = read_yaml(path)
    groups = data["contact_groups"]
    # rank tests only need generic rows: a random (fixed seed) matrix per point
    rng = np.random.default_rng(1)
    jac = {p: rng.standard_normal((3, 20)) for g in groups.values() for p in g}
    gait = {**data["gait"], **gait}
    return build_phases(model, groups, gait, path, jac), groups, gait, jac


def test_walking_table_gives_the_book_phases(wholebody):
    model, _ = wholebody
    phases, groups, gait, jac = _task_phases(model, WALKING)
    assert [(ph.name, ph.start, ph.end) for ph in phases] == [("double_support", 0.0, 0.2), ("rear_foot", 0.2, 0.6),
                                                               ("fore_foot", 0.6, 1.0)]
    assert [sorted(s.side for s in ph.supports) for ph in phases] == [["l", "r"], ["l"], ["l"]]
    assert all(ph.balance == "zmp" for ph in phases)
    # u = 1: the right heel strikes while the left toe is down, the start mirrored
    hs = end_instant(model, phases, jac)
    assert set(hs.contact_points) == {"heel_med_r", "heel_lat_r", "ball_med_l", "ball_lat_l", "toe_l"}
    assert swing_start(phases, "r") == pytest.approx(0.2)
    # a stride: the step on [0, 1/2], its mirror on [1/2, 1]
    stride = _task_phases(model, WALKING, steps=2)[0]
    assert [(ph.start, ph.end) for ph in stride] == [(0.0, 0.1), (0.1, 0.3), (0.3, 0.5), (0.5, 0.6), (0.6, 0.8), (0.8, 1.0)]
    assert set(stride[4].contact_points) == {"heel_med_r", "heel_lat_r", "ball_med_r", "ball_lat_r"}


def test_running_table_has_a_flight(wholebody):
    model, _ = wholebody
    phases = _task_phases(model, RUNNING)[0]
    flight = phases[-1]
    assert flight.supports == () and flight.balance == "flight" and flight.end == 1.0
    assert swing_start(phases, "r") == 0.0  # the right foot is off the ground all step
    assert swing_start(phases, "l") == pytest.approx(flight.start)


def test_a_flight_marked_zmp_is_refused():
    gait = {"phases": [{"name": "stance", "duration": 0.7, "contacts": ["a_l"]},
                       {"name": "flight", "duration": 0.3, "contacts": [], "balance": "zmp"}]}
    with pytest.raises(InputError) as e:
        phase_table(gait, {"a_l": ["p"]}, "task.yaml")
    assert e.value.field == "gait.phases.1.balance"


def test_free_durations_place_the_phase_at_their_initial_and_bound_it():
    groups = {"a_l": ["p"]}
    gait = {"phases": [{"name": "stance", "duration": {"initial": 0.7, "min": 0.5, "max": 0.8}, "contacts": ["a_l"]},
                       {"name": "flight", "duration": 0.3, "contacts": []}]}
    table = phase_table(gait, groups, "task.yaml")
    assert [(ph["start"], ph["end"], ph["free"]) for ph in table] == [(0.0, 0.7, (0.5, 0.8)), (0.7, 1.0, None)]
    np.testing.assert_allclose(duration_bounds(gait, groups, "task.yaml"), [(0.5, 0.8), (0.3, 0.3)], atol=1e-12)
    # a stride: both steps' phases, as fractions of the stride's T
    np.testing.assert_allclose(duration_bounds({**gait, "steps": 2}, groups, "task.yaml"),
                               [(0.25, 0.4), (0.15, 0.15), (0.25, 0.4), (0.15, 0.15)], atol=1e-12)
    fixed = {"phases": [{**gait["phases"][0], "duration": 0.7}, gait["phases"][1]]}
    assert duration_bounds(fixed, groups, "task.yaml") is None
    for bad in ({"initial": 0.7, "min": 0.75, "max": 0.8}, {"initial": 0.7, "max": 0.8}, {"initial": 0.7, "min": 0.5, "max": 1.5}):
        with pytest.raises(InputError) as e:
            phase_table({"phases": [{**gait["phases"][0], "duration": bad}, gait["phases"][1]]}, groups, "task.yaml")
        assert e.value.field == "gait.phases.0.duration"
        assert "min <= initial <= max" in str(e.value)


def test_flight_rows_are_newtons_law_for_the_centre_of_mass(wholebody):
    """In a phase without contact the Flight rows are the virtual forces: the first three
    must be m (a_com - g) (N, / body weight), with a_com from a finite difference of the
    centre of mass along q(t) = q0 + qd t + qdd t^2 / 2 (an oracle outside the inverse
    dynamics)."""
    model, dyn = wholebody
    n = model.ndof
    body = Body(model, dyn, list(range(n)), model.neutral, Parameters())
    rng = np.random.default_rng(3)
    q0 = model.neutral + 0.2 * rng.standard_normal(n)
    qd = 0.5 * rng.standard_normal(n)
    qdd = 0.5 * rng.standard_normal(n)
    y = ca.SX.sym("y", 3 * n)
    phase = Phase("flight", 0.7, 1.0, (), (), "flight")
    term = Flight(mode="path")
    assert term.applies_to(phase) and not term.applies_to(Phase("stance", 0.0, 0.7, ("l",), ()))
    node = NodeData(body, y, ca.SX.sym("p", 0), phase)  # y = (q, qd, qdd) of the active DOFs
    rows, lo, hi, scale = term.rows([node])
    got = np.asarray(ca.Function("f", [y], [rows])(np.concatenate([q0, qd, qdd]))).ravel()
    bw = body.mass * body.gravity
    h = 1e-3
    z = np.zeros(n)
    c = [np.asarray(dyn.com(q0 + qd * t + 0.5 * qdd * t * t, z, z)[0]).ravel() for t in (-h, 0.0, h)]
    a_com = (c[0] - 2 * c[1] + c[2]) / h**2
    g = np.array([0.0, -body.gravity, 0.0])
    np.testing.assert_allclose(got[:3] * bw, body.mass * (a_com - g), rtol=1e-4, atol=1e-3)
    assert np.all(lo == 0.0) and np.all(hi == 0.0) and np.allclose(scale, bw)
