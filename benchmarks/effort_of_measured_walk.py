"""The walking task's effort, evaluated on a measured walk and on the predictions (issue 17).

    .venv/bin/python benchmarks/effort_of_measured_walk.py [--cases step,speed_1.0]

A diagnosis of the cost, not of the optimiser: if people minimised this effort, the measured
walk would cost at least as much as the predicted optimum, and its cost would sit in the same
DOFs. Both are scored with the task's own normalisers (the torque limits of
config/tasks/walking.yaml for the model's body, `p_default`):

- measured: the inverse-dynamics joint moments of a processed trial
  (`results/mocap/<trial>/moments.parquet`, rule `mocap`; N m/kg, scaled to the task body's
  mass), over the trial's first complete right-foot cycle (`cycles.parquet`);
- predicted: the joint moments of `results/predict/walking/<case>/profiles.parquet` over the
  step (net moments, as the measured ones are; the cost's active torques differ from them
  by the passive moments, small inside the step's ranges); the step and its mirror make
  one stride, so the left and right DOFs of a pair are summed over the step.

Per DOF (left and right summed): the mean of (tau / limit)^2 over the cycle (1/s), so walks
of different duration compare as rates. Only the task's active DOFs (frozen ones carry no
cost). Prints the table and writes results/benchmarks/walking_effort_measured.parquet (one
row per DOF pair and source; `share` = the DOF's part of its source's total).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from predyn.io import write_table  # noqa: E402
from predyn.tasks.wholebody import build_wholebody_case  # noqa: E402


def pair_name(dof):
    return dof[:-2] if dof.endswith(("_l", "_r")) else dof


def limits_of(case):
    """Active DOF names -> torque limit (N m) of the walking task's case."""
    # the limits only: nothing compiled (the task's gcc would take 45 s on an empty cache)
    setup = build_wholebody_case(str(REPO / "config" / "tasks" / "walking.yaml"), case, root=REPO,
                                 overrides={"transcription": {"compile": "none"}})
    lim = np.asarray(setup.p_default)[setup.body.params.slice("torque_limit")]
    return {setup.model.dof_names[i]: float(lim[k]) for k, i in enumerate(setup.body.actuated)}, setup.body.mass


def measured_rates(trial, limits, mass):
    base = REPO / "results" / "mocap" / trial
    mom = pd.read_parquet(base / "moments.parquet")
    cyc = pd.read_parquet(base / "cycles.parquet")
    c = cyc[(cyc.foot == "r") & (cyc.cycle == cyc[cyc.foot == "r"].cycle.min())]
    t0, t1 = float(c.t_start.iloc[0]), float(c.t_end.iloc[0])
    mom = mom[(mom.time >= t0) & (mom.time <= t1) & mom.dof.isin(limits)]
    rate = mom.groupby("dof").apply(lambda g: float(np.mean((g.tau_per_kg.to_numpy() * mass / limits[g.name]) ** 2)))
    return rate.groupby(pair_name).sum(), t1 - t0


def predicted_rates(case, limits):
    prof = pd.read_parquet(REPO / "results" / "predict" / "walking" / case / "profiles.parquet")
    prof = prof[prof.dof.isin(limits)]
    prof = prof.assign(e=(prof.tau / prof.dof.map(limits)) ** 2)
    rate = prof.groupby("dof").e.mean()
    return rate.groupby(pair_name).sum(), float(prof.time.max() - prof.time.min())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--trial", default="subject01_walk1")
    ap.add_argument("--cases", default="step,speed_1.0")
    ap.add_argument("--output", default=str(REPO / "results" / "benchmarks" / "walking_effort_measured.parquet"))
    args = ap.parse_args()
    cases = args.cases.split(",")
    limits, mass = limits_of(cases[0])
    cols, durations = {}, {}
    cols[f"measured:{args.trial}"], durations[f"measured:{args.trial}"] = measured_rates(args.trial, limits, mass)
    for case in cases:
        cols[f"predicted:{case}"], durations[f"predicted:{case}"] = predicted_rates(case, limits)
    table = pd.DataFrame(cols).fillna(0.0)
    table = table.loc[table.max(axis=1).sort_values(ascending=False).index]
    pd.set_option("display.width", 200)
    shown = table[table.max(axis=1) > 1e-3]
    print(shown.to_string(float_format=lambda v: f"{v:.4f}"))
    print("total (1/s): " + ", ".join(f"{k} {v:.4f}" for k, v in table.sum().items()))
    print("duration (s; a stride measured, a step predicted): " + ", ".join(f"{k} {v:.3f}" for k, v in durations.items()))
    rows = [{"dof": dof, "source": src, "effort_rate": float(v), "share": float(v / table[src].sum()), "duration_s": durations[src]}
            for src in table.columns for dof, v in table[src].items()]
    out = Path(args.output)
    out.parent.mkdir(parents=True, exist_ok=True)
    write_table(out, pd.DataFrame(rows), {"dof": "", "source": "", "effort_rate": "1/s", "share": "", "duration_s": "s"},
                {"benchmark": "walking_effort_measured", "trial": args.trial, "body_mass_kg": mass})
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
