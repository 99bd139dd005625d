"""The strength stage end to end: fits of the published surfaces, the fits table, atomic output."""

import copy
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
import yaml

from predyn.errors import InputError
from predyn.io import config_hash, read_table, write_table
from predyn.strength import figures, output, stage

REPO = Path(__file__).resolve().parents[1]
CFG = yaml.safe_load((REPO / "config" / "config.yaml").read_text())["strength"]
TABLE = REPO / CFG["anderson2007"]["table"]
EXAMPLE = REPO / CFG["dynamometer_tables"][0]["path"]


@pytest.fixture(scope="module")
def anderson_fits():
    """Logistic fits (both readings) to all 36 published surfaces, without Anderson refits."""
    cfg = copy.deepcopy(CFG)
    cfg["fit"]["anderson_model"] = False
    cfg["dynamometer_tables"] = []
    anderson, _ = stage.read_inputs(cfg, TABLE)
    fits, _ = stage.run(cfg, anderson)
    return fits


@pytest.mark.slow
def test_every_published_surface_is_fitted(anderson_fits):
    assert len(anderson_fits) == 36 * 2
    assert set(anderson_fits["form"]) == {"sigmoid", "peak"}
    assert anderson_fits["success"].all()


@pytest.mark.slow
def test_done_when_r2_and_positivity(anderson_fits):
    thr = CFG["fit"]["r2_threshold"]
    # the peak reading represents every published surface
    peak = anderson_fits[anderson_fits.form == "peak"]
    assert (peak.r2 >= thr).all(), peak.loc[peak.r2 < thr, ["joint", "direction", "sex", "age_group", "r2"]]
    # the sigmoid reading (FORMULATION §11) fails only where the angle curve peaks inside the range,
    # and says so; most surfaces it does represent
    sig = anderson_fits[anderson_fits.form == "sigmoid"]
    failed = sig[sig.r2 < thr]
    assert failed["note"].str.contains("peaks inside the range").all()
    assert (~failed["representable"]).all() and sig.loc[sig.r2 >= thr, "representable"].all()
    assert len(failed) <= 6 and (sig.r2 >= thr).sum() >= 30
    # no fitted surface crosses zero over the declared range x +-velocity range
    assert anderson_fits["positive_over_range"].all()
    assert (anderson_fits["min_torque"] > 0).all()


@pytest.mark.slow
def test_percentile_cv_comes_from_anderson_sds(anderson_fits):
    assert (anderson_fits["cv_source"] == "anderson2007_sd_c1").all()
    row = anderson_fits[(anderson_fits.joint == "knee") & (anderson_fits.direction == "extension")
                        & (anderson_fits.sex == "male") & (anderson_fits.age_group == "18-25")].iloc[0]
    assert row["cv"] == pytest.approx(0.040 / 0.163)


def small_cfg():
    cfg = copy.deepcopy(CFG)
    cfg["anderson2007"]["sexes"] = ["male"]
    cfg["anderson2007"]["age_groups"] = ["18-25"]
    cfg["joints"] = {"knee": cfg["joints"]["knee"]}
    return cfg


def test_fits_table_contract_units_and_figures(tmp_path):
    cfg = small_cfg()
    anderson, tables = stage.read_inputs(cfg, TABLE, [EXAMPLE])
    fits, surfaces = stage.run(cfg, anderson, tables)
    assert len(surfaces) == 2 + 4  # knee ext/flex from Anderson + 4 groups of the example
    assert len(fits) == 6 * 3 and set(fits["model"]) == {"logistic", "anderson2007"}
    assert set(fits["source"]) == {"anderson2007", "example_synthetic"}
    path = tmp_path / "fits.parquet"
    write_table(path, output.fits_frame(fits), output.units(), {"config_hash": config_hash(cfg)},
                schema=output.contract())
    df, units, meta = read_table(path)
    assert units["a"] == units["b"] == units["e"] == units["h"] == "N m"
    assert units["c"] == units["d"] == "rad" and units["f"] == units["g"] == "rad/s"
    assert units["rmse"] == "N m" and units["c4"] == "rad/s" and units["model"] == ""
    assert pq.read_schema(path).field("a").metadata[b"unit"] == b"N m"
    assert meta["predyn.table"] == output.TABLE_NAME
    assert [c["name"] for c in output.contract()["columns"]] == list(df.columns)
    for col in ("model", "joint", "direction", "sex", "age_group", "source", *"abcdefgh", "r2", "rmse", "n_points"):
        assert col in df.columns
    logi = df[df.model == "logistic"]
    assert logi[list("abcdefgh")].notna().all().all() and df.loc[df.model == "anderson2007", "a"].isna().all()
    assert df.loc[df.model == "anderson2007", "c1"].notna().all()
    assert df.loc[df.model == "anderson2007", "form"].isna().all()
    # the example table: the peak reading fits it well too
    ex = df[(df.source == "example_synthetic") & (df.form == "peak")]
    assert (ex.r2 > 0.95).all()
    # one figure per surface, one panel per fit
    fig = figures.surface_figure(surfaces[0], stage.reference_body(cfg))
    assert len(fig.axes) == 3
    names = {figures.figure_name(s) for s in surfaces}
    assert len(names) == 6 and "anderson2007__knee_extension_male_18-25.png" in names
    assert figures.figure_name(replace_age(surfaces[0], ">65")).endswith("_over65.png")


