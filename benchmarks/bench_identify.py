"""Cost of cost-weight identification (issue 17 sec. 3; predyn.identify): the two-link
oracle of the default config by default; with --wholebody also the whole-body
identifications of config/identify_walking.yaml, identify_walking_groups.yaml and identify_lifting.yaml (they read
the mocap stage's processed trials, results/mocap/<trial>/, and the shared data: run the
mocap stage first; each takes tens of minutes on 2 cores).

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_identify.py [--wholebody] [--only NAME,...]

Prints a table and writes results/benchmarks/identify.parquet (task, name, n_weights,
n_inner_solves, n_evaluations, build_s, wall_s, loss_default, loss_identified,
test_error_default, test_error_identified [deg], weights, inner_solve_median_s,
inner_solve_max_s: the solve time of one inner solve, from the history). loss_*: the RMS against the
training trials at the default and the identified weights; test_error_*: the same against
the test trials (never fitted).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import pandas as pd
import yaml

from predyn.identify import spec, stage
from predyn.io import write_table

ROOT = Path(__file__).resolve().parents[1]
WHOLEBODY_CONFIGS = ("config/identify_walking.yaml", "config/identify_walking_groups.yaml", "config/identify_lifting.yaml")
UNITS = {"task": "", "name": "", "engine": "", "n_weights": "", "n_inner_solves": "", "n_evaluations": "", "build_s": "s",
         "wall_s": "s", "loss_default": "deg", "loss_identified": "deg", "test_error_default": "deg",
         "test_error_identified": "deg", "weights": "JSON {term: weight}", "inner_solve_median_s": "s", "inner_solve_max_s": "s"}


def entries(wholebody):
    base = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    out = [(e, base) for e in base.get("identify") or []]
    if wholebody:
        for f in WHOLEBODY_CONFIGS:
            out += [(e, base) for e in yaml.safe_load((ROOT / f).read_text())["identify"]]
    return out


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--wholebody", action="store_true", help="also the walking and lifting identifications (long)")
    ap.add_argument("--only", default="", help="comma-separated identification names")
    args = ap.parse_args(argv)
    only = set(filter(None, args.only.split(",")))
    rows = []
    for entry, cfg in entries(args.wholebody):
        if only and entry["name"] not in only:
            continue
        spec.check([entry], "bench_identify", root=ROOT)
        data_dir = (ROOT / cfg.get("data_dir", "../shared/data")).resolve()
        from predyn.mocap.workflow import trial_specs

        trials = trial_specs(cfg.get("mocap", {"trials": []}))
        files = {k: str(ROOT / v) if not Path(v).is_absolute() else v
                 for k, v in spec.rule_inputs(entry, data_dir, trials).items()}
        missing = [v for v in files.values() if not Path(v).exists()]
        if missing:
            print(f"[bench_identify] {entry['name']}: skipped, missing {missing}", file=sys.stderr)
            continue
        res = stage.run(entry, files, data_dir=data_dir, mocap_trials=trials, root=ROOT,
                        progress=lambda m, n=entry["name"]: print(f"[bench_identify {n}] {m}", file=sys.stderr, flush=True))
        s = dict(res["summary"])
        hist = res["history"][0]
        solve = pd.to_numeric(hist["solve_s"], errors="coerce") if "solve_s" in hist else pd.Series(dtype=float)
        s["inner_solve_median_s"], s["inner_solve_max_s"] = float(solve.median()), float(solve.max())
        s["weights"] = json.dumps({k: round(v, 6) for k, v in s["weights"].items()})
        rows.append(s)
    df = pd.DataFrame(rows, columns=list(UNITS))
    pd.set_option("display.width", 200)
    print(df.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    out = ROOT / "results" / "benchmarks" / "identify.parquet"
    write_table(out, df, UNITS, {"benchmark": "bench_identify", "wholebody": bool(args.wholebody)})
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
