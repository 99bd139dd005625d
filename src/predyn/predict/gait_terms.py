"""Terms of the realism work (issue 17; docs/realism.md has what each changed): the
ground's vertical free moment bounded by torsional friction, minimum distances between
the legs in the ground plane, the effort on joint moment vectors, segments near vertical;
and those of the new gaits (issue 18): a flight's zero ground reaction, each foot's centre
of pressure in its own foot (contacts at two heights), the swing foot above a staircase.
Each registers itself in the catalogue (predyn.predict.catalogue)."""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from predyn.dynamics import ground
from predyn.errors import InputError
from predyn.predict.term_base import Term, _common, register
from predyn.predict.terms import FootClearance, JointTorques

__all__ = ["FreeMoment", "PointDistance", "JointMoments", "SegmentInclination", "ball_joint_groups", "Flight", "FootCop", "ReactionSwitch", "StairClearance"]


def _check_points(ctx, points, kind):
    """Each {field: point name} a point of the model, else an InputError naming the field."""
    names = {p.name for p in ctx.model.points}
    for where, n in points.items():
        if n not in names:
            raise InputError(ctx.path, f"terms.{kind}.{where}", f"a point of model {ctx.model.name}", n)


FREE_MOMENT_F0_BW = 0.02  # a free double support's free-moment rows: F_0 / body weight (see FreeMoment.value)


@register
@dataclass
class FreeMoment(Term):
    """Each supporting foot's vertical free moment (the two-step GRF's m_y share) held by
    torsional friction: |m_y| <= c F_y, rows c F_y - m_y >= 0 and c F_y + m_y >= 0 (N m,
    scaled by body weight x 1 m). c (m, `max_ratio_m`) is the torsional friction's lever
    arm, a task parameter (walking: 0.01 m). Without it the ground pays for any yaw
    momentum and nothing rewards arm swing (Park 2008, J Biomech 41:1417; Collins et al.
    2009, Proc R Soc B 276:3679)."""

    needs_dynamics = True
    needs_support = True
    kind = "free_moment"
    schema_props = {"max_ratio_m": {"type": "number", "exclusiveMinimum": 0,
                                    "description": "c: |free moment| <= c x vertical force (m)"},
                    "form": {"enum": ["zmp", "force"], "description": "zmp (default); force: one foot's rows times F_y / body weight "
                             "(defined where F_y = 0, a touch-down from flight; N m)"}}
    ratio: float = 0.01
    form: str = "zmp"

    @classmethod
    def from_spec(cls, spec, ctx):
        return cls(**_common(spec), ratio=float(spec.get("max_ratio_m", 0.01)), form=spec.get("form", "zmp"))

    def value(self, nodes):
        d = nodes[0]
        rows = []
        if self.form == "force" and len(d.phase.supports) == 1:
            # (c F_y -+ m_y) F_y / body weight: m_y F_y without the ZMP's division by F_y
            F, M0 = d.wrench
            fy, myfy = F[1], ground.free_moment_times_fy(F, M0)
            bw = d.body.mass * d.body.gravity
            return ca.vertcat(self.ratio * fy * fy / bw - myfy / bw, self.ratio * fy * fy / bw + myfy / bw)
        if getattr(d.phase, "free_reaction", False):
            # each foot's own wrench: (c (F_y^2 + F_0^2) -+ m_y F_y) / body weight, finite
            # where a foot's F_y is zero (the switches of a free double support). F_0 (2 %
            # of body weight) keeps the rows off zero there: c F_y^2 -+ m_y F_y alone has
            # a zero gradient at F = 0, where an unloading foot's rows all meet; the bound
            # it adds, c F_0^2 / F_y, is 0.15 N m at F_y = F_0 and falls as F_y grows. (The
            # walking step with these rows still ran out of iterations, with or without
            # F_0: docs/realism.md, "double support")
            bw = d.body.mass * d.body.gravity
            f0 = FREE_MOMENT_F0_BW * bw
            for s in d.phase.supports:
                f, m = d.foot_wrenches[s.side]
                myfy = ground.free_moment_times_fy(f, m)
                lim = self.ratio * (f[1] * f[1] + f0 * f0)
                rows += [(lim - myfy) / bw, (lim + myfy) / bw]
            return ca.vertcat(*rows)
        for s in d.phase.supports:
            f, _, my = d.grf[s.side]
            rows += [self.ratio * f[1] - my, self.ratio * f[1] + my]
        return ca.vertcat(*rows)

    def bounds(self, nodes):
        return 0.0, np.inf, nodes[0].body.mass * nodes[0].body.gravity

    def labels(self, n):
        return [f"{s} {k}" for s in ("first", "second") for k in ("c Fy - m", "c Fy + m")][:n]


