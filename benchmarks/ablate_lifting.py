"""Realism diagnosis of the predicted stoop lift by ablation (issue 17 sec. 1).

    .venv/bin/python benchmarks/ablate_lifting.py [--variants default,upright_end,...] [--case millard2017_stoop]

Each variant is config/tasks/lifting.yaml with one change (a function of the task's YAML
dict, written to a temporary task file). The case is solved (both stages) and compared,
as rule validate_lifting does (predyn.validate.lifting.run), with each Millard 2017 stoop
trial on its own (results/mocap/stoop{1,2}/determinants.parquet and grf.parquet from the
mocap stage: `tools/run.sh results/mocap/stoop1/determinants.parquet ...` first).
No variant is fitted to the trials: each changes one modelling decision and the table
shows what that does. Prints a table and writes results/benchmarks/lifting_ablation.parquet
(variant, trial, determinant, rms_deg, r2, end_predicted_deg, end_measured_deg, J, its, status).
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

from variant_task import variant_task  # noqa: E402
from predyn.io import read_table, write_table  # noqa: E402
from predyn.tasks.lifting import build_lifting_case, load_lifting_task  # noqa: E402
from predyn.tasks.wholebody_run import evaluate_grid, grf_table, profiles_table, solve_stages  # noqa: E402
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


CASE = "millard2017_stoop"
VARIANTS = {
    "default": lambda d: d,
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
    "passive_upright": lambda d: VARIANTS["upright_end"](VARIANTS["passive"](d)),
    "riener_edrich_upright": lambda d: VARIANTS["upright_end"](VARIANTS["riener_edrich"](d)),
    # the book's weights are for its lift (Table 8.1: w1 0.1 effort, w2 0.9 stability); effort alone
    "effort_only": lambda d: _case(d, CASE, weights={"effort": 1.0, "stability": 0.0}),
    "moment_effort": lambda d: {**d, "terms": [dict(t, type="joint_moments") if t.get("name") == "effort" else t for t in d["terms"]]},
}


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


def run_variant(name, fn, case, trials):
    with variant_task(REPO / "config" / "tasks" / "lifting.yaml", fn, load_lifting_task) as task:
        t0 = time.perf_counter()
        setup = build_lifting_case(task, case, root=REPO)
        stages = dict(solve_stages(setup))
        wall = time.perf_counter() - t0
    use = "optimal" if stages["optimal"]["success"] else "feasible"
    sol = stages[use]
    ev = evaluate_grid(setup, sol["x"], sol["p"], 101)
    box = setup.extra_tables(ev)["box"][0]
    summary = pd.DataFrame([{"stage": use, "success": bool(sol["success"]), "status": sol["status"],
                             "body_mass_kg": setup.body.mass}])
    pred = {"profiles": profiles_table(setup, ev), "grf": grf_table(ev), "box": box, "summary": summary}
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
                         "status": str(sol["status"]), "wall_s": wall})
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--variants", default="default")
    ap.add_argument("--case", default=CASE)
    ap.add_argument("--out", default=str(REPO / "results" / "benchmarks" / "lifting_ablation.parquet"))
    args = ap.parse_args()
    trials = trials_input()
    out = Path(args.out)
    rows = []
    for name in args.variants.split(","):
        print(f"[ablate] {name}: building and solving", flush=True)
        rows += run_variant(name, VARIANTS[name], args.case, trials)
        r = [x for x in rows if x["variant"] == name][0]
        print(f"[ablate] {name}: J {r['objective']:.4f}, {r['optimal_iterations']} its, {r['wall_s']:.0f} s, {r['status']}", flush=True)
    table = pd.DataFrame(rows)
    if out.exists():
        prev = pd.read_parquet(out)
        table = pd.concat([prev[~prev["variant"].isin(table["variant"])], table], ignore_index=True)
    out.parent.mkdir(parents=True, exist_ok=True)
    units = {c: ("deg" if c.endswith("_deg") else "s" if c == "wall_s" else "") for c in table.columns}
    write_table(out, table, units, {"reference": "Millard et al. 2017 stoop1, stoop2"})
    with pd.option_context("display.width", 200, "display.max_rows", 200):
        print(table.pivot_table(index=["variant", "trial"], columns="determinant", values="rms_deg").round(1))
        print(table.pivot_table(index=["variant", "trial"], columns="determinant", values="r2").round(2))
        print(table.pivot_table(index=["variant", "trial"], columns="determinant", values="end_predicted_deg").round(1))


if __name__ == "__main__":
    main()
