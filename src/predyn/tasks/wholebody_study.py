"""Cause-and-effect studies of a whole-body task (book 7.13; issue: walking_backpack): one
case of a task over the values of one parameter, each value one prediction written to
results/studies/<study>/<parameter>=<value>/, and a comparison table of the outcomes.

Parameters (the first two change the NLP's parameters or bounds only, the third rebuilds it):
- backpack_lb: a downward point load of that many pounds on the task's `backpack` load
  (an NLP parameter; the task declares where it acts);
- knee_flexion_max_deg: a knee brace, the upper limit of both knees' flexion (deg; the
  control-point bounds);
- body_percentile: the body (stature, mass) of that percentile (%) in the study's
  `anthropometry` table (config/anthropometry/*.yaml, for its `sex`): the whole-body model
  rebuilt for it, the task's torque limits scaled by mass x stature.

`warm_start: previous` (a continuation) starts each point from the solution of the one
listed before it, when that one succeeded, instead of the task's initial guess: from one
guess, neighbouring loads can land in different local optima (measured: the peak vertical
GRF at 60 lb below the one at 40 lb). The points then run in their listed order.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from predyn.errors import InputError
from predyn.studies import runner
from predyn.studies.registry import check_value, lookup, parameters, percentile_body

__all__ = ["PARAMETERS", "WARM_STARTS", "aggregate", "apply_parameter", "check_studies", "outcome_row", "percentile_body",
           "point_overrides", "previous_point", "run_point", "start_input", "study_points"]

# the whole-body parameters of the one registry (predyn.studies.registry): name -> unit
PARAMETERS = {n: p.unit for n, p in parameters("wholebody").items()}
WARM_STARTS = runner.WARM_STARTS


def _ctx(study, where="config"):
    return {"study": study, "options": study.get("options", {}), "source": where}


def point_overrides(study, value):
    """Case overrides of a study point's build (a body percentile: the case's `body`)."""
    return runner.point_overrides({study["parameter"]: value}, _ctx(study))


def study_points(study, where="config"):
    """[(directory name 'parameter=value', value)] of a study entry, in its listed order."""
    field = f"wholebody_studies.{study['name']}"
    par = lookup(study["parameter"], "wholebody", where, f"{field}.parameter").name
    runner.check_warm_start(study.get("warm_start", "guess"), where, f"{field}.warm_start")
    points = runner.grid_points({par: [float(v) for v in study["values"]]}, lambda v: f"{v:g}", where, f"{field}.values")
    return [(p.path, p.values[par]) for p in points]


def _value_schemas(task, mfile, model):
    """{parameter: (task field it sets, JSON schema of that field)} of a study's task: the
    values of a study must pass the schema of the field they set."""
    from predyn.schemas import load_schema

    out = {}
    loads = [j for j, ld in enumerate(task.data.get("loads", [])) if ld.get("name") == "backpack"]
    if loads:
        mass = load_schema("wholebody_task")["$defs"]["load"]["properties"]["mass_lb"]
        out["backpack_lb"] = (f"{task.path}: loads.{loads[0]}.mass_lb", mass)
    knees = [model.joints[model.joint_index(f"knee_flexion_{s}")] for s in "rl" if f"knee_flexion_{s}" in model.dof_names]
    if knees:
        lo = max(float(np.rad2deg(j.lower)) for j in knees)
        out["knee_flexion_max_deg"] = (f"{mfile}: the upper limit of knee_flexion_r/l (deg), above their lower limit",
                                       {"type": "number", "exclusiveMinimum": lo})
    body = parameters("wholebody")["body_percentile"]
    out["body_percentile"] = (body.field, body.schema)
    return out


def check_studies(studies, where="config"):
    """{name: study} of the config's `wholebody_studies` entries, checked when the workflow
    is parsed; errors name `where` (the config file that gives the section): names used
    once, the point list (study_points), the task file (a whole-body task with the case),
    and every value against the schema of the task field it sets (backpack_lb: a load's
    mass_lb >= 0; knee_flexion_max_deg: above the knee's lower limit; body_percentile: in
    (0, 100) and a row of the anthropometry table)."""
    from predyn.tasks.body_task import model_for_checks
    from predyn.tasks.wholebody import load_wholebody_task

    out = {}
    for k, study in enumerate(studies or []):
        field = f"wholebody_studies.{k}"
        if study["name"] in out:
            raise InputError(where, f"{field}.name", "a study name used once", study["name"])
        study_points(study, where)
        task = load_wholebody_task(study["task"])
        if study["case"] not in task.cases:
            raise InputError(where, f"{field}.case", f"a case of {study['task']} ({', '.join(task.cases)})", study["case"])
        par = study["parameter"]
        schemas = _value_schemas(task, *model_for_checks(task))
        if par not in schemas:
            raise InputError(where, f"{field}.parameter", f"a parameter the task {study['task']} has a field for", par)
        target, schema = schemas[par]
        for i, v in enumerate(study["values"]):
            check_value(parameters("wholebody")[par], v, where, f"{field}.values.{i}", schema, target, "a value of the field it sets")
            if par == "body_percentile":
                if "anthropometry" not in study:
                    raise InputError(where, f"{field}.anthropometry", "an anthropometry table file for body_percentile")
                try:
                    percentile_body(study["anthropometry"], study.get("sex", "male"), float(v))
                except InputError as exc:
                    raise InputError(where, f"{field}.values.{i}", f"a percentile of {exc.file} ({exc.field}: {exc.expected})", v) from None
        out[study["name"]] = study
    return out


def previous_point(study, point):
    """The point a `warm_start: previous` study starts `point` from (None: the guess)."""
    return runner.previous_point([d for d, _ in study_points(study)], point, study.get("warm_start", "guess"))


def start_input(study, point, root="results/studies"):
    """The workflow input of a study point: {'start': the previous point's solution_x
    table} in a continuation, {} otherwise."""
    prev = previous_point(study, point)
    return {} if prev is None else {"start": f"{root}/{study['name']}/{prev}/solution_x.parquet"}


def apply_parameter(setup, parameter, value, study=None):
    """NLP parameter values (dict) for the solve, after changing bounds in place (the
    registry's parameter)."""
    if parameter not in PARAMETERS:
        raise KeyError(parameter)
    return runner.point_nlp(setup, {parameter: value}, _ctx(study or {}), "wholebody")


def trunk_flexion_deg(setup, q):
    """Forward lean (deg) of the line from the hip centre to the lower neck, from vertical."""
    pos = np.asarray(setup.body.dyn.points.map(q.shape[1])(q, np.zeros_like(q), np.zeros_like(q))[0])
    names = setup.body.point_names
    n = len(names)
    a = pos[:, names.index("midhip") :: n]
    b = pos[:, names.index("neck_lower") :: n]
    d = b - a
    return np.rad2deg(np.arctan2(d[0], d[1]))


def outcome_row(setup, rows, ev, parameter, value):
    """The comparison row of one study case (NaN outcomes when the optimal stage failed)."""
    opt = rows[-1]
    ok = bool(opt["success"])
    names = setup.model.dof_names
    row = {parameter: value, "status": opt["status"], "success": ok, "objective": opt["objective"],
           "feasible_status": rows[0]["status"], "body_mass_kg": setup.body.mass,
           "stature_m": float(setup.case.get("body", {}).get("stature_m", np.nan))}
    nan = float("nan")
    f = ev["grf"]["r"][0] + ev["grf"]["l"][0]
    row["peak_grf_vertical_N"] = float(f[1].max()) if ok else nan
    row["peak_grf_fore_aft_N"] = float(np.abs(f[0]).max()) if ok else nan
    row["peak_trunk_flexion_deg"] = float(trunk_flexion_deg(setup, ev["q"]).max()) if ok else nan
    for dof in ("hip_flexion_l", "knee_flexion_l", "ankle_dorsiflexion_l", "spine1_flexion", "shoulder_flexion_l"):
        row[f"peak_tau_{dof}_Nm"] = float(np.abs(ev["tau"][names.index(dof)]).max()) if ok else nan
    return row


def comparison_units(parameter):
    units = {parameter: PARAMETERS[parameter], "objective": "s", "peak_grf_vertical_N": "N", "peak_grf_fore_aft_N": "N",
             "peak_trunk_flexion_deg": "deg", "body_mass_kg": "kg", "stature_m": "m"}
    for dof in ("hip_flexion_l", "knee_flexion_l", "ankle_dorsiflexion_l", "spine1_flexion", "shoulder_flexion_l"):
        units[f"peak_tau_{dof}_Nm"] = "N m"
    return units


def outcome_figure(df, parameter, path):
    from matplotlib.figure import Figure

    from predyn.io.figures import save_figure

    cols = [c for c in df.columns if c.startswith("peak_")]
    fig = Figure(figsize=(12, 6))
    axs = fig.subplots(2, (len(cols) + 1) // 2).ravel()
    for ax, c in zip(axs, cols):
        ax.plot(df[parameter], df[c], "o-")
        ax.set_xlabel(f"{parameter} [{PARAMETERS[parameter]}]")
        unit = c.rsplit("_", 1)[-1]
        ax.set_ylabel(f"[{'N m' if unit == 'Nm' else unit}]")
        ax.set_title(c.replace("_", " "), fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)


def read_outcomes(paths):
    return pd.concat([pd.read_parquet(p) for p in paths], ignore_index=True)


def run_point(study, point, out, data_dir=None, progress=None, start=None):
    """Build, solve and write one study point ('parameter=value') of a study entry;
    start: the previous point's `solution_x` table (warm_start: previous), used when that
    point succeeded."""
    from predyn.io.tables import write_table
    from predyn.tasks.wholebody import build_wholebody_case, load_wholebody_task
    from predyn.tasks.wholebody_run import case_metadata, read_named, solve_stages, write_case

    progress = progress or (lambda m: None)

    values = dict(study_points(study))
    if point not in values:
        raise InputError("config", f"wholebody_studies.{study['name']}", f"a point among {sorted(values)}", point)
    value = values[point]
    task = load_wholebody_task(study["task"])
    setup = build_wholebody_case(task, study["case"], root=".", progress=progress, data_dir=data_dir,
                                 overrides=point_overrides(study, value))
    params = apply_parameter(setup, study["parameter"], value, study)
    named, warm = None, "the task's initial guess"
    if start is not None:
        named, ok = read_named(start)
        if ok:
            warm = f"the solution of {previous_point(study, point)}"
        else:
            named = None
            warm += f" ({previous_point(study, point)} did not succeed)"
    progress(f"starting from {warm}")
    stages = solve_stages(setup, params, progress=progress, start=named)
    meta = case_metadata(setup, params, study["task"], study=study["name"], study_parameter=study["parameter"], study_value=value,
                         warm_start=warm)
    ev, rows = write_case(setup, stages, out, meta, progress)
    row = outcome_row(setup, rows, ev, study["parameter"], value)
    write_table(out["outcome"], pd.DataFrame([row]), comparison_units(study["parameter"]), meta)
    return row


def aggregate(paths, parameter, table_path, figure_path, study):
    """The comparison table (one row per point, sorted by the parameter) and its figure."""
    from predyn.io.tables import write_table

    df = read_outcomes(paths).sort_values(parameter, kind="stable").reset_index(drop=True)
    write_table(table_path, df, comparison_units(parameter), {"study": study, "parameter": parameter})
    outcome_figure(df, parameter, figure_path)
    return df
