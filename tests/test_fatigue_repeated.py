"""Repeated lifts with fatigue in the loop (predyn.fatigue.repeated), against fake
predictors and an independent solve_ivp integration of the three-compartment ODE
written here from FORMULATION sec. 12."""

from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
from scipy.integrate import solve_ivp

from predyn.errors import InputError
from predyn.fatigue.repeated import (STATUS_FATIGUE, STATUS_INFEASIBLE, TABLE_UNITS, LiftOutcome, plot_repeated,
                                     repeat_lifts, strategy_of, write_repeated)

ROOT = Path(__file__).resolve().parents[1]
# F, R (1/s): the published "general" and ankle rows of config/fatigue/constants.yaml; L = 10 1/s
PARAMS = {"general": (0.0097, 0.00091, 10.0), "ankle": (0.00589, 0.00058, 10.0)}
REGIONS = list(PARAMS)
LIFT_S = 3.0
LEVEL = {"general": 0.6, "ankle": 0.4}  # constant target load during the lift (fraction of fresh max)


def rhs(_t, y, F, R, L, TL):
    """FORMULATION sec. 12, written out independently of the module."""
    MR, MA, MF = y
    if MA < TL:
        C = L * (TL - MA) if MR > TL - MA else L * MR
    else:
        C = L * (TL - MA)
    return [-C + R * MF, C - F * MA, F * MA - R * MF]


def oracle_capacities(region, period, n):
    """Residual capacity 1 - MF at the start of lifts 1..n (constant TL during each lift)."""
    F, R, L = PARAMS[region]
    y, caps = np.array([1.0, 0.0, 0.0]), []
    for _ in range(n):
        caps.append(1.0 - y[2])
        for TL, dur in ((LEVEL[region], LIFT_S), (0.0, period - LIFT_S)):
            sol = solve_ivp(rhs, (0.0, dur), y, args=(F, R, L, TL), method="LSODA", rtol=1e-11, atol=1e-13)
            y = sol.y[:, -1]
    return np.array(caps)


def constant_predictor(fail_below=None, binding="strength_limits@lift[3] knee_flexion_r:extension", calls=None):
    t = np.linspace(0.0, LIFT_S, 31)

    def predict(capacity):
        if calls is not None:
            calls.append(dict(capacity))
        if fail_below is not None and min(capacity.values()) < fail_below:
            return LiftOutcome(False, "Infeasible_Problem_Detected", binding=binding)
        return LiftOutcome(True, "Solve_Succeeded", t, {r: np.full(t.size, LEVEL[r]) for r in REGIONS},
                           hip_flexion_deg=80.0, knee_flexion_deg=40.0, peak_lumbar_torque_Nm=180.0)

    return predict


def run(period, n, predict=None, **kw):
    return repeat_lifts(predict or constant_predictor(), REGIONS, PARAMS, period, LIFT_S, n, **kw)


def caps(result, region):
    tab = result.table
    return tab[tab.joint_region == region].sort_values("lift").residual_capacity.to_numpy()


def test_one_lift_and_rest_equals_solve_ivp():
    res = run(30.0, 2)
    for r in REGIONS:
        want = oracle_capacities(r, 30.0, 2)
        np.testing.assert_allclose(caps(res, r), want, rtol=0, atol=1e-8)
        assert want[1] < 1.0 - 1e-4  # the lift did fatigue the region
    tab = res.table
    first = tab[tab.lift == 1].set_index("joint_region")
    np.testing.assert_allclose(first.residual_capacity_next, [oracle_capacities(r, 30.0, 2)[1] for r in first.index], atol=1e-8)
    np.testing.assert_allclose(first.peak_target_load, [LEVEL[r] for r in first.index], rtol=1e-14)
    second = tab[tab.lift == 2].set_index("joint_region")
    np.testing.assert_allclose(second.peak_intensity, [LEVEL[r] / second.residual_capacity[r] for r in second.index])


def test_capacity_falls_with_k_and_recovers_more_with_a_longer_period():
    n = 8
    fast, slow = run(30.0, n), run(120.0, n)
    assert fast.infeasible_lift is None and slow.infeasible_lift is None
    for r in REGIONS:
        c30, c120 = caps(fast, r), caps(slow, r)
        assert len(c30) == len(c120) == n
        assert np.all(np.diff(c30) < 0) and np.all(np.diff(c120) < 0)
        assert c30[0] == c120[0] == 1.0
        assert np.all(c120[1:] > c30[1:])
        np.testing.assert_allclose(c120, oracle_capacities(r, 120.0, n), atol=1e-8)


