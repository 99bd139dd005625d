"""Bad input (issue 20 sec. 3): a name that matches nothing, a value out of range, a file
cut short: each is an InputError when the file is read (never a silent default, a solve or
a traceback), one line naming the file, the field, what was expected and what was found.

Every test builds its bad file in tmp_path from a shipped one and stops at parse time.
"""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from predyn.errors import InputError

REPO = Path(__file__).resolve().parents[1]
WALKING = REPO / "config" / "tasks" / "walking.yaml"
LIFTING = REPO / "config" / "tasks" / "lifting.yaml"
MODEL = REPO / "config" / "models" / "wholebody.yaml"


def _task(src):
    data = yaml.safe_load(src.read_text())
    data["model"] = str(MODEL)  # the tmp copy finds the shipped model
    return data


def _write(tmp_path, data, name="task.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _term(data, kind, **match):
    for k, t in enumerate(data["terms"]):
        if t["type"] == kind and all(t.get(a) == b for a, b in match.items()):
            return k, t
    raise LookupError(kind)


def _error(fn, *args, **kw):
    with pytest.raises(InputError) as exc:
        fn(*args, **kw)
    msg = str(exc.value)
    assert "\n" not in msg, msg
    return exc.value, msg


def _walking_error(tmp_path, data):
    from predyn.tasks.wholebody import load_wholebody_task

    path = _write(tmp_path, data)
    err, msg = _error(load_wholebody_task, path)
    assert msg.startswith(f"{path}: field '"), msg
    return err, msg


# -- names that match nothing -----------------------------------------------------------
def test_torque_limit_pattern_matching_no_dof(tmp_path):
    data = _task(WALKING)
    tl = data["torque_limits_Nm"]
    data["torque_limits_Nm"] = {("knee_flex_*" if k == "knee_flexion_*" else k): v for k, v in tl.items()}
    err, msg = _walking_error(tmp_path, data)
    assert err.field == "torque_limits_Nm.knee_flex_*"
    assert "matching at least one DOF" in msg and "'knee_flex_*'" in msg


def test_freeze_pattern_matching_no_dof(tmp_path):
    data = _task(WALKING)
    data["freeze"][0] = "wrsit_*"
    err, msg = _walking_error(tmp_path, data)
    assert err.field == "freeze.0"
    assert "matching at least one DOF" in msg and "'wrsit_*'" in msg


def test_symmetry_negate_pattern_matching_no_dof(tmp_path):
    data = _task(WALKING)
    k = data["symmetry"]["negate"].index("pelvis_list")
    data["symmetry"]["negate"][k] = "pelvis_lst"
    err, msg = _walking_error(tmp_path, data)
    assert err.field == f"symmetry.negate.{k}"
    assert "matching at least one DOF" in msg and "pelvis_list" in msg  # the close name


def test_initial_ramp_pattern_matching_no_dof(tmp_path):
    data = _task(WALKING)
    data["initial"]["ramp"]["hip_flex_l"] = data["initial"]["ramp"].pop("hip_flexion_l")
    err, msg = _walking_error(tmp_path, data)
    assert err.field == "initial.ramp.hip_flex_l" and "matching at least one DOF" in msg


def test_term_phase_that_does_not_exist(tmp_path):
    data = _task(WALKING)
    k, t = _term(data, "zmp_support")
    t["phases"] = ["double_suport"]
    err, msg = _walking_error(tmp_path, data)
    assert err.field == f"terms.{k}.phases.0"
    assert "a phase of the task (double_support, rear_foot, fore_foot)" in msg and "'double_suport'" in msg


def _phase_entry(data, name):
    k = next(i for i, ph in enumerate(data["gait"]["phases"]) if ph["name"] == name)
    return k, data["gait"]["phases"][k]


def test_contact_group_without_side_suffix(tmp_path):
    data = _task(WALKING)
    data["contact_groups"]["toe"] = data["contact_groups"].pop("toe_r")
    k, ph = _phase_entry(data, "double_support")
    ds = ph["contacts"]
    ds[ds.index("toe_r")] = "toe"
    err, msg = _walking_error(tmp_path, data)
    assert err.field == f"gait.phases.{k}.contacts.{ds.index('toe')}"
    assert "ending in _l or _r" in msg and "'toe'" in msg


def test_contact_group_not_defined(tmp_path):
    data = _task(WALKING)
    k, ph = _phase_entry(data, "rear_foot")
    ph["contacts"] = ["heal_l", "ball_l"]
    err, msg = _walking_error(tmp_path, data)
    assert err.field == f"gait.phases.{k}.contacts.0"
    assert "a contact group of contact_groups" in msg and "'heal_l'" in msg


def test_first_phase_without_contact(tmp_path):
    data = _task(WALKING)
    data["gait"]["phases"][0]["contacts"] = []
    err, msg = _walking_error(tmp_path, data)
    assert err.field == "gait.phases.0.contacts"
    assert "the first phase in contact" in msg


def test_phase_durations_that_do_not_sum_to_one(tmp_path):
    data = _task(WALKING)
    data["gait"]["phases"][1]["duration"] = 0.5
    err, msg = _walking_error(tmp_path, data)
    assert err.field == "gait.phases" and "sum to 1" in msg and "1.1" in msg


def test_phase_name_used_twice(tmp_path):
    data = _task(WALKING)
    data["gait"]["phases"][2]["name"] = data["gait"]["phases"][1]["name"]
    err, msg = _walking_error(tmp_path, data)
    assert err.field == "gait.phases.2.name" and "not used by an earlier phase" in msg


def test_contact_point_not_on_the_model(tmp_path):
    data = _task(WALKING)
    data["contact_groups"]["heel_l"] = ["heel_med_l", "heel_lateral_l"]
    err, msg = _walking_error(tmp_path, data)
    assert err.field == "contact_groups.heel_l.1"
    assert "a contact point of model" in msg and "'heel_lateral_l'" in msg and "heel_lat_l" in msg


def test_term_point_not_on_the_model(tmp_path):
    data = _task(WALKING)
    k, t = _term(data, "self_avoidance")
    t["pairs"][0]["a"] = "wrist_right"
    err, msg = _walking_error(tmp_path, data)
    assert err.field == f"terms.{k}.pairs.0.a"
    assert "a point of model" in msg and "'wrist_right'" in msg


@pytest.mark.parametrize("at", [1.5, -0.1, "midswing"])
def test_endpoint_time_out_of_range_or_unknown(tmp_path, at):
    data = _task(WALKING)
    k, t = _term(data, "dof_value")
    t["at"] = at
    err, msg = _walking_error(tmp_path, data)
    assert err.field == f"terms.{k}.at"
    assert "a time in [0, 1] of T or one of start, end, mid_swing" in msg and repr(at) in msg


def test_trailing_heel_away_from_a_heel_strike(tmp_path):
    data = _task(WALKING)
    k, t = _term(data, "foot_clearance")
    t["points"] = "trailing_heel"
    err, msg = _walking_error(tmp_path, data)
    assert err.field == f"terms.{k}.points"
    assert "trailing_heel names the foot on the ground at a walking task's at: heel_strike" in msg


def test_point_tolerance_of_a_point_not_on_the_model(tmp_path):
    data = _task(WALKING)
    k, t = _term(data, "point_position")
    t["point_tolerance_m"] = {"ball_medial_r": 0.005}
    err, msg = _walking_error(tmp_path, data)
    assert err.field == f"terms.{k}.point_tolerance_m.ball_medial_r"
    assert "a point of model" in msg and "'ball_medial_r'" in msg


def test_unknown_ipopt_option(tmp_path):
    data = _task(WALKING)
    data["ipopt"]["max_itr"] = 10
    err, msg = _walking_error(tmp_path, data)
    assert err.field == "ipopt.max_itr"
    assert "an IPOPT option name" in msg and "'max_itr'" in msg


def test_unknown_ipopt_option_of_a_case(tmp_path):
    data = _task(WALKING)
    data["cases"][1]["ipopt_optimal"] = {"mu_init": "small"}
    err, msg = _walking_error(tmp_path, data)
    assert err.field == "cases.1.ipopt_optimal.mu_init"
    assert "IPOPT option mu_init" in msg and "'small'" in msg


def test_missing_model_file(tmp_path):
    data = _task(WALKING)
    data["model"] = "config/models/no_such_model.yaml"
    err, msg = _walking_error(tmp_path, data)
    assert err.field == "model"
    assert "a skeleton file" in msg and "exists" in msg and "no_such_model.yaml" in msg


def test_lifting_foot_point_not_on_the_model(tmp_path):
    from predyn.tasks.lifting import load_lifting_task

    data = _task(LIFTING)
    data["feet"]["points"][0] = "heel_medial_r"
    path = _write(tmp_path, data)
    err, msg = _error(load_lifting_task, path)
    assert err.field == "feet.points.0"
    assert msg.startswith(f"{path}: field 'feet.points.0'") and "a contact point of model" in msg


def test_lifting_term_phase_that_does_not_exist(tmp_path):
    from predyn.tasks.lifting import load_lifting_task

    data = _task(LIFTING)
    k, t = _term(data, "zmp_support", mode="path")
    t["phases"] = ["double_support"]
    path = _write(tmp_path, data)
    err, msg = _error(load_lifting_task, path)
    assert err.field == f"terms.{k}.phases.0" and "a phase of the task (stance)" in msg


# -- YAML: duplicate keys, non-finite numbers -------------------------------------------
def test_yaml_duplicate_key(tmp_path):
    from predyn.tasks.wholebody import load_wholebody_task

    text = WALKING.read_text().replace("  speed_m_s: 1.2\n", "  speed_m_s: 1.2\n  speed_m_s: 1.4\n", 1)
    text = text.replace("model: config/models/wholebody.yaml", f"model: {MODEL}")
    path = tmp_path / "walking.yaml"
    path.write_text(text)
    line = text.splitlines().index("  speed_m_s: 1.4") + 1
    err, msg = _error(load_wholebody_task, path)
    assert err.field == "gait.speed_m_s"
    assert msg == f"{path}: field 'gait.speed_m_s': expected a key given once per mapping (given again on line {line})"


@pytest.mark.parametrize("value", [".nan", ".inf", "-.inf"])
def test_yaml_non_finite_number(tmp_path, value):
    from predyn.tasks.wholebody import load_wholebody_task

    text = WALKING.read_text().replace("  speed_m_s: 1.2\n", f"  speed_m_s: {value}\n", 1)
    path = tmp_path / "walking.yaml"
    path.write_text(text)
    err, msg = _error(load_wholebody_task, path)
    assert err.field == "gait.speed_m_s"
    assert "expected a finite number (no .nan or .inf)" in msg and ("nan" in msg or "inf" in msg)


def test_yaml_strict_in_every_reader(tmp_path):
    """The model file, read by its own loader, rejects a duplicate key too."""
    from predyn.model import load_model

    text = MODEL.read_text()
    first = next(ln for ln in text.splitlines() if ln.startswith("name:"))
    path = tmp_path / "model.yaml"
    path.write_text(text.replace(first, f"{first}\n{first}", 1))
    err, msg = _error(load_model, path)
    assert err.field == "name" and "a key given once per mapping" in msg


# -- task names across task files -------------------------------------------------------
def test_two_wholebody_task_files_with_one_task_name(tmp_path):
    from predyn.tasks.spec import check_task_folders
    from predyn.tasks.wholebody import load_wholebody_task

    a = _write(tmp_path, _task(WALKING), "walking_a.yaml")
    b = _write(tmp_path, _task(WALKING), "walking_b.yaml")
    specs = {str(a): load_wholebody_task(a), str(b): load_wholebody_task(b)}
    err, msg = _error(check_task_folders, {}, specs, {})
    assert err.file == str(b) and err.field == "task"
    assert f"(it is also {a}: field 'task')" in msg and "'walking'" in msg


def test_wholebody_and_predict_task_writing_one_folder(tmp_path):
    from predyn.tasks.spec import check_task_folders, load_tasks
    from predyn.tasks.wholebody import load_wholebody_task

    predict = load_tasks([str(REPO / "config" / "tasks" / "arm2_lift.yaml")], root=REPO)
    data = _task(WALKING)
    data["task"] = "arm2"  # the folder of config/tasks/arm2_lift.yaml
    wb = _write(tmp_path, data)
    err, msg = _error(check_task_folders, predict, {str(wb): load_wholebody_task(wb)}, {})
    assert err.file == str(wb) and err.field == "task"
    assert "arm2_lift.yaml: field 'task')" in msg and "results/predict/<task>/" in msg


# -- studies: values pass the schema of the task field they set; errors name the study file
STUDIES_WALKING = REPO / "config" / "studies_walking.yaml"


def _walking_studies():
    return yaml.safe_load(STUDIES_WALKING.read_text())["wholebody_studies"]


@pytest.mark.parametrize("name, value, text", [
    ("walking_backpack", -10, "loads.0.mass_lb: -10 is less than the minimum of 0"),
    ("walking_knee_brace", -20, "the upper limit of knee_flexion_r/l (deg), above their lower limit"),
    ("walking_body_size", 150, "150 is greater than or equal to the maximum of 100"),
    ("walking_body_size", 42, "a percentile of config/anthropometry/us_adults_proportional.yaml"),
])
def test_wholebody_study_value_outside_the_task_field_schema(monkeypatch, name, value, text):
    from predyn.tasks.wholebody_study import check_studies

    monkeypatch.chdir(REPO)
    studies = _walking_studies()
    k = [s["name"] for s in studies].index(name)
    studies[k]["values"].append(value)
    err, msg = _error(check_studies, studies, "config/studies_walking.yaml")
    assert err.file == "config/studies_walking.yaml"
    assert err.field == f"wholebody_studies.{k}.values.{len(studies[k]['values']) - 1}"
    assert "a value of the field it sets" in msg or "a percentile of" in msg
    assert text in msg and msg.endswith(f"got {value!r}")


def test_wholebody_study_case_not_in_the_task(monkeypatch):
    from predyn.tasks.wholebody_study import check_studies

    monkeypatch.chdir(REPO)
    studies = _walking_studies()
    studies[0]["case"] = "stpe"
    err, msg = _error(check_studies, studies, "config/studies_walking.yaml")
    assert err.field == "wholebody_studies.0.case" and "a case of config/tasks/walking.yaml" in msg


def test_study_errors_name_the_config_file_that_gives_the_section(tmp_path):
    from predyn.schemas.checks import config_source

    extra = tmp_path / "studies.yaml"
    extra.write_text(STUDIES_WALKING.read_text())
    files = [str(REPO / "config" / "config.yaml"), str(extra)]
    assert config_source("wholebody_studies", files) == str(extra)
    assert config_source("predict", files) == files[0]
    extra.write_text(STUDIES_WALKING.read_text() + "wholebody_studies: []\n")
    err, msg = _error(config_source, "predict", files)
    assert err.file == str(extra) and err.field == "wholebody_studies" and "a key given once per mapping" in msg


def test_predict_study_value_outside_the_task_field_schema():
    from predyn.studies import load_studies

    section = {"run": [{"name": "s", "task": "config/tasks/arm2_lift.yaml", "case": "lift",
                        "grid": {"load_N": [0, 10], "control_points": [3]}}]}
    err, msg = _error(load_studies, section, root=REPO, source="config/my_studies.yaml")
    assert err.file == "config/my_studies.yaml" and err.field == "studies.run.0.grid.control_points"
    assert "transcription.control_points: 3 is less than the minimum of 4" in msg
    section["run"][0]["grid"] = {"torque_limit_Nm": [-5]}
    err, msg = _error(load_studies, section, root=REPO, source="config/my_studies.yaml")
    assert err.field == "studies.run.0.grid.torque_limit_Nm" and "torque_limits" in msg and "got -5" in msg


def test_config_files_in_the_order_snakemake_applies_them():
    """workflow.configfiles lists the --configfile files before the Snakefile's configfile:
    (appended when the Snakefile is parsed), although the command line's override it."""
    from types import SimpleNamespace

    from predyn.workflow_support import config_files

    extra = "studies_mine.yaml"
    wf = SimpleNamespace(configfiles=[extra, "config/config.yaml"], overwrite_configfiles=[extra])
    assert config_files(wf) == ["config/config.yaml", extra]
    wf = SimpleNamespace(configfiles=["config/config.yaml"], overwrite_configfiles=[])
    assert config_files(wf) == ["config/config.yaml"]


def test_predict_study_errors_name_the_study_config_file_over_config_yaml(tmp_path):
    """config/config.yaml has a studies section too: the --configfile that gives one wins."""
    from predyn.schemas.checks import config_source

    extra = tmp_path / "my_studies.yaml"
    extra.write_text("studies:\n  run: []\n")
    files = [str(REPO / "config" / "config.yaml"), str(extra)]
    assert config_source("studies", files) == str(extra)
    assert config_source("studies", files[:1]) == files[0]


@pytest.mark.slow
@pytest.mark.parametrize("grid, field, text", [
    ("control_points: [3]", "studies.run.0.grid.control_points.0", "3 is less than the minimum of 4"),
    ("torque_limit_Nm: [-5]", "studies.run.0.grid.torque_limit_Nm.0", "-5 is less than or equal to the minimum of 0"),
])
def test_predict_study_value_in_a_separate_config_file_names_that_file(tmp_path, grid, field, text):
    """tools/run.sh --configfile my_studies.yaml: a bad predict-study value stops the dry run
    at parse time naming my_studies.yaml, not config/config.yaml (workflow/rules/studies.smk)."""
    import subprocess
    import sys

    extra = tmp_path / "my_studies.yaml"
    extra.write_text("studies:\n  run:\n    - name: bad_demo\n      task: config/tasks/arm2_lift.yaml\n"
                     f"      case: lift\n      grid:\n        load_N: [0, 10]\n        {grid}\n")
    r = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--configfile", str(extra)], cwd=REPO,
                       capture_output=True, text=True)
    out = r.stdout + r.stderr
    assert r.returncode != 0
    assert f"{extra}: field '{field}': expected {text}" in out, out[-3000:]
    assert "config/config.yaml: field 'studies" not in out


