"""Optimization-based inverse kinematics: predyn's skeleton fitted to lab markers, per frame.

For each frame k the joint coordinates q_k solve

    min_q  sum_m w_m |x_m(q) - xhat_m,k|^2  +  lambda * sum_j (q_j - q_j,k-1)^2
    s.t.   q_L <= q <= q_U              (joint limits of the model; frozen DOFs held)

over the markers m visible in that frame (a NaN target gets weight 0; a target with only
some coordinates NaN constrains the others, e.g. a height), warm started from the previous
frame's solution. The unknowns are groups of DOFs (`ik_variables`): each free DOF alone, or
a `couple` group sharing one value (the four spine joints move as one); frozen DOFs keep
their reference value. x_m(q) = o_f(q) + R_f(q) r_m is the marker's model position:
the origin and rotation of its frame f from the recursive forward kinematics
(predyn.dynamics.recursive.Dynamics.frames) and its local offset r_m. The second term is the
optional smoothness regularisation toward the previous frame (lambda in m^2 per rad^2 or
m^2 per m; 0 switches it off); it also holds DOFs that no marker observes.

Everything the solver sees is one CasADi graph built once per (model, marker set, set of
free DOFs); the targets, weights, offsets, frozen values, previous frame and lambda are
parameters, so a frame only re-solves. Two solvers on that graph:

- "ipopt": one nlpsol (IPOPT, exact Hessian of the objective, bounds as box constraints);
- "trf":   Gauss-Newton with box constraints (scipy's trust-region-reflective least
           squares) on the weighted residual vector, with the exact CasADi Jacobian.

Measured on the synthetic trial (221 frames, 34 unknowns, 34 markers): ipopt 4.5 ms per
frame, trf 7 ms, the same minimum to 1e-6 rad; ipopt is the default.

The first frame (or the first after frames with fewer than 3 markers) starts from a rigid fit: the model at its
neutral posture is placed on the visible markers by a least-squares rigid transform
(Kabsch), the pelvis DOFs are solved alone, then all DOFs.

Residuals: per frame and marker the distance |x_m(q) - xhat_m| (m), NaN where not visible.
"""

from __future__ import annotations

import copy

import sys
import time as _time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from predyn.dynamics.recursive import Dynamics
from predyn.errors import InputError
from predyn.predict.solver import ipopt_options, nlp_solver

__all__ = [
    "IK_DEFAULTS",
    "ik_settings",
    "trial_ik_settings",
    "MarkerModel",
    "marker_model",
    "IKSolver",
    "IKResult",
    "GLOBAL_DOFS",
    "ROTATION_DOFS",
    "ik_variables",
    "ik_unknowns",
    "rigid_fit",
]


# -- IK settings (config mocap.ik; schema workflow/schemas/mocap_ik.schema.yaml) ------------
IK_DEFAULTS = {
    "method": "ipopt",  # or trf (Gauss-Newton with box constraints; same answer, slower here)
    "smoothness": 1.0e-4,  # m^2 per rad^2 toward the previous frame (0 = off)
    "tol": 1.0e-10,
    "max_iter": 200,
    "progress_every": 50,
    "max_rate_hz": None,  # subsample frames to at most this rate (None: every frame)
    "filter": True,  # low-pass the markers (mocap.defaults.filter / trial filter) before IK
    "freeze": [],
    "couple": [],
    "limits_deg": {},
}


def _merge(*dicts):
    out = {}
    for d in dicts:
        for k, v in (d or {}).items():
            out[k] = copy.deepcopy(v)
    return out


def ik_settings(ik_cfg=None):
    """Flat IK settings: IK_DEFAULTS updated by `ik_cfg` (a flat dict, or a section with
    defaults/markersets/trials, of which only `defaults` is used here)."""
    cfg = dict(ik_cfg or {})
    if any(k in cfg for k in ("defaults", "markersets", "trials")):
        cfg = dict(cfg.get("defaults") or {})
    out = _merge(IK_DEFAULTS, cfg)
    return _finish_ik(out)


def _finish_ik(out):
    freeze = list(out.get("freeze") or []) + list(out.pop("freeze_extra", None) or [])
    unfreeze = set(out.pop("unfreeze", None) or [])
    out["freeze"] = [d for d in dict.fromkeys(freeze) if d not in unfreeze]
    out["couple"] = [list(g) for g in (out.get("couple") or [])]
    return out


