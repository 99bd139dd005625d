"""Strength surfaces as torque-limit constraints (FORMULATION sec. 6 and 11, book 6.4-6.6,
"pre-processing" use of the surface): the term `strength_limits`; and as the normaliser
of the dynamic effort: the term `strength_effort` (its class docstring).

For each actuated DOF with a strength surface, at every path node,

    -S_ext(X, Y_ext) * c  <=  s * tau  <=  S_flex(X, Y_flex) * c

with S the strength stage's fitted logistic surfaces at the task's percentile
(predyn.strength.percentile_surface, CV of the fitted row) and c the NLP parameter
`strength_capacity:<region>` (1, default 1.0: the fresh strength; the repeated-lift
fatigue loop lowers it to the residual capacity 1 - MF of the region, FORMULATION sec. 12
"the available strength is (1 - MF) x surface").

Where the surfaces come from: the strength stage (workflow/rules/strength.smk, rule
fit_strength) writes results/strength/fits.parquet (contract predyn.strength.output):
one row per fitted surface with the logistic parameters a..h, the form (angle shape),
`default` (the configured reading, strength.fit.default_form: "peak"), the fitted domain
(`angle_min`, `angle_max` [rad], `velocity_max` [rad/s]), `max_torque` [N m], `cv`,
`representable` and `positive_over_range`. The term's spec names that file (`surfaces`,
resolved against the project root: the task context's `root`, else the working
directory, which is the root under Snakemake) and selects, per joint and direction, the
one row with model = logistic, default = true and the spec's `source` (default
anderson2007), `sex` (male) and `age_group` (18-25): the Anderson 2007 young men, whose
reference body (78 kg, 1.75 m, strength.reference_body) is the whole-body model's.

DOF -> surface (SURFACE_JOINTS): hip_flexion_r/l -> hip, knee_flexion_r/l -> knee,
ankle_dorsiflexion_r/l -> ankle; direction "flexion" bounds the anatomically positive
torque, "extension" the negative one ("ankle flexion" = dorsiflexion, "ankle extension"
= plantarflexion, as the strength data). The fitted surfaces cover no other joint
(Anderson 2007: hip, knee, ankle only; the example dynamometer table: knee), so spine,
shoulder, elbow, ... get no rows from this term (keep `joint_torques` limits there).

Units and signs. Strength data: angle X [rad] in Anderson's convention (hip and knee
flexion positive, knee 0 = straight, ankle dorsiflexion positive, 0 = neutral), velocity
Y [rad/s] positive = concentric for the named direction, torque a magnitude [N m]; the
fits table is SI (the config's degrees are converted by the strength stage). Model
(config/models/wholebody.yaml `anatomical:`): X = sign * (q - zero) with sign +1 and
zero 0 for all six DOFs (home q = 0: upright, legs straight, foot neutral), so X = q;
the generalised torque tau is conjugate to q, so s * tau (s = the anatomical sign) is the
anatomical flexion torque; Y_flex = s * qd and Y_ext = -s * qd (a flexion surface is
concentric when the joint flexes, an extension surface when it extends). An optional
`angle_offset_deg` per joint adds to X (e.g. a pelvis-reference offset for the hip;
none is applied by default: the model's pelvis frame is level in upright standing,
Anderson's hip zero).

Outside the fitted domain the arguments are clipped to it (X to [angle_min, angle_max],
Y to [-velocity_max, velocity_max]) before the surface is evaluated: the surface is held
at its boundary value (the logistic extrapolation is not trusted, it may cross zero:
see fits.parquet min_torque_extended); the bound is then flat in that argument there.
A row that is not `representable` or not `positive_over_range` is refused (InputError).

Joint regions (the fatigue stage's, config fatigue.endurance.regions: general, ankle,
knee, trunk, elbow, hand_grip, shoulder): knee -> knee, ankle -> ankle, hip -> general
(Frey-Law & Avin 2010 and the three-compartment constants have no hip region; their
pooled "general" model stands in; override with the spec's `regions: {hip: ...}`).

Rows (scaled, O(1), smooth in tau): per DOF in model order, first
(S_flex * c - s * tau) / scale_flex >= 0, then (s * tau + S_ext * c) / scale_ext >= 0,
scale = the percentile surface's maximum over its fitted domain [N m] (exact:
LogisticSurface.extrema). No division by S (tau / S is non-smooth near S = 0).
`row_names()` lists "<dof>:flexion", "<dof>:extension" in that order, so that a failed
solve's worst row `strength_limits@<phase>[i]` names the binding joint and direction.

Task-file entry (all but `type` and `surfaces` optional; defaults shown):

    - type: strength_limits
      mode: path
      surfaces: results/strength/fits.parquet
      percentile: 50                 # (0, 100); CV per surface from the fits table
      source: anderson2007           # fits table `source`
      sex: male
      age_group: "18-25"
      dofs: ["hip_flexion_*", "knee_flexion_*", "ankle_dorsiflexion_*"]   # subset (globs)
      regions: {hip: general}        # strength joint -> fatigue region
      angle_offset_deg: {hip: 0}     # added to X per strength joint

`intensity(q, qd, tau)` turns a solved motion into the per-region task intensity
(|tau| / fresh strength) that drives the fatigue loop (predyn.fatigue.repeated).
"""

