"""Studies: expansion of grids and tables into cases, parameter mapping, and the compiled
NLP cache (identical solutions, sharing by problem shape, concurrency, damage)."""

from __future__ import annotations

import fcntl
import json
import shutil

import numpy as np
import pytest
import yaml

from predyn.errors import InputError
from predyn.predict.cache import find_compiler, nlp_cache
from predyn.studies import PARAMETERS, format_value, load_studies, nlp_parameters
from predyn.tasks import build_case, load_task
from predyn.tasks.run import run_feasible, run_optimal

from conftest import REPO

LIFT = REPO / "config" / "tasks" / "arm2_lift.yaml"
# a quick build of the lift; on the MX build: the compiled-NLP cache (predict.cache) is its
SMALL = {"transcription": {"control_points": 8, "engine": "mx"}}
HAVE_TCC = find_compiler("auto") is not None
needs_tcc = pytest.mark.skipif(not HAVE_TCC, reason="no tcc on PATH: the compiled NLP cache needs it (apt-get install tcc)")


def demo_section():
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    return cfg["studies"]


# -- expansion ---------------------------------------------------------------------------
def test_default_config_declares_the_demonstration_study():
    studies = load_studies(demo_section(), root=REPO)
    demo = studies["arm2_lift_demo"]
    assert demo.parameters == ("load_N", "torque_limit_Nm")
    assert [c.path for c in demo.cases] == [
        f"load_N={a}/torque_limit_Nm={b}" for a in (0, 10, 20) for b in (8, 12)
    ]
    assert demo.kinds() == {"load_N": "nlp", "torque_limit_Nm": "nlp"}
    assert demo.dtype("load_N") == "integer"


def test_values_in_paths():
    assert format_value(10) == "10" and format_value(10.0) == "10" and format_value(7.5) == "7.5"
    assert format_value(0.1) == "0.1" and format_value("p50") == "p50"


def test_table_file(tmp_path):
    (tmp_path / "t.csv").write_text("# a comment\nload_N,torque_limit_Nm\n0,8\n12.5,10\n")
    section = {"run": [{"name": "t", "task": str(LIFT), "case": "lift", "table": str(tmp_path / "t.csv")}]}
    s = load_studies(section)["t"]
    assert [c.path for c in s.cases] == ["load_N=0/torque_limit_Nm=8", "load_N=12.5/torque_limit_Nm=10"]
    assert s.dtype("load_N") == "number" and s.dtype("torque_limit_Nm") == "integer"


@pytest.mark.parametrize(
    "text, field",
    [
        ("load_N,mass_kg\n0,70\n", "header (line 1), column mass_kg"),  # unknown parameter
        ("load_N\n0\n0\n", "line 3 (file lines from 1, header = line 1)"),  # repeated case
        ("load_N,torque_limit_Nm\n0,\n", "line 2, column torque_limit_Nm (file lines from 1, header = line 1)"),  # empty cell
        ("control_points\n8.5\n", "line 2, column control_points (file lines from 1, header = line 1)"),  # not an integer
        # issue 9: file lines, comments counted (the header is then line 2), one numbering
        ("# note\nload_N\n1\n# skip\n1\n", "line 5 (file lines from 1, header = line 2)"),
    ],
)
def test_bad_table_names_file_and_field(tmp_path, text, field):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    section = {"run": [{"name": "t", "task": str(LIFT), "case": "lift", "table": str(path)}]}
    with pytest.raises(InputError) as err:
        load_studies(section)
    assert str(path) in str(err.value) and f"'{field}'" in str(err.value)


def test_missing_table_and_unknown_case(tmp_path):
    with pytest.raises(InputError, match="no.csv"):
        load_studies({"run": [{"name": "t", "task": str(LIFT), "case": "lift", "table": str(tmp_path / "no.csv")}]})
    with pytest.raises(InputError, match="arm2_lift.yaml.*cases"):
        load_studies({"run": [{"name": "t", "task": str(LIFT), "case": "nope", "grid": {"load_N": [1]}}]})


def test_schema_rejects_bad_study_config():
    from snakemake.exceptions import WorkflowError
    from snakemake.utils import validate

    schema = str(REPO / "workflow" / "schemas" / "studies.schema.yaml")
    good = demo_section()
    validate(dict(good), schema)
    for bad in (
        {"run": [{"name": "x", "task": "t.yaml", "case": "c", "grid": {"torque_limit_Nm": [-1]}}]},
        {"run": [{"name": "x", "task": "t.yaml", "case": "c", "grid": {"mass_kg": [70]}}]},
        {"run": [{"name": "_x", "task": "t.yaml", "case": "c", "grid": {"load_N": [1]}}]},
        {"run": [{"name": "x", "task": "t.yaml", "case": "c"}]},  # neither grid nor table
    ):
        with pytest.raises(WorkflowError):
            validate(bad, schema)