def trial_ik_settings(mocap, trial_name, markerset_name):
    """IK settings of one trial: IK_DEFAULTS < ik.defaults < ik.markersets[set] < ik.trials[trial]
    (freeze_extra adds to the freeze list, unfreeze removes from it)."""
    ik = (mocap or {}).get("ik") or {}
    base = _merge(IK_DEFAULTS, ik.get("defaults"))
    per_set = (ik.get("markersets") or {}).get(markerset_name) or {}
    per_trial = (ik.get("trials") or {}).get(trial_name) or {}
    out = dict(base)
    extra = list(base.get("freeze_extra") or [])
    unfreeze = list(base.get("unfreeze") or [])
    for d in (per_set, per_trial):
        for k, v in d.items():
            if k == "freeze_extra":
                extra += list(v)
            elif k == "unfreeze":
                unfreeze += list(v)
            else:
                out[k] = copy.deepcopy(v)
    out["freeze_extra"] = extra
    out["unfreeze"] = unfreeze
    return _finish_ik(out)


GLOBAL_DOFS = ("pelvis_tx", "pelvis_ty", "pelvis_tz", "pelvis_tilt", "pelvis_list", "pelvis_rotation")
ROTATION_DOFS = GLOBAL_DOFS[3:]
TRANSLATION_DOFS = GLOBAL_DOFS[:3]


# -- the model side: marker positions as a function of q --------------------------------------
@dataclass
class MarkerModel:
    """Model-side markers: label -> (frame index, local offset (3,) m, weight).

    `positions(q, offsets)` is a CasADi Function -> (3, M) global positions.
    """

    model: object
    names: list
    frames: np.ndarray  # (M,) int
    offsets: np.ndarray  # (M, 3)
    weights: np.ndarray  # (M,)
    dynamics: object = field(repr=False, default=None)
    positions: object = field(repr=False, default=None)

    @property
    def n(self):
        return len(self.names)

    def index(self, name):
        return self.names.index(name)

    def evaluate(self, q, offsets=None):
        """(M, 3) marker positions at q (numpy)."""
        off = self.offsets if offsets is None else offsets
        return np.asarray(self.positions(np.asarray(q, float), off.T)).T

    def subset(self, names):
        """The same model restricted to `names` (in that order)."""
        idx = [self.names.index(n) for n in names]
        return marker_model(
            self.model,
            {n: (int(self.frames[i]), self.offsets[i], float(self.weights[i])) for n, i in zip(names, idx)},
            dynamics=self.dynamics,
        )

    def with_offsets(self, offsets):
        out = marker_model(self.model, dict(zip(self.names, zip(self.frames, offsets, self.weights))), self.dynamics)
        return out


def _frame_index(model, frame):
    if isinstance(frame, (int, np.integer)):
        return int(frame)
    return model.joint_index(frame)


def marker_model(model, markers, dynamics=None):
    """MarkerModel of a Skeleton and markers, given as a MarkerSet (part A's
    predyn.mocap.markerset; resolved against the model) or a dict
    {label: (frame index or name, offset (3,), weight)}."""
    if hasattr(markers, "resolve"):
        resolved = markers.resolve(model)
        markers = {k: (v[0], v[2], v[3]) for k, v in resolved.items()}
    names = list(markers)
    if not names:
        raise ValueError("marker_model: no markers")
    frames = np.array([_frame_index(model, markers[k][0]) for k in names], int)
    offsets = np.array([np.asarray(markers[k][1], float) for k in names], float).reshape(len(names), 3)
    weights = np.array([float(markers[k][2]) for k in names], float)
    dyn = dynamics if dynamics is not None else Dynamics(model)
    q = ca.SX.sym("q", model.ndof)
    off = ca.SX.sym("r", 3, len(names))
    origins, rots = dyn.frames(q)
    cols = []
    for m, f in enumerate(frames):
        rot = ca.reshape(rots[:, int(f)], 3, 3)
        cols.append(origins[:, int(f)] + rot @ off[:, m])
    fun = ca.Function("marker_positions", [q, off], [ca.horzcat(*cols)], ["q", "offsets"], ["x"])
    return MarkerModel(model, names, frames, offsets, weights, dyn, fun)


