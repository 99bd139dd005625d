"""predyn.validate.lifting: % lift-height normalisation, the comparison of a predicted lift
with the Millard 2017 stoop trials, and the measured lift geometry.

Oracles: hand-made piecewise-linear box heights (the instant of p % is known in closed
form, and linear interpolation is exact on them); a prediction equal to a trial (E = 0,
R^2 = 1, all inside the band); a constant offset of c deg on one determinant (E = c^2
exactly: the integral of c^2 over the lift fraction 0..1, and the others unchanged); GRF
tables whose totals are equal by construction. The real-data geometry test skips when the
shared data (config.yaml data_dir) are absent.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from predyn.errors import InputError
from predyn.validate import lifting as vl
from predyn.validate.determinants import determinants_table, joints_determinants

REPO = Path(__file__).resolve().parents[1]
DATA = (REPO / yaml.safe_load((REPO / "config" / "config.yaml").read_text())["data_dir"]).resolve()
MILLARD = DATA / vl.MILLARD_DIR
MASS = 80.0


@pytest.fixture(scope="module")
def model():
    from predyn.model import load_model

    return load_model(REPO / "config" / "models" / "wholebody.yaml")


def _box(t, t_up=(0.5, 1.5), h=(0.12, 0.65)):
    """Rest at h0, linear rise over t_up to h1, rest (m)."""
    return np.interp(t, t_up, h)


def _joints(model, t, offsets_deg=None):
    """A smooth synthetic motion (time, dof, q) of every DOF of the model, q in rad/m;
    offsets_deg {dof: deg} added to revolute DOFs."""
    rng = np.random.default_rng(7)
    rows = []
    for i, d in enumerate(model.dof_names):
        a, w, ph = rng.uniform(0.05, 0.6), rng.uniform(0.5, 2.0), rng.uniform(0, 6)
        q = a * np.sin(w * t + ph)
        if d == "pelvis_ty":
            q = 0.9 + 0.05 * q
        q = q + np.deg2rad((offsets_deg or {}).get(d, 0.0))
        rows.append(pd.DataFrame({"time": t, "dof": d, "q": q}))
    return pd.concat(rows, ignore_index=True)


def _grf(t, total_n, feet=("r", "l")):
    share = 1.0 / len(feet)
    return pd.concat(
        [pd.DataFrame({"time": t, "foot": f, "fx": 0.0, "fy": share * total_n, "fz": 0.0}) for f in feet],
        ignore_index=True,
    )


def _summary(success=True):
    return pd.DataFrame(
        {
            "stage": ["feasible", "optimal"],
            "success": [True, success],
            "status": ["Solve_Succeeded", "Solve_Succeeded" if success else "Maximum_Iterations_Exceeded"],
            "body_mass_kg": [MASS, MASS],
            "box_mass_kg": [15.0, 15.0],
        }
    )


def _case(model, offsets_deg=None, success=True):
    """(prediction, trials): a predicted lift and two 'measured' trials built from the same
    synthetic motion: trial a identical to the prediction without offsets, trial b = a with
    its box rise 0.2 s later (so the trials differ at equal % lift height)."""
    t = np.linspace(0.0, 2.0, 201)
    joints = _joints(model, t)
    total = MASS * vl.G * (1.0 + 0.2 * np.sin(3 * t) ** 2)
    tj, dets = joints_determinants(joints, model, task="lifting")
    det_tab = determinants_table(tj, dets)
    trials = {
        "a": {
            "determinants": det_tab,
            "box": pd.DataFrame({"time": t, "y": _box(t)}),
            "grf": _grf(t, total, ("both",)),
            "mass_kg": MASS,
        },
        "b": {
            "determinants": det_tab,
            "box": pd.DataFrame({"time": t, "y": _box(t, (0.7, 1.7))}),
            "grf": _grf(t, total, ("both",)),
            "mass_kg": MASS,
        },
    }
    pred = {
        "profiles": _joints(model, t, offsets_deg),
        "grf": _grf(t, total),
        "box": pd.DataFrame({"time": t, "x": 0.3, "y": _box(t), "z": 0.0, "pitch": 0.0}),
        "summary": _summary(success),
    }
    return pred, trials


# -- % lift height ------------------------------------------------------------------------------
def test_lift_height_times_linear_rise():
    """Linear rise 0.1 -> 0.5 m over t = 1..2 s: p % at t = 1 + p/100, the ends 2 mm inside."""
    t = np.linspace(0.0, 3.0, 301)
    h = np.interp(t, [1.0, 2.0], [0.1, 0.5])
    h[:100] += 1e-5 * np.sin(np.arange(100))  # rest noise below rest_tol_m
    pct = np.array([0.0, 10.0, 25.0, 50.0, 90.0, 100.0])
    got = vl.lift_height_times(t, h, pct, rest_tol_m=0.002)
    lo = h.min()  # the noise's lowest point (about 0.1 - 1e-5 m) is the 0 % reference
    level = np.clip(lo + pct / 100.0 * (0.5 - lo), lo + 0.002, 0.5 - 0.002)
    want = 1.0 + (level - 0.1) / 0.4  # on the ramp h = 0.1 + 0.4 (t - 1)
    np.testing.assert_allclose(got, want, atol=1e-9)


def test_lift_height_times_two_slopes_and_a_dip():
    """0.1 -> 0.3 m over 1..1.5 s, dip to 0.25 m at 1.7 s, up to 0.5 m at 2.5 s: first
    crossings (0.275 m in the first rise, 0.35 m after the dip)."""
    knots_t, knots_h = [0.0, 1.0, 1.5, 1.7, 2.5, 3.0], [0.1, 0.1, 0.3, 0.25, 0.5, 0.5]
    t = np.unique(np.concatenate([np.linspace(0, 3, 61), knots_t]))
    h = np.interp(t, knots_t, knots_h)
    pct = 100.0 * (np.array([0.2, 0.275, 0.35]) - 0.1) / 0.4
    got = vl.lift_height_times(t, h, pct, rest_tol_m=0.0)
    want = [1.25, 1.4375, 1.7 + 0.8 * (0.35 - 0.25) / 0.25]
    np.testing.assert_allclose(got, want, atol=1e-9)
    assert np.all(np.diff(vl.lift_height_times(t, h, np.linspace(0, 100, 101))) >= 0)


def test_lift_curves_maps_values_to_lift_height():
    t = np.linspace(0.0, 3.0, 301)
    h = np.interp(t, [1.0, 2.0], [0.1, 0.5])
    pct, cur = vl.lift_curves(t, {"lin": 10.0 * t}, t, h, n=11, rest_tol_m=0.0)
    np.testing.assert_allclose(cur["lin"][1:], 10.0 * (1.0 + pct[1:] / 100.0), atol=1e-9)


def test_lift_rise_rejects_a_falling_box():
    with pytest.raises(InputError, match="rising"):
        vl.lift_rise(np.linspace(1.0, 0.0, 10))


# -- the comparison --------------------------------------------------------------------------------
def test_prediction_equal_to_a_trial(model):
    """Prediction = trial a: against a alone E = 0, R^2 = 1, inside share 1; with both
    trials E_a = 0 and still all inside the min-max band."""
    pred, trials = _case(model)
    one = vl.run(pred, {"a": trials["a"]}, model, {"n_points": 101})
    d = one["determinants"]
    assert list(d["determinant"]) == list(vl.DETERMINANTS)
    np.testing.assert_allclose(d["E"], 0.0, atol=1e-20)
    np.testing.assert_allclose(d["r2_keyframes"], 1.0, atol=1e-12)
    np.testing.assert_allclose(d["inside_band_share"], 1.0)
    assert (d["status"] == "ok").all()
    assert one["summary"]["E_sum"].iloc[0] == pytest.approx(0.0, abs=1e-20)
    both = vl.run(pred, trials, model)
    d2 = both["determinants"]
    np.testing.assert_allclose(d2["E_a"], 0.0, atol=1e-20)
    np.testing.assert_allclose(d2["inside_band_share"], 1.0)
    assert (d2["E"] > 0).all() and (d2["E_b"] > 0).all()
    assert d2["band"].iloc[0] == "min-max of 2 trials"


def test_constant_offset_gives_c_squared(model):
    """+10 deg on both hip flexions and +2.5 deg on each of the four spine flexions (trunk
    +10 deg): E = (10 deg)^2 * 1 (the lift fraction 0..1) = 100 deg^2 for hip and trunk,
    0 for the rest; inside share 0 against a single trial (no band width)."""
    off = {"hip_flexion_r": 10.0, "hip_flexion_l": 10.0, **{f"spine{k}_flexion": 2.5 for k in (1, 2, 3, 4)}}
    pred, trials = _case(model, offsets_deg=off)
    d = vl.run(pred, {"a": trials["a"]}, model)["determinants"].set_index("determinant")
    for k in vl.DETERMINANTS:
        want = 100.0 if k in ("hip_flexion", "trunk_flexion") else 0.0
        assert d.loc[k, "E"] == pytest.approx(want, rel=1e-10, abs=1e-18), k
    assert d.loc["hip_flexion", "rms"] == pytest.approx(10.0, rel=1e-10)
    assert d.loc["hip_flexion", "inside_band_share"] == 0.0
    kf = vl.run(pred, {"a": trials["a"]}, model)["keyframes"]
    h = kf[kf["determinant"] == "hip_flexion"]
    np.testing.assert_allclose(h["predicted_deg"] - h["trial_mean_deg"], 10.0, atol=1e-9)
    assert list(h["pct"]) == [0, 20, 40, 60, 80, 100]


def test_side_selects_one_leg(model):
    """side r: an offset on the left hip only leaves E(hip) = 0; side mean: (5 deg)^2."""
    pred, trials = _case(model, offsets_deg={"hip_flexion_l": 10.0})
    r = vl.run(pred, {"a": trials["a"]}, model, {"side": "r"})["determinants"].set_index("determinant")
    m = vl.run(pred, {"a": trials["a"]}, model, {"side": "mean"})["determinants"].set_index("determinant")
    assert r.loc["hip_flexion", "E"] == pytest.approx(0.0, abs=1e-18)
    assert m.loc["hip_flexion", "E"] == pytest.approx(25.0, rel=1e-10)


def test_grf_in_body_weights(model):
    """Predicted r + l and measured 'both' carry the same total: RMS difference 0, peak =
    the known maximum of 1 + 0.2 sin^2 over the lift."""
    pred, trials = _case(model)
    out = vl.run(pred, {"a": trials["a"]}, model)
    s = out["summary"].iloc[0]
    assert s["grf_rms_diff_a_bw"] == pytest.approx(0.0, abs=1e-12)
    g = out["grf"]
    np.testing.assert_allclose(g["predicted_bw"], g["measured_bw_a"], atol=1e-12)
    # the lift (0.5..1.5 s, 2 mm ends): 1 + 0.2 sin^2(3 t) reaches 1.2 at t = pi/2 / 3 * 3 = pi/2
    assert s["grf_peak_predicted_bw"] == pytest.approx(1.2, abs=2e-3)
    assert g["pct"].iloc[0] == 0.0 and g["pct"].iloc[-1] == 100.0


def test_failed_prediction_is_reported(model):
    pred, trials = _case(model, success=False)
    out = vl.run(pred, trials, model)
    assert out["determinants"]["status"].str.startswith("prediction not converged").all()
    assert "Maximum_Iterations_Exceeded" in out["summary"]["status"].iloc[0]
    assert np.isfinite(out["determinants"]["E"]).all()  # the last iterate is still compared
    empty = dict(pred, profiles=pred["profiles"].iloc[:0], box=pred["box"].iloc[:0], grf=None)
    out = vl.run(empty, trials, model)
    assert out["determinants"]["E"].isna().all()
    assert out["summary"]["status"].iloc[0].startswith("prediction not converged")
    out = vl.run(dict(empty, summary=_summary(True)), trials, model)
    assert out["summary"]["status"].iloc[0].startswith("no prediction")
    assert np.isnan(out["summary"]["E_sum"].iloc[0])


def test_figures_units_and_labels(model, tmp_path):
    from predyn.io import save_figure

    pred, trials = _case(model)
    figs = vl.run(pred, trials, model)["figures"]
    assert set(figs) == {"determinants", "grf"}
    for name, fig in figs.items():
        for ax in fig.axes:
            assert ax.get_xlabel() == "% lift height"
            assert "(deg)" in ax.get_ylabel() or "(body weights)" in ax.get_ylabel()
        assert fig.legends, f"{name}: a legend outside the axes"
        save_figure(fig, tmp_path / f"{name}.png")
        assert (tmp_path / f"{name}.png").stat().st_size > 1000


def test_tables_have_units(model):
    pred, trials = _case(model)
    out = vl.run(pred, trials, model)
    u = vl.table_units(out["determinants"])
    assert u["E"] == "deg^2" and u["E_a"] == "deg^2" and u["rms"] == "deg"
    assert vl.table_units(out["grf"])["measured_bw_b"] == "BW"


# -- the measured geometry ---------------------------------------------------------------------------
@pytest.fixture(scope="module")
def geometry():
    if not (MILLARD / "stoop1_t169_f620f800.c3d").is_file():
        pytest.skip(f"Millard 2017 stoop data absent under {MILLARD}")
    return vl.millard_lift_geometry(DATA).set_index("trial")


def test_geometry_plausible_and_consistent(geometry):
    """Physical ranges (a floor-level box lifted to about hip height in front of the feet,
    within 0.3-2 s; a normal stance), and the two trials agree: start height within 1 cm
    (the same box resting on the same plate), end height 5 cm, forward distances 6 cm,
    durations 0.2 s, foot distances 3 cm, toe-out 5 deg. The mean row is their mean."""
    g = geometry
    a, b = g.loc["stoop1"], g.loc["stoop2"]
    for r in (a, b):
        assert 0.05 < r["h1_m"] < 0.30 and 0.40 < r["h2_m"] < 1.00 and r["h2_m"] - r["h1_m"] > 0.3
        assert 0.10 < r["d1_m"] < 0.60 and 0.05 < r["d2_m"] < 0.60
        assert abs(r["lateral_hands_start_m"]) < 0.05 and abs(r["lateral_hands_end_m"]) < 0.05
        assert 0.3 < r["T_lift_fingers_s"] < 2.0 and 0.3 < r["T_box_5_95_s"] < 2.0
        assert r["T_box_liftoff_to_end_s"] > r["T_box_5_95_s"]
        assert 0.15 < r["feet_distance_ankle_markers_m"] < 0.50
        assert -10 < r["toe_out_r_deg"] < 30 and -10 < r["toe_out_l_deg"] < 30
        assert r["max_foot_marker_sd_m"] < 0.01  # the feet stand still
        assert abs(r["floor_y_m"]) < 0.03
    tol = {
        "h1_m": 0.01,
        "h2_m": 0.05,
        "d1_m": 0.06,
        "d2_m": 0.05,
        "T_lift_fingers_s": 0.2,
        "feet_distance_ankle_markers_m": 0.03,
        "toe_out_mean_deg": 5.0,
    }
    for k, v in tol.items():
        assert abs(a[k] - b[k]) < v, k
        assert g.loc["mean", k] == pytest.approx(0.5 * (a[k] + b[k]))


def test_geometry_of_the_grip(geometry):
    """The hands hold the box above its centre (its COM, the CSV's pose): the finger
    markers sit 0.10-0.175 m (up to the half height of a 0.35 m box) above it at lift-off
    and at the end in both trials, within 2 cm of each other; the lift task's handle
    height (config/tasks/lifting.yaml, case millard2017_stoop) is their mean plus 0.03 m: the
    model's hand point (the palm) above the knuckles, 0.45 of the hand's length from the
    wrist (Buchholz et al. 1992) less the palm point's 0.051 m."""
    import yaml

    for k in ("stoop1", "stoop2"):
        r = geometry.loc[k]
        assert 0.10 < r["hands_above_box_m"] < 0.175
        assert r["h_hands_liftoff_m"] - r["h1_m"] == pytest.approx(r["hands_above_box_m"], abs=0.02)
        assert r["h_hands_end_m"] - r["h2_m"] == pytest.approx(r["hands_above_box_m"], abs=0.02)
    assert abs(geometry.loc["stoop1", "hands_above_box_m"] - geometry.loc["stoop2", "hands_above_box_m"]) < 0.02
    task = yaml.safe_load((Path(__file__).resolve().parents[1] / "config" / "tasks" / "lifting.yaml").read_text())
    case = next(c for c in task["cases"] if c["name"] == "millard2017_stoop")
    m = geometry.loc["mean"]
    assert case["box"]["handle_height_m"] == pytest.approx(m["hands_above_box_m"] + 0.03, abs=0.002)
    assert case["box"]["start"]["height_m"] == pytest.approx(m["h1_m"], abs=0.002)
    assert case["box"]["end"]["height_m"] == pytest.approx(m["h2_m"], abs=0.002)


def test_geometry_lift_window_matches_the_mocap_stage(geometry):
    """T_lift_fingers_s is the mocap stage's lift window (finger markers, 8 Hz, 5-95 %); its
    processed cycles (if the mocap rules have run here) carry the same window."""
    from predyn.io import read_table

    for trial in ("stoop1", "stoop2"):
        p = REPO / "results" / "mocap" / trial / "cycles.parquet"
        if not p.is_file():
            pytest.skip(f"{p} absent (run the mocap rules)")
        c, _, _ = read_table(p)
        assert geometry.loc[trial, "t_lift_fingers_start_s"] == pytest.approx(c["t_start"].iloc[0], abs=1e-6)
        assert geometry.loc[trial, "t_lift_fingers_end_s"] == pytest.approx(c["t_end"].iloc[0], abs=1e-6)


def test_geometry_cli(geometry, capsys):
    assert vl.main(["geometry", str(DATA)]) == 0
    out = capsys.readouterr().out
    assert "h1_m" in out and "stoop2" in out and "mean" in out


def test_box_csv_reader(tmp_path):
    p = tmp_path / "x_15kgBox_2D.csv"
    p.write_text("12.4,0.3,0.1,0.0\n12.42,0.3,0.2,0.0\n12.44,0.3,0.3,0.0\n")
    b = vl.read_box_csv(p)
    np.testing.assert_allclose(b["time"], [0.0, 0.02, 0.04], atol=1e-12)
    np.testing.assert_allclose(b["y"], [0.1, 0.2, 0.3])
    p.write_text("12.4,0.3,0.1\n")
    with pytest.raises(InputError, match="4 columns"):
        vl.read_box_csv(p)


# -- the optional config section validate.lifting (workflow/schemas/validate.schema.yaml) --
def _validate_section(section):
    """Validate a `validate:` section as the workflow does (snakemake.utils.validate,
    which also fills the schema's defaults)."""
    from snakemake.utils import validate

    section = dict(section)
    validate(section, str(REPO / "workflow" / "schemas" / "validate.schema.yaml"))
    return section


LIFTING_SECTION = {"cases": ["millard2017_stoop"], "trials": ["stoop1", "stoop2"], "side": "r", "n_points": 51,
                   "key_frames_pct": [0, 50, 100], "rest_tol_m": 0.003, "gravity": 9.81}


def test_validate_lifting_config_validates():
    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    out = _validate_section({**config["validate"], "lifting": LIFTING_SECTION})
    assert out["lifting"] == LIFTING_SECTION  # no defaults added to the section
    # every setting the stage reads has a schema entry (and nothing else)
    schema = yaml.safe_load((REPO / "workflow" / "schemas" / "validate.schema.yaml").read_text())
    assert set(schema["properties"]["lifting"]["properties"]) == set(vl.DEFAULTS) | {"cases", "trials"}
    assert vl.settings(LIFTING_SECTION)["side"] == "r"


@pytest.mark.parametrize("bad", [{"side": "left"}, {"n_points": 50.5}, {"n_points": 1}, {"rest_tol_m": 0},
                                 {"cases": []}, {"cases": "millard2017_stoop"}, {"trials": ["stoop 1"]},
                                 {"key_frames_pct": [0, 120]}, {"gravity": "9.81"}, {"sides": "r"}])
def test_validate_lifting_config_rejects_wrong_types(bad):
    from snakemake.exceptions import WorkflowError

    with pytest.raises(WorkflowError):
        _validate_section({"lifting": {**LIFTING_SECTION, **bad}})


def test_validate_walking_config_validates():
    from snakemake.exceptions import WorkflowError
    from predyn.validate import walking_stage

    section = {"trial": "subject01_walk1", "speed_group": "Free", "speed_groups": {"speed_1.4": "Fast"},
               "full_stride_cases": ["stride"], "schwartz_z": 1.0, "band_z": 1.96, "min_cycles_band": 3,
               "min_plate_fraction": 0.9, "n_points": 101, "key_frames_pct": [0, 20, 40, 60, 80, 100]}
    assert _validate_section({"walking": section})["walking"] == section
    schema = yaml.safe_load((REPO / "workflow" / "schemas" / "validate.schema.yaml").read_text())
    keys = set(schema["properties"]["walking"]["properties"])
    assert set(walking_stage.DEFAULTS) <= keys
    for bad in ({"speed_group": "free"}, {"speed_groups": {"step": "Medium"}}, {"min_plate_fraction": 1.5}):
        with pytest.raises(WorkflowError):
            _validate_section({"walking": {**section, **bad}})
