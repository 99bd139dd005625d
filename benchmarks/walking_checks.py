"""The walking physics checks of issue 17 sec. 4, read from the written files of each case.

    .venv/bin/python benchmarks/walking_checks.py [--cases step,speed_1.0,speed_1.4,stride] [--root results]

Per case (results/predict/walking/<case>/): J and iterations of the optimal stage, the
ZMP inside share and least margin, the largest torque-limit ratio (the 101-point grid),
the virtual residual, the vertical impulse over the step against m g T, and the left
foot's vertical GRF over its stance (the step and its mirror as one stride, as
predyn.validate.walking does): the two peaks (first and second half of stance, BW) and
the valley between them; plus the peak hip and knee extension moments (N m/kg) and
Schwartz 2008 Free's means +- 2 SD of those peaks. Prints a table and writes
results/benchmarks/walking_checks.parquet.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "src"))

from bench_table import report  # noqa: E402
from predyn.tasks.wholebody import load_wholebody_task  # noqa: E402
from predyn.validate.walking import schwartz_bands, stride_curves  # noqa: E402

G = 9.8062


def grf_peaks(fy):
    """(first peak, valley, second peak) of a stance's vertical GRF (BW): the largest values
    before and after mid-stance and the least between them."""
    on = np.flatnonzero(fy > 0.05)
    a, b = on[0], on[-1]
    mid = (a + b) // 2
    i1 = a + int(np.argmax(fy[a:mid]))
    i2 = mid + int(np.argmax(fy[mid : b + 1]))
    return float(fy[i1]), float(fy[i1 : i2 + 1].min()), float(fy[i2])


def schwartz_peak_band(bands, quantity):
    """(mean, SD) of the Schwartz Free peak of a curve: the mean curve's peak and the SD there."""
    r = bands[bands["determinant"] == quantity].reset_index(drop=True)
    k = int(np.argmax(r["mean"].to_numpy()))
    return float(r["mean"].iloc[k]), float(r["sd"].iloc[k])


def case_row(root, case, bands, task):
    d = Path(root) / "predict" / "walking" / case
    s = pd.read_parquet(d / "summary.parquet").iloc[-1]
    prof, grf = pd.read_parquet(d / "profiles.parquet"), pd.read_parquet(d / "grf.parquet")
    mass = float(s["body_mass_kg"])
    t = np.sort(grf["time"].unique())
    fy = grf.groupby("time")["fy"].sum().reindex(t).to_numpy()
    impulse = np.trapezoid(fy, t) / (mass * G * (t[-1] - t[0]))
    # a step is mirrored into its stride; a stride's tables cover it already
    curves = stride_curves(prof, grf, None, mass, mirror=int(task.case(case)["gait"].get("steps", 1)) == 1)
    v = curves[curves["quantity"] == "grf_vertical_l"].sort_values("pct")
    p1, valley, p2 = grf_peaks(v["value"].to_numpy())
    out = {}
    for q, key in (("hip_extension_moment_l", "hip_ext"), ("knee_extension_moment_l", "knee_ext")):
        mean, sd = schwartz_peak_band(bands, q)
        pk = float(curves.loc[curves["quantity"] == q, "value"].max())
        out |= {f"{key}_moment_peak": pk, f"{key}_schwartz_mean": mean, f"{key}_schwartz_sd": sd,
                f"{key}_within_2sd": bool(abs(pk - mean) <= 2 * sd)}
    return {"case": case, "J": float(s["objective"]), "iterations": int(s["iterations"]), "solve_s": float(s["solve_s"]),
            "zmp_inside_share": float(s["zmp_inside_share"]), "min_zmp_margin_m": float(s["min_zmp_margin_m"]),
            "max_torque_limit_ratio": float(s["max_torque_limit_ratio"]), "max_virtual_residual_rel": float(s["max_virtual_residual_rel"]),
            "impulse_over_mgT": float(impulse), "grf_peak1_bw": p1, "grf_valley_bw": valley, "grf_peak2_bw": p2, **out}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", default="step,speed_1.0,speed_1.4,stride")
    ap.add_argument("--root", default=str(REPO / "results"))
    ap.add_argument("--data-dir", default=str(REPO.parent / "shared" / "data"))
    ap.add_argument("--out", default=str(REPO / "results" / "benchmarks" / "walking_checks.parquet"))
    args = ap.parse_args()
    bands = schwartz_bands(Path(args.data_dir) / "normative" / "schwartz2008")
    task = load_wholebody_task(REPO / "config" / "tasks" / "walking.yaml")
    rows = [case_row(args.root, c, bands, task) for c in args.cases.split(",")]
    report(pd.DataFrame(rows), args.out)


if __name__ == "__main__":
    main()
