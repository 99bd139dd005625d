"""Batch studies: a task case over a grid or table of parameter values (spec), and the
study-level aggregation of its cases into one dataset, a comparison table and figures
(aggregate). Every task kind's study parameters are in one registry (registry), its
points run through one runner (runner). The Snakemake rules are in
workflow/rules/studies.smk."""

from predyn.studies.spec import (
    PARAMETERS,
    Parameter,
    Study,
    StudyCase,
    format_value,
    load_studies,
    nlp_parameters,
    register_parameter,
)

__all__ = [
    "PARAMETERS",
    "Parameter",
    "Study",
    "StudyCase",
    "format_value",
    "load_studies",
    "nlp_parameters",
    "register_parameter",
]