from __future__ import annotations

import fnmatch
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np
import pandas as pd

from predyn.errors import InputError
from predyn.predict.term_base import Term, _common, register
from predyn.strength.logistic import PARAMETER_NAMES, LogisticSurface, _is_symbolic
from predyn.strength.percentiles import percentile_surface

#: model DOF -> strength-surface joint (the fits table's `joint`)
SURFACE_JOINTS = {
    "hip_flexion_r": "hip",
    "hip_flexion_l": "hip",
    "knee_flexion_r": "knee",
    "knee_flexion_l": "knee",
    "ankle_dorsiflexion_r": "ankle",
    "ankle_dorsiflexion_l": "ankle",
}
#: strength-surface joint -> fatigue joint region (predyn.fatigue; see the module docstring)
JOINT_REGIONS = {"hip": "general", "knee": "knee", "ankle": "ankle"}
DIRECTIONS = ("flexion", "extension")  # flexion: bound of s*tau >= 0; extension: of s*tau < 0
CAPACITY_PREFIX = "strength_capacity:"


def capacity_parameter(region):
    """Name of the NLP parameter scaling the surfaces of a joint region (1, default 1)."""
    return f"{CAPACITY_PREFIX}{region}"


def _clip(x, lo, hi):
    """x clipped to [lo, hi]: numpy arrays or CasADi expressions."""
    if _is_symbolic(x):
        return ca.fmin(ca.fmax(x, lo), hi)
    return np.clip(np.asarray(x, float), lo, hi)


@dataclass(frozen=True)
class DofStrength:
    """The two strength surfaces of one model DOF, at the task's percentile.

    index: the DOF's index in the model's q (55,); sign, zero: anatomical map X = sign *
    (q - zero) + offset [rad]; angle_range [rad], velocity_max [rad/s]: the fitted domain
    the arguments are clipped to; scale [N m] per direction: the surface's maximum there.
    """

    dof: str
    index: int
    joint: str
    region: str
    sign: float
    zero: float
    offset: float
    flexion: LogisticSurface
    extension: LogisticSurface
    angle_range: tuple
    velocity_max: float
    scale: dict  # direction -> N m

    def arguments(self, q, qd):
        """(X, Y_flex, Y_ext) clipped to the fitted domain, from the DOF's q [rad], qd [rad/s]."""
        x = self.sign * (q - self.zero) + self.offset
        y = self.sign * qd
        lo, hi = self.angle_range
        vm = self.velocity_max
        return _clip(x, lo, hi), _clip(y, -vm, vm), _clip(-y, -vm, vm)

    def strengths(self, q, qd):
        """(S_flex, S_ext) [N m], magnitudes at the fresh strength (capacity 1)."""
        x, yf, ye = self.arguments(q, qd)
        return self.flexion.torque(x, yf), self.extension.torque(x, ye)

    def margins(self, q, qd, tau, capacity=1.0):
        """(S_flex c - s tau, s tau + S_ext c) [N m]: both >= 0 inside the strength limits."""
        sf, se = self.strengths(q, qd)
        t = self.sign * tau
        return sf * capacity - t, t + se * capacity


