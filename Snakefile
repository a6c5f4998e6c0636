# The wingflutter workflow: config grids -> runs -> aggregates -> figures, the reproduction
# table and an HTML report.
#
#   snakemake --cores 2                                   the full default (config/*.yaml)
#   snakemake --cores 2 --configfile config/quick.yaml    the same DAG on tiny grids (minutes)
#   snakemake -n                                          what would run, and why
#   snakemake --report results/report.html                self-contained report
#   snakemake --cores 2 basins                            basin maps (not part of all)
#   snakemake --cores 2 sensitivity                       the readings study (not part of all)
#   snakemake --cores 2 continuation                      two-parameter bifurcation curves (not part of all)
#
# The default profile (profiles/default -> workflow/profiles/default) sets rerun-incomplete,
# keep-going and quiet shell commands. Stages: workflow/rules/{simulate,analyse,figures,report}.smk;
# the basin maps: workflow/rules/basins.smk. The logic (validation, sweeps, run names, batches,
# each run's full configuration) is plain Python: workflow/sweeps.py, included via common.smk.

from snakemake.utils import min_version

min_version("9.0")

configfile: "config/config.yaml"      # the run configuration (solver/config.schema.yaml)
configfile: "config/workflow.yaml"    # sweeps, analysis, batching (workflow/schemas/config.schema.yaml)


include: "workflow/rules/common.smk"


report: "workflow/report/workflow.rst"


AGGREGATES = [f"results/analysis/{name}.nc" for name in ("bifurcation", "dynamics", "gust", "stiffness", "lyapunov",
                                                               "lifetimes", "equilibria")]


rule all:
    """Every figure (PNG and PDF), every aggregate, the reproduction table and the config."""
    default_target: True
    input:
        AGGREGATES,
        lambda wc: FIGURE_FILES,
        "results/reproduction.csv",
        "results/reproduction.md",
        "results/config.yaml",


localrules: all, basins, sensitivity, continuation, effective_config, docs_figures, equilibria, run_config, batch_manifest


include: "workflow/rules/simulate.smk"
include: "workflow/rules/analyse.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/basins.smk"
include: "workflow/rules/sensitivity.smk"
include: "workflow/rules/continuation.smk"
