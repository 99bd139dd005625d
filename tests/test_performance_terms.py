"""The book's mechanical energy (eq. 5.8) and joint-acceleration smoothness as cost
terms: their squared values against |tau qd| and qdd computed independently (the
dynamics' numeric inverse dynamics), the smoothing's size, and bad input."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from conftest import MODELS

from predyn.dynamics import make_dynamics
from predyn.errors import InputError
from predyn.model.skeleton import load_model
from predyn.predict.catalogue import term_from_spec
from predyn.predict.evaluation import Body, NodeData, Parameters
from predyn.predict.term_base import TermContext


@pytest.fixture(scope="module")
def setup():
    model = load_model(MODELS / "wholebody.yaml")
    dyn = make_dynamics(model)
    n = model.ndof
    body = Body(model, dyn, list(range(n)), model.neutral, Parameters())
    actuated = [model.dof_names[i] for i in body.actuated]
    ctx = TermContext(model, body, body.params, {}, "walking.yaml", actuated)
    rng = np.random.default_rng(71)
    q = model.neutral + rng.uniform(-0.3, 0.3, n)
    qd, qdd = rng.uniform(-2, 2, n), rng.uniform(-5, 5, n)
    node = NodeData(body, ca.DM(np.concatenate([q, qd, qdd])), ca.DM.zeros(0))
    return model, dyn, body, ctx, (q, qd, qdd), node


def _eval(term, node):
    return np.asarray(ca.evalf(term.value([node]))).ravel()


def test_mechanical_energy_squares_to_the_absolute_power(setup):
    model, dyn, body, ctx, (q, qd, qdd), node = setup
    term = term_from_spec({"type": "mechanical_energy", "mode": "cost", "dofs": ["knee_*", "hip_flexion_*"]}, ctx)
    idx = [model.dof_names.index(n) for n in ("hip_flexion_r", "knee_flexion_r", "hip_flexion_l", "knee_flexion_l")]
    assert sorted(term.index) == sorted(idx)
    tau = dyn.tau(q, qd, qdd)  # no ground, no passive model: tau_active = inverse dynamics
    power = np.abs(tau * qd)[list(term.index)]
    v2 = _eval(term, node) ** 2
    eps = 1e-3 * body.mass * body.gravity
    np.testing.assert_allclose(v2, np.sqrt(power ** 2 + eps ** 2), rtol=1e-10)
    assert np.all(np.abs(v2 - power) <= eps + 1e-12)  # the smoothing costs at most eps (W) per DOF
    assert term.normaliser() == pytest.approx(np.sqrt(body.mass * body.gravity))


def test_joint_acceleration_values_and_default_dofs(setup):
    model, dyn, body, ctx, (q, qd, qdd), node = setup
    term = term_from_spec({"type": "joint_acceleration", "mode": "cost", "reference_rad_s2": 5.0}, ctx)
    assert list(term.index) == body.actuated
    np.testing.assert_allclose(_eval(term, node), qdd[body.actuated], rtol=1e-12)
    assert term.normaliser() == 5.0


def test_bad_dof_pattern_names_the_entry(setup):
    ctx = setup[3]
    with pytest.raises(InputError, match=r"dofs\.1"):
        term_from_spec({"type": "mechanical_energy", "mode": "cost", "dofs": ["knee_*", "wing_*"]}, ctx)
    with pytest.raises(ValueError, match="cannot be used in mode"):
        term_from_spec({"type": "joint_acceleration", "mode": "path"}, ctx)
