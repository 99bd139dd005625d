"""The core terms of the whole-body catalogue (FORMULATION sec. 6, 9): joint torques,
contact, foot clearance, ZMP in the support polygon, friction, arm-leg coupling,
self-avoidance, symmetry, DOF values and point positions. What a term is and how it is
registered: predyn.predict.term_base; the lookup the builders use:
predyn.predict.catalogue. Task-specific terms live in lifting_terms, strength_terms and
gait_terms.
"""

from __future__ import annotations

import fnmatch
from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np

from predyn.dynamics import ground
from predyn.predict.term_base import Term, _common, register


@register
@dataclass
class JointTorques(Term):
    """Active joint torques of the actuated DOFs (N m; the virtual DOFs carry none): the
    net torques less the passive joint moments when the task has them.
    cost: dynamic effort (book eq. 7.26 when normalised by |tau|max); path: torque limits
    (NLP parameter `torque_limit`, N m, per actuated DOF)."""

    needs_dynamics = True
    kind = "joint_torques"
    schema_props = {"normalise": {"type": "boolean"},
                    "exponent": {"type": "number", "minimum": 2, "maximum": 4,
                                 "description": "cost: integral of sum |tau / limit|^exponent (2: book eq. 7.26; 3: Ackermann & van den Bogert 2010's cubic)"},
                    "dofs": {"type": "array", "items": {"type": "string"}, "minItems": 1,
                             "description": "only these actuated DOFs (name patterns; each must match one): an effort per joint group, or the limits of a group held on its own grid"},
                    "exclude_dofs": {"type": "array", "items": {"type": "string"}, "minItems": 1,
                                     "description": "all actuated DOFs (or those of `dofs`) but these (name patterns; each must match one)"}}
    normalise: bool = False
    limits: np.ndarray | None = None
    dof_names: tuple = ()
    exponent: float = 2.0
    select: tuple | None = None  # cost: indices into the actuated DOFs

    @classmethod
    def from_spec(cls, spec, ctx):
        if (spec.get("normalise") or spec.get("mode") == "path") and ctx.torque_limits is None:
            raise ValueError("torque_limits are needed for normalised effort or torque-limit constraints")
        if ctx.torque_limits is not None:
            ctx.params.add("torque_limit", ctx.torque_limits, "N m")
        exponent = float(spec.get("exponent", 2.0))
        if exponent != 2.0 and not (spec.get("mode") == "cost" and spec.get("normalise")):
            raise ValueError("exponent other than 2 is for a normalised cost")
        select = None
        if "dofs" in spec or "exclude_dofs" in spec:
            if spec.get("mode") not in ("cost", "path"):
                raise ValueError("dofs / exclude_dofs (a subset of the actuated DOFs) are for a cost or path term")
            names = list(ctx.actuated_names)
            keep = _matching(names, spec["dofs"], "dofs") if "dofs" in spec else list(range(len(names)))
            drop = set(_matching(names, spec["exclude_dofs"], "exclude_dofs")) if "exclude_dofs" in spec else set()
            select = tuple(sorted(k for k in keep if k not in drop))
            if not select:
                raise ValueError("dofs / exclude_dofs leave no actuated DOF")
        return cls(**_common(spec), normalise=bool(spec.get("normalise", False)), limits=ctx.torque_limits,
                   dof_names=tuple(ctx.actuated_names), exponent=exponent, select=select)

    def value(self, nodes):
        d = nodes[0]
        # the muscles' share: with passive joint moments in the model, tau less them
        tau = d.tau_active[d.body.actuated]
        return self._powered(tau, nodes)

    def _powered(self, tau, nodes):
        """The selected DOFs' torques; for an exponent p != 2 the cost's square of value /
        limit is |tau / limit|^p: value = limit |tau / limit|^(p/2) (smoothed at 0)."""
        lim = nodes[0].param("torque_limit") if (self.exponent != 2.0 and self.mode == "cost") else None
        if self.select is not None:
            tau = ca.vertcat(*[tau[k] for k in self.select])
            lim = None if lim is None else ca.vertcat(*[lim[k] for k in self.select])
        if lim is None:
            return tau
        return lim * (((tau / lim) ** 2 + 1e-12) ** (self.exponent / 4.0))

    def labels(self, n):
        names = list(self.dof_names) if self.select is None else [self.dof_names[k] for k in self.select]
        return names if len(names) == n else super().labels(n)

    def normaliser(self):
        if not self.normalise:
            return 1.0
        return ca.DM(self.limits if self.select is None else np.asarray(self.limits)[list(self.select)])

    def rows(self, nodes):
        # tau / limit in [-1, 1]: the limits are NLP parameters, so the bounds are fixed
        v = self.value(nodes)
        lim, scale = nodes[0].param("torque_limit"), np.asarray(self.limits, float)
        if self.select is not None:
            lim, scale = ca.vertcat(*[lim[k] for k in self.select]), scale[list(self.select)]
        n = v.numel()
        return v / lim, -np.ones(n), np.ones(n), scale


