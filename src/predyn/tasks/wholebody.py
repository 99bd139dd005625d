"""Whole-body tasks with ground contact (walking; FORMULATION sec. 9, book ch. 7): a task
file (schema `wholebody_task.schema.yaml`) becomes phases with contact tables, a list of
terms from the catalogue (predyn.predict.terms) and an AssembledNLP over the spline layout
of the active DOFs; run as feasibility (J = constant) then optimal, warm started by name.
"""

from __future__ import annotations

import copy
import dataclasses
import time
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from predyn.dynamics import ExternalLoad, make_dynamics
from predyn.dynamics import ground
from predyn.errors import InputError
from predyn.model import load_model
from predyn.predict.assembled import AssembledNLP, Layout, NodeGroup
from predyn.predict.bspline import breakpoints_at
from predyn.predict.dynamics_split import closed_form_available, inner_jacobian
from predyn.predict.evaluation import Body, NodeData, Parameters, generic_posture, independent_rows, point_jacobians
from predyn.predict.gait_terms import ReactionSwitch
from predyn.predict.solver import ipopt_option_error
from predyn.predict.catalogue import term_from_spec, term_schema
from predyn.predict.term_base import TaskData, TermContext, cost_term_names
from predyn.predict.terms import glob_match
from predyn.schemas import read_yaml, validate
from predyn.tasks.phases import build_phases, end_instant, mirror_name, phase_names, phase_table, swing_start

LB_TO_KG = 0.45359237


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


WALKING_CASE_KEYS = ("gait", "transcription", "loads", "terms", "initial", "ipopt", "ipopt_feasible", "ipopt_optimal", "dynamics",
                     "frozen_as_bounds", "body", "passive_moments", "weights_from", "normalise_objectives", "weights", "term_options")


def case_model(task, case, root):
    """The task's model file, or the whole-body model built for the case's `body`
    (stature_m, mass_kg, sex: predyn.model.anthropometry)."""
    if "body" in case:
        from predyn.model.anthropometry import whole_body_model
        from predyn.model.skeleton import model_from_dict

        b = case["body"]
        return model_from_dict(whole_body_model(float(b["stature_m"]), float(b["mass_kg"]), b.get("sex", "male")),
                               file=f"{task.path} (body {b})")
    return load_model(Path(root) / task.data["model"])


def case_passive(case, model, path, root):
    """The case's passive joint moments (predyn.dynamics.passive), or None."""
    spec = case.get("passive_moments")
    if not spec:
        return None
    from predyn.dynamics.passive import load_passive_moments

    return load_passive_moments(spec, model, path, root=root)


def body_strength_scale(task, case):
    """Factor on the task's torque limits for the case's body: (m h) / (m0 h0) with m0, h0
    the task's `torque_limits_body` (peak joint strength as c1 m g h, Anderson et al. 2007's
    form); 1 when the case keeps the task's body or the task states no reference."""
    ref = task.data.get("torque_limits_body")
    if "body" not in case or ref is None:
        return 1.0
    b = case["body"]
    return float(b["mass_kg"]) * float(b["stature_m"]) / (float(ref["mass_kg"]) * float(ref["stature_m"]))


def load_wholebody_task(path):
    return load_task_cases(path, "wholebody_task", WALKING_CASE_KEYS)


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
NAMED_TIMES = {"wholebody": ("start", "end", "mid_swing"), "lifting": ("start", "end")}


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
            if t == "foot_clearance":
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
            elif t == "point_position" and isinstance(spec.get("targets"), dict):
                for p in spec["targets"]:
                    point(p, f"{tf}.targets.{p}")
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


def is_wholebody_task(path):
    try:
        return read_yaml(path).get("kind") == "wholebody"
    except Exception:  # noqa: BLE001 - not ours to judge here
        return False


# -- building ---------------------------------------------------------------------------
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