# -- motion capture: a TRC cut mid-line, a force clock that does not match the markers' ---
def _markers(n=50, rate=50.0, k=6):
    import numpy as np

    t = np.arange(n) / rate
    rng = np.random.default_rng(3)
    base = rng.uniform(-0.5, 0.5, (k, 3)) + [0.0, 1.0, 0.0]
    return t, {f"m{i}": base[i] + 0.01 * np.sin(t)[:, None] for i in range(k)}


def test_trc_cut_in_the_middle_of_its_last_line(tmp_path):
    from predyn.mocap.readers import read_trc
    from predyn.mocap.writers import write_trc

    t, markers = _markers()
    path = write_trc(tmp_path / "walk.trc", markers, time=t)
    text = path.read_text()
    last = text.rstrip("\n").split("\n")[-1]
    cut = "\t".join(last.split("\t")[: 2 + 3 * 2 + 1])  # 2 whole markers and one coordinate
    path.write_text(text.rstrip("\n")[: -len(last)] + cut[:-2])
    line = len(text.rstrip("\n").split("\n"))
    err, msg = _error(read_trc, path)
    assert err.file == str(path) and err.field == f"line {line}"
    assert "a complete last frame of 20 fields" in msg and "ends in the middle of this line" in msg and "9 fields" in msg


