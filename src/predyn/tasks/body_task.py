"""A whole-body task file (walking, stairs, running: schema `wholebody_task`; lifting:
`lifting_task`): read and validated, each case merged over the task-level keys, and every
name it gives (DOF patterns, points, contact groups, phases, times, IPOPT options) checked
against its model and phases before any build. Shared by every task kind's plug-in
(predyn.tasks.wholebody, predyn.tasks.lifting) and the one builder (predyn.tasks.body_case).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from predyn.errors import InputError
from predyn.predict.catalogue import term_schema
from predyn.predict.solver import ipopt_option_error
from predyn.predict.terms import glob_match
from predyn.schemas import read_yaml, validate
from predyn.tasks.phases import phase_names, phase_table


# -- task file --------------------------------------------------------------------------
@dataclass(frozen=True)
class WholeBodyTask:
    path: Path
    data: dict
    cases: dict

    @property
    def name(self):
        return self.data["task"]

    def case(self, name):
        if name not in self.cases:
            raise InputError(self.path, "cases", f"a case named one of {sorted(self.cases)}", name)
        return self.cases[name]


def merge_over(base, over):
    out = copy.deepcopy(base)
    for k, v in over.items():
        out[k] = merge_over(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else copy.deepcopy(v)
    return out


def load_task_cases(path, schema, case_keys):
    """A whole-body task file validated against `schema`, each case merged over the
    task-level `case_keys` and its terms checked against their own types' schemas."""
    path = Path(path)
    data = read_yaml(path)
    validate(data, schema, path)
    cases = {}
    for k, c in enumerate(data["cases"]):
        if c["name"] in cases:
            raise InputError(path, f"cases.{k}.name", "a case name used once", c["name"])
        case = merge_over({key: data[key] for key in case_keys if key in data}, {key: v for key, v in c.items() if key not in ("name", "add_terms")})
        case["name"] = c["name"]
        # add_terms: appended to the terms (the task's, or the case's own `terms`)
        case["terms"] = [*case.get("terms", []), *copy.deepcopy(c.get("add_terms", []))]
        _check_terms(case["terms"], path, f"cases.{k}")
        cases[c["name"]] = case
    task = WholeBodyTask(path, data, cases)
    check_task_names(task)
    return task


def case_term_specs(case, path, root):
    """The case's term specs in order, as (k, spec) with k the index in its terms list:
    the rule-identify weights of `weights_from` set on the cost terms they name, then the
    case's `term_options` (term type or name -> fields set over the spec) and `weights`
    (cost-term name -> weight). Unknown names in either, or weights together with
    weights_from, are InputErrors naming the case's field."""
    from predyn.identify.weights import apply_weights_from

    where = f"cases.{case['name']}"
    weights = dict(case.get("weights", {}))
    named = {s.get("name") for s in case["terms"] if s.get("mode") == "cost"}
    if set(weights) - named:
        raise InputError(path, f"{where}.weights", f"names of cost terms ({sorted(n for n in named if n)})", sorted(set(weights) - named))
    options = dict(case.get("term_options", {}))
    known = {s["type"] for s in case["terms"]} | {s.get("name") for s in case["terms"]}
    if set(options) - known:
        raise InputError(path, f"{where}.term_options", f"term types or names of the task ({sorted(k for k in known if k)})",
                         sorted(set(options) - known))
    if case.get("weights_from") and weights:
        raise InputError(path, f"{where}.weights_from", "either weights or weights_from, not both", sorted(weights))
    for k, spec in enumerate(apply_weights_from(case, path, root)):
        spec = dict(spec)
        for key in (spec["type"], spec.get("name")):
            spec.update(options.get(key, {}))
        if spec.get("mode") == "cost" and spec.get("name") in weights:
            spec["weight"] = float(weights[spec["name"]])
        yield k, spec


def _check_terms(terms, path, where):
    """Each term entry against its own type's schema (predyn.predict.terms.term_schema)."""
    schema = term_schema()
    for k, spec in enumerate(terms):
        validate(spec, schema, path, prefix=f"{where}.terms.{k}")


# -- names checked at parse time: a name or pattern that matches nothing is an error ----
NAMED_TIMES = {"wholebody": ("start", "end", "mid_swing", "heel_strike"), "lifting": ("start", "end")}