def ik_variables(model, freeze=(), couple=(), lower=None, upper=None):
    """The IK's unknowns as groups of DOF indices: every DOF with lower < upper that is not
    frozen is a variable of its own, except the DOFs of a `couple` group, which share one
    value (e.g. the four spine flexions; the joint value of each is the variable).

    freeze: DOF names held at their reference value; couple: lists of DOF names.
    Returns (groups [[index, ...], ...] in DOF order, lower (k,), upper (k,)); the bounds of
    a coupled variable are the intersection of its members' limits.
    """
    names = model.dof_names
    lo = model.lower.copy() if lower is None else np.asarray(lower, float)
    hi = model.upper.copy() if upper is None else np.asarray(upper, float)
    for d in list(freeze) + [d for g in couple for d in g]:
        if d not in names:
            raise InputError("<ik config>", "freeze/couple", f"DOF names of model '{model.name}'", d)
    frozen = set(freeze)
    owner = {}
    groups = []
    for g in couple:
        members = [names.index(d) for d in g if d not in frozen and hi[names.index(d)] > lo[names.index(d)]]
        if not members:
            continue
        for i in members:
            if i in owner:
                raise InputError("<ik config>", "couple", "each DOF in at most one group", names[i])
            owner[i] = len(groups)
        groups.append(members)
    out = []
    seen = set()
    for i, n in enumerate(names):
        if n in frozen or not hi[i] > lo[i]:
            continue
        if i in owner:
            gi = owner[i]
            if gi not in seen:
                seen.add(gi)
                out.append(groups[gi])
        else:
            out.append([i])
    glo = np.array([max(lo[i] for i in g) for g in out])
    ghi = np.array([min(hi[i] for i in g) for g in out])
    bad = np.flatnonzero(glo >= ghi)
    if len(bad):
        raise InputError(
            "<ik config>", "couple", "coupled DOFs with overlapping limits", [names[i] for i in out[bad[0]]]
        )
    return out, glo, ghi


def ik_unknowns(model, settings):
    """(groups, lower, upper) of the IK from settings {freeze, couple, limits_deg}: limits_deg
    {dof: [lo, hi]} replaces model limits for the IK (degrees for revolute DOFs, m for
    prismatic ones; e.g. a knee that the data show slightly hyperextended)."""
    lo, hi = model.lower.copy(), model.upper.copy()
    names = model.dof_names
    for d, (a, b) in (settings.get("limits_deg") or {}).items():
        if d not in names:
            raise InputError("<ik config>", f"limits_deg.{d}", f"a DOF of model '{model.name}'", d)
        j = model.joints[names.index(d)]
        f = np.pi / 180.0 if j.revolute else 1.0
        if not a < b:
            raise InputError("<ik config>", f"limits_deg.{d}", "lower < upper", [a, b])
        lo[j.index], hi[j.index] = a * f, b * f
    return ik_variables(model, settings.get("freeze") or (), settings.get("couple") or (), lo, hi)


# -- rigid initial pose --------------------------------------------------------------------------
def rigid_fit(src, dst):
    """(R, t) minimising sum |R src_i + t - dst_i|^2 (Kabsch, proper rotation); (k, 3) each."""
    cs, cd = src.mean(axis=0), dst.mean(axis=0)
    h = (src - cs).T @ (dst - cd)
    u, _, vt = np.linalg.svd(h)
    d = np.sign(np.linalg.det(vt.T @ u.T))
    r = vt.T @ np.diag([1.0, 1.0, d]) @ u.T
    return r, cd - r @ cs


