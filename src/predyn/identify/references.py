"""Training and test data as References (predyn.identify.metrics) on the grid 0..100 %:

- `{oracle: {weights, params}}`: a prediction with known weights (and NLP parameters, e.g.
  another hand load) treated as measured data: the oracle of the method's test;
- `{trial: <mocap trial>}`: a walk processed by the mocap stage (results/mocap/<trial>/
  cycles.parquet: both feet's cycles pooled as the left side's, predyn.validate.
  walking_stage.measured_curves; mean cycle, band mean +- band_z SD over the cycles when
  there are at least min_cycles_band of them), or a lift (results/mocap/<trial>/
  determinants.parquet and the box CSV beside its C3D: the six determinants over % lift
  height, predyn.validate.lifting; no band: one trial);
- `{schwartz2008: <speed group>}`: the Schwartz et al. 2008 normative band (mean +- 1 SD,
  the table's own) of that speed group.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from predyn.errors import InputError
from predyn.identify.metrics import Reference, resample


def kind(spec):
    for k in ("oracle", "trial", "schwartz2008"):
        if k in spec:
            return k
    raise ValueError(f"a reference is one of oracle, trial, schwartz2008; got {sorted(spec)}")


def name(spec):
    k = kind(spec)
    if "name" in spec:
        return str(spec["name"])
    return {"oracle": "oracle", "trial": str(spec.get("trial")), "schwartz2008": f"schwartz2008_{spec.get('schwartz2008')}"}[k]


def inputs(spec, engine, data_dir, mocap_trials):
    """{role: path} the reference reads (for the rule's inputs)."""
    k, n = kind(spec), name(spec)
    if k == "oracle":
        return {}
    if k == "schwartz2008":
        return {f"schwartz_{n}": str(Path(data_dir) / "normative" / "schwartz2008")}
    trial = spec["trial"]
    if engine == "walking":
        return {f"cycles_{n}": f"results/mocap/{trial}/cycles.parquet"}
    if trial not in mocap_trials:
        raise InputError("<config>", f"identify trial {trial}", f"a mocap trial of the config ({sorted(mocap_trials)})", trial)
    c3d = Path(data_dir) / mocap_trials[trial]["markers"]
    return {f"determinants_{n}": f"results/mocap/{trial}/determinants.parquet",
            f"box_{n}": str(c3d.with_name(f"{c3d.stem}_15kgBox_2D.csv"))}


def oracle(spec, predictor, progress=None):
    """The prediction at the oracle's weights (normalised) and parameters, as a Reference."""
    from predyn.identify.weights import normalise

    o = spec["oracle"]
    w = normalise(o["weights"])
    params = {k: np.asarray(v, float) for k, v in (o.get("params") or {}).items()}
    curves, info = predictor.predict(w, params)
    if not info["success"]:
        raise RuntimeError(f"oracle {name(spec)}: the prediction at weights {w} failed ({info['status']})")
    if progress:
        progress(f"oracle {name(spec)}: predicted at {w} ({info['status']})")
    return Reference(name(spec), predictor.pct, curves, params=params, source=f"prediction at weights {w}")


def walking_trial(spec, path, n=101, z=1.96, min_cycles_band=3):
    from predyn.io import read_table
    from predyn.validate.walking_stage import measured_band, measured_curves

    cycles, _, meta = read_table(path)
    cycle_list = [tuple(c) for c in json.loads(meta.get("cycles", "[]"))]
    curves, _ = measured_curves(cycles, cycle_list, n=n)
    curves = curves[curves["unit"] == "deg"]
    if curves.empty:
        raise InputError(path, "determinant", "gait cycles of the walking determinants", "none")
    band = measured_band(curves, z)
    ncyc = curves.groupby("quantity").apply(lambda g: g[["foot", "cycle"]].drop_duplicates().shape[0], include_groups=False)
    mean, lo, hi = {}, {}, {}
    for q, g in band.groupby("determinant"):
        mean[q] = resample(g["pct"], g["mean"], n)
        if ncyc.get(q, 0) >= min_cycles_band:
            lo[q], hi[q] = resample(g["pct"], g["lower"], n), resample(g["pct"], g["upper"], n)
    return Reference(name(spec), np.linspace(0, 100, n), mean, lo or None, hi or None, source=str(path))


def schwartz(spec, directory, n=101):
    from predyn.validate.walking import schwartz_bands

    group = str(spec["schwartz2008"])
    b = schwartz_bands(directory, group, 1.0)
    mean, lo, hi = {}, {}, {}
    for q, g in b.groupby("determinant"):
        g = g.sort_values("pct")
        mean[q], lo[q], hi[q] = (resample(g["pct"], g[c], n) for c in ("mean", "lower", "upper"))
    return Reference(name(spec), np.linspace(0, 100, n), mean, lo, hi, source=f"Schwartz 2008 {group} (mean +- 1 SD)")


def lifting_trial(spec, determinants_path, box_path, time_offset_s=None, n=101, side="mean", rest_tol_m=0.002):
    from predyn.io import read_table
    from predyn.validate.lifting import lift_curves, measured_series, read_box_csv, six_determinants

    det, _, _ = read_table(determinants_path)
    box = read_box_csv(box_path, time_offset=time_offset_s)
    t, dets = measured_series(det, where=str(determinants_path))
    pct, c = lift_curves(t, six_determinants(dets, side), box["time"], box["y"], n, rest_tol_m, where=str(box_path))
    return Reference(name(spec), pct, {d: np.asarray(v, float) for d, v in c.items()}, source=str(determinants_path))


def build(spec, engine, predictor, files, settings, mocap_trials=None, progress=None):
    """The Reference of one entry of train/test. files: the rule's inputs by role."""
    k, n = kind(spec), name(spec)
    npts = int(settings.get("n_points", 101))
    if k == "oracle":
        return oracle(spec, predictor, progress)
    if k == "schwartz2008":
        return schwartz(spec, files[f"schwartz_{n}"], npts)
    if engine == "walking":
        return walking_trial(spec, files[f"cycles_{n}"], npts, float(settings.get("band_z", 1.96)),
                             int(settings.get("min_cycles_band", 3)))
    tr = (mocap_trials or {}).get(spec["trial"], {})
    offset = float((tr.get("forces") or {}).get("time_offset_s", 0.0))
    return lifting_trial(spec, files[f"determinants_{n}"], files[f"box_{n}"], offset, npts, settings.get("side", "mean"),
                         float(settings.get("rest_tol_m", 0.002)))
