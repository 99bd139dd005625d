"""predyn.dynamics.spatial.SpatialDynamics (spatial-vector RNEA) against the reference
recursive Lagrangian `Dynamics`, Pinocchio's RNEA and finite differences.

- inverse dynamics (with gravity, with forces and free moments at loads, gravity override)
  equal to Dynamics' and to pinocchio.rnea on random branched trees, fixed and floating
  bases, the 55-DOF humanoid-topology tree and config/models/wholebody.yaml;
- frames, points, com equal to Dynamics';
- joint_axes equal to the axes/origins of the DH chain; wrench_tau = -J_c^T f - J_w^T m
  with J from central differences of point positions and frame rotations, and equal to
  the inverse dynamics' own load path;
- CasADi Jacobian of the spatial ID (with loads) against central differences, and the
  mass matrix against pinocchio.crba;
- make_dynamics picks the formulation; bad loads and formulations are errors.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from conftest import MODELS, PinocchioTwin, fk_numpy, humanoid_tree_dict, random_state, random_tree_dict

from predyn.dynamics import Dynamics, ExternalLoad, SpatialDynamics, make_dynamics
from predyn.model.skeleton import load_model, model_from_dict

RTOL = 1e-9

TREES = [
    # (seed, n, floating, prismatic_fraction)
    (11, 1, False, 0.0),
    (12, 1, False, 1.0),
    (13, 7, False, 0.4),
    (14, 16, False, 0.3),
    (15, 9, True, 0.3),
    (16, 25, True, 0.2),
    (17, "humanoid", True, 0.0),
]


def _close(ours, ref, rtol=RTOL, what=""):
    ours, ref = np.asarray(ours, float), np.asarray(ref, float)
    assert ours.shape == ref.shape, (what, ours.shape, ref.shape)
    if not ref.size:
        return
    scale = max(1.0, np.abs(ref).max())
    err = np.abs(ours - ref).max()
    assert err <= rtol * scale, f"{what}: max error {err:.3e} vs scale {scale:.3e}"


class Case:
    """Both formulations with a load at every model point plus one at the last frame's origin."""

    def __init__(self, model, pinocchio=True):
        self.model = model
        self.loads = [ExternalLoad(p.name, p.frame, p.position) for p in model.points]
        self.loads.append(ExternalLoad("last_frame", model.ndof - 1, (0.0, 0.0, 0.0)))
        self.ref = Dynamics(model, loads=self.loads)
        self.sp = SpatialDynamics(model, loads=self.loads)
        self.sp_free = SpatialDynamics(model)
        self.twin = PinocchioTwin(model) if pinocchio else None

    def rnea(self, q, qd, qdd, f=None, h=None):
        import pinocchio as pin

        tw = self.twin
        args = [tw.model, tw.data, tw.to_pin(q), tw.to_pin(qd), tw.to_pin(qdd)]
        if f is not None:
            pin.forwardKinematics(tw.model, tw.data, tw.to_pin(q))
            fext = [pin.Force.Zero() for _ in range(tw.model.njoints)]
            for k, load in enumerate(self.loads):
                jid = int(tw.jid[load.frame])
                rot = tw.data.oMi[jid].rotation
                p_joint = (tw.rem[load.frame] @ np.array([*load.point, 1.0]))[:3]
                f_loc = rot.T @ f[:, k]
                fext[jid] = fext[jid] + pin.Force(f_loc, np.cross(p_joint, f_loc) + rot.T @ h[:, k])
            args.append(fext)
        return tw.from_pin(pin.rnea(*args).copy())


@pytest.fixture(scope="module", params=TREES, ids=[f"seed{s}-n{n}-{'float' if fl else 'fixed'}" for s, n, fl, _ in TREES])
def case(request):
    seed, n, floating, pf = request.param
    rng = np.random.default_rng(seed)
    data = humanoid_tree_dict(rng) if n == "humanoid" else random_tree_dict(rng, n, floating=floating, prismatic_fraction=pf)
    return Case(model_from_dict(data), pinocchio=_has_pinocchio())


def _has_pinocchio():
    try:
        import pinocchio  # noqa: F401
    except ImportError:
        return False
    return True


needs_pin = pytest.mark.skipif(not _has_pinocchio(), reason="pinocchio (test-only dependency) not installed")