@register
@dataclass
class PointDistance(Term):
    """Distances between pairs of points in chosen global axes (default x, z: the ground
    plane, Y up) at least min_m (m): the legs kept apart, as PredSim keeps the calcanei
    >= 9 cm, the toes >= 10 cm and the tibiae >= 11 cm apart (Falisse et al. 2019, J R Soc
    Interface 16:20190402; KULeuvenNeuromechanics/PredSim default settings). Rows:
    |p_a - p_b|_axes - min_m >= 0 (m)."""

    kind = "point_distance"
    schema_props = {"pairs": {"type": "array", "minItems": 1, "items": {
        "type": "object", "required": ["a", "b", "min_m"], "additionalProperties": False,
        "properties": {"a": {"type": "string"}, "b": {"type": "string"}, "min_m": {"type": "number", "minimum": 0}}}},
        "axes": {"type": "array", "items": {"enum": ["x", "y", "z"]}, "minItems": 1}}
    pairs: tuple = ()
    axes: tuple = (0, 2)

    @classmethod
    def from_spec(cls, spec, ctx):
        _check_points(ctx, {f"pairs.{k}.{end}": p[end] for k, p in enumerate(spec["pairs"]) for end in ("a", "b")},
                      "point_distance")
        axes = tuple("xyz".index(a) for a in spec.get("axes", ["x", "z"]))
        return cls(**_common(spec), pairs=tuple((p["a"], p["b"], float(p["min_m"])) for p in spec["pairs"]), axes=axes)

    def value(self, nodes):
        d = nodes[0]
        ax = list(self.axes)
        # a smooth norm (1 mm floor): the distance's gradient is defined where points meet
        return ca.vertcat(*[ca.sqrt(ca.sumsqr((d.position(a) - d.position(b))[ax]) + 1e-6) - m for a, b, m in self.pairs])

    def bounds(self, nodes):
        return 0.0, np.inf, 1.0

    def labels(self, n):
        return [f"{a}-{b}" for a, b, _ in self.pairs][:n]


def ball_joint_groups(model, dyn, actuated, tol=1e-9):
    """Groups of actuated revolute DOFs that form one anatomical joint: a chain of DOFs,
    each the child of the one before, whose axes pass through one point at the neutral
    posture (hip 3, ankle 2, shoulder 3, ...). Returns [(dof indices, parent frame index,
    (3, k) neutral axes in the parent frame)] for the groups of two or more."""
    q0 = np.asarray(model.neutral, float)
    axes, origins = (np.asarray(a, float) for a in dyn.joint_axes(q0))
    rot = np.asarray(dyn.frames(q0)[1], float)
    act = set(actuated)
    groups, cur = [], []
    for i, j in enumerate(model.joints):
        ok = i in act and j.revolute
        if ok and cur and j.parent == cur[-1] and np.linalg.norm(origins[:, i] - origins[:, cur[0]]) < tol:
            cur.append(i)
            continue
        if len(cur) >= 2:
            groups.append(cur)
        cur = [i] if ok else []
    if len(cur) >= 2:
        groups.append(cur)
    out = []
    for g in groups:
        parent = model.joints[g[0]].parent
        R0 = rot[:, parent].reshape(3, 3, order="F") if parent >= 0 else np.eye(3)
        out.append((tuple(g), parent, R0.T @ axes[:, g]))
    return out