def dof_strengths(spec, ctx):
    """The DofStrength of each actuated DOF with a surface that a term entry selects (see
    the module docstring: surfaces, percentile, source, sex, age_group, dofs, regions,
    angle_offset_deg), and the capacity parameter of each region added to ctx.params.
    Returns (dofs, percentile, fits path)."""
    where = ctx.path
    if "surfaces" not in spec:
        raise InputError(where, "surfaces", "the path of the strength stage's fits table (results/strength/fits.parquet)")
    root = Path(ctx.task.root)
    fits_path = Path(spec["surfaces"])
    if not fits_path.is_absolute():
        fits_path = root / fits_path
    fits = read_fits(fits_path, where)
    pct = float(spec.get("percentile", 50))
    if not 0 < pct < 100:
        raise InputError(where, "percentile", "a percentile in (0, 100)", spec.get("percentile"))
    select = {"source": spec.get("source", "anderson2007"), "sex": spec.get("sex", "male"),
              "age_group": str(spec.get("age_group", "18-25"))}
    regions = dict(JOINT_REGIONS)
    regions.update(spec.get("regions", {}) or {})
    offsets = {k: float(v) * np.pi / 180.0 for k, v in (spec.get("angle_offset_deg", {}) or {}).items()}
    for k in offsets:
        if k not in JOINT_REGIONS:
            raise InputError(where, f"angle_offset_deg.{k}", f"a strength joint, one of {sorted(JOINT_REGIONS)}", k)
    model = ctx.model
    names = [j.name for j in model.joints]
    actuated = set(ctx.actuated_names) if ctx.actuated_names is not None else set(names)
    patterns = spec.get("dofs")
    candidates = [n for n in names if n in SURFACE_JOINTS and n in actuated]
    if patterns:
        chosen = [n for n in candidates if any(fnmatch.fnmatch(n, p) for p in patterns)]
        if not chosen:
            raise InputError(where, "dofs", f"patterns matching DOFs with a strength surface ({candidates})", patterns)
        candidates = chosen
    out = []
    for n in candidates:
        joint = SURFACE_JOINTS[n]
        j = model.joints[names.index(n)]
        anat = j.anatomical or {}
        surf, dom = {}, None
        for direction in DIRECTIONS:
            row = select_row(fits, fits_path, joint=joint, direction=direction, **select)
            mean = LogisticSurface(*(float(row[p]) for p in PARAMETER_NAMES), angle_shape=str(row["form"]))
            surf[direction] = percentile_surface(mean, pct, float(row["cv"]))
            d = (float(row["angle_min"]), float(row["angle_max"]), float(row["velocity_max"]))
            # both directions of a joint are fitted on the joint's one declared range
            dom = d if dom is None else (max(dom[0], d[0]), min(dom[1], d[1]), min(dom[2], d[2]))
        ar, vm = (dom[0], dom[1]), dom[2]
        scale = {k: float(s.extrema(ar, (-vm, vm))[1]) for k, s in surf.items()}
        region = str(regions.get(joint, JOINT_REGIONS[joint]))
        out.append(DofStrength(n, names.index(n), joint, region, float(anat.get("sign", 1)), float(anat.get("zero", 0.0)),
                               offsets.get(joint, 0.0), surf["flexion"], surf["extension"], ar, vm, scale))
    for region in dict.fromkeys(d.region for d in out):
        ctx.params.add(capacity_parameter(region), 1.0, "1")
    return tuple(out), pct, fits_path


