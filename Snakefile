# pushinertia: 2D inertial parameters from one quasi-static push.
# The pipeline, stage by stage: cube grid and push profiles -> simulated pushes -> features
# (per noise level) -> split -> cross-validation and final forest -> test predictions ->
# Table I, Fig. 5 and the report. Every stage after the push store takes a `dataset` wildcard.
from snakemake.utils import min_version

min_version("9.0")


configfile: "config/config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/mcube.smk"
include: "workflow/rules/features.smk"
include: "workflow/rules/model.smk"
include: "workflow/rules/results.smk"
include: "workflow/rules/checks.smk"
include: "workflow/rules/surface.smk"


rule all:
    default_target: True
    input:
        final_outputs(),