def test_same_interface(case):
    ref, sp = case.ref, case.sp
    for name in ("inverse_dynamics", "frames", "points", "com"):
        a, b = getattr(ref, name), getattr(sp, name)
        assert a.name() == b.name()
        assert a.name_in() == b.name_in() and a.name_out() == b.name_out(), name
        for k in range(a.n_in()):
            assert a.size_in(k) == b.size_in(k), (name, k)
        for k in range(a.n_out()):
            assert a.size_out(k) == b.size_out(k), (name, k)
    assert sp.model is case.model and sp.loads == tuple(case.loads) and sp.gravity == ref.gravity
    assert sp.q.shape == sp.qd.shape == sp.qdd.shape == (case.model.ndof, 1)
    assert case.sp_free.inverse_dynamics.name_in() == ["q", "qd", "qdd"]


def test_inverse_dynamics_vs_lagrangian(case):
    rng = np.random.default_rng(201)
    n, nl = case.model.ndof, len(case.loads)
    for _ in range(5):
        q, qd, qdd = random_state(rng, n)
        f = rng.normal(size=(3, nl)) * 50
        h = rng.normal(size=(3, nl)) * 10
        _close(case.sp.tau(q, qd, qdd, f, h), case.ref.tau(q, qd, qdd, f, h), what="f, h")
        _close(case.sp.tau(q, qd, qdd, f, 0 * h), case.ref.tau(q, qd, qdd, f, 0 * h), what="f only")
        _close(case.sp.tau(q, qd, qdd, 0 * f, h), case.ref.tau(q, qd, qdd, 0 * f, h), what="h only")
        _close(case.sp_free.tau(q, qd, qdd), case.ref.tau(q, qd, qdd), what="no loads")
        z = np.zeros(n)
        _close(case.sp_free.tau(q, z, z), case.ref.tau(q, z, z), what="static gravity")


@needs_pin
def test_inverse_dynamics_vs_pinocchio(case):
    rng = np.random.default_rng(202)
    n, nl = case.model.ndof, len(case.loads)
    for _ in range(5):
        q, qd, qdd = random_state(rng, n)
        f = rng.normal(size=(3, nl)) * 50
        h = rng.normal(size=(3, nl)) * 10
        _close(case.sp_free.tau(q, qd, qdd), case.rnea(q, qd, qdd), what="no loads")
        _close(case.sp.tau(q, qd, qdd, f, h), case.rnea(q, qd, qdd, f, h), what="f, h")
        _close(case.sp.tau(q, qd, qdd, 0 * f, h), case.rnea(q, qd, qdd, 0 * f, h), what="h only")


def test_kinematics_identical(case):
    rng = np.random.default_rng(203)
    n = case.model.ndof
    for _ in range(3):
        q, qd, qdd = random_state(rng, n)
        for a, b in zip(case.sp.frames(q), case.ref.frames(q)):
            _close(a, b, rtol=1e-12, what="frames")
        for a, b in zip(case.sp.points(q, qd, qdd), case.ref.points(q, qd, qdd)):
            _close(a, b, rtol=1e-12, what="points")
        for a, b in zip(case.sp.com(q, qd, qdd), case.ref.com(q, qd, qdd)):
            _close(a, b, rtol=1e-12, what="com")
        # and against a plain numpy forward kinematics
        origins = np.asarray(case.sp.frames(q)[0])
        for i, a in enumerate(fk_numpy(case.model, q)):
            np.testing.assert_allclose(origins[:, i], a[:3, 3], atol=1e-12)


def test_joint_axes_match_dh_chain(case):
    """axis_i = z of A_p * origin_i, origin_i its translation (plain numpy)."""
    rng = np.random.default_rng(204)
    q = rng.uniform(-2, 2, case.model.ndof)
    axes, origins = (np.asarray(x) for x in case.sp.joint_axes(q))
    frames = fk_numpy(case.model, q)
    for j in case.model.joints:
        a_p = np.eye(4) if j.parent < 0 else frames[j.parent]
        k = a_p @ np.asarray(j.origin, float)
        np.testing.assert_allclose(axes[:, j.index], k[:3, 2], atol=1e-12)
        if j.revolute:
            np.testing.assert_allclose(origins[:, j.index], k[:3, 3], atol=1e-12)
        else:  # a point on the line of the prismatic axis
            d = origins[:, j.index] - k[:3, 3]
            np.testing.assert_allclose(np.cross(d, k[:3, 2]), 0.0, atol=1e-12)
    # the reference formulation has the same helpers (the ground-reaction code may use either)
    ref_axes, ref_origins = (np.asarray(x) for x in case.ref.joint_axes(q))
    np.testing.assert_allclose(ref_axes, axes, atol=1e-12)
    revolute = [j.revolute for j in case.model.joints]
    np.testing.assert_allclose(ref_origins[:, revolute], origins[:, revolute], atol=1e-12)
    c, f, m = rng.normal(size=3), rng.normal(size=3), rng.normal(size=3)
    for frame in range(case.model.ndof):
        _close(
            np.asarray(case.ref.wrench_tau(frame, c, f, m, q=q)),
            np.asarray(case.sp.wrench_tau(frame, c, f, m, q=q)),
            rtol=1e-12,
            what=f"Dynamics.wrench_tau frame {frame}",
        )


