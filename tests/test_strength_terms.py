"""The strength_limits term (predyn.predict.strength_terms) on the whole-body model.

Oracles are independent of the code under test: the logistic-peak surface and the
percentile factor are written out here in numpy/scipy, the torques come from the model's
inverse dynamics evaluated numerically, and the fits table is hand-made.
"""

from pathlib import Path

import casadi as ca
import numpy as np
import pandas as pd
import pytest
from scipy.stats import norm

from predyn.dynamics import make_dynamics
from predyn.errors import InputError
from predyn.model import load_model
from predyn.predict.evaluation import Body, NodeData, Parameters
from predyn.predict.catalogue import TERMS, term_from_spec, term_schema
from predyn.predict.term_base import TermContext

ROOT = Path(__file__).resolve().parents[1]
DEG = np.pi / 180

# hand-made surfaces (peak form): strength falls with concentric velocity (e, h < 0)
PARAMS = {
    ("hip", "flexion"): dict(a=40.0, b=120.0, c=0.6, d=0.5, e=-30.0, f=0.5, g=1.2, h=-20.0),
    ("hip", "extension"): dict(a=60.0, b=200.0, c=1.2, d=0.6, e=-50.0, f=0.8, g=1.5, h=-40.0),
    ("knee", "flexion"): dict(a=30.0, b=90.0, c=0.5, d=0.4, e=-25.0, f=0.3, g=1.0, h=-15.0),
    ("knee", "extension"): dict(a=50.0, b=220.0, c=1.1, d=0.5, e=-60.0, f=0.6, g=1.4, h=-50.0),
    ("ankle", "flexion"): dict(a=10.0, b=40.0, c=-0.1, d=0.3, e=-8.0, f=0.2, g=0.9, h=-5.0),
    ("ankle", "extension"): dict(a=40.0, b=150.0, c=0.2, d=0.4, e=-30.0, f=0.4, g=1.1, h=-25.0),
}
DOMAIN = {"hip": (-10.0, 90.0), "knee": (0.0, 100.0), "ankle": (-30.0, 20.0)}  # deg
VMAX = 300 * DEG
CV = {"hip": 0.22, "knee": 0.25, "ankle": 0.3}
DOFS = ["hip_flexion_r", "knee_flexion_r", "ankle_dorsiflexion_r", "hip_flexion_l", "knee_flexion_l", "ankle_dorsiflexion_l"]
JOINT_OF = {d: d.split("_")[0] for d in DOFS}
REGION_OF = {"hip": "general", "knee": "knee", "ankle": "ankle"}


def fits_frame(**overrides):
    rows = []
    for (joint, direction), p in PARAMS.items():
        for form, default in (("peak", True), ("sigmoid", False)):
            rows.append({"model": "logistic", "form": form, "default": default, "source": "anderson2007", "joint": joint,
                         "direction": direction, "sex": "male", "age_group": "18-25", **p,
                         "angle_min": DOMAIN[joint][0] * DEG, "angle_max": DOMAIN[joint][1] * DEG, "velocity_max": VMAX,
                         "cv": CV[joint], "representable": True, "positive_over_range": True, "note": ""})
        # another person's row: must not be selected
        rows.append(dict(rows[-2], sex="female", a=1.0))
    df = pd.DataFrame(rows)
    for k, v in overrides.items():
        df[k] = v
    return df


def surface_np(p, x, y):
    """Independent logistic-peak oracle: a + 4 b u(1-u) + e v + 4 h u(1-u) v."""
    u = 1.0 / (1.0 + np.exp(-(x - p["c"]) / p["d"]))
    bell = 4.0 * u * (1.0 - u)
    v = 1.0 / (1.0 + np.exp(-(y - p["f"]) / p["g"]))
    return p["a"] + p["b"] * bell + p["e"] * v + p["h"] * bell * v


def strength_oracle(joint, direction, q, qd, percentile):
    lo, hi = (DOMAIN[joint][0] * DEG, DOMAIN[joint][1] * DEG)
    x = np.clip(q, lo, hi)
    y = np.clip(qd if direction == "flexion" else -qd, -VMAX, VMAX)
    return (1.0 + norm.ppf(percentile / 100.0) * CV[joint]) * surface_np(PARAMS[(joint, direction)], x, y)


