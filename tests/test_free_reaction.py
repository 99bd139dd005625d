"""A free double support (phase `reaction: free`): each foot's own ground wrench, the
touch-down foot's from the Layout's extra channels, the other foot's the rest.

Oracles: the book's split (predyn.dynamics.ground) fed in as the channels gives the split's
torques; the moment-form rows equal the ZMP-form margins and free-moment rows times F_y;
the channels' bounds follow the B-spline's support; bad phase tables name the field."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
import yaml

from predyn.dynamics import ground, make_dynamics
from predyn.errors import InputError
from predyn.model import load_model
from predyn.predict.evaluation import Body, NodeData, Parameters, Phase, Support
from predyn.predict.gait_terms import FREE_MOMENT_F0_BW, FootCop, FreeMoment, ReactionSwitch
from predyn.tasks.phases import phase_table
from predyn.tasks.body_case import REACTION_BOUND, REACTION_CHANNELS
from predyn.tasks.wholebody import build_wholebody_case, load_wholebody_task

from conftest import REPO

WALKING = REPO / "config" / "tasks" / "walking.yaml"
HEEL = ("heel_med_l", "heel_lat_l")
FRONT = ("ball_med_r", "ball_lat_r", "toe_r")


@pytest.fixture(scope="module")
def body():
    model = load_model(REPO / "config" / "models" / "wholebody.yaml")
    return Body(model, make_dynamics(model), list(range(model.ndof)), model.neutral, Parameters(), extra_channels=REACTION_CHANNELS)


def _phase(model, reaction):
    sup = (Support("l", HEEL, model.point(HEEL[0]).frame), Support("r", FRONT, model.point(FRONT[0]).frame))
    return Phase("double_support", 0.0, 0.2, sup, (), "zmp", (), reaction, "l")


def _state(body, seed):
    rng = np.random.default_rng(seed)
    n = body.model.ndof
    return np.concatenate([body.model.neutral + 0.05 * rng.standard_normal(n), 0.3 * rng.standard_normal(n), 0.3 * rng.standard_normal(n)])


def _functions(body):
    """(split, free) functions of (y, e): tau, the left foot's (F, M_0) and the total wrench."""
    n = body.model.ndof
    y, e, p = ca.SX.sym("y", 3 * n), ca.SX.sym("e", REACTION_CHANNELS), ca.SX.sym("p", 0)
    split = NodeData(body, y, p, _phase(body.model, "split"))
    free = NodeData(body, y, p, _phase(body.model, "free"), e)
    fl, cl, myl = split.grf["l"]
    m_split = ca.cross(ca.vertcat(cl[0], 0.0, cl[1]), fl) + ca.vertcat(0.0, myl, 0.0)  # the left share about the origin
    f_split = ca.Function("split", [y], [split.tau, fl, m_split, *split.wrench])
    f_free = ca.Function("free", [y, e], [free.tau, *free.foot_wrenches["l"], *free.foot_wrenches["r"]])
    return f_split, f_free


