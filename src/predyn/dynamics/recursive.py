"""Forward recursive kinematics (A, B, C) and backward recursive Lagrangian inverse
dynamics (D, E, F, G) on a branched DH tree (FORMULATION sec. 3, book 4.5 and 7.5).

Everything is a CasADi SX graph built once per (model, load layout): the same Function
gives numbers and exact derivatives. Homogeneous 4x4 matrices throughout; the derivative
of a joint transform uses Uicker's Q matrices: dT/dq = origin * Q * DH(q).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

# dDH/dtheta = Q_R * DH (revolute), dDH/dd = Q_P * DH (prismatic)
_Q_REVOLUTE = np.array([[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]], float)
_Q_PRISMATIC = np.array([[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 1], [0, 0, 0, 0]], float)


@dataclass(frozen=True)
class ExternalLoad:
    """Where an external force/moment acts: a joint frame and a point in it (m).

    The force (N) and moment (N m) values, global axes, are inputs of the dynamics
    functions (one (3,) column each per load), so a load can vary over time or be a
    study parameter without rebuilding.
    """

    name: str
    frame: int
    point: tuple = (0.0, 0.0, 0.0)


def _snap(x, tol=1e-12):
    """Round numeric values within tol of 0 or +-1 to exactly that, so the SX graph drops
    the terms cos(pi/2) = 6e-17 would otherwise keep (fewer nodes, faster derivatives)."""
    x = np.asarray(x, float)
    out = x.copy()
    for v in (0.0, 1.0, -1.0):
        out[np.abs(x - v) < tol] = v
    return out


def _trig(angle):
    """cos and sin of a numeric (snapped) or symbolic angle."""
    if isinstance(angle, (int, float, np.floating)):
        return float(_snap(np.cos(angle))), float(_snap(np.sin(angle)))
    return ca.cos(angle), ca.sin(angle)


def dh_matrix(theta, d, a, alpha):
    """DH transform Rz(theta) Tz(d) Tx(a) Rx(alpha) as a 4x4 SX (theta or d symbolic)."""
    ct, st = _trig(theta)
    ca_, sa = _trig(float(alpha))
    return ca.vertcat(
        ca.horzcat(ct, -ca_ * st, sa * st, a * ct),
        ca.horzcat(st, ca_ * ct, -sa * ct, a * st),
        ca.horzcat(0, sa, ca_, d),
        ca.horzcat(0, 0, 0, 1),
    )


def _trace_product(a, b):
    """tr(a b) without forming the product."""
    return ca.sum1(ca.sum2(a * b.T))


def _col3(x):
    if isinstance(x, (ca.SX, ca.MX, ca.DM)):
        return ca.reshape(x, 3, 1)
    return ca.DM(np.asarray(x, float).reshape(3, 1))


class JointLoadsMixin:
    """Loads as generalized forces through the global joint axes (both formulations).

    Needs `model`, `q`, `joint_axes` (Function q -> axes[3,n], origins[3,n]),
    `_joint_axes_sx` (the same two as SX in `q`) and a dict `_wrench_functions`.
    """

    def ancestors(self, frame):
        """Joint indices whose motion moves `frame`'s body: frame itself and its ancestors, root last."""
        out, i = [], int(frame)
        while i >= 0:
            out.append(i)
            i = self.model.joints[i].parent
        return out

    def wrench_tau(self, frame, c, f, m=None, q=None):
        """Generalized forces (n,) of a global force f (3,) at the global point c (3,) plus a
        free moment m (3,) on the body of `frame`: -J_c^T f - J_w^T m, i.e.
        tau_i = -(axis_i . ((c - o_i) x f + m)) for revolute ancestors i (frame included),
        -(axis_i . f) for prismatic ones, 0 for joints that do not move the frame.

        c, f, m: SX/MX/DM/numpy (3,); q: None for this object's SX symbol `self.q` (the
        expression then shares the nodes of the other Functions' graphs), else any q (n,)
        (evaluated through `joint_axes`). Returns a column of the type of the inputs.
        """
        n = self.model.ndof
        if not isinstance(frame, (int, np.integer)) or isinstance(frame, bool) or not 0 <= frame < n:
            raise ValueError(f"wrench_tau: frame must be a joint index 0..{n - 1}, got {frame!r}")
        if q is None:
            if any(isinstance(x, ca.MX) for x in (c, f, m)):
                raise TypeError("wrench_tau: with MX c, f or m pass q (the symbols here are SX)")
            axes, origins = self._joint_axes_sx
        else:
            axes, origins = self.joint_axes(q)
        kinds = [j.revolute for j in self.model.joints]
        c, f = _col3(c), _col3(f)
        m = None if m is None else _col3(m)
        anc = set(self.ancestors(frame))
        out = []
        for i in range(n):
            if i not in anc:
                out.append(0)
                continue
            a = axes[:, i]
            if kinds[i]:
                mom = ca.cross(c - origins[:, i], f)
                if m is not None:
                    mom = mom + m
                out.append(-ca.dot(a, mom))
            else:
                out.append(-ca.dot(a, f))
        return ca.vertcat(*out)

    def wrench_tau_function(self, frame):
        """wrench_tau of `frame` as a Function (q[n], c[3], f[3], m[3]) -> tau[n] (cached)."""
        if frame not in self._wrench_functions:
            c, f, m = (ca.SX.sym(s, 3) for s in ("c", "f", "m"))
            self._wrench_functions[frame] = ca.Function(
                f"wrench_tau_{frame}", [self.q, c, f, m], [self.wrench_tau(frame, c, f, m)], ["q", "c", "f", "m"], ["tau"]
            )
        return self._wrench_functions[frame]


