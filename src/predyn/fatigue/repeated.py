"""Fatigue in the loop over repeated lifts (book 6.8, FORMULATION sec. 12 "strength-fatigue
interaction"): a lift repeated every `period_s`; after each lift the three-compartment
model of every joint region, driven by that lift's predicted task intensity, lowers the
strength available to the next prediction.

Loop, for lift k = 1..n (lift k starts at t = (k - 1) * period_s):

1. capacity per region = the residual capacity of its three-compartment state at the
   lift's start: the fraction of the region's motor units not fatigued, MA + MR = 1 - MF,
   in [0, 1] (FatigueResult.capacity); 1 before the first lift (fresh: MR = 1).
2. outcome = predict(capacity): any callable {region: capacity} -> LiftOutcome, e.g. the
   whole-body lift with `strength_capacity:<region>` = capacity (predyn.predict
   .strength_terms), or a fake in tests.
3. a failed prediction is the answer "cannot lift at lift k": its status and binding
   constraint are recorded and the loop stops.
4. else each region's model is integrated with TL(t) = the outcome's intensity series
   (target load as a fraction of the *fresh* maximum, the unit of FORMULATION sec. 12's
   TL and of predyn.fatigue.three_compartment) over [0, lift_s] (piecewise linear between
   the outcome's samples, held at its end values), then TL = 0 until the next lift starts
   at k * period_s. If the model fails inside the lift (the residual capacity 1 - MF falls
   below TL: the region gives out before the lift ends), lift k is recorded with status
   `fatigue_failure` and the loop stops too (`stop_on_fatigue_failure`). A lift whose
   torques sit on the strength bound (TL = capacity at its start) fails this way, since
   MF grows during the lift: it is then the last lift this person completes.

F, R (1/s) per region: the fatigue stage's choice (config fatigue.tasks.parameters:
published where available, else the fitted `abs_10_90` F, R of results/fatigue/fit.parquet;
L = 10 1/s from config/fatigue/constants.yaml), loaded by `fatigue_models` exactly as the
rule simulate_fatigue does (predyn.fatigue.tasks.parameters_for); plain 3CC (r = 1), as
that rule uses.

Strategy at lift k (the outcome's numbers): hip and knee flexion [deg] at the box's lowest
point and the peak lumbar torque [N m]. The strategy label is "hip" (stoop-like: hip
flexion > knee flexion at the lowest point) or "knee" (squat-like: knee >= hip), i.e. the
sign of hip - knee flexion; the switch is the first completed lift whose label differs from
the previous completed lift's.

Outputs: a long table, one row per (lift, region) (TABLE_UNITS), written by write_repeated
(results/fatigue/repeated/<case>.parquet) and a figure (repeated_figure / plot_repeated).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import pandas as pd

from predyn.errors import InputError
from predyn.fatigue.three_compartment import ThreeCompartmentFatigue

STATUS_OK, STATUS_INFEASIBLE, STATUS_FATIGUE = "success", "infeasible", "fatigue_failure"

#: units of the repeated-lift table ("" = text / flags / counts; fractions are "1")
TABLE_UNITS = {
    "lift": "1",
    "t_start_s": "s",
    "joint_region": "",
    "residual_capacity": "1",
    "peak_intensity": "1",
    "peak_target_load": "1",
    "min_capacity_in_lift": "1",
    "residual_capacity_next": "1",
    "status": "",
    "solver_status": "",
    "success": "",
    "binding": "",
    "hip_flexion_deg": "deg",
    "knee_flexion_deg": "deg",
    "peak_lumbar_torque_Nm": "N m",
    "strategy": "",
    "strategy_switch": "",
    "F_per_s": "1/s",
    "R_per_s": "1/s",
    "L_per_s": "1/s",
}
TABLE_DESCRIPTIONS = {
    "lift": "lift number k (1-based)",
    "t_start_s": "start of lift k: (k - 1) * period",
    "residual_capacity": "1 - MF of the region at the lift's start (fraction of fresh strength), given to the predictor",
    "peak_intensity": "max over the lift of TL / residual_capacity (fraction of the strength available at that lift)",
    "peak_target_load": "max over the lift of TL (fraction of fresh strength)",
    "min_capacity_in_lift": "min of 1 - MF during the lift",
    "residual_capacity_next": "1 - MF at the start of the next lift (after the rest)",
    "status": "success | infeasible (the prediction failed) | fatigue_failure (1 - MF < TL during the lift)",
    "solver_status": "the predictor's status text",
    "binding": "binding constraint of a failed lift (e.g. strength_limits knee_flexion_r:extension)",
    "strategy": "hip (hip flexion > knee flexion at the box's lowest point) | knee",
    "strategy_switch": "first completed lift whose strategy differs from the previous completed lift's",
}


@dataclass(frozen=True)
class LiftOutcome:
    """One predicted lift.

    success, status: the prediction's result and status text. t: (n,) s, sample times from
    the lift's start, increasing, within [0, lift_s]; intensity: {region: (n,)} target load
    on t as a fraction of the fresh (unfatigued) maximum, 0-1 (|tau| / fresh strength,
    book 6.6b). hip_flexion_deg, knee_flexion_deg [deg]: at the box's lowest point;
    peak_lumbar_torque_Nm [N m]. binding: the binding constraint's name of a failed lift.
    A failed outcome needs no t / intensity.
    """

    success: bool
    status: str
    t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    intensity: dict = field(default_factory=dict)
    hip_flexion_deg: float = float("nan")
    knee_flexion_deg: float = float("nan")
    peak_lumbar_torque_Nm: float = float("nan")
    binding: str = ""


@dataclass
class RepeatedLifts:
    """Result of repeat_lifts: the table (one row per lift and region), the outcomes, the
    first lift that could not be done (None if all were) and its binding constraint, the
    lift at which the strategy switched (None if never), and F, R, L used per region."""

    table: pd.DataFrame
    outcomes: list
    infeasible_lift: int | None
    binding: str
    switch_lift: int | None
    period_s: float
    lift_s: float
    parameters: dict  # region -> {"F": 1/s, "R": 1/s, "L": 1/s}


def strategy_of(hip_flexion_deg, knee_flexion_deg):
    """'hip' if hip flexion > knee flexion (deg, at the lowest point), 'knee' if not, '' if unknown."""
    h, k = float(hip_flexion_deg), float(knee_flexion_deg)
    if not (np.isfinite(h) and np.isfinite(k)):
        return ""
    return "hip" if h - k > 0 else "knee"


def as_model(p, region="<region>"):
    """A ThreeCompartmentFatigue from a model, an object with F, R (and L) attributes
    (TaskParameters), a mapping {F, R[, L]} or a tuple (F, R[, L]) (1/s)."""
    if isinstance(p, ThreeCompartmentFatigue):
        return p
    if hasattr(p, "F") and hasattr(p, "R"):
        return ThreeCompartmentFatigue(float(p.F), float(p.R), float(getattr(p, "L", 10.0)))
    if isinstance(p, dict):
        return ThreeCompartmentFatigue(float(p["F"]), float(p["R"]), float(p.get("L", 10.0)))
    if isinstance(p, (tuple, list)) and len(p) in (2, 3):
        return ThreeCompartmentFatigue(*(float(v) for v in p))
    raise InputError("<fatigue_params>", region, "a ThreeCompartmentFatigue, TaskParameters, {F, R[, L]} or (F, R[, L])", p)


def fatigue_models(regions, constants_path, fit_path, source="published", fit="abs_10_90"):
    """{region: TaskParameters} as the fatigue stage's rule simulate_fatigue picks them:
    published F, R (config/fatigue/constants.yaml) where both exist, else the fitted ones
    (results/fatigue/fit.parquet, fit `fit`); L from the constants file."""
    from predyn.fatigue.constants import load_constants
    from predyn.fatigue.tasks import parameters_for

    constants = load_constants(constants_path)
    fit_table = pd.read_parquet(fit_path)
    return {r: parameters_for(r, constants, fit_table, source, fit) for r in regions}


def _lift_series(outcome, region, lift_s, k):
    """(t, TL) on [0, lift_s] for one region: the outcome's samples, held at the ends."""
    where = f"<lift {k} prediction>"
    t = np.asarray(outcome.t, float).ravel()
    if region not in outcome.intensity:
        raise InputError(where, f"intensity.{region}", "a target-load series for every region", sorted(outcome.intensity))
    tl = np.asarray(outcome.intensity[region], float).ravel()
    if t.size < 1 or tl.shape != t.shape:
        raise InputError(where, f"intensity.{region}", f"one value per sample of t ({t.size})", tl.shape)
    if not (np.all(np.isfinite(t)) and np.all(np.diff(t) > 0) and t[0] >= 0 and t[-1] <= lift_s * (1 + 1e-12)):
        raise InputError(where, "t", f"increasing sample times in [0, lift_s = {lift_s}] s", (t.min(), t.max()))
    if not (np.all(np.isfinite(tl)) and np.all((tl >= 0) & (tl <= 1))):
        raise InputError(where, f"intensity.{region}", "target loads in [0, 1] (fraction of fresh maximum)",
                         (float(np.nanmin(tl)), float(np.nanmax(tl))))
    grid = np.unique(np.concatenate([[0.0], np.minimum(t, lift_s), [lift_s]]))
    return grid, np.interp(grid, t, tl)


