"""Realism diagnosis of the predicted stoop lift by ablation (issue 17 sec. 1).

    .venv/bin/python benchmarks/ablate_lifting.py [--variants default,upright_end,...] [--case millard2017_stoop]

Each variant is config/tasks/lifting.yaml with one change or a named combination of them
(a function of the task's YAML dict, written to a temporary task file). The case is solved (both stages) and compared,
as rule validate_lifting does (predyn.validate.lifting.run), with each Millard 2017 stoop
trial on its own (results/mocap/stoop{1,2}/determinants.parquet and grf.parquet from the
mocap stage: `tools/run.sh results/mocap/stoop1/determinants.parquet ...` first).
Variants act on the task file as it is now (since "Upright end and iterations" in
docs/realism.md it ends upright and the stoop case's grip has its reach: `before_upright`
is the task without both). No variant is fitted to the trials: each changes one modelling decision and the table
shows what that does. Prints a table and writes results/benchmarks/lifting_ablation.parquet
(variant, trial, determinant, rms_deg, r2, end_predicted_deg, end_measured_deg, J, its, status).
`--warm-from V` solves variant V first and starts every other variant from its solution
(a variant that does not converge from the initial guess, started near the task's optimum).
`--starts N` solves each variant from N starts: the initial guess, then N - 1 guesses
with the inner control points perturbed (seeded; `--start-sd-deg`): the spread of the
local optima (rows with `start` 0..N-1).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from variant_task import perturbed_start, variant_task  # noqa: E402
from predyn.io import read_table, write_table  # noqa: E402
from predyn.tasks.lifting import build_lifting_case, load_lifting_task  # noqa: E402
from predyn.tasks.named import named_trajectory  # noqa: E402
from predyn.tasks.wholebody_run import evaluate_grid, grf_table, grid_profiles, solve_stages  # noqa: E402
from predyn.validate import lifting as vl  # noqa: E402

TRIALS = ("stoop1", "stoop2")


def _case(d, name, **over):
    for c in d["cases"]:
        if c["name"] == name:
            c.update(over)
    return d


def _add_terms(name, *terms):
    def f(d):
        for c in d["cases"]:
            if c["name"] == name:
                c["terms"] = list(c.get("terms", d["terms"])) + list(terms)
        return d

    return f


def _settle(d, settle_s=0.45):
    """The stoop case as the lift (its duration_s, to the box's arrival) and `settle_s`
    more seconds to the rest end: the hands on the box's end placement at the arrival
    and at the end, 8 control points for the longer span."""
    c = next(c for c in d["cases"] if c["name"] == CASE)
    lift = float(c["duration_s"])
    u = lift / (lift + settle_s)
    terms = []
    for t in c.get("terms", d["terms"]):
        if t["type"] == "hand_grip" and t.get("at") == "end":
            terms += [dict(t, at=u), t]
        else:
            terms.append(t)
    c["terms"] = terms
    c["duration_s"] = lift + settle_s
    c["transcription"] = {**d.get("transcription", {}), **c.get("transcription", {}), "control_points": 8}
    return d


def _spine_share(effort, effort_body, stability):
    """The stoop case with an effort over every DOF but the spine flexions beside its
    effort (config/identify_lifting.yaml's `effort_body`) and the three weights."""
    body = {"type": "joint_torques", "mode": "cost", "normalise": True, "name": "effort_body", "weight": effort_body,
            "exclude_dofs": ["spine*_flexion"]}
    weights = {"effort": effort, "effort_body": effort_body, "stability": stability}
    return lambda d: _case(_add_terms(CASE, body)(d), CASE, weights=weights)


def _upright(d, max_deg):
    """The task's upright end (segment_inclination at the end) with bound `max_deg`."""
    d["terms"] = [dict(t, max_deg=max_deg) if t["type"] == "segment_inclination" else t for t in d["terms"]]
    return d


CASE = "millard2017_stoop"
UPRIGHT_TRUNK = {"type": "segment_inclination", "mode": "endpoint", "at": "end", "max_deg": 10.0,
                 "segments": [["midhip", "spine1"], ["spine4", "neck_lower"]]}
VARIANTS = {
    "default": lambda d: d,
    # the task before the upright end and the reach of the grip (2026-12-20)
    "before_upright": lambda d: _case({**d, "terms": [t for t in d["terms"] if t["type"] != "segment_inclination"]}, CASE,
                                      box={**next(c for c in d["cases"] if c["name"] == CASE)["box"], "handle_height_m": 0.141}),
    "passive": lambda d: {**d, "passive_moments": {"table": "config/passive/anderson1999.yaml"}},
    "riener_edrich": lambda d: {**d, "passive_moments": {"table": "config/passive/riener_edrich1999.yaml"}},
    # the lift ends standing: trunk (pelvis to neck) and thighs within 10 deg of vertical at the end
    "upright_end": _add_terms(CASE, {"type": "segment_inclination", "mode": "endpoint", "at": "end", "max_deg": 10.0,
                                     "segments": [["midhip", "neck_lower"], ["hip_r", "knee_r"], ["hip_l", "knee_l"]]}),
    # the trunk within 10 deg and the thighs within 20 deg of vertical at the end (the
    # arms of the model do not reach the box's end height with both within 10 deg)
    "upright_end_20": _add_terms(CASE, {"type": "segment_inclination", "mode": "endpoint", "at": "end", "max_deg": 10.0,
                                        "segments": [["midhip", "neck_lower"]]},
                                 {"type": "segment_inclination", "mode": "endpoint", "at": "end", "max_deg": 20.0,
                                  "segments": [["hip_r", "knee_r"], ["hip_l", "knee_l"]]}),
    # the lift ends standing, measured on the trunk's own segments: the pelvis (midhip to
    # spine1) and the thorax (spine4 to neck_lower), both vertical in the neutral standing
    # posture, within 10 deg of vertical at the end (midhip to neck_lower alone is met by a
    # pelvis tipped forward under an extended spine: the chord of an arc)
    "upright_trunk": _add_terms(CASE, UPRIGHT_TRUNK),
    "upright_trunk_thighs": _add_terms(CASE, dict(UPRIGHT_TRUNK, segments=UPRIGHT_TRUNK["segments"] + [["hip_r", "knee_r"], ["hip_l", "knee_l"]])),
    # diagnosis of the arms' reach: the handles 0.03 m higher (the model's hand point is the
    # palm, 0.051 m below the wrist; the finger markers that set the handles sit on the
    # knuckles, about 0.08 m below it: 0.44 of the model's 0.183 m hand)
    "upright_trunk_reach": lambda d: _case(_add_terms(CASE, UPRIGHT_TRUNK)(d), CASE,
                                           box={**next(c for c in d["cases"] if c["name"] == CASE)["box"], "handle_height_m": 0.171}),
    "reach": lambda d: _case(d, CASE, box={**next(c for c in d["cases"] if c["name"] == CASE)["box"], "handle_height_m": 0.171}),
    # static balance at the end: accelerations zero too (the ZMP then the COM's projection)
    "rest_accelerations": lambda d: _case(d, CASE, terms=[dict(t, accelerations=True) if t["type"] == "rest" else t
                                                          for t in next(c for c in d["cases"] if c["name"] == CASE).get("terms", d["terms"])]),
    # the spine's flexion normaliser 250 -> 150 N m (as its other axes): effort dearer in the spine
    "spine_limit_150": lambda d: {**d, "torque_limits_Nm": {k: (150.0 if k == "spine*_flexion" else v) for k, v in d["torque_limits_Nm"].items()}},
    "upright_reach_spine_150": lambda d: VARIANTS["spine_limit_150"](VARIANTS["upright_trunk_reach"](d)),
    "upright_reach_passive": lambda d: VARIANTS["passive"](VARIANTS["upright_trunk_reach"](d)),
    "passive_upright": lambda d: VARIANTS["upright_end"](VARIANTS["passive"](d)),
    "riener_edrich_upright": lambda d: VARIANTS["upright_end"](VARIANTS["riener_edrich"](d)),
    # the book's weights are for its lift (Table 8.1: w1 0.1 effort, w2 0.9 stability); effort alone
    "effort_only": lambda d: _case(d, CASE, weights={"effort": 1.0, "stability": 0.0}),
    "moment_effort": lambda d: {**d, "terms": [dict(t, type="joint_moments") if t.get("name") == "effort" else t for t in d["terms"]]},
    # spine discomfort (book sec. 3.7.4, predyn.predict.comfort_terms): the four spine
    # flexions' squared deviation from neutral over their range plus the joint-limit
    # penalties, integrated over the lift, normalised by its value at the feasible solution
    # as the case's effort and stability are; weight w beside effort 0.1 and stability 0.9
    **{f"spine_discomfort_{w:g}": _add_terms(CASE, {"type": "discomfort", "mode": "cost", "name": "discomfort", "weight": w,
                                                  "dofs": ["spine*_flexion"]})
       for w in (0.03, 0.1, 0.3, 1.0, 3.0)},
    # the same without the joint-limit penalties (the squared deviations only)
    "spine_discomfort_1_nolimits": _add_terms(CASE, {"type": "discomfort", "mode": "cost", "name": "discomfort", "weight": 1.0,
                                                     "dofs": ["spine*_flexion"], "limit_penalty": False}),
    # lumbar passive stiffness alone (Anderson 1999's lumbar set on the summed spine
    # flexion, config/passive/lumbar_only written by this script from anderson1999.yaml)
    "lumbar_passive": lambda d: {**d, "passive_moments": {"table": str(_lumbar_table())}},
    # the measured lift's 100 % (the box's arrival) is not a rest posture: the subject's
    # hips still extend at ~50 deg/s and the trunk leans 16-18 deg forward there
    # (results/mocap/stoop*/joints.parquet); the task without the body at rest and upright
    # at the end (the box's end placement kept)
    "end_moving": lambda d: {**d, "terms": [t for t in d["terms"] if not (t["type"] in ("rest", "segment_inclination")
                                                                            and t.get("at") == "end")]},
    "end_moving_upright": lambda d: {**d, "terms": [t for t in d["terms"] if not (t["type"] == "rest" and t.get("at") == "end")]},
    # the spine is four flexion joints in series that carry nearly the same moment (one
    # erector spinae): with each normalised by 250 N m the effort counts that moment four
    # times; 500 N m per joint (= 250 sqrt(4)) counts it once
    "spine_once": lambda d: {**d, "torque_limits_Nm": {k: (500.0 if k == "spine*_flexion" else v) for k, v in d["torque_limits_Nm"].items()}},
    "spine_once_end_moving": lambda d: VARIANTS["spine_once"](VARIANTS["end_moving_upright"](d)),
    # the lift (1.12 s to the box's arrival) and then the body coming to rest standing with
    # the box held at its end placement (0.45 s: arrival to the excerpts' end in both
    # trials), the rest and upright conditions at the end of that
    "settle": _settle,
    "settle_spine_once": lambda d: VARIANTS["spine_once"](_settle(d)),
    "spine_once_lumbar_passive": lambda d: VARIANTS["spine_once"](VARIANTS["lumbar_passive"](d)),
    "spine_once_passive": lambda d: VARIANTS["spine_once"](VARIANTS["passive"](d)),
    # the weights rule identify fitted (config/identify_lifting.yaml, stoop_spine_share_fold1
    # and _fold2 end at the same weights): the effort, an effort without the spine
    # flexions beside it, and the stability
    "spine_share_identified": _spine_share(0.15012, 0.40807, 0.44181),
    # the same fitted with each inner solve from the case's guess (stoop_spine_share_guess_fold1/2)
    "spine_share_guess_identified": _spine_share(0.085337, 0.231969, 0.682694),
    "settle_spine_share_guess_identified": lambda d: _settle(VARIANTS["spine_share_guess_identified"](d)),
    # with those weights, the end without rest (the measured arrival is not one), and the
    # upright bound at 20 deg (the trials' pelvis 13-14 and thorax 16-18 deg at the arrival)
    # (the term changes first: the added term gives the case its own list)
    "spine_share_guess_end_moving": lambda d: VARIANTS["spine_share_guess_identified"](VARIANTS["end_moving_upright"](d)),
    "spine_share_guess_upright_20": lambda d: VARIANTS["spine_share_guess_identified"](_upright(d, 20.0)),
    "spine_share_guess_end_moving_upright_20": lambda d: VARIANTS["spine_share_guess_identified"](_upright(VARIANTS["end_moving_upright"](d), 20.0)),
}


def _lumbar_table():
    """config/passive/anderson1999.yaml with only its lumbar sets (a results/ copy)."""
    src = yaml.safe_load((REPO / "config" / "passive" / "anderson1999.yaml").read_text())
    src["dofs"] = [s for s in src["dofs"] if s["reference_coordinate"].startswith("lumbar")]
    out = REPO / "results" / "benchmarks" / "passive_lumbar_only.yaml"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(yaml.safe_dump(src, sort_keys=False))
    return out


def trials_input(config_path=REPO / "config" / "config.yaml", data_dir=REPO.parent / "shared" / "data"):
    cfg = yaml.safe_load(Path(config_path).read_text())
    specs = {t["name"]: t for t in cfg["mocap"]["trials"]}
    out = {}
    for k in TRIALS:
        det, _, _ = read_table(REPO / "results" / "mocap" / k / "determinants.parquet")
        grf, _, _ = read_table(REPO / "results" / "mocap" / k / "grf.parquet")
        c3d = Path(data_dir) / specs[k]["markers"]
        box = vl.read_box_csv(c3d.with_name(f"{c3d.stem}_15kgBox_2D.csv"), time_offset=float(specs[k]["forces"]["time_offset_s"]))
        out[k] = {"determinants": det, "grf": grf, "box": box, "mass_kg": float(specs[k]["subject"]["mass_kg"])}
    return out


def perturbed_guess(setup, seed, sd_deg):
    """The task's initial guess with its inner control points moved by N(0, sd_deg) deg
    (revolute DOFs; translations by N(0, sd_deg / 10) cm), seeded, clipped to the bounds:
    another start for the same problem. The ends (the static start and end postures) stay."""
    rev = np.array([setup.model.joints[setup.model.joint_index(n)].revolute for n in setup.layout.dof_names])
    sd = np.where(rev, np.radians(sd_deg), 0.001 * sd_deg)[:, None]
    return perturbed_start(setup, setup.initial_guess(), seed, sd, keep_ends=True, clip=True)


def run_variant(name, fn, case, trials, start=None, perturb=None):
    """Rows of one variant and its solution (a named trajectory); start: a named trajectory
    to start from (another variant's optimum) instead of the task's initial guess;
    perturb: (seed, sd_deg) for a perturbed initial guess (perturbed_guess)."""
    with variant_task(REPO / "config" / "tasks" / "lifting.yaml", fn, load_lifting_task) as task:
        t0 = time.perf_counter()
        setup = build_lifting_case(task, case, root=REPO)
        if perturb is not None:
            start = perturbed_guess(setup, *perturb)
        stages = dict(solve_stages(setup, start=start))
        wall = time.perf_counter() - t0
    use = "optimal" if stages["optimal"]["success"] else "feasible"
    sol = stages[use]
    ev = evaluate_grid(setup, sol["x"], sol["p"], 101)
    box = setup.extra_tables(ev)["box"][0]
    summary = pd.DataFrame([{"stage": use, "success": bool(sol["success"]), "status": sol["status"],
                             "body_mass_kg": setup.body.mass}])
    pred = {"profiles": grid_profiles(setup, ev), "grf": grf_table(ev), "box": box, "summary": summary}
    names = setup.model.dof_names
    qend = {n: float(np.degrees(ev["q"][i, -1])) for i, n in enumerate(names)}
    end = {"end_pelvis_tilt_deg": qend["pelvis_tilt"], "end_spine_flexion_sum_deg": sum(qend[f"spine{k}_flexion"] for k in (1, 2, 3, 4)),
           "feasible_iterations": int(stages["feasible"]["iterations"]), "optimal_solve_s": float(stages["optimal"].get("solve_s", np.nan))}
    rows = []
    for k in TRIALS:
        out = vl.run(pred, {k: trials[k]}, setup.model, title=f"{name} vs {k}", log=open("/dev/null", "w"))
        det, curves = out["determinants"], out["curves"]
        pd.DataFrame({"pct": curves["pct"], **{f"pred:{q}": v for q, v in curves["predicted"].items()},
                      **{f"{k}:{q}": v for q, v in curves["trials"][k].items()}}).to_parquet(
            REPO / "results" / "benchmarks" / f"lifting_ablation_curves_{name}_{k}.parquet")
        for r in det.itertuples(index=False):
            q = r.determinant
            pc, tc = curves["predicted"].get(q), curves["trials"][k].get(q)
            rows.append({"variant": name, "trial": k, "determinant": q, "rms_deg": float(r.rms), "r2": float(r.r2_keyframes),
                         "end_predicted_deg": float(np.asarray(pc)[-1]) if pc is not None else np.nan,
                         "end_measured_deg": float(np.asarray(tc)[-1]) if tc is not None else np.nan,
                         "objective": float(sol["objective"]), "optimal_iterations": int(stages["optimal"]["iterations"]),
                         "status": str(sol["status"]), "wall_s": wall, "warm_from": "" if start is None else "yes",
                         "start": 0 if perturb is None else int(perturb[0]), **end})
    return rows, named_trajectory(setup, sol["x"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--variants", default="default")
    ap.add_argument("--case", default=CASE)
    ap.add_argument("--out", default=str(REPO / "results" / "benchmarks" / "lifting_ablation.parquet"))
    ap.add_argument("--warm-from", default="", help="a variant solved first (from the initial guess) whose solution starts the others")
    ap.add_argument("--starts", type=int, default=1, help="solves per variant: the initial guess, then perturbed guesses (seeds 1, 2, ...)")
    ap.add_argument("--start-sd-deg", type=float, default=10.0, help="the perturbation's SD (deg) of the inner control points")
    args = ap.parse_args()
    trials = trials_input()
    out = Path(args.out)
    rows, start = [], None
    names = args.variants.split(",")
    if args.warm_from:
        names = [args.warm_from] + [n for n in names if n != args.warm_from]
    for name in names:
        print(f"[ablate] {name}: building and solving" + (f" from {args.warm_from}'s solution" if start is not None else ""), flush=True)
        new, sol = run_variant(name, VARIANTS[name], args.case, trials, start)
        rows += new
        for k in range(1, args.starts):
            print(f"[ablate] {name}: start {k} (initial guess perturbed by {args.start_sd_deg:g} deg)", flush=True)
            more, _ = run_variant(name, VARIANTS[name], args.case, trials, perturb=(k, args.start_sd_deg))
            rows += more
            r = more[0]
            print(f"[ablate] {name} start {k}: J {r['objective']:.4f}, {r['feasible_iterations']}+{r['optimal_iterations']} its, {r['status']}; "
                  f"end pelvis_tilt {r['end_pelvis_tilt_deg']:.1f}, spine flexion sum {r['end_spine_flexion_sum_deg']:.1f} deg; "
                  + ", ".join(f"{x['trial']} {x['determinant'].split('_')[0]} {x['rms_deg']:.1f}" for x in more
                              if x["determinant"] in ("hip_flexion", "knee_flexion", "trunk_flexion")), flush=True)
        if name == args.warm_from:
            start = sol
        r = [x for x in rows if x["variant"] == name][0]
        print(f"[ablate] {name}: J {r['objective']:.4f}, {r['feasible_iterations']}+{r['optimal_iterations']} its, {r['wall_s']:.0f} s, "
              f"{r['status']}; end pelvis_tilt {r['end_pelvis_tilt_deg']:.1f}, spine flexion sum {r['end_spine_flexion_sum_deg']:.1f} deg", flush=True)
        for x in rows:
            if x["variant"] == name and x["determinant"] in ("hip_flexion", "knee_flexion", "trunk_flexion"):
                print(f"    {x['trial']} {x['determinant']}: RMS {x['rms_deg']:.1f}, R2 {x['r2']:.2f}, end {x['end_predicted_deg']:.1f} "
                      f"(measured {x['end_measured_deg']:.1f})", flush=True)
    table = pd.DataFrame(rows)
    if out.exists():
        prev = pd.read_parquet(out)
        table = pd.concat([prev[~prev["variant"].isin(table["variant"])], table], ignore_index=True)
    if "start" not in table:
        table["start"] = 0
    table["start"] = table["start"].fillna(0).astype(int)
    out.parent.mkdir(parents=True, exist_ok=True)
    units = {c: ("deg" if c.endswith("_deg") else "s" if c == "wall_s" else "") for c in table.columns}
    write_table(out, table, units, {"reference": "Millard et al. 2017 stoop1, stoop2"})
    with pd.option_context("display.width", 200, "display.max_rows", 200):
        for values, digits in (("rms_deg", 1), ("r2", 2), ("end_predicted_deg", 1)):
            print(table.pivot_table(index=["variant", "start", "trial"], columns="determinant", values=values).round(digits))


if __name__ == "__main__":
    main()
