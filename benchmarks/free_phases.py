"""Free phase durations (predyn.predict.time_warp) on running's 3_m_s_free_phases: where the
durations end from several initial splits, and the objective with the flight's share held
at values near a solution (warm started from it). Prints a table and writes
results/benchmarks/free_phases.parquet (start, held flight share, iterations, J, durations,
peak vertical GRF, flight residual).

    .venv/bin/python benchmarks/free_phases.py --starts 0.36,0.36,0.28 0.4,0.4,0.2 --hold 0.27,0.29
"""

from __future__ import annotations

import argparse
import copy
import sys
from pathlib import Path

import pandas as pd

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from predyn.tasks.named import named_trajectory  # noqa: E402
from predyn.tasks.wholebody import build_wholebody_case, load_wholebody_task  # noqa: E402
from predyn.tasks.wholebody_run import evaluate_grid, gait_checks, solve_stages  # noqa: E402


def _row(setup, stages, start, held):
    o = stages["optimal"]
    ev = evaluate_grid(setup, o["x"], o["p"], 201)
    ch = gait_checks(setup, ev)
    T = setup.layout.duration
    return {"start": start, "held_flight_share": held, "feasible_iterations": stages["feasible"]["iterations"],
            "optimal_iterations": o["iterations"], "status": o["status"], "J": o["objective"],
            **{f"{k}_share": v / T for k, v in ev["phase_durations"].items()},
            "peak_vertical_grf_bw": ch["peak_vertical_grf_bw"], "max_flight_reaction_rel": ch["max_flight_reaction_rel"]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--task", default=str(REPO / "config" / "tasks" / "running.yaml"))
    ap.add_argument("--case", default="3_m_s_free_phases")
    ap.add_argument("--starts", nargs="+", default=["0.36,0.36,0.28", "0.4,0.4,0.2"], help="initial fractions per phase")
    ap.add_argument("--hold", default="", help="flight shares held (from the first start's solution), comma-separated")
    ap.add_argument("--out", default=str(REPO / "results" / "benchmarks" / "free_phases.parquet"))
    a = ap.parse_args()
    task = load_wholebody_task(a.task)
    rows = []
    for k, start in enumerate(a.starts):
        gait = copy.deepcopy(task.case(a.case)["gait"])
        for ph, f in zip(gait["phases"], (float(v) for v in start.split(","))):
            ph["duration"] = {**ph["duration"], "initial": f}
        setup = build_wholebody_case(task, a.case, root=REPO, overrides={"gait": gait})
        st = dict(solve_stages(setup))
        rows.append(_row(setup, st, start, float("nan")))
        print(rows[-1], flush=True)
        if k == 0 and a.hold:
            named = named_trajectory(setup, st["optimal"]["x"])
            i = setup.nlp.glabels.index("duration@flight / T")
            for share in (float(v) for v in a.hold.split(",")):
                setup.nlp.lbg[i] = setup.nlp.ubg[i] = share
                rows.append(_row(setup, dict(solve_stages(setup, start=named)), start, share))
                print(rows[-1], flush=True)
    df = pd.DataFrame(rows)
    print(df.to_string(index=False))
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    df.to_parquet(a.out)


if __name__ == "__main__":
    main()