def _clean(y):
    """A state (MR, MA, MF) >= 0 summing to 1 (integration round-off removed)."""
    y = np.clip(np.asarray(y, float), 0.0, None)
    return y / y.sum()


def repeat_lifts(predict: Callable, regions, fatigue_params, period_s, lift_s, n_lifts, progress=None, *,
                 stop_on_fatigue_failure=True, solver=None):
    """Repeat a lift every period_s seconds with fatigue in the loop (module docstring).

    predict: {region: residual capacity (0-1)} -> LiftOutcome. regions: joint regions
    (fatigue stage names). fatigue_params: {region: F, R, L as accepted by as_model}.
    period_s > lift_s > 0 [s]; n_lifts >= 1. progress: optional callable(str).
    solver: options for ThreeCompartmentFatigue.simulate (rtol, atol, method).
    Returns RepeatedLifts.
    """
    regions = list(regions)
    period_s, lift_s, n = float(period_s), float(lift_s), int(n_lifts)
    if not (lift_s > 0 and period_s > lift_s):
        raise InputError("<repeat_lifts>", "period_s, lift_s", "period_s > lift_s > 0 s", (period_s, lift_s))
    if n < 1 or not regions:
        raise InputError("<repeat_lifts>", "n_lifts, regions", "n_lifts >= 1 and at least one region", (n_lifts, regions))
    missing = [r for r in regions if r not in fatigue_params]
    if missing:
        raise InputError("<repeat_lifts>", "fatigue_params", f"F, R for every region {regions}", missing)
    models = {r: as_model(fatigue_params[r], r) for r in regions}
    opts = {"rtol": 1e-10, "atol": 1e-12, "method": "DOP853", **(solver or {})}
    say = progress or (lambda msg: None)
    state = {r: np.array([1.0, 0.0, 0.0]) for r in regions}
    rows, outcomes = [], []
    infeasible, binding, switch, last_strategy = None, "", None, None
    for k in range(1, n + 1):
        capacity = {r: float(1.0 - state[r][2]) for r in regions}
        out = predict(dict(capacity))
        outcomes.append(out)
        base = {"lift": k, "t_start_s": (k - 1) * period_s, "solver_status": str(out.status),
                "hip_flexion_deg": float(out.hip_flexion_deg), "knee_flexion_deg": float(out.knee_flexion_deg),
                "peak_lumbar_torque_Nm": float(out.peak_lumbar_torque_Nm)}
        if not out.success:
            infeasible, binding = k, str(out.binding)
            say(f"lift {k}: infeasible ({out.status}); binding {binding or '?'}")
            for r in regions:
                rows.append({**base, "joint_region": r, "residual_capacity": capacity[r], "peak_intensity": np.nan,
                             "peak_target_load": np.nan, "min_capacity_in_lift": np.nan, "residual_capacity_next": np.nan,
                             "status": STATUS_INFEASIBLE, "success": False, "binding": binding, "strategy": "",
                             "strategy_switch": False})
            break
        strategy = strategy_of(out.hip_flexion_deg, out.knee_flexion_deg)
        switched = bool(last_strategy and strategy and strategy != last_strategy and switch is None)
        if switched:
            switch = k
        last_strategy = strategy or last_strategy
        lift_rows, failed = [], []
        for r in regions:
            t, tl = _lift_series(out, r, lift_s, k)
            m = models[r]
            res = m.simulate(t, tl, interpolation="linear", y0=_clean(state[r]), source=f"<lift {k}, region {r}>", **opts)
            if res.failed:
                failed.append((r, res.failure_time))
            rest = m.simulate([lift_s, period_s], [0.0, 0.0], interpolation="previous",
                              y0=_clean([res.MR[-1], res.MA[-1], res.MF[-1]]), source=f"<rest after lift {k}, region {r}>",
                              **opts)
            state[r] = _clean([rest.MR[-1], rest.MA[-1], rest.MF[-1]])
            peak = float(tl.max())
            lift_rows.append({**base, "joint_region": r, "residual_capacity": capacity[r],
                              "peak_intensity": peak / capacity[r] if capacity[r] > 0 else np.inf, "peak_target_load": peak,
                              "min_capacity_in_lift": float(res.capacity.min()),
                              "residual_capacity_next": float(1.0 - state[r][2]), "status": STATUS_OK, "success": True,
                              "binding": "", "strategy": strategy, "strategy_switch": switched})
        if failed and stop_on_fatigue_failure:
            infeasible = k
            binding = "; ".join(f"fatigue {r}: 1 - MF < TL at {tf:.3g} s into the lift" for r, tf in failed)
            for row in lift_rows:
                row.update(status=STATUS_FATIGUE, success=False, binding=binding)
            rows += lift_rows
            say(f"lift {k}: fatigue failure ({binding})")
            break
        rows += lift_rows
        say(f"lift {k}: capacity " + ", ".join(f"{r} {capacity[r]:.4f}" for r in regions) + f"; strategy {strategy or '?'}")
    table = pd.DataFrame(rows)
    for col, attr in (("F_per_s", "F"), ("R_per_s", "R"), ("L_per_s", "L")):
        table[col] = table["joint_region"].map({r: float(getattr(models[r], attr)) for r in regions}).astype(float)
    table = table[list(TABLE_UNITS)]
    table["lift"] = table["lift"].astype("int64")
    table["success"] = table["success"].astype(bool)
    table["strategy_switch"] = table["strategy_switch"].astype(bool)
    params = {r: {"F": models[r].F, "R": models[r].R, "L": models[r].L} for r in regions}
    return RepeatedLifts(table, outcomes, infeasible, binding, switch, period_s, lift_s, params)