def _central(fun, q, step=1e-6):
    cols = []
    for k in range(q.size):
        e = np.zeros_like(q)
        e[k] = step
        cols.append((fun(q + e) - fun(q - e)) / (2 * step))
    return np.stack(cols, axis=-1)


def _vee(s):
    return np.array([s[2, 1] - s[1, 2], s[0, 2] - s[2, 0], s[1, 0] - s[0, 1]]) / 2


def test_wrench_tau_is_jacobian_transpose(case):
    """Virtual work: tau = -J_c(q)^T f - J_w(q)^T m, with J_c the central-difference
    Jacobian of a point fixed on the frame and J_w that of the frame's rotation."""
    rng = np.random.default_rng(205)
    model, n = case.model, case.model.ndof
    for frame in sorted({0, n - 1, int(rng.integers(n))}):
        q = rng.uniform(-2, 2, n)
        r = np.append(rng.uniform(-0.3, 0.3, 3), 1.0)

        def point(qq, frame=frame, r=r):
            return (fk_numpy(model, qq)[frame] @ r)[:3]

        def rot(qq, frame=frame):
            return fk_numpy(model, qq)[frame][:3, :3]

        jc = _central(point, q)
        r0 = rot(q)
        d_rot = _central(rot, q)  # (3, 3, n)
        jw = np.column_stack([_vee(d_rot[:, :, k] @ r0.T) for k in range(n)])
        f, m = rng.normal(size=3) * 30, rng.normal(size=3) * 5
        c = point(q)
        expect = -jc.T @ f - jw.T @ m
        got = np.asarray(case.sp.wrench_tau(frame, c, f, m, q=q)).ravel()
        _close(got, expect, rtol=1e-7, what=f"wrench_tau frame {frame}")
        # the Function form and the symbolic form (q = self.q) agree
        fun = case.sp.wrench_tau_function(frame)
        _close(np.asarray(fun(q, c, f, m)).ravel(), expect, rtol=1e-7, what="wrench_tau_function")
        got_f = np.asarray(case.sp.wrench_tau(frame, c, f, q=q)).ravel()
        _close(got_f, -jc.T @ f, rtol=1e-7, what="force only")
        # joints that do not move the frame get nothing
        anc = set(case.sp.ancestors(frame))
        assert all(got[i] == 0 for i in range(n) if i not in anc)


def test_wrench_tau_equals_load_path(case):
    """wrench_tau at a load's global point equals what the inverse dynamics adds for that load."""
    rng = np.random.default_rng(206)
    n = case.model.ndof
    q, qd, qdd = random_state(rng, n)
    base = case.sp.tau(q, qd, qdd)
    origins, rots = (np.asarray(x) for x in case.sp.frames(q))
    for k, load in enumerate(case.loads):
        f = np.zeros((3, len(case.loads)))
        h = np.zeros_like(f)
        f[:, k], h[:, k] = rng.normal(size=3) * 20, rng.normal(size=3) * 3
        c = origins[:, load.frame] + rots[:, load.frame].reshape(3, 3, order="F") @ np.asarray(load.point)
        expect = case.sp.tau(q, qd, qdd, f, h) - base
        got = np.asarray(case.sp.wrench_tau(load.frame, c, f[:, k], h[:, k], q=q)).ravel()
        _close(got, expect, rtol=1e-9, what=f"load {load.name}")


