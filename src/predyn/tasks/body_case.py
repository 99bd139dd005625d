"""The one builder of the whole-body tasks (issue 18 sec. 2): a case of a task file becomes
an AssembledNLP over the spline layout of its active DOFs by the same steps for every task
kind (model, active DOFs, NLP parameters, loads, dynamics, contact Jacobians, phases, body,
terms of the catalogue, node groups, bounds). What is specific to a kind (its duration, its
loads, its phases with their support polygons and targets, how it reads a term's named
targets, its setup's outputs) is its plug-in, a `TaskKind`: predyn.tasks.wholebody (gait:
walking, stairs, running) and predyn.tasks.lifting (box lifting).
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np

from predyn.dynamics import make_dynamics
from predyn.errors import InputError
from predyn.model import load_model
from predyn.predict.assembled import AssembledNLP, Layout, NodeGroup
from predyn.predict.bspline import breakpoints_at
from predyn.predict.catalogue import term_from_spec
from predyn.predict.dynamics_split import closed_form_available, inner_jacobian
from predyn.predict.evaluation import Body, NodeData, Parameters, generic_posture, point_jacobians
from predyn.predict.gait_terms import ReactionSwitch
from predyn.predict.term_base import TermContext, cost_term_names
from predyn.predict.time_warp import TimeWarp
from predyn.predict.terms import glob_match
from predyn.tasks.body_task import WholeBodyTask, case_term_specs, merge_over, per_dof_patterns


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



@dataclass
class WholeBodySetup:
    """A built case: its NLP and what its outputs read. A kind's setup (a subclass) adds
    its summary columns, initial guess, recording and figures."""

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


def neutral_points(model, dyn):
    n = model.ndof
    pos = np.asarray(dyn.points(model.neutral, np.zeros(n), np.zeros(n))[0])
    return {p.name: pos[:, k] for k, p in enumerate(model.points)}


# -- the builder and its plug-ins --------------------------------------------------------
@dataclass
class CaseBuild:
    """What the builder has made of one case so far; a kind's hooks read it and keep their
    own intermediate results in `extra`. Positions in m, angles in rad."""

    task: WholeBodyTask
    case: dict
    root: str
    model: object
    active: list  # indices of the active DOFs
    frozen: set  # names of the frozen DOFs
    params: Parameters
    dyn: object = None
    npos: dict | None = None  # point name -> (3,) position in the neutral posture
    jacs: dict | None = None  # contact point -> (3, n_a) Jacobian at a generic posture
    phases: list | None = None
    body: Body | None = None
    extra: dict = field(default_factory=dict)

    @property
    def path(self):
        return self.task.path


class TaskKind:
    """A task kind's plug-in to build_body_case. `closed_end`: the last phase holds u = 1
    (a task without a mirror condition at T); else u = 1 is a contact switch into the
    phase named `end_phase`."""

    closed_end = True
    end_phase = None

    def load(self, path):
        """The task file (WholeBodyTask) at path."""
        raise NotImplementedError

    def duration(self, task, case):
        """The case's duration T (s)."""
        raise NotImplementedError

    def loads(self, b):
        """The external loads of the dynamics (ExternalLoad list), adding their NLP
        parameters to b.params."""
        return []

    def load_models(self, b):
        """{load name: model of its force from the node's motion} (with b.dyn), or None."""
        return None

    def phases(self, b):
        """The case's phases (predyn.tasks.phases.Phase), from b.jacs and b.npos."""
        raise NotImplementedError

    def duration_bounds(self, b):
        """(lo, hi) of each phase's duration as fractions of T where some are free (the
        engine's clock then moves: predyn.predict.time_warp), else None."""
        return None

    def task_data(self, b):
        """The TaskData its terms read (after b.body)."""
        raise NotImplementedError

    def term_specs(self, b, spec):
        """The term specs one of the case's term entries stands for (named targets and
        times resolved)."""
        return [spec]

    def setup(self, b, layout, nlp, terms, data_dir):
        """The kind's WholeBodySetup."""
        raise NotImplementedError


PER_FOOT_TERMS = ("foot_cop", "friction", "free_moment")  # rows on each foot's own reaction
REACTION_CHANNELS = 6  # a free double support's touch-down foot: F / body weight (3), M_0 / (body weight x 1 m) (3)
REACTION_BOUND = 5.0  # |channel| bound: 5 body weights (m), far above a walk's reactions


