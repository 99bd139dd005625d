"""Task files: schema validation, unit conversion and case expansion.

Each case is a plain dict with the task-level defaults merged in (and its `base` case name
and `variant`); values stay in the file's `angle_unit`, which build_case applies per DOF
(revolute joints only) once the model is known.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from predyn.errors import InputError
from predyn.schemas import read_yaml, validate
from predyn.schemas.checks import check_bounds, check_unique, per_dof

DEFAULT_TRANSCRIPTION = {"control_points": 12, "between": 3, "gauss": 4, "expand": True}


@dataclass(frozen=True)
class TaskSpec:
    path: Path
    data: dict
    cases: dict  # name -> merged case dict

    @property
    def name(self):
        return self.data["task"]

    def case(self, name):
        try:
            return self.cases[name]
        except KeyError:
            raise InputError(self.path, "cases", f"a case named one of {sorted(self.cases)}", name) from None


def angle_factor(data):
    """rad per file angle unit; applied per DOF to revolute joints only, in build_case."""
    return np.pi / 180.0 if data.get("angle_unit", "rad") == "deg" else 1.0


def _expand(data, path):
    shared = copy.deepcopy(data.get("constraints", []))
    cases = {}
    for k, case in enumerate(data["cases"]):
        base = copy.deepcopy(case)
        variants = base.pop("variants", None) or {"": {}}
        base["transcription"] = {**DEFAULT_TRANSCRIPTION, **data.get("transcription", {}), **base.get("transcription", {})}
        base["constraints"] = shared + list(base.get("constraints", []))
        base.setdefault("torque_limits", data.get("torque_limits"))
        for vname, var in variants.items():
            merged = copy.deepcopy(base)
            for key in ("terms", "duration", "torque_limits", "initial"):
                if key in var:
                    merged[key] = copy.deepcopy(var[key])
            merged["constraints"] = merged["constraints"] + copy.deepcopy(var.get("constraints", []))
            name = f"{case['name']}_{vname}" if vname else case["name"]
            if name in cases:
                raise InputError(path, f"cases.{k}.name", "unique case names after variant expansion", name)
            if "terms" not in merged:
                raise InputError(path, f"cases.{k}.terms", "objective terms on the case or on each variant")
            for c in merged["constraints"]:
                if c["type"] == "state" and not isinstance(c["at"], str) and isinstance(merged["duration"], dict):
                    raise InputError(path, f"cases.{k}.constraints", "a state at an absolute time only with a fixed duration", c["at"])
            merged["name"], merged["base"], merged["variant"] = name, case["name"], vname
            cases[name] = merged
    return cases


def _model_path(data, path, root):
    """The task's skeleton file: `model` relative to `root`; without root, relative to the
    working directory or, failing that, to the nearest ancestor directory of the task file
    that has it (the project root)."""
    rel = Path(data["model"])
    if root is not None:
        cands = [Path(root) / rel]
    else:
        cands = [rel] + [d / rel for d in Path(path).resolve().parents]
    for c in cands:
        if c.is_file():
            return c
    raise InputError(path, "model", "a skeleton file (relative to the project root) that exists", data["model"])


def load_model_checked(model_file):
    """Read and validate a skeleton file (schema, reversed limits): the parse-time check."""
    from predyn.model.skeleton import model_from_dict

    mdata = read_yaml(model_file)
    if not isinstance(mdata, dict):
        raise InputError(model_file, "<top level>", "a mapping with name and joints", type(mdata).__name__)
    validate(mdata, "skeleton", model_file)
    check_bounds(mdata, model_file)
    return model_from_dict(mdata, file=model_file)


@lru_cache(maxsize=16)
def _model_once(model_file, resolved, mtime_ns):
    """load_model_checked once per file version (a parse reads the same model for many
    tasks and studies; the whole-body model takes about a second)."""
    return load_model_checked(model_file)


def _per_dof_fields(data, path, names):
    """Every per-DOF vector of the task as a list of one value per DOF (model order, or the
    listed `dofs` of a state constraint): scalars are repeated, mappings by DOF name are
    put in order; any other length is an InputError (file, field, expected, got)."""

    def fix(node, key, field, dofs=names, what="value"):
        if isinstance(node, dict) and key in node and node[key] is not None and node[key] != "truth":
            node[key] = per_dof(node[key], dofs, path, f"{field}.{key}" if field else key, what)

    def constraints(lst, field):
        for i, c in enumerate(lst or []):
            f = f"{field}.{i}"
            if c.get("type") == "state":
                dofs = c.get("dofs", names)
                for k, d in enumerate(dofs):
                    if d not in names:
                        raise InputError(path, f"{f}.dofs.{k}", f"a DOF of the model ({', '.join(names)})", d)
                fix(c, "q", f, dofs)
                fix(c, "qd", f, dofs)
            elif c.get("type") == "joint_limits":
                fix(c, "lower", f, what="limit")
                fix(c, "upper", f, what="limit")

    truth = data.get("truth")
    if truth:
        for k in ("q0", "qd0"):
            fix(truth, k, "truth")
        for k in ("amplitude", "omega", "phase"):
            fix(truth.get("torque"), k, "truth.torque")
    constraints(data.get("constraints"), "constraints")
    fix(data, "torque_limits", "", what="limit")
    conv = data.get("convergence") or {}
    for i, g in enumerate(conv.get("initial_guesses") or []):
        fix(g, "bump", f"convergence.initial_guesses.{i}")
    for ci, case in enumerate(data["cases"]):
        cf = f"cases.{ci}"
        constraints(case.get("constraints"), f"{cf}.constraints")
        fix(case, "torque_limits", cf, what="limit")
        fix(case.get("initial"), "bump", f"{cf}.initial")
        for vname, var in (case.get("variants") or {}).items():
            vf = f"{cf}.variants.{vname}"
            constraints(var.get("constraints"), f"{vf}.constraints")
            fix(var, "torque_limits", vf, what="limit")
            fix(var.get("initial"), "bump", f"{vf}.initial")
    return data


def load_task(path, root=None):
    """Read, validate and expand a task file. The model file is read and validated too
    (root: the project directory `model` is relative to; see _model_path), so that per-DOF
    vectors are checked against its DOFs and a bad model stops before any job."""
    path = Path(path)
    data = read_yaml(path)
    if not isinstance(data, dict):
        raise InputError(path, "<top level>", "a mapping with task, model and cases", type(data).__name__)
    validate(data, "task", path)
    check_bounds(data, path)
    mpath = _model_path(data, path, root)
    model = _model_once(str(mpath), str(mpath.resolve()), mpath.stat().st_mtime_ns)
    data = _per_dof_fields(copy.deepcopy(data), path, list(model.dof_names))
    if "truth" not in data:
        for k, case in enumerate(data["cases"]):
            for c in case.get("constraints", []) + data.get("constraints", []):
                if "truth" in (c.get("q"), c.get("qd")):
                    raise InputError(path, f"cases.{k}.constraints", "a 'truth' section when states refer to the truth")
    return TaskSpec(path=path, data=data, cases=_expand(data, path))


def load_tasks(files, root=None):
    """{file: TaskSpec} of several task files. A `task:` name names the results folder
    results/predict/<task>/ (its cases, the truth's errors table, a convergence study
    results/predict/convergence/<task>.parquet), so each task file has its own: a second
    file with the same `task:` name is an error naming both files (issue 9 sec. 1)."""
    files = list(files)
    check_unique(((str(Path(f)), f, "predict.tasks") for f in files), "task file")
    specs = {f: load_task(f, root=root) for f in files}
    check_unique(((s.name, f, "task") for f, s in specs.items()), "task (results/predict/<task>/)")
    return specs


def check_task_folders(*groups):
    """Task names across the kinds of task files: groups are {file: spec} mappings (the
    predict tasks', the whole-body tasks', the lifting tasks'); each `task:` name writes
    results/predict/<task>/, so a name given by two files (of one kind or of two) is an
    error naming both files, before Snakemake sees two rules for one output."""
    check_unique(((s.name, f, "task") for g in groups for f, s in g.items()), "task (results/predict/<task>/)")
