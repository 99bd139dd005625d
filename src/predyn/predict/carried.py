"""A box carried by both hands (book ch. 8, FORMULATION sec. 10): a rigid body with its own
mass and inertia whose pose follows the hands, and the reaction it puts on them.

Box frame: origin at the box's centre; x along its depth (the handles' direction: forward
when the box stands level in front of the body), y up its height, z across its width
(right). The handles are on the two side faces, `handle_height` (m) above the centre
(0: at the centre's height), so the box centre is the midpoint of the two hand points less
handle_height along the box's y axis, the hand distance is the box's width and the box's
z axis is the line from the left hand to the right one. The box is carried upright (its y
axis the vertical made orthogonal to z: no pitch about its width axis), since the palms on
its side faces can turn against it about their normals: a rigid grasp would need ~90 deg
of wrist motion between a box at the floor (arms hanging) and one at the chest (forearms
forward), beyond the wrists' range (measured: the start or the end posture is infeasible
with a rigid grasp). The hands' axes are fixed vectors of their frames from the neutral
posture (palms medial, fingers down).

The box's motion needs the force F = m (a_c - g) and the moment about its centre
M = I_w alpha + omega x I_w omega (I_w = R I_box R^T); the hands supply them in equal
shares, so each hand carries the load -F/2 at its point and the free moment -M/2 (the
shares' moments about the centre cancel because the centre is the hands' midpoint). The
moment is optional (`rotational`): an upright box turns only with the hand line, so in a
sagittal lift M is small next to the hands' torques, while its second derivatives stall
the optimal stage (measured: 300 iterations without convergence, 50 without it);
`moment_on_grid` reports the neglected M of a solution. How
two hands share a load held between them is statically indeterminate; equal shares are
the symmetric choice of a symmetric lift.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from predyn.dynamics.protocol import DynamicsModel


def box_inertia(mass, size):
    """(3, 3) inertia (kg m^2) about the centre of a solid box, box frame; size (depth x,
    height y, width z) in m."""
    d, h, w = (float(v) for v in size)
    m = float(mass)
    return np.diag([m * (h * h + w * w) / 12.0, m * (d * d + w * w) / 12.0, m * (d * d + h * h) / 12.0])


def _box_rotation(line):
    """Box-to-global rotation (3, 3) from the hand line (left hand to right hand, (3,)):
    z along it, y the vertical made orthogonal to it, x = y x z."""
    z = line / ca.norm_2(line)
    up = ca.DM([0.0, 1.0, 0.0])
    y = up - ca.dot(up, z) * z
    y = y / ca.norm_2(y)
    return ca.horzcat(ca.cross(y, z), y, z)


def _angular_function():
    """Function (line, line_dot, line_ddot) -> (omega, alpha) (global rad/s, rad/s^2) of
    the box whose rotation _box_rotation(line) follows the hand line: skew(omega) =
    dR/dt R^T and alpha its time derivative, by forward derivatives over the 9 numbers
    of the line's motion (cheap next to differentiating the hand frame's rotation)."""
    d, dd, ddd = (ca.SX.sym(s, 3) for s in ("d", "dd", "ddd"))
    r = _box_rotation(d)
    rd = ca.reshape(ca.jtimes(ca.vec(r), d, dd), 3, 3)
    w = ca.mtimes(rd, r.T)
    omega = ca.vertcat(w[2, 1], w[0, 2], w[1, 0])
    alpha = ca.jtimes(omega, ca.vertcat(d, dd), ca.vertcat(dd, ddd))
    return ca.Function("box_angular", [d, dd, ddd], [omega, alpha], ["line", "line_dot", "line_ddot"], ["omega", "alpha"])


@dataclass(frozen=True)
class CarriedBox:
    """mass (kg); size (depth, height, width) m; the model's hand points and the right
    hand's frame (joint index) with its palm normal and tangent in that frame; gravity (3,)
    m/s^2 global."""

    mass: float
    size: tuple
    hand_r: str
    hand_l: str
    frame_r: int
    frame_l: int
    axes_local: dict  # side -> (palm normal (3,), tangent (3,)) in that hand's frame
    gravity: tuple
    rotational: bool = False  # include I alpha + omega x I omega in the hands' load
    angular: object = field(default=None, compare=False, repr=False)  # _angular_function()
    handle_height: float = 0.0  # m, the handles above the box's centre

    @classmethod
    def for_model(cls, model, dyn: DynamicsModel, mass, size, hand_r="hand_r", hand_l="hand_l", rotational=False, handle_height=0.0):
        """The box held by the model's hand points, the hand axes from the neutral posture
        (palms medial: the right one to -z, the left one to +z; fingers down)."""
        frames = {"r": model.point(hand_r).frame, "l": model.point(hand_l).frame}
        rots = np.asarray(dyn.frames(model.neutral)[1])
        axes = {}
        for side, medial in (("r", -1.0), ("l", 1.0)):
            rot = rots[:, frames[side]].reshape(3, 3, order="F")
            axes[side] = (tuple(rot.T @ np.array([0.0, 0.0, medial])), tuple(rot.T @ np.array([0.0, -1.0, 0.0])))
        return cls(float(mass), tuple(float(v) for v in size), hand_r, hand_l, frames["r"], frames["l"], axes,
                   tuple(float(g) for g in model.gravity), bool(rotational), _angular_function(), float(handle_height))

    def handle_targets(self, centre):
        """{'r', 'l'}: the hand points (3,) m of an upright box whose centre is at `centre`."""
        c = np.asarray(centre, float) + np.array([0.0, self.handle_height, 0.0])
        half = np.array([0.0, 0.0, 0.5 * self.width])
        return {"r": c + half, "l": c - half}

    @property
    def width(self):
        return self.size[2]

    @property
    def inertia(self):
        return box_inertia(self.mass, self.size)

    # -- at a node -------------------------------------------------------------------------
    def pose(self, d):
        """(centre (3,), rotation (3, 3) box to global) at node d (NodeData)."""
        def compute():
            p_r, p_l = d.position(self.hand_r), d.position(self.hand_l)
            rot = _box_rotation(p_r - p_l)
            mid = 0.5 * (p_r + p_l)
            return (mid - self.handle_height * rot[:, 1] if self.handle_height else mid), rot
        return d.memo("box_pose", compute)

    def hand_axes(self, d, side):
        """(normal, tangent) of one hand at node d, global unit vectors: the palm normal
        (pointing at the box when held) and the fingers' direction. The left hand's are the
        right hand's mirrored (the left palm's normal points right)."""
        r = d.rotation(self.frame_r if side == "r" else self.frame_l)
        n_loc, t_loc = self.axes_local[side]
        return ca.mtimes(r, ca.DM(n_loc)), ca.mtimes(r, ca.DM(t_loc))

    def _angular(self, d):
        """(omega, alpha) of the box at node d, global rad/s, rad/s^2."""
        a, b = self.hand_r, self.hand_l
        return d.memo("box_angular", lambda: self.angular(d.position(a) - d.position(b), d.velocity(a) - d.velocity(b),
                                                          d.acceleration(a) - d.acceleration(b)))

    def wrench(self, d):
        """(F, M): force (N) on the box and moment (N m) about the hands' midpoint the hands
        apply to it (about the centre when the handles are at its height)."""
        def compute():
            # the centre's acceleration as the hands' midpoint's: exact for handles at the
            # centre's height; with handles above it, the box's y axis turns only with the
            # hand line's tilt (an upright box), whose rate terms are neglected
            a_c = 0.5 * (d.acceleration(self.hand_r) + d.acceleration(self.hand_l))
            F = self.mass * (a_c - ca.DM(self.gravity))
            M = ca.SX.zeros(3)
            if self.handle_height:
                # F acts at the centre, handle_height below the hands' midpoint: its moment
                # about the midpoint is carried by the hands as a free moment
                _, rot = self.pose(d)
                M = ca.cross(-self.handle_height * rot[:, 1], F)
            if not self.rotational:
                return F, M
            _, rot = self.pose(d)
            omega, alpha = self._angular(d)
            i_w = ca.mtimes(rot, ca.mtimes(ca.DM(self.inertia), rot.T))
            M = M + ca.mtimes(i_w, alpha) + ca.cross(omega, ca.mtimes(i_w, omega))
            return F, M
        return d.memo("box_wrench", compute)

    def hand_load(self, d):
        """The box's reaction on one hand (equal shares): (force (3,), free moment (3,))."""
        F, M = self.wrench(d)
        return -0.5 * F, -0.5 * M

    def corners(self, centre, rot):
        """(3, 8) global corners (numeric) of the box at a pose."""
        half = 0.5 * np.asarray(self.size)
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float).T
        return np.asarray(centre, float).reshape(3, 1) + np.asarray(rot, float) @ (signs * half[:, None])


def moment_on_grid(box, t, centre, rot):
    """The moment (N m, (3, N)) the box's rotation needs, I_w alpha + omega x I_w omega,
    from central differences of its numeric pose over a time grid t (N,) s; centre (3, N)
    m, rot (N, 3, 3)."""
    t = np.asarray(t, float)
    rot = np.asarray(rot, float)
    dr = np.gradient(rot, t, axis=0)
    omega = np.array([(dr[k] @ rot[k].T)[[2, 0, 1], [1, 2, 0]] for k in range(len(t))])
    alpha = np.gradient(omega, t, axis=0)
    out = []
    for k in range(len(t)):
        i_w = rot[k] @ box.inertia @ rot[k].T
        out.append(i_w @ alpha[k] + np.cross(omega[k], i_w @ omega[k]))
    return np.array(out).T
