"""Studies: a base task case run over a grid (or an explicit table) of parameter values.

A study (config `studies.run[]`, schema workflow/schemas/studies.schema.yaml) names a task
file, a case of it, and parameter values: `grid` (every combination, in the order given) or
`table` (a CSV file, one row per case, columns = parameter names, rows validated by
workflow/schemas/study_table.schema.yaml). Each combination is a case whose outputs go to
the hive-style directory `results/studies/<study>/<p1>=<v1>/<p2>=<v2>/`.

Parameters: those of task kind "small" in the one registry of study parameters,
predyn.studies.registry (PARAMETERS is that registry; `register_parameter` adds more). Kinds:

- "nlp": changes only NLP parameter values (loads, torque limits): all cases share one
  problem shape, so one compiled solver (predyn.predict.cache) serves them all.
- "structural": changes the problem (transcription size, later anthropometry, joint
  limits): given to build_case as case overrides; each value gets its own solver.
"""

from __future__ import annotations

import itertools
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from predyn.errors import InputError
from predyn.schemas.checks import check_bounds
from predyn.studies.registry import REGISTRY, StudyParameter, check_value, parameters, register

__all__ = [
    "PARAMETERS",
    "Parameter",
    "Study",
    "StudyCase",
    "format_value",
    "load_studies",
    "nlp_parameters",
    "register_parameter",
]

_VALUE_TEXT = re.compile(r"^[A-Za-z0-9_.+-]+$")
STUDY_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_-]*$")


# the one registry of study parameters (predyn.studies.registry); the small engine's
# studies (task kind "small") may vary those registered for it
PARAMETERS = REGISTRY
Parameter = StudyParameter
register_parameter = register


def format_value(v):
    """A parameter value as it appears in a hive path: integers without a decimal point,
    other floats in their shortest round-trip form, text as is."""
    if isinstance(v, bool):
        raise TypeError("boolean study values are not supported")
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"non-finite study value {v}")
        return str(int(v)) if v.is_integer() and abs(v) < 2**53 else repr(v)
    return str(v)


@dataclass(frozen=True)
class StudyCase:
    study: str
    path: str  # "load_N=10/torque_limit_Nm=8"
    values: dict  # parameter -> value, in declared order

    def as_params(self, study):
        """Everything the case's job needs (a plain dict: Snakemake params)."""
        overrides = {}
        for name, v in self.values.items():
            for k, ov in PARAMETERS[name].overrides(v, {"options": study.options}).items():
                if isinstance(ov, dict) and isinstance(overrides.get(k), dict):
                    overrides[k] = {**overrides[k], **ov}
                else:
                    overrides[k] = ov
        return {
            "study": self.study,
            "path": self.path,
            "task": study.task,
            "case": study.case,
            "values": dict(self.values),
            "overrides": overrides,
            "options": dict(study.options),
        }


@dataclass(frozen=True)
class Study:
    name: str
    task: str
    case: str
    parameters: tuple  # names, in hive-level order
    cases: tuple  # StudyCase, in declared order
    table: str | None = None
    options: dict = field(default_factory=dict)
    description: str = ""
    source: str = "config"

    def dtype(self, name):
        """'integer', 'number' or 'string': the partition type of a parameter here."""
        vals = [c.values[name] for c in self.cases]
        if all(isinstance(v, int) and not isinstance(v, bool) for v in vals):
            return "integer"
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals):
            return "number"
        return "string"

    def kinds(self):
        return {p: PARAMETERS[p].kind for p in self.parameters}


def nlp_parameters(values, setup, options=None):
    """{NLP parameter: value} of a case (values: parameter -> value; options: the study's)."""
    out = {}
    for name, v in values.items():
        out.update(PARAMETERS[name].apply(setup, v, {"options": options or {}}))
    return out


def _check_value(v, where, source):
    if isinstance(v, bool) or not isinstance(v, (int, float, str)):
        raise InputError(source, where, "a number or a short text", v)
    if isinstance(v, float) and not math.isfinite(v):
        raise InputError(source, where, "a finite number", v)
    if isinstance(v, str) and not _VALUE_TEXT.match(v):
        raise InputError(source, where, "text of letters, digits and _ . + - (it becomes a directory name)", v)


def table_lines(path):
    """1-based file line numbers of a CSV table's header and data rows, as pandas reads it
    (comment="#": lines starting with # and blank lines are not rows)."""
    with open(path, encoding="utf-8") as fh:
        return [i + 1 for i, line in enumerate(fh) if line.strip() and not line.lstrip().startswith("#")]


def line_field(lines, i, column=None):
    """The field name of data row i (0-based) of a table: its file line (1-based; the
    numbering is stated with the header's line), and the column."""
    where = f"line {lines[i + 1]}" if i + 1 < len(lines) else f"data row {i + 1}"
    return where + (f", column {column}" if column else "") + f" (file lines from 1, header = line {lines[0]})"


