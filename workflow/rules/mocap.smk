# Motion capture stage [FORMULATION sec. 13, issue 4]: marker files -> subject scaling and
# marker calibration -> optimization-based IK into the 55-DOF model -> events, cycles and
# determinants; ground reactions. One directory per trial: results/mocap/<trial>/.
#   synthetic_trial  predyn's own trial with a known answer (markers of its model)
#   ik               joints.parquet, ik_residuals.parquet, ik_markers.parquet, subject.yaml,
#                    recording.rrd (markers measured/model, skeleton, residual per marker)
#   cycles           determinants.parquet, cycles.parquet, events.parquet
#   grf              grf.parquet (trials with force files)
#   inverse_dynamics moments.parquet, residuals.parquet (trials with force files; issue 8 sec. 4)
# Trials whose data (under data_dir) are absent are skipped with a message; the synthetic
# trial always runs. Helpers: predyn.mocap.workflow.
from predyn.mocap import workflow as mocap_wf

MOCAP = config.setdefault("mocap", {"trials": []})
MOCAP.setdefault("trials", [])
mocap_wf.check_mocap_extras(MOCAP, schema_dir=Path(workflow.basedir) / "schemas")
validate(mocap_wf.split_mocap_config(MOCAP)[0], "../schemas/mocap.schema.yaml")
MOCAP_TRIALS = mocap_wf.trial_specs(MOCAP)
MOCAP_AVAILABLE = mocap_wf.available_trials(MOCAP, DATA_DIR, log=DATA_LOG)
MOCAP_WITH_FORCES = [t for t in MOCAP_AVAILABLE if "forces" in MOCAP_TRIALS[t]]
MOCAP_TRIAL_RE = "|".join(MOCAP_AVAILABLE) or "(?!)"
SYNTHETIC = mocap_wf.synthetic_settings(MOCAP)


rule synthetic_trial:
    output:
        **mocap_wf.synthetic_outputs(MOCAP),
    log:
        "results/logs/mocap/synthetic_trial.log",
    conda:
        "../envs/predyn.yaml"
    params:
        mocap=MOCAP,
    script:
        "../scripts/mocap_synthetic.py"


rule ik:
    input:
        unpack(lambda w: mocap_wf.trial_inputs(MOCAP_TRIALS[w.trial], DATA_DIR)),
    output:
        joints="results/mocap/{trial}/joints.parquet",
        residuals="results/mocap/{trial}/ik_residuals.parquet",
        markers="results/mocap/{trial}/ik_markers.parquet",
        subject="results/mocap/{trial}/subject.yaml",
        recording="results/mocap/{trial}/recording.rrd",
        figure=report(
            "results/figures/mocap/{trial}/ik_residuals.png",
            caption="../report/mocap_ik_residuals.rst",
            category="Motion capture",
            subcategory="IK residuals",
            labels={"trial": "{trial}"},
        ),
    log:
        "results/logs/mocap/ik_{trial}.log",
    wildcard_constraints:
        trial=MOCAP_TRIAL_RE,
    conda:
        "../envs/predyn.yaml"
    params:
        spec=lambda w: MOCAP_TRIALS[w.trial],
        mocap=lambda w: mocap_wf.trial_mocap_config(MOCAP, w.trial),
        data_dir=str(DATA_DIR),
    script:
        "../scripts/mocap_ik.py"


rule cycles:
    input:
        unpack(lambda w: mocap_wf.trial_inputs(MOCAP_TRIALS[w.trial], DATA_DIR)),
        joints="results/mocap/{trial}/joints.parquet",
        subject="results/mocap/{trial}/subject.yaml",
    output:
        determinants="results/mocap/{trial}/determinants.parquet",
        cycles="results/mocap/{trial}/cycles.parquet",
        events="results/mocap/{trial}/events.parquet",
        figure=report(
            "results/figures/mocap/{trial}/cycles.png",
            caption="../report/mocap_cycles.rst",
            category="Motion capture",
            subcategory="cycles",
            labels={"trial": "{trial}"},
        ),
    log:
        "results/logs/mocap/cycles_{trial}.log",
    wildcard_constraints:
        trial=MOCAP_TRIAL_RE,
    conda:
        "../envs/predyn.yaml"
    params:
        spec=lambda w: MOCAP_TRIALS[w.trial],
        mocap=lambda w: mocap_wf.trial_mocap_config(MOCAP, w.trial),
        data_dir=str(DATA_DIR),
    script:
        "../scripts/mocap_cycles.py"


rule grf:
    input:
        unpack(lambda w: mocap_wf.trial_inputs(MOCAP_TRIALS[w.trial], DATA_DIR)),
    output:
        grf="results/mocap/{trial}/grf.parquet",
    log:
        "results/logs/mocap/grf_{trial}.log",
    wildcard_constraints:
        trial="|".join(MOCAP_WITH_FORCES) or "(?!)",
    conda:
        "../envs/predyn.yaml"
    params:
        spec=lambda w: MOCAP_TRIALS[w.trial],
        data_dir=str(DATA_DIR),
    script:
        "../scripts/mocap_grf.py"


rule inverse_dynamics:
    input:
        joints="results/mocap/{trial}/joints.parquet",
        subject="results/mocap/{trial}/subject.yaml",
        grf="results/mocap/{trial}/grf.parquet",
    output:
        moments="results/mocap/{trial}/moments.parquet",
        residuals="results/mocap/{trial}/residuals.parquet",
        figure=report(
            "results/figures/mocap/{trial}/moments.png",
            caption="../report/mocap_moments.rst",
            category="Motion capture",
            subcategory="joint moments",
            labels={"trial": "{trial}"},
        ),
    log:
        "results/logs/mocap/inverse_dynamics_{trial}.log",
    wildcard_constraints:
        trial="|".join(MOCAP_WITH_FORCES) or "(?!)",
    conda:
        "../envs/predyn.yaml"
    params:
        spec=lambda w: MOCAP_TRIALS[w.trial],
        settings=lambda w: mocap_wf.trial_id_settings(MOCAP, w.trial),
    script:
        "../scripts/mocap_inverse_dynamics.py"


ALL_TARGETS += expand(
    "results/mocap/{trial}/{f}",
    trial=MOCAP_AVAILABLE,
    f=[
        "joints.parquet",
        "ik_residuals.parquet",
        "cycles.parquet",
        "determinants.parquet",
    ],
)
ALL_TARGETS += expand(
    "results/mocap/{trial}/{f}",
    trial=MOCAP_WITH_FORCES,
    f=["grf.parquet", "moments.parquet", "residuals.parquet"],
)