def peak_oracle(joint, direction, percentile):
    lo, hi = (DOMAIN[joint][0] * DEG, DOMAIN[joint][1] * DEG)
    X, Y = np.meshgrid(np.linspace(lo, hi, 801), np.linspace(-VMAX, VMAX, 801))
    return (1.0 + norm.ppf(percentile / 100.0) * CV[joint]) * surface_np(PARAMS[(joint, direction)], X, Y).max()


@pytest.fixture(scope="module")
def setup():
    model = load_model(ROOT / "config/models/wholebody.yaml")
    dyn = make_dynamics(model)
    names = model.dof_names
    active = [names.index(n) for n in ("pelvis_ty", "hip_flexion_r", "knee_flexion_r", "ankle_dorsiflexion_r",
                                       "hip_flexion_l", "knee_flexion_l", "ankle_dorsiflexion_l", "spine1_flexion")]
    return model, dyn, active


def build(setup, tmp_path, spec_extra=None, fits=None, write=True):
    model, dyn, active = setup
    fits_path = tmp_path / "results/strength/fits.parquet"
    if write:
        fits_path.parent.mkdir(parents=True, exist_ok=True)
        (fits if fits is not None else fits_frame()).to_parquet(fits_path)
    params = Parameters()
    body = Body(model, dyn, active, model.neutral, params)
    act = [model.dof_names[i] for i in body.actuated]
    ctx = TermContext(model, body, params, {"root": str(tmp_path)}, "config/tasks/lifting.yaml", act)
    spec = {"type": "strength_limits", "mode": "path", "surfaces": "results/strength/fits.parquet", "percentile": 50,
            **(spec_extra or {})}
    term = term_from_spec(spec, ctx)
    return term, body, params


def state(setup):
    """A numeric node state: y = [q_a, qd_a, qdd_a] (some angles outside the fitted domains)."""
    model, _, active = setup
    names = [model.dof_names[i] for i in active]
    q = {"pelvis_ty": 0.85, "hip_flexion_r": 70 * DEG, "knee_flexion_r": 120 * DEG, "ankle_dorsiflexion_r": 15 * DEG,
         "hip_flexion_l": -5 * DEG, "knee_flexion_l": 40 * DEG, "ankle_dorsiflexion_l": -35 * DEG, "spine1_flexion": 10 * DEG}
    qd = {"hip_flexion_r": 1.5, "knee_flexion_r": -2.0, "ankle_dorsiflexion_r": 0.7, "hip_flexion_l": -0.4,
          "knee_flexion_l": 6.5, "ankle_dorsiflexion_l": -1.0}
    qdd = {n: 0.3 * (k + 1) for k, n in enumerate(names)}
    return (np.array([q[n] for n in names]), np.array([qd.get(n, 0.0) for n in names]),
            np.array([qdd[n] for n in names]))


def evaluate(term, body, params, y_num, values=None):
    na = len(body.active)
    y = ca.SX.sym("y", 3 * na)
    p = ca.SX.sym("p", params.size)
    node = NodeData(body, y, p)
    g, lo, hi, sc = term.rows([node])
    f = ca.Function("rows", [y, p], [g])
    return np.asarray(f(y_num, params.pack(values))).ravel(), lo, hi, sc


def full_state(setup, qa, qda, qdda):
    model, dyn, active = setup
    q, qd, qdd = model.neutral.copy(), np.zeros(model.ndof), np.zeros(model.ndof)
    q[active], qd[active], qdd[active] = qa, qda, qdda
    tau = np.asarray(dyn.inverse_dynamics(q, qd, qdd)).ravel()
    return q, qd, tau


def test_registered_and_in_schema():
    from predyn.predict.strength_terms import StrengthLimits

    assert TERMS["strength_limits"] is StrengthLimits
    schema = term_schema()
    assert "strength_limits" in schema["properties"]["type"]["enum"]
    props = next(v["then"]["properties"] for v in schema["allOf"] if v["if"]["properties"]["type"]["const"] == "strength_limits")
    assert {"surfaces", "percentile"} <= set(props) and props["mode"] == {"enum": ["path"]}