@dataclass
class WholeBodySetup:
    task: WholeBodyTask
    case: dict
    model: object
    body: Body
    layout: Layout
    phases: list
    params: Parameters
    nlp: AssembledNLP
    terms: list
    gait: dict
    initial: dict
    p_default: np.ndarray
    build_s: float
    data_dir: Path | None = None

    @property
    def name(self):
        return self.case["name"]

    @property
    def summary_columns(self):
        """Task-specific columns of summary.parquet."""
        out = {"speed_m_s": float(self.gait["speed_m_s"]), "step_length_m": float(self.gait["step_length_m"])}
        if "rise_m" in self.gait:
            out["rise_m"] = float(self.gait["rise_m"])
        return out

    def initial_guess(self):
        return initial_guess(self)

    # -- outputs beyond the common tables (predyn.tasks.wholebody_run.write_case) ----------
    @property
    def summary_units(self):
        units = {"speed_m_s": "m/s", "step_length_m": "m", "zmp_inside_share": "", "min_zmp_margin_m": "m",
                 "max_torque_limit_ratio": "", "max_torque_limit_ratio_dof": "", "vertical_impulse_ratio": "",
                 "peak_vertical_grf_bw": "body weights", "flight_share": "", "max_flight_reaction_rel": ""}
        return {**units, "rise_m": "m"} if "rise_m" in self.gait else units

    def summary_measures(self, ev):
        """Checks of a solved stage on the profile grid (summary columns): the share of
        points with the ZMP inside its phase's polygon, the smallest margin, the vertical
        impulse, peak vertical reaction and flight residual (wholebody_run.gait_checks), the
        largest |active torque| / torque limit over the actuated DOFs (the limits are held at
        the constraint points only) with its DOF."""
        from predyn.tasks.wholebody_run import gait_checks, zmp_checks

        return {**zmp_checks(ev), **gait_checks(self, ev), **self.torque_limit_measures(ev)}

    def torque_limit_measures(self, ev):
        """The largest |active torque| / torque limit on the profile grid and its DOF (the
        limits are held at the constraint points only, the knots where `grid: knots`);
        {} without torque limits."""
        if "torque_limit" not in self.params:
            return {}
        act = self.body.actuated
        # the limits bound the active torques (the net ones less the passive moments)
        ratio = np.abs(ev["tau_active"][act]) / np.asarray(ev["p"][self.params.slice("torque_limit")])[:, None]
        k = int(np.argmax(np.max(ratio, axis=1)))
        return {"max_torque_limit_ratio": float(ratio.max()), "max_torque_limit_ratio_dof": self.model.dof_names[act[k]]}

    def extra_tables(self, ev):
        """{output name: (DataFrame, units)} written beside the common tables."""
        return {}

    def write_recording(self, ev, path, properties):
        from predyn.tasks.wholebody_run import write_walking_recording

        write_walking_recording(self, ev, path, properties)

    def write_figures(self, ev, rows, directory):
        from predyn.tasks.walking_figures import walking_figures

        walking_figures(self, ev, rows, directory)


def neutral_points(model, dyn):
    n = model.ndof
    pos = np.asarray(dyn.points(model.neutral, np.zeros(n), np.zeros(n))[0])
    return {p.name: pos[:, k] for k, p in enumerate(model.points)}


