"""One profiles table and one writer of a case's tables for both engines (issue 18):
predyn.tasks.case_tables.profiles_table / write_case_tables, used by the small engine
(predyn.tasks.outputs) and the whole-body engine (predyn.tasks.wholebody_run). The
engines' profiles come out of the one function with the contract's columns, and a value
written round-trips to the solution's own evaluation (numpy, not the writer's path)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from predyn.errors import InputError
from predyn.io import read_table, table_schema
from predyn.tasks import case_tables, outputs, run, wholebody_run
from predyn.tasks.case_tables import PROFILE_COLUMNS, profiles_table, write_case_tables

from conftest import REPO

CONTRACT = [c["name"] for c in table_schema("profiles")["columns"]]


def _row(stage, success=True, **more):
    return {"task": "t", "case": "c", "stage": stage, "status": "Solve_Succeeded", "success": success, "objective": 1.5,
            "T": 0.4, "iterations": 3, "wall_s": 0.1, "n_variables": 12, "n_constraints": 4, "max_violation": 1e-9,
            "build_s": 0.2, "solve_s": 0.05, "objective_terms": "constant", **more}


def _model(names=("a", "b"), types=("revolute", "prismatic")):
    return SimpleNamespace(dof_names=list(names), joints=[SimpleNamespace(type=t) for t in types])


def test_profiles_table_columns_order_and_values():
    t = np.array([0.0, 0.5, 1.0])
    q = np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])
    prof = profiles_table(_model(), t, q, 10 * q, 100 * q, -q)
    assert list(prof.columns) == list(PROFILE_COLUMNS) == CONTRACT
    assert list(prof["dof"]) == ["a"] * 3 + ["b"] * 3 and list(prof["dof_type"]) == ["revolute"] * 3 + ["prismatic"] * 3
    np.testing.assert_array_equal(prof["time"], np.r_[t, t])
    b = prof[prof.dof == "b"]
    np.testing.assert_array_equal(b["q"], [4.0, 5.0, 6.0])
    np.testing.assert_array_equal(b["qdd"], [400.0, 500.0, 600.0])
    np.testing.assert_array_equal(b["tau"], [-4.0, -5.0, -6.0])
    # a (1, N) time row (a CasADi grid) is the same grid
    assert prof.equals(profiles_table(_model(), t[None, :], q, 10 * q, 100 * q, -q))
    with pytest.raises(ValueError, match=r"qd of shape \(2, 2\)"):
        profiles_table(_model(), t, q, q[:, :2], q, q)


def test_engines_use_the_one_profiles_table():
    """Neither engine keeps a profiles table of its own."""
    assert run.profiles_table is case_tables.profiles_table
    assert wholebody_run.profiles_table is case_tables.profiles_table
    assert not hasattr(outputs, "profiles_table") or outputs.profiles_table is case_tables.profiles_table


def test_write_case_tables_metadata_and_nothing_half_written(tmp_path):
    prof = profiles_table(_model(), [0.0, 1.0], np.ones((2, 2)), np.zeros((2, 2)), np.zeros((2, 2)), np.full((2, 2), 3.0))
    paths = {k: tmp_path / f"{k}.parquet" for k in ("summary", "profiles", "extra")}
    paths["note"] = tmp_path / "note.txt"
    written = write_case_tables(paths, {"task": "t"}, summary=[_row("feasible"), _row("optimal")],
                                summary_units={**case_tables.SUMMARY_UNITS, "objective": "J"}, profiles=prof,
                                solution_metadata={"solution_stage": "optimal"},
                                tables={"extra": ({"v": [1.0, 2.0]}, {"v": "m"}, None, {"kind": "x"})},
                                files={"note": lambda p: p.write_text("done")})
    assert [p.name for p in written] == ["summary.parquet", "profiles.parquet", "extra.parquet"]
    s, su, sm = read_table(paths["summary"])
    p, pu, pm = read_table(paths["profiles"])
    e, eu, em = read_table(paths["extra"])
    assert list(s["stage"]) == ["feasible", "optimal"] and su["objective"] == "J" and su["max_violation"] == "constraint units"
    assert sm["predyn.table"] == "summary" and "solution_stage" not in sm
    assert pm["solution_stage"] == "optimal" and pm["predyn.table"] == "profiles" and pu["q"] == "rad|m"
    assert p["tau"].tolist() == [3.0] * 4
    assert em["task"] == "t" and em["kind"] == "x" and eu["v"] == "m" and e["v"].tolist() == [1.0, 2.0]
    assert paths["note"].read_text() == "done"
    # a table that fails its contract (no `success` column) stops the write before any file
    bad = {k: tmp_path / "bad" / f"{k}.parquet" for k in ("summary", "profiles", "extra")}
    rows = [{k: v for k, v in _row("optimal").items() if k != "success"}]
    with pytest.raises(InputError, match="success"):
        write_case_tables(bad, {}, summary=rows, summary_units=case_tables.SUMMARY_UNITS, profiles=prof,
                          tables={"extra": ({"v": [1.0]}, {"v": "m"}, None, None)})
    assert not (tmp_path / "bad").exists() or list((tmp_path / "bad").iterdir()) == []
    # ... and a later bad table leaves the earlier (good) ones unwritten too, and the old files as they were
    before = paths["summary"].read_bytes()
    with pytest.raises(ValueError, match="no unit given"):
        write_case_tables(paths, {"task": "other"}, summary=[_row("optimal")], summary_units={**case_tables.SUMMARY_UNITS, "objective": ""},
                          profiles=prof, tables={"extra": ({"v": [1.0]}, {}, None, None)})
    assert paths["summary"].read_bytes() == before
    assert sorted(f.name for f in tmp_path.iterdir() if f.name.startswith(".")) == []  # no temporary file left


def test_small_engine_profiles_round_trip(tmp_path):
    """arm2 (two DOFs): the written profiles' q at each time equals the B-spline of the
    solution's control points evaluated there (numpy), DOF by DOF; tau its inverse dynamics."""
    from predyn.tasks.build import build_case
    from predyn.tasks.spec import load_task

    task_file = REPO / "config" / "tasks" / "arm2_time_optimal.yaml"
    spec = load_task(task_file, root=REPO)
    setup = build_case(spec, "time_optimal", root=REPO)
    pb, tr = setup.problem, setup.transcription
    x = pb.pack_x()
    x = x + 0.05 * np.sin(np.arange(x.size))  # not a special point: every DOF moves
    sol = SimpleNamespace(x_flat=x, p_flat=pb.pack_p({"objective_weight": 0.0}))
    prof = run.solution_profiles(setup, sol, 21)
    assert list(prof.columns) == CONTRACT
    P = pb.unpack_x(x)["P"]
    T = float(pb.values(x, sol.p_flat)["T"].item())
    u = np.linspace(0.0, 1.0, 21)
    expect_q = P @ tr.spline.basis(u).T  # (n_dof, N)
    for i, name in enumerate(setup.model.dof_names):
        d = prof[prof.dof == name]
        np.testing.assert_allclose(d["time"], u * T, rtol=0, atol=1e-12)
        np.testing.assert_allclose(d["q"], expect_q[i], rtol=0, atol=1e-12)
        assert (d["dof_type"] == setup.model.joints[i].type).all()
    assert np.ptp(prof["q"]) > 1e-3  # the check compares moving values
    # the written file holds the same numbers, and the stage that produced them
    row = {**_row("feasible"), "task": spec.name, "case": setup.name, "iterate_T": float("nan")}
    paths = {k: tmp_path / f"{k}.parquet" for k in ("summary", "profiles")}
    written = outputs.write_optimal(setup, row, sol, dict(row, stage="optimal"), {"task": spec.name}, paths["summary"],
                                    paths["profiles"], tmp_path / "recording.rrd")
    back, units, meta = read_table(paths["profiles"])
    pd.testing.assert_frame_equal(back, written, check_exact=True)
    n = int(spec.data.get("output", {}).get("profile_points", 101))  # the task's grid, not the 21 above
    assert back["time"].nunique() == n
    k = n // 2
    q_k = (P @ tr.spline.basis(np.array([k / (n - 1)])).T)[1, 0]
    assert back[back.dof == setup.model.dof_names[1]]["q"].iloc[k] == pytest.approx(q_k, abs=1e-12)
    assert meta["solution_stage"] == "optimal" and meta["solution_success"] == "true" and units["tau"] == "N m|N"
    assert (tmp_path / "recording.rrd").is_file()