def test_mapping_covers_the_claimed_dofs(setup, tmp_path):
    from predyn.predict.strength_terms import JOINT_REGIONS, SURFACE_JOINTS, capacity_parameter

    assert SURFACE_JOINTS == JOINT_OF
    term, body, params = build(setup, tmp_path)
    names = setup[0].dof_names
    assert [d.dof for d in term.dofs] == [n for n in names if n in DOFS]  # model order
    assert term.row_names() == [f"{d.dof}:{k}" for d in term.dofs for k in ("flexion", "extension")]
    assert len(term.row_names()) == 12
    for d in term.dofs:
        assert d.region == JOINT_REGIONS[d.joint] == REGION_OF[d.joint]
        assert d.sign == 1.0 and d.zero == 0.0  # wholebody.yaml anatomical: sign +1, q = 0 anatomical zero
    declared = [e[0] for e in params.entries]
    assert declared == [capacity_parameter(r) for r in ("general", "knee", "ankle")]
    assert all(np.all(e[2] == 1.0) and e[3] == "1" for e in params.entries)


@pytest.mark.parametrize("percentile", [5, 50, 95])
def test_rows_equal_numpy_surfaces(setup, tmp_path, percentile):
    term, body, params = build(setup, tmp_path, {"percentile": percentile})
    qa, qda, qdda = state(setup)
    g, lo, hi, sc = evaluate(term, body, params, np.r_[qa, qda, qdda])
    q, qd, tau = full_state(setup, qa, qda, qdda)
    names = setup[0].dof_names
    want, want_sc = [], []
    for dof in [d.dof for d in term.dofs]:
        i, joint = names.index(dof), JOINT_OF[dof]
        sf = strength_oracle(joint, "flexion", q[i], qd[i], percentile)
        se = strength_oracle(joint, "extension", q[i], qd[i], percentile)
        pf, pe = peak_oracle(joint, "flexion", percentile), peak_oracle(joint, "extension", percentile)
        want += [(sf - tau[i]) / pf, (tau[i] + se) / pe]
        want_sc += [pf, pe]
    np.testing.assert_allclose(sc, want_sc, rtol=1e-4)  # grid max vs exact extrema
    np.testing.assert_allclose(g * sc, np.array(want) * np.array(want_sc), rtol=1e-9, atol=1e-9)
    assert np.all(lo == 0) and np.all(np.isinf(hi))
    assert np.all(np.abs(g) < 20)  # O(1) rows


def implied_bounds(term, body, params, setup, values=None, percentile=None):
    """(upper, lower) torque bounds [N m] per DOF implied by the rows at the test state."""
    qa, qda, qdda = state(setup)
    g, _, _, sc = evaluate(term, body, params, np.r_[qa, qda, qdda], values)
    _, _, tau = full_state(setup, qa, qda, qdda)
    m = g * sc
    idx = [d.index for d in term.dofs]
    return m[0::2] + tau[idx], -(m[1::2] - tau[idx])  # S_flex c, -S_ext c


def test_capacity_scales_the_bounds_per_region(setup, tmp_path):
    term, body, params = build(setup, tmp_path)
    up1, lo1 = implied_bounds(term, body, params, setup)
    assert np.all(up1 > 0) and np.all(lo1 < 0)
    half = {f"strength_capacity:{r}": 0.5 for r in ("general", "knee", "ankle")}
    up, lo = implied_bounds(term, body, params, setup, half)
    np.testing.assert_allclose(up, 0.5 * up1, rtol=1e-12)
    np.testing.assert_allclose(lo, 0.5 * lo1, rtol=1e-12)
    # one region only: the knees change, hips and ankles do not
    up, lo = implied_bounds(term, body, params, setup, {"strength_capacity:knee": 0.5})
    knee = np.array(["knee" in d.dof for d in term.dofs])
    np.testing.assert_allclose(up[knee], 0.5 * up1[knee], rtol=1e-12)
    np.testing.assert_allclose(up[~knee], up1[~knee], rtol=1e-12)


