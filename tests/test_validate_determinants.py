"""The determinants API in predyn.validate (issue 9 sec. 5): the same functions for measured
(joints.parquet) and predicted (profiles.parquet) motion, and the band comparison."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import yaml

from predyn.model import load_model
from predyn.validate import compare_to_band, read_schwartz2008
from predyn.validate.determinants import DETERMINANTS_WALKING, cycle_curves, joints_determinants

from conftest import MODELS, REPO


def _profiles(model, t):
    """A predicted-motion table (time, dof, q, qd, qdd, tau) with a knee flexing 0..60 deg."""
    q = np.tile(model.neutral, (len(t), 1))
    k = model.dof_names.index("knee_flexion_r")
    q[:, k] = np.radians(30 - 30 * np.cos(2 * np.pi * t / t[-1]))
    q[:, 0] = 1.2 * t
    rows = [
        pd.DataFrame({"time": t, "dof": d, "q": q[:, i], "qd": 0.0, "qdd": 0.0, "tau": 0.0})
        for i, d in enumerate(model.dof_names)
    ]
    return pd.concat(rows, ignore_index=True)


def test_determinants_of_a_profiles_table_and_cycle_curves():
    model = load_model(MODELS / "wholebody.yaml")
    t = np.linspace(0, 1.0, 41)
    tt, dets = joints_determinants(_profiles(model, t), model)
    assert list(dets) == DETERMINANTS_WALKING and np.allclose(tt, t)
    curves = cycle_curves(tt, dets, 0.0, 1.0, n=51)
    pct, knee = curves["knee_flexion_r"]
    assert pct[0] == 0 and pct[-1] == 100 and len(pct) == 51
    assert knee.max() == pytest.approx(60.0, abs=0.1) and knee[0] == pytest.approx(0.0, abs=1e-9)


def test_compare_against_the_schwartz_bands():
    data = (REPO / yaml.safe_load(open(REPO / "config" / "config.yaml"))["data_dir"]).resolve()
    path = data / "normative" / "schwartz2008"
    if not path.is_dir():
        pytest.skip(f"normative data absent at {path}")
    model = load_model(MODELS / "wholebody.yaml")
    t = np.linspace(0, 1.0, 41)
    tt, dets = joints_determinants(_profiles(model, t), model)
    band = read_schwartz2008(path, "joint_rotations", z=1.96)
    table = compare_to_band(cycle_curves(tt, dets, 0.0, 1.0), band, speed_group="Free")
    knee = table[(table["determinant"] == "knee_flexion_r")]
    assert {"band_share", "rms_vs_mean", "r2_keyframes"} <= set(knee["metric"])


def test_frontal_determinants_of_both_feet_pool_as_the_predicted_left_stride():
    """A symmetric walk (the right side a half stride behind the left, the pelvis's list
    antisymmetric): the measured cycles of both feet (cycles_long, measured_curves) give the
    predicted left stride's obliquity (stride_curves' map, pelvis_list) and hip adduction
    (hip_adduction_l), each in deg with the ipsilateral side up / adducted positive."""
    from predyn.mocap.workflow import cycles_long
    from predyn.validate.determinants import determinants
    from predyn.validate.walking_stage import measured_curves

    model = load_model(MODELS / "wholebody.yaml")
    T = 1.0
    t = np.linspace(0.0, 2.0, 801)
    q = np.tile(model.neutral, (len(t), 1))
    ix = model.dof_names.index
    add = lambda s: np.radians(2.0 + 5.0 * np.cos(2 * np.pi * s / T))  # noqa: E731
    q[:, ix("pelvis_list")] = np.radians(4.0 * np.sin(2 * np.pi * t / T))  # antisymmetric over a half stride
    q[:, ix("hip_adduction_l")] = add(t)
    q[:, ix("hip_adduction_r")] = add(t - T / 2)
    dets = determinants(model, q)
    assert np.allclose(dets["pelvic_obliquity"], -np.degrees(q[:, ix("pelvis_list")]))  # right side up positive
    cyc = cycles_long("synth", t, dets, [("l", 0.0, T), ("r", T / 2, 1.5 * T)], "walking")
    curves, _ = measured_curves(cyc, [("l", 0.0, T), ("r", T / 2, 1.5 * T)], n=101)
    pct = np.linspace(0.0, 100.0, 101)
    want = {"pelvic_obliquity": np.degrees(q[:, ix("pelvis_list")]), "hip_adduction_l": np.degrees(q[:, ix("hip_adduction_l")])}
    for quantity, series in want.items():
        left = np.interp(pct / 100.0 * T, t, series)
        for foot in ("l", "r"):
            got = curves[(curves.quantity == quantity) & (curves.foot == foot)].sort_values("pct")["value"].to_numpy()
            np.testing.assert_allclose(got, left, atol=0.02, err_msg=f"{quantity}, {foot} cycle")
