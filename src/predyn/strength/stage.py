"""The strength stage: which surfaces to fit, from the `strength` config section, and the
fits table (one row per fitted surface). Pure computation; writing is in output.py.

Data sources:
- "anderson2007": the published Anderson 2007 surfaces (Table 3 means) sampled on an
  isokinetic protocol grid (each joint's angle range x 0, +-velocities), eccentric side by
  the book's rule (eccentric_factor x isometric at each angle).
- each configured dynamometer table (tables.py), eccentric side by the same rule.

Models fitted to each source surface: the logistic surface in each configured angle shape
("peak" = TableCurve's logistic peak, the default reading; "sigmoid" = FORMULATION §11) and, if enabled, Anderson's own active form.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from predyn.errors import InputError
from predyn.strength import anderson2007, fitting, percentiles, tables
from predyn.strength.logistic import PARAMETER_NAMES

ANDERSON_SOURCE = "anderson2007"


@dataclass(frozen=True)
class JointRange:
    """Declared range of one joint: angles [rad] (lo, hi), |velocity| <= velocity_max [rad/s]."""

    angle_range: tuple
    velocity_max: float


@dataclass
class SurfaceData:
    """Points of one surface to fit: SI columns angle, velocity, torque."""

    source: str
    joint: str
    direction: str
    sex: str
    age_group: str
    points: pd.DataFrame
    joint_range: JointRange
    cv: float
    cv_source: str
    published: anderson2007.Anderson2007Params | None = None  # the surface sampled, if any
    fits: list = field(default_factory=list)  # (model, form, fit result) after fit_surface

    @property
    def key(self):
        return (self.source, self.joint, self.direction, self.sex, self.age_group)


def joint_ranges(cfg):
    """{joint: JointRange} in SI from strength.joints (degrees in config)."""
    return {
        name: JointRange(tuple(np.deg2rad(j["angle_range_deg"])), float(np.deg2rad(j["velocity_max_deg_s"])))
        for name, j in cfg["joints"].items()
    }


def reference_body(cfg):
    b = cfg["reference_body"]
    return anderson2007.Body(mass_kg=float(b["mass_kg"]), height_m=float(b["height_m"]),
                             gravity=float(b.get("gravity", anderson2007.GRAVITY)))


def protocol_grid(joint_range, protocol):
    """(angles [rad], velocities [rad/s]): the joint's range in steps of angle_step_deg
    (both ends included) and 0, +-v for each configured velocity v > 0 (deg/s in config)."""
    lo, hi = joint_range.angle_range
    step = np.deg2rad(protocol["angle_step_deg"])
    n = int(round((hi - lo) / step)) + 1
    angles = np.linspace(lo, hi, max(n, 2))
    v = np.deg2rad(np.asarray(protocol["velocities_deg_s"], float))
    v = v[v > 0]
    return angles, np.concatenate([-v[::-1], [0.0], v])


def anderson_surfaces(table, cfg):
    """SurfaceData for each selected Table 3 mean row whose joint has a declared range."""
    sel = cfg["anderson2007"]
    ranges, body = joint_ranges(cfg), reference_body(cfg)
    sds = {p.key: p for p in anderson2007.params_from_table(table, "sd")}
    out = []
    for p in anderson2007.params_from_table(table, "mean"):
        if (p.sex not in sel.get("sexes", anderson2007.SEXES) or p.joint not in ranges
                or p.age_group not in sel.get("age_groups", anderson2007.AGE_GROUPS)):
            continue
        jr = ranges[p.joint]
        angles, vel = protocol_grid(jr, cfg["protocol"])
        pts = anderson2007.sample_isokinetic(p, body, angles, vel, cfg.get("eccentric_factor", 1.2),
                                             include_passive=sel.get("include_passive", False))
        sd = sds.get(p.key)
        cv, cv_src = percentiles.resolve_cv(p.joint, cfg.get("cv", {}), (p, sd) if sd is not None else None)
        out.append(SurfaceData(ANDERSON_SOURCE, p.joint, p.direction, p.sex, p.age_group, pts, jr, cv, cv_src, p))
    return out


# the fitted surfaces' largest parameter count is 8 (predyn.strength.fitting.fit_logistic):
# a surface needs more points than that
MIN_SURFACE_POINTS = 9


def table_surfaces(name, path, df, cfg):
    """SurfaceData for each joint/direction/sex/age_group group of a read dynamometer table."""
    ranges = joint_ranges(cfg)
    out = []
    for (joint, direction, sex, age), grp in df.groupby(tables.GROUP, sort=False):
        pts = tables.book_eccentric(grp, cfg.get("eccentric_factor", 1.2), file=path)
        if len(pts) < MIN_SURFACE_POINTS:
            lines = ", ".join(str(v) for v in grp["line"].tolist()[:5]) if "line" in grp else "?"
            raise InputError(path, f"rows of {joint} {direction} {sex} {age} (file lines {lines})",
                             f"at least {MIN_SURFACE_POINTS} points per surface (more than the logistic surface's "
                             f"{MIN_SURFACE_POINTS - 1} parameters; eccentric points from the isometric rows included)",
                             f"{len(grp)} row{'s' if len(grp) != 1 else ''}, {len(pts)} point{'s' if len(pts) != 1 else ''}")
        cv, cv_src = percentiles.resolve_cv(joint, cfg.get("cv", {}))
        out.append(SurfaceData(name, joint, direction, sex, age, pts, ranges[joint], cv, cv_src))
    return out


def fit_surface(surface, cfg, body):
    """Fit every configured model to one surface; fills surface.fits and returns it."""
    fcfg = {"anderson_model": True, "n_starts": 8, **cfg["fit"]}
    x, y, z = (surface.points[c].to_numpy(float) for c in ("angle", "velocity", "torque"))
    jr = surface.joint_range
    surface.fits = []
    dom = None
    if fcfg.get("enforce_positive_extended", False):
        jx = extended_range(jr, cfg)
        dom = (jx.angle_range, (-jx.velocity_max, jx.velocity_max))
    for shape in fcfg["angle_shapes"]:
        res = fitting.fit_logistic(x, y, z, angle_range=jr.angle_range, velocity_max=jr.velocity_max,
                                   angle_shape=shape, n_starts=fcfg["n_starts"], positive_domain=dom)
        surface.fits.append(("logistic", shape, res))
    if fcfg["anderson_model"]:
        res = fitting.fit_anderson(x, y, z, body, angle_range=jr.angle_range, velocity_max=jr.velocity_max,
                                   n_starts=fcfg["n_starts"])
        surface.fits.append(("anderson2007", None, res))
    return surface


def isometric_peak(points, rel_tol=0.05):
    """Angle [rad] of an interior peak of the isometric torque-angle curve, or None.

    Interior = the largest isometric torque is at neither end of the angle range and
    exceeds the larger end value by more than rel_tol of itself.
    """
    iso = points[points["velocity"] == 0].groupby("angle", sort=True)["torque"].mean()
    if len(iso) < 3:
        return None
    i = int(np.argmax(iso.to_numpy()))
    top, ends = float(iso.iloc[i]), max(float(iso.iloc[0]), float(iso.iloc[-1]))
    if 0 < i < len(iso) - 1 and top - ends > rel_tol * top:
        return float(iso.index[i])
    return None


def extended_range(jr, cfg):
    """The joint range widened by strength.fit.extended_domain (default 20 deg, 2x velocity)."""
    ext = {"angle_margin_deg": 20.0, "velocity_factor": 2.0, **((cfg.get("fit") or {}).get("extended_domain") or {})}
    m = np.deg2rad(float(ext["angle_margin_deg"]))
    return JointRange((jr.angle_range[0] - m, jr.angle_range[1] + m), jr.velocity_max * float(ext["velocity_factor"]))


def _anderson_extrema(res, body, jr, n=101):
    """(min, max) [N m] of a fitted Anderson surface on an n x n grid of the range."""
    xs = np.linspace(*jr.angle_range, n)
    ys = np.linspace(-jr.velocity_max, jr.velocity_max, n)
    gx, gy = np.meshgrid(xs, ys)
    tau = res.torque(body, gx, gy)
    return float(np.min(tau)), float(np.max(tau))


def fit_rows(surface, cfg, body):
    """One dict per fit of `surface` (columns of fits.parquet, see output.FIELDS)."""
    thr = float(cfg["fit"].get("r2_threshold", 0.95))
    default_form = cfg["fit"].get("default_form", "peak")
    jr = surface.joint_range
    jx = extended_range(jr, cfg)
    peak = isometric_peak(surface.points)
    rows = []
    for model, form, res in surface.fits:
        row = {
            "model": model, "form": form, "source": surface.source, "joint": surface.joint,
            "direction": surface.direction, "sex": surface.sex, "age_group": surface.age_group,
        }
        for n in PARAMETER_NAMES:
            row[n] = row[f"{n}_se"] = np.nan
        for n in anderson2007.ACTIVE:
            row[n] = row[f"{n}_se"] = np.nan
        for n in fitting.CORNER_NAMES:
            row[n] = row[f"{n}_se"] = np.nan
        row.update(max_abs_correlation=np.nan, max_abs_correlation_identifiable=np.nan, worst_pair_identifiable=None)
        row["default"] = bool(model == "logistic" and form == default_form)
        if model == "logistic":
            for n in PARAMETER_NAMES:
                row[n], row[f"{n}_se"] = getattr(res.surface, n), float(res.se[n])
            for n in fitting.CORNER_NAMES:
                row[n], row[f"{n}_se"] = res.identifiable.get(n, np.nan), float(res.se_identifiable.get(n, np.nan))
            row["max_abs_correlation"] = res.max_abs_correlation
            row["max_abs_correlation_identifiable"] = res.max_abs_correlation_identifiable
            if res.correlation_identifiable is not None:
                c = np.abs(res.correlation_identifiable - np.eye(len(res.correlation_identifiable)))
                i, j = np.unravel_index(int(np.argmax(c)), c.shape)
                row["worst_pair_identifiable"] = f"{fitting.IDENTIFIABLE_NAMES[i]},{fitting.IDENTIFIABLE_NAMES[j]}"
            tmin, tmax = res.surface.extrema(jr.angle_range, (-jr.velocity_max, jr.velocity_max))
            tmin_x, _ = res.surface.extrema(jx.angle_range, (-jx.velocity_max, jx.velocity_max))
        else:
            for n in anderson2007.ACTIVE:
                row[n], row[f"{n}_se"] = res.params[n], float(res.se[n])
            tmin, tmax = _anderson_extrema(res, body, jr)
            tmin_x, _ = _anderson_extrema(res, body, jx)
        ok = res.r2 >= thr
        row.update({
            "r2": res.r2, "rmse": res.rmse, "n_points": res.n_points,
            "angle_min": jr.angle_range[0], "angle_max": jr.angle_range[1], "velocity_max": jr.velocity_max,
            "min_torque": tmin, "max_torque": tmax, "positive_over_range": bool(tmin > 0),
            "min_torque_extended": tmin_x, "positive_over_extended": bool(tmin_x > 0),
            "cv": surface.cv, "cv_source": surface.cv_source, "representable": bool(ok),
            "note": _note(model, form, res.r2, thr, peak, jr, tmin),
            "success": res.success, "n_starts": res.n_starts, "at_bounds": ",".join(res.at_bounds),
        })
        rows.append(row)
    return rows


def _note(model, form, r2, thr, peak, jr, tmin):
    notes = []
    if r2 < thr:
        if model == "logistic" and form == "sigmoid" and peak is not None:
            notes.append(
                f"R2 {r2:.3f} < {thr}: the isometric torque-angle curve peaks inside the range "
                f"({np.rad2deg(peak):.0f} deg in [{np.rad2deg(jr.angle_range[0]):.0f}, "
                f"{np.rad2deg(jr.angle_range[1]):.0f}] deg); the sigmoid form is monotone in angle"
            )
        else:
            notes.append(f"R2 {r2:.3f} < {thr}")
    if tmin <= 0:
        notes.append(f"torque reaches {tmin:.3g} N m <= 0 inside the range")
    return "; ".join(notes)


def run(cfg, anderson_table, dynamometer_tables=()):
    """Fit everything. anderson_table: DataFrame from anderson2007.read_table (or None);
    dynamometer_tables: iterable of (name, path, DataFrame from tables.read_dynamometer_table).
    Returns (fits DataFrame, list of fitted SurfaceData)."""
    body = reference_body(cfg)
    surfaces = anderson_surfaces(anderson_table, cfg) if anderson_table is not None else []
    for name, path, df in dynamometer_tables:
        surfaces += table_surfaces(name, path, df, cfg)
    rows = []
    for s in surfaces:
        fit_surface(s, cfg, body)
        rows += fit_rows(s, cfg, body)
    return pd.DataFrame(rows), surfaces


def read_inputs(cfg, anderson_path, table_paths=None):
    """Read and check the stage's inputs: (Anderson Table 3 DataFrame, [(name, path, df)]).

    table_paths defaults to the paths in cfg["dynamometer_tables"] (same order).
    """
    anderson = anderson2007.read_table(anderson_path)
    entries = cfg.get("dynamometer_tables", []) or []
    paths = [e["path"] for e in entries] if table_paths is None else list(table_paths)
    ranges = {k: {"angle_range": v.angle_range, "velocity_max": v.velocity_max} for k, v in joint_ranges(cfg).items()}
    read = [
        (e["name"], str(p), tables.read_dynamometer_table(p, e["angle_unit"], ranges))
        for e, p in zip(entries, paths)
    ]
    for name, p, df in read:
        table_surfaces(name, p, df, cfg)  # enough points for every surface, else InputError
    return anderson, read