def test_failing_predictor_stops_at_the_right_lift_with_the_binding_joint():
    threshold = 0.9
    c = np.minimum(oracle_capacities("general", 30.0, 40), oracle_capacities("ankle", 30.0, 40))
    k_expected = int(np.flatnonzero(c < threshold)[0]) + 1
    assert 2 < k_expected < 40
    calls = []
    res = run(30.0, 40, constant_predictor(fail_below=threshold, calls=calls))
    assert res.infeasible_lift == k_expected and len(calls) == k_expected
    assert res.binding == "strength_limits@lift[3] knee_flexion_r:extension"
    tab = res.table
    assert tab.lift.max() == k_expected
    last = tab[tab.lift == k_expected]
    assert set(last.status) == {STATUS_INFEASIBLE} and not last.success.any()
    assert set(last.binding) == {res.binding} and last.peak_intensity.isna().all()
    assert (tab[tab.lift < k_expected].status == "success").all()
    # the capacities handed to the predictor are the residual capacities of the table
    np.testing.assert_allclose([d["general"] for d in calls], caps(res, "general"), rtol=1e-14)


def test_fatigue_failure_inside_a_lift_stops_the_loop():
    t = np.linspace(0.0, LIFT_S, 11)

    def at_the_bound(capacity):  # every region lifts at 100 % of what is left
        return LiftOutcome(True, "ok", t, {r: np.full(t.size, capacity[r]) for r in REGIONS}, 60.0, 70.0, 100.0)

    res = run(30.0, 5, at_the_bound)
    assert res.infeasible_lift == 1 and "fatigue" in res.binding
    assert set(res.table.status) == {STATUS_FATIGUE}


def test_strategy_switch():
    t = np.linspace(0.0, LIFT_S, 4)

    def predict(capacity):
        # squat (knee > hip) while fresh, stoop once the general region is below 0.99
        knee = 90.0 if capacity["general"] >= 0.99 else 30.0
        return LiftOutcome(True, "ok", t, {r: np.full(t.size, LEVEL[r]) for r in REGIONS}, 60.0, knee, 150.0)

    res = run(30.0, 10, predict)
    c = oracle_capacities("general", 30.0, 10)
    k_expected = int(np.flatnonzero(c < 0.99)[0]) + 1
    assert res.switch_lift == k_expected
    per_lift = res.table.drop_duplicates("lift").set_index("lift")
    assert per_lift.strategy[1] == "knee" and per_lift.strategy[k_expected] == "hip"
    assert per_lift.strategy_switch.sum() == 1 and per_lift.strategy_switch[k_expected]
    assert strategy_of(50, 50) == "knee" and strategy_of(np.nan, 3) == ""


def test_table_and_figure(tmp_path):
    res = run(30.0, 4, constant_predictor(fail_below=0.995))
    path = write_repeated(tmp_path / "results/fatigue/repeated/every_30s.parquet", res, "every_30s")
    tab = pq.read_table(path)
    assert tab.column_names == list(TABLE_UNITS)
    for name in ("lift", "joint_region", "residual_capacity", "peak_intensity", "status"):
        assert name in tab.column_names
    assert tab.schema.field("residual_capacity").metadata[b"unit"] == b"1"
    assert tab.schema.field("peak_lumbar_torque_Nm").metadata[b"unit"] == b"N m"
    meta = tab.schema.metadata
    assert meta[b"case"] == b"every_30s" and str(res.infeasible_lift).encode() == meta[b"infeasible_lift"]
    df = tab.to_pandas()
    assert ((df.residual_capacity >= 0) & (df.residual_capacity <= 1)).all()
    png = plot_repeated(res, tmp_path / "fig.png")
    assert png.stat().st_size > 10_000


def test_bad_input():
    with pytest.raises(InputError, match="period_s"):
        run(2.0, 3)
    t = np.linspace(0, LIFT_S, 5)
    over = lambda c: LiftOutcome(True, "ok", t, {r: np.full(5, 1.2) for r in REGIONS})  # noqa: E731
    with pytest.raises(InputError, match="intensity"):
        run(30.0, 2, over)
    missing = lambda c: LiftOutcome(True, "ok", t, {"general": np.full(5, 0.2)})  # noqa: E731
    with pytest.raises(InputError, match="intensity.ankle"):
        run(30.0, 2, missing)
    with pytest.raises(InputError, match="fatigue_params"):
        repeat_lifts(constant_predictor(), ["knee"], PARAMS, 30.0, LIFT_S, 2)


def test_fatigue_models_as_the_fatigue_stage_picks_them(tmp_path):
    import pandas as pd

    from predyn.fatigue.repeated import as_model, fatigue_models

    fit = pd.DataFrame({"joint_region": ["knee", "general"], "fit": ["abs_10_90"] * 2, "F": [0.02, 0.5], "R": [0.002, 0.5],
                        "L": [10.0, 10.0]})
    fit.to_parquet(tmp_path / "fit.parquet")
    got = fatigue_models(["general", "knee", "ankle"], ROOT / "config/fatigue/constants.yaml", tmp_path / "fit.parquet")
    assert (got["general"].F, got["general"].R) == (0.0097, 0.00091)  # published (config/fatigue/constants.yaml)
    assert (got["ankle"].F, got["ankle"].R) == (0.00589, 0.00058)
    assert (got["knee"].F, got["knee"].R) == (0.02, 0.002) and got["knee"].source.startswith("fitted")
    m = as_model(got["knee"])
    assert (m.F, m.R, m.L, m.r) == (0.02, 0.002, 10.0, 1.0)
