"""Snakemake adapter for rule validate_lifting (issue 11 sec. 3): a predicted lift against the
Millard 2017 stoop trials (predyn.validate.lifting.run); writes determinants, keyframes, grf
and summary tables and the figures."""

from predyn.io.script import start_log

sm = snakemake  # noqa: F821
start_log(sm)

from pathlib import Path  # noqa: E402

import yaml  # noqa: E402

from predyn.io import config_hash, read_table, save_figure, write_table  # noqa: E402
from predyn.model import load_model  # noqa: E402
from predyn.validate import lifting as vl  # noqa: E402

case = sm.wildcards.case
cfg = vl.settings(sm.params.settings, sm.params.validate)
tables = {}
for role in ("profiles", "grf", "box", "summary"):
    tables[role], _, meta = read_table(sm.input[role])
    if role == "profiles":
        pmeta = meta
task_file = Path(sm.params.task_file)
model_path = "config/models/wholebody.yaml"
if task_file.is_file():
    model_path = (yaml.safe_load(task_file.read_text()) or {}).get("model", model_path)
model = load_model(Path(model_path))

trials = {}
for name, spec in sm.params.trials.items():
    det, _, _ = read_table(sm.input[f"determinants_{name}"])
    grf, _, _ = read_table(sm.input[f"grf_{name}"])
    # the box CSV shares the force CSV's clock (the original trial's): the same shift as rule grf
    offset = float((spec.get("forces") or {}).get("time_offset_s", 0.0))
    trials[name] = {
        "determinants": det,
        "grf": grf,
        "box": vl.read_box_csv(sm.input[f"box_{name}"], time_offset=offset),
        "mass_kg": float(spec["subject"]["mass_kg"]),
    }

out = vl.run(tables, trials, model, cfg, title=f"lifting/{case}")
meta = {
    "task": "lifting",
    "case": case,
    "model": model.name,
    "prediction_stage": pmeta.get("solution_stage", str(out["summary"]["prediction_stage"].iloc[0])),
    "config_hash": config_hash({"settings": cfg, "trials": sorted(trials)}),
    "settings": cfg,
    "trials": sorted(trials),
    "conventions": "x = % lift height (the box centre's rise, lowest to highest point, first crossings, "
    f"ends {cfg['rest_tol_m']} m inside); angles deg, model anatomical signs, hip flexion against the "
    "ASIS-PSIS plane, trunk = sum of the spine flexions, sided = mean of r and l unless side says; "
    "E = integral over the lift-height fraction of the squared error vs the trials' mean (deg^2); band = "
    "min-max of the trials; GRF = total vertical over the feet in body weights",
}
for key in ("determinants", "keyframes", "grf", "summary"):
    write_table(sm.output[key], out[key], vl.table_units(out[key]), meta)
fig_dir = Path(sm.output.figures)
fig_dir.mkdir(parents=True, exist_ok=True)
for name, fig in out["figures"].items():
    save_figure(fig, fig_dir / f"{name}.png")
