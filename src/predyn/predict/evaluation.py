"""Per-node evaluation data (Pinocchio's Model/Data split): the immutable `Body` (model,
dynamics, active DOFs, frozen values, parameter layout) and, for one symbolic node time,
`NodeData` that computes every quantity a term reads exactly once: full q, qd, qdd; the
positions and velocities of all named points; the COM; inverse dynamics without ground
reaction; the ground wrench, ZMP and the per-foot ground reactions of the node's phase;
and the real joint torques with those reactions applied (FORMULATION sec. 3-4).

Quantities are CasADi SX built lazily: a term that needs only point heights never pulls
in the inverse dynamics.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import casadi as ca
import numpy as np

from predyn.dynamics import ground
from predyn.dynamics.momentum import angular_momentum_function


@dataclass
class Parameters:
    """NLP parameters by name: shape (rows,) and default; flat vector in declaration order."""

    entries: list = field(default_factory=list)  # (name, size, default (size,), unit)

    def add(self, name, default, unit=""):
        default = np.atleast_1d(np.asarray(default, float)).ravel()
        for n, size, _, _ in self.entries:
            if n == name:
                if size != default.size:
                    raise ValueError(f"parameter {name!r} declared with sizes {size} and {default.size}")
                return
        self.entries.append((name, default.size, default, unit))

    @property
    def size(self):
        return sum(e[1] for e in self.entries)

    def __contains__(self, name):
        return any(e[0] == name for e in self.entries)

    def slice(self, name):
        k = 0
        for n, size, _, _ in self.entries:
            if n == name:
                return slice(k, k + size)
            k += size
        raise KeyError(f"unknown NLP parameter {name!r}; known: {[e[0] for e in self.entries]}")

    def pack(self, values=None):
        values = dict(values or {})
        unknown = set(values) - {e[0] for e in self.entries}
        if unknown:
            raise KeyError(f"unknown NLP parameters {sorted(unknown)}; known: {[e[0] for e in self.entries]}")
        return np.concatenate([np.broadcast_to(np.asarray(values.get(n, d), float).ravel(), (s,)) for n, s, d, _ in self.entries]) \
            if self.entries else np.zeros(0)


@dataclass(frozen=True)
class Support:
    """One foot's contact in a phase: its contact points (model point names) and the
    frame the ground reaction is applied to (the contact points' frame nearest the root)."""

    side: str  # "r" | "l"
    points: tuple
    frame: int


def generic_posture(model, active, sd=0.05, seed=0):
    """A posture near neutral for rank tests of point rows (n,): the active DOFs moved by
    N(0, sd) (fixed seed), the frozen ones where the motion holds them. Perturbing a frozen
    DOF too would test a foot the motion never has: with the ankle's inversion frozen the
    heel's two corners lie on a line across the foot, and their heights cannot fix its pitch."""
    q = np.array(model.neutral, float)
    noise = np.random.default_rng(seed).standard_normal(model.ndof)
    idx = np.asarray(active, int)
    q[idx] += sd * noise[idx]
    return q


def point_jacobians(dyn, active, q, points):
    """{point: (3, n_active) d position / d q_active} at the posture q (numeric)."""
    qs = ca.SX.sym("q", dyn.model.ndof)
    pos = dyn.points(qs, ca.SX.zeros(dyn.model.ndof), ca.SX.zeros(dyn.model.ndof))[0]
    names = [p.name for p in dyn.model.points]
    cols = [names.index(p) for p in points]
    jac = ca.Function("jp", [qs], [ca.jacobian(ca.vec(pos[:, cols]), qs)])
    J = np.asarray(jac(q))[:, active]
    return {p: J[3 * k : 3 * k + 3] for k, p in enumerate(points)}


def independent_rows(candidates, selected=(), tol=1e-8):
    """Greedy: the keys of `candidates` ({key: row (n,)}, in order) whose rows raise the
    rank of the matrix of `selected` rows and the ones kept before them."""
    kept, basis = [], [np.asarray(r, float) for r in selected]
    rank = np.linalg.matrix_rank(np.array(basis), tol) if basis else 0
    for key, row in candidates.items():
        trial = np.array(basis + [np.asarray(row, float)])
        r = np.linalg.matrix_rank(trial, tol * max(1.0, np.abs(trial).max()))
        if r > rank:
            kept.append(key)
            basis.append(np.asarray(row, float))
            rank = r
    return kept


def rigid_contact_rows(jacobians, points):
    """Non-redundant ground-contact rows for points held on the ground: per point, whether
    its height is a row and which velocity components (0 x, 1 y, 2 z) are. A row that is
    a linear combination of earlier ones (points of one rigid body beyond the six rows
    that fix it, a toe pinned through a joint parallel to the ball line, ...) would make
    the constraint Jacobian singular; it is dropped by a rank test of the point
    Jacobians (`jacobians`: {point: (3, n)} at a generic posture)."""
    heights = independent_rows({p: jacobians[p][1] for p in points})
    vel = independent_rows({(p, c): jacobians[p][c] for p in points for c in (0, 1, 2)})
    return {p: (p in heights, tuple(c for (q, c) in vel if q == p)) for p in points}


@dataclass(frozen=True)
class Phase:
    """A time interval [start, end] (normalised) with its supports (none, one or two
    feet) and its balance condition: "zmp" (the ZMP in the support polygon, where a task
    has that term) or "flight" (no contact: no ground reaction)."""

    name: str
    start: float
    end: float
    supports: tuple
    contact_rows: tuple = ()  # ((point, height?, velocity components), ...) from rigid_contact_rows
    balance: str = "zmp"
    heights: tuple = ()  # ((side, ground height under that foot (m)), ...); absent: 0
    # two supports: "split", the book's two-step split of the ground wrench by distance;
    # "free", each foot's own wrench, the `touch_down` foot's from the Layout's extra
    # channels (NodeData.foot_wrenches)
    reaction: str = "split"
    touch_down: str | None = None  # "l" | "r": the foot that strikes at the phase's start

    @property
    def free_reaction(self):
        return self.reaction == "free" and len(self.supports) == 2

    @property
    def contact_points(self):
        return tuple(p for s in self.supports for p in s.points)

    def height(self, side):
        """Height (m) of the ground under the foot `side` ('l'/'r') in this phase."""
        return dict(self.heights).get(side, 0.0)


class Body:
    """Immutable part: model, dynamics (with the task's external loads, whose force and
    moment values are NLP parameters `load:<name>`, or computed from the node by a load
    model: `load_models` {name: callable(NodeData) -> (force (3,), free moment (3,)),
    global N and N m}, e.g. a carried box's reaction on a hand), which DOFs are active,
    and the values the frozen ones are held at (SI); `passive`: the passive joint moments
    (predyn.dynamics.passive) that carry part of the joint torques, or None."""

    def __init__(self, model, dynamics, active, frozen_values, params, load_names=(), load_models=None, passive=None,
                 reaction_as_wrench=False, extra_channels=0):
        self.model, self.dyn = model, dynamics
        # the Layout's extra spline channels each node sees (a free double support's
        # touch-down foot wrench: 6), after the states in a node's y
        self.extra_channels = int(extra_channels)
        # predyn.dynamics.passive.PassiveJointMoments or None: the tissue's share of tau
        self.passive = passive
        self.active = list(active)
        self.frozen_values = np.asarray(frozen_values, float)
        self.params = params
        self.load_names = tuple(load_names)
        self.load_models = dict(load_models or {})
        self.point_names = [p.name for p in model.points]
        self.actuated = [i for i, j in enumerate(model.joints) if not _virtual(model, i)]
        self.virtual = [i for i in range(model.ndof) if i not in self.actuated]
        self.mass = float(model.total_mass)
        self.gravity = model.gravity_magnitude  # m/s^2
        # single support: the ground reaction applied as its wrench about the origin
        # (a gait with flight phases, whose stance starts and ends at F_y = 0) instead of
        # at the ZMP; the same torques wherever F_y > 0
        self.reaction_as_wrench = bool(reaction_as_wrench)

    def full(self, active_values, frozen=None):
        """Full (n,) vector (SX) of active values with frozen DOFs as constants."""
        n = self.model.ndof
        vals = self.frozen_values if frozen is None else frozen
        out = [ca.SX(float(vals[i])) for i in range(n)]
        for k, i in enumerate(self.active):
            out[i] = active_values[k]
        return ca.vertcat(*out)


def _virtual(model, i):
    """The 6 global DOFs of the virtual branch: the root chain up to the first massive link."""
    chain, k = [], 0
    for j in model.joints:
        chain.append(j.index)
        if j.link.mass > 0:
            break
    return i in chain[:6] and len(chain) >= 6


class NodeData:
    """Quantities at one node time. y: the node's state slice (3 n_a,) [q_a, qd_a, qdd_a];
    p: SX (n_p,) parameters; phase: the node's Phase (None outside contact tasks); extra:
    the Layout's extra channels at the node (a free double support's reaction, see
    foot_wrenches), or None."""

    def __init__(self, body, y, p, phase=None, extra=None):
        self.body, self.y, self.p, self.phase, self.extra = body, y, p, phase, extra
        na = len(body.active)
        self.q = body.full(y[0:na])
        self.qd = body.full(y[na : 2 * na], np.zeros(body.model.ndof))
        self.qdd = body.full(y[2 * na : 3 * na], np.zeros(body.model.ndof))
        self._memo = {}

    def memo(self, key, compute):
        """A quantity computed once per node by whoever asks first (e.g. a carried box's
        pose, read by several terms)."""
        if key not in self._memo:
            self._memo[key] = compute()
        return self._memo[key]

    def param(self, name):
        return self.p[self.body.params.slice(name)]

    @cached_property
    def _points(self):
        return self.body.dyn.points(self.q, self.qd, self.qdd)

    def position(self, name):
        return self._points[0][:, self.body.point_names.index(name)]

    def velocity(self, name):
        return self._points[1][:, self.body.point_names.index(name)]

    def acceleration(self, name):
        return self._points[2][:, self.body.point_names.index(name)]

    @cached_property
    def _frames(self):
        return self.body.dyn.frames(self.q)

    def rotation(self, frame):
        """(3, 3) global rotation of a joint frame (index) at the node."""
        return ca.reshape(self._frames[1][:, frame], 3, 3)

    @cached_property
    def com(self):
        return self.body.dyn.com(self.q, self.qd, self.qdd)[0]

    @cached_property
    def angular_momentum(self):
        """(3,) kg m^2/s: the whole-body angular momentum about the COM, global axes."""
        return angular_momentum_function(self.body.dyn)(self.q, self.qd)[0]

    @cached_property
    def axes(self):
        return self.body.dyn.joint_axes(self.q)

    @cached_property
    def tau_raw(self):
        """Inverse dynamics with the task's loads and no ground reaction (n,)."""
        dyn, b = self.body.dyn, self.body
        if not dyn.loads:
            return dyn.inverse_dynamics(self.q, self.qd, self.qdd)
        fs, hs = [], []
        for n in b.load_names:
            if n in b.load_models:
                f, h = b.load_models[n](self)
            else:
                f, h = self.param(f"load:{n}"), ca.SX.zeros(3)
            fs.append(f)
            hs.append(h)
        return dyn.inverse_dynamics(self.q, self.qd, self.qdd, ca.horzcat(*fs), ca.horzcat(*hs))

    @cached_property
    def wrench(self):
        """(F, M_0): the ground wrench that cancels the virtual-branch forces (N, N m)."""
        axes, origins = self.axes
        v = self.body.virtual
        return ground.virtual_wrench(self.tau_raw[v], axes[:, v], origins[:, v[3]])

    @cached_property
    def zmp(self):
        """(x, z, m_y): ZMP (m) and the vertical free moment (N m) on the ground plane of
        the node's support: y = 0, a single foot's tread, or (feet at two heights, a
        stair's double support) the plane at their share-weighted height (see grf)."""
        F, M0 = self.wrench
        return ground.zmp(F, M0, self.zmp_plane)

    @cached_property
    def zmp_plane(self):
        """Height (m) of the plane the ZMP is found on: 0 without supports, the tread of the
        supporting feet when they share one, else the share-weighted height (see grf)."""
        sup = self.phase.supports if self.phase is not None else ()
        hs = {self.phase.height(s.side) for s in sup}
        if len(hs) <= 1:
            return hs.pop() if hs else 0.0
        return self._double_support_plane[2]

    @cached_property
    def _double_support_plane(self):
        """(share_a, share_b, height): the book's shares (by distance from the ZMP to the
        feet) from the ZMP on the plane halfway between the feet's heights, and the
        share-weighted height of the plane on which the split's points reproduce M_0."""
        F, M0 = self.wrench
        sa_, sb_ = self.phase.supports
        ha, hb = self.phase.height(sa_.side), self.phase.height(sb_.side)
        zx, zz, _ = ground.zmp(F, M0, 0.5 * (ha + hb))
        sa, sb = ground.split_shares(zx, zz, self.support_xz(sa_), self.support_xz(sb_))
        return sa, sb, sa * ha + sb * hb

    def support_xz(self, support):
        """Reference point (x, z) of a support: the mean of its contact points."""
        pts = [self.position(n) for n in support.points]
        return (sum(p[0] for p in pts) / len(pts), sum(p[2] for p in pts) / len(pts))

    @cached_property
    def foot_wrenches(self):
        """A free double support's per-foot ground wrenches {side: (F (3,) N, M_0 (3,) N m
        about the global origin)}: the touch-down foot's from the extra channels (F / body
        weight, M_0 / (body weight x 1 m)), the other foot's the rest of the ground wrench,
        so the two together are the wrench the motion needs."""
        F, M0 = self.wrench
        if self.extra is None:
            raise ValueError(f"phase {self.phase.name!r}: reaction free needs the Layout's reaction channels")
        bw = self.body.mass * self.body.gravity
        td = self.phase.touch_down
        other = next(s.side for s in self.phase.supports if s.side != td)
        Fa, Ma = bw * self.extra[0:3], bw * self.extra[3:6]
        return {td: (Fa, Ma), other: (F - Fa, M0 - Ma)}

    @cached_property
    def grf(self):
        """Per side 'r'/'l': (force (3,), cop (x, z), free moment m_y) of the node's
        phase; a side off the ground is absent (a free double support: each foot's centre
        of pressure divides by its F_y, undefined at the switches where it is zero; the
        terms there read foot_wrenches)."""
        sup = self.phase.supports
        if not sup:  # a flight: no ground reaction
            return {}
        if self.phase.free_reaction:
            return {side: (f, (x, z), my) for side, (f, m) in self.foot_wrenches.items()
                    for x, z, my in [ground.zmp(f, m, self.phase.height(side))]}
        F, _ = self.wrench
        zx, zz, my = self.zmp
        if len(sup) == 1:
            return {sup[0].side: (F, (zx, zz), my)}
        a, b = self.support_xz(sup[0]), self.support_xz(sup[1])
        if self.phase.height(sup[0].side) != self.phase.height(sup[1].side):
            # feet at two heights (Sardain & Bessonnet 2004: no single ZMP plane): the
            # book's two-step split with the offset found on the share-weighted plane,
            # so that sum share_i (p_i x F) + m_y e_y = M_0 with p_i on each foot's tread
            sa, sb, _ = self._double_support_plane
        else:
            sa, sb = ground.split_shares(zx, zz, a, b)
        pa, pb = ground.split_points(zx, zz, a, b, sa, sb)
        return {sup[0].side: (sa * F, pa, sa * my), sup[1].side: (sb * F, pb, sb * my)}

    @cached_property
    def tau(self):
        """Real joint torques (n,): inverse dynamics with the ground reactions applied
        (the six virtual entries are then zero up to round-off)."""
        if self.phase is None or not self.phase.supports:
            return self.tau_raw
        tau = self.tau_raw
        if len(self.phase.supports) == 1 and self.body.reaction_as_wrench:
            # the whole ground wrench on the foot, about the origin: the same torques as
            # at the ZMP with its free moment, without dividing by F_y (zero at touch-down)
            F, M0 = self.wrench
            s = self.phase.supports[0]
            return tau + self.body.dyn.wrench_tau(s.frame, ca.DM.zeros(3), F, M0, q=self.q)
        if self.phase.free_reaction:
            # each foot's wrench about the origin (no division by a foot's F_y)
            for s in self.phase.supports:
                f, m = self.foot_wrenches[s.side]
                tau = tau + self.body.dyn.wrench_tau(s.frame, ca.DM.zeros(3), f, m, q=self.q)
            return tau
        for s in self.phase.supports:
            force, cop, my = self.grf[s.side]
            # the reaction on the support's body, as generalized forces (-J^T w)
            tau = tau + self.body.dyn.wrench_tau(s.frame, ca.vertcat(cop[0], self.phase.height(s.side), cop[1]), force,
                                                 ca.vertcat(0.0, my, 0.0), q=self.q)
        return tau

    @cached_property
    def tau_passive(self):
        """Passive joint moments (n,) N m at (q, qd): zero without a passive model."""
        if self.body.passive is None:
            return ca.SX.zeros(self.body.model.ndof)
        return self.body.passive.torque(self.q, self.qd)

    @cached_property
    def tau_active(self):
        """The joint torques muscles must supply (n,): the net torques `tau` less the
        passive moments (tau = tau_active + tau_passive)."""
        if self.body.passive is None:
            return self.tau
        return self.tau - self.tau_passive