def build_body_case(task, case_name, kind, root=".", progress=None, overrides=None, data_dir=None):
    """Build the AssembledNLP of one case of a task of `kind` (a TaskKind). task: its
    WholeBodyTask or a path; overrides: merged over the case; data_dir: the published data
    (optional; the normative curves of a gait's initial guess)."""
    t_build = time.perf_counter()
    task = task if isinstance(task, WholeBodyTask) else kind.load(task)
    case = merge_over(task.case(case_name), overrides or {})
    data, path = task.data, task.path
    model = case_model(task, case, root)
    T = kind.duration(task, case)
    names = model.dof_names
    frozen = set(glob_match(names, case.get("freeze", data.get("freeze", []))))
    # frozen DOFs are constants in the graph; `frozen_as_bounds` keeps them as variables
    # with equal bounds instead (the benchmark's comparison variant)
    as_bounds = bool(case.get("frozen_as_bounds", False))
    active = [i for i, n in enumerate(names) if as_bounds or (n not in frozen and model.joints[i].upper > model.joints[i].lower)]
    params = Parameters()
    params.add("objective_weight", 1.0)
    params.add("objective_scale", 1.0)
    b = CaseBuild(task, case, str(root), model, active, frozen, params)
    loads = kind.loads(b)
    # the spatial RNEA: same torques as the recursive Lagrangian (tests/test_dynamics_spatial.py),
    # a Hessian of lambda^T tau half the size (benchmarks/bench_dynamics_formulations.py)
    b.dyn = make_dynamics(model, loads, formulation=case.get("dynamics", "spatial"))
    load_models = kind.load_models(b)
    passive = case_passive(case, model, path, root)
    b.npos = neutral_points(model, b.dyn)
    # rank tests of contact rows at a generic posture near neutral (fixed seed). At the
    # neutral one (feet flat) the rows differ, and so does the path: walking's step ended
    # in worse optima (J 0.2581 against 0.2510), the lift's feasible stage after 9
    # iterations at a point leading to a dominated optimum (measured)
    contact_names = [p.name for p in model.points if p.kind == "contact"]
    b.jacs = point_jacobians(b.dyn, active, generic_posture(model, active), contact_names)
    phases = b.phases = kind.phases(b)
    # a flight: stance starts and ends at F_y = 0, the foot's reaction as a wrench; a free
    # double support: the touch-down foot's wrench (6 channels) in every node's inputs
    n_extra = REACTION_CHANNELS if any(ph.free_reaction for ph in phases) else 0
    b.body = Body(model, b.dyn, active, model.neutral, params, [ld.name for ld in loads], load_models, passive=passive,
                  reaction_as_wrench=any(not ph.supports for ph in phases), extra_channels=n_extra)
    actuated_names = [names[i] for i in b.body.actuated]
    tl = per_dof_patterns(data["torque_limits_Nm"], actuated_names, None, "torque_limits_Nm", path) if "torque_limits_Nm" in data else None
    if tl is not None:
        tl = tl * body_strength_scale(task, case)
    ctx = TermContext(model, b.body, params, kind.task_data(b), str(path), actuated_names, tl)
    terms = []
    for k, entry in case_term_specs(case, path, root):
        for spec in kind.term_specs(b, entry):
            try:
                terms.append(term_from_spec(spec, ctx))
            except (ValueError, KeyError) as err:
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
    dur = kind.duration_bounds(b)
    warp = None if dur is None else TimeWarp.for_phases([0.0] + [ph.end for ph in phases], float(trc.get("time_blend", 0.25)),
                                                        flights=[k for k, ph in enumerate(phases) if not ph.supports])
    layout = Layout(tuple(names[i] for i in active), n_cp, T, breakpoints=inner, extra_channels=n_extra, warp=warp)
    groups = assemble_groups(b.body, layout, phases, terms, trc, params, closed_end=kind.closed_end, end_phase=kind.end_phase)
    if warp is not None:
        groups += phase_duration_groups(layout, phases, dur, params.size)
    lbx, ubx = control_point_bounds(model, active, frozen, layout)
    release_rest_bounds(terms, layout, lbx, ubx)
    if n_extra:
        lbx, ubx = reaction_channel_bounds(layout, phases, lbx, ubx)
    if warp is not None:
        # a rate is a phase's clock (s per unit u): positive, within 10x of the nominal
        lbx, ubx = np.concatenate([lbx, 0.1 * layout.nominal_rates()]), np.concatenate([ubx, 10.0 * layout.nominal_rates()])
    opts = {f"ipopt.{k}": v for k, v in case.get("ipopt", {}).items()}
    nlp = AssembledNLP(layout, groups, params.size, lbx, ubx, options=opts, progress=progress,
                       compiler=trc.get("compile", "none"), hessian=trc.get("hessian", "split"),
                       id_jacobian=trc.get("id_jacobian", "ad"), cost_hessian=trc.get("cost_hessian", "exact"))
    setup = kind.setup(b, layout, nlp, terms, None if data_dir is None else Path(data_dir))
    setup.build_s = time.perf_counter() - t_build
    return setup


def phase_duration_groups(layout, phases, bounds, n_p):
    """The rows of free phase durations over a warped layout: each phase's duration
    t(end) - t(start) within `bounds` (fractions of T; lo = hi for a fixed phase) and the
    phases' sum t(1) - t(0) equal to T; one node (start, end) each, in units of T, the
    function reading the engine's y (its t per time)."""
    y, p = ca.SX.sym("y", layout.n_y(2)), ca.SX.sym("p", n_p)
    base, T = layout.n_y_terms(2), float(layout.duration)
    fun = ca.Function("phase_duration", [y, p], [(y[base + 3] - y[base]) / T, ca.SX(0)], ["y", "p"], ["g", "c"])
    spans = [(ph.name, ph.start, ph.end, lo, hi) for ph, (lo, hi) in zip(phases, bounds)] + [("step", 0.0, 1.0, 1.0, 1.0)]
    return [NodeGroup(f"duration_{name}", np.array([[u0, u1]]), fun, np.array([lo]), np.array([hi]), np.array([T]), np.zeros(1),
                      [f"duration@{name} / T"], engine_inputs=True) for name, u0, u1, lo, hi in spans]