def test_parameters_map_to_nlp_values_and_overrides():
    s = load_studies({"run": [{"name": "t", "task": str(LIFT), "case": "lift",
                               "grid": {"load_N": [15], "torque_limit_Nm": [9], "control_points": [8]}}]})["t"]
    p = s.cases[0].as_params(s)
    assert p["overrides"] == {"torque_limits": 9.0, "transcription": {"control_points": 8}}
    setup = build_case(load_task(LIFT), "lift", root=REPO, overrides=p["overrides"])
    nlp = nlp_parameters(p["values"], setup, p["options"])
    assert nlp == {"load:hand_load": [0.0, -15.0, 0.0], "torque_lower": [-9.0, -9.0], "torque_upper": [9.0, 9.0]}
    setup.problem.pack_p(nlp)  # every name is an NLP parameter of the problem
    assert {PARAMETERS[k].kind for k in ("load_N", "torque_limit_Nm")} == {"nlp"}
    assert PARAMETERS["control_points"].kind == "structural"


# -- the compiled NLP cache --------------------------------------------------------------
def solve_both(setup, params):
    s1, r1 = run_feasible(setup, params)
    s2, r2 = run_optimal(setup, s1.x_flat, r1["success"], r1["status"], params)
    return s1, r1, s2, r2


def lift_setup(cache=None, overrides=SMALL):
    with nlp_cache(cache):
        return build_case(load_task(LIFT), "lift", root=REPO, overrides=overrides)


PARAMS = [
    {"load:hand_load": [0.0, -20.0, 0.0], "torque_lower": [-8.0, -8.0], "torque_upper": [8.0, 8.0]},
    {"load:hand_load": [0.0, 0.0, 0.0], "torque_lower": [-12.0, -12.0], "torque_upper": [12.0, 12.0]},
]


def test_problem_without_cache_is_unchanged(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    setup = lift_setup(None)
    assert setup.problem.cache_info is None
    assert not (tmp_path / ".cache").exists()


@pytest.mark.slow
@needs_tcc
def test_cached_solver_gives_identical_solutions_and_is_shared(tmp_path):
    cache = tmp_path / "cache"
    ref = [solve_both(lift_setup(None, dict(SMALL, torque_limits=abs(p["torque_upper"][0]))), p) for p in PARAMS]
    first = lift_setup(cache, dict(SMALL, torque_limits=8.0))
    assert first.problem.cache_info["cache"] == "miss"
    for k, p in enumerate(PARAMS):
        setup = first if k == 0 else lift_setup(cache, dict(SMALL, torque_limits=abs(p["torque_upper"][0])))
        if k:
            assert setup.problem.cache_info["cache"] == "hit"
            assert setup.problem.build_s < 0.5 * first.problem.build_s
        got = solve_both(setup, p)
        for a, b in zip((ref[k][0], ref[k][2]), (got[0], got[2])):
            assert a.status == b.status and a.iterations == b.iterations
            np.testing.assert_array_equal(a.x_flat, b.x_flat)  # bit for bit
            assert a.objective == b.objective and a.max_violation == b.max_violation
    # NLP-parameter cases (load, torque limits) share one entry; a structural change does not
    assert len([d for d in cache.iterdir() if d.is_dir() and not d.name.startswith(".")]) == 1
    other = lift_setup(cache, {"transcription": {"control_points": 9, "engine": "mx"}})
    assert other.problem.cache_info["cache"] == "miss"
    assert other.problem.cache_info["key"] != first.problem.cache_info["key"]


@pytest.mark.slow
@needs_tcc
def test_cache_busy_lock_and_damaged_entry(tmp_path):
    cache = tmp_path / "cache"
    first = lift_setup(cache)
    info = first.problem.cache_info
    entry = cache / info["key"]
    # another process holds the build lock: build in memory, do not wait, same answer
    shutil.rmtree(entry)
    with open(cache / f"{info['key']}.lock", "a+") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        import multiprocessing as mp

        ctx = mp.get_context("spawn")
        with ctx.Pool(1) as pool:
            state = pool.apply(_cache_state_in_child, (str(cache),))
    assert state == "busy"
    assert not entry.exists()
    # a damaged entry is rebuilt
    again = lift_setup(cache)
    assert again.problem.cache_info["cache"] == "miss" and entry.is_dir()
    (entry / "meta.json").write_text(json.dumps({"key": "something else"}))
    rebuilt = lift_setup(cache)
    assert rebuilt.problem.cache_info["cache"] == "miss"
    assert lift_setup(cache).problem.cache_info["cache"] == "hit"
    (entry / "nlp.so").write_bytes(b"not a library")  # truncated
    assert lift_setup(cache).problem.cache_info["cache"] == "miss"
    s_ref = solve_both(lift_setup(None), PARAMS[0])
    s_new = solve_both(lift_setup(cache), PARAMS[0])
    np.testing.assert_array_equal(s_ref[2].x_flat, s_new[2].x_flat)


def _cache_state_in_child(cache):
    return lift_setup(cache).problem.cache_info["cache"]


def test_no_compiler_means_no_cache(tmp_path):
    with nlp_cache(tmp_path / "c", compiler="no-such-compiler-predyn"):
        setup = build_case(load_task(LIFT), "lift", root=REPO, overrides=SMALL)
    assert setup.problem.cache_info["cache"] == "off"
    assert setup.problem.solver is not None
