"""Whole-body tasks with ground contact (gait: walking, stairs, running; FORMULATION sec. 9,
book ch. 7), the gait plug-in of the one builder (predyn.tasks.body_case): a task file
(schema `wholebody_task.schema.yaml`) lists its phases with their contacts (the step's
table, predyn.tasks.phases); this module gives what is specific to a step: its duration
L / V, its point loads, its phases and support polygons, the start's foot targets and the
mirror map of the symmetry, and its outputs. Run as feasibility (J = constant) then
optimal, warm started by name (predyn.tasks.wholebody_run).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from predyn.dynamics import ExternalLoad
from predyn.dynamics import ground
from predyn.errors import InputError
from predyn.predict.evaluation import independent_rows
from predyn.predict.term_base import TaskData
from predyn.predict.terms import glob_match
from predyn.schemas import read_yaml
from predyn.tasks.body_case import TaskKind, WholeBodySetup, build_body_case, ramped_values
from predyn.tasks.body_task import load_task_cases
from predyn.tasks.phases import build_phases, duration_bounds, end_instant, mirror_name, phase_table, swing_start

LB_TO_KG = 0.45359237


WALKING_CASE_KEYS = ("gait", "transcription", "loads", "terms", "initial", "ipopt", "ipopt_feasible", "ipopt_optimal", "dynamics",
                     "frozen_as_bounds", "body", "passive_moments", "weights_from", "normalise_objectives", "weights", "term_options", "optimal_starts")


def load_wholebody_task(path):
    return load_task_cases(path, "wholebody_task", WALKING_CASE_KEYS)


def is_wholebody_task(path):
    try:
        return read_yaml(path).get("kind") == "wholebody"
    except Exception:  # noqa: BLE001 - not ours to judge here
        return False


@dataclass
class GaitSetup(WholeBodySetup):
    """A built gait case (walking, stairs, running)."""

    @property
    def summary_columns(self):
        """Task-specific columns of summary.parquet."""
        out = {"speed_m_s": float(self.gait["speed_m_s"]), "step_length_m": float(self.gait["step_length_m"])}
        if "rise_m" in self.gait:
            out["rise_m"] = float(self.gait["rise_m"])
        return out

    def initial_guess(self):
        return initial_guess(self)

    # -- outputs beyond the common tables (predyn.tasks.wholebody_run.write_case) ----------
    @property
    def summary_units(self):
        units = {"speed_m_s": "m/s", "step_length_m": "m", "zmp_inside_share": "", "min_zmp_margin_m": "m",
                 "max_torque_limit_ratio": "", "max_torque_limit_ratio_dof": "", "vertical_impulse_ratio": "",
                 "peak_vertical_grf_bw": "body weights", "flight_share": "", "max_flight_reaction_rel": ""}
        units.update({f"duration_{ph.name}_s": "s" for ph in self.phases if ph.end > ph.start})
        return {**units, "rise_m": "m"} if "rise_m" in self.gait else units

    def summary_measures(self, ev):
        """Checks of a solved stage on the profile grid (summary columns): the share of
        points with the ZMP inside its phase's polygon, the smallest margin, the vertical
        impulse, peak vertical reaction and flight residual (wholebody_run.gait_checks), the
        largest |active torque| / torque limit over the actuated DOFs (the limits are held at
        the constraint points only) with its DOF."""
        from predyn.tasks.wholebody_run import gait_checks, zmp_checks

        return {**zmp_checks(ev), **gait_checks(self, ev), **self.torque_limit_measures(ev)}

    def write_recording(self, ev, path, properties):
        from predyn.tasks.wholebody_run import write_walking_recording

        write_walking_recording(self, ev, path, properties)

    def write_figures(self, ev, rows, directory):
        from predyn.tasks.walking_figures import walking_figures

        walking_figures(self, ev, rows, directory)



class Gait(TaskKind):
    """The gait plug-in: one step (or a stride, gait.steps 2) of length L at speed V, its
    phases from the task's table, the start's foot targets, the symmetry's mirror map and
    the support polygons; u = 1 is the next heel strike (the start mirrored)."""

    closed_end = False
    end_phase = "heel_strike"

    def load(self, path):
        return load_wholebody_task(path)

    def duration(self, task, case):
        gait = case["gait"]
        return int(gait.get("steps", 1)) * float(gait["step_length_m"]) / float(gait["speed_m_s"])

    def loads(self, b):
        model, path = b.model, b.path
        names = model.dof_names
        loads = []
        for k, ld in enumerate(b.case.get("loads", [])):
            if "point" in ld:
                try:
                    pt = model.point(ld["point"])
                except Exception:  # noqa: BLE001
                    raise InputError(path, f"loads.{k}.point", f"a point of model {model.name}", ld["point"]) from None
                frame, position = pt.frame, pt.position
            else:
                if ld.get("frame") not in names:
                    raise InputError(path, f"loads.{k}.frame", f"a joint frame of model {model.name}", ld.get("frame"))
                frame, position = names.index(ld["frame"]), tuple(float(v) for v in ld["position_m"])
            loads.append(ExternalLoad(ld["name"], frame, position))
            force = np.asarray(ld.get("force_N", [0.0, -float(ld.get("mass_lb", 0.0)) * LB_TO_KG * model.gravity_magnitude, 0.0]), float)
            b.params.add(f"load:{ld['name']}", force, "N")
        return loads

    def phases(self, b):
        return build_phases(b.model, b.task.data["contact_groups"], b.case["gait"], b.path, b.jacs)

    def duration_bounds(self, b):
        return duration_bounds(b.case["gait"], b.task.data["contact_groups"], b.path)

    def task_data(self, b):
        """The mirror map (symmetry), the start's foot targets (the neutral stance moved
        back for the step length and sideways for the step width) and the support
        polygons of every phase and of the heel strike at u = 1."""
        model, path, data, phases, npos = b.model, b.path, b.task.data, b.phases, b.npos
        gait = b.case["gait"]
        L, steps = float(gait["step_length_m"]), int(gait.get("steps", 1))
        act_names = [model.dof_names[i] for i in b.active]
        # mirror map for symmetry, foot targets from the neutral stance
        neg = data.get("symmetry", {}).get("negate", [])
        rise = float(gait.get("rise_m", 0.0))  # stairs: the step ends one riser higher
        adv = {"pelvis_tx": L, **({"pelvis_ty": rise} if rise else {})}
        mirror = []
        for n in act_names:
            partner = mirror_name(n)
            if partner not in act_names:
                raise InputError(path, "freeze", f"DOF {n} and its mirror {partner} both active or both frozen")
            sign = -1.0 if glob_match([n], neg) else 1.0
            if steps == 2:  # a stride repeats itself (cyclic), two step lengths ahead
                mirror.append((act_names.index(n), 1.0, 2.0 * adv.get(n, 0.0)))
            else:
                mirror.append((act_names.index(partner), sign, adv.get(n, 0.0)))
        groups = data["contact_groups"]
        heel_x = {s: np.mean([npos[p][0] for p in groups[f"heel_{s}"]]) for s in "lr"}
        heel_z = {s: np.mean([npos[p][2] for p in groups[f"heel_{s}"]]) for s in "lr"}
        # step width: each foot moved sideways by half the change from the neutral stance's
        width0 = abs(heel_z["l"] - heel_z["r"])
        half = 0.5 * (float(gait["step_width_m"]) - width0) if "step_width_m" in gait else 0.0
        side_shift = {s: half * np.sign(heel_z[s] - 0.5 * (heel_z["l"] + heel_z["r"])) for s in "lr"}
        start_contacts = phase_table(gait, groups, path)[0]["contacts"]
        targets = {}
        for g in start_contacts:
            side = g[-1]
            shift = -heel_x["l"] if side == "l" else -L - heel_x["r"]
            for p in groups[g]:
                targets[p] = npos[p] + np.array([shift, 0.0, side_shift[side]])
        polygon_order = {}
        for ph in phases:
            if not ph.supports:
                continue
            if ph.name.endswith("_2"):
                polygon_order[ph.name] = [mirror_name(p) for p in reversed(polygon_order[ph.name[:-2]])]
                continue
            pts = list(ph.contact_points)
            xz = []
            for p in pts:
                side = p[-1]
                front = side == "l"  # the left foot is in front during this step
                shift = -heel_x["l"] if front else -L - heel_x["r"]
                xz.append((npos[p][0] + shift, npos[p][2]))
            order = ground.order_counter_clockwise(xz)
            polygon_order[ph.name] = [pts[i] for i in order]
        # the heel-strike instant mirrors the start (the mirror reverses the orientation); a
        # stride ends as it starts
        first = polygon_order[phases[0].name]
        polygon_order["heel_strike"] = list(first) if steps == 2 else [mirror_name(p) for p in reversed(first)]
        # each foot's own polygon per phase (the foot_cop balance condition of stairs)
        foot_polygons = {}
        for ph in phases:
            foot_polygons[ph.name] = {}
            for sup in ph.supports:
                pts = list(sup.points)
                order = ground.order_counter_clockwise([(npos[p][0], npos[p][2]) for p in pts])
                foot_polygons[ph.name][sup.side] = [pts[i] for i in order]
        # u = 1: the start mirrored (the mirror reverses the orientation); a stride ends as it starts
        foot_polygons["heel_strike"] = dict(foot_polygons[phases[0].name]) if steps == 2 else \
            {("l" if sd == "r" else "r"): [mirror_name(p) for p in reversed(o)] for sd, o in foot_polygons[phases[0].name].items()}
        b.extra["targets"] = targets
        return TaskData(mirror=tuple(mirror), polygon_order=polygon_order, targets=targets, foot_polygons=foot_polygons, rise=rise,
                        speed_m_s=gait.get("speed_m_s"), root=b.root)

    def term_specs(self, b, spec):
        """`targets: step_start` resolved to the start's foot targets (the components not
        implied by the start phase's contact heights), `at: mid_swing` to the swing of the
        foot striking at u = 1 (a stride's dof_value there has a twin in its second step)."""
        phases, jacs, steps = b.phases, b.jacs, int(b.case["gait"].get("steps", 1))
        out = []
        if spec["type"] == "point_position" and spec.get("targets") == "step_start":
            targets = b.extra["targets"]
            spec["targets"] = {p: v.tolist() for p, v in targets.items()}
            spec.setdefault("axes", ["x", "z"])
            held = [jacs[p][1] for p, h, _ in phases[0].contact_rows if h]
            keep = independent_rows({(p, c): jacs[p][c] for p in targets for c in (0, 2)}, held)
            spec["per_point_axes"] = {p: [c for (q, c) in keep if q == p] for p in targets}
        if spec.get("at") == "heel_strike":
            return out + self._heel_strike_specs(b, spec, phases, steps)
        if spec.get("at") == "mid_swing":
            # the swing of the foot that strikes at u = 1 (the right one)
            spec["at"] = (swing_start(phases[: len(phases) // steps], "r") * steps + 1.0) / 2.0 / steps
            if steps == 2 and spec["type"] == "dof_value":
                # the second step's swing leg: the other side, half a stride later
                out.append(dict(spec, at=spec["at"] + 0.5, dof=mirror_name(spec["dof"])))
        return out + [spec]

    @staticmethod
    def _heel_strike_specs(b, spec, phases, steps):
        """`at: heel_strike`: one spec at the end of each step (u = k / steps), where the
        other foot strikes; `points: trailing_heel` there names the heel group of the foot
        still on the ground (the one support of the phase that ends then)."""
        groups, out = b.task.data["contact_groups"], []
        for k in range(1, steps + 1):
            u = k / steps
            last = [ph for ph in phases if abs(ph.end - u) < 1e-9]
            one = dict(spec, at=u)
            if spec.get("points") == "trailing_heel":
                sides = [sp_.side for ph in last for sp_ in ph.supports]
                if len(sides) != 1 or f"heel_{sides[0]}" not in groups:
                    raise InputError(b.path, "terms", "points: trailing_heel at a heel strike that ends a single support (one foot "
                                     f"on the ground) with a contact group heel_<side>; the phase ending at u = {u:g} has supports",
                                     sides)
                one["points"] = list(groups[f"heel_{sides[0]}"])
            out.append(one)
        return out

    def setup(self, b, layout, nlp, terms, data_dir):
        gait = dict(b.case["gait"])
        phases = b.phases + [end_instant(b.model, b.phases, b.jacs, float(gait.get("rise_m", 0.0)))]
        return GaitSetup(b.task, b.case, b.model, b.body, layout, phases, b.params, nlp, terms, gait, b.case.get("initial", {}),
                         b.params.pack(), 0.0, data_dir)


GAIT = Gait()


def build_wholebody_case(task, case_name, root=".", progress=None, overrides=None, data_dir=None):
    """Build the AssembledNLP of one gait case (task: WholeBodyTask or a path). data_dir:
    the published data (normative curves for the initial guess; optional)."""
    return build_body_case(task, case_name, GAIT, root=root, progress=progress, overrides=overrides, data_dir=data_dir)


# -- initial guess ----------------------------------------------------------------------
def initial_guess(setup):
    """Named trajectory {'P': (n_a, M)}: the neutral posture, the pelvis moving forward
    by one step length, plus the task's linear ramps and sin(pi u) bumps (file degrees)."""
    P = ramped_guess(setup)
    norm = setup.initial.get("normative")
    if norm and setup.data_dir is not None:
        P = _normative_guess(setup, P, norm)  # replaces the rows it has curves for
    P = np.clip(P, setup.nlp.lbx[: P.size].reshape(P.shape, order="F"), setup.nlp.ubx[: P.size].reshape(P.shape, order="F"))
    out = {"P": P}
    if setup.layout.extra_channels:  # a free double support: all on the trailing foot to start
        out["E"] = np.zeros((setup.layout.extra_channels, setup.layout.n_control))
    return out


def ramped_guess(setup):
    """Control points (n_a, M): the neutral posture plus the case's `initial` ramps (start
    to end value over T) and sin(pi u) bumps, by DOF name pattern, in degrees (m for
    translations); not clipped. A stride (gait.steps: 2) is built from one step: the ramps
    and bumps over its first step (start to end value over T/2), the second step that
    step's mirror (predyn.tasks.wholebody_run.mirror_full), see _stride_values."""
    gait = getattr(setup, "gait", None) or {}
    if int(gait.get("steps", 1)) == 2:
        return _stride_guess(setup)
    M = setup.layout.n_control
    return ramped_values(setup, np.linspace(0.0, 1.0, M))


def _stride_guess(setup):
    """Control points (n_a, M) of a stride's guess: _stride_values at the spline's Greville
    abscissae (Schoenberg's shape-preserving approximation: no overshoot past the values,
    so no control point leaves the joint limits the values keep; q(0) and q(2T) exact)."""
    return _stride_values(setup, setup.layout.spline.greville)


def _stride_values(setup, u):
    """(n_a, len(u)) guess of a stride at its normalised times u in [0, 1], cyclic like the
    stride's solution: q(u + 1/2) is q(u) mirrored one step ahead, q(1) is q(0) two step
    lengths ahead.

    The first step is the one-step guess (ramped_values at s = 2u), moved linearly in s onto
    the mirror of its start at its end, so that the two steps join: a ramp whose end is not
    the mirror of its start gives way (the stride case's pelvis_tx ramp [-0.3, 0.9] m, over
    the stride, becomes -0.3 to 0.3 m over the first step). The second step is the first
    mirrored (predyn.tasks.wholebody_run.mirror_full: sides swapped, symmetry.negate DOFs
    negated, pelvis_tx one step length ahead), so each knee's bump swings its leg in its
    own step."""
    from predyn.tasks.wholebody_run import mirror_full

    model = setup.model
    all_names = list(model.dof_names)
    rows = [all_names.index(n) for n in setup.layout.dof_names]
    neutral = np.array([j.neutral for j in model.joints], float)

    def mirror(v):  # active rows (n_a, k) -> the next step's (frozen DOFs at neutral)
        full = np.tile(neutral[:, None], (1, v.shape[1]))
        full[rows] = v
        return mirror_full(setup, full)[rows]

    ends = ramped_values(setup, [0.0, 1.0])
    gap = mirror(ends[:, :1])[:, 0] - ends[:, 1]  # where the first step must end, less where it does

    def first_step(s):
        return ramped_values(setup, s) + np.outer(gap, s)

    u = np.asarray(u, float)
    first = u <= 0.5
    out = np.empty((len(rows), u.size))
    out[:, first] = first_step(2.0 * u[first])
    out[:, ~first] = mirror(first_step(2.0 * u[~first] - 1.0))
    return out


def _normative_guess(setup, P, spec):
    """Replace the sagittal and frontal leg angles of P by the Schwartz (2008) mean curves
    of one speed group: the left leg over 0-50 % of its cycle (left heel strike to right
    heel strike), the right leg over 50-100 % of its own."""
    from predyn.validate.normative import read_schwartz2008

    directory = Path(setup.data_dir) / "normative" / "schwartz2008"
    if not directory.is_dir():
        return P
    df = read_schwartz2008(directory, "joint_rotations", speed_groups=[spec.get("speed_group", "Free")])
    names = list(setup.layout.dof_names)
    spline = setup.layout.spline
    u = np.linspace(0.0, 1.0, 26)
    for det in spec.get("dofs", ["hip_flexion", "knee_flexion", "ankle_dorsiflexion", "hip_adduction"]):
        for side, offset in (("l", 0.0), ("r", 50.0)):
            dof = f"{det}_{side}"
            rows = df[df["determinant"] == dof].sort_values("pct")
            if dof not in names or rows.empty:
                continue
            pct = (offset + 50.0 * int(setup.gait.get("steps", 1)) * u) % 100.0
            vals = np.deg2rad(np.interp(pct, rows["pct"].to_numpy(float), rows["mean"].to_numpy(float)))
            P[names.index(dof)] = spline.fit(u, vals[None, :])[0]
    return P
