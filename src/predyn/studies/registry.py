"""The one registry of study parameters, for every task kind (issue 18, one engine).

A study varies parameters of a task case over points. Every parameter any study may vary
is one StudyParameter here, whatever runs the study:

- task kind "small" (the small engine: studies.run[], predyn.studies.spec, rule study_case),
- task kind "wholebody" (wholebody_studies[], predyn.tasks.wholebody_study),
- task kind "lifting" (lifting_studies.*, predyn.tasks.lifting_study).

A parameter says how its value reaches the problem (`applies`):

- "nlp": NLP parameter values only (loads, torque limits, strength capacities): one
  problem shape, one compiled solver for every value;
- "bounds": the NLP's variable bounds, changed in place after the build (a knee brace);
- "body": the case's body (anthropometry), a rebuild;
- "task_field": a field of the task case (transcription size, box mass, a strength term),
  a rebuild;
- "cost_weight": the weights of the case's cost terms (NLP parameters cost_weight:<term>).

and with what: `overrides(value, ctx)` (case overrides merged over the case by the build),
`nlp(value, setup, ctx)` ({NLP parameter: value} for the solve) and `bounds(setup, value,
ctx)` (in place). ctx: a mapping of what the study gives (its `options`, its entry, the
task, the case name, the file that declares the study). `check_value` validates a value
against the schema of the field it sets, the InputError naming the study file and field.

`kind` ("nlp" or "structural": can the points share one compiled solver) is what the small
engine's tables record as `study_kinds`.

This module imports no task module (predyn.tasks imports it): it is a leaf of the
import graph but for predyn.errors, predyn.schemas and (inside functions)
predyn.predict.strength_terms.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from predyn.errors import InputError
from predyn.schemas import load_schema

__all__ = [
    "APPLIES",
    "LB_TO_KG",
    "REGISTRY",
    "TASK_KINDS",
    "StudyParameter",
    "check_value",
    "lookup",
    "parameters",
    "percentile_body",
    "register",
    "units",
]

APPLIES = ("nlp", "bounds", "body", "task_field", "cost_weight")
TASK_KINDS = ("small", "wholebody", "lifting")
LB_TO_KG = 0.45359237  # the international avoirdupois pound, exact by definition


def _no_overrides(value, ctx):
    return {}


def _no_nlp(value, setup, ctx):
    return {}


@dataclass(frozen=True)
class StudyParameter:
    """A study parameter (module docstring). The first fields keep the order of the former
    predyn.studies.spec.Parameter(name, kind, unit, doc, overrides, nlp, dtype, schema,
    field)."""

    name: str
    kind: str  # "nlp" | "structural"
    unit: str
    doc: str
    overrides: Callable = _no_overrides
    nlp: Callable = _no_nlp
    dtype: str = "number"  # "number", "integer" or "string" (values in paths and tables)
    # JSON schema every value passes: the schema of the task field the parameter sets
    schema: dict | None = None
    field: str = ""  # that task field, for messages
    applies: str = "nlp"
    task_kinds: tuple = ("small",)
    bounds: Callable | None = None  # bounds(setup, value, ctx): in place

    def apply(self, setup, value, ctx=None):
        """Change the built problem for `value` (bounds, in place) and return its NLP
        parameter values."""
        ctx = ctx or {}
        if self.bounds is not None:
            self.bounds(setup, value, ctx)
        return dict(self.nlp(value, setup, ctx))


REGISTRY: dict[str, StudyParameter] = {}


def register(p: StudyParameter):
    """Add (or replace) a study parameter."""
    if p.kind not in ("nlp", "structural"):
        raise ValueError(f"parameter {p.name}: kind must be 'nlp' or 'structural', got {p.kind!r}")
    if p.applies not in APPLIES:
        raise ValueError(f"parameter {p.name}: applies must be one of {APPLIES}, got {p.applies!r}")
    if not p.task_kinds or set(p.task_kinds) - set(TASK_KINDS):
        raise ValueError(f"parameter {p.name}: task_kinds must be among {TASK_KINDS}, got {p.task_kinds!r}")
    REGISTRY[p.name] = p
    return p


def parameters(task_kind):
    """{name: StudyParameter} of the parameters a task kind's studies may vary."""
    return {n: p for n, p in REGISTRY.items() if task_kind in p.task_kinds}