def test_jacobian_vs_central_differences():
    """d tau / d(q, qd, qdd) of the spatial ID with loads, CasADi AD vs central differences."""
    rng = np.random.default_rng(207)
    for floating in (False, True):
        model = model_from_dict(random_tree_dict(rng, 10, floating=floating, n_points=2))
        loads = [ExternalLoad(p.name, p.frame, p.position) for p in model.points]
        dyn = SpatialDynamics(model, loads=loads)
        n, nl = model.ndof, len(loads)
        f, h = rng.normal(size=(3, nl)) * 20, rng.normal(size=(3, nl)) * 5
        fs, hs = ca.SX.sym("f", 3, nl), ca.SX.sym("h", 3, nl)
        x = ca.vertcat(dyn.q, dyn.qd, dyn.qdd)
        jac = ca.Function("j", [x, fs, hs], [ca.jacobian(dyn.inverse_dynamics(dyn.q, dyn.qd, dyn.qdd, fs, hs), x)])
        for _ in range(2):
            x0 = np.concatenate(random_state(rng, n))
            j_ad = np.asarray(jac(x0, f, h))
            j_fd = _central(lambda xx: dyn.tau(xx[:n], xx[n : 2 * n], xx[2 * n :], f, h), x0, 1e-5)
            _close(j_ad, j_fd, rtol=1e-6, what=f"Jacobian floating={floating}")
            mass = j_ad[:, 2 * n :]
            np.testing.assert_allclose(mass, mass.T, atol=1e-12 * max(1.0, np.abs(mass).max()))


@needs_pin
def test_mass_matrix_vs_crba(case):
    import pinocchio as pin

    dyn = case.sp_free
    m_fun = ca.Function("m", [dyn.q], [ca.jacobian(dyn.inverse_dynamics(dyn.q, dyn.qd, dyn.qdd), dyn.qdd)])
    q = np.random.default_rng(208).uniform(-2, 2, case.model.ndof)
    tw = case.twin
    m_pin = np.array(pin.crba(tw.model, tw.data, tw.to_pin(q)))
    m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T
    _close(np.asarray(m_fun(q)), tw.from_pin(m_pin), what="M vs crba")


@needs_pin
def test_gravity_override():
    import pinocchio as pin

    rng = np.random.default_rng(209)
    model = model_from_dict(random_tree_dict(rng, 8, n_points=2))
    g = np.array([1.0, -3.0, 2.0])
    tw = PinocchioTwin(model)
    tw.model.gravity = pin.Motion(np.concatenate([g, np.zeros(3)]))
    data = tw.model.createData()
    sp, ref = SpatialDynamics(model, gravity=g), Dynamics(model, gravity=g)
    assert sp.gravity == tuple(g)
    for _ in range(3):
        q, qd, qdd = random_state(rng, model.ndof)
        expect = tw.from_pin(pin.rnea(tw.model, data, tw.to_pin(q), tw.to_pin(qd), tw.to_pin(qdd)))
        _close(sp.tau(q, qd, qdd), expect, what="gravity override vs pinocchio")
        _close(sp.tau(q, qd, qdd), ref.tau(q, qd, qdd), what="gravity override vs lagrangian")
        # points' accelerations do not see gravity
        _close(sp.points(q, qd, qdd)[2], ref.points(q, qd, qdd)[2], rtol=1e-12, what="point acc")


def test_make_dynamics_and_errors():
    rng = np.random.default_rng(210)
    model = model_from_dict(random_tree_dict(rng, 4, n_points=1))
    loads = [ExternalLoad("p", model.points[0].frame, model.points[0].position)]
    assert isinstance(make_dynamics(model), SpatialDynamics)
    assert isinstance(make_dynamics(model, loads, formulation="spatial"), SpatialDynamics)
    lag = make_dynamics(model, loads, gravity=(0, 0, -1), formulation="lagrangian")
    assert type(lag) is Dynamics and lag.loads == tuple(loads) and lag.gravity == (0.0, 0.0, -1.0)
    with pytest.raises(ValueError, match="formulation"):
        make_dynamics(model, formulation="newton")
    for bad in (model.ndof, -1, True, 1.5):
        with pytest.raises(ValueError, match="frame"):
            SpatialDynamics(model, loads=[ExternalLoad("bad", bad)])
    with pytest.raises(ValueError, match="frame"):
        SpatialDynamics(model).wrench_tau(model.ndof, np.zeros(3), np.zeros(3))