def _matching(names, patterns, field):
    """Indices of `names` matching any of `patterns` (fnmatch), in the patterns' order;
    a pattern that matches nothing is a ValueError naming `field`."""
    out = []
    for pat in patterns:
        hits = [k for k, n in enumerate(names) if fnmatch.fnmatch(n, pat)]
        if not hits:
            raise ValueError(f"{field} pattern {pat!r} matches no actuated DOF")
        out += [k for k in hits if k not in out]
    return out


@register
@dataclass
class Contact(Term):
    """Contact points of the node's phase on the ground, as the phase's non-redundant rows
    (evaluation.rigid_contact_rows): at the phase's first node (`role` touch) height (m)
    and velocity (m/s) zero; at each later node of the phase (`role` hold, a pair of
    nodes: the first and this one) the positions (m) equal those at the first node, so
    the foot neither slides nor sinks between touch-down and lift-off. (Zero velocity at
    every node instead makes rows at different nodes of one stance linearly dependent at
    the solution: measured, a singular Jacobian.)"""

    kind = "contact"
    modes = ("path", "endpoint")
    schema_props = {"hold_tolerance_m": {"type": "number", "minimum": 0}}
    role: str = "touch"
    hold_tolerance: float = 0.0

    @classmethod
    def from_spec(cls, spec, ctx):
        return cls(**_common(spec), hold_tolerance=float(spec.get("hold_tolerance_m", 0.0)))

    def value(self, nodes):
        d = nodes[0]
        rows = []
        if self.role == "hold":
            e = nodes[1]
            for name, _, comps in d.phase.contact_rows:
                rows += [e.position(name)[c] - d.position(name)[c] for c in comps]
        else:
            for name, height, comps in d.phase.contact_rows:
                if height:
                    h = d.phase.height(name[-1])  # the ground (or tread) under that foot
                    rows.append(d.position(name)[1] - h if h else d.position(name)[1])
                rows += [d.velocity(name)[c] for c in comps]
        return ca.vertcat(*rows) if rows else ca.SX(0, 1)

    def bounds(self, nodes):
        # a held contact point may move by hold_tolerance (m) from where it touched down
        tol = self.hold_tolerance if self.role == "hold" else 0.0
        return -tol, tol, 1.0


@register
@dataclass
class FootClearance(Term):
    """Foot points not in contact in the node's phase: height >= min_height_m (m)."""

    kind = "foot_clearance"
    schema_props = {"min_height_m": {"type": "number", "minimum": 0},
                    "points": {"oneOf": [{"type": "array", "items": {"type": "string"}},
                                         {"enum": ["trailing_heel"], "description": "walking, at: heel_strike: the foot still on the ground"}]}}
    min_height: float = 0.0
    points: tuple = ()

    @classmethod
    def from_spec(cls, spec, ctx):
        pts = tuple(spec.get("points", [p.name for p in ctx.model.points if p.kind == "contact"]))
        return cls(**_common(spec), min_height=float(spec.get("min_height_m", 0.0)), points=pts)

    def _free(self, d):
        """Points not in contact, less those a contact already holds on the ground: on a
        body in contact, a point in the line (two contact points) or plane (three or
        more) of that body's contact points has its height fixed by them (a duplicate,
        degenerate row otherwise)."""
        if d.phase is None:
            return list(self.points)
        model = d.body.model
        on = set(d.phase.contact_points)
        by_frame = {}
        for p in on:
            by_frame.setdefault(model.point(p).frame, []).append(np.asarray(model.point(p).position, float))
        out = []
        for p in self.points:
            if p in on:
                continue
            pt = model.point(p)
            local = by_frame.get(pt.frame)
            if local is not None and len(local) >= 2 and _in_affine_hull(np.asarray(pt.position, float), local):
                continue
            out.append(p)
        return out

    def value(self, nodes):
        d = nodes[0]
        return ca.vertcat(*[d.position(p)[1] for p in self._free(d)])

    def bounds(self, nodes):
        return self.min_height, np.inf, 1.0