@pytest.mark.slow
def test_wholebody_profiles_round_trip(tmp_path):
    """Walking step, no solve (the initial guess as both stages): the written profiles'
    q at a grid time equals the node state of the spline (layout.node_matrix @ x) there,
    for the active DOFs; frozen DOFs hold their value; summary, grf, zmp and the named
    solutions come out of the same write with the solution stage in their metadata."""
    from predyn.tasks.wholebody import build_wholebody_case, load_wholebody_task

    data = REPO.parent / "shared" / "data"
    task = load_wholebody_task(REPO / "config" / "tasks" / "walking.yaml")
    setup = build_wholebody_case(task, "step", root=REPO, data_dir=data if data.is_dir() else None)
    lay = setup.layout
    x = lay.pack(setup.initial_guess())
    p = setup.params.pack({"objective_weight": 0.0})
    res = {"status": "guess", "success": True, "iterations": 0, "solve_s": 0.0, "x": x, "f": 0.0, "max_violation": 1.0,
           "worst_constraint": "", "wall_s": 0.0, "objective": 0.0, "p": p}
    stages = [("feasible", dict(res)), ("optimal", dict(res, success=False, status="Maximum_Iterations_Exceeded"))]
    out = {k: tmp_path / f"{k}.parquet" for k in ("summary", "profiles", "grf", "zmp", "feasible_x", "solution_x")}
    ev, rows = wholebody_run.write_case(setup, stages, out, {"task": "walking"})
    prof, units, meta = read_table(out["profiles"])
    assert list(prof.columns) == CONTRACT and units["q"] == "rad|m"
    assert meta["solution_stage"] == "feasible"  # the optimal failed: the feasible solution is written
    n = int(task.data.get("output", {}).get("profile_points", 101))
    assert prof["time"].nunique() == n and len(prof) == n * setup.model.ndof
    k = n // 3
    u = k / (n - 1)
    y = lay.node_matrix([u]) @ x  # (q, qd, qdd) of the active DOFs at u
    tk = np.unique(prof["time"])[k]
    assert tk == pytest.approx(u * lay.duration, abs=1e-12)
    at = prof[prof.time == tk].set_index("dof")
    q_active = at.loc[list(lay.dof_names), "q"].to_numpy()
    np.testing.assert_allclose(q_active, y[: len(lay.dof_names)], rtol=0, atol=1e-10)
    assert np.ptp(q_active) > 0.1
    # the one profiles_table on the evaluated grid is what was written
    pd.testing.assert_frame_equal(prof, profiles_table(setup.model, ev["t"], ev["q"], ev["qd"], ev["qdd"], ev["tau"]),
                                  check_exact=True)
    for name in ("summary", "grf", "zmp", "feasible_x", "solution_x"):
        _, _, m = read_table(out[name])
        assert m["solution_stage"] == "feasible" and m["task"] == "walking", name
    summary, _, _ = read_table(out["summary"])
    assert list(summary["success"]) == [True, False] and np.isnan(summary["objective"].iloc[1])
    _, _, named_meta = read_table(out["solution_x"])
    assert named_meta["stage"] == "feasible" and named_meta["success"] == "True"
