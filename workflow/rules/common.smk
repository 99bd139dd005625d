# Shared helpers for all rule files.
import os
from pathlib import Path

DATA_DIR = Path(config.get("data_dir", "../shared/data"))
# the files of data/registry.yaml absent under data_dir (python -m predyn.data fetch gets
# them); HAVE_DATA: every file some stage uses is there. Listed once: tools/run.sh has
# printed the same list after its fetch (PREDYN_DATA_REPORTED).
from predyn.data import load_registry, missing, skip_message

_DATA_REGISTRY = load_registry()
DATA_MISSING = missing(DATA_DIR, _DATA_REGISTRY)
HAVE_DATA = DATA_DIR.is_dir() and not any(e.used_by for e in DATA_MISSING)
if DATA_MISSING and not os.environ.get("PREDYN_DATA_REPORTED"):
    print(skip_message(DATA_DIR, DATA_MISSING, len(_DATA_REGISTRY)), file=sys.stderr)
# where the rule files report each trial or comparison skipped for want of data: nowhere
# when tools/run.sh has listed them
DATA_LOG = (
    open(os.devnull, "w") if os.environ.get("PREDYN_DATA_REPORTED") else sys.stderr
)

# -- parse-time checks a schema cannot express: unique names, lower <= upper ------------
from predyn.schemas.checks import check_bounds, config_source, unique_config_names
from predyn.tasks.spec import load_tasks

CONFIG_FILE = (
    str(workflow.configfiles[-1]) if workflow.configfiles else "config/config.yaml"
)
# the config files read strictly as well (Snakemake's reader keeps the last of a key
# given twice and takes .nan): an InputError naming the file and the field
config_source("predict", workflow.configfiles)
unique_config_names(config, CONFIG_FILE)
check_bounds(config, CONFIG_FILE)

# -- prediction cases -------------------------------------------------------------------
validate(config["predict"], "../schemas/predict.schema.yaml")

# task files and their model files, validated here: a bad one stops the run before any job
_TASK_SPECS = load_tasks(config["predict"]["tasks"], root=".")
PREDICT_CASES = [(s.name, c, f) for f, s in _TASK_SPECS.items() for c in s.cases]
CASE_FILE = {(t, c): f for t, c, f in PREDICT_CASES}
# task name -> file (one file per task name, checked in load_tasks), for tasks with a
# truth (errors table) or a convergence study (results/predict/convergence/<task>.parquet)
TRUTH_TASKS = {s.name: f for f, s in _TASK_SPECS.items() if "truth" in s.data}
CONVERGENCE_TASKS = {
    s.name: f for f, s in _TASK_SPECS.items() if "convergence" in s.data
}
