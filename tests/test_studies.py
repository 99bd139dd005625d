"""Studies: expansion of grids and tables into cases and the parameter mapping."""

from __future__ import annotations

import pytest
import yaml

from predyn.errors import InputError
from predyn.studies import PARAMETERS, format_value, load_studies, nlp_parameters
from predyn.tasks import build_case, load_task

from conftest import REPO

LIFT = REPO / "config" / "tasks" / "arm2_lift.yaml"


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