@register
@dataclass
class ZmpSupport(Term):
    """Signed distances (m) of the ZMP inside each edge of the phase's support polygon
    (the convex hull of its contact points, ordered from the nominal foot placement).

    In path mode it is held on each phase's closed interval: the ZMP is continuous while
    the polygon jumps at a contact switch, so at the switch it must lie in both polygons
    (`at_switch`): the edges of both, an edge the two share in opposite directions (the
    heel edge at toe-off, the ball line at heel-off) as one equality, and only the
    smaller polygon's edges where one's contacts include the other's (heel strike)."""

    needs_dynamics = True
    needs_support = True
    closed_phase = True  # path mode: also at each phase's end (assemble_groups)
    kind = "zmp_support"
    schema_props = {"min_margin_m": {"type": "number"},
                    "form": {"enum": ["zmp", "force"], "description": "zmp (default): margins in m; force: margins x F_y / body weight, "
                             "defined where F_y = 0 (a touch-down from flight)"}}
    min_margin: float = 0.0
    order: dict = field(default_factory=dict)  # phase name -> ordered point names
    switch: tuple | None = None  # (phase ending, phase starting or None) at a switch
    form: str = "zmp"

    @classmethod
    def from_spec(cls, spec, ctx):
        return cls(**_common(spec), min_margin=float(spec.get("min_margin_m", 0.0)), order=ctx.task.require("polygon_order", cls.kind),
                   form=spec.get("form", "zmp"))

    def at_switch(self, ending, starting=None):
        """This term at a contact switch from phase `ending` to `starting` (names)."""
        return replace(self, switch=(ending, starting))

    def _edges(self, name):
        o = self.order[name]
        return [(o[k], o[(k + 1) % len(o)]) for k in range(len(o))]

    def switch_rows(self):
        """[(edge (point a, point b), equality?)] of the ZMP in both polygons of a switch."""
        a, b = self.switch
        ea, eb = self._edges(a), self._edges(b) if b else []
        if b and set(self.order[a]) <= set(self.order[b]):
            eb = []  # contacts only added: the ending polygon lies inside the new one
        elif b and set(self.order[b]) <= set(self.order[a]):
            ea = []
        rows = [(e, e[::-1] in eb) for e in ea]
        return rows + [(e, False) for e in eb if e not in ea and e[::-1] not in ea]

    def value(self, nodes):
        d = nodes[0]
        xz = lambda n: (d.position(n)[0], d.position(n)[2])  # noqa: E731
        edges = [e for e, _ in self.switch_rows()] if self.switch else self._edges(d.phase.name)
        if self.form == "force":
            F, M0 = d.wrench
            bw = d.body.mass * d.body.gravity
            # the margin (m) applies inside a phase; at a switch the rows are those of the
            # zmp form (on the shared edge, inside both polygons)
            margin = 0.0 if self.switch else self.min_margin
            return ca.vertcat(*[ground.edge_moment(F, M0, xz(p), xz(q)) / bw - margin * F[1] / bw for p, q in edges])
        zx, zz, _ = d.zmp
        return ca.vertcat(*[ground.edge_margin(zx, zz, xz(p), xz(q)) for p, q in edges])

    def bounds(self, nodes):
        if self.form == "force":  # rows (margin - min_margin) F_y / body weight (m)
            return (0.0, np.inf, 1.0) if not self.switch else (0.0, np.where(np.array([e for _, e in self.switch_rows()]), 0.0, np.inf), 1.0)
        if not self.switch:
            # a free double support: each foot's centre of pressure in its own foot
            # (foot_cop) is the balance condition; the ZMP, their weighted mean, reaches
            # the heel edge as the trailing foot unloads to zero at toe-off
            return (0.0 if getattr(nodes[0].phase, "free_reaction", False) else self.min_margin), np.inf, 1.0
        eq = np.array([e for _, e in self.switch_rows()])
        return np.zeros(eq.size), np.where(eq, 0.0, np.inf), 1.0

    def labels(self, n):
        if not self.switch:
            return super().labels(n)
        return [f"switch {self.switch[0]}/{self.switch[1]} {p}-{q}" + (" on" if eq else "") for (p, q), eq in self.switch_rows()]