def replace_age(surface, age):
    return stage.SurfaceData(surface.source, surface.joint, surface.direction, surface.sex, age,
                             surface.points, surface.joint_range, surface.cv, surface.cv_source)


def test_bad_table_stops_the_stage(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text(EXAMPLE.read_text().replace("knee,extension,male,50,0,", "knee,extension,male,150,0,", 1))
    cfg = small_cfg()
    with pytest.raises(InputError) as exc:
        stage.read_inputs(cfg, TABLE, [bad])
    assert str(bad) in str(exc.value) and "column 'angle'" in str(exc.value) and "row 6" in str(exc.value)


def test_protocol_grid():
    jr = stage.JointRange((0.0, np.deg2rad(100)), np.deg2rad(300))
    ang, vel = stage.protocol_grid(jr, {"angle_step_deg": 10, "velocities_deg_s": [0, 30, 300]})
    np.testing.assert_allclose(np.rad2deg(ang), np.arange(0, 101, 10), atol=1e-12)
    np.testing.assert_allclose(np.rad2deg(vel), [-300, -30, 0, 30, 300], atol=1e-12)


def test_fit_surface_passes_n_starts_to_anderson(monkeypatch):
    """strength.fit.n_starts reaches fit_anderson as well as fit_logistic."""
    from types import SimpleNamespace

    from predyn.strength import fitting

    seen = {}
    monkeypatch.setattr(fitting, "fit_logistic", lambda *a, **k: seen.setdefault("logistic", k["n_starts"]))
    monkeypatch.setattr(fitting, "fit_anderson", lambda *a, **k: seen.setdefault("anderson", k.get("n_starts")))
    import pandas as pd

    pts = pd.DataFrame({"angle": [0.0, 1.0], "velocity": [0.0, 0.0], "torque": [1.0, 2.0]})
    surface = SimpleNamespace(points=pts, joint_range=SimpleNamespace(angle_range=(0.0, 1.0), velocity_max=5.0))
    stage.fit_surface(surface, {"fit": {"angle_shapes": ["sigmoid"], "n_starts": 3, "anderson_model": True}}, None)
    assert seen == {"logistic": 3, "anderson": 3}


def test_peak_fits_are_identifiable_in_the_corner_parametrisation():
    """Issue 9 sec. 4: the hip-extension peak fit had a = -735 +- 513 N m (a..h correlated at
    |r| = 1); in the fitted parametrisation (corner torques, c, d, f, g) the corner torques
    are known to a few N m and no two parameters correlate at |r| >= 0.95; positivity is
    reported over the extended domain too."""
    import yaml

    from predyn.strength import stage

    cfg = yaml.safe_load(open(REPO / "config" / "config.yaml"))["strength"]
    cfg = {**cfg, "fit": {**cfg["fit"], "anderson_model": False}}
    table, _ = stage.read_inputs({**cfg, "dynamometer_tables": []}, REPO / cfg["anderson2007"]["table"])
    surf = next(
        s for s in stage.anderson_surfaces(table, cfg)
        if (s.joint, s.direction, s.sex, s.age_group) == ("hip", "extension", "male", "18-25")
    )
    stage.fit_surface(surf, cfg, stage.reference_body(cfg))
    rows = {r["form"]: r for r in stage.fit_rows(surf, cfg, stage.reference_body(cfg))}
    peak = rows["peak"]
    assert peak["default"] and not rows["sigmoid"]["default"]
    assert peak["r2"] > 0.985
    assert peak["max_abs_correlation"] > 0.999  # a..h: not identifiable
    assert peak["max_abs_correlation_identifiable"] < 0.95
    for n in ("z_lo_lo", "z_hi_lo", "z_lo_hi", "z_hi_hi"):
        assert peak[f"{n}_se"] < 0.15 * abs(peak[n]), n  # a: 513 N m on 735
    assert peak["min_torque_extended"] <= peak["min_torque"]
    assert isinstance(peak["positive_over_extended"], bool)