@register
@dataclass
class JointMoments(JointTorques):
    """Active joint torques with each multi-DOF joint's torques replaced by its moment
    vector on the joint's anatomical axes: the moment M that the joint's generalized
    torques tau_g = A^T M (A: its current global DOF axes, (3, k)) come from, M = A (A^T
    A)^-1 tau_g, expressed on its DOF axes at the neutral posture carried by the proximal
    segment (rows = B^T M; equal to tau_g at the neutral posture). Why: the sum of squared
    generalized torques of Euler-angle DOFs is tau_g^T tau_g = M^T A A^T M, which falls
    below |M|^2 wherever the Euler axes are skewed (A^T A != I away from neutral), so an
    effort on generalized torques rewards postures that skew the gimbal; on anatomical axes
    the cost of a moment does not depend on the joint's posture. N m; cost mode (the
    torque limits stay on the generalized torques, `joint_torques` path)."""

    kind = "joint_moments"
    modes = ("cost",)
    groups: tuple = ()

    @classmethod
    def from_spec(cls, spec, ctx):
        base = JointTorques.from_spec({**spec, "type": "joint_torques"}, ctx)
        groups = tuple(ball_joint_groups(ctx.model, ctx.body.dyn, ctx.body.actuated))
        return cls(**{f.name: getattr(base, f.name) for f in base.__dataclass_fields__.values() if f.init}, groups=groups)

    def value(self, nodes):
        d = nodes[0]
        tau = d.tau_active
        axes, _ = d.axes
        rows = [tau[i] for i in range(tau.numel())]
        for idx, parent, b0 in self.groups:
            A = axes[:, list(idx)]
            t = ca.vertcat(*[tau[i] for i in idx])
            M = A @ ca.solve(A.T @ A, t)
            R = d.rotation(parent) if parent >= 0 else ca.DM.eye(3)
            r = (R @ ca.DM(b0)).T @ M
            for k, i in enumerate(idx):
                rows[i] = r[k]
        return self._powered(ca.vertcat(*[rows[i] for i in d.body.actuated]), nodes)


@register
@dataclass
class SegmentInclination(Term):
    """Segments (each a pair of model points) within max_deg of the global vertical (Y):
    rows cos^2(angle) - cos^2(max) >= 0 with cos^2(angle) = dy^2 / |b - a|^2 (either end
    up). E.g. a lift that ends standing: the trunk (midhip to neck_lower) and the thighs
    near vertical at the end."""

    kind = "segment_inclination"
    schema_props = {"segments": {"type": "array", "minItems": 1, "items": {"type": "array", "items": {"type": "string"},
                                                                             "minItems": 2, "maxItems": 2}},
                    "max_deg": {"type": "number", "exclusiveMinimum": 0, "maximum": 90}}
    segments: tuple = ()
    max_deg: float = 10.0

    @classmethod
    def from_spec(cls, spec, ctx):
        _check_points(ctx, {f"segments.{k}.{e}": n for k, seg in enumerate(spec["segments"]) for e, n in enumerate(seg)},
                      "segment_inclination")
        return cls(**_common(spec), segments=tuple(tuple(s) for s in spec["segments"]), max_deg=float(spec.get("max_deg", 10.0)))

    def value(self, nodes):
        d = nodes[0]
        rows = []
        for a, b in self.segments:
            v = d.position(b) - d.position(a)
            rows.append(v[1] ** 2 / ca.sumsqr(v) - np.cos(np.deg2rad(self.max_deg)) ** 2)
        return ca.vertcat(*rows)

    def bounds(self, nodes):
        return 0.0, np.inf, 1.0

    def labels(self, n):
        return [f"{a}-{b}" for a, b in self.segments][:n]


@register
@dataclass
class Flight(Term):
    """A phase without contact (running's flight): no ground reaction, so the six virtual
    generalized forces of the inverse dynamics are zero (N for the three translations,
    N m for the three rotations; scaled by body weight and body weight x 1 m): the body's
    linear momentum changes by gravity alone and its angular momentum about the centre of
    mass is conserved. The builder adds it to every phase whose contact list is empty."""

    needs_dynamics = True
    kind = "flight"
    modes = ("path",)

    @classmethod
    def from_spec(cls, spec, ctx):
        return cls(**_common(spec))

    def applies_to(self, phase):
        return phase is not None and not phase.supports and super().applies_to(phase)

    def value(self, nodes):
        d = nodes[0]
        return d.tau_raw[d.body.virtual]

    def bounds(self, nodes):
        return 0.0, 0.0, nodes[0].body.mass * nodes[0].body.gravity

    def labels(self, n):
        return ["F_x", "F_y", "F_z", "M_1", "M_2", "M_3"][:n]