@register
@dataclass
class ZmpSpeed(Term):
    """The ZMP's velocity in the ground plane (m/s) within +-max_m_s on each axis (x, z),
    as the difference quotient (ZMP(u + step) - ZMP(u)) / (step T) at the constraint and
    quadrature points u of each phase with a support (`step`: a fraction of the duration).

    The centre of pressure of a foot moves at a finite speed: the heel pad's and shoe's
    compliance and the legs spread the weight transfer over the double support. The
    book's balance condition (the ZMP inside the support polygon) leaves its speed free,
    and the predicted step moves it at up to 19 m/s at the end of the double support,
    where subject01_walk1's whole-body centre of pressure never exceeds 4.3 m/s
    (benchmarks/zmp_speed.py; docs/realism.md "The ZMP's speed at the phase switches").
    Path mode only, fixed T; the assembler places it (grid "pairs") and sets dt_s."""

    needs_dynamics = True
    needs_support = True
    kind = "zmp_speed"
    modes = ("path",)
    schema_props = {"max_m_s": {"type": "number", "exclusiveMinimum": 0, "description": "bound on each axis (m/s)"},
                    "step": {"type": "number", "exclusiveMinimum": 0, "maximum": 0.1,
                             "description": "the difference quotient's step, a fraction of the duration (default 0.01)"}}
    max_speed: float = 5.0
    step: float = 0.01
    dt_s: float = 0.0  # step x T (s), set by the assembler

    @classmethod
    def from_spec(cls, spec, ctx):
        return cls(**{**_common(spec), "grid": "pairs"}, max_speed=float(spec.get("max_m_s", 5.0)), step=float(spec.get("step", 0.01)))

    def value(self, nodes):
        a, b = nodes
        if not self.dt_s > 0.0:
            raise ValueError("zmp_speed: dt_s unset (the assembler sets it from the duration)")
        (xa, za, _), (xb, zb, _) = a.zmp, b.zmp
        return ca.vertcat((xb - xa) / self.dt_s, (zb - za) / self.dt_s)

    def bounds(self, nodes):
        return -self.max_speed, self.max_speed, 1.0

    def labels(self, n):
        return ["zmp_speed x", "zmp_speed z"]


@register
@dataclass
class Friction(Term):
    """Ground reaction of each supporting foot inside the friction pyramid and pushing:
    mu F_y -+ F_x >= 0, mu F_y -+ F_z >= 0, F_y >= min_vertical (N, scaled by body weight)."""

    needs_dynamics = True
    needs_support = True
    kind = "friction"
    schema_props = {"mu": {"type": "number", "exclusiveMinimum": 0}, "min_vertical_bw": {"type": "number"}}
    mu: float = 0.5
    min_vertical: float = 0.0

    @classmethod
    def from_spec(cls, spec, ctx):
        return cls(**_common(spec), mu=float(spec.get("mu", 0.5)), min_vertical=float(spec.get("min_vertical_bw", 0.0)))

    def value(self, nodes):
        d = nodes[0]
        bw = d.body.mass * d.body.gravity
        rows = []
        for s in d.phase.supports:
            f = d.grf[s.side][0] / bw
            rows += [self.mu * f[1] - f[0], self.mu * f[1] + f[0], self.mu * f[1] - f[2], self.mu * f[1] + f[2], f[1] - self.min_vertical]
        return ca.vertcat(*rows)

    def bounds(self, nodes):
        return 0.0, np.inf, nodes[0].body.mass * nodes[0].body.gravity


