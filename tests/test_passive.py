"""Passive joint moments (predyn.dynamics.passive): the published formula and coefficients,
their mapping onto the model's DOF conventions, and their place in the dynamics
(tau = tau_active + tau_passive)."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
import yaml

from predyn.dynamics import make_dynamics
from predyn.dynamics.passive import load_passive_moments
from predyn.errors import InputError
from predyn.model import load_model
from predyn.predict.evaluation import Body, NodeData, Parameters

from conftest import REPO

TABLE = {"table": "config/passive/anderson1999.yaml"}


@pytest.fixture(scope="module")
def model():
    return load_model(REPO / "config" / "models" / "wholebody.yaml")


@pytest.fixture(scope="module")
def passive(model):
    return load_passive_moments(TABLE, model, "test", root=REPO)


def falisse(k, theta_rad, q, qd=0.0, d=0.1):
    """Falisse et al. (2019) / 3dpredictsim as published: theta_pass in rad, [lower, upper],
    used 'inverted on purpose': k1 exp(k2 (q - theta_upper)) + k3 exp(k4 (q - theta_lower))."""
    return k[0] * np.exp(k[1] * (q - theta_rad[1])) + k[2] * np.exp(k[3] * (q - theta_rad[0])) - d * qd


# published coefficient sets (PassiveMomentsData.m), in OpenSim's coordinates and rad
PUBLISHED = {
    "hip_flexion_r": ([-2.44, 5.05, 1.51, -21.88], [-0.6981, 1.81], 1.0),
    "knee_flexion_l": ([-6.09, 33.94, 11.03, -11.33], [-2.4, 0.13], -1.0),  # knee_angle: flexion negative
    "ankle_dorsiflexion_r": ([-2.03, 38.11, 0.18, -12.12], [-0.74, 0.52], 1.0),
    "spine1_flexion": ([-0.35, 30.72, 0.25, -20.36], [-0.5235987755982988, 0.17], -1.0),  # lumbar_extension
}


@pytest.mark.parametrize("dof", sorted(PUBLISHED))
def test_published_formula_in_the_models_coordinates(model, passive, dof):
    k, th, sign = PUBLISHED[dof]
    i = model.dof_names.index(dof)
    for q_ref in np.linspace(th[0] - 0.3, th[1] + 0.3, 9):
        for qd_ref in (0.0, 2.0):
            q, qd = np.zeros(model.ndof), np.zeros(model.ndof)
            q[i], qd[i] = sign * q_ref, sign * qd_ref
            m = passive.torque(q, qd)
            # the generalized force on the model's DOF is the reference moment, signed
            assert m[i] == pytest.approx(sign * falisse(k, th, q_ref, qd_ref), rel=1e-3, abs=1e-6)
            chain = [i] + [c for e in passive.entries if e.dof == i for c in e.chain]
            others = ~np.isin(np.arange(model.ndof), chain)
            np.testing.assert_array_equal(m[others], passive.torque(np.zeros(model.ndof), np.zeros(model.ndof))[others])
            np.testing.assert_allclose(m[chain], m[i])  # a chain: the same moment on each joint


def test_moments_push_back_into_the_models_joint_range(model, passive):
    """The sign mapping, checked against the model's own joint limits (its file, not the
    table): 0.2 rad beyond both the model's limit and the table's range, the passive moment
    drives q back (down above the upper limit, up below the lower one)."""
    for e in passive.entries:
        j = model.joints[e.dof]
        ref = (e.lower, e.upper) if e.sign > 0 else (-e.upper, -e.lower)  # the table's range in q
        q = np.zeros(model.ndof)
        q[e.dof] = max(j.upper, ref[1]) + 0.2
        above = passive.torque(q, np.zeros(model.ndof))[e.dof]
        q[e.dof] = min(j.lower, ref[0]) - 0.2
        below = passive.torque(q, np.zeros(model.ndof))[e.dof]
        assert above < -0.1 and below > 0.1, (j.name, above, below)


def test_the_spine_chain_takes_the_summed_angle(model, passive):
    """The lumbar set acts on the sum of the four spine flexions (one passive structure
    from pelvis to thorax), the same moment on each: spread over the joints or on one,
    the same total extension gives the same moment."""
    idx = [model.dof_names.index(f"spine{k}_flexion") for k in (1, 2, 3, 4)]
    k, th, sign = PUBLISHED["spine1_flexion"]
    q1, q4 = np.zeros(model.ndof), np.zeros(model.ndof)
    q1[idx] = np.deg2rad(-8.0)  # 32 deg of extension, spread
    q4[idx[0]] = np.deg2rad(-32.0)  # the same on one joint
    m1, m4 = passive.torque(q1, np.zeros(model.ndof)), passive.torque(q4, np.zeros(model.ndof))
    np.testing.assert_allclose(m1[idx], m4[idx[0]], rtol=1e-12)
    assert m1[idx[0]] == pytest.approx(sign * falisse(k, th, sign * np.deg2rad(-32.0)), rel=1e-3)
    assert m1[idx[0]] > 50.0  # 32 deg of extension is far past the set's 9.7 deg: strongly resisted


def test_symbolic_and_numeric_paths_agree(model, passive):
    rng = np.random.default_rng(3)
    q, qd = rng.uniform(-1.0, 1.0, model.ndof), rng.uniform(-3.0, 3.0, model.ndof)
    qs, qds = ca.SX.sym("q", model.ndof), ca.SX.sym("qd", model.ndof)
    f = ca.Function("p", [qs, qds], [passive.torque(qs, qds)])
    np.testing.assert_allclose(np.asarray(f(q, qd)).ravel(), passive.torque(q, qd), rtol=1e-12, atol=1e-12)
    # damping dissipates: d M / d qd = -sign^2 d on each DOF
    J = np.asarray(ca.Function("j", [qs, qds], [ca.jacobian(passive.torque(qs, qds), qds)])(q, qd))
    np.testing.assert_allclose(np.diag(J)[list(passive.dofs)], -0.1)


def test_active_torque_is_net_less_passive(model, passive):
    """NodeData.tau_active = inverse dynamics - passive moments, against the dynamics and
    the numeric passive model evaluated apart."""
    dyn = make_dynamics(model, [], formulation="spatial")
    active = list(range(model.ndof))
    rng = np.random.default_rng(7)
    y = np.concatenate([model.neutral + 0.3 * rng.standard_normal(model.ndof), rng.standard_normal(model.ndof),
                        rng.standard_normal(model.ndof)])
    ys = ca.SX.sym("y", 3 * model.ndof)
    body = Body(model, dyn, active, model.neutral, Parameters(), passive=passive)
    d = NodeData(body, ys, ca.SX.sym("p", 0))
    f = ca.Function("f", [ys], [d.tau, d.tau_active])
    tau, act = (np.asarray(v).ravel() for v in f(y))
    n = model.ndof
    tau_id = np.asarray(ca.Function("id", [ys], [dyn.inverse_dynamics(ys[:n], ys[n:2 * n], ys[2 * n:])])(y)).ravel()
    np.testing.assert_allclose(tau, tau_id, rtol=1e-10, atol=1e-9)
    np.testing.assert_allclose(act, tau_id - passive.torque(y[:n], y[n:2 * n]), rtol=1e-10, atol=1e-9)


def test_a_pattern_matching_no_dof_is_an_error(model, tmp_path):
    table = yaml.safe_load((REPO / TABLE["table"]).read_text())
    table["dofs"][0]["dofs"] = ["hip_flexon_*"]
    (tmp_path / "p.yaml").write_text(yaml.safe_dump(table))
    with pytest.raises(InputError, match=r"p\.yaml.*dofs\.0\.dofs.*hip_flexon_\*"):
        load_passive_moments({"table": "p.yaml"}, model, "task.yaml", root=tmp_path)


def test_a_missing_table_names_the_task_field(model, tmp_path):
    with pytest.raises(InputError, match=r"task\.yaml.*passive_moments\.table"):
        load_passive_moments({"table": "nope.yaml"}, model, "task.yaml", root=tmp_path)


def riener_edrich(h, k, a):
    """The published leg moments (Riener & Edrich 1999, as in gurchiek/nms-dyn), deg in."""
    hip = np.exp(1.4655 - 0.0034 * k - 0.0750 * h) - np.exp(1.3403 - 0.0226 * k + 0.0305 * h) + 8.072
    knee = (np.exp(1.800 + 0.0460 * a - 0.0352 * k + 0.0217 * h) - np.exp(-3.971 + 0.0004 * a + 0.0495 * k - 0.0128 * h)
            - 4.820 + np.exp(2.220 - 1.50 * k))
    ankle = np.exp(-7.9763 - 0.1949 * a + 0.0008 * k) - np.exp(2.1016 + 0.0843 * a - 0.0176 * k) + 1.792
    return hip, knee, ankle


@pytest.fixture(scope="module")
def coupled(model):
    return load_passive_moments({"table": "config/passive/riener_edrich1999.yaml"}, model, "test", root=REPO)


def test_riener_edrich_legs_against_the_published_formulas(model, coupled):
    rng = np.random.default_rng(5)
    for side in ("r", "l"):
        i = [model.dof_names.index(f"{j}_{side}") for j in ("hip_flexion", "knee_flexion", "ankle_dorsiflexion")]
        for _ in range(5):
            h, k, a = rng.uniform(-20, 80), rng.uniform(5, 100), rng.uniform(-40, 20)
            q, qd = np.zeros(model.ndof), np.zeros(model.ndof)
            q[i] = np.deg2rad([h, k, a])
            qd[i] = [1.0, -2.0, 0.5]
            m = coupled.torque(q, qd)
            np.testing.assert_allclose(m[i], np.array(riener_edrich(h, k, a)) - 0.1 * qd[i], rtol=1e-9, atol=1e-9)


def test_riener_edrich_couple_the_joints_as_biarticular_tissue_does(model, coupled):
    """The gastrocnemius resists dorsiflexion more with the knee straight; the hamstrings
    resist hip flexion more with the knee straight."""
    ia, ik, ih = (model.dof_names.index(n) for n in ("ankle_dorsiflexion_r", "knee_flexion_r", "hip_flexion_r"))

    def at(h, k, a):
        q = np.zeros(model.ndof)
        q[[ih, ik, ia]] = np.deg2rad([h, k, a])
        return coupled.torque(q, np.zeros(model.ndof))

    straight, bent = at(0, 5, 20)[ia], at(0, 60, 20)[ia]
    assert straight < -30.0 and bent < 0 and abs(bent) < 0.5 * abs(straight)
    assert at(60, 5, 0)[ih] < -10.0 and at(60, 5, 0)[ih] < at(60, 60, 0)[ih]
    # the other DOFs keep the joint-limit set: hip adduction as in the Anderson table
    assert {e.dof for e in coupled.entries}.isdisjoint({ia, ik, ih})