def model_for_checks(task):
    """The task's model file, read and validated at parse time (cached per file version):
    a missing or bad model stops the run before any job."""
    from predyn.tasks.spec import _model_once, _model_path

    mpath = _model_path(task.data, task.path, None)
    return mpath, _model_once(str(mpath), str(mpath.resolve()), mpath.stat().st_mtime_ns)


def _close(name, names):
    import difflib

    hits = difflib.get_close_matches(str(name).replace("*", ""), list(names), n=3, cutoff=0.5)
    return f" (close: {', '.join(hits)})" if hits else ""


def check_patterns(patterns, names, file, field, what, of=""):
    """Every shell pattern of `patterns` matches at least one of `names` (`what` they are,
    `of` whose: ' of model X')."""
    for pat in patterns:
        if not glob_match(names, [pat]):
            raise InputError(file, f"{field}.{pat}" if isinstance(patterns, dict) else field,
                             f"a {what} name or pattern matching at least one {what}{of}{_close(pat, names)}", pat)


def _check_ipopt(opts, file, field):
    """IPOPT options of a task field, checked by constructing a one-variable solver (CasADi
    rejects an unknown name or a value of the wrong type there: predict.solver)."""
    if not opts or ipopt_option_error(opts) is None:
        return
    for k, v in opts.items():
        msg = ipopt_option_error({k: v})
        if msg is not None:
            unknown = "No such IPOPT option" in msg
            raise InputError(file, f"{field}.{k}", "an IPOPT option name (see the IPOPT options reference)" if unknown
                             else f"a value of IPOPT option {k}'s type ({msg.split(':')[-1].strip() or msg})", v if not unknown else k)


