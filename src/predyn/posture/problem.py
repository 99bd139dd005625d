"""Posture prediction NLP (book 3.5-3.7, FORMULATION 8), built once, re-solved warm.

    find q (free DOFs)   min  sum_k c_k f_k(q)
    s.t.  |x_i(q) - t_i| <= tol        (each coordinate of the end-effector point)
          |u.(R a)|, |v.(R a)| <= tol_o, d.(R a) >= 0   (optional orientation: axis a -> d)
          q_L <= q <= q_U

The target t, the direction d (with u, v orthogonal to it), the initial posture q_init, the
neutral posture q_N, the per-DOF weights and the term coefficients c_k are NLP parameters:
one nlpsol per task (and per with/without orientation) serves every target and objective.
The distance constraint is imposed per coordinate rather than as ||x - t||^2 <= eps (the
book's form) because the squared distance has a zero gradient at the target, which breaks
the constraint qualification when the tolerance is small; ||x - t|| <= sqrt(3) tol.

Coordinates of x(q) that do not depend on q (the planar arm's z) leave the NLP: they are
checked against the target before the solve (a mismatch is unreachable at once).
An unreachable target (the solve fails) is answered by the closest-point problem
min ||x(q) - t||^2 (+ orientation error) over the joint ranges: status "unreachable" with
the closest reachable point and its distance; if that point is within the tolerance the
posture problem is re-solved from it (the first failure was the start's fault).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from predyn.dynamics import Dynamics
from predyn.posture.spec import MEASURES
from predyn.predict.solver import ipopt_options, nlp_solver

# the posture problems' IPOPT settings over the shared defaults (predict.solver.IPOPT_DEFAULTS;
# tol 1e-8, exact Hessian and the quiet output come from there); a task's `ipopt` and the
# `ipopt` argument go over these
POSTURE_IPOPT = {
    "acceptable_tol": 1e-6,
    "max_iter": 100,
    "mu_strategy": "monotone",
    "mu_init": 1e-3,
    "bound_relax_factor": 0.0,
    "constr_viol_tol": 1e-10,
}


def _orthonormal(d):
    """Two unit vectors orthogonal to d (and to each other), deterministic."""
    d = np.asarray(d, float) / np.linalg.norm(d)
    e = np.eye(3)[int(np.argmin(np.abs(d)))]
    u = np.cross(d, e)
    u /= np.linalg.norm(u)
    return u, np.cross(d, u)


@dataclass
class PostureResult:
    q: np.ndarray  # (nf,) free DOFs
    status: str  # "reached" | "unreachable" | "failed"
    solver_status: str
    success: bool
    iterations: int
    solve_s: float
    distance_m: float  # ||x(q) - t|| at the answer (closest reachable point if unreachable)
    hand: np.ndarray  # (3,) end-effector position at the answer
    orientation_error: float  # angle between (R a) and d, rad (nan without orientation)
    fallback: bool = False  # the closest-point problem was solved (the first solve failed)


class PostureProblem:
    """The posture NLP of a PostureTask. Build once; call solve() per target."""

    def __init__(self, task, ipopt=None, warm_multipliers=False):
        t0 = time.perf_counter()
        self.warm_multipliers = warm_multipliers
        self.task = task
        # options of the posture solvers (error_on_fail False: a failed solve is a result)
        self.options = ipopt_options({"error_on_fail": False}, {"ipopt": POSTURE_IPOPT}, {"ipopt": task.data.get("ipopt") or {}}, {"ipopt": ipopt or {}})
        self.ipopt = {k[len("ipopt."):]: v for k, v in self.options.items() if k.startswith("ipopt.")}  # IPOPT's part, by name
        self.dyn = Dynamics(task.model)
        nf, model = task.nf, task.model
        q = ca.SX.sym("q", nf)
        self.q_sym = q
        qfull = ca.SX(ca.DM(task.reference))
        for k, i in enumerate(task.free):
            qfull[int(i)] = q[k]
        origins, rots = self.dyn.frames(qfull)
        pt = model.points[task.point]
        rot = ca.reshape(rots[:, pt.frame], 3, 3)
        x = origins[:, pt.frame] + rot @ ca.DM(pt.position)
        ra = rot @ ca.DM(task.axis)
        self.hand_fn = ca.Function("hand", [q], [x, ra], ["q"], ["x", "ra"])
        # parameters
        P = {
            "t": ca.SX.sym("t", 3),
            "d": ca.SX.sym("d", 3),
            "u": ca.SX.sym("u", 3),
            "v": ca.SX.sym("v", 3),
            "q_init": ca.SX.sym("q_init", nf),
            "q_neutral": ca.SX.sym("q_neutral", nf),
            "w_jd_pos": ca.SX.sym("w_jd_pos", nf),
            "w_jd_neg": ca.SX.sym("w_jd_neg", nf),
            "w_effort": ca.SX.sym("w_effort", nf),
            "w_discomfort": ca.SX.sym("w_discomfort", nf),
            "c": ca.SX.sym("c", len(MEASURES)),
        }
        self._pnames = list(P)
        self._psizes = [P[k].numel() for k in P]
        p = ca.vertcat(*P.values())
        self.p_sym = p
        # measures (FORMULATION 8)
        dq = q - P["q_neutral"]
        jd = ca.sum1(P["w_jd_pos"] * ca.fmax(dq, 0) ** 2 + P["w_jd_neg"] * ca.fmin(dq, 0) ** 2)
        effort = ca.sum1(P["w_effort"] * (q - P["q_init"]) ** 2)
        g = np.asarray(self.dyn.gravity, float)
        gn = float(np.linalg.norm(g))
        up = -g / gn if gn > 0 else np.array([0.0, 1.0, 0.0])
        origins_n, rots_n = self.dyn.frames(ca.DM(task.reference))
        dpe = 0
        for i in task.energy_links:
            lk = model.joints[i].link
            c = ca.DM(lk.com)
            h = ca.dot(ca.DM(up), origins[:, i] + ca.reshape(rots[:, i], 3, 3) @ c)
            h0 = float(ca.dot(ca.DM(up), origins_n[:, i] + ca.reshape(rots_n[:, i], 3, 3) @ c))
            dpe = dpe + (lk.mass * gn * (h - h0)) ** 2
        rng = ca.DM(task.upper - task.lower)
        lo, hi = ca.DM(task.lower), ca.DM(task.upper)
        G = task.G
        # penalty (0.5 sin(5 r + 1.571) + 0.5)^100: 1 at a limit, ~0 beyond 10 % of the range
        # (the book prints "+ 1", which contradicts its Fig. 3.6 and its own text; see README)
        qu = (0.5 * ca.sin(5.0 * (hi - q) / rng + 1.571) + 0.5) ** 100
        ql = (0.5 * ca.sin(5.0 * (q - lo) / rng + 1.571) + 0.5) ** 100
        dn = (q - P["q_neutral"]) / rng
        discomfort = ca.sum1(P["w_discomfort"] * dn**2) / G + ca.sum1(qu + ql)
        terms = {"joint_displacement": jd, "effort": effort, "delta_potential_energy": dpe, "discomfort": discomfort}
        meas = ca.vertcat(*[terms[m] for m in MEASURES])
        self.measures_fn = ca.Function("measures", [q, p], [meas], ["q", "p"], ["f"])
        f = ca.dot(P["c"], meas)
        # constraints: coordinates of x that depend on q
        jac = ca.jacobian(x, q)
        self.pos_rows = [i for i in range(3) if jac[i, :].nnz() > 0]
        self.const_rows = [i for i in range(3) if i not in self.pos_rows]
        self.x_const = np.asarray(ca.Function("xc", [q], [x])(np.zeros(nf))).ravel()
        gpos = ca.vertcat(*[x[i] - P["t"][i] for i in self.pos_rows])
        # orientation rows: u.(Ra) = v.(Ra) = 0 (within tol_o) and d.(Ra) >= 0;
        # a planar chain (a component of R a fixed, like the arm's z) has one orientation
        # equation: u = d rotated by 90 degrees in the plane of motion; else two
        jra = ca.jacobian(ra, q)
        self.ra_rows = [i for i in range(3) if jra[i, :].nnz() > 0]
        planar = len(self.ra_rows) == 2
        gori = [ca.dot(P["u"], ra)] if planar else [ca.dot(P["u"], ra), ca.dot(P["v"], ra)]
        gori.append(ca.dot(P["d"], ra))
        self._gpos, self._gori = gpos, ca.vertcat(*gori)
        opts = self.options
        self.solver = nlp_solver("posture", {"x": q, "p": p, "f": f, "g": gpos}, opts)
        self.solver_ori = nlp_solver("posture_ori", {"x": q, "p": p, "f": f, "g": ca.vertcat(gpos, self._gori)}, opts)
        # closest reachable point: min ||x - t||^2 + ||Ra - d||^2 (if oriented) + tiny pull to q_N
        reg = 1e-14 * ca.sumsqr(q - P["q_neutral"])
        dist2 = ca.sumsqr(x - P["t"])
        # (a zero-residual least squares converges slowly near a reachable target: a reachable
        # closest point is handed back to the posture problem, which lands on the target)
        copts = ipopt_options(opts, tol=1e-10, acceptable_tol=1e-8, max_iter=60, nlp_scaling_method="none")
        self.closest = nlp_solver("closest", {"x": q, "p": p, "f": dist2 + reg}, copts)
        self.closest_ori = nlp_solver("closest_ori", {"x": q, "p": p, "f": dist2 + ca.sumsqr(ra - P["d"]) + reg}, copts)
        self._tree = None
        self.nearest_samples(np.zeros(3), 1)  # the joint-box samples (closest-point starts), built now
        self.build_s = time.perf_counter() - t0
        self._last = None  # (q, lam_x, lam_g, oriented) of the last success, for warm starts

    # -- parameters ---------------------------------------------------------------------
    def parameters(self, target, orientation=None, objective=None, q_init=None):
        """The NLP parameter vector for a target (3,), direction (3,) and objective name or dict."""
        task = self.task
        if objective is None:
            objective = next(iter(task.objectives))
        coeffs = task.objectives[objective] if isinstance(objective, str) else objective
        c = np.array([float(coeffs.get(m, 0.0)) for m in MEASURES])
        d = np.array([1.0, 0.0, 0.0]) if orientation is None else np.asarray(orientation, float)
        d = d / np.linalg.norm(d)
        if len(self.ra_rows) == 2:  # in-plane perpendicular of d's projection on the plane of motion
            i, j = self.ra_rows
            dp = np.zeros(3)
            dp[[i, j]] = d[[i, j]]
            n = np.linalg.norm(dp)
            dp = dp / n if n > 1e-12 else np.eye(3)[i]
            u = np.zeros(3)
            u[i], u[j] = -dp[j], dp[i]
            v = np.zeros(3)
        else:
            u, v = _orthonormal(d)
        vals = {
            "t": np.asarray(target, float),
            "d": d,
            "u": u,
            "v": v,
            "q_init": task.initial if q_init is None else np.asarray(q_init, float),
            "q_neutral": task.neutral,
            "w_jd_pos": task.weights["joint_displacement"][0],
            "w_jd_neg": task.weights["joint_displacement"][1],
            "w_effort": task.weights["effort"],
            "w_discomfort": task.weights["discomfort"],
            "c": c,
        }
        return np.concatenate([np.asarray(vals[k], float).ravel() for k in self._pnames])

    def measures(self, q, q_init=None):
        """{measure: value} at free-DOF posture q (weights of the task)."""
        p = self.parameters(np.zeros(3), q_init=q_init)
        f = np.asarray(self.measures_fn(q, p)).ravel()
        return dict(zip(MEASURES, map(float, f)))

    def hand(self, q):
        x, ra = self.hand_fn(q)
        return np.asarray(x).ravel(), np.asarray(ra).ravel()

    def nearest_samples(self, target, k):
        """Postures of the k joint-box samples whose hand points are nearest to target
        (starts for the closest-point problem; the sample set is built on first use)."""
        if self._tree is None:
            from scipy.spatial import cKDTree

            from predyn.posture.envelope import joint_samples

            qs = joint_samples(self.task, per_dof=15, n_random=5000)
            hand = np.asarray(self.hand_fn.map(len(qs))(qs.T)[0]).T
            self._samples, self._tree = qs, cKDTree(hand)
        _, idx = self._tree.query(np.asarray(target, float), k=k)
        return [self._samples[i] for i in np.atleast_1d(idx)]

    # -- solving ------------------------------------------------------------------------
    def _bounds(self, oriented):
        tol, tol_o = self.task.tolerance_m, self.task.orientation_tolerance
        npos = len(self.pos_rows)
        lbg, ubg = [-tol] * npos, [tol] * npos
        if oriented:
            nori = self._gori.numel()
            lbg += [-tol_o] * (nori - 1) + [0.0]
            ubg += [tol_o] * (nori - 1) + [np.inf]
        return np.array(lbg), np.array(ubg)

    def _answer(self, q, target, orientation):
        hand, ra = self.hand(q)
        dist = float(np.linalg.norm(hand - target))
        err = float("nan") if orientation is None else float(np.arccos(np.clip(ra @ orientation / np.linalg.norm(orientation), -1, 1)))
        return hand, dist, err

    def _reached(self, dist, err):
        ok = dist <= np.sqrt(3) * self.task.tolerance_m * (1 + 1e-6) + 1e-12
        if not np.isnan(err):
            ok = ok and np.sin(err) <= np.sqrt(2) * self.task.orientation_tolerance * (1 + 1e-6) + 1e-12 and err < np.pi / 2
        return ok

    def solve(self, target, orientation=None, objective=None, q0=None, q_init=None, warm=True, closest_starts=None, skip_posture=False):
        """Posture for one target (global, m). Warm started from the last answer unless q0.

        closest_starts: postures the closest-point problem starts from if the posture solve
        fails (default: the start and the neutral posture). skip_posture: go to the
        closest-point problem at once (a caller that knows the target is likely out of reach).
        """
        task = self.task
        target = np.asarray(target, float).reshape(3)
        if orientation is not None:
            orientation = np.asarray(orientation, float).reshape(3)
            orientation = orientation / np.linalg.norm(orientation)
        oriented = orientation is not None
        p = self.parameters(target, orientation, objective, q_init)
        lbg, ubg = self._bounds(oriented)
        args = {"p": p, "lbx": task.lower, "ubx": task.upper, "lbg": lbg, "ubg": ubg}
        if q0 is not None:
            args["x0"] = np.clip(np.asarray(q0, float), task.lower, task.upper)
        elif warm and self._last is not None:
            args["x0"] = self._last[0]
            if self.warm_multipliers and self._last[1] is not None and self._last[3] == oriented:
                args["lam_x0"], args["lam_g0"] = self._last[1], self._last[2]
        else:
            args["x0"] = task.neutral
        t0 = time.perf_counter()
        iters = 0
        # a coordinate that cannot move (planar arm's z) decides reachability at once
        const_gap = np.abs(self.x_const[self.const_rows] - target[self.const_rows])
        solver = self.solver_ori if oriented else self.solver
        if np.all(const_gap <= task.tolerance_m) and not skip_posture:
            sol = solver(**args)
            st = solver.stats()
            iters += int(st.get("iter_count", 0))
            q = np.asarray(sol["x"]).ravel()
            hand, dist, err = self._answer(q, target, orientation)
            if st["success"] and self._reached(dist, err):
                self._last = (q, np.asarray(sol["lam_x"]).ravel(), np.asarray(sol["lam_g"]).ravel(), oriented)
                return PostureResult(q, "reached", st["return_status"], True, iters, time.perf_counter() - t0, dist, hand, err)
            first_status = st["return_status"]
        else:
            first_status = "fixed coordinate off target"
        # closest reachable point, from the start and from the neutral posture
        cl = self.closest_ori if oriented else self.closest
        best = None
        if closest_starts is None:
            closest_starts = [args["x0"], task.neutral, *self.nearest_samples(target, 3)]
        for x0 in closest_starts:
            s = cl(x0=x0, p=p, lbx=task.lower, ubx=task.upper)
            iters += int(cl.stats().get("iter_count", 0))
            qc = np.asarray(s["x"]).ravel()
            hand, dist, err = self._answer(qc, target, orientation)
            if best is None or dist < best[2] - 1e-12:
                best = (qc, hand, dist, err)
        qc, hand, dist, err = best
        # the closest-point solve converges slowly onto a reachable target (zero residual):
        # within 1e-6 m (or 100 tolerances) the posture problem, started there, decides
        near = dist <= max(1e-6, 100 * task.tolerance_m) and (np.isnan(err) or err <= max(1e-6, 100 * task.orientation_tolerance))
        if self._reached(dist, err) or near:
            # reachable after all: re-solve the posture problem from the closest posture
            sol = solver(**{**args, "x0": qc})
            st = solver.stats()
            iters += int(st.get("iter_count", 0))
            q = np.asarray(sol["x"]).ravel()
            h2, d2, e2 = self._answer(q, target, orientation)
            if st["success"] and self._reached(d2, e2):
                self._last = (q, None, None, oriented)
                return PostureResult(q, "reached", st["return_status"], True, iters, time.perf_counter() - t0, d2, h2, e2, True)
            if self._reached(dist, err):
                return PostureResult(qc, "failed", st["return_status"], False, iters, time.perf_counter() - t0, dist, hand, err, True)
        return PostureResult(qc, "unreachable", first_status, False, iters, time.perf_counter() - t0, dist, hand, err, True)