def lookup(name, task_kind, source, field):
    """The parameter `name` of a task kind's study; InputError naming the study file
    (`source`) and `field` for a name the kind does not have."""
    known = parameters(task_kind)
    if name not in known:
        raise InputError(source, field, f"one of {sorted(known)}", name)
    return known[name]


def units(names):
    """{parameter: unit} of parameter names (the unit of a study table's parameter column)."""
    return {n: REGISTRY[n].unit for n in names}


def check_value(p, value, source, field, schema=None, target=None, expected="a value of the task field it sets"):
    """A study value against the schema of the task field it sets (`schema`, `target`:
    that field's schema and name where the task decides them, else the parameter's own);
    InputError naming the study file and field."""
    schema = p.schema if schema is None else schema
    if schema is None:
        return
    import jsonschema

    err = jsonschema.exceptions.best_match(jsonschema.Draft202012Validator(schema).iter_errors(value))
    if err is not None:
        raise InputError(source, field, f"{expected} ({target or p.field}: {err.message})", value)


# -- loads (nlp) -----------------------------------------------------------------------
def downward_load(name, newton):
    """NLP parameter of a point load straight down (-Y in the global frame, X forward, Y up)."""
    return {f"load:{name}": [0.0, -float(newton), 0.0]}


def _load_name(setup, options):
    names = [ld.name for ld in setup.transcription.loads]
    want = options.get("load")
    where = f"{setup.spec.path} (study options.load)"
    if want is None:
        if len(names) != 1:
            raise InputError(where, "loads", f"exactly one load, or the study's options.load naming one of {names}")
        return names[0]
    if want not in names:
        raise InputError(where, "loads", f"a load named one of {names}", want)
    return want


def _load_nlp(value, setup, ctx):
    return downward_load(_load_name(setup, ctx.get("options") or {}), value)


def _torque_nlp(value, setup, ctx):
    n = setup.model.ndof
    return {"torque_lower": [-float(value)] * n, "torque_upper": [float(value)] * n}


def _backpack_nlp(value, setup, ctx):
    if "backpack" not in setup.body.load_names:
        raise InputError(setup.task.path, "loads", "a load named backpack for the backpack_lb parameter")
    return downward_load("backpack", value * LB_TO_KG * setup.body.gravity)


# -- bounds ----------------------------------------------------------------------------
def _knee_brace(setup, value, ctx):
    """The upper bound of both knees' flexion control points (deg), in place."""
    names = list(setup.layout.dof_names)
    na = setup.layout.n_active
    for side in ("r", "l"):
        i = names.index(f"knee_flexion_{side}")
        idx = np.arange(i, na * setup.layout.n_control, na)
        setup.nlp.ubx[idx] = np.minimum(setup.nlp.ubx[idx], np.deg2rad(value))
        if np.any(setup.nlp.ubx[idx] < setup.nlp.lbx[idx]):
            raise InputError(setup.task.path, "knee_flexion_max_deg", "above the knee's lower limit", value)


# -- body ------------------------------------------------------------------------------
def percentile_body(path, sex, percentile):
    """{stature_m, mass_kg, sex, source} of a percentile in an anthropometry table file:
    `source`, and per sex {percentile: {stature_m, mass_kg}}."""
    from predyn.schemas import read_yaml

    data = read_yaml(path)
    table = data.get(sex) if isinstance(data, dict) else None
    if not isinstance(table, dict):
        raise InputError(path, sex, "a table of percentiles for this sex", None)
    row = table.get(percentile, table.get(int(percentile)) if float(percentile).is_integer() else None)
    if not isinstance(row, dict) or not {"stature_m", "mass_kg"} <= set(row):
        raise InputError(path, f"{sex}.{percentile:g}", f"stature_m and mass_kg of a percentile among {sorted(table)}", row)
    return {"stature_m": float(row["stature_m"]), "mass_kg": float(row["mass_kg"]), "sex": sex,
            "source": f"{data.get('source', path)}: {sex}, {percentile:g}th percentile"}