@register
@dataclass
class StrengthLimits(Term):
    """Joint torques within the strength surfaces times the region's capacity (see the
    module docstring): path rows (margin / peak) >= 0, two per DOF with a surface."""

    kind = "strength_limits"
    modes = ("path",)
    needs_dynamics = True
    schema_props = {
        "surfaces": {"type": "string"},
        "percentile": {"type": "number", "exclusiveMinimum": 0, "exclusiveMaximum": 100},
        "source": {"type": "string"},
        "sex": {"type": "string"},
        "age_group": {"type": "string"},
        "dofs": {"type": "array", "items": {"type": "string"}, "minItems": 1},
        "regions": {"type": "object", "additionalProperties": {"type": "string"}},
        "angle_offset_deg": {"type": "object", "additionalProperties": {"type": "number"}},
    }
    dofs: tuple = field(default_factory=tuple)  # DofStrength per constrained DOF, model order
    percentile: float = 50.0
    surfaces_file: str = ""

    @classmethod
    def from_spec(cls, spec, ctx):
        dofs, pct, fits_path = dof_strengths(spec, ctx)
        return cls(**_common(spec), dofs=dofs, percentile=pct, surfaces_file=str(fits_path))

    # -- rows ------------------------------------------------------------------------------
    @property
    def regions(self):
        """Joint regions with a capacity parameter, in first-use order."""
        return list(dict.fromkeys(d.region for d in self.dofs))

    def row_names(self):
        """'<dof>:flexion', '<dof>:extension' for each constrained DOF, in row order."""
        return [f"{d.dof}:{k}" for d in self.dofs for k in DIRECTIONS]

    def labels(self, n):
        return [f"{self.kind}:{r}" for r in self.row_names()][:n]

    def scales(self):
        """(2 n_dofs,) N m: the row scales (surface peaks), in row order."""
        return np.array([d.scale[k] for d in self.dofs for k in DIRECTIONS], float)

    def intensity(self, q, qd, tau):
        """Task intensity per joint region [0-1+]: {region: (n,)} the largest over the
        region's DOFs of |tau| / fresh strength in the torque's direction (book 6.6b; the
        target load of predyn.fatigue, a fraction of the *fresh* maximum, capacity 1).

        q, qd, tau: (n, ndof) numpy arrays on a time grid (rad, rad/s, N m), full model
        vectors. A value above the region's capacity means the rows are violated there.
        """
        q, qd, tau = (np.atleast_2d(np.asarray(a, float)) for a in (q, qd, tau))
        out = {}
        for d in self.dofs:
            sf, se = d.strengths(q[:, d.index], qd[:, d.index])
            t = d.sign * tau[:, d.index]
            tl = np.where(t >= 0, t / sf, -t / se)
            out[d.region] = np.maximum(out[d.region], tl) if d.region in out else tl
        return out

    def value(self, nodes):
        """(2 n_dofs,) margins [N m] (>= 0 inside the limits), row order of row_names()."""
        nd = nodes[0]
        rows = []
        for d in self.dofs:
            c = nd.param(capacity_parameter(d.region))
            rows += list(d.margins(nd.q[d.index], nd.qd[d.index], nd.tau[d.index], c))
        return ca.vertcat(*rows) if rows else ca.SX(0, 1)

    def bounds(self, nodes):
        return 0.0, np.inf, self.scales()

    def rows(self, nodes):
        v = self.value(nodes)
        n = v.numel()
        sc = self.scales()
        return v / ca.DM(sc), np.zeros(n), np.full(n, np.inf), sc


