# The readings study: `snakemake --cores 2 sensitivity`. Not part of `all`.
#
# One job per (model, reading) of sweeps.sensitivity (`python -m analysis sensitivity-reading`:
# x_ea recalibrated to U_s, then the equilibria, their stability, the located bifurcation
# speeds, and the first period doubling of the LCO born at U_H with the orbit's depression
# there), then the study's dataset, its two tables and the figure (`python -m analysis sensitivity`). The
# readings file is validated whole by the job (analysis.paper.sensitivity.load_readings); the jobs'
# names and models come from workflow/sweeps.py (Sweeps.sensitivity_parts).

SENSITIVITY_PARTS = SW.sensitivity_parts()


rule sensitivity:
    """The readings study: results/analysis/sensitivity.nc, its table and figure."""
    input:
        "results/analysis/sensitivity.nc",
        "results/sensitivity.md",
        "results/figures/sensitivity.png",


rule sensitivity_reading:
    """One reading of one model: calibrated x_ea, U_s, U_H, f_H, U_R, the static points, the first
    period doubling U_PD and the depression D there."""
    input:
        readings=SENSITIVITY["readings"],
        sources=SOLVER_SOURCES + ANALYSIS_SOURCES,
    output:
        "results/analysis/sensitivity/{aero}/{reading}.nc",
    wildcard_constraints:
        aero="uvlm|strip",
    log:
        "results/logs/sensitivity/{aero}/{reading}.log",
    benchmark:
        "results/benchmarks/sensitivity/{aero}/{reading}.tsv"
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis sensitivity-reading --readings {input.readings} --reading {wildcards.reading}"
        " --aero {wildcards.aero} --out {output} > {log} 2>&1"


rule sensitivity_study:
    """Stack the readings over (reading, model); the tables (bifurcation speeds; U_PD and D) and
    the flutter-window figure."""
    input:
        parts=SENSITIVITY_PARTS,
        sources=ANALYSIS_SOURCES,
    output:
        data="results/analysis/sensitivity.nc",
        table="results/sensitivity.md",
        png=report("results/figures/sensitivity.png", caption="../report/sensitivity.rst",
                   category="Readings study"),
        pdf="results/figures/sensitivity.pdf",
    log:
        "results/logs/sensitivity/study.log",
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis sensitivity {input.parts} --out {output.data} --table {output.table}"
        " --figure {output.png} > {log} 2>&1"