# -- results -------------------------------------------------------------------------------------
@dataclass
class IKResult:
    """IK of one trial: q (N, n) rad / m, residual (N, M) m (NaN = marker not visible)."""

    time: np.ndarray
    frames: np.ndarray  # frame numbers (0-based index into the trial's frames)
    q: np.ndarray
    residual: np.ndarray
    dof_names: list
    marker_names: list
    status: list
    iterations: np.ndarray
    objective: np.ndarray
    wall_s: float
    method: str
    solve_s: np.ndarray = None

    def joints_frame(self):
        """Long DataFrame (time, dof, q)."""
        import pandas as pd

        n, d = self.q.shape
        return pd.DataFrame(
            {
                "time": np.repeat(self.time, d),
                "dof": np.tile(np.asarray(self.dof_names, object), n),
                "q": self.q.ravel(),
            }
        )

    def residuals_frame(self):
        """Long DataFrame (frame, time, marker, residual_m); rows only where visible."""
        import pandas as pd

        n, m = self.residual.shape
        df = pd.DataFrame(
            {
                "frame": np.repeat(self.frames.astype(np.int64), m),
                "time": np.repeat(self.time, m),
                "marker": np.tile(np.asarray(self.marker_names, object), n),
                "residual_m": self.residual.ravel(),
            }
        )
        return df[np.isfinite(df["residual_m"])].reset_index(drop=True)

    def frame_rms(self):
        """(N,) RMS over the visible markers of each frame, m."""
        with np.errstate(invalid="ignore"):
            return np.sqrt(np.nanmean(self.residual**2, axis=1))

    def summary(self):
        """Trial-level numbers: mean of the per-frame RMS, 95th percentile and max of all
        residuals, the worst marker (largest RMS over frames), solver statistics."""
        r = self.residual[np.isfinite(self.residual)]
        per = self.marker_summary()
        worst = max(per, key=lambda k: per[k]["rms"]) if per else ""
        ok = [s in ("Solve_Succeeded", "Solved_To_Acceptable_Level", "success") for s in self.status]
        return {
            "frames": int(len(self.time)),
            "mean_rms_m": float(np.nanmean(self.frame_rms())) if len(r) else float("nan"),
            "p95_m": float(np.percentile(r, 95)) if len(r) else float("nan"),
            "max_m": float(r.max()) if len(r) else float("nan"),
            "worst_marker": worst,
            "worst_marker_rms_m": per[worst]["rms"] if worst else float("nan"),
            "success_fraction": float(np.mean(ok)) if ok else float("nan"),
            "mean_iterations": float(np.mean(self.iterations)) if len(self.iterations) else float("nan"),
            "wall_s": float(self.wall_s),
            "method": self.method,
        }

    def marker_summary(self):
        """{marker: {rms, mean, p95, max, visible}} over frames, m."""
        out = {}
        for k, name in enumerate(self.marker_names):
            v = self.residual[:, k]
            v = v[np.isfinite(v)]
            if len(v) == 0:
                continue
            out[name] = {
                "rms": float(np.sqrt(np.mean(v**2))),
                "mean": float(np.mean(v)),
                "p95": float(np.percentile(v, 95)),
                "max": float(np.max(v)),
                "visible": int(len(v)),
            }
        return out