def release_rest_bounds(terms, layout, lbx, ubx):
    """Drop the joint-limit bounds of the control points a rest end ties to the end one (a
    clamped spline's q' = 0 at u = 0 is P1 = P0, q'' = 0 then P2 = P1; mirrored at u = 1):
    the end point's bounds hold them already, and a DOF starting at its limit then made the
    rest rows and both bounds dependent active constraints (measured: 17 dependent
    combinations at the Millard case's optimum). In place on lbx, ubx (n_x,)."""
    na, M = layout.n_active, layout.n_control
    for t in terms:
        if t.kind != "rest":
            continue
        k = 2 if t.accelerations else 1
        for at in t.at:
            if at in ("start", 0.0):
                cps = range(1, k + 1)
            elif at in ("end", 1.0):
                cps = range(M - 1 - k, M - 1)
            else:
                continue  # at an inner time no control point is tied
            for c in cps:
                lbx[c * na : (c + 1) * na] = -np.inf
                ubx[c * na : (c + 1) * na] = np.inf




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
    the file's weight) and `cost_scale:<name>` (default the term's fixed `cost_scale`, else 1):
    a weighted sum of objectives changes by parameters only (a Pareto study reuses one
    build)."""
    cost = [t for t in terms if t.mode == "cost"]
    for t, name in zip(cost, cost_term_names([(t.kind, t.name) for t in cost])):
        t.name = name
    names = [t.name for t in cost]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ValueError(f"cost terms named more than once: {dup}")
    for t in cost:
        params.add(f"cost_weight:{t.name}", t.weight)
        params.add(f"cost_scale:{t.name}", 1.0 if t.cost_scale is None else t.cost_scale)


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
    warped = layout.warp is not None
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
    # terms on pairs of times (u, u + step): placed below, in no other group
    pair_terms = [t for t in terms if t.grid == "pairs"]
    terms = [t for t in terms if t.grid != "pairs"]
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
            # quadrature weights in u times T; with free phase durations the engine
            # multiplies each node's cost by its clock s(u) instead (time_weighted)
            us, ws = ug[sel], (1.0 if warped else T) * wg[sel]
            inner = [u for u in knots if ph.start < u < ph.end and not np.any(np.isclose(us, u))]
            if len(dyn_quad) < len(dyn_terms):
                if cost_terms or dyn_quad:
                    groups_out.append(_group(f"dynamics_{ph.name}", body, dyn_quad, cost_terms, ph, us[:, None], ws, n_p, na,
                                             time_weighted=warped))
                if inner:
                    groups_out.append(_group(f"dynamics_{ph.name}_knots", body, dyn_terms, [], ph, np.array(inner)[:, None],
                                             np.zeros(len(inner)), n_p, na))
            else:
                if dyn_terms:
                    # the knots inside the phase too (weight 0 in the cost): a cubic's
                    # accelerations, and with them the ZMP, have a kink there
                    us, ws = np.concatenate([us, inner]), np.concatenate([ws, np.zeros(len(inner))])
                groups_out.append(_group(f"dynamics_{ph.name}", body, dyn_terms, cost_terms, ph, us[:, None], ws, n_p, na,
                                         time_weighted=warped))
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
    for t in pair_terms:
        if layout.free_time or warped:
            raise ValueError(f"term {t.kind!r}: fixed phase durations (its difference quotient's step is a fraction of T)")
        t = dataclasses.replace(t, dt_s=t.step * T)
        for ph in phases:
            if not t.applies_to(ph):
                continue
            # the constraint and quadrature points of the phase, each with its partner
            # `step` later (inside the step; the partner may lie in the next phase: the
            # ZMP of the total ground wrench is the same function there)
            us = np.unique(np.round(np.concatenate([phase_path_nodes(ph), ug[[phase_of(u) is ph for u in ug]]]), 12))
            us = us[us + t.step <= 1.0 + 1e-12]
            us = us[[bool(phase_of(u + t.step).supports) for u in us]]
            if us.size:
                groups_out.append(_group(f"{t.kind}_{ph.name}", body, [t], [], ph, np.column_stack([us, us + t.step]),
                                         np.zeros(us.size), n_p, na))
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


def _group(name, body, con_terms, cost_terms, phase, times, weights, n_p, na, time_weighted=False):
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
    return NodeGroup(name, times, fun, lb, ub, sc, np.asarray(weights, float), labels, **split, time_weighted=time_weighted)




# -- initial guess -----------------------------------------------------------------------
def ramped_values(setup, s):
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


