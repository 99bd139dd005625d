"""A task file with one change, and perturbed starts, for the ablation scripts (ablate_walking,
ablate_lifting)."""

from __future__ import annotations

import copy
import tempfile
from contextlib import contextmanager
from pathlib import Path

import numpy as np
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


def perturbed_start(setup, guess, seed, sd, keep_ends=False, clip=False):
    """`guess` (a named trajectory) with its control points moved by N(0, sd) (sd: (n_a, 1)
    or a scalar, rad or m), seeded: another start for the same problem. keep_ends: the
    first and last control points unchanged (lifting's static start and end postures);
    clip: to the variable bounds."""
    P = np.array(guess["P"], float)
    cols = slice(1, -1) if keep_ends else slice(None)
    P[:, cols] += sd * np.random.default_rng(seed).standard_normal(P[:, cols].shape)
    if clip:
        lb = setup.nlp.lbx[: P.size].reshape(P.shape, order="F")
        ub = setup.nlp.ubx[: P.size].reshape(P.shape, order="F")
        P = np.clip(P, lb, ub)
    return {**guess, "P": P}