@pytest.mark.parametrize("seed", [1, 2])
def test_the_books_split_as_channels_gives_the_splits_torques(body, seed):
    """Channels set to the split's left share (F / bw, M_0 / (bw m)): the same real joint
    torques (the virtual six zero) and the right foot carries the split's right share."""
    f_split, f_free = _functions(body)
    state = _state(body, seed)
    tau_s, fl, ml, F, M0 = (np.asarray(v).ravel() for v in f_split(state))
    bw = body.mass * body.gravity
    e = np.concatenate([fl, ml]) / bw
    tau_f, fa, ma, fb, mb = (np.asarray(v).ravel() for v in f_free(state, e))
    np.testing.assert_allclose(tau_f, tau_s, rtol=1e-9, atol=1e-7 * np.abs(tau_s).max())
    np.testing.assert_allclose(tau_f[body.virtual], 0.0, atol=1e-7 * np.abs(tau_s).max())
    np.testing.assert_allclose(fa + fb, F, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(ma + mb, M0, rtol=1e-12, atol=1e-9)
    # another split of the same wrench: other torques, the virtual six still zero
    tau_o = np.asarray(f_free(state, 0.5 * e)[0]).ravel()
    assert np.abs(tau_o - tau_s).max() > 1.0
    np.testing.assert_allclose(tau_o[body.virtual], 0.0, atol=1e-7 * np.abs(tau_s).max())


def test_moment_form_rows_equal_the_margins_times_the_vertical_force(body):
    """FootCop and FreeMoment on a free double support: each foot's rows are the ZMP-form
    margins (m) and c F_y -+ m_y (N m) of its own wrench times F_y / bw (plus F_0's term);
    ReactionSwitch gives the touch-down foot's wrench at the start, the other's at the end."""
    n = body.model.ndof
    y, e, p = ca.SX.sym("y", 3 * n), ca.SX.sym("e", REACTION_CHANNELS), ca.SX.sym("p", 0)
    ph = _phase(body.model, "free")
    d = NodeData(body, y, p, ph, e)
    order = {"double_support": {"l": list(HEEL), "r": ["ball_med_r", "toe_r", "ball_lat_r"]}}
    cop_term, fm_term = FootCop(mode="path", order=order), FreeMoment(mode="path", ratio=0.01)
    outs = [cop_term.value([d]), fm_term.value([d]), ReactionSwitch().value([d]), ReactionSwitch(at_end=True).value([d])]
    for foot in ("l", "r"):
        f, m = d.foot_wrenches[foot]
        outs += [f, m]
    outs += [ca.vertcat(*[d.position(q)[[0, 2]] for q in (*HEEL, "ball_med_r", "toe_r", "ball_lat_r")]), cop_term.margin_m(d)]
    fun = ca.Function("rows", [y, e], outs)
    bw = body.mass * body.gravity
    state = _state(body, 4)
    pos = {}
    # channels: the left foot loaded at a point on its heel line, the right foot the rest
    heel = np.asarray(ca.Function("h", [y], [ca.horzcat(*[d.position(q) for q in HEEL])])(state))
    on_line = 0.7 * heel[:, 0] + 0.3 * heel[:, 1]
    on_line[1] = 0.0  # on the ground plane, over the heel line: the centre of pressure
    fl = np.array([0.05, 0.4, -0.01]) * bw
    ml = np.cross(on_line, fl) + np.array([0.0, 0.002 * bw, 0.0])
    e0 = np.concatenate([fl, ml]) / bw
    vals = [np.asarray(v).ravel() for v in fun(state, e0)]
    rows_cop, rows_fm, sw0, sw1, fa, ma, fb, mb, xz, margin = vals
    for k, name in enumerate((*HEEL, "ball_med_r", "toe_r", "ball_lat_r")):
        pos[name] = (xz[2 * k], xz[2 * k + 1])
    # the heel line: on the segment (the equality row zero), inside its ends (both positive)
    assert abs(rows_cop[0]) < 1e-9 and rows_cop[1] > 0 and rows_cop[2] > 0
    ax, az, _ = ground.zmp(fa, ma)
    la = np.hypot(pos[HEEL[1]][0] - pos[HEEL[0]][0], pos[HEEL[1]][1] - pos[HEEL[0]][1])
    np.testing.assert_allclose(rows_cop[1], 0.3 * la * fa[1] / bw, rtol=1e-6)  # the COP 30 % along the line from its start
    # the right foot's polygon rows: its ZMP-form margins x F_y / bw
    bx, bz, bmy = ground.zmp(fb, mb)
    o = order["double_support"]["r"]
    margins = [ground.edge_margin(bx, bz, pos[o[k]], pos[o[(k + 1) % 3]]) for k in range(3)]
    np.testing.assert_allclose(rows_cop[3:], np.array(margins) * fb[1] / bw, rtol=1e-9, atol=1e-12)
    # the output check (m): the left foot on its line (0) and inside its ends, the right
    # foot's smallest margin
    np.testing.assert_allclose(margin, min(0.0, min(margins)), atol=1e-9)
    # the free moment rows of each foot: (c (F_y^2 + F_0^2) -+ m_y F_y) / bw
    f0 = FREE_MOMENT_F0_BW * bw
    for k, (f, m) in enumerate(((fa, ma), (fb, mb))):
        _, _, my = ground.zmp(f, m)
        lim = 0.01 * (f[1] ** 2 + f0**2)
        np.testing.assert_allclose(rows_fm[2 * k : 2 * k + 2], [(lim - my * f[1]) / bw, (lim + my * f[1]) / bw], rtol=1e-9)
    np.testing.assert_allclose(sw0, e0, rtol=1e-12)
    np.testing.assert_allclose(sw1, np.concatenate([fb, mb]) / bw, rtol=1e-12)


def _task_file(tmp_path, **phase):
    d = yaml.safe_load(WALKING.read_text())
    d["gait"]["phases"][0].update(phase)
    d["model"] = str(REPO / d["model"])
    path = tmp_path / "walking_free.yaml"
    path.write_text(yaml.safe_dump(d, sort_keys=False))
    return path


def test_the_builder_adds_the_channels_and_the_per_foot_conditions(tmp_path):
    """The step with a free double support: 6 channels in the Layout, their control points
    free where the spline reaches into the double support (u < 0.2) and zero elsewhere;
    foot_cop added for that phase; a reaction switch at each of its ends."""
    task = load_wholebody_task(_task_file(tmp_path, reaction="free", touch_down="l"))
    s = build_wholebody_case(task, "step", root=REPO, overrides={"transcription": {"compile": "none", "control_points": 8}})
    lay = s.layout
    assert lay.extra_channels == REACTION_CHANNELS
    Me = lay.n_control
    k0 = lay.n_active * lay.n_control
    assert s.nlp.lbx.size == k0 + REACTION_CHANNELS * Me
    hi = s.nlp.ubx[k0:].reshape(REACTION_CHANNELS, Me, order="F")
    lo = s.nlp.lbx[k0:].reshape(REACTION_CHANNELS, Me, order="F")
    reach = lay.spline.basis(np.linspace(0.001, 0.199, 50)).max(axis=0) > 0
    np.testing.assert_array_equal(hi, np.where(reach, REACTION_BOUND, 0.0)[None, :].repeat(REACTION_CHANNELS, 0))
    np.testing.assert_array_equal(lo, -hi)
    assert reach[:4].all() and not reach[4:].any()  # 8 control points, knots every 0.2
    cop = [t for t in s.terms if t.kind == "foot_cop"]
    assert len(cop) == 1 and cop[0].phases == ("double_support",)
    names = [g.name for g in s.nlp.groups]
    assert "reaction_switch_double_support_start" in names and "reaction_switch_double_support_end" in names
    # the initial guess starts with the touch-down foot unloaded
    assert np.all(s.layout.unpack(s.layout.pack(s.initial_guess()))["E"] == 0.0)


@pytest.mark.parametrize("phase,field", [({"reaction": "free"}, "touch_down"), ({"reaction": "loose"}, "reaction"),
                                         ({"reaction": "free", "touch_down": "x"}, "touch_down")])
def test_bad_reaction_entries_name_the_field(tmp_path, phase, field):
    d = yaml.safe_load(WALKING.read_text())
    gait = d["gait"]
    gait["phases"][0].update(phase)
    with pytest.raises(InputError, match=rf"gait\.phases\.0\.{field}"):
        phase_table(gait, d["contact_groups"], "walking.yaml")
    # a single support cannot be free either
    gait["phases"][0] = {"name": "double_support", "duration": 0.2, "contacts": ["heel_l"], "reaction": "free", "touch_down": "l"}
    with pytest.raises(InputError, match="double support"):
        phase_table(gait, d["contact_groups"], "walking.yaml")