def test_trc_row_with_a_marker_cut_between_its_coordinates(tmp_path):
    from predyn.mocap.readers import read_trc
    from predyn.mocap.writers import write_trc

    t, markers = _markers()
    path = write_trc(tmp_path / "walk.trc", markers, time=t)
    lines = path.read_text().split("\n")
    lines[10] = "\t".join(lines[10].split("\t")[:7])  # Frame#, Time, one marker and 2 of 3
    path.write_text("\n".join(lines))
    err, msg = _error(read_trc, path)
    assert err.field == "line 11" and "whole X Y Z triplets" in msg and "7 fields" in msg


def test_force_clock_twice_as_long_as_the_markers(tmp_path):
    import numpy as np

    from predyn.mocap.readers import read_force_csv, read_trc
    from predyn.mocap.trials import _check_clocks
    from predyn.mocap.writers import write_trc

    t, markers = _markers(n=126, rate=50.0)  # 2.5 s
    trial = read_trc(write_trc(tmp_path / "walk.trc", markers, time=t))
    n = 2 * 250 + 1  # 5.0 s at 100 Hz: a file written at twice the rate it declares
    tf = np.arange(n) / 100.0
    forces = np.column_stack([tf, np.zeros(n), np.full(n, 700.0), np.zeros(n), np.zeros((n, 3))])
    csv = tmp_path / "grf.csv"
    np.savetxt(csv, forces, delimiter=",")
    err, msg = _error(_check_clocks, trial, read_force_csv(csv), csv, "mocap.trials[walk].forces")
    assert err.file == str(csv) and err.field == "mocap.trials[walk].forces (plate plate1 time)"
    assert "a clock spanning the markers' 0-2.5 s" in msg and "forces.time_offset_s" in msg and "got '0-5 s'" in msg
    np.savetxt(csv, forces[:251], delimiter=",")  # the same plate over the markers' 2.5 s: accepted
    _check_clocks(trial, read_force_csv(csv), csv, "mocap.trials[walk].forces")