def test_smaller_graph_than_lagrangian():
    """The point of the formulation: fewer SX instructions for the ID and its Jacobian."""
    model = model_from_dict(humanoid_tree_dict(np.random.default_rng(211)))
    sp, ref = SpatialDynamics(model), Dynamics(model)
    n_sp, n_ref = sp.inverse_dynamics.n_instructions(), ref.inverse_dynamics.n_instructions()
    assert n_sp < 0.6 * n_ref, (n_sp, n_ref)


# -- the 55-DOF whole-body model ----------------------------------------------------------
WHOLEBODY = MODELS / "wholebody.yaml"


@pytest.fixture(scope="module")
def wholebody_case():
    if not WHOLEBODY.exists():
        pytest.skip(f"{WHOLEBODY} does not exist")
    return Case(load_model(WHOLEBODY), pinocchio=_has_pinocchio())


def test_wholebody(wholebody_case):
    case = wholebody_case
    assert case.model.ndof == 55
    rng = np.random.default_rng(212)
    n, nl = case.model.ndof, len(case.loads)
    for _ in range(3):
        q = case.model.neutral + rng.uniform(-0.5, 0.5, n)
        qd, qdd = rng.uniform(-2, 2, n), rng.uniform(-10, 10, n)
        f, h = rng.normal(size=(3, nl)) * 100, rng.normal(size=(3, nl)) * 10
        _close(case.sp_free.tau(q, qd, qdd), case.ref.tau(q, qd, qdd), what="wholebody no loads vs lagrangian")
        _close(case.sp.tau(q, qd, qdd, f, h), case.ref.tau(q, qd, qdd, f, h), what="wholebody loads vs lagrangian")
        if case.twin is not None:
            _close(case.sp_free.tau(q, qd, qdd), case.rnea(q, qd, qdd), what="wholebody no loads vs pinocchio")
            _close(case.sp.tau(q, qd, qdd, f, h), case.rnea(q, qd, qdd, f, h), what="wholebody loads vs pinocchio")
        for a, b in zip(case.sp.points(q, qd, qdd), case.ref.points(q, qd, qdd)):
            _close(a, b, rtol=1e-12, what="wholebody points")
        for a, b in zip(case.sp.com(q, qd, qdd), case.ref.com(q, qd, qdd)):
            _close(a, b, rtol=1e-12, what="wholebody com")
        for a, b in zip(case.sp.frames(q), case.ref.frames(q)):
            _close(a, b, rtol=1e-12, what="wholebody frames")


@needs_pin
def test_wholebody_derivatives(wholebody_case):
    """d tau/d(q, qd, qdd) of the 55-DOF spatial ID (AD and id_derivatives) vs
    pinocchio.computeRNEADerivatives."""
    import pinocchio as pin

    case = wholebody_case
    dyn = case.sp_free
    tau = dyn.inverse_dynamics(dyn.q, dyn.qd, dyn.qdd)
    jac = ca.Function("d", [dyn.q, dyn.qd, dyn.qdd], [ca.jacobian(tau, v) for v in (dyn.q, dyn.qd, dyn.qdd)])
    rng = np.random.default_rng(213)
    n, tw = case.model.ndof, case.twin
    q = case.model.neutral + rng.uniform(-0.5, 0.5, n)
    qd, qdd = rng.uniform(-2, 2, n), rng.uniform(-10, 10, n)
    ours = [np.asarray(x) for x in jac(q, qd, qdd)]
    closed = [np.asarray(x) for x in dyn.id_derivatives(q, qd, qdd)]
    ref = [np.array(x) for x in pin.computeRNEADerivatives(tw.model, tw.data, tw.to_pin(q), tw.to_pin(qd), tw.to_pin(qdd))]
    ref[2] = np.triu(ref[2]) + np.triu(ref[2], 1).T
    for name, a, c, b in zip(("dtau/dq", "dtau/dqd", "dtau/dqdd"), ours, closed, ref):
        _close(a, tw.from_pin(b), what=f"AD {name}")
        _close(c, tw.from_pin(b), what=f"closed-form {name}")
        _close(c, a, what=f"closed-form vs AD {name}")
    # the point of the closed form: a smaller graph than AD of the RNEA
    assert dyn.id_derivatives.n_instructions() < 0.7 * jac.n_instructions()
    for k in range(3):
        assert dyn.id_derivatives.sparsity_out(k) == jac.sparsity_out(k), k