@register
@dataclass
class ArmLegCoupling(Term):
    """(eta_arm . n_fwd)(eta_leg . n_fwd) >= 0 for each arm and the contralateral leg
    (book eq. 7.31; eta from shoulder to wrist and from hip to ankle; m^2)."""

    kind = "arm_leg_coupling"
    schema_props = {"pairs": {"type": "array", "items": {"type": "array", "items": {"type": "string"}, "minItems": 4, "maxItems": 4}}}
    pairs: tuple = (("shoulder_l", "wrist_l", "hip_r", "ankle_r"), ("shoulder_r", "wrist_r", "hip_l", "ankle_l"))

    @classmethod
    def from_spec(cls, spec, ctx):
        kw = _common(spec)
        if "pairs" in spec:
            kw["pairs"] = tuple(tuple(p) for p in spec["pairs"])
        return cls(**kw)

    def value(self, nodes):
        d = nodes[0]
        out = []
        for a0, a1, l0, l1 in self.pairs:
            out.append((d.position(a1)[0] - d.position(a0)[0]) * (d.position(l1)[0] - d.position(l0)[0]))
        return ca.vertcat(*out)

    def bounds(self, nodes):
        return 0.0, np.inf, 1.0


@register
@dataclass
class SelfAvoidance(Term):
    """Distance between two points minus their spheres' radii >= 0 (m) (book eq. 7.32)."""

    kind = "self_avoidance"
    schema_props = {"pairs": {"type": "array", "items": {"type": "object", "required": ["a", "b", "radius_a_m", "radius_b_m"]}}}
    pairs: tuple = ()

    @classmethod
    def from_spec(cls, spec, ctx):
        return cls(**_common(spec), pairs=tuple((p["a"], p["b"], float(p["radius_a_m"]), float(p["radius_b_m"])) for p in spec["pairs"]))

    def value(self, nodes):
        d = nodes[0]
        return ca.vertcat(*[ca.norm_2(d.position(a) - d.position(b)) - ra - rb for a, b, ra, rb in self.pairs])

    def bounds(self, nodes):
        return 0.0, np.inf, 1.0


@register
@dataclass
class Symmetry(Term):
    """q and qd at the second time equal the mirrored values at the first (book eq. 7.33):
    q_j(t2) = sign_j q_partner(j)(t1) + offset_j, qd likewise without the offset; with
    `accelerations`, qdd too (a gait with continuous accelerations from step to step, so
    the torques and ground reactions at heel strike are those of the start mirrored)."""

    kind = "symmetry"
    modes = ("endpoint",)
    schema_props = {"accelerations": {"type": "boolean"}}
    mirror: tuple = ()  # per active DOF: (partner active index, sign, offset)
    accelerations: bool = False

    @classmethod
    def from_spec(cls, spec, ctx):
        kw = _common(spec)
        kw["at"] = kw["at"] or ("start", "end")
        return cls(**kw, mirror=tuple(ctx.task.require("mirror", cls.kind)), accelerations=bool(spec.get("accelerations", False)))

    def value(self, nodes):
        a, b = nodes
        na = len(a.body.active)
        qa, qda = a.y[0:na], a.y[na : 2 * na]
        qb, qdb = b.y[0:na], b.y[na : 2 * na]
        rows = []
        for j, (k, sign, offset) in enumerate(self.mirror):
            rows.append(qb[j] - (sign * qa[k] + offset))
        for j, (k, sign, _) in enumerate(self.mirror):
            rows.append(qdb[j] - sign * qda[k])
        if self.accelerations:
            qdda, qddb = a.y[2 * na : 3 * na], b.y[2 * na : 3 * na]
            for j, (k, sign, _) in enumerate(self.mirror):
                rows.append(qddb[j] - sign * qdda[k])
        return ca.vertcat(*rows)

    def bounds(self, nodes):
        return 0.0, 0.0, 1.0


