"""Realism diagnosis of the predicted walking step by ablation (issue 17 sec. 1).

    .venv/bin/python benchmarks/ablate_walking.py [--variants default,passive,...] [--case step]

Each variant is the task file (config/tasks/walking.yaml) with one change (a function of
the task's YAML dict, written to a temporary task file); the step is solved (both stages)
and compared with Schwartz et al. (2008) Free as the validation stage does
(predyn.validate.walking: the step and its mirror as a stride of the left side). Prints a
table and writes results/benchmarks/walking_ablation.parquet: one row per variant with J,
iterations, wall time, the ZMP check, and per determinant its peak (and range for the
pelvis), the share of the cycle inside the +-1 SD band and R^2 at key frames.

`--warm-from V` solves variant V first and starts the others from its solution.

The Schwartz table is a test set for this diagnosis: no constant is tuned to it here; a
variant changes physics or a cost normaliser to a cited value, and its effect is read off.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from variant_task import perturbed_start, variant_task  # noqa: E402
from predyn.io import write_table  # noqa: E402
from predyn.tasks.named import named_trajectory  # noqa: E402
from predyn.tasks.wholebody import build_wholebody_case, load_wholebody_task  # noqa: E402
from predyn.tasks.wholebody_run import evaluate_grid, grf_table, grid_profiles, solve_stages, zmp_checks  # noqa: E402
from predyn.validate.walking import compare_to_schwartz, stride_curves  # noqa: E402

ASIS_PSIS_TILT_DEG = 9.9  # the wholebody model's home ASIS-PSIS tilt (validate config)


def _start_targets_within(d, tol_m):
    """The start's foot targets (point_position, targets step_start) within +-tol_m."""
    d["terms"] = [dict(t, tolerance_m=tol_m) if t.get("targets") == "step_start" else t for t in d["terms"]]
    return d


def _trailing_ball_within(d, tol_m):
    """The start's trailing ball targets (ball_med_r, ball_lat_r) within +-tol_m."""
    d["terms"] = [dict(t, point_tolerance_m={"ball_med_r": tol_m, "ball_lat_r": tol_m}) if t.get("targets") == "step_start" else t
                  for t in d["terms"]]
    return d


def _terms(d, add=(), drop=()):
    d["terms"] = [t for t in d["terms"] if t["type"] not in drop] + list(add)
    return d


GROUP_EFFORTS = ("effort_hip", "effort_knee", "effort_trunk")  # the task's joint-group efforts
PELVIS_TERMS = ("pelvis_rotation", "pelvis_obliquity", "pelvis_tilt")  # the task's pelvis terms (identified after the groups)


def _book_effort(d):
    """The effort alone (the task's joint-group efforts and pelvis terms dropped, no
    normalisation by the feasible solution: one term), as the step was before the groups
    were identified."""
    d["terms"] = [t for t in d["terms"] if t.get("name") not in (*GROUP_EFFORTS, *PELVIS_TERMS)]
    d["normalise_objectives"] = False
    return d


def _limits(over):
    """Torque limits (N m) for some patterns, placed first (patterns match in file order)."""
    def f(d):
        d["torque_limits_Nm"] = {**over, **{k: v for k, v in d["torque_limits_Nm"].items() if k not in over}}
        return d

    return f


def _cp(n):
    def f(d):
        d["transcription"] = {**d["transcription"], "control_points": n}
        return d

    return f


def _cost(**change):
    """The cost term joint_torques with fields changed (e.g. type, exponent)."""
    def f(d):
        d["terms"] = [dict(t, **change) if t["type"] == "joint_torques" and t.get("mode") == "cost" else t for t in d["terms"]]
        return d

    return f


def _with(term):
    """The task with one more term (unless it has one of that type already)."""
    return lambda d: d if any(t["type"] == term["type"] for t in d["terms"]) else _terms(d, add=[term])


