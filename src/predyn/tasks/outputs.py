"""Writing one predicted case's files, shared by the prediction rules
(workflow/scripts/predict.py) and the study rules (workflow/scripts/study_case.py).

Stage 1 writes the NLP variables (`feasible_x.parquet`) and its summary row; stage 2 writes
the contract's `summary.parquet` (both stages), `profiles.parquet`, `recording.rrd` and,
optionally, the profile figure, through the engines' one writer of a case's tables
(predyn.tasks.case_tables.write_case_tables). Every writer is atomic (predyn.io).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from predyn.io import config_hash, plot_profiles, read_table, write_recording
from predyn.tasks.case_tables import write_case_tables
from predyn.tasks.run import SUMMARY_UNITS, load_point_table, run_feasible, run_optimal, solution_profiles

__all__ = ["case_metadata", "read_feasible", "run_case", "summary_units", "write_feasible", "write_optimal"]


def case_metadata(spec, setup, params, task_file, **extra):
    """Provenance for a case's tables: task, case, model, config hash (task data, the case
    as built, NLP parameters), task file; plus `extra` (e.g. study, study_parameters)."""
    meta = {
        "task": spec.name,
        "case": setup.name,
        "model": setup.model.name,
        "model_digest": setup.model.digest,
        "config_hash": config_hash({"task": spec.data, "case": setup.case, "parameters": params}),
        "task_file": str(task_file),
    }
    meta.update(extra)
    return meta


def summary_units(setup, stage):
    """Units of summary.parquet's open columns; objective: that of the objective terms."""
    units = dict(SUMMARY_UNITS, objective="")
    if stage != "feasible":
        terms = setup.problem.objectives
        units["objective"] = terms[0][1].unit if len(terms) == 1 else "weighted sum"
    return units


def write_feasible(setup, sol, row, meta, x_path, summary_path=None):
    """Stage-1 files: the NLP variables (flat) and the one-row summary (if summary_path)."""
    write_case_tables({"x": x_path, "summary": summary_path}, meta,
                      summary=[row] if summary_path is not None else None, summary_units=summary_units(setup, "feasible"),
                      tables={"x": ({"x": sol.x_flat}, {"x": "mixed (variables of the NLP)"}, None, None)})


def read_feasible(x_path, summary_path):
    """(flat variables, summary row dict) written by write_feasible."""
    x_df, _, _ = read_table(x_path)
    first, _, _ = read_table(summary_path)
    return x_df["x"].to_numpy(), first.iloc[0].to_dict()


def write_optimal(setup, feasible, sol, row, meta, summary_path, profiles_path, recording_path, figure_path=None):
    """Stage-2 files from the stage-1 row `feasible` and the stage-2 (sol, row).
    Returns the profiles DataFrame."""
    spec = setup.spec
    n_points = int(spec.data.get("output", {}).get("profile_points", 101))
    prof = solution_profiles(setup, sol, n_points)
    summary = [dict(feasible), dict(row)]
    for r in summary:
        r["success"] = bool(r["success"])
    # a failed stage has no solution: its profiles are the last iterate, for diagnosis
    if row["success"]:
        stage = "optimal"
    else:
        stage = "optimal iterate (failed, not a solution)" if feasible["success"] else "feasible iterate (failed, not a solution)"

    def recording(path):
        times = np.unique(prof["time"].to_numpy())
        q, tau = (prof.pivot(index="time", columns="dof", values=c)[setup.model.dof_names].to_numpy() for c in ("q", "tau"))
        write_recording(path, setup.model, times, q, tau, loads=load_point_table(setup, sol, q.T),
                        properties={k: str(v) for k, v in meta.items()}, dynamics=setup.transcription.dynamics)

    files = {"recording": recording}
    if figure_path is not None:
        title = f"{spec.name}/{setup.name}: {row['status']}, T = {row['T']:.4f} s"
        files["figure"] = lambda path: plot_profiles(prof, path, title=title, model=setup.model, torque_limits=setup.torque_limits)
    write_case_tables({"summary": summary_path, "profiles": profiles_path, "recording": recording_path, "figure": figure_path},
                      meta, summary=summary, summary_units=summary_units(setup, "optimal"), profiles=prof,
                      solution_metadata={"solution_stage": stage, "solution_success": bool(row["success"])}, files=files)
    return prof


def run_case(task_file, case_name, stages, outputs, *, inputs=None, overrides=None, values=None, options=None,
             nlp_params=None, cache=None, meta_extra=None, progress=None, root="."):
    """One predicted case, as the prediction rules (workflow/scripts/predict.py: one stage
    per job) and the study rules (workflow/scripts/study_case.py: both stages in one job)
    run it: load the task, build the case (through the compiled-NLP cache `cache`, a
    mapping {dir, compiler}), run the stages and write their files (the writers above).

    stages: ("feasible",) writes outputs["x"] and outputs["summary"] (the stage-1 row);
    ("optimal",) reads inputs["x"], inputs["summary"] (written by the feasible job) and
    writes outputs["summary"] (both rows), "profiles", "recording" and "figure" (if given);
    ("feasible", "optimal") does both in one process, writing outputs["x"] and the optimal
    stage's files. NLP parameters: `nlp_params`, plus those of study parameter `values`
    (predyn.studies.nlp_parameters with the study's `options`); overrides: merged over the
    case by build_case; meta_extra: more schema metadata. Returns the last stage's row."""
    from predyn.predict.cache import nlp_cache
    from predyn.tasks.build import build_case
    from predyn.tasks.spec import load_task

    stages = tuple(stages)
    if stages not in (("feasible",), ("optimal",), ("feasible", "optimal")):
        raise ValueError(f"stages: ('feasible',), ('optimal',) or ('feasible', 'optimal'), got {stages!r}")
    outputs, inputs, cache = dict(outputs), dict(inputs or {}), dict(cache or {})
    spec = load_task(task_file, root=root)
    with nlp_cache(cache.get("dir"), cache.get("compiler", "auto")):
        setup = build_case(spec, case_name, root=root, progress=progress, overrides=overrides)
    params = dict(nlp_params or {})
    if values:
        from predyn.studies import nlp_parameters

        params.update(nlp_parameters(values, setup, options))
    meta = case_metadata(spec, setup, params, task_file, **(meta_extra or {}))
    hit = (setup.problem.cache_info or {}).get("cache", "off")

    if stages[0] == "feasible":
        sol1, row1 = run_feasible(setup, params)
        row1["nlp_cache"] = hit
        write_feasible(setup, sol1, row1, meta, outputs["x"], outputs["summary"] if stages == ("feasible",) else None)
        if stages == ("feasible",):
            return row1
        x, first = sol1.x_flat, row1
    else:
        x, first = read_feasible(inputs["x"], inputs["summary"])
    sol2, row2 = run_optimal(setup, x, bool(first["success"]), first["status"], params)
    row2["nlp_cache"] = hit
    write_optimal(setup, first, sol2, row2, meta, outputs["summary"], outputs["profiles"], outputs["recording"],
                  outputs.get("figure"))
    if progress is not None:
        t = "solve " + (f"{first['solve_s']:.3f} + " if stages[0] == "feasible" else "") + f"{row2['solve_s']:.3f} s"
        progress(f"{row2['status']}: T = {row2['T']:.4f} s, build {row2['build_s']:.3f} s (NLP cache {hit}), {t}; "
                 f"wrote {Path(outputs['summary']).parent}")
    return row2