def test_force_clock_checked_when_a_trial_is_loaded(tmp_path):
    """The shared subject01 walk with its GRF clock stretched twice: load_trial refuses it."""
    from predyn.mocap.trials import load_trial

    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    data = (REPO / cfg["data_dir"]).resolve()
    spec = copy.deepcopy(next(t for t in cfg["mocap"]["trials"] if t["name"] == "subject01_walk1"))
    src = data / spec["forces"]["file"]
    if not src.is_file():
        pytest.skip(f"shared data not present at {data}")
    lines = src.read_text().split("\n")
    end = next(i for i, s in enumerate(lines) if s.strip().lower() == "endheader")
    for i in range(end + 2, len(lines)):
        f = lines[i].split()
        if f:
            lines[i] = "\t".join([f"{2 * float(f[0]):.6f}"] + f[1:])
    bad = tmp_path / "grf.mot"
    bad.write_text("\n".join(lines))
    spec["forces"]["file"] = str(bad)
    for key in ("markers", "marker_set"):
        spec[key] = str((data / spec[key]) if key == "markers" else (REPO / spec[key]))
    spec["static"]["markers"] = str(data / spec["static"]["markers"])
    spec["forces"].pop("external_loads", None)
    err, msg = _error(load_trial, spec, data, REPO)
    assert err.file == str(bad) and "plate" in err.field and "a clock spanning the markers' 0-2.5 s" in msg


