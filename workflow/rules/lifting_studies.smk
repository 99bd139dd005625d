# Studies of the lifting task (issue 11 sec. 2 and 4), opt in: config key lifting_studies
# (config/studies_lifting.yaml). Logic: predyn.tasks.lifting_study. Needs the strength
# stage (fit_strength) and the fatigue stage (fit_fatigue) rules, included before this file.
# The Pareto and mass x strength rules exist only when their section is configured; a target
# of an absent section is answered by rule optin_study_not_configured (studies.smk).
LS = config.get("lifting_studies", {})
LS_SURFACES = LS.get("surfaces", "results/strength/fits.parquet")
LS_REPEATED = {c["name"]: c for c in LS.get("repeated", {}).get("cases", [])}

ALL_TARGETS += [f"results/fatigue/repeated/{c}.parquet" for c in LS_REPEATED]


if "pareto" in LS:

    ALL_TARGETS += ["results/studies/_aggregate/lifting_pareto/pareto.parquet"]

    rule lifting_pareto:
        input:
            task=LS.get("task", "config/tasks/lifting.yaml"),
        output:
            table="results/studies/_aggregate/lifting_pareto/pareto.parquet",
            figure="results/studies/_aggregate/lifting_pareto/pareto.png",
        log:
            "results/logs/studies/lifting_pareto.log",
        conda:
            "../envs/predyn.yaml"
        params:
            study=LS.get("pareto", {}),
        script:
            "../scripts/lifting_pareto.py"


if "mass_strength" in LS:

    ALL_TARGETS += [
        "results/studies/_aggregate/lifting_mass_strength/mass_strength.parquet"
    ]

    rule lifting_mass_strength:
        input:
            task=LS.get("task", "config/tasks/lifting.yaml"),
            surfaces=LS_SURFACES,
        output:
            table="results/studies/_aggregate/lifting_mass_strength/mass_strength.parquet",
            figure="results/studies/_aggregate/lifting_mass_strength/mass_strength.png",
        log:
            "results/logs/studies/lifting_mass_strength.log",
        conda:
            "../envs/predyn.yaml"
        params:
            study=LS.get("mass_strength", {}),
        script:
            "../scripts/lifting_mass_strength.py"


rule lifting_repeated:
    input:
        task=LS.get("task", "config/tasks/lifting.yaml"),
        surfaces=LS_SURFACES,
        fatigue_fit="results/fatigue/fit.parquet",
        constants=config["fatigue"]["constants"],
    output:
        table="results/fatigue/repeated/{case}.parquet",
        figure="results/figures/fatigue/repeated_{case}.png",
    log:
        "results/logs/fatigue/repeated_{case}.log",
    wildcard_constraints:
        case="|".join(sorted(LS_REPEATED)) or "NO_REPEATED_LIFT_CASE",
    conda:
        "../envs/predyn.yaml"
    params:
        spec=lambda w: LS_REPEATED[w.case],
        percentile=LS.get("repeated", {}).get("percentile", 50),
        parameters=config["fatigue"]["tasks"]["parameters"],
    script:
        "../scripts/lifting_repeated.py"
