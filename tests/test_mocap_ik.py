"""Optimization-based IK (predyn.mocap.ik): exact Jacobian, the two solvers, recovery of a
known motion from predyn's synthetic trial, and bad input.

Tolerances:
- Jacobian vs central finite differences (step 1e-6 rad / m): 1e-6 absolute on entries of
  order 1 (the FD truncation error is ~h^2 = 1e-12 times third derivatives of O(1), rounding
  ~eps/h = 1e-10 on residuals of O(1)); the exact Jacobian must agree far better than a
  forward-difference one would (1e-6 relative).
- ipopt vs trf on one frame: the same least-squares minimum to 1e-6 rad (both converge to
  tol 1e-10 on the objective's first-order conditions).
- synthetic recovery: 1 deg RMS per determinant DOF (the issue's criterion) with 1.5 mm
  marker noise, after the 8 Hz filter and subject scaling from the static trial.
"""

from __future__ import annotations

import numpy as np
import pytest

from predyn.errors import InputError
from predyn.mocap.ik import IKSolver, ik_unknowns, ik_variables, marker_model, rigid_fit
from predyn.mocap.markerset import markerset_from_dict
from predyn.mocap.synthetic import (
    marker_trajectories,
    subject_model_dict,
    synthetic_config,
    synthetic_markerset,
    walk_motion,
)
from predyn.model import model_from_dict

IK = {
    "freeze": [
        "wrist_flexion_r",
        "wrist_deviation_r",
        "wrist_flexion_l",
        "wrist_deviation_l",
        "neck_upper_flexion",
        "neck_upper_bending",
        "toe_flexion_r",
        "toe_flexion_l",
        "clavicle_elevation_r",
        "clavicle_protraction_r",
        "clavicle_elevation_l",
        "clavicle_protraction_l",
    ],
    "couple": [[f"spine{k}_{a}" for k in (1, 2, 3, 4)] for a in ("flexion", "bending", "rotation")],
}


@pytest.fixture(scope="module")
def subject():
    model = model_from_dict(subject_model_dict())
    ms = markerset_from_dict(synthetic_markerset(model))
    mm = marker_model(model, ms)
    groups, lo, hi = ik_variables(model, IK["freeze"], IK["couple"])
    return model, ms, mm, groups, lo, hi


@pytest.fixture(scope="module")
def walk(subject):
    model, ms, *_ = subject
    t, q = walk_motion(model)
    return t, q, marker_trajectories(model, ms, q)


def test_jacobian_matches_finite_differences(subject, walk, rng):
    model, ms, mm, groups, lo, hi = subject
    t, q, mk = walk
    solver = IKSolver(mm, groups, method="trf")
    k = 37
    targets = np.stack([mk[n][k] for n in mm.names]) + rng.normal(0, 0.01, (mm.n, 3))
    targets[3] = np.nan  # a missing marker contributes nothing
    q0 = q[k] + solver.basis @ rng.normal(0, 0.05, solver.n_variables)
    r, jac = solver.jacobian(q0, targets, smoothness=1e-3)
    fun, x0 = solver.residual_function(q0, targets, smoothness=1e-3)
    assert np.allclose(fun(x0), r)
    h = 1e-6
    fd = np.empty_like(jac)
    for i in range(len(x0)):
        e = np.zeros_like(x0)
        e[i] = h
        fd[:, i] = (fun(x0 + e) - fun(x0 - e)) / (2 * h)
    assert np.abs(jac - fd).max() < 1e-6
    assert np.all(jac[9:12] == 0.0)  # rows of the missing marker
    assert jac.shape == (3 * mm.n + solver.n_variables, solver.n_variables)


def test_ipopt_and_trf_reach_the_same_minimum(subject, walk, rng):
    model, ms, mm, groups, lo, hi = subject
    t, q, mk = walk
    k = 60
    targets = np.stack([mk[n][k] for n in mm.names]) + rng.normal(0, 0.002, (mm.n, 3))
    n_var = len(groups)
    start = q[k] + IKSolver(mm, groups).basis @ (
        np.radians(3.0) * (np.arange(n_var) % 3 == 0) * (np.arange(n_var) >= 6)
    )
    sols = {}
    for method in ("ipopt", "trf"):
        s = IKSolver(mm, groups, method=method, smoothness=0.0)
        sols[method], info = s.solve_frame(targets, start, start)
        assert info["status"] in ("Solve_Succeeded", "success"), info
    assert np.abs(sols["ipopt"] - sols["trf"]).max() < 1e-6
    # noise-free targets: the exact posture back
    s = IKSolver(mm, groups, smoothness=0.0)
    exact = np.stack([mk[n][k] for n in mm.names])
    qs, _ = s.solve_frame(exact, start, start)
    assert np.degrees(np.abs(qs - q[k])[6:]).max() < 1e-4


