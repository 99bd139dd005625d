"""The dynamics interface (issue 18): both formulations are a DynamicsModel
(predyn.dynamics.protocol), their Functions have the same inputs and same-shaped outputs,
and make_dynamics returns one for each formulation name (an unknown name is an error
naming the field)."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from conftest import random_state, random_tree_dict

from predyn.dynamics import FORMULATIONS, Dynamics, DynamicsModel, ExternalLoad, SpatialDynamics, make_dynamics
from predyn.dynamics.protocol import DynamicsModel as DynamicsModelFromModule
from predyn.model.skeleton import model_from_dict

FUNCTIONS = ("inverse_dynamics", "frames", "points", "com", "joint_axes")
ATTRIBUTES = ("model", "loads", "gravity", "formulation")
METHODS = ("wrench_tau", "tau")


@pytest.fixture(scope="module")
def small():
    rng = np.random.default_rng(318)
    model = model_from_dict(random_tree_dict(rng, 5, n_points=2))
    loads = [ExternalLoad("a", model.points[0].frame, model.points[0].position), ExternalLoad("b", model.points[1].frame)]
    return model, loads, random_state(rng, model.ndof)


def test_protocol_lists_the_engine_members():
    assert DynamicsModel is DynamicsModelFromModule
    members = {n for n in dir(DynamicsModel) if not n.startswith("_")} | set(DynamicsModel.__annotations__)
    assert set(FUNCTIONS) | set(ATTRIBUTES) | set(METHODS) <= members


@pytest.mark.parametrize("cls", [Dynamics, SpatialDynamics])
def test_both_classes_satisfy_the_protocol(small, cls):
    model, loads, _ = small
    for lds in ((), loads):
        dyn = cls(model, loads=lds)
        assert isinstance(dyn, DynamicsModel)
        for name in FUNCTIONS:
            assert isinstance(getattr(dyn, name), ca.Function), name
        for name in METHODS:
            assert callable(getattr(dyn, name)), name
        assert dyn.model is model and dyn.loads == tuple(lds) and len(dyn.gravity) == 3
        assert FORMULATIONS[dyn.formulation] is cls


def test_something_else_is_not_a_dynamics_model(small):
    model, _, _ = small

    class NoTau:
        def __init__(self, dyn):
            for name in (*FUNCTIONS, *ATTRIBUTES, "wrench_tau"):
                setattr(self, name, getattr(dyn, name))

    assert not isinstance(NoTau(Dynamics(model)), DynamicsModel)
    assert not isinstance(model, DynamicsModel)


def test_functions_have_the_same_inputs_and_output_shapes(small):
    model, loads, (q, qd, qdd) = small
    lag, spa = Dynamics(model, loads=loads), SpatialDynamics(model, loads=loads)
    n, K, P = model.ndof, len(loads), len(model.points)
    rng = np.random.default_rng(5)
    f, h = rng.normal(size=(3, K)), rng.normal(size=(3, K))
    args = {"inverse_dynamics": (q, qd, qdd, f, h), "frames": (q,), "points": (q, qd, qdd), "com": (q, qd, qdd), "joint_axes": (q,)}
    shapes = {
        "inverse_dynamics": [(n, 1)],
        "frames": [(3, n), (9, n)],
        "points": [(3, P)] * 3,
        "com": [(3, 1)] * 3,
        "joint_axes": [(3, n), (3, n)],
    }
    for name in FUNCTIONS:
        fa, fb = getattr(lag, name), getattr(spa, name)
        assert fa.name_in() == fb.name_in() and fa.name_out() == fb.name_out(), name
        oa, ob = fa(*args[name]), fb(*args[name])
        oa, ob = (list(o) if isinstance(o, (list, tuple)) else [o] for o in (oa, ob))
        assert [o.shape for o in oa] == [o.shape for o in ob] == shapes[name], name
    # the two methods: same shapes (and, being the same physics, the same numbers)
    ta, tb = lag.tau(q, qd, qdd, f, h), spa.tau(q, qd, qdd, f, h)
    assert ta.shape == tb.shape == (n,)
    np.testing.assert_allclose(ta, tb, rtol=1e-9, atol=1e-9)
    fr = model.points[0].frame
    c, fv, m = rng.normal(size=3), rng.normal(size=3), rng.normal(size=3)
    wa, wb = lag.wrench_tau(fr, c, fv, m, q=q), spa.wrench_tau(fr, c, fv, m, q=q)
    assert wa.shape == wb.shape == (n, 1)
    np.testing.assert_allclose(np.asarray(ca.DM(wa)), np.asarray(ca.DM(wb)), rtol=1e-12, atol=1e-12)


def test_load_free_inverse_dynamics_takes_the_state_only(small):
    model, _, (q, qd, qdd) = small
    for cls in (Dynamics, SpatialDynamics):
        dyn = cls(model)
        assert dyn.inverse_dynamics.name_in() == ["q", "qd", "qdd"]
        assert dyn.tau(q, qd, qdd).shape == (model.ndof,)


@pytest.mark.parametrize("formulation, cls", [("spatial", SpatialDynamics), ("lagrangian", Dynamics)])
def test_make_dynamics_returns_a_dynamics_model(small, formulation, cls):
    model, loads, _ = small
    dyn = make_dynamics(model, loads, formulation=formulation)
    assert isinstance(dyn, DynamicsModel) and type(dyn) is cls and dyn.formulation == formulation
    assert make_dynamics.__annotations__["return"] in ("DynamicsModel", DynamicsModel)


def test_make_dynamics_unknown_formulation_names_the_field(small):
    model, _, _ = small
    with pytest.raises(ValueError, match=r"formulation must be one of \['lagrangian', 'spatial'\], got 'newton'"):
        make_dynamics(model, formulation="newton")