# -- fatigue and strength tables ----------------------------------------------------------
RR_HEADER = "functional_group,sex,F_per_s,R_per_s,r\n"


@pytest.mark.parametrize("row, column, text", [
    ("Knee (joint group),pooled,-0.00825,0.00076,14.85", "F_per_s", "a fatigue rate F > 0 (1/s)"),
    ("Knee (joint group),pooled,0.00825,0.00076,0.5", "r", "a rest-recovery multiplier r >= 1"),
    ("Knee (joint group),pooled,0.00825,0,14.85", "R_per_s", "a recovery rate R > 0 (1/s)"),
])
def test_rest_recovery_table_with_a_bad_rate(tmp_path, row, column, text):
    from predyn.fatigue.fitting import rest_recovery_table

    path = tmp_path / "3ccr.csv"
    path.write_text(RR_HEADER + "Ankle (joint group),pooled,0.00828,0.00204,7.07\n" + row + "\n")
    err, msg = _error(rest_recovery_table, path, {"ankle": "Ankle (joint group)", "knee": "Knee (joint group)"})
    assert err.file == str(path) and err.field == f"line 3, column {column} (file lines from 1, header = line 1)"
    assert f"{text} for Knee (joint group) (pooled)" in msg


def test_fatigue_constants_with_a_negative_rate(tmp_path):
    from predyn.fatigue.constants import load_constants

    src = REPO / "config" / "fatigue" / "constants.yaml"
    doc = yaml.safe_load(src.read_text())
    k = next(i for i, r in enumerate(doc["three_compartment"]["rows"]) if r["parameter"] == "F" and r["value"] is not None)
    doc["three_compartment"]["rows"][k]["value"] = -0.00825
    path = _write(tmp_path, doc, "constants.yaml")
    err, msg = _error(load_constants, path)
    assert err.field == f"three_compartment.rows.{k}.value" and "a rate F > 0 (1/s)" in msg and "-0.00825" in msg


def test_one_row_strength_table(tmp_path):
    from predyn.strength.stage import read_inputs

    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())["strength"]
    src = REPO / cfg["dynamometer_tables"][0]["path"]
    lines = src.read_text().splitlines()
    header = next(i for i, ln in enumerate(lines) if ln.startswith("joint,"))
    path = tmp_path / "one_row.csv"
    path.write_text("\n".join(lines[: header + 2]) + "\n")
    err, msg = _error(read_inputs, cfg, REPO / cfg["anderson2007"]["table"], [path])
    assert err.file == str(path) and err.field == f"rows of knee extension male 18-25 (file lines {header + 2})"
    assert "at least 9 points per surface" in msg and "got '1 row, " in msg