def test_bounds_and_frozen_dofs_are_held(subject, walk):
    model, ms, mm, groups, lo, hi = subject
    t, q, mk = walk
    names = model.dof_names
    i = names.index("knee_flexion_r")
    # a knee the markers want hyperextended stays at its limit with the model's limits
    targets = np.stack([mk[n][0] for n in mm.names])
    s = IKSolver(mm, groups, smoothness=0.0)
    qq = q[0].copy()
    qq[names.index("toe_flexion_r")] = 0.3  # frozen: held at the start value
    sol, _ = s.solve_frame(targets, qq, qq)
    assert sol[names.index("toe_flexion_r")] == 0.3
    assert model.lower[i] - 1e-9 <= sol[i] <= model.upper[i] + 1e-9
    # widened limits for the IK
    g2, lo2, hi2 = ik_unknowns(model, {**IK, "limits_deg": {"knee_flexion_r": [-10, 140]}})
    k = [n for n, g in enumerate(g2) if g == [i]][0]
    assert np.isclose(np.degrees(lo2[k]), -10) and np.isclose(np.degrees(hi2[k]), 140)
    with pytest.raises(InputError, match="limits_deg.no_such_dof"):
        ik_unknowns(model, {"limits_deg": {"no_such_dof": [0, 1]}})


def test_rigid_fit_recovers_a_rotation(rng):
    src = rng.normal(size=(10, 3))
    a = 0.7
    r = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    dst = src @ r.T + [1.0, 2.0, 3.0]
    rr, tt = rigid_fit(src, dst)
    assert np.allclose(rr, r) and np.allclose(tt, [1, 2, 3])


@pytest.mark.slow
def test_synthetic_trial_recovered_within_one_degree(tmp_path):
    """The issue's known-answer test: C3D written in a Z-up lab frame with noise and a gap,
    read back with the config's axes, filtered, the subject scaled from the static trial,
    IK of every frame; recovered joint angles vs the truth."""
    from predyn.mocap.filtering import filter_trial
    from predyn.mocap.readers import read_c3d
    from predyn.mocap.scaling import scale_subject
    from predyn.mocap.synthetic import make_synthetic
    from predyn.mocap.workflow import synthetic_settings

    import yaml

    cfg = yaml.safe_load(open(__import__("conftest").REPO / "config" / "config.yaml"))
    scaling = cfg["mocap"]["scaling"]
    made = make_synthetic(tmp_path, synthetic_settings(cfg["mocap"])["config"])
    c = made["config"]
    ms = markerset_from_dict(made["markerset"])
    static = read_c3d(made["paths"]["static_c3d"], axes=c["axes"])
    walk_trial, _ = filter_trial(read_c3d(made["paths"]["walk_c3d"], axes=c["axes"]))
    assert np.isnan(walk_trial.markers[c["gap"]["marker"]]).any()  # the 0.3 s gap stays out of the cost
    subj = {"height_m": c["subject"]["stature_m"], "mass_kg": c["subject"]["mass_kg"], "sex": "male"}
    sm = scale_subject(static, ms, subj, {**scaling["defaults"], **scaling["markersets"]["synthetic"]}, IK)
    model = sm.model
    names = [k for k in sm.markers if k in walk_trial.markers]
    mm = marker_model(model, {k: sm.markers[k] for k in names})
    groups, lo, hi = ik_variables(model, IK["freeze"], IK["couple"])
    res = IKSolver(mm, groups, smoothness=1e-4).solve_trial(
        walk_trial.time, walk_trial.marker_array(names), sm.static_q, progress_every=0
    )
    t_true, q_true = made["truth"]["walk"]
    assert np.allclose(res.time, t_true)
    err = np.degrees(res.q - q_true)
    rms = {d: float(np.sqrt(np.mean(err[:, i] ** 2))) for i, d in enumerate(model.dof_names)}
    for d in model.dof_group("determinants"):  # the model declares the group
        assert rms[d] < 1.0, (d, rms[d])
    free = [model.dof_names[g[0]] for g in groups if model.joints[g[0]].revolute]
    assert np.sqrt(np.mean([rms[d] ** 2 for d in free])) < 1.0
    s = res.summary()
    assert s["mean_rms_m"] < 0.003 and s["success_fraction"] == 1.0


def test_trial_marker_missing_from_file_names_file_and_marker(tmp_path):
    """A marker set naming a marker the file lacks: InputError naming the file and marker."""
    import yaml

    from predyn.mocap import workflow as wf
    from predyn.mocap.synthetic import make_synthetic

    made = make_synthetic(tmp_path, {"walk": {**synthetic_config()["walk"], "cycles": 1}})
    ms = dict(made["markerset"])
    ms["markers"] = dict(ms["markers"], RTOE_EXTRA={"point": "toe_marker_r"})
    (tmp_path / "bad_set.yaml").write_text(yaml.safe_dump(ms))
    spec = {
        "name": "bad",
        "task": "walking",
        "relative_to": "project",
        "markers": str(tmp_path / "walk.trc"),
        "marker_set": str(tmp_path / "bad_set.yaml"),
        "axes": made["config"]["axes"],
        "subject": {"mass_kg": 75.0, "height_m": 1.8},
    }
    with pytest.raises(InputError) as exc:
        wf.run_ik(spec, {"trials": [spec]}, str(tmp_path), project_dir="/")
    msg = str(exc.value)
    assert "walk.trc" in msg and "RTOE_EXTRA" in msg