# Each variant is one change to the task file (docs/realism.md has the table they gave).
VARIANTS = {
    "default": lambda d: d,
    "cp8": _cp(8),
    "cp12": _cp(12),
    # passive joint moments: none, Anderson's joint-limit set, Riener & Edrich's coupled legs
    "no_passive_moments": lambda d: {**d, "passive_moments": None},
    "passive": lambda d: {**d, "passive_moments": {"table": "config/passive/anderson1999.yaml"}},
    "riener_edrich": lambda d: {**d, "passive_moments": {"table": "config/passive/riener_edrich1999.yaml"}},
    "free_moment": _with({"type": "free_moment", "mode": "path", "max_ratio_m": 0.01}),
    # the ZMP's speed bounded (predyn.predict.terms.ZmpSpeed): the predicted step moves it
    # at up to 19 m/s at the end of the double support (benchmarks/zmp_speed.py)
    **{f"zmp_speed_{v:g}": _with({"type": "zmp_speed", "mode": "path", "max_m_s": v}) for v in (2.5, 5.0, 10.0)},
    # the stance heel stays within 2 mm of the ground through the fore-foot phase (the
    # book's "heel off"): at the other foot's heel strike the trailing heel h m up
    **{f"trailing_heel_off_{h:g}": (lambda h: lambda d: _terms(d, add=[{"type": "foot_clearance", "mode": "endpoint", "at": "end",
                                                                       "min_height_m": h, "points": ["heel_med_l", "heel_lat_l"]}]))(h)
       for h in (0.01, 0.02)},
    # the same without the free-moment bound (its rows are the worst of the failed
    # feasibility stage: torsional friction where a foot's vertical force is small)
    "trailing_heel_off_0.01_no_free_moment": lambda d: VARIANTS["trailing_heel_off_0.01"](VARIANTS["no_free_moment"](d)),
    # the start's foot targets (x, z of the trailing ball and toe as a flat foot has them: the
    # remaining violation, 1.7 mm, of the heel-off variant without the free-moment bound)
    # within 5 mm
    "trailing_heel_off_0.01_targets_5mm": lambda d: _start_targets_within(VARIANTS["trailing_heel_off_0.01"](d), 0.005),
    "start_targets_5mm": lambda d: _start_targets_within(d, 0.005),
    # only the trailing ball points within 5 mm (they lie 2 cm from the toe joint's axis and
    # move when the heel rises); the leading heel and the trailing toe as before
    "trailing_ball_5mm_heel_off_0.01": lambda d: _trailing_ball_within(VARIANTS["trailing_heel_off_0.01"](d), 0.005),
    "no_free_moment": lambda d: _terms(d, drop=("free_moment",)),
    # the effort on each joint's moment vector (anatomical axes) instead of on the Euler
    # DOFs' generalized torques
    "moment_effort": _cost(type="joint_moments"),
    # the cubic effort of Ackermann & van den Bogert (2010, J Biomech 43:1055), on the
    # normalised torques: peaks cost more, loads spread over joints
    "effort_cubed": _cost(exponent=3),
    "hip_rotation_60": _limits({"hip_rotation_*": 60.0}),
    "trunk_rotation_60": _limits({"spine*_rotation": 60.0}),
    # one normaliser for the three hip axes: an effort that does not depend on which of
    # the ball joint's Euler axes carries a moment
    "hip_isotropic": _limits({"hip_adduction_*": 216.0, "hip_rotation_*": 216.0}),
    "hip_isotropic_150": _limits({"hip_flexion_*": 150.0, "hip_adduction_*": 150.0, "hip_rotation_*": 150.0}),
    # PredSim's minimum distances between the legs, in the ground plane
    "leg_gap": _with({"type": "point_distance", "mode": "path", "pairs": [
        {"a": "heel_r", "b": "heel_l", "min_m": 0.09}, {"a": "toe_r", "b": "toe_l", "min_m": 0.10},
        {"a": "ankle_r", "b": "ankle_l", "min_m": 0.11}]}),
    "no_self_avoidance": lambda d: _terms(d, drop=("self_avoidance",)),
    "no_arm_leg_coupling": lambda d: _terms(d, drop=("arm_leg_coupling",)),
    "knee_free": lambda d: _terms(d, drop=("dof_value",)),
    # the knee's 60 deg at the end of initial swing (73 % of the cycle, Ayyappa 1997), where
    # swing-knee flexion peaks, instead of the middle of swing (80 %): u = 2 x 0.73 - 1
    "knee_initial_swing": lambda d: {**d, "terms": [dict(t, at=0.46) if t["type"] == "dof_value" else t for t in d["terms"]]},
    # the feet closer together: the heels' centres 0.142 m apart, as subject01_walk1's
    # heel markers in stance (the training trial's geometry; the model's neutral stance has
    # them 0.176 m apart, at hip width): less sideways sway over the stance foot
    "step_width_0.14": lambda d: {**d, "gait": {**d["gait"], "step_width_m": 0.142}},
    # the book's discomfort (sec. 3.7.4, predyn.predict.comfort_terms) over every active
    # revolute DOF as a cost beside the effort: with G = 1e6 its joint-limit penalties (0
    # until a joint is within 10 % of its range from a limit, 1 at it) are nearly all of
    # it; the step's pelvis turns until the stance hip sits at its 32 deg internal-rotation
    # limit. Two weights (its size against the effort is not known)
    **{f"discomfort_{w:g}": _with({"type": "discomfort", "mode": "cost", "weight": float(w)}) for w in (0.1, 1)},
    # a diagnosis: the swing ankle sits at its 20 deg dorsiflexion limit (its position costs
    # the effort next to nothing: the foot is light); the book's discomfort on the ankles
    # only (their joint-limit penalties act above 12.5 deg) decides that flat direction
    **{f"ankle_discomfort_{w:g}": _with({"type": "discomfort", "mode": "cost", "dofs": ["ankle_dorsiflexion_*"],
                                         "weight": float(w)}) for w in (0.01, 0.1)},
    # a diagnosis: the spine's axial rotations frozen, so that the pelvis cannot turn under
    # a thorax that stays put (the step's spine1 and spine4 sit at their +-13.5 deg limits)
    "spine_rotation_frozen": lambda d: {**d, "freeze": list(d["freeze"]) + ["spine1_rotation", "spine4_rotation"]},
    # a shorter step at the same step time (0.5 m at 1.0 m/s, T = 0.5 s)
    "step_0.5": lambda d: {**d, "gait": {**d["gait"], "step_length_m": 0.5, "speed_m_s": 1.0}},
    # a diagnosis, not a model: the pelvis held to the normal range; the effort by DOF then
    # shows what the large rotation saves
    # a diagnosis: the pelvis's tilt held within 3 deg of the model's home posture (the
    # ASIS-PSIS plane 9.9 deg anterior); the effort by DOF shows what the anterior tilt saves
    "tilt_held": lambda d: _terms(d, add=[{"type": "dof_value", "mode": "path", "dof": "pelvis_tilt", "value": 0.0,
                                           "tolerance": 3.0, "unit": "deg"}]),
    # whole-body angular momentum about the COM (Herr & Popovic 2008: small in all three
    # directions in walking), normalised by M V H, as a cost next to the effort (three
    # weights: its size relative to the effort is not known; each row says what it does)
    **{f"angular_momentum_{w:g}": _with({"type": "angular_momentum", "mode": "cost", "weight": float(w)}) for w in (10, 100, 1000)},
    # head stability: the head's accelerations (four points, front and back) as a cost next
    # to the effort (one of Veerkamp et al. 2021's criteria), two weights
    **{f"head_stability_{w:g}": _with({"type": "point_acceleration", "mode": "cost", "weight": float(w),
                                       "points": ["head_front_r", "head_front_l", "head_back_r", "head_back_l"]}) for w in (1, 10)},
    # the effort normalised by the strength surfaces (angle- and velocity-dependent, the
    # Anderson 2007 fits of rule fit_strength at the 50th percentile) where the hip, knee
    # and ankle flexion have one, by the constant limits elsewhere; needs
    # results/strength/fits.parquet (tools/run.sh results/strength/fits.parquet)
    "strength_effort": lambda d: {**d, "terms": [
        {"type": "strength_effort", "mode": "cost", "surfaces": "results/strength/fits.parquet", "percentile": 50}
        if t["type"] == "joint_torques" and t.get("mode") == "cost" else t for t in d["terms"]]},
    # the two that each helped, together: head stability (weight 1) at 12 control points
    "head_stability_1_cp12": lambda d: _cp(12)(VARIANTS["head_stability_1"](d)),
    # each foot's own ground reaction in double support (phase reaction: free; predyn.tasks.
    # phases) instead of the book's split of one wrench, which points both feet's forces
    # the same way (benchmarks/double_support_split.py); with and without the free-moment
    # bound (with it the optimal stage stalls: docs/realism.md)
    "free_reaction": lambda d: {**d, "gait": {**d["gait"], "phases": [
        dict(ph, reaction="free", touch_down="l") if ph["name"] == "double_support" else ph for ph in d["gait"]["phases"]]}},
    "free_reaction_no_free_moment": lambda d: VARIANTS["free_reaction"](_terms(d, drop=("free_moment",))),
    "free_reaction_no_free_moment_cp12": lambda d: _cp(12)(VARIANTS["free_reaction_no_free_moment"](d)),
    "free_reaction_cp12": lambda d: _cp(12)(VARIANTS["free_reaction"](d)),
    # the discretisation's convergence (issue 17: determinants at 8/12/16 control points)
    "cp16": _cp(16),
    # the strength-normalised effort at 12 control points (the two best single changes)
    "strength_effort_cp12": lambda d: _cp(12)(VARIANTS["strength_effort"](d)),
    # the weights identified on subject01_walk1 over effort, mechanical energy and head
    # stability (config/identify_walking_physics.yaml; needs its weights.parquet)
    "identified_physics": lambda d: {**_terms(_book_effort(d), add=[
        {"type": "mechanical_energy", "mode": "cost", "name": "mechanical_energy"},
        {"type": "point_acceleration", "mode": "cost", "name": "head_stability",
         "points": ["head_front_r", "head_front_l", "head_back_r", "head_back_l"]}]),
        "cases": [dict(c, weights_from="results/identify/walking/walking_physics_subject01/weights.parquet") if c["name"] == "step" else c
                  for c in d["cases"]]},
    # the weights of an identification over the effort and the hip, knee and trunk efforts
    # (config/identify_walking_groups.yaml; needs its weights.parquet) in place of the task's,
    # without its pelvis terms (the step of an earlier session)
    "identified_groups": lambda d: {**d, "terms": [t for t in d["terms"] if t.get("name") not in PELVIS_TERMS], "cases": [
        dict(c, weights_from="results/identify/walking/walking_groups_subject01/weights.parquet") if c["name"] == "step" else c
        for c in d["cases"]]},
    # the step as it was before the joint-group efforts and 12 control points (main at
    # ebdb727): the effort alone at 8 control points (the stride at 13)
    "book_effort_cp8": lambda d: {**_cp(8)(_book_effort(d)), "cases": [
        dict(c, transcription={**c.get("transcription", {}), "control_points": 13}) if c["name"] == "stride" else c for c in d["cases"]]},
    "book_effort": _book_effort,
    # the book's mechanical energy (eq. 5.8, |tau qd| of the active torques) and joint
    # accelerations (smoothness) next to the effort, two weights each
    **{f"mechanical_energy_{w:g}": _with({"type": "mechanical_energy", "mode": "cost", "weight": float(w)}) for w in (1, 10)},
    **{f"joint_acceleration_{w:g}": _with({"type": "joint_acceleration", "mode": "cost", "weight": float(w)}) for w in (0.01, 0.1)},
    "pelvis_held": lambda d: _terms(d, add=[{"type": "dof_value", "mode": "path", "dof": "pelvis_rotation", "value": 0.0,
                                             "tolerance": 6.0, "unit": "deg"}]),
    # a diagnosis: the leading knee nearly straight at heel strike (0..10 deg; Schwartz:
    # about 5), where the step reaches it flexed 24 deg and the pelvis lists 15 deg
    # the phases' durations free (fractions of the step within 0.05..0.7, T = L / V kept):
    # does the effort keep Ayyappa's 20 % double support and the heel-off at 60 %?
    "free_phases": lambda d: {**d, "gait": {**d["gait"], "phases": [
        dict(ph, duration={"initial": ph["duration"], "min": 0.05, "max": 0.7}) for ph in d["gait"]["phases"]]}},
    "knee_straight_at_heel_strike": lambda d: _terms(d, add=[{"type": "dof_value", "mode": "endpoint", "at": "end",
                                                              "dof": "knee_flexion_r", "value": 5.0, "tolerance": 5.0, "unit": "deg"}]),
}


