# The basin maps: `snakemake --cores 2 basins`. Not part of `all`, whose time
# budget they would exceed: sweeps.basins is len(U) x len(alpha0) x len(h0) runs.
#
# Runs (rule simulate / simulate_batch of simulate.smk) stop early once settled (names end
# in _settle; numerics.settle_stop, solver/settling.py), the map is reduced by
# `python -m analysis basins`, drawn by `python -m analysis figures --jobs` (figures.smk), and R2 and R8 are
# restated in its light by `python -m analysis basins-table`. The speeds are a sweep: the
# basin_fractions figure follows each attractor's share of the starts from speed to speed
# (analysis.wing.basins.follow_attractors), with the speeds where one appears or vanishes.

BASIN_FIGURES = [f"results/figures/basins_U{number_text(U)}" for U in BASIN_U] + ["results/figures/basin_fractions"]


rule basins:
    """The basin map, its figures (one per speed, and the attractor shares) and the R2/R8 table."""
    input:
        "results/analysis/basins.nc",
        [f"{stem}.{ext}" for stem in BASIN_FIGURES for ext in ("png", "pdf")],
        "results/reproduction_basins.csv",
        "results/reproduction_basins.md",


rule summarise_basins:
    """results/analysis/basins.nc: dims U x alpha0 x h0, the attractor label of every run."""
    input:
        runs=[run_target(r) for r in BASIN_RUNS],
        sources=ANALYSIS_SOURCES,
    output:
        "results/analysis/basins.nc",
    params:
        runs=files(BASIN_RUNS),
        match_tol=number_text(BASINS["match_tol"]),
        settings=ANALYSIS_SETTINGS,
    log:
        "results/logs/summarise/basins.log",
    benchmark:
        "results/benchmarks/summarise/basins.tsv"
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis basins --runs {params.runs} --axes alpha0 h0 --match-tol {params.match_tol}"
        " {params.settings} --out {output} > {log} 2>&1"


rule figures_basins:
    """One map per speed (results/figures/basins_U{U}.png) and the attractor shares."""
    input:
        basins="results/analysis/basins.nc",
        sources=ANALYSIS_SOURCES,
    output:
        png=[report(f"{stem}.png", caption="../report/basins.rst", category="Basins of attraction")
             for stem in BASIN_FIGURES],
        pdf=[f"{stem}.pdf" for stem in BASIN_FIGURES],
        jobs="results/figures/jobs/basins.json",
    params:
        jobs=jobs_text(basin_figure_jobs()),
    log:
        "results/logs/figures/basins.log",
    benchmark:
        "results/benchmarks/figures/basins.tsv"
    conda:
        ENVIRONMENT
    shell:
        DRAW_FIGURES


rule reproduction_basins:
    """results/reproduction_basins.csv and .md: R2 and R8 with the basin context."""
    input:
        basins="results/analysis/basins.nc",
        sources=ANALYSIS_SOURCES,
    output:
        csv=report("results/reproduction_basins.csv", caption="../report/reproduction_basins.rst",
                   category="Reproduction"),
        md="results/reproduction_basins.md",
    log:
        "results/logs/reproduction_basins.log",
    benchmark:
        "results/benchmarks/reproduction_basins.tsv"
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis basins-table --basins {input.basins} --csv {output.csv} --md {output.md} > {log} 2>&1"