def check_task_names(task):
    """The names a whole-body or lifting task file gives (DOF patterns, points, contact
    groups, phases, times, IPOPT options) against its model and its phases: each must
    match something, else an InputError naming file, field and the name. Read once per
    load, before any build."""
    data, path = task.data, task.path
    kind = data.get("kind", "wholebody")
    mfile, model = model_for_checks(task)
    dofs = list(model.dof_names)
    points = {p.name: p for p in model.points}
    contact_points = [n for n, p in points.items() if p.kind == "contact"]
    of = f" of model {model.name} ({mfile})"

    def point(name, field, contact=False):
        pool = contact_points if contact else points
        if name not in pool:
            what = "a contact point" if contact else "a point"
            raise InputError(path, field, f"{what} of model {model.name} ({mfile}){_close(name, pool)}", name)

    if "torque_limits_Nm" in data and isinstance(data["torque_limits_Nm"], dict):
        check_patterns({k: v for k, v in data["torque_limits_Nm"].items() if k != "default"}, dofs, path, "torque_limits_Nm", "DOF", of)
    for j, pat in enumerate(data.get("symmetry", {}).get("negate", [])):
        check_patterns([pat], dofs, path, f"symmetry.negate.{j}", "DOF", of)
    if kind == "wholebody":
        for j, pat in enumerate(data.get("freeze", [])):
            check_patterns([pat], dofs, path, f"freeze.{j}", "DOF", of)
        groups = data["contact_groups"]
        for g, pts in groups.items():
            for j, p in enumerate(pts):
                point(p, f"contact_groups.{g}.{j}", contact=True)
    raw = data["cases"]
    for k, (name, case) in enumerate(task.cases.items()):
        own = raw[k]

        def where(key, own=own, k=k):
            return f"cases.{k}.{key}" if key in own else key

        for j, pat in enumerate(case.get("freeze", []) if kind != "wholebody" else []):
            check_patterns([pat], dofs, path, f"{where('freeze')}.{j}", "DOF", of)
        for kind_ in ("ramp", "bump"):
            for pat in case.get("initial", {}).get(kind_, {}):
                check_patterns([pat], dofs, path, f"{where('initial')}.{kind_}.{pat}", "DOF", of)
        for j, det in enumerate(case.get("initial", {}).get("normative", {}).get("dofs", [])):
            if f"{det}_l" not in dofs and f"{det}_r" not in dofs:
                raise InputError(path, f"{where('initial')}.normative.dofs.{j}", f"a DOF name without its _l/_r side{_close(det, dofs)}", det)
        for j, ld in enumerate(case.get("loads", [])):
            if "point" in ld:
                point(ld["point"], f"{where('loads')}.{j}.point")
            elif ld.get("frame") not in dofs:
                raise InputError(path, f"{where('loads')}.{j}.frame", f"a joint frame of model {model.name}{_close(ld.get('frame'), dofs)}", ld.get("frame"))
        for j, p in enumerate(case.get("feet", {}).get("points", [])):
            point(p, f"{where('feet')}.points.{j}", contact=True)
            if not p.endswith(("_l", "_r")):
                raise InputError(path, f"{where('feet')}.points.{j}", "a contact point of one foot (name ending in _l or _r)", p)
        if kind == "wholebody":
            gait = case["gait"]
            phase_table(gait, groups, path, where("gait"))
            phases = phase_names(gait)
        else:
            phases = ["stance"]
        named = NAMED_TIMES.get(kind, ("start", "end"))
        for j, spec in enumerate(case["terms"]):
            tf = f"{where('terms')}.{j}"
            for i, ph in enumerate(spec.get("phases", [])):
                if ph not in phases:
                    raise InputError(path, f"{tf}.phases.{i}", f"a phase of the task ({', '.join(phases)}){_close(ph, phases)}", ph)
            at = spec.get("at")
            for i, a in enumerate(at if isinstance(at, list) else [] if at is None else [at]):
                af = f"{tf}.at" + (f".{i}" if isinstance(at, list) else "")
                if isinstance(a, str) and a not in named:
                    raise InputError(path, af, f"a time in [0, 1] of T or one of {', '.join(named)}{_close(a, named)}", a)
                if not isinstance(a, str) and not 0.0 <= float(a) <= 1.0:
                    raise InputError(path, af, f"a time in [0, 1] of T or one of {', '.join(named)}", a)
            t = spec["type"]
            if t == "foot_clearance" and spec.get("points") == "trailing_heel":
                if kind != "wholebody" or at != "heel_strike":
                    raise InputError(path, f"{tf}.points", "a list of points (trailing_heel names the foot on the ground at a "
                                     "walking task's at: heel_strike)", spec["points"])
            elif t == "foot_clearance":
                for i, p in enumerate(spec.get("points", [])):
                    point(p, f"{tf}.points.{i}")
            elif t == "self_avoidance":
                for i, pr in enumerate(spec.get("pairs", [])):
                    for key in ("a", "b"):
                        point(pr[key], f"{tf}.pairs.{i}.{key}")
            elif t == "arm_leg_coupling":
                for i, pr in enumerate(spec.get("pairs", [])):
                    for m, p in enumerate(pr):
                        point(p, f"{tf}.pairs.{i}.{m}")
            elif t == "point_position":
                for p in spec["targets"] if isinstance(spec.get("targets"), dict) else []:
                    point(p, f"{tf}.targets.{p}")
                for p in spec.get("point_tolerance_m", {}):
                    point(p, f"{tf}.point_tolerance_m.{p}")
            elif t == "box_clearance":
                for i, sph in enumerate(spec.get("spheres", [])):
                    for m, p in enumerate(sph.get("points", [])):
                        point(p, f"{tf}.spheres.{i}.points.{m}")
            elif t == "dof_value" and spec.get("dof") not in dofs:
                raise InputError(path, f"{tf}.dof", f"a DOF of model {model.name}{_close(spec.get('dof'), dofs)}", spec.get("dof"))
        for key in ("ipopt", "ipopt_feasible", "ipopt_optimal"):
            if key in own:
                _check_ipopt(own[key], path, f"cases.{k}.{key}")
    for key in ("ipopt", "ipopt_feasible", "ipopt_optimal"):
        _check_ipopt(data.get(key, {}), path, key)


# -- per-DOF values ---------------------------------------------------------------------
def per_dof_patterns(spec, names, default, what, path):
    """Per-DOF values from a mapping of shell patterns (first match wins) or a scalar."""
    if isinstance(spec, (int, float)):
        return np.full(len(names), float(spec))
    out = []
    for n in names:
        hit = [v for pat, v in spec.items() if pat != "default" and glob_match([n], [pat])]
        if hit:
            out.append(float(hit[0]))
        elif "default" in spec:
            out.append(float(spec["default"]))
        elif default is not None:
            out.append(default)
        else:
            raise InputError(path, what, f"a value for DOF {n} (or a 'default')")
    return np.asarray(out)