@dataclass
class ReactionSwitch(Term):
    """A free double support's reactions continuous through its switches: at the phase's
    start the touch-down foot's wrench is zero (heel strike), at its end the other foot's
    (toe-off); rows F / body weight and M_0 / (body weight x 1 m). Added by the assembly to
    each phase with `reaction: free` (predyn.tasks.body_case.assemble_groups), not listed in
    a task file."""

    needs_dynamics = True
    needs_support = True
    kind = "reaction_switch"
    at_end: bool = False

    def value(self, nodes):
        d = nodes[0]
        side = d.phase.touch_down
        if self.at_end:
            side = next(s.side for s in d.phase.supports if s.side != side)
        f, m = d.foot_wrenches[side]
        bw = d.body.mass * d.body.gravity
        return ca.vertcat(f, m) / bw

    def bounds(self, nodes):
        return 0.0, 0.0, nodes[0].body.mass * nodes[0].body.gravity

    def labels(self, n):
        return ["F_x", "F_y", "F_z", "M_x", "M_y", "M_z"][:n]


@register
@dataclass
class FootCop(Term):
    """Each supporting foot's centre of pressure inside that foot's own contact polygon,
    `min_margin_m` (m) in: signed distances to its edges (x, z on the foot's tread). The
    balance condition for contacts at two heights (a stair's double support), where the
    ZMP of one plane does not exist (Sardain & Bessonnet 2004, IEEE Trans Syst Man Cybern A
    34:630): the ground wrench split between the feet as the book's two-step algorithm
    does (predyn.predict.evaluation.NodeData.grf), each share held by its own foot. On
    level ground the split is the book's, and the share-weighted centres of pressure are
    its ZMP (tests/test_stairs.py)."""

    needs_dynamics = True
    needs_support = True
    kind = "foot_cop"
    schema_props = {"min_margin_m": {"type": "number"}}
    min_margin: float = 0.0
    order: dict = field(default_factory=dict)  # phase name -> {side: ordered point names}

    @classmethod
    def from_spec(cls, spec, ctx):
        return cls(**_common(spec), min_margin=float(spec.get("min_margin_m", 0.0)), order=ctx.task.require("foot_polygons", cls.kind))

    def _edges(self, d):
        out = []
        for s in d.phase.supports:
            o = self.order[d.phase.name][s.side]
            out += [(s.side, o[k], o[(k + 1) % len(o)]) for k in range(len(o))]
        return out

    def value(self, nodes):
        d = nodes[0]
        xz = lambda n: (d.position(n)[0], d.position(n)[2])  # noqa: E731
        rows = []
        if getattr(d.phase, "free_reaction", False):
            # each foot's own wrench (level ground), rows x F_y / body weight: finite where
            # a foot's F_y is zero
            bw = d.body.mass * d.body.gravity
            for s in d.phase.supports:
                f, m = d.foot_wrenches[s.side]
                o = self.order[d.phase.name][s.side]
                if len(o) == 2:
                    # a foot on two points (a heel line): its centre of pressure on that
                    # segment, one equality (an equality as two opposite inequalities
                    # leaves an interior-point method no interior) and its two ends
                    a, b = xz(o[0]), xz(o[1])
                    gx, gz = b[0] - a[0], b[1] - a[1]
                    length = ca.sqrt(gx**2 + gz**2)
                    fx_c, fz_c = m[2], -m[0]  # F_y x the centre of pressure (x, z)
                    rows += [ground.edge_moment(f, m, a, b) / bw,
                             (gx * (fx_c - f[1] * a[0]) + gz * (fz_c - f[1] * a[1])) / length / bw,
                             (gx * (f[1] * b[0] - fx_c) + gz * (f[1] * b[1] - fz_c)) / length / bw]
                else:
                    rows += [(ground.edge_moment(f, m, xz(o[k]), xz(o[(k + 1) % len(o)])) - self.min_margin * f[1]) / bw
                             for k in range(len(o))]
            return ca.vertcat(*rows)
        for side, p, q in self._edges(d):
            cx, cz = d.grf[side][1]
            rows.append(ground.edge_margin(cx, cz, xz(p), xz(q)))
        return ca.vertcat(*rows)

    def margin_m(self, d, min_vertical_bw=0.01):
        """Smallest margin (m) of a loaded foot's centre of pressure in its own contact at
        node d (the output check of a free double support): signed distances to the
        polygon's edges, for a foot on two points minus its distance from that line and its
        distance past either end; feet carrying less than `min_vertical_bw` are left out."""
        xz = lambda n: (d.position(n)[0], d.position(n)[2])  # noqa: E731
        bw = d.body.mass * d.body.gravity
        out = []
        for s in d.phase.supports:
            f, m = d.foot_wrenches[s.side]
            cx, cz, _ = ground.zmp(f, m)
            fy = f[1]
            o = self.order[d.phase.name][s.side]
            if len(o) == 2:
                a, b = xz(o[0]), xz(o[1])
                gx, gz = b[0] - a[0], b[1] - a[1]
                length = ca.sqrt(gx**2 + gz**2)
                along = (gx * (cx - a[0]) + gz * (cz - a[1])) / length
                rows = [-ca.fabs(ground.edge_margin(cx, cz, a, b)), along, length - along]
            else:
                rows = [ground.edge_margin(cx, cz, xz(o[k]), xz(o[(k + 1) % len(o)])) for k in range(len(o))]
            out.append(ca.if_else(fy > min_vertical_bw * bw, ca.mmin(ca.vertcat(*rows)), np.inf))
        return ca.mmin(ca.vertcat(*out))

    def bounds(self, nodes):
        d = nodes[0]
        if getattr(d.phase, "free_reaction", False):
            lb = np.concatenate([[0.0, 0.0, 0.0] if len(self.order[d.phase.name][s.side]) == 2 else
                                 np.zeros(len(self.order[d.phase.name][s.side])) for s in d.phase.supports])
            ub = np.concatenate([[0.0, np.inf, np.inf] if len(self.order[d.phase.name][s.side]) == 2 else
                                 np.full(len(self.order[d.phase.name][s.side]), np.inf) for s in d.phase.supports])
            return lb, ub, 1.0
        return self.min_margin, np.inf, 1.0