class Dynamics(JointLoadsMixin):
    """Kinematics and inverse dynamics Functions of one model with one load layout.

    Functions (all column vectors; n = model.ndof, K = len(loads)):
      inverse_dynamics(q[n], qd[n], qdd[n], f[3,K], h[3,K]) -> tau[n]
        (N m for revolute DOFs, N for prismatic; f, h global; h a free moment)
      frames(q[n]) -> origins[3,n], rotations[9,n] (column-major 3x3 per frame)
      points(q[n], qd[n], qdd[n]) -> pos[3,P], vel[3,P], acc[3,P] for model.points
      com(q[n], qd[n], qdd[n]) -> c[3], cd[3], cdd[3] of the whole body
      joint_axes(q[n]) -> axes[3,n], origins[3,n]: global joint axis (z of A_p * origin)
        and a point on it (that frame's origin); see also wrench_tau
    gravity: (3,) m/s^2 overriding model.gravity (default: the model's).
    The load-free ID is `inverse_dynamics` with K = 0 (then it takes only q, qd, qdd).
    """

    formulation = "lagrangian"

    def __init__(self, model, loads=(), gravity=None):
        self.model = model
        self.loads = tuple(loads)
        for ld in self.loads:
            if isinstance(ld.frame, bool) or not isinstance(ld.frame, (int, np.integer)) or not 0 <= ld.frame < model.ndof:
                raise ValueError(f"ExternalLoad {ld.name!r}: frame must be a joint index 0..{model.ndof - 1} of model {model.name}, got {ld.frame!r}")
        # a task may override the model's gravity (e.g. the book's gravity-free time-optimal arm)
        self.gravity = tuple(model.gravity if gravity is None else (float(g) for g in gravity))
        n = model.ndof
        self.q, self.qd, self.qdd = (ca.SX.sym(s, n) for s in ("q", "qd", "qdd"))
        self._forward()
        self.inverse_dynamics = self._inverse_dynamics_function()
        self.frames = ca.Function(
            "frames",
            [self.q],
            [ca.horzcat(*[a[:3, 3] for a in self.A]), ca.horzcat(*[ca.vec(a[:3, :3]) for a in self.A])],
            ["q"],
            ["origins", "rotations"],
        )
        self.points = self._points_function()
        self.com = self._com_function()
        self._joint_axes_sx = (ca.horzcat(*self.axis), ca.horzcat(*self.axis_origin))
        self.joint_axes = ca.Function("joint_axes", [self.q], list(self._joint_axes_sx), ["q"], ["axes", "origins"])
        self._wrench_functions = {}

    # -- forward recursion --------------------------------------------------------------
    def _forward(self):
        m = self.model
        self.T, self.dT, self.A, self.B, self.C, self.dA, self.axis = [], [], [], [], [], [], []
        self.axis_origin = []
        for j in m.joints:
            qj, qdj, qddj = self.q[j.index], self.qd[j.index], self.qdd[j.index]
            if j.revolute:
                dh, qmat = dh_matrix(qj + j.theta, j.d, j.a, j.alpha), _Q_REVOLUTE
            else:
                dh, qmat = dh_matrix(j.theta, qj + j.d, j.a, j.alpha), _Q_PRISMATIC
            origin = ca.DM(_snap(np.asarray(j.origin)))
            t = origin @ dh
            dt = origin @ (qmat @ dh)
            ddt = origin @ (qmat @ (qmat @ dh))
            if j.parent < 0:
                a_p, b_p, c_p = ca.DM.eye(4), None, None
            else:
                a_p, b_p, c_p = self.A[j.parent], self.B[j.parent], self.C[j.parent]
            a = a_p @ t
            da = a_p @ dt
            b = da * qdj
            c = da * qddj + (a_p @ ddt) * qdj**2
            if b_p is not None:
                b = b + b_p @ t
                c = c + c_p @ t + 2 * (b_p @ dt) * qdj
            self.T.append(t)
            self.dT.append(dt)
            self.A.append(a)
            self.B.append(b)
            self.C.append(c)
            self.dA.append(da)
            # joint axis in global coordinates: z of A_p * origin (used by free moments)
            k = a_p @ origin
            self.axis.append(k[:3, 2])
            self.axis_origin.append(k[:3, 3])

    # -- backward recursion -------------------------------------------------------------
    def _inverse_dynamics_function(self):
        m, n, nl = self.model, self.model.ndof, len(self.loads)
        f = ca.SX.sym("f", 3, nl)
        h = ca.SX.sym("h", 3, nl)
        g4 = ca.DM([*self.gravity, 0.0])
        f4 = ca.vertcat(f, ca.SX.zeros(1, nl))
        D, E, F, G = [None] * n, [None] * n, [None] * n, [None] * n
        tau = [None] * n
        children = [m.children(i) for i in range(n)]
        for j in reversed(m.joints):
            i = j.index
            lk = j.link
            d = ca.DM(lk.pseudo_inertia) @ self.C[i].T
            e = ca.DM([*(lk.mass * np.asarray(lk.com)), lk.mass])
            fi = ca.SX.zeros(4, nl)
            gi = ca.SX.zeros(3, 1)
            for k, load in enumerate(self.loads):
                if load.frame == i:
                    fi[:, k] = ca.DM([*load.point, 1.0])
                    gi = gi + h[:, k]
            for c in children[i]:
                d = d + self.T[c] @ D[c]
                e = e + self.T[c] @ E[c]
                fi = fi + self.T[c] @ F[c]
                gi = gi + G[c]
            D[i], E[i], F[i], G[i] = d, e, fi, gi
            da = self.dA[i]
            t = _trace_product(da, d) - g4.T @ (da @ e)
            if nl:
                t = t - ca.sum2(ca.sum1(f4 * (da @ fi)))
                if j.revolute:
                    t = t - ca.dot(gi, self.axis[i])
            tau[i] = t
        ins, names = [self.q, self.qd, self.qdd], ["q", "qd", "qdd"]
        if nl:
            ins, names = ins + [f, h], names + ["f", "h"]
        return ca.Function("inverse_dynamics", ins, [ca.vertcat(*tau)], names, ["tau"])

    def _points_function(self):
        pos, vel, acc = [], [], []
        for p in self.model.points:
            r = ca.DM([*p.position, 1.0])
            pos.append((self.A[p.frame] @ r)[:3])
            vel.append((self.B[p.frame] @ r)[:3])
            acc.append((self.C[p.frame] @ r)[:3])
        empty = ca.SX.zeros(3, 0)
        cat = lambda xs: ca.horzcat(*xs) if xs else empty  # noqa: E731
        return ca.Function(
            "points", [self.q, self.qd, self.qdd], [cat(pos), cat(vel), cat(acc)], ["q", "qd", "qdd"], ["pos", "vel", "acc"]
        )

    def _com_function(self):
        mtot = self.model.total_mass
        c = [ca.SX.zeros(3, 1) for _ in range(3)]
        for j in self.model.joints:
            if j.link.mass == 0:
                continue
            r = ca.DM([*j.link.com, 1.0]) * j.link.mass
            for k, mat in enumerate((self.A, self.B, self.C)):
                c[k] = c[k] + (mat[j.index] @ r)[:3]
        outs = [ck / mtot if mtot > 0 else ck for ck in c]
        return ca.Function("com", [self.q, self.qd, self.qdd], outs, ["q", "qd", "qdd"], ["c", "cd", "cdd"])

    # -- numeric conveniences -----------------------------------------------------------
    def tau(self, q, qd, qdd, f=None, h=None):
        """Numeric inverse dynamics for one state; f, h (3, K) global (default zero)."""
        args = [q, qd, qdd]
        if self.loads:
            k = len(self.loads)
            args += [np.zeros((3, k)) if f is None else f, np.zeros((3, k)) if h is None else h]
        return np.asarray(self.inverse_dynamics(*args)).ravel()
