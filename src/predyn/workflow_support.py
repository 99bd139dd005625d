"""Helpers the workflow's rule files call (workflow/rules/*.smk).

Functions live here, not in the rule files: `snakemake --lint` flags a snakefile that mixes
rules and functions, and a module can be tested without parsing the workflow.
"""

from __future__ import annotations


def case_outputs(pattern, cases):
    """`pattern` formatted for every (task, case) of `cases`, an iterable of (task, case, ...)
    tuples (common.smk's PREDICT_CASES: (task, case, task file))."""
    return [pattern.format(task=c[0], case=c[1]) for c in cases]


def config_files(workflow):
    """The workflow's config files in the order Snakemake applies them, each overriding the
    ones before: the Snakefile's `configfile:` files first, then the `--configfile` files.

    `workflow.configfiles` lists the `--configfile` files first and appends the Snakefile's
    `configfile:` afterwards although the command line's win; predyn.schemas.checks.
    config_source (the last file that gives a section) needs them in this order."""
    files = [str(f) for f in workflow.configfiles]
    n = len(list(getattr(workflow, "overwrite_configfiles", None) or ()))
    return files[n:] + files[:n]
