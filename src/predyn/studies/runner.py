"""The one study runner (issue 18, one engine): a study's points, their order and warm
starts, one solve per point with the normalisation shared by all points, and the table
of its rows, for every task kind. What a point's solve returns and which columns its row
has are the task kind's plug-in (predyn.tasks.wholebody_study, predyn.tasks.lifting_study;
the small engine's points run through predyn.tasks.outputs.run_case).

- points: `grid_points` (every combination of the parameters' values, in the order
  given, each a Point with its hive path 'p1=v1/p2=v2'); a point's parameter values reach
  the problem through the registry (predyn.studies.registry: `point_overrides` for the
  build, `point_nlp` for the solve).
- warm starts: in one process a Continuation keeps the solutions of the points solved so
  far (named trajectories, so a rebuilt problem maps them by DOF name) and the one
  normalisation (cost_scale:*) taken from the first point whose feasibility stage
  succeeds; `solve_point` runs one point's stages through it. Points that run as separate
  workflow jobs chain by files: `previous_point` names the point a continuation
  (warm_start: previous) starts from.
- tables: `write_rows` writes a study table with the parameters' units from the registry
  and the plug-in's units for its own columns.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass

from predyn.errors import InputError
from predyn.studies.registry import REGISTRY, lookup

__all__ = [
    "WARM_STARTS",
    "Continuation",
    "Point",
    "grid_points",
    "point_nlp",
    "point_overrides",
    "previous_point",
    "solve_point",
    "write_rows",
]

WARM_STARTS = ("guess", "previous")


@dataclass(frozen=True)
class Point:
    path: str  # "p1=v1/p2=v2"
    values: dict  # parameter -> value, in declared order


def grid_points(grid, fmt, source, where):
    """[Point] of every combination of grid {parameter: [values]} (in the order given);
    fmt(value) -> its text in the path. Repeated points are an InputError naming `where`."""
    names = list(grid)
    for n in names:
        if not list(grid[n]):
            raise InputError(source, f"{where}.{n}", "at least one value")
    points = []
    for combo in itertools.product(*(list(grid[n]) for n in names)):
        values = dict(zip(names, combo))
        points.append(Point("/".join(f"{n}={fmt(v)}" for n, v in values.items()), values))
    paths = [p.path for p in points]
    if len(set(paths)) != len(paths):
        got = list(grid[names[0]]) if len(names) == 1 else {n: list(grid[n]) for n in names}
        raise InputError(source, where, "distinct values", got)
    return points


def check_warm_start(value, source, field):
    if value not in WARM_STARTS:
        raise InputError(source, field, f"one of {list(WARM_STARTS)}", value)
    return value


def previous_point(paths, path, warm_start):
    """The point (path) a `warm_start: previous` study starts `path` from: the one listed
    before it; None (the task's guess) for the first point or warm_start 'guess'."""
    k = list(paths).index(path)
    return paths[k - 1] if warm_start == "previous" and k > 0 else None


def point_overrides(values, ctx):
    """Case overrides of a point's build: each parameter's (registry), merged (dicts one
    level deep)."""
    out = {}
    for name, v in values.items():
        for k, ov in REGISTRY[name].overrides(v, ctx).items():
            out[k] = {**out[k], **ov} if isinstance(ov, dict) and isinstance(out.get(k), dict) else ov
    return out


def point_nlp(setup, values, ctx, task_kind=None, source="config", field="parameters"):
    """{NLP parameter: value} of a point, after each parameter's change of the built
    problem (bounds, in place); task_kind: check the parameters are that kind's."""
    out = {}
    for name, v in values.items():
        p = REGISTRY[name] if task_kind is None else lookup(name, task_kind, source, field)
        out.update(p.apply(setup, v, ctx))
    return out


class Continuation:
    """What carries over between the points of a study run in one process: the solutions
    of successful points (named trajectories, by point key) and one normalisation (the
    cost scales at the feasible solution of the first point whose feasibility stage
    succeeds; scales(setup, x, params) -> {cost_scale:*: value})."""

    def __init__(self, scales):
        self.scales = scales
        self.shared = None
        self.optima = {}  # point key -> named trajectory

    def params(self, params):
        """The point's NLP parameters with the shared normalisation (once it exists)."""
        return {**params, **(self.shared or {})}

    def keep(self, setup, key, x, result=None):
        """Keep a successful point's solution x as a start for later points (with its
        multipliers when `result`, its optimal stage's dict, is given)."""
        from predyn.tasks.named import named_trajectory

        self.optima[key] = named_trajectory(setup, x, result)
        return self.optima[key]

    def start(self, key):
        """The kept solution of point `key` (None: the task's initial guess)."""
        return None if key is None else self.optima.get(key)


def solve_point(cont, setup, params, solve, progress, start):
    """Both stages of one point: solve(setup, params with the shared normalisation,
    progress, start); the first feasible solution sets the normalisation. Returns
    (stages {name: result}, wall time [s] of the solve call, the parameters given)."""
    given = cont.params(params)
    t0 = time.perf_counter()
    stages = dict(solve(setup, given, progress, start))
    wall = time.perf_counter() - t0
    feas = stages["feasible"]
    if cont.shared is None and feas["success"]:
        cont.shared = {k: float(v) for k, v in cont.scales(setup, feas["x"], given).items()}
    return stages, wall, given


def write_rows(path, df, column_units, metadata):
    """A study table: the registry's units for parameter columns, `column_units` for the
    plug-in's (others: no unit)."""
    from predyn.io.tables import write_table

    units = {c: REGISTRY[c].unit if c in REGISTRY and c not in column_units else column_units.get(c, "") for c in df.columns}
    return write_table(path, df, units, metadata)
