"""How fast the centre of pressure moves: the predicted step's ZMP against a measured walk's
whole-body centre of pressure (issue 17 sec. 1, diagnosis; docs/realism.md "The ZMP's
speed at the phase switches").

    .venv/bin/python benchmarks/zmp_speed.py [--zmp results/predict/walking/step/zmp.parquet]
        [--grf results/mocap/subject01_walk1/grf.parquet] [--out results/benchmarks/zmp_speed.parquet]

Measured: the force-weighted mean of the feet's centres of pressure (grf.parquet of the
mocap stage, ground frame: x forward, z lateral) where the feet carry more than half the
trial's peak vertical force (both feet on the plates). Predicted: zmp.parquet's x, z on the
profile grid, per phase. Speeds are central differences in the ground plane (m/s).
Prints a table and writes it (source, phase, n, median, p95, max, max_fore_aft,
max_lateral).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd
from bench_table import report

ROOT = Path(__file__).resolve().parents[1]


def speeds(t, x, z):
    """(speed, |dx/dt|, |dz/dt|) in m/s of a path sampled at times t."""
    vx, vz = np.gradient(x, t), np.gradient(z, t)
    return np.hypot(vx, vz), np.abs(vx), np.abs(vz)


def row(source, phase, v, vx, vz):
    return {"source": source, "phase": phase, "n": int(v.size), "median": float(np.median(v)), "p95": float(np.percentile(v, 95)),
            "max": float(v.max()), "max_fore_aft": float(vx.max()), "max_lateral": float(vz.max())}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--zmp", default=str(ROOT / "results" / "predict" / "walking" / "step" / "zmp.parquet"))
    ap.add_argument("--grf", default=str(ROOT / "results" / "mocap" / "subject01_walk1" / "grf.parquet"))
    ap.add_argument("--out", default=str(ROOT / "results" / "benchmarks" / "zmp_speed.parquet"))
    a = ap.parse_args(argv)
    g = pd.read_parquet(a.grf)
    w = g.pivot_table(index="time", columns="foot", values=["fy", "cop_x", "cop_z"]).fillna(0.0)
    t = w.index.to_numpy(float)
    fy = w["fy"].sum(axis=1).to_numpy()
    cx = (w["cop_x"] * w["fy"]).sum(axis=1).to_numpy() / np.maximum(fy, 1e-9)
    cz = (w["cop_z"] * w["fy"]).sum(axis=1).to_numpy() / np.maximum(fy, 1e-9)
    on = fy > 0.5 * fy.max()
    v, vx, vz = speeds(t, cx, cz)
    rows = [row(f"measured {Path(a.grf).parent.name}", "both feet on the plates", v[on], vx[on], vz[on])]
    z = pd.read_parquet(a.zmp)
    v, vx, vz = speeds(z["time"].to_numpy(float), z["x"].to_numpy(float), z["z"].to_numpy(float))
    src = f"predicted {Path(a.zmp).parent.name}"
    rows.append(row(src, "all", v, vx, vz))
    for ph in z["phase"].unique():
        m = z["phase"].to_numpy() == ph
        rows.append(row(src, str(ph), v[m], vx[m], vz[m]))
    df = pd.DataFrame(rows)
    report(df, a.out, "{:.2f}")


if __name__ == "__main__":
    main()
