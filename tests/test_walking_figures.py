"""The curves of the walking determinants figure over a stride (step 1 and its mirror):
no whole-body solve, a synthetic symmetric step with the walking task's symmetry."""

from types import SimpleNamespace

import numpy as np
import pytest
import yaml

from predyn.tasks.walking_figures import determinant_curves, stride

T, N, L = 0.5, 51, 0.6
DOFS = ["pelvis_tx", "pelvis_tilt", "pelvis_list", "pelvis_rotation", "pelvis_tz",
        "hip_flexion_l", "hip_flexion_r", "knee_flexion_l", "knee_flexion_r",
        "ankle_dorsiflexion_l", "ankle_dorsiflexion_r"]


def _setup(steps=1):
    with open("config/tasks/walking.yaml") as f:
        symmetry = yaml.safe_load(f)["symmetry"]
    return SimpleNamespace(model=SimpleNamespace(dof_names=DOFS), layout=SimpleNamespace(duration=T),
                           gait={"steps": steps, "step_length_m": L}, task=SimpleNamespace(data={"symmetry": symmetry}))


def _stride_curve(dof, t):
    """The exact left-side curve over a stride [0, 2T] of a symmetric gait (rad)."""
    w = np.pi / T
    return {"pelvis_tilt": 0.1 + 0.02 * np.cos(2 * w * t),       # period T: same sign each step
            "pelvis_list": 0.07 * np.cos(w * t + 0.3),           # period 2T, changes sign each step
            "pelvis_rotation": 0.12 * np.sin(w * t - 0.5),
            "pelvis_tz": 0.02 * np.sin(w * t),
            "hip_flexion_l": 0.3 * np.cos(w * t) + 0.1,
            "knee_flexion_l": 0.5 + 0.4 * np.sin(w * t + 1.0),
            "ankle_dorsiflexion_l": 0.05 + 0.2 * np.cos(w * t - 0.7)}[dof]


def _step():
    """One predicted step on [0, T]: the right side is the left side half a stride later,
    the antisymmetric pelvis DOFs satisfy q(t + T) = -q(t), pelvis_tx advances by L."""
    t = np.linspace(0.0, T, N)
    q = np.zeros((len(DOFS), N))
    for i, d in enumerate(DOFS):
        if d == "pelvis_tx":
            q[i] = L * t / T
        elif d.endswith("_r"):
            q[i] = _stride_curve(d[:-2] + "_l", t + T)
        else:
            q[i] = _stride_curve(d, t)
    return {"t": t, "q": q, "tau": 10.0 * q}


def test_determinant_curves_follow_the_stride_with_the_sign_change():
    pct, curves = determinant_curves(_setup(), _step())
    t2 = np.concatenate([np.linspace(0.0, T, N), np.linspace(0.0, T, N)[1:] + T])
    np.testing.assert_allclose(pct, 100 * t2 / (2 * T))
    assert set(curves) == {"hip_flexion_l", "knee_flexion_l", "ankle_dorsiflexion_l", "pelvis_tilt", "pelvis_list",
                           "pelvis_rotation"}
    for dof, y in curves.items():
        np.testing.assert_allclose(y, np.rad2deg(_stride_curve(dof, t2)), atol=1e-12, err_msg=dof)
    # no jump at 50 % of the stride: the largest step between samples is the curve's own
    for dof in ("pelvis_list", "pelvis_rotation"):
        y = curves[dof]
        k = N - 1  # index of t = T
        assert abs(y[k + 1] - y[k]) < 2 * np.max(np.abs(np.diff(y[:k]))), dof
        # step 2 is step 1 with the sign changed
        np.testing.assert_allclose(y[k:], -y[: k + 1], atol=1e-12)


def test_stride_mirrors_lateral_translation_and_advances_pelvis_tx():
    t, side = stride(_setup(), _step(), "q")
    tz = side("pelvis_tz")
    np.testing.assert_allclose(tz[N - 1:], -tz[:N], atol=1e-12)
    tx = side("pelvis_tx")
    np.testing.assert_allclose(tx, L * t / T, atol=1e-12)  # 0 .. 2L, continuous
    # torques of a negated DOF change sign too (no advance)
    _, tau = stride(_setup(), _step(), "tau")
    np.testing.assert_allclose(tau("pelvis_list")[N - 1:], -tau("pelvis_list")[:N], atol=1e-12)
    np.testing.assert_allclose(tau("pelvis_tx")[N:], tau("pelvis_tx")[1:N], atol=1e-12)


def test_a_two_step_case_is_drawn_as_is():
    ev = _step()
    t, side = stride(_setup(steps=2), ev, "q")
    assert t is ev["t"]
    np.testing.assert_array_equal(side("pelvis_list"), ev["q"][DOFS.index("pelvis_list")])


@pytest.mark.parametrize("dof", ["pelvis_list", "pelvis_rotation"])
def test_the_walking_task_negates_list_and_rotation(dof):
    from predyn.predict.terms import glob_match

    assert glob_match([dof], _setup().task.data["symmetry"]["negate"]) == [dof]