def test_percentiles_are_ordered(setup, tmp_path):
    bounds = {}
    for p in (5, 50, 95):
        term, body, params = build(setup, tmp_path, {"percentile": p})
        bounds[p] = implied_bounds(term, body, params, setup)
    assert np.all(bounds[5][0] < bounds[50][0]) and np.all(bounds[50][0] < bounds[95][0])
    assert np.all(bounds[5][1] > bounds[50][1]) and np.all(bounds[50][1] > bounds[95][1])


def test_outside_the_domain_is_clipped(setup, tmp_path):
    term, *_ = build(setup, tmp_path)
    knee = next(d for d in term.dofs if d.dof == "knee_flexion_r")
    at_edge = knee.strengths(100 * DEG, VMAX)
    beyond = knee.strengths(130 * DEG, 2 * VMAX)
    np.testing.assert_allclose(beyond, at_edge, rtol=1e-14)
    # symbolic and numeric evaluation agree
    x = ca.SX.sym("x")
    f = ca.Function("s", [x], [ca.vertcat(*knee.strengths(x, 0.5))])
    np.testing.assert_allclose(np.asarray(f(130 * DEG)).ravel(), knee.strengths(130 * DEG, 0.5), rtol=1e-12)


def test_dofs_subset_and_region_override(setup, tmp_path):
    term, _, params = build(setup, tmp_path, {"dofs": ["knee_*"], "regions": {"knee": "legs"}})
    assert term.row_names() == ["knee_flexion_r:flexion", "knee_flexion_r:extension",
                                "knee_flexion_l:flexion", "knee_flexion_l:extension"]
    assert [e[0] for e in params.entries] == ["strength_capacity:legs"]


def test_missing_surface_file_names_file_and_field(setup, tmp_path):
    with pytest.raises(InputError) as err:
        build(setup, tmp_path, write=False)
    msg = str(err.value)
    assert err.value.field == "surfaces" and "config/tasks/lifting.yaml" in msg
    assert str(tmp_path / "results/strength/fits.parquet") in msg


def test_unusable_or_ambiguous_rows_are_input_errors(setup, tmp_path):
    bad = fits_frame()
    bad.loc[(bad.joint == "knee") & (bad.direction == "extension"), "positive_over_range"] = False
    with pytest.raises(InputError, match="joint=knee, direction=extension: positive_over_range"):
        build(setup, tmp_path, fits=bad)
    dup = fits_frame()
    dup = pd.concat([dup, dup[(dup.joint == "hip") & dup["default"]].iloc[:1]], ignore_index=True)
    with pytest.raises(InputError, match="joint=hip"):
        build(setup, tmp_path, fits=dup)
    with pytest.raises(InputError, match="exactly one"):
        build(setup, tmp_path, {"age_group": "55-65"})


def test_intensity_is_torque_over_fresh_strength(setup, tmp_path):
    term, body, params = build(setup, tmp_path, {"percentile": 25})
    qa, qda, qdda = state(setup)
    q, qd, tau = full_state(setup, qa, qda, qdda)
    names = setup[0].dof_names
    got = term.intensity(q[None], qd[None], tau[None])
    assert set(got) == {"general", "knee", "ankle"}
    for region, joint in (("general", "hip"), ("knee", "knee"), ("ankle", "ankle")):
        want = 0.0
        for side in "rl":
            i = names.index(next(d for d in DOFS if d.startswith(joint) and d.endswith(side)))
            s = strength_oracle(joint, "flexion" if tau[i] >= 0 else "extension", q[i], qd[i], 25)
            want = max(want, abs(tau[i]) / s)
        np.testing.assert_allclose(got[region], [want], rtol=1e-10)
    # a region is within its rows exactly when its intensity is at most its capacity
    cap = {f"strength_capacity:{r}": float(got[r][0]) * 1.001 for r in got}
    g, *_ = evaluate(term, body, params, np.r_[qa, qda, qdda], cap)
    assert np.all(g >= -1e-12)
    cap = {f"strength_capacity:{r}": float(got[r][0]) * 0.999 for r in got}
    g, *_ = evaluate(term, body, params, np.r_[qa, qda, qdda], cap)
    assert (g < 0).sum() == 3  # one binding row per region


