"""The stride's fallback initial guess (no published data): the one-step guess and its
mirror, so the guess is cyclic like the stride's solution and swings both knees
(predyn.tasks.wholebody._stride_guess). No NLP is built or solved, except in the slow test."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from predyn.predict.assembled import Layout
from predyn.predict.terms import glob_match
from predyn.tasks.body_case import case_model
from predyn.tasks.wholebody import _stride_values, load_wholebody_task, ramped_guess
from predyn.tasks.wholebody_run import mirror_full

REPO = Path(__file__).resolve().parents[1]
WALKING = REPO / "config" / "tasks" / "walking.yaml"


def _setup(case_name):
    """What ramped_guess reads of a WholeBodySetup (the active DOFs as the build takes
    them: not frozen, with a range), without building the NLP."""
    task = load_wholebody_task(WALKING)
    case = task.case(case_name)
    model = case_model(task, case, REPO)
    frozen = set(glob_match(model.dof_names, task.data.get("freeze", [])))
    active = [n for n, j in zip(model.dof_names, model.joints) if n not in frozen and j.upper > j.lower]
    gait = dict(case["gait"])
    steps = int(gait.get("steps", 1))
    T = steps * float(gait["step_length_m"]) / float(gait["speed_m_s"])
    layout = Layout(tuple(active), int(case["transcription"]["control_points"]), T)
    return SimpleNamespace(task=task, case=case, model=model, layout=layout, gait=gait, initial=case.get("initial", {}))


def _full(setup, q):
    m = setup.model
    out = np.tile(np.array([j.neutral for j in m.joints], float)[:, None], (1, q.shape[1]))
    out[[m.dof_names.index(n) for n in setup.layout.dof_names]] = q
    return out


def _active(setup, full):
    return full[[setup.model.dof_names.index(n) for n in setup.layout.dof_names]]


def _check_cyclic(setup, P, tol_rad=0.1, tol_m=0.01):
    """q(2T) = q(0) two steps ahead, exactly; q(T + t) = q(t) mirrored one step ahead to the
    spline's approximation (worst at the steps' ends, where the one-step guess has kinks:
    the clamped spline holds them at 0 and 2T and rounds them at T)."""
    names = list(setup.layout.dof_names)
    u = np.linspace(0.0, 1.0, 201)
    # the values the control points sample: exactly mirrored
    v = _stride_values(setup, u)
    np.testing.assert_allclose(v[:, 100:], _active(setup, mirror_full(setup, _full(setup, v[:, :101]))), atol=1e-12)
    q = P @ setup.layout.spline.basis(u).T
    # q(2T) is q(0) two step lengths ahead (mirrored twice), exactly: the ends are held
    ahead2 = _active(setup, mirror_full(setup, mirror_full(setup, _full(setup, q[:, :1]))))[:, 0]
    np.testing.assert_allclose(q[:, -1], ahead2, atol=1e-12)
    L = float(setup.gait["step_length_m"])
    assert q[names.index("pelvis_tx"), -1] == pytest.approx(q[names.index("pelvis_tx"), 0] + 2 * L)
    # the second step is the first one mirrored, one step length ahead (to the spline's fit)
    second = _active(setup, mirror_full(setup, _full(setup, q[:, :101])))
    err = np.abs(q[:, 100:] - second)
    trans = np.array([not setup.model.joints[setup.model.joint_index(n)].revolute for n in names])
    assert err[~trans].max() < tol_rad, names[int(np.argmax(err.max(axis=1)))]
    assert err[~trans].mean() < 0.01 and err[trans].max() < tol_m
    return q, names


def test_stride_fallback_guess_is_cyclic_and_swings_both_knees():
    setup = _setup("stride")
    assert int(setup.gait["steps"]) == 2
    P = ramped_guess(setup)
    assert P.shape == (setup.layout.n_active, setup.layout.n_control)
    q, names = _check_cyclic(setup, P)
    knee_l, knee_r = np.rad2deg(q[names.index("knee_flexion_l")]), np.rad2deg(q[names.index("knee_flexion_r")])
    # the right knee swings in the first step, the left one (its mirror) in the second
    assert knee_r[:101].max() > 45 and knee_l[100:].max() > 45
    assert knee_r[100:].max() < 15 and knee_l[:101].max() < 15
    # the pelvis: -0.3 m to 0.9 m (the case's ramp over the stride), one step length per step
    x = q[names.index("pelvis_tx")]
    assert x[0] == pytest.approx(-0.3) and x[-1] == pytest.approx(0.9) and x[100] == pytest.approx(0.3, abs=0.01)
    assert np.all(np.diff(x) > 0)
    # the hips swap: the left hip's second step is the right hip's first
    hip_l, hip_r = q[names.index("hip_flexion_l")], q[names.index("hip_flexion_r")]
    assert hip_l[0] > hip_l[100] and hip_r[0] < hip_r[100]


def test_stride_guess_joins_steps_whose_ramps_do_not_meet():
    """A ramp whose end is not the mirror of its start (the step's pelvis_tx ramp [-0.3, 0.3]
    m read over the stride, hip ramps that do not swap) still gives a cyclic guess."""
    setup = _setup("stride")
    setup.initial = {"ramp": {"pelvis_tx": [-0.3, 0.3], "hip_flexion_l": [20.0, -5.0]}, "bump": {"knee_flexion_r": 50.0}}
    _check_cyclic(setup, ramped_guess(setup), tol_rad=0.15)


def test_step_guess_unchanged():
    """One step: the control points are the ramps and bumps at M equally spaced times."""
    setup = _setup("step")
    P = ramped_guess(setup)
    names = list(setup.layout.dof_names)
    s = np.linspace(0.0, 1.0, setup.layout.n_control)
    k = names.index("pelvis_tx")
    neutral = setup.model.joints[setup.model.joint_index("pelvis_tx")].neutral
    np.testing.assert_allclose(P[k], neutral - 0.3 + 0.6 * s)
    k = names.index("knee_flexion_r")
    neutral = setup.model.joints[setup.model.joint_index("knee_flexion_r")].neutral
    np.testing.assert_allclose(P[k], neutral + np.deg2rad(50.0) * np.sin(np.pi * s))


@pytest.mark.slow
def test_stride_initial_guess_of_the_built_case_is_cyclic():
    """The built case's fallback guess (no data_dir), clipped to its bounds: no control
    point is outside them (the clip changes nothing) and the guess is cyclic."""
    from predyn.tasks.wholebody import build_wholebody_case

    setup = build_wholebody_case(WALKING, "stride", root=REPO)
    assert setup.data_dir is None
    P = setup.initial_guess()["P"]
    np.testing.assert_array_equal(P, ramped_guess(setup))
    _check_cyclic(setup, P)
