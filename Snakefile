# stabmargin workflow: simulated or user C3D trials -> Study 1 metrics, FSR, lateral MoS, reports.
from snakemake.utils import min_version

min_version("9.0")


configfile: "config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/config.smk"
include: "workflow/rules/cohort.smk"
include: "workflow/rules/trials.smk"
include: "workflow/rules/study1.smk"
include: "workflow/rules/fsr.smk"
include: "workflow/rules/fsr_subjects.smk"
include: "workflow/rules/lateral.smk"
include: "workflow/rules/recordings.smk"
include: "workflow/rules/report.smk"


rule all:
    input:
        final_outputs(),
    default_target: True
