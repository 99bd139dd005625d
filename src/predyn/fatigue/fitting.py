"""Fit F and R of the three-compartment model to an intensity-endurance curve.

Parameters are searched as (ln F, s) with R = s * F * rho_max(F), 0 <= s < 1, where
rho_max(F) = f_min L / ((L + F)(1 - f_min)) is the largest R/F for which the lowest fitted
intensity f_min still fails (finite ET): the search never leaves the region where the
residuals are defined, and R = 0 (no recovery) is reachable as a bound.

Error measures (`error`):
  "log"          least squares on ln ET_model - ln ET_target (relative error, all intensities alike)
  "absolute"     least squares on ET_model - ET_target in seconds (long, low-intensity times dominate;
                 the criterion under which the published F, R of Frey-Law et al. 2012 are reproduced)
  "minimax_rel"  minimise max |ET_model / ET_target - 1| (the best achievable worst-case error)

Multi-start is a fixed grid of starting points; the best local solution wins (ties: the
first), so the fit is deterministic.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares, minimize

from predyn.errors import InputError, line_field
from predyn.fatigue.endurance import endurance_time

ERRORS = ("log", "absolute", "minimax_rel")
F_BOUNDS = (1e-5, 1.0)
S_MAX = 1.0 - 1e-9
START_F = (1e-3, 3e-3, 1e-2, 3e-2, 1e-1)
START_S = (0.05, 0.3, 0.6, 0.9)
MINIMAX_STARTS = 3  # best distinct local LSQ solutions refined by the minimax solve


@dataclass(frozen=True)
class EnduranceFit:
    """A fitted (F, R) and its errors on the fitted points (rel_error = ET_model/ET_target - 1)."""

    F: float
    R: float
    L: float
    error: str
    f_min: float
    f_max: float
    n_points: int
    cost: float
    rms_log_error: float
    max_abs_rel_error: float
    at_R_bound: bool
    success: bool
    message: str


def _rho_max(F, f_min, L):
    return f_min * L / ((L + F) * (1.0 - f_min))


def _params(p, f_min, L):
    F = float(np.exp(p[0]))
    return F, float(p[1]) * F * _rho_max(F, f_min, L)


def fit_endurance(intensities, et_target, error="log", L=10.0, source="<endurance curve>"):
    """Fit (F, R) so the model's sustained endurance times match et_target at intensities."""
    f = np.asarray(intensities, float)
    y = np.asarray(et_target, float)
    if error not in ERRORS:
        raise InputError(source, "error", f"one of {ERRORS}", error)
    if f.ndim != 1 or f.size < 2 or f.shape != y.shape:
        raise InputError(source, "intensity", "two or more intensities with one ET each", (f.shape, y.shape))
    bad = np.flatnonzero(~np.isfinite(f) | (f <= 0) | (f >= 1))
    if bad.size:
        raise InputError(source, line_field(bad[0], "intensity"), "a fraction in (0, 1)", f[bad[0]])
    bad = np.flatnonzero(~np.isfinite(y) | (y <= 0))
    if bad.size:
        raise InputError(source, line_field(bad[0], "et"), "a finite endurance time > 0 s", y[bad[0]])
    f_min = float(f.min())
    logy = np.log(y)
    scale = float(np.mean(y))

    def resid(p, kind):
        F, R = _params(p, f_min, L)
        et = endurance_time(F, R, f, L)
        if kind == "absolute":
            return (et - y) / scale
        return np.log(et) - logy

    lo = [np.log(F_BOUNDS[0]), 0.0]
    hi = [np.log(F_BOUNDS[1]), S_MAX]
    lsq_kind = "absolute" if error == "absolute" else "log"
    locals_ = []
    for f0 in START_F:
        for s0 in START_S:
            r = least_squares(
                resid,
                [np.log(f0), s0],
                args=(lsq_kind,),
                bounds=(lo, hi),
                x_scale=[1.0, 0.1],
                xtol=1e-13,
                ftol=1e-13,
                gtol=1e-13,
                max_nfev=2000,
            )
            locals_.append((float(r.cost), r.x.copy(), bool(r.success), r.message))
    best = min(locals_, key=lambda item: item[0])  # min() keeps the first of ties
    cost, x, success, message = best

    if error == "minimax_rel":
        # epigraph form min z s.t. |ET_m/ET_t - 1| <= z, from every local LSQ solution
        cands = []
        distinct = []
        for _, x0, _, _ in sorted(locals_, key=lambda item: item[0]):
            if all(np.max(np.abs(x0 - d)) > 1e-4 for d in distinct):
                distinct.append(x0)
        for x0 in distinct[:MINIMAX_STARTS]:
            z0 = float(np.max(np.abs(np.expm1(resid(x0, "log")))))
            cons = [
                {"type": "ineq", "fun": lambda v: v[2] - np.expm1(resid(v[:2], "log"))},
                {"type": "ineq", "fun": lambda v: v[2] + np.expm1(resid(v[:2], "log"))},
            ]
            r = minimize(
                lambda v: v[2],
                np.r_[x0, z0],
                method="SLSQP",
                bounds=list(zip(lo + [0.0], hi + [10.0])),
                constraints=cons,
                options={"ftol": 1e-14, "maxiter": 500},
            )
            z = float(np.max(np.abs(np.expm1(resid(r.x[:2], "log")))))  # true worst case
            cands.append((z, r.x[:2].copy(), bool(r.success), r.message))
        cost, x, success, message = min(cands, key=lambda item: item[0])

    x = np.array(x, float)
    if x[1] < 1e-12:  # at the R = 0 bound up to round-off: report it as exactly 0
        x[1] = 0.0
    F, R = _params(x, f_min, L)
    et = endurance_time(F, R, f, L)
    logerr = np.log(et) - logy
    return EnduranceFit(
        F=F,
        R=R,
        L=float(L),
        error=error,
        f_min=f_min,
        f_max=float(f.max()),
        n_points=int(f.size),
        cost=float(cost),
        rms_log_error=float(np.sqrt(np.mean(logerr**2))),
        max_abs_rel_error=float(np.max(np.abs(np.expm1(logerr)))),
        at_R_bound=bool(x[1] <= 1e-6),
        success=success,
        message=str(message),
    )