# -- strength_effort: the effort normalised by the surfaces ----------------------------------
def build_effort(setup, tmp_path, limits=None, spec_extra=None):
    model, dyn, active = setup
    fits_path = tmp_path / "results/strength/fits.parquet"
    fits_path.parent.mkdir(parents=True, exist_ok=True)
    fits_frame().to_parquet(fits_path)
    params = Parameters()
    body = Body(model, dyn, active, model.neutral, params)
    act = [model.dof_names[i] for i in body.actuated]
    lim = np.linspace(50.0, 250.0, len(act)) if limits is None else limits
    ctx = TermContext(model, body, params, {"root": str(tmp_path)}, "config/tasks/walking.yaml", act, lim)
    spec = {"type": "strength_effort", "mode": "cost", "surfaces": "results/strength/fits.parquet", "percentile": 30,
            **(spec_extra or {})}
    return term_from_spec(spec, ctx), body, params, act, lim


def effort_integrand(term, body, params, y_num, values=None):
    """sum ((value / normaliser)^2) at a numeric node, and the per-DOF ratios."""
    na = len(body.active)
    y = ca.SX.sym("y", 3 * na)
    p = ca.SX.sym("p", params.size)
    r = term.value([NodeData(body, y, p)]) / term.normaliser()
    ratios = np.asarray(ca.Function("r", [y, p], [r])(y_num, params.pack(values))).ravel()
    return ratios


def test_strength_effort_is_torque_over_strength(setup, tmp_path):
    term, body, params, act, lim = build_effort(setup, tmp_path)
    qa, qda, qdda = state(setup)
    q, qd, tau = full_state(setup, qa, qda, qdda)
    ratios = effort_integrand(term, body, params, np.concatenate([qa, qda, qdda]))
    model = setup[0]
    for k, name in enumerate(act):
        i = model.dof_names.index(name)
        if name in JOINT_OF:
            joint = JOINT_OF[name]
            # the torque's own surface, blended over the switch's 1 N m (anatomical sign +1)
            w = 0.5 * (1.0 + np.tanh(tau[i] / 1.0))
            S = w * strength_oracle(joint, "flexion", q[i], qd[i], 30) + (1 - w) * strength_oracle(joint, "extension", q[i], qd[i], 30)
            assert ratios[k] == pytest.approx(tau[i] / S, rel=1e-9), name
        else:
            assert ratios[k] == pytest.approx(tau[i] / lim[k], rel=1e-9), name


def test_strength_effort_capacity_and_switch(setup, tmp_path):
    """Halving a region's capacity doubles that region's ratios only; at tau = 0 the
    strength is the mean of the two surfaces (the smooth switch's midpoint)."""
    term, body, params, act, lim = build_effort(setup, tmp_path)
    qa, qda, qdda = state(setup)
    y = np.concatenate([qa, qda, qdda])
    base = effort_integrand(term, body, params, y)
    half = effort_integrand(term, body, params, y, {"strength_capacity:knee": 0.5})
    for k, name in enumerate(act):
        factor = 2.0 if name.startswith("knee_flexion") else 1.0
        assert half[k] == pytest.approx(factor * base[k], rel=1e-9), name
    model = setup[0]
    d = next(x for x in term.dofs if x.dof == "knee_flexion_l")
    q0, qd0 = 40 * DEG, 0.5
    S0 = float(term.strength(d, q0, qd0, 0.0))
    mean = 0.5 * (strength_oracle("knee", "flexion", q0, qd0, 30) + strength_oracle("knee", "extension", q0, qd0, 30))
    assert S0 == pytest.approx(mean, rel=1e-9)
    assert model.dof_names.index("knee_flexion_l") == d.index


def test_strength_effort_needs_torque_limits(setup, tmp_path):
    model, dyn, active = setup
    (tmp_path / "results/strength").mkdir(parents=True)
    fits_frame().to_parquet(tmp_path / "results/strength/fits.parquet")
    params = Parameters()
    body = Body(model, dyn, active, model.neutral, params)
    ctx = TermContext(model, body, params, {"root": str(tmp_path)}, "config/tasks/walking.yaml",
                      [model.dof_names[i] for i in body.actuated])
    with pytest.raises(InputError, match="torque_limits_Nm"):
        term_from_spec({"type": "strength_effort", "mode": "cost", "surfaces": "results/strength/fits.parquet"}, ctx)
