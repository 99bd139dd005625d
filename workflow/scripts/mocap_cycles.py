"""Snakemake adapter for rule cycles: determinants over the whole trial (determinants.parquet:
time, determinant, value, unit), gait/lift events (events.parquet) and the time-normalised
cycles (cycles.parquet: trial, cycle, foot, pct, determinant, value), plus a figure."""


import numpy as np
import yaml

from predyn.io import config_hash, read_table, save_figure, write_table
from predyn.mocap import workflow as wf
from predyn.mocap.events import events_table
from predyn.model import model_from_dict
from predyn.validate.determinants import determinants_table

sm = snakemake  # noqa: F821
from predyn.io.script import start_log  # noqa: E402  (first: errors end as one line in the log)

start_log(sm)

spec = sm.params.spec
joints, _, jmeta = read_table(sm.input.joints)
subject = yaml.safe_load(open(sm.input.subject, encoding="utf-8"))
model = model_from_dict(subject["model"], file=sm.input.subject)
out = wf.run_cycles(spec, joints, model, sm.params.data_dir, mocap=sm.params.mocap, joints_meta=jmeta)

meta = {
    "trial": spec["name"],
    "task": spec["task"],
    "model": model.name,
    "model_digest": model.digest,
    "config_hash": config_hash(spec),
    "cycles": [list(c) for c in out["cycles"]],
    "dropped_cycles": out["dropped_cycles"],
    "conventions": "degrees, anatomical signs of the model (flexion/dorsiflexion positive); pelvic_tilt and hip "
    "flexion against the ASIS-PSIS plane (Plug-in Gait); pelvic_tilt anterior "
    "positive; pelvic_rotation ipsilateral side forward positive; pelvic_lateral_displacement m to "
    "the right of the line of progression; trunk_flexion = sum of spine flexions",
}
save_figure(wf.cycles_figure(out["table"], spec["name"], task=spec["task"]), sm.output.figure)
ev = events_table(out["events"]) if out["events"] else None
if ev is None:
    import pandas as pd

    ev = pd.DataFrame(
        {
            "time": np.array([], float),
            "foot": np.array([], object),
            "event": np.array([], object),
            "source": np.array([], object),
        }
    )
write_table(sm.output.events, ev, {"time": "s", "foot": "", "event": "", "source": ""}, meta)
write_table(
    sm.output.determinants,
    determinants_table(out["time"], out["determinants"], out["valid"]),
    {"time": "s", "determinant": "", "value": "deg (m for pelvic_lateral_displacement)", "unit": "", "valid": ""},
    meta,
)
write_table(
    sm.output.cycles,
    out["table"],
    {
        "trial": "",
        "cycle": "",
        "foot": "",
        "pct": "%",
        "determinant": "",
        "value": "deg (m for pelvic_lateral_displacement)",
        "t_start": "s",
        "t_end": "s",
    },
    meta,
)