def _body_overrides(value, ctx):
    study = ctx["study"]
    if "anthropometry" not in study:
        raise InputError(ctx.get("source", "config"), f"wholebody_studies.{study['name']}.anthropometry",
                         "an anthropometry table file for body_percentile")
    return {"body": percentile_body(study["anthropometry"], study.get("sex", "male"), value)}


# -- task fields (lifting) -----------------------------------------------------------------
def strength_term_spec(percentile, surfaces, **extra):
    """The `strength_limits` path term of a case at a strength percentile."""
    return {"type": "strength_limits", "mode": "path", "surfaces": str(surfaces), "percentile": float(percentile), **extra}


def _strength_overrides(value, ctx):
    """The case's terms (without a strength term) plus the strength term at the percentile."""
    terms = [dict(t) for t in ctx["task"].case(ctx["case"])["terms"] if t.get("type") != "strength_limits"]
    return {"terms": terms + [strength_term_spec(value, ctx["surfaces"])]}


def _box_overrides(value, ctx):
    if not float(value) > 0:
        raise InputError(ctx["task"].path, "box.mass_kg", "a box mass > 0 kg", value)
    return {"box": {"mass_kg": float(value)}}


# -- cost weights and capacities (nlp) -------------------------------------------------------
def _effort_weight_nlp(value, setup, ctx):
    return {"cost_weight:effort": value, "cost_weight:stability": 1.0 - value}


def _capacity_nlp(value, setup, ctx):
    """{strength_capacity:<region>: residual capacity in [0, 1]} (value: {region: capacity})."""
    from predyn.predict.strength_terms import capacity_parameter

    return {capacity_parameter(r): float(np.clip(value[r], 0.0, 1.0)) for r in ctx["regions"]}


# what each parameter does with a value (the declarations: schemas/study_parameters.yaml)
APPLY = {
    "load_N": {"nlp": _load_nlp},
    "torque_limit_Nm": {"overrides": lambda value, ctx: {"torque_limits": float(value)}, "nlp": _torque_nlp},
    "control_points": {"overrides": lambda value, ctx: {"transcription": {"control_points": int(value)}}},
    "backpack_lb": {"nlp": _backpack_nlp},
    "knee_flexion_max_deg": {"bounds": _knee_brace},
    "body_percentile": {"overrides": _body_overrides},
    "w1": {"nlp": _effort_weight_nlp},
    "box_mass_kg": {"overrides": _box_overrides},
    "percentile": {"overrides": _strength_overrides},
    "strength_capacity": {"nlp": _capacity_nlp},
}


def _schema(ref):
    """A value schema of the declarations: a mapping, or '<packaged schema>#<JSON pointer>'."""
    if not isinstance(ref, str):
        return ref
    name, _, pointer = ref.partition("#")
    node = load_schema(name)
    for part in pointer.strip("/").split("/"):
        node = node[part]
    return node


def _declared():
    from importlib import resources

    import yaml

    text = resources.files("predyn.schemas").joinpath("study_parameters.yaml").read_text(encoding="utf-8")
    return yaml.safe_load(text)


for _name, _d in _declared().items():
    register(StudyParameter(
        _name, _d["kind"], _d["unit"], " ".join(str(_d["doc"]).split()), dtype=_d.get("dtype", "number"),
        schema=_schema(_d.get("schema")), field=_d.get("field", ""), applies=_d["applies"],
        task_kinds=tuple(_d["task_kinds"]), **APPLY[_name],
    ))