def relative_errors(F, R, L, intensities, et_target):
    """ET_model / ET_target - 1 at each intensity."""
    return endurance_time(F, R, np.asarray(intensities, float), L) / np.asarray(et_target, float) - 1.0


def max_upper_intensity(power_model, tolerance, f_lo=0.2, f_hi=0.9, step=0.05, grid_step=0.01, L=10.0):
    """Largest f_max (on a step grid, <= f_hi) such that some (F, R) keeps the model within
    `tolerance` of the power model's ET over [f_lo, f_max] (minimax fit). NaN if none."""
    from predyn.fatigue.endurance import intensity_grid

    for top in intensity_grid(f_lo, f_hi, step)[::-1]:
        if top <= f_lo:
            break
        g = intensity_grid(f_lo, top, grid_step)
        fit = fit_endurance(g, power_model.endurance_time(g), "minimax_rel", L)
        if fit.max_abs_rel_error <= tolerance:
            return float(top)
    return float("nan")


def rest_recovery_table(path, groups, sex="pooled"):
    """{region: {r, F, R, group}} from a 3CC-r parameter table (columns functional_group, sex,
    F_per_s, R_per_s, r; e.g. shared/data/fatigue/rakshit2021_3CCr_params_UNVERIFIED.csv);
    groups: {region: functional_group}; rows without r are skipped."""
    import pandas as pd

    df = pd.read_csv(path)
    need = {"functional_group", "sex", "F_per_s", "R_per_s", "r"}
    if not need <= set(df.columns):
        raise InputError(path, "columns", ", ".join(sorted(need)), list(df.columns))
    out = {}
    for region, group in (groups or {}).items():
        rows = df[(df["functional_group"] == group) & (df["sex"] == sex)]
        if len(rows) != 1:
            raise InputError(path, f"functional_group {group!r}, sex {sex!r}", "exactly one row", len(rows))
        row = rows.iloc[0]
        if not np.isfinite(row["r"]):
            continue
        # F, R rates of the three-compartment model (> 0, 1/s); r multiplies R at rest,
        # so r >= 1 (3CC-r: recovery at rest at least as fast as under load)
        i = int(df.index.get_loc(rows.index[0]))
        for col, ok, what in (("F_per_s", lambda v: v > 0, "a fatigue rate F > 0 (1/s)"),
                              ("R_per_s", lambda v: v > 0, "a recovery rate R > 0 (1/s)"),
                              ("r", lambda v: v >= 1, "a rest-recovery multiplier r >= 1")):
            v = float(row[col])
            if not (np.isfinite(v) and ok(v)):
                raise InputError(path, line_field(i, col), f"{what} for {group} ({sex})", v)
        out[region] = {"r": float(row["r"]), "F": float(row["F_per_s"]), "R": float(row["R_per_s"]), "group": group}
    return out