def _read_table(path, where):
    """(column names, rows as dicts, file line numbers) of a study table. Errors name the
    file line (1-based, the header's line stated) and the offending value."""
    import pandas as pd

    try:
        df = pd.read_csv(path, comment="#", skipinitialspace=True)
        lines = table_lines(path)
    except FileNotFoundError:
        raise InputError(path, "<file>", f"an existing CSV file (named by {where})") from None
    except (ValueError, pd.errors.ParserError) as exc:
        raise InputError(path, "<file>", f"a CSV table with a header row ({exc})") from None
    if df.empty:
        raise InputError(path, "<rows>", "at least one case row")
    rows = []
    for i, rec in enumerate(df.to_dict(orient="records")):
        row = {}
        for k, v in rec.items():
            if isinstance(v, float) and math.isnan(v):
                raise InputError(path, line_field(lines, i, k), "a value (no empty cells)", _Text("an empty cell"))
            row[k] = v.item() if hasattr(v, "item") else v
            if isinstance(row[k], float) and row[k].is_integer() and str(df[k].dtype).startswith("int"):
                row[k] = int(row[k])
        rows.append(row)
    return list(df.columns), rows, lines


def _validate_rows(path, rows, lines, row_schema):
    import jsonschema

    from predyn.schemas import expected_text, read_yaml

    validator = jsonschema.Draft202012Validator(read_yaml(row_schema))
    for i, row in enumerate(rows):
        errs = sorted(validator.iter_errors(row), key=lambda e: [str(p) for p in e.absolute_path])
        if errs:
            col = ".".join(str(p) for p in errs[0].absolute_path) or None
            expected, got = expected_text(errs[0])
            raise InputError(path, line_field(lines, i, col), expected, got if got is not None else row.get(col, row))


class _Text(str):
    def __repr__(self):
        return str(self)


def _study(entry, k, root, source, check_tasks=True, table_schema=None):
    where = f"studies.run.{k}"
    name = entry["name"]
    if not STUDY_NAME.match(name):
        raise InputError(source, f"{where}.name", "a name of letters, digits, _ and - (not starting with _ or -)", name)
    task = entry["task"]
    if check_tasks:
        from predyn.tasks.spec import load_task  # (imports the prediction stack: only here)

        load_task(Path(root) / task, root=root).case(entry["case"])  # InputError naming the task file
    if ("grid" in entry) == ("table" in entry):
        raise InputError(source, where, "exactly one of grid or table")
    table = None
    if "grid" in entry:
        names = list(entry["grid"])
        lists = [list(entry["grid"][n]) for n in names]
        for n, vals in zip(names, lists):
            if not vals:
                raise InputError(source, f"{where}.grid.{n}", "at least one value")
        rows = [dict(zip(names, combo)) for combo in itertools.product(*lists)]
        vsource, vwhere = source, f"{where}.grid"
    else:
        table = entry["table"]
        names, rows, lines = _read_table(Path(root) / table, f"{source}: {where}.table")
        vsource, vwhere = table, "header"
    if not names:
        raise InputError(vsource, vwhere, "at least one parameter")
    known = parameters("small")
    for n in names:
        if n not in known:
            field = f"{vwhere}.{n}" if table is None else f"header (line {lines[0]}), column {n}"
            raise InputError(vsource, field, f"a known study parameter ({', '.join(sorted(known))})", n)
    if table is not None and table_schema is not None:
        _validate_rows(table, rows, lines, table_schema)
    cases, seen = [], {}
    for i, row in enumerate(rows):
        for n in names:
            field = f"{vwhere}.{n}" if table is None else line_field(lines, i, n)
            _check_value(row[n], field, vsource)
            if PARAMETERS[n].dtype == "integer" and not (isinstance(row[n], int) or (isinstance(row[n], float) and row[n].is_integer())):
                raise InputError(vsource, field, "an integer", row[n])
            if PARAMETERS[n].dtype == "integer":
                row[n] = int(row[n])
            check_value(PARAMETERS[n], row[n], vsource, field)
        path = "/".join(f"{n}={format_value(row[n])}" for n in names)
        check_bounds(row, vsource, vwhere if table is None else line_field(lines, i))
        if path in seen:
            if table is None:
                raise InputError(vsource, vwhere, "distinct cases", f"{path} repeats case {seen[path] + 1}")
            raise InputError(vsource, line_field(lines, i), "distinct cases", _Text(f"{path}, as on line {lines[seen[path] + 1]}"))
        seen[path] = i
        cases.append(StudyCase(name, path, {n: row[n] for n in names}))
    return Study(
        name=name,
        task=str(task),
        case=entry["case"],
        parameters=tuple(names),
        cases=tuple(cases),
        table=None if table is None else str(table),
        options=dict(entry.get("options", {})),
        description=entry.get("description", ""),
        source=str(source),
    )


def load_studies(section, root=".", source="config/config.yaml", check_tasks=True, table_schema=None):
    """{name: Study} from the config's `studies` section (already schema-validated).
    Task files and table files are read relative to `root`; check_tasks: load each task
    file and check its case exists; table_schema: JSON schema file every table row must
    satisfy (workflow/schemas/study_table.schema.yaml)."""
    out, where = {}, {}
    for k, entry in enumerate((section or {}).get("run", []) or []):
        s = _study(entry, k, root, source, check_tasks, table_schema)
        if s.name in out:
            raise InputError(source, f"studies.run.{k}.name", f"a study name used once (it is also studies.run.{where[s.name]}.name)", s.name)
        out[s.name], where[s.name] = s, k
    return out
