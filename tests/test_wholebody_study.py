"""Whole-body cause-and-effect studies: point lists, the continuation chain, and the
solution table a point warm starts from (no solves here; the studies run in the workflow)."""

from types import SimpleNamespace

import numpy as np
import pytest

from predyn.errors import InputError
from predyn.predict.assembled import Layout
from predyn.tasks.named import map_named
from predyn.tasks.wholebody_run import read_named, write_named
from predyn.tasks.wholebody_study import previous_point, start_input, study_points

STUDY = {"name": "walking_backpack", "task": "config/tasks/walking.yaml", "case": "step", "parameter": "backpack_lb",
         "values": [0, 20, 40]}


def test_points_in_listed_order_and_the_chain_of_a_continuation():
    assert study_points(STUDY) == [("backpack_lb=0", 0.0), ("backpack_lb=20", 20.0), ("backpack_lb=40", 40.0)]
    # default: every point from the guess
    assert [previous_point(STUDY, d) for d, _ in study_points(STUDY)] == [None, None, None]
    chain = dict(STUDY, warm_start="previous", values=[40, 0, 20])
    assert [previous_point(chain, d) for d, _ in study_points(chain)] == [None, "backpack_lb=40", "backpack_lb=0"]


@pytest.mark.parametrize("change, field", [({"parameter": "speed"}, "parameter"), ({"warm_start": "neighbour"}, "warm_start"),
                                           ({"values": [0, 20, 20.0]}, "values")])
def test_bad_study_entries_name_the_field(change, field):
    with pytest.raises(InputError, match=field):
        study_points(dict(STUDY, **change), where="config/studies_walking.yaml")


@pytest.mark.parametrize("aux", [(), ("T_scale",)])
def test_solution_table_round_trip_maps_back_onto_the_build(tmp_path, aux):
    lay = Layout(("pelvis_tx", "knee_flexion_r", "hip_flexion_l"), 5, 0.5, aux)
    rng = np.random.default_rng(3)
    x = rng.normal(size=lay.n_x)
    setup = SimpleNamespace(layout=lay)
    path = tmp_path / "solution_x.parquet"
    write_named(path, setup, {"x": x, "success": True}, {"task": "walking"}, "optimal")
    named, ok = read_named(path)
    assert ok
    np.testing.assert_array_equal(map_named(setup, named), x)
    # a failed stage is marked, and a changed build is refused by name
    write_named(path, setup, {"x": x, "success": False}, {}, "feasible")
    assert read_named(path)[1] is False
    other = SimpleNamespace(layout=Layout(("pelvis_tx", "knee_flexion_l", "hip_flexion_l"), 5, 0.5, aux))
    with pytest.raises(ValueError, match="knee_flexion"):
        map_named(other, read_named(path)[0])


def test_a_table_without_control_points_is_refused(tmp_path):
    from predyn.io.tables import write_table

    path = tmp_path / "x.parquet"
    write_table(path, {"dof": ["a"], "value": [1.0]}, {"value": "rad"}, {})
    with pytest.raises(InputError, match="P0"):
        read_named(path)


def _table(tmp_path):
    path = tmp_path / "anthro.yaml"
    path.write_text("source: test table\nmale:\n  5: {stature_m: 1.60, mass_kg: 60.0}\n  50: {stature_m: 1.75, mass_kg: 78.0}\n")
    return path


def test_percentile_body_reads_the_table_and_names_what_is_missing(tmp_path):
    from predyn.tasks.wholebody_study import percentile_body, point_overrides

    path = _table(tmp_path)
    body = percentile_body(path, "male", 5.0)
    assert (body["stature_m"], body["mass_kg"], body["sex"]) == (1.60, 60.0, "male") and "5th percentile" in body["source"]
    with pytest.raises(InputError, match="95"):
        percentile_body(path, "male", 95.0)
    with pytest.raises(InputError, match="female"):
        percentile_body(path, "female", 5.0)
    study = dict(STUDY, parameter="body_percentile", values=[5, 50], anthropometry=str(path))
    assert point_overrides(study, 50.0)["body"]["mass_kg"] == 78.0
    assert point_overrides(STUDY, 20.0) == {}
    with pytest.raises(InputError, match="anthropometry"):
        point_overrides({k: v for k, v in study.items() if k != "anthropometry"}, 5.0)


@pytest.mark.slow
def test_a_walking_case_for_another_body_has_its_mass_and_scaled_strength():
    """The whole-body model rebuilt for a body (mass from the segment tables sums to the
    body's), and the torque limits scaled by m h against the task's reference body."""
    from conftest import REPO
    from predyn.tasks.wholebody import build_wholebody_case, load_wholebody_task

    task = load_wholebody_task(REPO / "config" / "tasks" / "walking.yaml")
    ref = build_wholebody_case(task, "step", root=REPO)
    small = build_wholebody_case(task, "step", root=REPO, overrides={"body": {"stature_m": 1.60, "mass_kg": 60.0}})
    assert small.body.mass == pytest.approx(60.0, rel=1e-9) and ref.body.mass == pytest.approx(78.0, rel=1e-9)
    k = (60.0 * 1.60) / (78.0 * 1.75)
    lim = lambda s: s.params.pack()[s.params.slice("torque_limit")]  # noqa: E731
    np.testing.assert_allclose(lim(small), k * lim(ref), rtol=1e-12)


def test_workflow_start_input_chains_the_solution_tables():
    chain = dict(STUDY, warm_start="previous")
    assert start_input(chain, "backpack_lb=0") == {}
    assert start_input(chain, "backpack_lb=40") == {"start": "results/studies/walking_backpack/backpack_lb=20/solution_x.parquet"}
    assert start_input(STUDY, "backpack_lb=40") == {}
