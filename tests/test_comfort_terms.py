"""The book's discomfort (sec. 3.7.4, eqs. 3.12-3.15) as a whole-body cost term."""

from types import SimpleNamespace

import casadi as ca
import numpy as np
import pytest

from predyn.model import load_model
from predyn.predict.catalogue import TERMS, term_from_spec, term_schema
from predyn.predict.comfort_terms import Discomfort, discomfort_value
from predyn.predict.term_base import TermContext

from conftest import REPO


def _sumsq(term, q):
    node = SimpleNamespace(q=ca.DM(q))
    v = np.asarray(ca.DM(term.value([node]))).ravel()
    return float(v @ v), v


def test_discomfort_squares_sum_to_the_hand_computed_value():
    # two DOFs: 0 in [-0.5, 1.5] (range 2), neutral 0.5; 1 in [0, 1], neutral 0
    lo, hi, qn = np.array([-0.5, 0.0]), np.array([1.5, 1.0]), np.array([0.5, 0.0])
    gamma, G = np.array([1.0e4, 1.0]), 1.0e6
    term = Discomfort(mode="cost", index=(1, 2), dof_names=("a", "b"), neutral=qn, lower=lo, upper=hi, gamma=gamma, G=G)
    # away from the limits (r >= 0.3 of the range from each): the penalties are < 1e-20,
    # the value is (1e4 ((0.9 - 0.5) / 2)^2 + 1 ((0.4 - 0) / 1)^2) / 1e6 = (400 + 0.16) / 1e6
    f, v = _sumsq(term, [9.0, 0.9, 0.4])
    assert f == pytest.approx((1.0e4 * 0.2**2 + 0.4**2) / 1.0e6, rel=1e-12, abs=1e-20)
    assert v.size == 6
    # at the upper limit of DOF 1 (r_U = 0): QU = (0.5 sin(1.571) + 0.5)^100 = (1 - 1.8e-8)^100
    # ~ 1; its r_L = 1: (0.5 sin(6.571) + 0.5)^100 ~ 0.64^100 ~ 0
    f, _ = _sumsq(term, [0.0, 0.5, 1.0])
    qu = (0.5 * np.sin(1.571) + 0.5) ** 100
    ql = (0.5 * np.sin(5.0 + 1.571) + 0.5) ** 100
    assert f == pytest.approx(1.0 / 1.0e6 + qu + ql, rel=1e-12)
    assert qu == pytest.approx(1.0, abs=1e-5) and ql < 1e-18
    # 5 % of the range from the lower limit: Q = (0.5 sin(0.25 + 1.571) + 0.5)^100 = 0.98443^100 = 0.2082
    q = np.array([0.5, 0.05])
    f, _ = _sumsq(term, [0.0, *q])
    assert (0.5 * np.sin(0.25 + 1.571) + 0.5) ** 100 == pytest.approx(0.2082, abs=1e-4)
    assert f == pytest.approx(discomfort_value(q, qn, lo, hi, gamma, G), rel=1e-12)
    # the book's shape (Fig. 3.6): ~0 beyond 10 % of the range from a limit
    assert discomfort_value([0.5, 0.2], qn, lo, hi, [0, 0], G) < 1e-10
    # without the penalties: the weighted squares only
    bare = Discomfort(mode="cost", index=(1, 2), neutral=qn, lower=lo, upper=hi, gamma=gamma, G=G, limit_penalty=False)
    f, v = _sumsq(bare, [0.0, 1.5, 1.0])
    assert v.size == 2 and f == pytest.approx((1.0e4 * 0.25 + 1.0) / 1.0e6, rel=1e-12)


def test_discomfort_from_spec_on_the_whole_body_model():
    model = load_model(REPO / "config" / "models" / "wholebody.yaml")
    names = model.dof_names
    active = list(range(6, model.ndof))
    ctx = TermContext(model=model, body=SimpleNamespace(active=active), params=None, task={}, path="t.yaml", actuated_names=[])
    assert TERMS["discomfort"] is Discomfort
    term = term_from_spec({"type": "discomfort", "mode": "cost", "dofs": ["spine*_flexion"], "weights": {"spine1*": 2.0}}, ctx)
    assert term.dof_names == ("spine1_flexion", "spine2_flexion", "spine3_flexion", "spine4_flexion")
    np.testing.assert_allclose(term.gamma, [2.0, 1.0, 1.0, 1.0])
    j = model.joints[names.index("spine2_flexion")]
    assert term.lower[1] == j.lower and term.upper[1] == j.upper and term.neutral[1] == j.neutral
    # at the neutral posture of the spine (0, inside the range -9.5..21 deg): zero
    q = np.array([model.joints[i].neutral for i in range(model.ndof)])
    f, _ = _sumsq(term, q)
    assert f < 1e-12
    q[names.index("spine2_flexion")] = np.radians(10.0)
    f, _ = _sumsq(term, q)
    assert f == pytest.approx((10.0 / 30.5) ** 2 / 1.0e6, rel=1e-6)
    with pytest.raises(ValueError, match="matches no"):
        term_from_spec({"type": "discomfort", "mode": "cost", "dofs": ["nope*"]}, ctx)
    with pytest.raises(ValueError, match="mode"):
        term_from_spec({"type": "discomfort", "mode": "path"}, ctx)
    kinds = [v["if"]["properties"]["type"]["const"] for v in term_schema()["allOf"]]
    assert "discomfort" in kinds