def build_wholebody_case(task, case_name, root=".", progress=None, overrides=None, data_dir=None):
    """Build the AssembledNLP of one case (task: WholeBodyTask or a path). data_dir: the
    published data (normative curves for the initial guess; optional)."""
    t_build = time.perf_counter()
    task = task if isinstance(task, WholeBodyTask) else load_wholebody_task(task)
    case = merge_over(task.case(case_name), overrides or {})
    data, path = task.data, task.path
    model = case_model(task, case, root)
    gait = dict(case["gait"])
    L, V = float(gait["step_length_m"]), float(gait["speed_m_s"])
    steps = int(gait.get("steps", 1))
    T = steps * L / V
    names = model.dof_names
    frozen = set(glob_match(names, data.get("freeze", [])))
    # frozen DOFs are constants in the graph; `frozen_as_bounds` keeps them as variables
    # with equal bounds instead (the benchmark's comparison variant)
    as_bounds = bool(case.get("frozen_as_bounds", False))
    active = [i for i, n in enumerate(names) if as_bounds or (n not in frozen and model.joints[i].upper > model.joints[i].lower)]
    params = Parameters()
    params.add("objective_weight", 1.0)
    params.add("objective_scale", 1.0)
    loads, load_names = [], []
    for k, ld in enumerate(case.get("loads", [])):
        if "point" in ld:
            try:
                pt = model.point(ld["point"])
            except Exception:  # noqa: BLE001
                raise InputError(path, f"loads.{k}.point", f"a point of model {model.name}", ld["point"]) from None
            frame, position = pt.frame, pt.position
        else:
            if ld.get("frame") not in names:
                raise InputError(path, f"loads.{k}.frame", f"a joint frame of model {model.name}", ld.get("frame"))
            frame, position = names.index(ld["frame"]), tuple(float(v) for v in ld["position_m"])
        loads.append(ExternalLoad(ld["name"], frame, position))
        load_names.append(ld["name"])
        force = np.asarray(ld.get("force_N", [0.0, -float(ld.get("mass_lb", 0.0)) * LB_TO_KG * model.gravity_magnitude, 0.0]), float)
        params.add(f"load:{ld['name']}", force, "N")
    # the spatial RNEA: same torques as the recursive Lagrangian (tests/test_dynamics_spatial.py),
    # a Hessian of lambda^T tau half the size (benchmarks/bench_dynamics_formulations.py)
    dyn = make_dynamics(model, loads, formulation=case.get("dynamics", "spatial"))
    passive = case_passive(case, model, path, root)
    npos = neutral_points(model, dyn)
    # a generic posture near neutral (fixed seed) for the rank tests of contact rows. (At
    # the step's optimum two touch-down rows at u = alpha are dependent, the foot being
    # flat; rank tests at the neutral posture avoid that but ended in worse optima: step
    # J 0.2581 against 0.2510, speed_1.0 0.311 against 0.298: measured.)
    q_generic = generic_posture(model, active)
    contact_names = [p.name for p in model.points if p.kind == "contact"]
    jacs = point_jacobians(dyn, active, q_generic, contact_names)
    phases = build_phases(model, data["contact_groups"], gait, path, jacs)
    # with a flight, stance starts and ends at F_y = 0: the foot's reaction as a wrench
    # a free double support: the touch-down foot's wrench (6 channels) in every node's inputs
    n_extra = REACTION_CHANNELS if any(ph.free_reaction for ph in phases) else 0
    body = Body(model, dyn, active, model.neutral, params, load_names, passive=passive,
                reaction_as_wrench=any(not ph.supports for ph in phases), extra_channels=n_extra)
    act_names = [names[i] for i in active]
    actuated_names = [names[i] for i in body.actuated]
    tl = per_dof_patterns(data["torque_limits_Nm"], actuated_names, None, "torque_limits_Nm", path) if "torque_limits_Nm" in data else None
    if tl is not None:
        tl = tl * body_strength_scale(task, case)

    # mirror map for symmetry, foot targets from the neutral stance
    neg = data.get("symmetry", {}).get("negate", [])
    rise = float(gait.get("rise_m", 0.0))  # stairs: the step ends one riser higher
    adv = {"pelvis_tx": L, **({"pelvis_ty": rise} if rise else {})}
    mirror = []
    for n in act_names:
        partner = mirror_name(n)
        if partner not in act_names:
            raise InputError(path, "freeze", f"DOF {n} and its mirror {partner} both active or both frozen")
        sign = -1.0 if glob_match([n], neg) else 1.0
        if steps == 2:  # a stride repeats itself (cyclic), two step lengths ahead
            mirror.append((act_names.index(n), 1.0, 2.0 * adv.get(n, 0.0)))
        else:
            mirror.append((act_names.index(partner), sign, adv.get(n, 0.0)))
    groups = data["contact_groups"]
    heel_x = {s: np.mean([npos[p][0] for p in groups[f"heel_{s}"]]) for s in "lr"}
    heel_z = {s: np.mean([npos[p][2] for p in groups[f"heel_{s}"]]) for s in "lr"}
    # step width: each foot moved sideways by half the change from the neutral stance's
    width0 = abs(heel_z["l"] - heel_z["r"])
    half = 0.5 * (float(gait["step_width_m"]) - width0) if "step_width_m" in gait else 0.0
    side_shift = {s: half * np.sign(heel_z[s] - 0.5 * (heel_z["l"] + heel_z["r"])) for s in "lr"}
    start_contacts = phase_table(gait, groups, path)[0]["contacts"]
    targets = {}
    for g in start_contacts:
        side = g[-1]
        shift = -heel_x["l"] if side == "l" else -L - heel_x["r"]
        for p in groups[g]:
            targets[p] = npos[p] + np.array([shift, 0.0, side_shift[side]])
    polygon_order = {}
    for ph in phases:
        if not ph.supports:
            continue
        if ph.name.endswith("_2"):
            polygon_order[ph.name] = [mirror_name(p) for p in reversed(polygon_order[ph.name[:-2]])]
            continue
        pts = list(ph.contact_points)
        xz = []
        for p in pts:
            side = p[-1]
            front = side == "l"  # the left foot is in front during this step
            shift = -heel_x["l"] if front else -L - heel_x["r"]
            xz.append((npos[p][0] + shift, npos[p][2]))
        order = ground.order_counter_clockwise(xz)
        polygon_order[ph.name] = [pts[i] for i in order]
    # the heel-strike instant mirrors the start (the mirror reverses the orientation); a
    # stride ends as it starts
    first = polygon_order[phases[0].name]
    polygon_order["heel_strike"] = list(first) if steps == 2 else [mirror_name(p) for p in reversed(first)]
    # each foot's own polygon per phase (the foot_cop balance condition of stairs)
    foot_polygons = {}
    for ph in phases:
        foot_polygons[ph.name] = {}
        for sup in ph.supports:
            pts = list(sup.points)
            order = ground.order_counter_clockwise([(npos[p][0], npos[p][2]) for p in pts])
            foot_polygons[ph.name][sup.side] = [pts[i] for i in order]
    # u = 1: the start mirrored (the mirror reverses the orientation); a stride ends as it starts
    foot_polygons["heel_strike"] = dict(foot_polygons[phases[0].name]) if steps == 2 else \
        {("l" if sd == "r" else "r"): [mirror_name(p) for p in reversed(o)] for sd, o in foot_polygons[phases[0].name].items()}
    task_data = TaskData(mirror=tuple(mirror), polygon_order=polygon_order, targets=targets, foot_polygons=foot_polygons, rise=rise,
                         speed_m_s=gait.get("speed_m_s"), root=str(root))
    ctx = TermContext(model, body, params, task_data, str(path), actuated_names, tl)
    terms = []
    for k, spec in case_term_specs(case, path, root):
        if spec["type"] == "point_position" and spec.get("targets") == "step_start":
            spec["targets"] = {p: v.tolist() for p, v in targets.items()}
            spec.setdefault("axes", ["x", "z"])
            # only the components not implied by the start phase's contact heights
            first = phases[0]
            held = [jacs[p][1] for p, h, _ in first.contact_rows if h]
            keep = independent_rows({(p, c): jacs[p][c] for p in targets for c in (0, 2)}, held)
            spec["per_point_axes"] = {p: [c for (q, c) in keep if q == p] for p in targets}
        if spec.get("at") == "mid_swing":
            # the swing of the foot that strikes at u = 1 (the right one)
            spec["at"] = (swing_start(phases[: len(phases) // steps], "r") * steps + 1.0) / 2.0 / steps
            if steps == 2 and spec["type"] == "dof_value":
                # the second step's swing leg: the other side, half a stride later
                twin = dict(spec, at=spec["at"] + 0.5, dof=mirror_name(spec["dof"]))
                terms.append(term_from_spec(twin, ctx))
        try:
            terms.append(term_from_spec(spec, ctx))
        except ValueError as err:
            raise InputError(path, f"cases.{case['name']}.terms.{k}", str(err), spec.get("type")) from None

    if any(not ph.supports for ph in phases) and not any(t.kind == "flight" for t in terms):
        # physics, not a choice: without contact nothing but gravity acts on the body
        terms.append(term_from_spec({"type": "flight", "mode": "path"}, ctx))
    free = [ph.name for ph in phases if ph.free_reaction]
    if free and not any(t.kind == "foot_cop" for t in terms):
        # physics too: each foot's own reaction acts inside that foot's contact
        terms.append(term_from_spec({"type": "foot_cop", "mode": "path", "phases": free}, ctx))
    trc = case["transcription"]
    n_cp = int(trc["control_points"])
    # knots: uniform, or with a knot at every phase switch (a flight's ballistic centre of
    # mass needs its own knot interval: a cubic's acceleration is linear between knots)
    inner = breakpoints_at([ph.start for ph in phases[1:]], n_cp - 3) if trc.get("knots", "uniform") == "phases" else None
    layout = Layout(tuple(act_names), n_cp, T, breakpoints=inner, extra_channels=n_extra)
    groups_out = assemble_groups(body, layout, phases, terms, trc, params, closed_end=False, end_phase="heel_strike")

    lbx, ubx = control_point_bounds(model, active, frozen, layout)
    if n_extra:
        lbx, ubx = reaction_channel_bounds(layout, phases, lbx, ubx)
    opts = {f"ipopt.{k}": v for k, v in case.get("ipopt", {}).items()}
    nlp = AssembledNLP(layout, groups_out, params.size, lbx, ubx, options=opts, progress=progress,
                       compiler=trc.get("compile", "none"), hessian=trc.get("hessian", "split"),
                       id_jacobian=trc.get("id_jacobian", "ad"), cost_hessian=trc.get("cost_hessian", "exact"))
    setup = WholeBodySetup(task, case, model, body, layout, phases + [end_instant(model, phases, jacs, rise)], params, nlp, terms, gait,
                           case.get("initial", {}),
                           params.pack(), 0.0, None if data_dir is None else Path(data_dir))
    setup.build_s = time.perf_counter() - t_build
    return setup


PER_FOOT_TERMS = ("foot_cop", "friction", "free_moment")  # rows on each foot's own reaction
REACTION_CHANNELS = 6  # a free double support's touch-down foot: F / body weight (3), M_0 / (body weight x 1 m) (3)
REACTION_BOUND = 5.0  # |channel| bound: 5 body weights (m), far above a walk's reactions


def reaction_channel_bounds(layout, phases, lbx, ubx):
    """Bounds with the extra (reaction) channels' control points appended: free (within
    REACTION_BOUND) where the control point's basis function reaches into a phase with a
    free reaction, zero elsewhere (those do not enter any node)."""
    u = np.concatenate([np.linspace(ph.start, ph.end, 41)[1:-1] for ph in phases if ph.free_reaction])
    used = np.abs(layout.spline.basis(u)).max(axis=0) > 1e-12  # (M,)
    ne = layout.extra_channels
    hi = np.repeat(np.where(used, REACTION_BOUND, 0.0), ne)  # column-major (ne, M)
    return np.concatenate([lbx, -hi]), np.concatenate([ubx, hi])


def control_point_bounds(model, active, frozen, layout):
    """Variable bounds (n_x,): joint limits on the control points (a B-spline stays in
    the convex hull of its control points, so this is sufficient for the limits)."""
    names = model.dof_names
    lo = np.array([model.joints[i].neutral if names[i] in frozen else model.joints[i].lower for i in active])
    hi = np.array([model.joints[i].neutral if names[i] in frozen else model.joints[i].upper for i in active])
    return np.tile(lo, layout.n_control), np.tile(hi, layout.n_control)


def name_cost_terms(terms, params):
    """Give each cost term a name (its own, else its kind, numbered when repeated) and
    declare its weight and normaliser as NLP parameters `cost_weight:<name>` (default
    the file's weight) and `cost_scale:<name>` (default 1): a weighted sum of objectives
    changes by parameters only (a Pareto study reuses one build)."""
    cost = [t for t in terms if t.mode == "cost"]
    for t, name in zip(cost, cost_term_names([(t.kind, t.name) for t in cost])):
        t.name = name
    names = [t.name for t in cost]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ValueError(f"cost terms named more than once: {dup}")
    for t in cost:
        params.add(f"cost_weight:{t.name}", t.weight)
        params.add(f"cost_scale:{t.name}", 1.0)


def assemble_groups(body, layout, phases, terms, trc, params, closed_end, end_phase=None):
    """Node groups of a whole-body problem over `layout`: per phase, its path terms at the
    constraint points (knots, `between` points per knot interval, the phase bounds and
    `phase_points` inside each phase; contact rows as touch-down then hold), its cost terms
    at the Gauss points, and each endpoint term (and cost term with `at`) at its times.
    A phase holds [start, end); with `closed_end` the last one holds u = 1 too (a task
    without a mirror condition at T); else u = 1 is a contact switch into the phase named
    `end_phase` (walking's heel strike)."""
    name_cost_terms(terms, params)
    n_p = params.size
    spline = layout.spline
    T = layout.duration
    cgrid = spline.constraint_grid(int(trc["between"]))
    knots = np.round(spline.breakpoints, 12)
    bnds = sorted({0.0, 1.0, *[ph.start for ph in phases], *[ph.end for ph in phases]})
    # `phase_points` equally spaced points inside every phase as well, so that a short
    # phase (double support: 20 % of the step) is not held at its first point only
    k_in = int(trc.get("phase_points", 0))
    inner = [ph.start + (ph.end - ph.start) * (j + 1) / (k_in + 1) for ph in phases for j in range(k_in)]
    cgrid = np.unique(np.round(np.concatenate([cgrid, bnds, inner]), 12))
    ug, wg = spline.gauss_grid(int(trc["gauss"]))
    groups_out = []

    def phase_path_nodes(ph):
        # half-open [start, end): a node at a contact switch belongs to the new phase
        # (whose rows describe the new contact without redundancy); in walking u = 1 is
        # the mirror of u = 0 by symmetry, so it carries no rows of its own
        last = closed_end and ph is phases[-1]
        return cgrid[(cgrid >= ph.start) & ((cgrid <= ph.end) if last else (cgrid < ph.end))]

    def phase_of(u):
        for ph in phases:
            if ph.start <= u < ph.end:
                return ph
        return phases[-1]

    na = len(body.active)
    at_quad = trc.get("dynamic_constraints", "grid") == "quadrature"
    for k_ph, ph in enumerate(phases):
        # the phase ending where this one starts: terms held on closed phases (the ZMP)
        # take both phases' rows at this first node
        prev = phases[k_ph - 1] if k_ph > 0 and np.isclose(phases[k_ph - 1].end, ph.start) else None
        periodic_start = ph.start == 0.0 and not closed_end
        # path terms at the constraint points; with `dynamic_constraints: quadrature` the
        # ones reading the dynamics go to the quadrature points instead, where the cost
        # computes the dynamics anyway
        path = [t for t in terms if t.mode == "path" and not (at_quad and t.needs_dynamics) and t.applies_to(ph)]
        contact = [t for t in path if t.kind == "contact"]
        path = [t for t in path if t.kind != "contact"]
        nodes = phase_path_nodes(ph)
        # equality rows of one point at more nodes than control points are nearly
        # dependent (the same Jacobian times different basis rows): such terms can be
        # held at the knots (`grid: knots`), and within a tolerance between them
        # (`interior_knots`: not at u = 0, 1, where endpoint terms may fix the same rows)
        for grid in ("knots", "interior_knots", "between_knots"):
            sub = [t for t in path if t.grid == grid]
            on_knot = np.isin(np.round(nodes, 12), knots)
            at = nodes[on_knot & (nodes > 0.0) & (nodes < 1.0)] if grid == "interior_knots" else nodes[on_knot == (grid == "knots")]
            if sub and at.size:
                groups_out.append(_group(f"path_{ph.name}_{grid}", body, sub, [], ph, at[:, None], np.zeros(at.size), n_p, na))
        path = [t for t in path if t.grid == "all"]
        last = closed_end and ph is phases[-1]
        if nodes.size and (path or contact):
            # the first node: touch-down rows with the other path terms; the later ones
            groups_out.append(_group(f"path_{ph.name}_first", body, contact + _at_start(path, prev, ph, periodic_start), [], ph,
                                     nodes[:1, None], np.zeros(1), n_p, na))
            if nodes.size > 1 and path:
                groups_out.append(_group(f"path_{ph.name}", body, path, [], ph, nodes[1:, None], np.zeros(nodes.size - 1), n_p, na))
            if nodes.size > 1 and contact:
                pairs = np.column_stack([np.full(nodes.size - 1, nodes[0]), nodes[1:]])
                hold = [dataclasses.replace(t, role="hold") for t in contact]
                groups_out.append(_group(f"contact_hold_{ph.name}", body, hold, [], ph, pairs, np.zeros(nodes.size - 1), n_p, na))
        dyn_terms = [t for t in terms if t.mode == "path" and at_quad and t.needs_dynamics and t.applies_to(ph)]
        cost_terms = [t for t in terms if t.mode == "cost" and t.at is None and t.applies_to(ph)]
        # dynamics terms with `grid: knots`: held at the knots inside the phase and its
        # ends only, not at the quadrature points (fewer rows; the output grid checks them)
        for t in dyn_terms:
            if t.grid not in ("all", "knots"):
                raise ValueError(f"term {t.kind!r}: grid {t.grid!r} for a term that reads the dynamics; use 'all' or 'knots'")
        dyn_quad = [t for t in dyn_terms if t.grid != "knots"]
        sel = np.array([phase_of(u) is ph for u in ug])
        if (cost_terms or dyn_terms) and sel.any():
            us, ws = ug[sel], T * wg[sel]
            inner = [u for u in knots if ph.start < u < ph.end and not np.any(np.isclose(us, u))]
            if len(dyn_quad) < len(dyn_terms):
                if cost_terms or dyn_quad:
                    groups_out.append(_group(f"dynamics_{ph.name}", body, dyn_quad, cost_terms, ph, us[:, None], ws, n_p, na))
                if inner:
                    groups_out.append(_group(f"dynamics_{ph.name}_knots", body, dyn_terms, [], ph, np.array(inner)[:, None],
                                             np.zeros(len(inner)), n_p, na))
            else:
                if dyn_terms:
                    # the knots inside the phase too (weight 0 in the cost): a cubic's
                    # accelerations, and with them the ZMP, have a kink there
                    us, ws = np.concatenate([us, inner]), np.concatenate([ws, np.zeros(len(inner))])
                groups_out.append(_group(f"dynamics_{ph.name}", body, dyn_terms, cost_terms, ph, us[:, None], ws, n_p, na))
        if dyn_terms:
            # the phase's ends: the quadrature points stop short of them, where a rest
            # start or end has its largest accelerations and a contact switches
            first = _at_start(dyn_terms, prev, ph, periodic_start)
            if ph.free_reaction:
                # the touch-down foot's wrench is zero there (ReactionSwitch): its per-foot
                # rows would all be active at zero, dependent on those equalities
                first = [t for t in first if t.kind not in PER_FOOT_TERMS]
            groups_out.append(_group(f"dynamics_{ph.name}_first", body, first, [], ph, np.array([[ph.start]]), np.zeros(1), n_p, na))
            if last:
                groups_out.append(_group(f"dynamics_{ph.name}_last", body, dyn_terms, [], ph, np.array([[ph.end]]), np.zeros(1), n_p, na))
        # a periodic task's switch at u = 1 (walking's heel strike, into `end_phase`;
        # the symmetry ties u = 0 to it)
        if ph is phases[-1] and not closed_end:
            closing = [t.at_switch(ph.name, end_phase) for t in path + dyn_terms if t.closed_phase]
            if closing:
                groups_out.append(_group(f"path_{ph.name}_end", body, closing, [], ph, np.array([[ph.end]]), np.zeros(1), n_p, na))
    for ph in phases:
        if ph.free_reaction:
            # the reactions continuous through the double support's switches
            for at_end, u in ((False, ph.start), (True, ph.end)):
                groups_out.append(_group(f"reaction_switch_{ph.name}_{'end' if at_end else 'start'}", body,
                                         [ReactionSwitch(at_end=at_end)], [], ph, np.array([[u]]), np.zeros(1), n_p, na))
    times_named = {"start": 0.0, "end": 1.0}
    for k, t in enumerate(terms):
        if t.mode == "endpoint" or (t.mode == "cost" and t.at is not None):
            us = np.array([[times_named.get(a, a) for a in t.at]], float)
            ph = phase_of(us[0, 0])
            con, cost = ([t], []) if t.mode == "endpoint" else ([], [t])
            groups_out.append(_group(f"{t.kind}_{k}", body, con, cost, ph, us, np.ones(1), n_p, na))
    return groups_out


def _at_start(terms, prev, phase, periodic_start):
    """The terms at a phase's first node: those held on closed phases at the switch from
    `prev` (the rows of both phases), or left out at a periodic task's u = 0 (held at
    u = 1, which the symmetry or cycle ties to it)."""
    if periodic_start:
        return [t for t in terms if not t.closed_phase]
    return [t.at_switch(prev.name, phase.name) if prev is not None and t.closed_phase else t for t in terms]


def _node_outputs(nodes, con_terms, cost_terms, p):
    """(g, c, r, lb, ub, scale, labels) of a node group over its NodeData `nodes`."""
    phase = nodes[0].phase
    rows, lbs, ubs, scales, labels = [], [], [], [], []
    for t in con_terms:
        v, lo, hi, sc = t.rows(nodes)
        n = v.numel()
        if n == 0:
            continue
        rows.append(v)
        lbs.append(lo)
        ubs.append(hi)
        scales.append(sc)
        labels += [f"{t.kind}@{phase.name if phase else ''}[{i}]" + (f" {name}" if name else "") for i, name in enumerate(t.labels(n))]
    c = ca.SX(0)
    res = []  # c = sum of squares of res (a Gauss-Newton Hessian reads them)
    if cost_terms:
        w = p[0] / p[1]  # objective_weight / objective_scale
        for t in cost_terms:
            v = (t.value(nodes) - t.target()) / t.normaliser()
            wt = nodes[0].param(f"cost_weight:{t.name}") / nodes[0].param(f"cost_scale:{t.name}")
            c = c + w * wt * ca.sumsqr(v)
            res.append(ca.sqrt(w * wt) * ca.vec(v))
    g = ca.vertcat(*rows) if rows else ca.SX(0, 1)
    r = ca.vertcat(*res) if res else ca.SX(0, 1)
    return g, c, r, lbs, ubs, scales, labels


def _node_data(body, y, p, phase, na, m):
    """NodeData of each of a group's m node times: y holds their states, then their extra
    channels (Layout.node_matrices)."""
    ne = body.extra_channels
    return [NodeData(body, y[3 * na * j : 3 * na * (j + 1)], p, phase,
                     y[3 * na * m + ne * j : 3 * na * m + ne * (j + 1)] if ne else None) for j in range(m)]


def _group(name, body, con_terms, cost_terms, phase, times, weights, n_p, na):
    m = times.shape[1]
    n_y = (3 * na + body.extra_channels) * m
    y = ca.SX.sym("y", n_y)
    p = ca.SX.sym("p", n_p)
    nodes = _node_data(body, y, p, phase, na, m)
    g, c, r, lbs, ubs, scales, labels = _node_outputs(nodes, con_terms, cost_terms, p)
    fun = ca.Function(name, [y, p], [g, c, r], ["y", "p"], ["g", "c", "r"], {"cse": True})
    split = {}
    if any("tau_raw" in d.__dict__ for d in nodes):
        # the same outputs with the inverse dynamics as an input z (one tau_raw per node
        # time; the cached property set beforehand): fun(y, p) = outer(y, inner(y, p), p),
        # so the assembled NLP builds its Hessian by the chain rule through z
        # (predyn.predict.assembled, NodeGroup.outer)
        nz = body.model.ndof
        z = ca.SX.sym("z", nz * m)
        znodes = _node_data(body, y, p, phase, na, m)
        for j, d in enumerate(znodes):
            d.__dict__["tau_raw"] = z[nz * j : nz * (j + 1)]
        gz, cz, rz = _node_outputs(znodes, con_terms, cost_terms, p)[:3]
        split = {"outer": ca.Function(f"{name}_outer", [y, z, p], [gz, cz, rz], ["y", "z", "p"], ["g", "c", "r"], {"cse": True}),
                 "inner": ca.Function("tau_raw", [y, p], [ca.vertcat(*[d.tau_raw for d in nodes])], ["y", "p"], ["z"], {"cse": True})}
        # and dz/dy by the closed-form RNEA derivatives where they apply (built on demand)
        if closed_form_available(body):
            split["inner_jac"] = lambda: inner_jacobian(body, nodes, y, p)
    lb = np.concatenate(lbs) if lbs else np.zeros(0)
    ub = np.concatenate(ubs) if ubs else np.zeros(0)
    sc = np.concatenate(scales) if scales else np.zeros(0)
    return NodeGroup(name, times, fun, lb, ub, sc, np.asarray(weights, float), labels, **split)


# -- initial guess ----------------------------------------------------------------------
def initial_guess(setup):
    """Named trajectory {'P': (n_a, M)}: the neutral posture, the pelvis moving forward
    by one step length, plus the task's linear ramps and sin(pi u) bumps (file degrees)."""
    P = ramped_guess(setup)
    norm = setup.initial.get("normative")
    if norm and setup.data_dir is not None:
        P = _normative_guess(setup, P, norm)  # replaces the rows it has curves for
    P = np.clip(P, setup.nlp.lbx[: P.size].reshape(P.shape, order="F"), setup.nlp.ubx[: P.size].reshape(P.shape, order="F"))
    out = {"P": P}
    if setup.layout.extra_channels:  # a free double support: all on the trailing foot to start
        out["E"] = np.zeros((setup.layout.extra_channels, setup.layout.n_control))
    return out


def ramped_guess(setup):
    """Control points (n_a, M): the neutral posture plus the case's `initial` ramps (start
    to end value over T) and sin(pi u) bumps, by DOF name pattern, in degrees (m for
    translations); not clipped. A stride (gait.steps: 2) is built from one step: the ramps
    and bumps over its first step (start to end value over T/2), the second step that
    step's mirror (predyn.tasks.wholebody_run.mirror_full), see _stride_values."""
    gait = getattr(setup, "gait", None) or {}
    if int(gait.get("steps", 1)) == 2:
        return _stride_guess(setup)
    M = setup.layout.n_control
    return _step_values(setup, np.linspace(0.0, 1.0, M))


def _step_values(setup, s):
    """(n_a, len(s)) values of the neutral posture plus the `initial` ramps and bumps at
    the normalised times s in [0, 1] of one step (of the case, for a one-step case)."""
    lay, model = setup.layout, setup.model
    names = list(lay.dof_names)
    s = np.asarray(s, float)
    P = np.tile(np.array([model.joints[model.joint_index(n)].neutral for n in names])[:, None], (1, s.size))
    for kind in ("ramp", "bump"):
        for pattern, v in setup.initial.get(kind, {}).items():
            hits = glob_match(names, [pattern])
            if not hits:
                raise InputError(setup.task.path, f"initial.{kind}.{pattern}", f"a pattern matching active DOFs ({names})")
            for n in hits:
                scale = np.pi / 180.0 if model.joints[model.joint_index(n)].revolute else 1.0
                shape = (v[0] + (v[1] - v[0]) * s) if kind == "ramp" else v * np.sin(np.pi * s)
                P[names.index(n)] = P[names.index(n)] + scale * np.asarray(shape)
    return P


def _stride_guess(setup):
    """Control points (n_a, M) of a stride's guess: _stride_values at the spline's Greville
    abscissae (Schoenberg's shape-preserving approximation: no overshoot past the values,
    so no control point leaves the joint limits the values keep; q(0) and q(2T) exact)."""
    return _stride_values(setup, setup.layout.spline.greville)


def _stride_values(setup, u):
    """(n_a, len(u)) guess of a stride at its normalised times u in [0, 1], cyclic like the
    stride's solution: q(u + 1/2) is q(u) mirrored one step ahead, q(1) is q(0) two step
    lengths ahead.

    The first step is the one-step guess (_step_values at s = 2u), moved linearly in s onto
    the mirror of its start at its end, so that the two steps join: a ramp whose end is not
    the mirror of its start gives way (the stride case's pelvis_tx ramp [-0.3, 0.9] m, over
    the stride, becomes -0.3 to 0.3 m over the first step). The second step is the first
    mirrored (predyn.tasks.wholebody_run.mirror_full: sides swapped, symmetry.negate DOFs
    negated, pelvis_tx one step length ahead), so each knee's bump swings its leg in its
    own step."""
    from predyn.tasks.wholebody_run import mirror_full

    model = setup.model
    all_names = list(model.dof_names)
    rows = [all_names.index(n) for n in setup.layout.dof_names]
    neutral = np.array([j.neutral for j in model.joints], float)

    def mirror(v):  # active rows (n_a, k) -> the next step's (frozen DOFs at neutral)
        full = np.tile(neutral[:, None], (1, v.shape[1]))
        full[rows] = v
        return mirror_full(setup, full)[rows]

    ends = _step_values(setup, [0.0, 1.0])
    gap = mirror(ends[:, :1])[:, 0] - ends[:, 1]  # where the first step must end, less where it does

    def first_step(s):
        return _step_values(setup, s) + np.outer(gap, s)

    u = np.asarray(u, float)
    first = u <= 0.5
    out = np.empty((len(rows), u.size))
    out[:, first] = first_step(2.0 * u[first])
    out[:, ~first] = mirror(first_step(2.0 * u[~first] - 1.0))
    return out


def _normative_guess(setup, P, spec):
    """Replace the sagittal and frontal leg angles of P by the Schwartz (2008) mean curves
    of one speed group: the left leg over 0-50 % of its cycle (left heel strike to right
    heel strike), the right leg over 50-100 % of its own."""
    from predyn.validate.normative import read_schwartz2008

    directory = Path(setup.data_dir) / "normative" / "schwartz2008"
    if not directory.is_dir():
        return P
    df = read_schwartz2008(directory, "joint_rotations", speed_groups=[spec.get("speed_group", "Free")])
    names = list(setup.layout.dof_names)
    spline = setup.layout.spline
    u = np.linspace(0.0, 1.0, 26)
    for det in spec.get("dofs", ["hip_flexion", "knee_flexion", "ankle_dorsiflexion", "hip_adduction"]):
        for side, offset in (("l", 0.0), ("r", 50.0)):
            dof = f"{det}_{side}"
            rows = df[df["determinant"] == dof].sort_values("pct")
            if dof not in names or rows.empty:
                continue
            pct = (offset + 50.0 * int(setup.gait.get("steps", 1)) * u) % 100.0
            vals = np.deg2rad(np.interp(pct, rows["pct"].to_numpy(float), rows["mean"].to_numpy(float)))
            P[names.index(dof)] = spline.fit(u, vals[None, :])[0]
    return P
