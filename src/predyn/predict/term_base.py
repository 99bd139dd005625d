"""The base of the whole-body term catalogue (FORMULATION sec. 6, 9): the Term class, the
context a term is built from, the fields every term entry has, and the registry.

A term computes a vector `value(nodes)` from evaluation data (predyn.predict.evaluation
.NodeData; a list of one node, or of two for conditions between two times) in SI units;
its *mode*, chosen in the task file, decides what the problem does with it (as OpenSim
Moco's goals):

- `cost`: weight * integral over T of sum((value - target) / normaliser)^2 dt on the
  quadrature grid (or the plain sum at its times when it has `at`);
- `path`: lower <= value <= upper at every constraint point of its phases;
- `endpoint`: lower <= value <= upper at its times (`at`: start, end, mid_swing, a
  number in [0, 1] of T, or a pair for conditions between two times).

Adding a term = one class with its `kind`, its `schema_props` (JSON-schema properties of
its own fields) and `from_spec`, decorated with `@register`, in a term module
(predyn.predict.terms, lifting_terms, strength_terms, gait_terms) that imports only this
base; predyn.predict.catalogue imports every term module and is where the builders look
terms up (term_from_spec, term_schema).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["COMMON_SCHEMA", "TERMS", "TaskData", "Term", "TermContext", "register"]

# kind -> Term subclass, filled by @register as the term modules are imported (read it
# through predyn.predict.catalogue, which imports them all)
TERMS = {}


def register(cls):
    """Class decorator: add a Term subclass to the catalogue under its `kind`."""
    kind = cls.kind
    if kind in TERMS and TERMS[kind] is not cls:
        raise ValueError(f"term kind {kind!r} registered twice ({TERMS[kind].__module__}, {cls.__module__})")
    TERMS[kind] = cls
    return cls


COMMON_SCHEMA = {
    "type": {"type": "string"},
    "mode": {"enum": ["cost", "path", "endpoint"]},
    "weight": {"type": "number", "minimum": 0},
    "grid": {"enum": ["all", "knots", "interior_knots", "between_knots"],
             "description": "path terms: every constraint point (default), only the spline's knots, only those inside (0, 1), or only the points between them"},
    "name": {"type": "string", "description": "a cost term's name (its NLP parameters cost_weight:<name>, cost_scale:<name>)"},
    "cost_scale": {"type": "number", "exclusiveMinimum": 0,
                   "description": "a cost term's fixed normaliser (its value at a reference solution, in the term's units): the term is divided by it (with normalise_objectives: instead of by its value at the case's feasible solution)"},
    "phases": {"type": "array", "items": {"type": "string"}, "minItems": 1},
    "at": {"oneOf": [{"type": ["string", "number"]}, {"type": "array", "items": {"type": ["string", "number"]}, "minItems": 2, "maxItems": 2}]},
}


@dataclass(frozen=True)
class TaskData:
    """The task's own data a term may read (built by the task's builder; None where the
    task kind has none: a walking task has no box, a lifting task no mirror map).

    mirror: per active DOF (partner's active index, sign, offset in SI) of the step's
        mirror symmetry; polygon_order: phase -> support-polygon point names in order;
    foot_polygons: phase -> {side: point names} of each foot's own polygon; targets:
        point -> (3,) m, the start's foot positions; rise: m, the step's riser (stairs);
    speed_m_s: the gait's speed; box: the carried box (predyn.predict.carried); box_positions:
        'start' / 'end' -> the box's pose there; root: the directory task paths are relative to.
    """

    mirror: tuple | None = None
    polygon_order: dict | None = None
    foot_polygons: dict | None = None
    targets: dict | None = None
    rise: float = 0.0
    speed_m_s: float | None = None
    box: object | None = None
    box_positions: dict | None = None
    root: str = "."

    def require(self, name, term):
        """The field `name`, or a ValueError naming the term that needs it."""
        value = getattr(self, name)
        if value is None:
            raise ValueError(f"term {term} needs the task's {name}, which this kind of task does not give")
        return value


@dataclass
class TermContext:
    """What a term's from_spec may read: the model, the task's data (TaskData; a dict
    of its fields is converted) and where the file is (for errors)."""

    model: object
    body: object
    params: object
    task: TaskData
    path: str
    actuated_names: list
    torque_limits: np.ndarray | None = None  # (n_actuated,) N m

    def __post_init__(self):
        if self.task is None or isinstance(self.task, dict):
            self.task = TaskData(**(self.task or {}))


@dataclass
class Term:
    kind = "term"
    modes = ("cost", "path", "endpoint")
    # a term that reads the dynamics is evaluated (in path mode) at the quadrature points,
    # where the cost already computes them; kinematic ones on the denser constraint grid
    needs_dynamics = False
    # a path term that also holds at its phase's end: at a contact switch the rows of
    # both phases (`at_switch`)
    closed_phase = False
    # a term on the ground reaction: not in a phase without contact (a flight phase)
    needs_support = False
    schema: dict = field(default_factory=dict, init=False, repr=False)
    mode: str = "path"
    weight: float = 1.0
    phases: tuple | None = None
    at: tuple | None = None
    name: str | None = None
    grid: str = "all"
    cost_scale: float | None = None  # a cost term's fixed normaliser (None: its value at the feasible solution)

    # -- per term ---------------------------------------------------------------------
    def value(self, nodes):  # pragma: no cover - interface
        raise NotImplementedError

    def bounds(self, nodes):
        """(lower, upper, scale) in the value's units, each broadcastable to the value."""
        return -np.inf, np.inf, 1.0

    def rows(self, nodes):
        """Constraint rows: (value / scale, lower / scale, upper / scale, scale) with the
        last three (n,) numpy arrays (scale: the value's units per scaled unit)."""
        v = self.value(nodes)
        n = v.numel()
        lo, hi, sc = self.bounds(nodes)
        full = lambda a: np.broadcast_to(np.asarray(a, float), (n,))  # noqa: E731
        return v / sc, full(lo) / sc, full(hi) / sc, full(sc)

    def normaliser(self):
        return 1.0

    def target(self):
        return 0.0

    def labels(self, n):
        """Names of the n rows appended to their constraint labels ('' for none)."""
        return [""] * n

    @property
    def n_times(self):
        return 2 if self.at is not None and len(self.at) == 2 else 1

    def applies_to(self, phase):
        if self.needs_support and phase is not None and not phase.supports:
            return False
        return self.phases is None or (phase is not None and phase.name in self.phases)


def cost_term_names(terms):
    """Names of cost terms [(kind, name or None)], in order: a term's own name, else its
    kind, numbered (kind_1, kind_2, ...) among the unnamed terms of that kind when there are
    several (a named group effort beside the task's unnamed effort leaves it `joint_torques`).
    The one rule of the builder (predyn.tasks.body_case.name_cost_terms) and of weights_from."""
    unnamed = [k for k, n in terms if n is None]
    out, seen = [], []
    for kind, name in terms:
        if name is None:
            name = kind if unnamed.count(kind) == 1 else f"{kind}_{seen.count(kind) + 1}"
            seen.append(kind)
        out.append(name)
    return out


def _common(spec):
    at = spec.get("at")
    if at is not None and not isinstance(at, list):
        at = [at]
    if "cost_scale" in spec and spec.get("mode", "path") != "cost":
        raise ValueError(f"cost_scale (a cost term's normaliser) on a {spec.get('mode', 'path')} term")
    return {"mode": spec.get("mode", "path"), "weight": float(spec.get("weight", 1.0)),
            "phases": tuple(spec["phases"]) if "phases" in spec else None, "at": tuple(at) if at is not None else None,
            "name": spec.get("name"), "grid": spec.get("grid", "all"),
            "cost_scale": float(spec["cost_scale"]) if "cost_scale" in spec else None}
