"""Opt-in studies: a target of a study whose config is not in this run says which
`--configfile` provides it (instead of "no rule to produce" or a KeyError in a job).

The opt-in study configs are the files `config/studies_*.yaml` (OPTIN_GLOB), given over the
default config with `--configfile`. Each of the three kinds of study sections names its
studies and their outputs:

- `studies.run[]` and `wholebody_studies[]` (name): results/studies/<name>/...,
  results/studies/_aggregate/<name>/..., results/figures/studies/<name>/...;
- `lifting_studies.pareto`, `.mass_strength`: results/studies/_aggregate/lifting_pareto/...
  and .../lifting_mass_strength/... (rules of the same names);
- `lifting_studies.repeated.cases[]` (name): results/fatigue/repeated/<name>.parquet and
  results/figures/fatigue/repeated_<name>.png.

`check_targets(targets, config)` (called at parse time by workflow/rules/studies.smk with the
command line's targets) raises StudyNotConfigured for a target of a study that an opt-in
config has and this run's config has not.
"""

from __future__ import annotations

import re
from pathlib import Path

import yaml

from predyn.errors import InputError

OPTIN_GLOB = "config/studies_*.yaml"
LIFTING_RULES = {"pareto": "lifting_pareto", "mass_strength": "lifting_mass_strength"}

__all__ = ["OPTIN_GLOB", "StudyNotConfigured", "check_targets", "missing_pattern", "optin_studies", "study_targets"]


class StudyNotConfigured(InputError):
    """A target of an opt-in study whose config file is not given."""

    def __init__(self, target, study, section, config_files, provider):
        self.file, self.field = str(provider), section
        self.expected = f"--configfile {provider}"
        self.target, self.study, self.provider = target, study, str(provider)
        given = ", ".join(str(f) for f in config_files) or "config/config.yaml"
        ValueError.__init__(
            self,
            f"target {target}: study {study} is not in this run's config ({given}); it is opt in, "
            f"section '{section}' of {provider}: run "
            f"`tools/run.sh --configfile {provider} {target}`",
        )


def _study_paths(name):
    n = re.escape(name)
    return [rf"results/studies/(_aggregate/)?{n}(/.*)?", rf"results/figures/studies/{n}(/.*)?",
            rf"results/logs/studies/{n}(/.*|\.log)?"]


def study_targets(cfg):
    """{study name: (section, [full-match regexes of its output paths], [rule names])} of
    the study sections of one config mapping (see the module docstring)."""
    cfg = cfg or {}
    out = {}
    for e in (cfg.get("studies") or {}).get("run") or []:
        if isinstance(e, dict) and "name" in e:
            out[str(e["name"])] = ("studies.run", _study_paths(str(e["name"])), [])
    for e in cfg.get("wholebody_studies") or []:
        if isinstance(e, dict) and "name" in e:
            out[str(e["name"])] = ("wholebody_studies", _study_paths(str(e["name"])), [])
    ls = cfg.get("lifting_studies") or {}
    for key, rule in LIFTING_RULES.items():
        if key in ls:
            out[rule] = (f"lifting_studies.{key}", _study_paths(rule), [rule])
    for c in (ls.get("repeated") or {}).get("cases") or []:
        if isinstance(c, dict) and "name" in c:
            n = re.escape(str(c["name"]))
            out[str(c["name"])] = ("lifting_studies.repeated", [rf"results/fatigue/repeated/{n}\.parquet",
                                                                rf"results/figures/fatigue/repeated_{n}\.png",
                                                                rf"results/logs/fatigue/repeated_{n}\.log"], [])
    return out


def optin_studies(root="."):
    """{config file (relative to root, as given on the command line): study_targets(...)}
    of the opt-in study configs (OPTIN_GLOB)."""
    root = Path(root)
    out = {}
    for p in sorted(root.glob(OPTIN_GLOB)):
        with open(p) as f:
            out[str(p.relative_to(root))] = study_targets(yaml.safe_load(f))
    return out


def _normalise(target, root):
    t = str(target)
    p = Path(t)
    if p.is_absolute():
        try:
            t = str(p.resolve().relative_to(Path(root).resolve()))
        except ValueError:
            return t
    return t[2:] if t.startswith("./") else t


def _missing(config, root):
    """[(provider, name, section, patterns, rules)] of the opt-in studies `config` lacks."""
    have = study_targets(config)
    return [(provider, name, section, patterns, rules) for provider, studies in optin_studies(root).items()
            for name, (section, patterns, rules) in studies.items() if name not in have]


def missing_pattern(config, root="."):
    """One regex matching every output path of the opt-in studies `config` lacks (a
    wildcard constraint); "(?!)" (matches nothing) when it lacks none."""
    pats = [p for *_, patterns, _ in _missing(config, root) for p in patterns]
    return "|".join(f"(?:{p})" for p in pats) or "(?!)"


def check_targets(targets, config, root=".", config_files=()):
    """Raise StudyNotConfigured for the first target (a file or a rule name) of a study an
    opt-in config provides and `config` (this run's, merged) does not have; else return []
    (an input function's empty input)."""
    missing = _missing(config, root)
    for target in [str(t) for t in (targets or ())]:
        t = _normalise(target, root)
        for provider, name, section, patterns, rules in missing:
            if t in rules or any(re.fullmatch(p, t) for p in patterns):
                raise StudyNotConfigured(target, name, section, config_files, provider)
    return []