def fit_regions(constants, regions, fits, check_range, check_step, tolerance, intensities, primary, ode_check=True,
                rest_recovery=None):
    """Fit every region's power-model curve with every fit spec; tabulate the primary curves.

    fits: list of {name, error, range: [lo, hi], step}. Errors are judged on the check grid
    check_range by check_step against the power model. Returns (fit_table, endurance_table)
    as DataFrames (see workflow/scripts/fit_fatigue.py for the columns' units).

    rest_recovery: {region: {r, F, R, group}} (rest_recovery_table): for those regions one
    more row, model '3CC-r' with that r, fitted the same way as the primary fit (its error,
    range and step). Its sustained endurance times are checked by integrating the 3CC-r
    model (et_ode_max_rel_diff against the closed form, which ignores r), and the published
    3CC-r F, R are judged on the check grid (published_3ccr_max_abs_rel_error).
    """
    import pandas as pd

    from predyn.fatigue.endurance import endurance_time, endurance_time_ode, intensity_grid
    from predyn.fatigue.three_compartment import ThreeCompartmentFatigue

    L = constants.L
    check = intensity_grid(check_range[0], check_range[1], check_step)
    grid = intensity_grid(*intensities)
    fit_rows, et_rows = [], []
    for region in regions:
        if region not in constants.power_models:
            raise InputError(constants.file, "endurance_power_model.rows", f"a power model for region {region!r}", region)
        pm = constants.power_models[region]
        pub = constants.published.get(region)
        et_check = pm.endurance_time(check)
        pub_err = relative_errors(pub.F, pub.R, L, check, et_check) if pub else None
        upper = max_upper_intensity(pm, tolerance, check_range[0], check_range[1], L=L)
        primary_fit = None
        specs = [(spec, "3CC", 1.0) for spec in fits]
        rr = (rest_recovery or {}).get(region)
        if rr is not None:
            prim = [sp for sp in fits if sp["name"] == primary]
            if prim:
                specs.append(({**prim[0], "name": f"{primary}_3CCr"}, "3CC-r", rr["r"]))
        for spec, kind, r_mult in specs:
            f = intensity_grid(spec["range"][0], spec["range"][1], spec["step"])
            fit = fit_endurance(f, pm.endurance_time(f), spec["error"], L, source=f"{constants.file}: {region}")
            err = relative_errors(fit.F, fit.R, L, check, et_check)
            extra = {"model": kind, "r": r_mult, "et_ode_max_rel_diff": np.nan, "published_3ccr_F": np.nan,
                     "published_3ccr_R": np.nan, "published_3ccr_max_abs_rel_error": np.nan, "r_group": ""}
            if kind == "3CC-r":
                probe = intensity_grid(check_range[0], check_range[1], 0.1)
                et_ode = endurance_time_ode(ThreeCompartmentFatigue(fit.F, fit.R, L, r_mult), probe)
                et_cf = endurance_time(fit.F, fit.R, probe, L)
                pub_r = relative_errors(rr["F"], rr["R"], L, check, et_check)
                extra.update(
                    et_ode_max_rel_diff=float(np.max(np.abs(et_ode / et_cf - 1))),
                    published_3ccr_F=rr["F"], published_3ccr_R=rr["R"],
                    published_3ccr_max_abs_rel_error=float(np.max(np.abs(pub_r))), r_group=rr["group"],
                )
            fit_rows.append(
                {
                    "joint_region": region,
                    "fit": spec["name"],
                    **extra,
                    "error": spec["error"],
                    "fit_f_min": fit.f_min,
                    "fit_f_max": fit.f_max,
                    "n_points": fit.n_points,
                    "F": fit.F,
                    "R": fit.R,
                    "L": L,
                    "R_over_F": fit.R / fit.F,
                    "R_at_bound": fit.at_R_bound,
                    "check_f_min": float(check[0]),
                    "check_f_max": float(check[-1]),
                    "max_abs_rel_error": float(np.max(np.abs(err))),
                    "mean_abs_rel_error": float(np.mean(np.abs(err))),
                    "rel_error_at_check_min": float(err[0]),
                    "rel_error_at_check_max": float(err[-1]),
                    "rms_log_error": float(np.sqrt(np.mean(np.log1p(err) ** 2))),
                    "tolerance": tolerance,
                    "within_tolerance": bool(np.max(np.abs(err)) <= tolerance),
                    "max_f_max_within_tolerance": upper,
                    "published_F": pub.F if pub else np.nan,
                    "published_R": pub.R if pub else np.nan,
                    "published_status": pub.status if pub else "",
                    "F_rel_diff_published": fit.F / pub.F - 1 if pub else np.nan,
                    "R_rel_diff_published": fit.R / pub.R - 1 if pub else np.nan,
                    "published_max_abs_rel_error": float(np.max(np.abs(pub_err))) if pub else np.nan,
                    "power_b0_s": pm.b0,
                    "power_b1": pm.b1,
                    "power_status": pm.status,
                    "success": fit.success,
                }
            )
            if spec["name"] == primary and kind == "3CC":
                primary_fit = fit
        if primary_fit is None:
            raise InputError("config fatigue.endurance", "primary_fit", f"one of the fits' names", primary)
        model = ThreeCompartmentFatigue(primary_fit.F, primary_fit.R, L)
        et = endurance_time(model.F, model.R, grid, L)
        et_ode = endurance_time_ode(model, grid) if ode_check else np.full(grid.shape, np.nan)
        et_pub = pm.endurance_time(grid)
        et_pub_params = endurance_time(pub.F, pub.R, grid, L) if pub else np.full(grid.shape, np.nan)
        for i, f in enumerate(grid):
            et_rows.append(
                {
                    "joint_region": region,
                    "intensity": float(f),
                    "et_model_s": float(et[i]),
                    "et_published_s": float(et_pub[i]),
                    "rel_error": float(et[i] / et_pub[i] - 1),
                    "F": model.F,
                    "R": model.R,
                    "L": L,
                    "fit": primary,
                    "et_ode_s": float(et_ode[i]),
                    "et_published_params_s": float(et_pub_params[i]),
                    "in_check_range": bool(check_range[0] - 1e-9 <= f <= check_range[1] + 1e-9),
                }
            )
    return pd.DataFrame(fit_rows), pd.DataFrame(et_rows)