@register
@dataclass
class StrengthEffort(Term):
    """Dynamic effort normalised by the strength surfaces (issue 17 sec. 2): the integral
    of sum_i (tau_i / S_i(q_i, qd_i))^2 over the DOFs with a surface, S the surface of the
    torque's direction (flexion for s tau > 0, extension for s tau < 0) at the task's
    percentile times the region's capacity, and of (tau_i / limit_i)^2 (eq. 7.26's
    constant torque_limit) over the other actuated DOFs. Angle and velocity then decide
    what a torque costs: the same torque costs more where the joint is weak (at the end
    of its range, when shortening fast). The direction switches smoothly:
    S = w S_flex + (1 - w) S_ext with w = (1 + tanh(s tau / switch_Nm)) / 2.
    Active torques (less the passive moments), as joint_torques's cost."""

    kind = "strength_effort"
    modes = ("cost",)
    needs_dynamics = True
    schema_props = {**StrengthLimits.schema_props,
                    "switch_Nm": {"type": "number", "exclusiveMinimum": 0, "description": "width of the direction switch (default 1 N m)"}}
    dofs: tuple = ()
    actuated: tuple = ()  # model indices of the actuated DOFs, the value's order
    limits: np.ndarray | None = None
    switch: float = 1.0
    percentile: float = 50.0

    @classmethod
    def from_spec(cls, spec, ctx):
        if ctx.torque_limits is None:
            raise InputError(ctx.path, "torque_limits_Nm", "the constant torque limits that normalise the DOFs without a strength surface")
        dofs, pct, _ = dof_strengths(spec, ctx)
        ctx.params.add("torque_limit", ctx.torque_limits, "N m")
        names = [j.name for j in ctx.model.joints]
        actuated = tuple(names.index(n) for n in ctx.actuated_names)
        return cls(**_common(spec), dofs=dofs, actuated=actuated, limits=np.asarray(ctx.torque_limits, float),
                   switch=float(spec.get("switch_Nm", 1.0)), percentile=pct)

    def strength(self, d, q, qd, tau, capacity=1.0):
        """S (N m) of DofStrength d for the torque tau (smooth in tau), times capacity."""
        sf, se = d.strengths(q, qd)
        w = 0.5 * (1.0 + ca.tanh(d.sign * tau / self.switch)) if _is_symbolic(tau) else 0.5 * (1.0 + np.tanh(d.sign * tau / self.switch))
        return (w * sf + (1.0 - w) * se) * capacity

    def value(self, nodes):
        """(n_actuated,) N m: tau_i limit_i / S_i where a surface covers DOF i, else tau_i;
        divided by the limits (normaliser) each squares to (tau / S)^2 or (tau / limit)^2."""
        nd = nodes[0]
        tau = nd.tau_active
        by_index = {d.index: d for d in self.dofs}
        rows = []
        for k, i in enumerate(self.actuated):
            d = by_index.get(i)
            if d is None:
                rows.append(tau[i])
                continue
            S = self.strength(d, nd.q[i], nd.qd[i], tau[i], nd.param(capacity_parameter(d.region)))
            rows.append(tau[i] * float(self.limits[k]) / S)
        return ca.vertcat(*rows)

    def normaliser(self):
        return ca.DM(self.limits)


# -- the fits table ------------------------------------------------------------------------
FITS_COLUMNS = ("model", "form", "default", "source", "joint", "direction", "sex", "age_group", *PARAMETER_NAMES,
                "angle_min", "angle_max", "velocity_max", "cv", "representable", "positive_over_range")


def read_fits(path, where="<task>"):
    """The strength stage's fits table (results/strength/fits.parquet) as a DataFrame.

    A missing or unreadable file, or one without the columns this term reads
    (FITS_COLUMNS), is an InputError naming `where` (the task file) and field `surfaces`.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(where, "surfaces", f"an existing strength fits table (made by rule fit_strength); {path} does not exist",
                         str(path))
    try:
        fits = pd.read_parquet(path)
    except (OSError, ValueError) as exc:
        raise InputError(where, "surfaces", f"a readable Parquet fits table at {path} ({exc})", str(path)) from exc
    missing = [c for c in FITS_COLUMNS if c not in fits.columns]
    if missing:
        raise InputError(path, missing[0], f"a strength fits table with columns {list(FITS_COLUMNS)}", sorted(fits.columns))
    return fits


def select_row(fits, path, joint, direction, source="anderson2007", sex="male", age_group="18-25"):
    """The one usable row (logistic, default form) of a joint/direction: a pandas Series.

    InputError (file `path`) if none or several match, or if the row is not representable
    or not positive over its fitted range.
    """
    key = {"model": "logistic", "source": source, "joint": joint, "direction": direction, "sex": sex, "age_group": age_group}
    m = np.ones(len(fits), bool)
    for col, val in key.items():
        m &= (fits[col].astype(str) == str(val)).to_numpy()
    m &= fits["default"].fillna(False).astype(bool).to_numpy()
    where = f"joint={joint}, direction={direction}"
    if m.sum() != 1:
        raise InputError(path, where, f"exactly one default logistic row matching {key}", int(m.sum()))
    row = fits[m].iloc[0]
    for flag in ("representable", "positive_over_range"):
        if not bool(row[flag]):
            raise InputError(path, f"{where}: {flag}", "a surface that is representable and positive over its range",
                             row.get("note", flag))
    return row