@register
@dataclass
class DofValue(Term):
    """One DOF's value (rad or m) within target +- tolerance (e.g. knee flexion 60 +- 5 deg
    at mid-swing, book eq. 7.34)."""

    kind = "dof_value"
    schema_props = {"dof": {"type": "string"}, "value": {"type": "number"}, "tolerance": {"type": "number", "minimum": 0},
                    "unit": {"enum": ["deg", "rad", "m"]}}
    index: int = 0
    centre: float = 0.0
    tolerance: float = 0.0

    @classmethod
    def from_spec(cls, spec, ctx):
        names = [ctx.model.joints[i].name for i in ctx.body.active]
        if spec["dof"] not in names:
            raise ValueError(f"dof {spec['dof']!r} is not an active DOF ({names})")
        f = np.pi / 180 if spec.get("unit", "deg") == "deg" else 1.0
        return cls(**_common(spec), index=names.index(spec["dof"]), centre=float(spec["value"]) * f, tolerance=float(spec.get("tolerance", 0.0)) * f)

    def value(self, nodes):
        return nodes[0].y[self.index]

    def target(self):
        return self.centre

    def bounds(self, nodes):
        return self.centre - self.tolerance, self.centre + self.tolerance, 1.0


@register
@dataclass
class PointPosition(Term):
    """Global positions (m) of named points on chosen axes equal targets (within
    +- tolerance_m: e.g. feet held in place through a lift; `point_tolerance_m` gives
    named points their own, e.g. the ball points of a foot whose heel may rise)."""

    kind = "point_position"
    schema_props = {"targets": {"type": ["object", "string"], "description": "point -> (3,) m, or a set the task names (walking: step_start, lifting: feet)"}, "axes": {"type": "array", "items": {"enum": ["x", "y", "z"]}},
                    "tolerance_m": {"type": "number", "minimum": 0},
                    "point_tolerance_m": {"type": "object", "additionalProperties": {"type": "number", "minimum": 0}}}
    targets: dict = field(default_factory=dict)
    axes: tuple = (0, 1, 2)
    tolerance: float = 0.0
    point_tolerance: dict = field(default_factory=dict)

    per_point_axes: dict = field(default_factory=dict)

    @classmethod
    def from_spec(cls, spec, ctx):
        axes = tuple("xyz".index(a) for a in spec.get("axes", ["x", "y", "z"]))
        unknown = sorted(set(spec.get("point_tolerance_m", {})) - set(spec["targets"]))
        if unknown:
            raise ValueError(f"point_tolerance_m names points without a target: {unknown} (targets: {sorted(spec['targets'])})")
        return cls(**_common(spec), targets={k: np.asarray(v, float) for k, v in spec["targets"].items()}, axes=axes,
                   per_point_axes=dict(spec.get("per_point_axes", {})), tolerance=float(spec.get("tolerance_m", 0.0)),
                   point_tolerance={k: float(v) for k, v in spec.get("point_tolerance_m", {}).items()})

    def _tolerances(self):
        """(rows,) m: each row's half-width, in value()'s order."""
        return np.concatenate([np.full(len(self.per_point_axes.get(n, self.axes)), self.point_tolerance.get(n, self.tolerance))
                               for n in self.targets])

    def value(self, nodes):
        d = nodes[0]
        rows = []
        for n, t in self.targets.items():
            ax = list(self.per_point_axes.get(n, self.axes))
            rows.append(d.position(n)[ax] - ca.DM(t[ax]))
        return ca.vertcat(*rows)

    def bounds(self, nodes):
        if not self.point_tolerance:
            return -self.tolerance, self.tolerance, 1.0
        tol = self._tolerances()
        return -tol, tol, 1.0


def _in_affine_hull(point, points, tol=1e-6):
    """Whether `point` lies in the affine hull of `points` (3-D, local coordinates)."""
    base = points[0]
    span = np.array([p - base for p in points[1:]])
    coef, *_ = np.linalg.lstsq(span.T, point - base, rcond=None)
    return bool(np.linalg.norm(span.T @ coef - (point - base)) < tol)


def glob_match(names, patterns):
    """Names matching any of the shell-style patterns."""
    return [n for n in names if any(fnmatch.fnmatch(n, p) for p in patterns)]
