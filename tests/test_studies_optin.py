"""A target of an opt-in study whose config is absent names the --configfile that provides
it (predyn.studies.optin; rule optin_study_not_configured in workflow/rules/studies.smk)."""

import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from predyn.studies.optin import StudyNotConfigured, check_targets, missing_pattern, optin_studies, study_targets

REPO = Path(__file__).resolve().parents[1]


def _cfg(name):
    return yaml.safe_load((REPO / "config" / name).read_text())


def test_the_repositorys_optin_configs_and_their_studies():
    found = optin_studies(REPO)
    assert set(found["config/studies_lifting.yaml"]) == {"lifting_pareto", "lifting_mass_strength", "every_30s", "every_120s"}
    assert set(found["config/studies_walking.yaml"]) == {"walking_backpack", "walking_knee_brace", "walking_body_size"}
    assert found["config/studies_lifting.yaml"]["lifting_pareto"][0] == "lifting_studies.pareto"


@pytest.mark.parametrize("target, study, provider", [
    ("results/studies/_aggregate/lifting_pareto/pareto.parquet", "lifting_pareto", "config/studies_lifting.yaml"),
    ("results/studies/_aggregate/lifting_mass_strength/mass_strength.png", "lifting_mass_strength", "config/studies_lifting.yaml"),
    ("lifting_pareto", "lifting_pareto", "config/studies_lifting.yaml"),
    ("results/fatigue/repeated/every_30s.parquet", "every_30s", "config/studies_lifting.yaml"),
    ("results/studies/_aggregate/walking_backpack/comparison.parquet", "walking_backpack", "config/studies_walking.yaml"),
    ("./results/studies/walking_body_size/body_percentile=50/summary.parquet", "walking_body_size", "config/studies_walking.yaml"),
])
def test_a_target_of_an_absent_study_names_its_configfile(target, study, provider):
    with pytest.raises(StudyNotConfigured) as e:
        check_targets([target], _cfg("config.yaml"), root=REPO, config_files=["config/config.yaml"])
    msg = str(e.value)
    assert e.value.study == study and e.value.provider == provider
    assert f"study {study} is not in this run's config (config/config.yaml)" in msg
    assert f"tools/run.sh --configfile {provider} {target}" in msg


def test_configured_and_default_targets_pass():
    default = _cfg("config.yaml")
    merged = {**default, **_cfg("studies_lifting.yaml")}
    assert check_targets(["results/studies/_aggregate/lifting_pareto/pareto.parquet",
                          "results/fatigue/repeated/every_120s.parquet"], merged, root=REPO) == []
    # the default config's own study, other stages, and a name that only starts like a study
    assert check_targets(["results/studies/_aggregate/arm2_lift_demo/comparison.parquet",
                          "results/predict/arm2/lift/summary.parquet",
                          "results/studies/_aggregate/lifting_pareto_x/pareto.parquet",
                          "results/fatigue/repeated/every_30s_b.parquet"], default, root=REPO) == []
    # the lifting config given, the walking studies still missing
    with pytest.raises(StudyNotConfigured, match="config/studies_walking.yaml"):
        check_targets(["results/studies/_aggregate/walking_knee_brace/comparison.parquet"], merged, root=REPO)


def test_missing_pattern_is_the_wildcard_constraint(tmp_path):
    (tmp_path / "config").mkdir()
    (tmp_path / "config" / "studies_x.yaml").write_text(yaml.safe_dump(
        {"studies": {"run": [{"name": "s.a", "task": "t.yaml", "case": "c", "grid": {"load_N": [1]}}]},
         "lifting_studies": {"task": "l.yaml", "pareto": {"case": "c", "w1": [1, 0]}}}))
    pat = missing_pattern({}, root=tmp_path)
    assert re.fullmatch(pat, "results/studies/s.a/load_N=1/summary.parquet")
    assert re.fullmatch(pat, "results/figures/studies/s.a/outcomes.png")
    assert re.fullmatch(pat, "results/logs/studies/lifting_pareto.log")
    assert not re.fullmatch(pat, "results/studies/sxa/load_N=1/summary.parquet")  # the dot is literal
    assert not re.fullmatch(pat, "results/predict/arm2/lift/summary.parquet")
    # configured: nothing to catch
    have = yaml.safe_load((tmp_path / "config" / "studies_x.yaml").read_text())
    assert missing_pattern(have, root=tmp_path) == "(?!)"
    assert not re.fullmatch(missing_pattern(have, root=tmp_path), "results/studies/s.a/x")
    assert study_targets(have)["lifting_pareto"][2] == ["lifting_pareto"]


@pytest.mark.slow
def test_dry_run_of_an_absent_study_target_names_the_configfile():
    target = "results/studies/_aggregate/lifting_pareto/pareto.parquet"
    r = subprocess.run([sys.executable, "-m", "snakemake", "-n", target], cwd=REPO, capture_output=True, text=True)
    assert r.returncode != 0
    out = r.stdout + r.stderr
    assert f"tools/run.sh --configfile config/studies_lifting.yaml {target}" in out
    assert "KeyError" not in out
    r = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--configfile=config/studies_lifting.yaml", target], cwd=REPO,
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert re.search(r"lifting_pareto\s+1", r.stdout + r.stderr)
