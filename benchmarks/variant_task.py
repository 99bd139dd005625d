"""A task file with one change, for the ablation scripts (ablate_walking, ablate_lifting)."""

from __future__ import annotations

import copy
import tempfile
from contextlib import contextmanager
from pathlib import Path

import yaml


@contextmanager
def variant_task(task_file, change, load):
    """The task of `task_file` with `change` (a function of its YAML dict) applied, loaded by
    `load` (load_wholebody_task or load_lifting_task) from a temporary copy that lives
    while the context does (build inside it)."""
    data = change(copy.deepcopy(yaml.safe_load(Path(task_file).read_text())))
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / Path(task_file).name
        path.write_text(yaml.safe_dump(data, sort_keys=False))
        yield load(path)