def _sigmoid(v):
    return 0.5 * (1.0 + ca.tanh(0.5 * v))


@register
@dataclass
class StairClearance(FootClearance):
    """Foot points not in contact above a staircase: height >= min_height_m (m) over the
    smoothed stair profile sum_k rise sigma((x - x_k) / width), risers at x_k (m, global:
    the start's left heel is at x = 0), each `rise_m` high; sigma the logistic function and
    width `edge_width_m` (default 0.01 m) the rounding of each nosing; `rise_m` defaults to
    the task's gait.rise_m."""

    kind = "stair_clearance"
    schema_props = {**FootClearance.schema_props, "risers_x_m": {"type": "array", "items": {"type": "number"}},
                    "rise_m": {"type": "number", "exclusiveMinimum": 0}, "edge_width_m": {"type": "number", "exclusiveMinimum": 0}}
    risers: tuple = ()
    rise: float = 0.0
    width: float = 0.01

    @classmethod
    def from_spec(cls, spec, ctx):
        base = FootClearance.from_spec(spec, ctx)
        # the riser: the term's own, else the task's (gait.rise_m)
        rise = float(spec.get("rise_m", ctx.task.rise))
        if rise <= 0.0:
            raise InputError(ctx.path, "terms.stair_clearance.rise_m", "a riser height > 0 (m), here or as gait.rise_m", rise)
        return cls(**_common(spec), min_height=base.min_height, points=base.points, risers=tuple(float(x) for x in spec["risers_x_m"]),
                   rise=rise, width=float(spec.get("edge_width_m", 0.01)))

    def profile(self, x):
        """Smoothed stair height (m) at x (m)."""
        return sum(self.rise * _sigmoid((x - xk) / self.width) for xk in self.risers)

    def value(self, nodes):
        d = nodes[0]
        return ca.vertcat(*[d.position(p)[1] - self.profile(d.position(p)[0]) for p in self._free(d)])