# -- outputs -------------------------------------------------------------------------------
def write_repeated(path, result, case, metadata=None):
    """Write results/fatigue/repeated/<case>.parquet (TABLE_UNITS) with the case's summary in
    the schema metadata (period, lift duration, infeasible lift, binding, switch, F/R/L)."""
    from predyn.io.tables import write_table

    meta = {"stage": "fatigue", "task": "repeated_lifts", "case": case, "period_s": result.period_s, "lift_s": result.lift_s,
            "infeasible_lift": result.infeasible_lift, "binding": result.binding, "switch_lift": result.switch_lift,
            "fatigue_parameters": result.parameters, "columns": TABLE_DESCRIPTIONS, **(metadata or {})}
    return write_table(path, result.table, TABLE_UNITS, metadata=meta)


def repeated_figure(result, title=None):
    """Figure (matplotlib, no pyplot state): residual capacity per region vs lift k; hip and
    knee flexion at the lowest point vs k; peak lumbar torque vs k. The infeasible lift
    and the strategy switch are marked; one legend outside the axes."""
    from matplotlib.figure import Figure

    from predyn.io.figures import legend_outside

    tab = result.table
    fig = Figure(figsize=(7.5, 7.5))
    ax = fig.subplots(3, 1, sharex=True)
    for region, g in tab.groupby("joint_region", sort=False):
        ax[0].plot(g.lift, g.residual_capacity, "o-", ms=3, label=f"{region} capacity 1 - MF")
    per_lift = tab.drop_duplicates("lift")
    ok = per_lift[per_lift.success]
    ax[1].plot(ok.lift, ok.hip_flexion_deg, "s-", ms=3, color="tab:purple", label="hip flexion at lowest point")
    ax[1].plot(ok.lift, ok.knee_flexion_deg, "^-", ms=3, color="tab:brown", label="knee flexion at lowest point")
    ax[2].plot(ok.lift, ok.peak_lumbar_torque_Nm, "d-", ms=3, color="k", label="peak lumbar torque")
    for a in ax:
        if result.infeasible_lift is not None:
            a.axvline(result.infeasible_lift, color="r", ls=":", label=f"cannot lift: lift {result.infeasible_lift}")
        if result.switch_lift is not None:
            a.axvline(result.switch_lift, color="g", ls="--", label=f"strategy switch: lift {result.switch_lift}")
    ax[0].set_ylabel("residual capacity (-)")
    ax[0].set_ylim(min(0.0, float(np.nanmin(tab.residual_capacity)) - 0.02), 1.02)
    ax[1].set_ylabel("flexion (deg)")
    ax[2].set_ylabel("torque (N m)")
    ax[2].set_xlabel("lift k (-)")
    ax[0].set_title(title or f"lift every {result.period_s:g} s ({result.lift_s:g} s lift)")
    legend_outside(fig, ax)
    return fig


def plot_repeated(result, path, title=None):
    """Save repeated_figure(result) to `path` (atomic, reproducible)."""
    from predyn.io.figures import save_figure

    return save_figure(repeated_figure(result, title), path)
