"""Issue 9: silent wrong answers (§1), errors that reach the person (§2), determinism (§3),
one run_case (§5 item) and the README (§6). Each test failed on main before the fix."""

import os
import re
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest
import yaml

from predyn.errors import InputError
from predyn.tasks.spec import load_task

from conftest import REPO

TASKS = REPO / "config" / "tasks"
SNAKEMAKE = [sys.executable, "-m", "snakemake", "--snakefile", str(REPO / "workflow" / "Snakefile")]
ENV = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO / "src"), os.environ.get("PYTHONPATH", "")])}


def project(tmp_path, tasks=("config/tasks/pendulum.yaml",), studies=None):
    """A small project: models and tasks copied, no published data, no mocap trials."""
    (tmp_path / "config").mkdir(parents=True)
    for sub in ("models", "tasks", "strength", "fatigue"):
        if (REPO / "config" / sub).is_dir():
            shutil.copytree(REPO / "config" / sub, tmp_path / "config" / sub)
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    cfg["predict"]["tasks"] = list(tasks)
    cfg["data_dir"] = str(tmp_path / "no-data-here")
    cfg["studies"]["run"] = studies or []
    cfg["fatigue"]["tasks"]["dynamic"] = []
    (tmp_path / "config" / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    return tmp_path


def snakemake(proj, *args, profile="none", check=True):
    prof = ["--workflow-profile", profile] if profile == "none" else ["--workflow-profile", str(REPO / profile)]
    proc = subprocess.run(SNAKEMAKE + prof + ["--directory", str(proj), "--cores", "2", *args],
                          capture_output=True, text=True, env=ENV)
    if check and proc.returncode != 0:
        raise AssertionError(proc.stderr[-4000:])
    return proc


def write_task(tmp_path, name, text):
    f = tmp_path / name
    f.write_text(text.replace("model: config/models/", f"model: {REPO}/config/models/"))
    return f


LIFT = (TASKS / "arm2_lift.yaml").read_text()


# -- §1 duplicate names -----------------------------------------------------------------
@pytest.mark.slow
def test_two_task_files_with_one_task_case_are_an_error_naming_both(tmp_path):
    proj = project(tmp_path, ["config/tasks/arm2_lift.yaml", "config/tasks/copy.yaml"])
    shutil.copy(proj / "config/tasks/arm2_lift.yaml", proj / "config/tasks/copy.yaml")
    proc = snakemake(proj, "-n", check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "config/tasks/copy.yaml" in out and "config/tasks/arm2_lift.yaml" in out and "'arm2'" in out, out[-3000:]


@pytest.mark.slow
def test_two_task_files_with_one_task_name_are_an_error_naming_both(tmp_path):
    """A copy of arm2_lift.yaml that keeps `task: arm2` is an error at parse time even when its
    cases have other names (it would share results/predict/arm2/ with the lift)."""
    from predyn.tasks.spec import load_tasks

    other = LIFT.replace("  - name: lift\n", "  - name: lift_copy\n")
    assert other != LIFT and other.startswith("task: arm2\n")
    copy = write_task(tmp_path, "copy.yaml", other)
    with pytest.raises(InputError, match=r"copy\.yaml.*field 'task'.*task \(results/predict/<task>/\) name used once.*arm2_lift\.yaml: field 'task'.*arm2"):
        load_tasks([TASKS / "arm2_lift.yaml", copy])
    proj = project(tmp_path / "p", ["config/tasks/arm2_lift.yaml", "config/tasks/copy.yaml"])
    (proj / "config/tasks/copy.yaml").write_text(other)
    proc = snakemake(proj, "-n", check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "config/tasks/copy.yaml" in out and "config/tasks/arm2_lift.yaml" in out, out[-3000:]
    # the shipped task files each have their own name; the lift keeps results/predict/arm2/lift
    specs = load_tasks(sorted(TASKS.glob("arm2_*.yaml")) + [TASKS / "pendulum.yaml"])
    names = {Path(f).name: s.name for f, s in specs.items()}
    assert names == {"arm2_lift.yaml": "arm2", "arm2_time_optimal.yaml": "arm2_time", "pendulum.yaml": "pendulum"}
    assert "lift" in specs[TASKS / "arm2_lift.yaml"].cases


def test_duplicate_cases_trials_studies_comparisons_are_errors(tmp_path):
    from predyn.schemas.checks import unique_config_names

    dup = LIFT.replace("cases:\n", "cases:\n  - {name: lift, duration: 1.0, terms: [{type: effort}]}\n")
    with pytest.raises(InputError, match="cases.1.name.*unique case names"):
        load_task(write_task(tmp_path, "dup.yaml", dup))
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    for sec, key in (("mocap", "trials"), ("validate", "comparisons"), ("studies", "run")):
        c = yaml.safe_load(yaml.safe_dump(cfg))
        c[sec][key] = c[sec][key] + [dict(c[sec][key][0])]
        k = len(c[sec][key]) - 1
        with pytest.raises(InputError, match=rf"field '{sec}.{key}.{k}.name'.*also config/config.yaml: field '{sec}.{key}.0.name'"):
            unique_config_names(c)
    unique_config_names(cfg)  # the shipped config is fine


# -- §1 per-DOF vectors -----------------------------------------------------------------
def test_state_vector_of_wrong_length_is_an_error_not_stretched(tmp_path):
    f = write_task(tmp_path, "short.yaml", LIFT.replace("q: [1.32, -2.37]", "q: [1.32]"))
    with pytest.raises(InputError) as err:
        load_task(f)
    msg = str(err.value)
    assert "short.yaml" in msg and "cases.0.constraints.0.q" in msg and "2 values (one per DOF: q1, q2)" in msg
    assert "got 1 value [1.32]" in msg


@pytest.mark.parametrize(
    "old, new, field",
    [
        ("torque_limits: 10.0", "torque_limits: [10.0, 10.0, 10.0]", "'torque_limits'"),
        ("initial: {type: linear}", "initial: {type: linear, bump: [0.1]}", "cases.0.initial.bump"),
        ("qd: [0.0, 0.0]}\n      - {type: state, at: end", "qd: {q1: 0.0, q9: 0.0}}\n      - {type: state, at: end", "unknown DOF"),
    ],
)
def test_per_dof_vectors_checked_everywhere(tmp_path, old, new, field):
    assert old in LIFT
    with pytest.raises(InputError, match=re.escape(field)):
        load_task(write_task(tmp_path, "bad.yaml", LIFT.replace(old, new, 1)))


def test_per_dof_scalar_and_mapping_equal_the_list(tmp_path):
    ref = load_task(TASKS / "arm2_lift.yaml").case("lift")
    text = LIFT.replace("q: [1.32, -2.37], qd: [0.0, 0.0]", "q: {q2: -2.37, q1: 1.32}, qd: 0.0")
    case = load_task(write_task(tmp_path, "map.yaml", text)).case("lift")
    assert case["constraints"] == ref["constraints"]
    assert case["torque_limits"] == [10.0, 10.0]


# -- §1 reversed bounds -----------------------------------------------------------------
def test_reversed_bounds_rejected_at_load_time(tmp_path):
    from predyn.schemas.checks import check_bounds

    f = write_task(tmp_path, "rev.yaml", LIFT.replace("bounds: [0.05, 5.0]", "bounds: [5.0, 0.05]"))
    with pytest.raises(InputError, match=r"rev.yaml: field 'cases.0.duration.bounds'.*lower <= upper.*\[5.0, 0.05\]"):
        load_task(f)
    pend = (TASKS / "pendulum.yaml").read_text().replace("lower: [-6.283185307179586], upper: [3.141592653589793]",
                                                         "lower: [3.2], upper: [3.1]")
    with pytest.raises(InputError, match=r"constraints.0.lower/upper"):
        load_task(write_task(tmp_path, "pend.yaml", pend))
    # a model file with a reversed joint range
    model = tmp_path / "arm2.yaml"
    model.write_text(re.sub(r"limits: \[([-\d.]+), ([-\d.]+)\]", r"limits: [\2, \1]", (REPO / "config/models/arm2.yaml").read_text(), count=1))
    with pytest.raises(InputError, match=r"arm2.yaml: field 'joints.0.limits'"):
        load_task(write_task(tmp_path, "m.yaml", LIFT.replace("model: config/models/arm2.yaml", f"model: {model}")))
    # config sections (a mapping of pairs, sibling keys, *_range)
    with pytest.raises(InputError, match=r"mocap.ik.defaults.limits_deg.knee_flexion_r"):
        check_bounds({"mocap": {"ik": {"defaults": {"limits_deg": {"knee_flexion_r": [140, -10]}}}}}, "config/config.yaml")
    with pytest.raises(InputError, match=r"intensities.start/stop"):
        check_bounds({"intensities": {"start": 0.9, "stop": 0.1, "step": 0.05}}, "c.yaml")
    with pytest.raises(InputError, match=r"check_range"):
        check_bounds({"check_range": [0.9, 0.2]}, "c.yaml")
    with pytest.raises(InputError, match=r"line 2.*a_lower/a_upper"):
        check_bounds({"a_lower": 2, "a_upper": 1}, "t.csv", "line 2")
    check_bounds(yaml.safe_load((REPO / "config/config.yaml").read_text()), "config/config.yaml")  # shipped: fine


# -- §1 an infeasible stage is not a result -----------------------------------------------
def test_infeasible_stage_reports_nan_and_keeps_the_iterate():
    from predyn.tasks import build_case
    from predyn.tasks.run import run_feasible, run_optimal

    spec = load_task(TASKS / "arm2_lift.yaml")
    setup = build_case(spec, "lift", root=REPO, overrides={"torque_limits": 1.0, "transcription": {"control_points": 8}})
    first, row1 = run_feasible(setup)
    assert not row1["success"]
    assert np.isnan(row1["T"]) and np.isfinite(row1["iterate_T"]) and row1["iterate_T"] > 0
    _, row2 = run_optimal(setup, first.x_flat, first.success, first.status)
    assert not row2["success"] and np.isnan(row2["T"]) and np.isnan(row2["objective"]) and np.isfinite(row2["iterate_T"])


def test_study_comparison_peak_tau_nan_for_failed_case():
    from predyn.studies import load_studies
    from predyn.studies.aggregate import comparison_table

    study = load_studies({"run": [{"name": "s", "task": str(TASKS / "arm2_lift.yaml"), "case": "lift",
                                   "grid": {"load_N": [0, 10]}}]})["s"]
    rows, prof = [], []
    for c, ok in zip(study.cases, (True, False)):
        for stage in ("feasible", "optimal"):
            rows.append({"case_path": c.path, "stage": stage, "task": "arm2", "case": "lift", "status": "x",
                         "success": ok, "objective": 1.0 if ok else np.nan, "T": 1.0 if ok else np.nan,
                         "iterate_T": np.nan if ok else 0.7, "iterations": 3, "max_violation": 0.0,
                         "solve_s": 0.1, "build_s": 0.2})
        prof.append(pd.DataFrame({"case_path": c.path, "dof": ["q1", "q2"], "tau": [5.0, -7.0], "dof_type": "revolute"}))
    comp = comparison_table(study, pd.DataFrame(rows), pd.concat(prof))
    ok, bad = comp.iloc[0], comp.iloc[1]
    assert ok["peak_tau_q2"] == 7.0 and np.isnan(ok["iterate_peak_tau_q2"])
    assert np.isnan(bad["peak_tau_q2"]) and bad["iterate_peak_tau_q2"] == 7.0
    assert np.isnan(bad["T"]) and bad["iterate_T"] == 0.7
    # §3: a timing-derived value is named as a timing
    assert "cost_ratio" not in comp.columns and "timing_cost_ratio" in comp.columns


# -- §2 errors that reach the person ----------------------------------------------------
FAKE = textwrap.dedent("""
    import runpy, sys
    from predyn.errors import InputError

    class Boom:
        def __getattr__(self, name):
            raise InputError("config/x.yaml", "some.field", "a good value", 42)
        def __getitem__(self, k):
            raise InputError("config/x.yaml", "some.field", "a good value", 42)

    class Fake(Boom):
        log = [sys.argv[2]]

    runpy.run_path(sys.argv[1], init_globals={"snakemake": Fake()}, run_name="__main__")
""")


@pytest.mark.slow
def test_every_script_ends_an_input_error_with_its_one_line_message(tmp_path):
    scripts = sorted((REPO / "workflow" / "scripts").glob("*.py"))
    procs = {}
    for s in scripts:  # all at once (each is mostly imports)
        log = tmp_path / f"{s.stem}.log"
        procs[s.name] = (log, subprocess.Popen([sys.executable, "-c", FAKE, str(s), str(log)], stdout=subprocess.PIPE,
                                               stderr=subprocess.PIPE, text=True, env=ENV, cwd=tmp_path))
    msg = "config/x.yaml: field 'some.field': expected a good value, got 42"
    for name, (log, proc) in procs.items():
        _, err = proc.communicate(timeout=300)
        assert proc.returncode == 1, (name, err[-2000:])
        assert err.strip().splitlines()[-1] == msg, (name, err[-2000:])
        assert log.read_text().strip().splitlines()[-1] == msg, name
        assert "Traceback" not in err and "Traceback" not in log.read_text(), name


@pytest.mark.slow
def test_job_time_input_error_reaches_the_console_with_the_default_profile(tmp_path):
    prof = yaml.safe_load((REPO / "workflow/profiles/default/config.yaml").read_text())
    assert prof.get("show-failed-logs") is True
    study = {"name": "badload", "task": "config/tasks/arm2_lift.yaml", "case": "lift", "grid": {"load_N": [5]},
             "options": {"load": "no_such_load"}}
    proj = project(tmp_path, ["config/tasks/arm2_lift.yaml"], studies=[study])
    proc = snakemake(proj, "results/studies/badload/load_N=5/summary.parquet", profile="workflow/profiles/default", check=False)
    assert proc.returncode != 0
    out = proc.stdout + proc.stderr
    assert "expected a load named one of ['hand_load'], got 'no_such_load'" in out, out[-3000:]
    log = (proj / "results/logs/studies/badload/load_N=5/case.log").read_text().strip().splitlines()
    assert "study options.load" in log[-1] and "no_such_load" in log[-1] and "Traceback" not in "\n".join(log)


@pytest.mark.slow
def test_bad_model_file_stops_the_run_before_any_job(tmp_path):
    proj = project(tmp_path, ["config/tasks/arm2_lift.yaml"])
    m = proj / "config/models/arm2.yaml"
    m.write_text(m.read_text().replace("mass:", "mass_typo:", 1))
    proc = snakemake(proj, "-n", check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "config/models/arm2.yaml: field 'joints.0.link" in out, out[-3000:]
    assert "Job stats" not in out


def test_one_of_failure_says_what_is_expected(tmp_path):
    f = write_task(tmp_path, "d.yaml", LIFT.replace("duration: {free: true, initial: 1.0, bounds: [0.05, 5.0]}", "duration: -1"))
    with pytest.raises(InputError, match=r"cases.0.duration': expected a positive number of seconds.*free: true.*got -1"):
        load_task(f)
    from predyn.schemas import validate

    with pytest.raises(InputError, match=r"studies.run.0': expected a study with exactly one of grid .* or table"):
        validate({"run": [{"name": "s", "task": "t.yaml", "case": "c"}]}, str(REPO / "workflow/schemas/studies.schema.yaml"),
                 "config/config.yaml", prefix="studies")


def test_sourcing_env_sh_keeps_the_callers_shell_options(tmp_path):
    (tmp_path / "tools").mkdir()
    shutil.copy(REPO / "tools/env.sh", tmp_path / "tools/env.sh")
    for f in ("pyproject.toml", "constraints.txt"):
        (tmp_path / f).write_text("")
    (tmp_path / ".venv/bin").mkdir(parents=True)
    os.symlink(sys.executable, tmp_path / ".venv/bin/python")
    (tmp_path / ".venv/.predyn-installed").touch()
    script = "before=$(set +o; shopt -p); source tools/env.sh; after=$(set +o; shopt -p); " \
             "[ \"$before\" = \"$after\" ] && echo SAME; echo PATH=$PATH"
    proc = subprocess.run(["bash", "-c", script], capture_output=True, text=True, cwd=tmp_path)
    assert "SAME" in proc.stdout, proc.stdout + proc.stderr
    assert f"PATH={tmp_path}/.venv/bin:" in proc.stdout


def test_fatigue_errors_use_the_studies_file_line_numbering():
    """One numbering everywhere: a bad cell of a fatigue input is named by its 1-based file
    line (header = line 1, stated), exactly as the studies stage names a table cell."""
    from predyn.fatigue.three_compartment import ThreeCompartmentFatigue
    from predyn.fatigue.fitting import fit_endurance
    from predyn.fatigue.tasks import check_profiles
    from predyn.studies.spec import line_field

    n = 12
    prof = pd.DataFrame({"time": np.linspace(0, 1, n), "dof": "q1", "q": 0.0, "qd": 0.0, "qdd": 0.0, "tau": 1.0})
    prof.loc[7, "qd"] = np.nan
    with pytest.raises(InputError) as exc:
        check_profiles(prof, "profiles.parquet")
    lines = list(range(1, n + 2))  # header line 1, data rows from line 2
    assert exc.value.field == line_field(lines, 7, "qd") == "line 9, column qd (file lines from 1, header = line 1)"
    assert "row" not in str(exc.value)
    with pytest.raises(InputError) as exc:
        fit_endurance([0.2, 0.5, 0.8], [100.0, np.nan, 10.0], source="curve.csv")
    assert exc.value.field == line_field(lines, 1, "et")
    elbow = ThreeCompartmentFatigue(F=0.00912, R=0.00094, L=10.0)
    with pytest.raises(InputError) as exc:
        elbow.simulate([0, 1, 1], [0.1, 0.2, 0.2], source="tl.parquet")
    assert exc.value.field == line_field(lines, 2, "time")


# -- §3 determinism ---------------------------------------------------------------------
def is_timing(name):
    """Columns named as timings: wall/build/solve seconds and timing_* (documented in README)."""
    return name in ("wall_s", "build_s", "solve_s") or name.startswith("timing_") or name.startswith("solve_s_")


def small_mocap(proj):
    """The synthetic trial's IK at 5 Hz with a short calibration (seconds, not minutes)."""
    shutil.copytree(REPO / "config" / "mocap", proj / "config" / "mocap")
    cfg = yaml.safe_load((proj / "config/config.yaml").read_text())
    cfg["mocap"]["ik"]["trials"] = {cfg["mocap"]["synthetic"]["trial"]: {"max_rate_hz": 5.0}}
    cfg["mocap"]["scaling"]["defaults"].update(max_iter=1, dynamic_calibration={"frames": 5, "iterations": 2, "tol_m": 2e-4})
    (proj / "config/config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    return f"results/mocap/{cfg['mocap']['synthetic']['trial']}/joints.parquet"


@pytest.mark.slow
def test_two_runs_give_identical_parquet_files_except_timing_columns(tmp_path):
    # one pendulum case (both stages) and the synthetic trial's IK (its tables carried the
    # IK wall time in their schema metadata before issue 9)
    a, b = project(tmp_path / "a"), project(tmp_path / "b")
    targets = ["results/predict/pendulum/case1_constant/summary.parquet", small_mocap(a)]
    small_mocap(b)
    snakemake(a, *targets)
    snakemake(b, *targets)
    files = sorted(p.relative_to(a) for p in (a / "results").rglob("*.parquet"))
    assert len(files) >= 7 and files == sorted(p.relative_to(b) for p in (b / "results").rglob("*.parquet"))
    assert any("mocap" in str(f) for f in files)
    for rel in files:
        ta, tb = pq.read_table(a / rel), pq.read_table(b / rel)
        timing = [c for c in ta.column_names if is_timing(c)]
        if not timing:
            assert (a / rel).read_bytes() == (b / rel).read_bytes(), rel
        else:
            ra, rb = ta.drop_columns(timing), tb.drop_columns(timing)
            assert ra.schema.equals(rb.schema, check_metadata=True), rel
            assert ra.to_pandas().equals(rb.to_pandas()), rel  # NaN (e.g. iterate_T) equal to NaN


# -- §5 one run_case --------------------------------------------------------------------
def test_prediction_and_study_scripts_share_run_case():
    for name in ("predict.py", "study_case.py"):
        src = (REPO / "workflow/scripts" / name).read_text()
        assert "run_case(" in src and "run_feasible" not in src and "write_optimal" not in src, name
    assert (REPO / "src/predyn/predict/__init__.py").is_file()


# -- §6 README --------------------------------------------------------------------------
def test_readme_documents_outputs_logs_recordings_and_report():
    text = (REPO / "README.md").read_text()
    assert text.splitlines()[2].strip().startswith("tools/run.sh") and text.splitlines()[3].strip().startswith("tools/test.sh")
    for stage in ("results/mocap/", "results/strength/", "results/fatigue/", "results/validate/", "results/predict/",
                  "results/studies/"):
        assert stage in text, stage
    for must in ("results/logs/", ".venv/bin/rerun", "`task:`", "tools/run.sh --report", "timing_cost_ratio"):
        assert must in text, must


@pytest.mark.slow
def test_run_sh_report_works_from_a_clean_project(tmp_path):
    proj = project(tmp_path / "p")
    shutil.copytree(REPO / "tools", proj / "tools")
    shutil.copytree(REPO / "workflow", proj / "workflow")
    for f in ("pyproject.toml", "constraints.txt"):
        shutil.copy(REPO / f, proj / f)
    (proj / ".venv/bin").mkdir(parents=True)
    os.symlink(sys.executable, proj / ".venv/bin/python")
    (proj / ".venv/bin/snakemake").write_text(f'#!/bin/sh\nexec "{sys.executable}" -m snakemake "$@"\n')
    (proj / ".venv/bin/snakemake").chmod(0o755)
    (proj / ".venv/.predyn-installed").touch()
    target = "results/figures/predict/pendulum/case1_constant.png"
    proc = subprocess.run(["tools/run.sh", "--workflow-profile", "none", "--report", "results/report.html", target],
                          cwd=proj, capture_output=True, text=True, env=ENV)
    assert proc.returncode == 0, proc.stderr[-3000:]
    html = (proj / "results/report.html").read_text(errors="replace")
    assert "case1_constant.png" in html


# -- §6 figures: torque limits, legends outside, units, % lift, no timing outcomes ----------
_UNIT = re.compile(r"\(.+\)|\[.+\]|^% ")


def _profile_table(dofs=("q1", "q2"), n=21):
    t = np.linspace(0.0, 1.0, n)
    return pd.concat(
        [pd.DataFrame({"time": t, "dof": d, "q": np.sin(t) * (k + 1), "qd": np.cos(t), "qdd": -np.sin(t), "tau": 3.0 * t + k})
         for k, d in enumerate(dofs)],
        ignore_index=True,
    )


def _drawn(fig):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    fig.canvas.draw()
    return fig.canvas.get_renderer()


def _legends_outside(fig):
    """The figure has a legend, and no legend's box (figure or axes legend) overlaps the
    plotting area of any axes: a legend covers no curve."""
    renderer = _drawn(fig)
    axes = [a for a in fig.axes if a.get_visible()]
    legends = list(fig.legends) + [a.get_legend() for a in axes if a.get_legend() is not None]
    assert legends
    for leg in legends:
        box = leg.get_window_extent(renderer)
        for a in axes:
            assert not box.overlaps(a.get_window_extent(renderer)), (a.get_ylabel(), box, a.get_window_extent(renderer))


def _units_everywhere(fig):
    for a in fig.axes:
        if not a.get_visible():
            continue
        for lab in (a.get_ylabel(), a.get_xlabel() if a.get_xlabel() else None):
            if lab is not None:
                assert _UNIT.search(lab), f"axis label without a unit: {lab!r}"
        assert a.get_ylabel(), "an axis without a label"
    assert any(a.get_xlabel() for a in fig.axes)


def test_torque_figures_draw_the_torque_limits():
    import inspect

    from predyn.io.figures import compare_figure, profile_figure
    from predyn.model import load_model
    from predyn.tasks import outputs

    model = load_model(REPO / "config" / "models" / "arm2.yaml")
    prof = _profile_table(tuple(model.dof_names))

    def dashed_levels(ax):
        return sorted(float(l.get_ydata()[0]) for l in ax.get_lines() if l.get_linestyle() == "--")

    fig = profile_figure(prof, "t", model=model, torque_limits=[10.0, 8.0])
    axes = np.array(fig.axes).reshape(len(model.dof_names), 2)  # columns q, tau
    assert [dashed_levels(a) for a in axes[:, 1]] == [[-10.0, 10.0], [-8.0, 8.0]]
    assert all(dashed_levels(a) == [] for a in axes[:, 0])  # no limit on an angle axis
    fig = profile_figure(prof, "t", model=model, torque_limits=12.0)
    assert [dashed_levels(a) for a in np.array(fig.axes).reshape(-1, 2)[:, 1]] == [[-12.0, 12.0]] * 2
    fig = profile_figure(prof, "t", model=model)
    assert all(dashed_levels(a) == [] for a in fig.axes)
    fig = compare_figure(None, {"a": prof}, model=model, torque_limits={model.dof_names[1]: 5.0})
    assert dashed_levels(np.array(fig.axes).reshape(-1, 2)[1, 1]) == [-5.0, 5.0]
    # the prediction stage passes the case's limits to its figure
    assert "torque_limits=setup.torque_limits" in inspect.getsource(outputs)


def test_figure_legends_outside_axes_and_every_axis_has_a_unit():
    from types import SimpleNamespace

    from predyn.io.figures import compare_figure, profile_figure
    from predyn.mocap.workflow import cycles_figure
    from predyn.studies.aggregate import outcomes_figure
    from predyn.validate.figures import plot_band_comparison, plot_series_comparison

    prof = _profile_table()
    figs = {
        "profiles": profile_figure(prof, "t", torque_limits=10.0),
        "compare": compare_figure(prof.drop(columns=["tau"]), {"a": prof, "b": prof.assign(q=prof.q * 0.9)}, title="c"),
    }
    comp = pd.DataFrame({"load_N": [0, 10, 0, 10], "torque_limit_Nm": [8, 8, 12, 12], "success": [True, True, True, False],
                         "objective": [1.0, 2, 3, 4], "T": [1.0, 1, 1, 1], "peak_tau_q1": [1.0, 2, 3, 4], "solve_s": [0.1] * 4})
    study = SimpleNamespace(name="s", parameters={"load_N": None, "torque_limit_Nm": None})
    units = {"load_N": "N", "torque_limit_Nm": "N m", "objective": "N^2 m^2 s", "T": "s", "peak_tau_q1": "N m"}
    figs["outcomes"] = outcomes_figure(study, comp, units)
    pct = np.linspace(0, 100, 11)
    cyc = pd.concat([pd.DataFrame({"foot": "r", "cycle": c, "pct": pct, "determinant": d, "value": pct * c})
                     for c in (1, 2) for d in ("hip_flexion_r", "pelvic_lateral_displacement")])
    figs["cycles"] = cycles_figure(cyc, "walk")
    band = pd.DataFrame({"determinant": "hip_flexion_r", "pct": pct, "lower": pct - 5, "mean": pct, "upper": pct + 5})
    figs["band"] = plot_band_comparison({"hip_flexion_r": (pct, pct + 1)}, band, title="b")
    figs["series"] = plot_series_comparison(pct, {"hip_flexion_r": pct}, {"hip_flexion_r": pct + 1}, title="s")
    for name, fig in figs.items():
        _legends_outside(fig)
        _units_everywhere(fig)
    assert "pelvic_lateral_displacement (m)" in [a.get_ylabel() for a in figs["cycles"].axes]


def test_a_lift_is_percent_lift_not_percent_cycle():
    from predyn.mocap.workflow import cycles_figure

    pct = np.linspace(0, 100, 11)
    tab = pd.DataFrame({"foot": "r", "cycle": 1, "pct": pct, "determinant": "trunk_flexion", "value": pct})
    assert {a.get_xlabel() for a in cycles_figure(tab, "stoop", task="lifting").axes if a.get_visible()} == {"% lift"}
    assert {a.get_xlabel() for a in cycles_figure(tab, "walk", task="walking").axes if a.get_visible()} == {"% cycle"}
    src = (REPO / "workflow" / "scripts" / "mocap_cycles.py").read_text()
    assert 'task=spec["task"]' in src  # the mocap stage says which


def test_timing_is_not_plotted_as_a_study_outcome():
    from types import SimpleNamespace

    from predyn.studies.aggregate import RUN_DEPENDENT, outcome_columns, outcomes_figure

    comp = pd.DataFrame({"a": [1.0, 2.0], "success": True, "objective": [1.0, 2.0], "T": 1.0, "peak_tau_q1": 2.0,
                         "peak_tau_q2": 3.0, "solve_s": 0.1, "wall_s": 0.2, "build_s": 0.3, "solve_s_feasible": 0.1,
                         "solve_s_optimal": 0.1, "timing_cost_ratio": 2.0, "nlp_cache": "hit"})
    cols = outcome_columns(comp)
    assert cols == ["objective", "T", "peak_tau_q1", "peak_tau_q2"]
    assert not set(cols) & set(RUN_DEPENDENT)
    fig = outcomes_figure(SimpleNamespace(name="s", parameters={"a": None}), comp, {"a": "N"})
    plotted = [a.get_ylabel().split(" (")[0] for a in fig.axes]
    assert plotted == cols