def run_variant(name, fn, case, data_dir, seed=None, noise=0.03, start=None):
    """(row, reference, curves) of one variant; start: a named trajectory to start from
    (another variant's solution, `--warm-from`); seed: a perturbed initial guess."""
    with variant_task(REPO / "config" / "tasks" / "walking.yaml", fn, load_wholebody_task) as task:
        t0 = time.perf_counter()
        setup = build_wholebody_case(task, case, root=REPO, data_dir=data_dir)
        if seed is not None:
            # another start: the task's guess with every control point moved by N(0, noise)
            # (rad or m), fixed seed (N(0, 0.1): the feasibility stage failed from seed 1)
            from predyn.tasks.wholebody import initial_guess

            start = {"P": perturbed_start(setup, initial_guess(setup), seed, noise)["P"]}
        stages = dict(solve_stages(setup, start=start))
        wall = time.perf_counter() - t0
    opt = stages["optimal"]
    ev = evaluate_grid(setup, opt["x"], opt["p"], 101)
    zmp = zmp_checks(ev)
    curves = stride_curves(grid_profiles(setup, ev), grf_table(ev), None, setup.body.mass, asis_psis_tilt_deg=ASIS_PSIS_TILT_DEG)
    cmp = compare_to_schwartz(curves, Path(data_dir) / "normative" / "schwartz2008")
    # effort share per DOF: integral of (tau_active / limit)^2 over the step, on the output grid
    effort = {}
    if "torque_limit" in setup.body.params:
        lim = np.asarray(ev["p"])[setup.body.params.slice("torque_limit")]
        act = setup.body.actuated
        e = np.trapezoid((ev["tau_active"][act] / lim[:, None]) ** 2, ev["t"], axis=1)
        names = [setup.model.dof_names[i] for i in act]
        effort = {f"effort:{names[i]}": float(e[i]) for i in range(len(names))}
        top = np.argsort(e)[::-1][:8]
        print(f"[ablate] {name}: effort by DOF (share): " + ", ".join(f"{names[i]} {e[i] / e.sum():.2f}" for i in top), flush=True)
    iq = setup.model.dof_names.index("pelvis_rotation")
    print(f"[ablate] {name}: pelvis_rotation range (deg) {np.rad2deg(ev['q'][iq].min()):.1f}..{np.rad2deg(ev['q'][iq].max()):.1f}",
          flush=True)
    row = {"variant": name, "case": case, "status": opt["status"], **_angular_momentum(setup, ev), "objective": opt["objective"],
           "feasible_iterations": stages["feasible"]["iterations"], "optimal_iterations": opt["iterations"], "wall_s": wall,
           "zmp_inside_share": zmp["zmp_inside_share"], "min_zmp_margin_m": zmp["min_zmp_margin_m"], **effort,
           **{f"duration_{k}_s": v for k, v in ev["phase_durations"].items()}}
    for r in cmp.itertuples(index=False):
        row[f"{r.quantity}:peak"] = r.peak_predicted
        row[f"{r.quantity}:min"] = r.min_predicted
        row[f"{r.quantity}:share"] = r.share_inside_band
        row[f"{r.quantity}:r2"] = r.r2_keyframes
    ref = {f"{r.quantity}:peak": r.peak_reference for r in cmp.itertuples(index=False)}
    ref.update({f"{r.quantity}:min": r.min_reference for r in cmp.itertuples(index=False)})
    row["_profiles"] = grid_profiles(setup, ev).assign(tau_passive=np.concatenate(list(ev["tau_passive"])))
    row["_solution"] = named_trajectory(setup, opt["x"])
    row["warm_from"] = "" if start is None or seed is not None else "yes"
    return row, ref, curves