@pytest.mark.slow
def test_drop_in_for_existing_helpers():
    """Code written for Dynamics runs unchanged on SpatialDynamics (the forward-dynamics
    helper of tasks.truth: symbolic calls, ca.jacobian w.r.t. the `qdd` attribute), and
    wrench_tau works on MX with an explicit q."""
    from predyn.tasks.truth import forward_dynamics_function

    rng = np.random.default_rng(214)
    model = model_from_dict(random_tree_dict(rng, 6, floating=True, n_points=1))
    n = model.ndof
    fixed = model_from_dict(random_tree_dict(rng, 6, n_points=1))
    fd_sp, fd_ref = forward_dynamics_function(SpatialDynamics(fixed)), forward_dynamics_function(Dynamics(fixed))
    q, qd, tau = random_state(rng, fixed.ndof)
    _close(np.asarray(fd_sp(q, qd, tau)), np.asarray(fd_ref(q, qd, tau)), rtol=1e-8, what="forward dynamics")
    sp = SpatialDynamics(model)
    qm, cm, fm = ca.MX.sym("q", n), ca.MX.sym("c", 3), ca.MX.sym("f", 3)
    fun = ca.Function("w", [qm, cm, fm], [sp.wrench_tau(n - 1, cm, fm, q=qm)])
    q = rng.uniform(-1, 1, n)
    c, f = rng.normal(size=3), rng.normal(size=3)
    _close(np.asarray(fun(q, c, f)), np.asarray(sp.wrench_tau(n - 1, c, f, q=q)), rtol=1e-14, what="MX")
    with pytest.raises(TypeError, match="MX"):
        sp.wrench_tau(n - 1, cm, fm)


# -- closed-form derivatives of the load-free ID ---------------------------------------------
def test_id_derivatives_vs_ad_and_pinocchio(case):
    """id_derivatives (closed form) = CasADi AD of the ID = pinocchio.computeRNEADerivatives."""
    dyn = case.sp_free
    n = case.model.ndof
    jac = None
    if n <= 20 or case.twin is None:  # (the 55-DOF AD Jacobian is compared in test_wholebody_derivatives)
        tau = dyn.inverse_dynamics(dyn.q, dyn.qd, dyn.qdd)
        jac = ca.Function("d", [dyn.q, dyn.qd, dyn.qdd], [ca.jacobian(tau, v) for v in (dyn.q, dyn.qd, dyn.qdd)])
        for k in range(3):  # same sparsity as AD (what a solver's Jacobian pattern is built from)
            assert dyn.id_derivatives.sparsity_out(k) == jac.sparsity_out(k), k
    rng = np.random.default_rng(215)
    for _ in range(3):
        q, qd, qdd = random_state(rng, n)
        ours = [np.asarray(x) for x in dyn.id_derivatives(q, qd, qdd)]
        if jac is not None:
            for name, a, b in zip(("dtau/dq", "dtau/dqd", "dtau/dqdd"), ours, jac(q, qd, qdd)):
                _close(a, np.asarray(b), what=f"{name} vs AD")
        if case.twin is not None:
            import pinocchio as pin

            tw = case.twin
            ref = [np.array(x) for x in pin.computeRNEADerivatives(tw.model, tw.data, tw.to_pin(q), tw.to_pin(qd), tw.to_pin(qdd))]
            ref[2] = np.triu(ref[2]) + np.triu(ref[2], 1).T
            for name, a, b in zip(("dtau/dq", "dtau/dqd", "dtau/dqdd"), ours, ref):
                _close(a, tw.from_pin(b), what=f"{name} vs pinocchio")


def test_id_derivatives_gravity_override_and_fd():
    rng = np.random.default_rng(216)
    model = model_from_dict(random_tree_dict(rng, 9, floating=True, prismatic_fraction=0.4, n_points=0))
    dyn = SpatialDynamics(model, gravity=(2.0, -5.0, 1.0))
    n = model.ndof
    x0 = np.concatenate(random_state(rng, n))
    j_fd = _central(lambda xx: dyn.tau(xx[:n], xx[n : 2 * n], xx[2 * n :]), x0, 1e-5)
    ours = np.hstack([np.asarray(x) for x in dyn.id_derivatives(x0[:n], x0[n : 2 * n], x0[2 * n :])])
    _close(ours, j_fd, rtol=1e-6, what="id_derivatives vs central differences")
