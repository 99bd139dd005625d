"""Shared test fixtures and helpers.

Generic helpers live here as plain functions (so benchmarks can import this file by path)
and are exposed to tests as fixtures:

- ``random_tree_dict(rng, n, ...)``: a random branched DH tree in the skeleton file format
  (a dict for ``predyn.model.skeleton.model_from_dict``), mixed revolute/prismatic joints,
  random origins, DH parameters, masses, COMs and SPD inertias; optionally rooted on a
  6-DOF virtual branch (3 prismatic along global X, Y, Z + 3 revolute).
- ``dh_numpy(theta, d, a, alpha)``, ``rpy_numpy(r, p, y)``: plain numpy transforms, written
  independently of ``predyn.dynamics.recursive`` so tests can use them as oracles.
- ``PinocchioTwin(skeleton)``: the same tree as a ``pinocchio.Model`` (test-only dependency).

Other developers may add fixtures below; keep this file generic.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]
MODELS = REPO / "config" / "models"


# -- plain numpy transforms (independent of the code under test) ------------------------
def rot_x(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]], float)


def rot_y(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]], float)


def rot_z(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]], float)


def homogeneous(rot=None, xyz=None):
    t = np.eye(4)
    if rot is not None:
        t[:3, :3] = rot
    if xyz is not None:
        t[:3, 3] = xyz
    return t


def rpy_numpy(r, p, y):
    """Fixed-axis roll-pitch-yaw: Rz(y) Ry(p) Rx(r) (the skeleton schema's convention)."""
    return rot_z(y) @ rot_y(p) @ rot_x(r)


def matrix_to_rpy(rot):
    """Inverse of rpy_numpy (handles the pitch = +-pi/2 singularity)."""
    p = np.arcsin(-np.clip(rot[2, 0], -1.0, 1.0))
    if abs(np.cos(p)) > 1e-9:
        r = np.arctan2(rot[2, 1], rot[2, 2])
        y = np.arctan2(rot[1, 0], rot[0, 0])
    else:  # gimbal lock: set roll = 0
        r = 0.0
        y = np.arctan2(-rot[0, 1], rot[1, 1])
    assert np.allclose(rpy_numpy(r, p, y), rot, atol=1e-12)
    return float(r), float(p), float(y)


def dh_numpy(theta, d, a, alpha):
    """Rz(theta) Tz(d) Tx(a) Rx(alpha) as a product of elementary transforms."""
    return homogeneous(rot_z(theta)) @ homogeneous(xyz=[0, 0, d]) @ homogeneous(xyz=[a, 0, 0]) @ homogeneous(rot_x(alpha))


# -- random trees -----------------------------------------------------------------------
def _random_inertia(rng, scale):
    """Random SPD inertia tensor (about the COM) as [Ixx, Iyy, Izz, Ixy, Ixz, Iyz]."""
    a = rng.normal(size=(3, 3))
    m = scale * (a @ a.T + 0.1 * np.eye(3))
    return [m[0, 0], m[1, 1], m[2, 2], m[0, 1], m[0, 2], m[1, 2]]


VIRTUAL_BRANCH = ("tx", "ty", "tz", "rx", "ry", "rz")


def virtual_branch_joints(rng=None, random_origin=False):
    """6-DOF virtual branch: prismatic along global X, Y, Z, then revolute about global
    X, Y, Z (at the origin of the translated frame), all massless. Angles in rad.

    Each joint's origin rotates the parent frame so that the joint axis (z of A_p*origin)
    is the intended global axis at q = 0 for the rotations (for the translations at any q,
    since they precede the rotations). With ``random_origin`` the last joint (rz) gets a
    random origin offset so the rotation point differs from the translated point.
    """
    # frame after each DH transform is A_p * origin (dh is identity: a = alpha = 0)
    # global axis -> rotation mapping z to that axis
    z_to = {"x": [0.0, np.pi / 2, 0.0], "y": [-np.pi / 2, 0.0, 0.0], "z": [0.0, 0.0, 0.0]}
    joints, parent, r_prev = [], None, np.eye(3)
    for name in VIRTUAL_BRANCH:
        axis = name[1]
        r_target = rpy_numpy(*z_to[axis])
        r_origin = r_prev.T @ r_target  # A_p rotation is r_prev (DH is identity at q = 0)
        r, p, y = matrix_to_rpy(r_origin)
        xyz = [0.0, 0.0, 0.0]
        if random_origin and rng is not None and name == "rz":
            xyz = list(rng.uniform(-0.2, 0.2, 3))
        joints.append(
            {
                "name": name,
                **({"parent": parent} if parent else {}),
                "type": "prismatic" if name[0] == "t" else "revolute",
                "origin": {"xyz": xyz, "rpy": [float(r), float(p), float(y)]},
                "dh": {"theta": 0.0, "d": 0.0, "a": 0.0, "alpha": 0.0},
                "limits": [-10.0, 10.0],
                "link": {"mass": 0.0},
            }
        )
        parent, r_prev = name, r_target
    return joints


def random_tree_dict(
    rng,
    n,
    *,
    prismatic_fraction=0.3,
    floating=False,
    massless_fraction=0.1,
    gravity=(0.0, -9.8062, 0.0),
    n_points=3,
    name="random_tree",
):
    """A random branched DH tree in the skeleton dict format (angle_unit rad).

    n: number of joints besides the virtual branch (floating=True adds 6 in front, the
    first real joint hangs on the branch's last frame). Parents are random earlier joints
    (so the tree branches), joint types mixed, origins/DH/links random, some massless links.
    Points: ``n_points`` random points on random frames (for external loads).
    """
    joints = virtual_branch_joints(rng, random_origin=True) if floating else []
    base = [j["name"] for j in joints]
    names = []
    for k in range(n):
        nm = f"j{k}"
        candidates = names + (base[-1:] if floating else [None])
        par = candidates[rng.integers(len(candidates))]
        prismatic = rng.random() < prismatic_fraction
        if rng.random() < massless_fraction:
            link = {"mass": 0.0}
        else:
            link = {
                "mass": float(rng.uniform(0.2, 5.0)),
                "com": [float(c) for c in rng.uniform(-0.3, 0.3, 3)],
                "inertia": [float(v) for v in _random_inertia(rng, 0.02)],
            }
        j = {
            "name": nm,
            "type": "prismatic" if prismatic else "revolute",
            "origin": {
                "xyz": [float(c) for c in rng.uniform(-0.3, 0.3, 3)],
                "rpy": [float(c) for c in rng.uniform(-np.pi, np.pi, 3)],
            },
            "dh": {
                "theta": float(rng.uniform(-np.pi, np.pi)),
                "d": float(rng.uniform(-0.3, 0.3)),
                "a": float(rng.uniform(-0.4, 0.4)),
                "alpha": float(rng.uniform(-np.pi, np.pi)),
            },
            "limits": [-10.0, 10.0],
            "link": link,
        }
        if par is not None:
            j["parent"] = par
        joints.append(j)
        names.append(nm)
    # list in shuffled order (the loader must sort parents first)
    order = rng.permutation(len(joints))
    all_names = [j["name"] for j in joints]
    points = [
        {
            "name": f"p{k}",
            "frame": all_names[rng.integers(len(all_names))] if not floating else names[rng.integers(len(names))],
            "position": [float(c) for c in rng.uniform(-0.3, 0.3, 3)],
            "kind": "load",
        }
        for k in range(n_points)
    ]
    return {
        "name": name,
        "angle_unit": "rad",
        "gravity": [float(g) for g in gravity],
        "joints": [joints[i] for i in order],
        "points": points,
    }


HUMANOID_BRANCHES = {
    # branch: (parent joint of the branch's first stack, [DOFs per anatomical joint])
    "spine": ("rz", [3, 3, 3, 3]),
    "rleg": ("rz", [3, 1, 2, 1]),
    "lleg": ("rz", [3, 1, 2, 1]),
    "rarm": ("spine_3_2", [2, 3, 2, 2]),
    "larm": ("spine_3_2", [2, 3, 2, 2]),
    "head": ("spine_3_2", [3, 2]),
}


def humanoid_tree_dict(rng, gravity=(0.0, -9.8062, 0.0)):
    """A random 55-DOF tree with the whole-body model's topology (FORMULATION sec. 2):
    the 6-DOF virtual branch (pelvis mass on its last frame), spine 4x3, legs 3+1+2+1,
    arms 2+3+2+2, head 3+2. Each anatomical joint is a stack of revolute DH joints with
    alpha = +-90 deg and a = 0 at one point, the segment's mass on the stack's last frame and
    the segment length as that frame's `a`. Parameters (lengths, masses, inertias, origins)
    are random; angles in deg with exact multiples of 90 where a DH model would have them.
    """
    joints = virtual_branch_joints()
    for j in joints:  # to degrees
        j["origin"]["rpy"] = [float(np.degrees(v)) for v in j["origin"]["rpy"]]
    joints[-1]["link"] = {
        "segment": "pelvis",
        "mass": float(rng.uniform(8, 12)),
        "com": [0.0, float(rng.uniform(0.0, 0.05)), 0.0],
        "inertia": [float(v) for v in _random_inertia(rng, 0.01)],
    }
    for branch, (parent, stacks) in HUMANOID_BRANCHES.items():
        for s, ndof in enumerate(stacks):
            for k in range(ndof):
                last = k == ndof - 1
                name = f"{branch}_{s}_{k}"
                j = {
                    "name": name,
                    "parent": parent,
                    "type": "revolute",
                    "dh": {
                        "theta": float(rng.choice([0.0, 90.0, -90.0])),
                        "d": 0.0,
                        "a": 0.0,
                        "alpha": 0.0 if last else float(rng.choice([90.0, -90.0])),
                    },
                    "limits": [-180.0, 180.0],
                    "link": {"mass": 0.0},
                }
                if k == 0:
                    j["origin"] = {
                        "xyz": [float(c) for c in rng.uniform(-0.15, 0.15, 3)],
                        "rpy": [float(rng.choice([0.0, 90.0, -90.0])) for _ in range(3)],
                    }
                if last:
                    length = float(rng.uniform(0.05, 0.45))
                    j["dh"]["a"] = length
                    j["link"] = {
                        "segment": f"{branch}_{s}",
                        "mass": float(rng.uniform(0.5, 8.0)),
                        "com": [-length * float(rng.uniform(0.3, 0.7)), 0.0, 0.0],
                        "inertia": [float(v) for v in _random_inertia(rng, 0.01)],
                    }
                joints.append(j)
                parent = name
    assert len(joints) == 55
    return {
        "name": "humanoid_random",
        "angle_unit": "deg",
        "gravity": [float(g) for g in gravity],
        "joints": joints,
        "points": [
            {"name": "rfoot", "frame": "rleg_3_0", "position": [0.05, 0.0, 0.0], "kind": "contact"},
            {"name": "lfoot", "frame": "lleg_3_0", "position": [0.05, 0.0, 0.0], "kind": "contact"},
            {"name": "rhand", "frame": "rarm_3_1", "position": [0.0, 0.0, 0.0], "kind": "hand"},
            {"name": "lhand", "frame": "larm_3_1", "position": [0.0, 0.0, 0.0], "kind": "hand"},
        ],
    }


def virtual_branch_indices(skeleton):
    """Indices of the 6-DOF virtual branch: the root joint and its single-child chain.
    Raises AssertionError with a message if the model has no such branch."""
    roots = [j.index for j in skeleton.joints if j.parent < 0]
    assert len(roots) == 1, f"{skeleton.name}: expected one root (the virtual branch), got {len(roots)}"
    chain = [roots[0]]
    while len(chain) < 6:
        kids = skeleton.children(chain[-1])
        assert len(kids) == 1, f"{skeleton.name}: virtual branch must be a 6-joint chain at the root"
        chain.append(kids[0])
    types = [skeleton.joints[i].type for i in chain]
    assert types == ["prismatic"] * 3 + ["revolute"] * 3, f"{skeleton.name}: virtual branch types {types}"
    masses = [skeleton.joints[i].link.mass for i in chain[:5]]
    assert all(m == 0 for m in masses), f"{skeleton.name}: mass on the virtual branch before its last frame: {masses}"
    return chain


def random_state(rng, n, scale=1.0):
    """Random (q, qd, qdd), each (n,)."""
    return tuple(scale * rng.uniform(-1.5, 1.5, n) for _ in range(3))


# -- pinocchio --------------------------------------------------------------------------
def remainder(joint):
    """Fixed transform from the Pinocchio joint frame to our frame i.

    Ours: A_i = A_p * origin * Rz(q + theta0) Tz(d0) Tx(a) Rx(alpha) (revolute) or
    A_p * origin * Rz(theta0) Tz(q + d0) Tx(a) Rx(alpha) (prismatic). Since Rz(q+theta0) =
    Rz(q) Rz(theta0) and Rz(theta0) commutes with Tz(q), both are
    A_p * origin * [Rz(q) or Tz(q)] * R with R = Rz(theta0) Tz(d0) Tx(a) Rx(alpha).
    """
    return dh_numpy(joint.theta, joint.d, joint.a, joint.alpha)


class PinocchioTwin:
    """The skeleton as a pinocchio.Model (test-only dependency).

    Joints are added in depth-first order (Pinocchio's derivative and CRBA algorithms
    assume each subtree occupies a contiguous index range; predyn's loader stores joints
    parents-first, which is not necessarily depth-first). ``order[k]`` is predyn's joint
    index of Pinocchio's q/v index k; ``jid[i]`` is Pinocchio's joint id of predyn joint i.
    Joint placement (relative to the parent Pinocchio joint frame) = R_parent * origin_i;
    body placement (frame i relative to the joint frame) = R_i = ``rem[i]`` (4x4).
    """

    def __init__(self, skeleton):
        import pinocchio as pin

        self.skeleton = skeleton
        model = pin.Model()
        model.gravity = pin.Motion(np.concatenate([np.asarray(skeleton.gravity, float), np.zeros(3)]))
        self.rem = [remainder(j) for j in skeleton.joints]
        order, stack = [], [j.index for j in reversed(skeleton.joints) if j.parent < 0]
        while stack:
            i = stack.pop()
            order.append(i)
            stack.extend(reversed(skeleton.children(i)))
        self.order = np.array(order)
        self.jid = np.zeros(skeleton.ndof, int)
        for i in order:
            j = skeleton.joints[i]
            origin = np.asarray(j.origin, float)
            placement = origin if j.parent < 0 else self.rem[j.parent] @ origin
            jm = pin.JointModelRZ() if j.revolute else pin.JointModelPZ()
            parent = 0 if j.parent < 0 else int(self.jid[j.parent])
            self.jid[i] = model.addJoint(parent, jm, pin.SE3(placement[:3, :3], placement[:3, 3]), j.name)
            lk = j.link
            inertia = pin.Inertia(float(lk.mass), np.asarray(lk.com, float), np.asarray(lk.inertia_com, float))
            r = self.rem[i]
            model.appendBodyToJoint(int(self.jid[i]), inertia, pin.SE3(r[:3, :3], r[:3, 3]))
        assert list(self.jid[self.order]) == list(range(1, skeleton.ndof + 1))
        self.model = model
        self.data = model.createData()

    def to_pin(self, x):
        """predyn-ordered vector -> Pinocchio order."""
        return np.asarray(x, float)[self.order]

    def from_pin(self, x):
        """Pinocchio-ordered vector (or square matrix) -> predyn order."""
        x = np.asarray(x)
        out = np.empty_like(x)
        if x.ndim == 1:
            out[self.order] = x
        else:
            out[np.ix_(self.order, self.order)] = x
        return out

    def frame(self, i):
        """Global 4x4 transform of predyn frame i after pinocchio.forwardKinematics."""
        return self.data.oMi[int(self.jid[i])].homogeneous @ self.rem[i]


def fk_numpy(skeleton, q):
    """Global 4x4 frame transforms A_i (list, joint order), plain numpy, written from the
    schema's definition A_i = A_p * origin_i * Rz(theta) Tz(d) Tx(a) Rx(alpha)."""
    frames = []
    for j in skeleton.joints:
        theta = j.theta + (q[j.index] if j.revolute else 0.0)
        d = j.d + (0.0 if j.revolute else q[j.index])
        a_p = np.eye(4) if j.parent < 0 else frames[j.parent]
        frames.append(a_p @ np.asarray(j.origin, float) @ dh_numpy(theta, d, j.a, j.alpha))
    return frames


# -- fixtures ---------------------------------------------------------------------------
@pytest.fixture
def rng():
    """A seeded numpy Generator (reproducible failures)."""
    return np.random.default_rng(20240611)


@pytest.fixture(scope="session")
def models_dir():
    return MODELS


# -- assembled NLPs: derivatives against AD and central differences ---------------------
def assert_nlp_derivatives(nlp, xv, pv, lfv, lgv, e=1e-6):
    """An AssembledNLP's gradient, constraint Jacobian and Lagrangian Hessian at (xv, pv)
    (multipliers lfv, lgv) equal CasADi's AD of its f and g, and the first two central
    differences of f and g with step e."""
    import casadi as ca

    n_x, n_p = len(xv), len(pv)
    x, p = ca.MX.sym("x", n_x), ca.MX.sym("p", n_p)
    lf, lg = ca.MX.sym("lf"), ca.MX.sym("lg", nlp.n_constraints)
    f, g = nlp.fg(x, p)
    ad_grad = ca.Function("g", [x, p], [ca.gradient(f, x)])
    ad_jac = ca.Function("j", [x, p], [ca.jacobian(g, x)])
    ad_hess = ca.Function("h", [x, p, lf, lg], [ca.hessian(lf * f + ca.dot(lg, g), x)[0]])
    gf = np.asarray(nlp.derivatives["grad_f"](xv, pv)[1]).ravel()
    jg = np.asarray(ca.densify(nlp.derivatives["jac_g"](xv, pv)[1]))
    H = np.asarray(ca.densify(nlp._hessian()(xv, pv, lfv, lgv)))
    H = np.triu(H) + np.triu(H, 1).T
    np.testing.assert_allclose(gf, np.asarray(ad_grad(xv, pv)).ravel(), rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(jg, np.asarray(ca.densify(ad_jac(xv, pv))), rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(H, np.asarray(ca.densify(ad_hess(xv, pv, lfv, lgv))), rtol=1e-9, atol=1e-9)
    fd_grad, fd_jac = np.zeros(n_x), np.zeros_like(jg)
    for k in range(n_x):
        d = np.zeros(n_x)
        d[k] = e
        fp, gp = (np.asarray(v).ravel() for v in nlp.fg(xv + d, pv))
        fm, gm = (np.asarray(v).ravel() for v in nlp.fg(xv - d, pv))
        fd_grad[k] = (fp - fm)[0] / (2 * e)
        fd_jac[:, k] = (gp - gm) / (2 * e)
    np.testing.assert_allclose(gf, fd_grad, rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(jg, fd_jac, rtol=1e-6, atol=1e-6)