def _angular_momentum(setup, ev):
    """Peak |H| / (M V H) per global axis over the step (Herr & Popovic's normalisation)."""
    from predyn.dynamics.momentum import angular_momentum_function
    from predyn.predict.momentum_terms import standing_com_height

    f = angular_momentum_function(setup.body.dyn)
    q, qd = np.asarray(ev["q"]), np.asarray(ev["qd"])
    H = np.asarray(f.map(q.shape[1])(q, qd)[0])
    mvh = setup.body.mass * float(setup.gait["speed_m_s"]) * standing_com_height(setup.model, setup.body.dyn)
    return {f"angular_momentum_{a}:peak": float(np.abs(H[k]).max() / mvh) for k, a in enumerate("xyz")}


SHOW = ["pelvic_rotation", "pelvic_obliquity", "pelvic_tilt", "hip_flexion_l", "hip_adduction_l", "knee_flexion_l",
        "ankle_dorsiflexion_l", "hip_extension_moment_l", "knee_extension_moment_l", "grf_vertical_l"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--variants", default="default")
    ap.add_argument("--case", default="step")
    ap.add_argument("--data-dir", default=str(REPO.parent / "shared" / "data"))
    ap.add_argument("--starts", type=int, default=1, help="starts per variant: the task's guess, then perturbed ones (seeds 1..)")
    ap.add_argument("--noise", type=float, default=0.03, help="SD of the perturbed starts' control points (rad or m)")
    ap.add_argument("--out", default=str(REPO / "results" / "benchmarks" / "walking_ablation.parquet"))
    ap.add_argument("--warm-from", default="", help="a variant solved first (from the guess) whose solution starts the others")
    args = ap.parse_args()
    rows, ref = [], {}
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    names = args.variants.split(",")
    if args.warm_from:
        names = [args.warm_from] + [n for n in names if n != args.warm_from]
    runs = [(v, s) for v in names for s in [None, *range(1, args.starts)]]
    warm = None
    for variant, seed in runs:
        name = variant if seed is None else f"{variant}@start{seed}"
        print(f"[ablate] {name}: building and solving" + (f" from {args.warm_from}'s solution" if warm is not None else ""), flush=True)
        row, ref, curves = run_variant(name, VARIANTS[variant], args.case, args.data_dir, seed, args.noise, warm)
        solution = row.pop("_solution")
        if variant == args.warm_from and seed is None:
            warm = solution
        row.pop("_profiles").to_parquet(out.with_name(f"{out.stem}_profiles_{name}.parquet"))
        rows.append(row)
        curves.assign(variant=name).to_parquet(out.with_name(f"{out.stem}_curves_{name}.parquet"))
        print(f"[ablate] {name}: J {row['objective']:.4f}, {row['optimal_iterations']} its, {row['wall_s']:.0f} s, "
              f"ZMP inside {row['zmp_inside_share']:.2f}", flush=True)
    table = pd.DataFrame(rows)
    prev = pd.read_parquet(out) if out.exists() else None
    if prev is not None:
        table = pd.concat([prev[~prev["variant"].isin(table["variant"])], table], ignore_index=True)
    units = {c: ("s" if c == "wall_s" else "m" if c.endswith("_m") else "deg" if ":" in c and "moment" not in c and "grf" not in c
                 and not c.endswith((":share", ":r2")) else "N m/kg" if "moment" in c and c.endswith((":peak", ":min"))
                 else "BW" if "grf" in c and c.endswith((":peak", ":min")) else "s" if c.startswith("effort:") else "") for c in table.columns}
    write_table(out, table, units, {"reference": "Schwartz 2008 Free"})
    cols = ["variant", "objective", "optimal_iterations"]
    print(" | ".join(["variant", "J", "its"] + [f"{q} peak/min (share)" for q in SHOW]))
    print(" | ".join(["reference", "", ""] + [f"{ref.get(q + ':peak', np.nan):.2f}/{ref.get(q + ':min', np.nan):.2f}" for q in SHOW]))
    for r in table.to_dict("records"):
        print(" | ".join([str(r[c]) if c == "variant" else f"{r[c]:.4g}" for c in cols]
                         + [f"{r.get(q + ':peak', np.nan):.2f}/{r.get(q + ':min', np.nan):.2f} ({r.get(q + ':share', np.nan):.2f})" for q in SHOW]))


if __name__ == "__main__":
    main()