# -- the solver ----------------------------------------------------------------------------------
class IKSolver:
    """Per-frame IK for one MarkerModel and one choice of unknowns (built once).

    groups: the unknowns as lists of DOF indices (see ik_variables; default: every DOF with
    lower < upper); q = q_fixed + B x with B[i, k] = 1 for the DOFs i of group k. lower,
    upper: bounds of the unknowns (default: the intersection of the members' limits);
    method: 'ipopt' or 'trf'; smoothness: lambda of the regularisation toward the previous
    frame (not applied to the six global DOFs unless regularize_global; reg_weights: one
    weight per unknown instead); tol, max_iter: solver settings.
    """

    def __init__(
        self,
        mm,
        groups=None,
        lower=None,
        upper=None,
        method="ipopt",
        smoothness=1e-4,
        tol=1e-10,
        max_iter=200,
        regularize_global=False,
        reg_weights=None,
    ):
        model = mm.model
        n = model.ndof
        self.mm = mm
        self.method = method
        if groups is None:
            groups, glo, ghi = ik_variables(model)
        else:
            groups = [list(map(int, g)) for g in groups]
            glo = np.array([max(model.lower[i] for i in g) for g in groups])
            ghi = np.array([min(model.upper[i] for i in g) for g in groups])
        self.groups = groups
        self.lower = glo if lower is None else np.asarray(lower, float)
        self.upper = ghi if upper is None else np.asarray(upper, float)
        self.smoothness = float(smoothness)
        self.tol = float(tol)
        self.max_iter = int(max_iter)
        self.regularize_global = regularize_global
        k, m = len(groups), mm.n
        basis = np.zeros((n, k))
        for c, g in enumerate(groups):
            basis[g, c] = 1.0
        self.basis = basis
        self.free = basis.any(axis=1)
        self.lead = np.array([g[0] for g in groups], int)  # a member of each group: x = q[lead]
        names = model.dof_names
        if reg_weights is None:
            rw = np.array(
                [0.0 if (names[g[0]] in GLOBAL_DOFS and not regularize_global) else float(len(g)) for g in groups]
            )
        else:
            rw = np.asarray(reg_weights, float)
            if rw.shape != (len(groups),):
                raise ValueError(f"reg_weights: expected {len(groups)} values, got {rw.shape}")
        self.reg_weights = rw

        x = ca.SX.sym("x", k)
        p_target = ca.SX.sym("target", 3, m)
        p_w = ca.SX.sym("w", 3, m)  # per coordinate: a target may constrain only some coordinates
        p_off = ca.SX.sym("off", 3, m)
        p_fixed = ca.SX.sym("qfix", n)
        p_prev = ca.SX.sym("qprev", k)
        p_lam = ca.SX.sym("lam")
        q = p_fixed + ca.DM(basis) @ x
        pos = mm.positions(q, p_off)
        err = pos - p_target  # 3 x m
        res_m = ca.vec(err * ca.sqrt(p_w))
        res_r = ca.sqrt(p_lam) * ca.DM(np.sqrt(rw)) * (x - p_prev)
        res = ca.vertcat(res_m, res_r)
        params = [p_target, p_w, p_off, p_fixed, p_prev, p_lam]
        pnames = ["target", "w", "off", "qfix", "qprev", "lam"]
        self._res = ca.Function("ik_residual", [x, *params], [res], ["x", *pnames], ["r"])
        self._jac = ca.Function("ik_jacobian", [x, *params], [ca.jacobian(res, x)], ["x", *pnames], ["J"])
        # objective without square roots of the parameters (their derivative at w = 0 is
        # infinite, which IPOPT's parametric sensitivities would evaluate)
        f = ca.sum1(ca.sum2(p_w * err**2)) + p_lam * ca.sum1(ca.DM(rw) * (x - p_prev) ** 2)
        self._f = ca.Function("ik_objective", [x, *params], [f])
        pvec = ca.vertcat(*[ca.vec(p) for p in params])
        self._pack = ca.Function("pack", params, [pvec])
        if method == "ipopt":
            # the shared defaults with this solver's tolerance and iterations, warm starts
            # from the previous frame, and IPOPT's own constr_viol_tol and Hessian option
            opts = ipopt_options(
                tol=self.tol,
                max_iter=self.max_iter,
                warm_start_init_point="yes",
                warm_start_bound_push=1e-9,
                warm_start_mult_bound_push=1e-9,
                mu_init=1e-4,
                constr_viol_tol=None,
                hessian_approximation=None,
            )
            self._nlp = nlp_solver("ik", {"x": x, "p": pvec, "f": f}, opts)
        elif method != "trf":
            raise InputError("<ik config>", "method", "'ipopt' or 'trf'", method)

    @property
    def n_variables(self):
        return len(self.groups)

    def to_q(self, x, q_fixed):
        q = np.where(self.free, 0.0, np.asarray(q_fixed, float))
        return q + self.basis @ np.asarray(x, float)

    def to_x(self, q):
        return np.asarray(q, float)[self.lead]

    # -- one frame --------------------------------------------------------------------------
    def _params(self, targets, weights, offsets, q_fixed, x_prev, lam):
        """Solver parameters. A marker with every coordinate NaN is not visible (weight 0); a
        target with some coordinates NaN constrains only the others (e.g. a height)."""
        tgt = np.where(np.isfinite(targets), targets, 0.0)
        w = np.asarray(weights, float)
        w = np.broadcast_to(w[:, None] if w.ndim == 1 else w, targets.shape)
        w = np.where(np.isfinite(targets), w, 0.0)
        return [tgt.T, w.T, np.asarray(offsets, float).T, np.where(self.free, 0.0, q_fixed), x_prev, lam]

    def solve_frame(self, targets, q0, q_prev=None, weights=None, offsets=None, smoothness=None):
        """(q (n,), info) for one frame. targets (M, 3) with NaN rows for missing markers;
        q0 (n,) start (the DOFs that are not unknowns keep its values)."""
        mm = self.mm
        q0 = np.asarray(q0, float)
        x0 = np.clip(self.to_x(q0), self.lower, self.upper)
        x_prev = x0 if q_prev is None else self.to_x(q_prev)
        weights = mm.weights if weights is None else np.asarray(weights, float)
        offsets = mm.offsets if offsets is None else np.asarray(offsets, float)
        lam = self.smoothness if smoothness is None else float(smoothness)
        params = self._params(np.asarray(targets, float), weights, offsets, q0, x_prev, lam)
        lo, hi = self.lower, self.upper
        t0 = _time.perf_counter()
        if self.method == "ipopt":
            p = self._pack(*params)
            sol = self._nlp(x0=x0, p=p, lbx=lo, ubx=hi)
            st = self._nlp.stats()
            x = np.asarray(sol["x"]).ravel()
            info = {"status": st["return_status"], "iterations": int(st["iter_count"]), "objective": float(sol["f"])}
        else:
            from scipy.optimize import least_squares

            span = hi - lo
            eps = np.minimum(1e-9 * np.maximum(span, 1.0), 0.25 * span)
            x0 = np.clip(x0, lo + eps, hi - eps)

            def fun(xx):
                return np.asarray(self._res(xx, *params)).ravel()

            def jac(xx):
                return np.asarray(self._jac(xx, *params))

            r = least_squares(
                fun,
                x0,
                jac=jac,
                bounds=(lo, hi),
                method="trf",
                xtol=self.tol,
                ftol=self.tol,
                gtol=self.tol,
                max_nfev=self.max_iter,
                x_scale="jac",
            )
            x = r.x
            info = {
                "status": "success" if r.success else f"fail:{r.message}",
                "iterations": int(r.nfev),
                "objective": float(2.0 * r.cost),
            }
        info["solve_s"] = _time.perf_counter() - t0
        return self.to_q(x, q0), info

    def jacobian(self, q, targets, weights=None, offsets=None, smoothness=0.0):
        """(residual vector, Jacobian w.r.t. the unknowns x) at q (numpy; for tests)."""
        fun, x, params = self._numeric(q, targets, weights, offsets, smoothness)
        return fun(x), np.asarray(self._jac(x, *params))

    def residual_function(self, q, targets, weights=None, offsets=None, smoothness=0.0):
        """(r(x) callable, x at q): the weighted residual vector as a function of the unknowns."""
        fun, x, _ = self._numeric(q, targets, weights, offsets, smoothness)
        return fun, x

    def _numeric(self, q, targets, weights, offsets, smoothness):
        q = np.asarray(q, float)
        weights = self.mm.weights if weights is None else weights
        offsets = self.mm.offsets if offsets is None else offsets
        x = self.to_x(q)
        params = self._params(np.asarray(targets, float), weights, offsets, q, x, smoothness)

        def fun(xx):
            return np.asarray(self._res(xx, *params)).ravel()

        return fun, x, params

    # -- initial pose ---------------------------------------------------------------------
    def initial_pose(self, targets, q_ref, offsets=None):
        """A start for a frame with no usable previous solution: the model at q_ref placed on
        the visible markers by a rigid fit (pelvis DOFs), then refined with the pelvis DOFs
        only. Tries the rigid fit's rotation and quarter-turn yaw alternatives; keeps the best."""
        model = self.mm.model
        names = model.dof_names
        gi = [names.index(d) for d in GLOBAL_DOFS]
        q_ref = np.asarray(q_ref, float).copy()
        targets = np.asarray(targets, float)
        vis = np.isfinite(targets).all(axis=1)
        if vis.sum() < 3:
            raise InputError("<ik>", "markers", "at least 3 visible markers to place the model", int(vis.sum()))
        q_home = q_ref.copy()
        q_home[gi] = 0.0
        x_model = self.mm.evaluate(q_home, offsets)
        r, t = rigid_fit(x_model[vis], targets[vis])
        o_home = np.asarray(self.mm.dynamics.frames(q_home)[0])[:, gi[5]]
        solver = self._global_solver()
        best = None
        for yaw in (0.0, np.pi / 2, np.pi, -np.pi / 2):
            r_try = r @ _rot_y(yaw) if yaw else r
            q = q_home.copy()
            q[gi[3:]] = _pelvis_angles(self.mm, q_home, r_try, gi)
            # rotation about the pelvis origin o_home: x = o + T + R (x_home - o)
            q[gi[:3]] = t + r_try @ o_home - o_home
            q, info = solver.solve_frame(targets, q, q, smoothness=0.0, offsets=offsets)
            if best is None or info["objective"] < best[1]["objective"]:
                best = (q, info)
        return best[0]

    def _global_solver(self):
        if getattr(self, "_glob", None) is None:
            names = self.mm.model.dof_names
            groups = [[names.index(d)] for d in GLOBAL_DOFS]
            self._glob = IKSolver(
                self.mm, groups=groups, method=self.method, smoothness=0.0, tol=self.tol, max_iter=self.max_iter
            )
        return self._glob

    # -- whole trial ------------------------------------------------------------------------
    def solve_trial(
        self, time, targets, q_ref, frames=None, progress_every=50, log=None, label="", offsets=None, weights=None
    ):
        """IK of every frame. targets (N, M, 3) in the MarkerModel's marker order (NaN =
        missing); q_ref (n,): reference posture (values of the DOFs that are not unknowns,
        first-frame posture). A frame with fewer than 3 visible markers is skipped (NaN) and
        the next one restarts from a rigid fit. Progress every `progress_every` frames to
        `log` (default stderr)."""
        log = sys.stderr if log is None else log
        targets = np.asarray(targets, float)
        nfr, m, _ = targets.shape
        q_ref = np.asarray(q_ref, float)
        qs = np.full((nfr, self.mm.model.ndof), np.nan)
        res = np.full((nfr, m), np.nan)
        status, iters, objs, solve_s = [], np.zeros(nfr, int), np.full(nfr, np.nan), np.zeros(nfr)
        t_start = _time.perf_counter()
        q_prev = None
        for k in range(nfr):
            tg = targets[k]
            vis = np.isfinite(tg).all(axis=1)
            if vis.sum() < 3:
                status.append("too_few_markers")
                q_prev = None
                continue
            if q_prev is None:
                q0 = self.initial_pose(tg, q_ref, offsets)
                q, info = self.solve_frame(tg, q0, q0, smoothness=0.0, offsets=offsets, weights=weights)
            else:
                q, info = self.solve_frame(tg, q_prev, q_prev, offsets=offsets, weights=weights)
            qs[k] = q
            x = self.mm.evaluate(q, offsets)
            d = np.linalg.norm(x - tg, axis=1)
            d[~vis] = np.nan
            res[k] = d
            status.append(info["status"])
            iters[k] = info["iterations"]
            objs[k] = info["objective"]
            solve_s[k] = info["solve_s"]
            q_prev = q
            if progress_every and ((k + 1) % progress_every == 0 or k + 1 == nfr):
                el = _time.perf_counter() - t_start
                rms = float(np.sqrt(np.nanmean(d**2)))
                print(
                    f"[ik {label}] frame {k + 1}/{nfr}: rms {1000 * rms:.1f} mm, {info['iterations']} it, "
                    f"{el:.1f} s elapsed",
                    file=log,
                    flush=True,
                )
        wall = _time.perf_counter() - t_start
        fr = np.arange(nfr) if frames is None else np.asarray(frames)
        return IKResult(
            np.asarray(time, float),
            fr,
            qs,
            res,
            list(self.mm.model.dof_names),
            list(self.mm.names),
            status,
            iters,
            objs,
            wall,
            self.method,
            solve_s,
        )


def _rot_y(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _pelvis_angles(mm, q_home, r_target, gi):
    """(tilt, list, rotation) whose pelvis rotation (relative to the home posture) is
    closest to r_target (a small least-squares problem on the model's own kinematics)."""
    from scipy.optimize import least_squares

    frames = mm.dynamics.frames
    r0 = np.asarray(frames(q_home)[1])[:, gi[5]].reshape(3, 3, order="F")

    def body_rot(a):
        q = q_home.copy()
        q[gi[3:]] = a
        return np.asarray(frames(q)[1])[:, gi[5]].reshape(3, 3, order="F") @ r0.T

    best = None
    for start in ([0, 0, 0], [0, 0, np.pi / 2], [0, 0, np.pi], [0, 0, -np.pi / 2]):
        r = least_squares(lambda a: (body_rot(a) - r_target).ravel(), np.asarray(start, float))
        if best is None or r.cost < best.cost:
            best = r
    return best.x