_RATE = "1/s"
#: units of the fit_regions fit table ("" = text/flag)
FIT_UNITS = {
    "joint_region": "", "fit": "", "error": "", "fit_f_min": "1", "fit_f_max": "1", "n_points": "1",
    "F": _RATE, "R": _RATE, "L": _RATE, "R_over_F": "1", "R_at_bound": "", "check_f_min": "1",
    "check_f_max": "1", "max_abs_rel_error": "1", "mean_abs_rel_error": "1", "rel_error_at_check_min": "1",
    "rel_error_at_check_max": "1", "rms_log_error": "1", "tolerance": "1", "within_tolerance": "",
    "max_f_max_within_tolerance": "1", "published_F": _RATE, "published_R": _RATE, "published_status": "",
    "F_rel_diff_published": "1", "R_rel_diff_published": "1", "published_max_abs_rel_error": "1",
    "power_b0_s": "s", "power_b1": "1", "power_status": "", "success": "",
    "model": "", "r": "1", "et_ode_max_rel_diff": "1", "published_3ccr_F": _RATE, "published_3ccr_R": _RATE,
    "published_3ccr_max_abs_rel_error": "1", "r_group": "",
}
#: units of the fit_regions endurance table (intensity: fraction of maximum, 0..1)
ENDURANCE_UNITS = {
    "joint_region": "", "intensity": "1", "et_model_s": "s", "et_published_s": "s", "rel_error": "1",
    "F": _RATE, "R": _RATE, "L": _RATE, "fit": "", "et_ode_s": "s", "et_published_params_s": "s",
    "in_check_range": "",
}
