# Stage 2: run files -> aggregates with sweep dims (results/analysis/*.nc), by
# `python -m analysis summarise` (one dask task per run file) and friends.
#
# The bifurcation sweep is refined where it found something, by bisection: the coarse grid
# is summarised; a chain of checkpoints (plan_bifurcation, round 1 .. REFINE_ROUNDS) each
# reads the summary of the sweep so far and adds the middle point of the refinement grid
# between neighbouring points whose responses differ (round 1 also lengthens the runs that
# had not settled), until each boundary is bracketed to refine_step; the final
# bifurcation.nc holds the coarse, extended and refined runs together.


rule summarise_bifurcation_coarse:
    """The coarse bifurcation sweep (both branches), input of the refinement plan."""
    input:
        runs=[run_target(r) for r in BIF_COARSE],
        sources=ANALYSIS_SOURCES,
    output:
        "results/analysis/bifurcation_coarse.nc",
    params:
        runs=files(BIF_COARSE),
        settings=ANALYSIS_SETTINGS,
    priority: BIFURCATION_PRIORITY
    log:
        "results/logs/summarise/bifurcation_coarse.log",
    benchmark:
        "results/benchmarks/summarise/bifurcation_coarse.tsv"
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis summarise --runs {params.runs} --dims U branch {params.settings}"
        " --out {output} > {log} 2>&1"


checkpoint plan_bifurcation:
    """One bisection round (``python -m analysis plan-refinement``): the points to add between
    neighbouring speeds whose responses differ, on the branch where they differ, and (round 1)
    the coarse runs to lengthen because they had not settled. Where the lower branch is
    mirrored, the sweep puts each point on both branches (Sweeps._both_branches)."""
    input:
        summary=lambda wc: round_summary(int(wc.round) - 1),
        coarse="results/analysis/bifurcation_coarse.nc",
        sources=ANALYSIS_SOURCES,
    output:
        f"{PLAN_DIR}/round~{{round}}.json",
    wildcard_constraints:
        round="[0-9]+",
    params:
        step=BIF["refine_step"],
    priority: BIFURCATION_PRIORITY
    log:
        "results/logs/plan_bifurcation/round~{round}.log",
    benchmark:
        "results/benchmarks/plan_bifurcation/round~{round}.tsv"
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis plan-refinement --summary {input.summary} --coarse {input.coarse} --step {params.step}"
        " --round {wildcards.round} --out {output} > {log} 2>&1"


rule summarise_bifurcation_round:
    """The bifurcation sweep after refinement round ROUND (before the last), read by the next round."""
    input:
        runs=lambda wc: [run_target(r) for r in bifurcation_runs_after(int(wc.round))],
        sources=ANALYSIS_SOURCES,
    output:
        f"{PLAN_DIR}/summary_round~{{round}}.nc",
    wildcard_constraints:
        round="[0-9]+",
    params:
        runs=lambda wc: files(bifurcation_runs_after(int(wc.round))),
        settings=ANALYSIS_SETTINGS,
    priority: BIFURCATION_PRIORITY
    log:
        "results/logs/summarise/bifurcation_round~{round}.log",
    benchmark:
        "results/benchmarks/summarise/bifurcation_round~{round}.tsv"
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis summarise --runs {params.runs} --dims U branch {params.settings}"
        " --out {output} > {log} 2>&1"


rule summarise_bifurcation:
    """results/analysis/bifurcation.nc: dims U x branch, every bifurcation run."""
    input:
        runs=lambda wc: [run_target(r) for r in final_bifurcation_runs()],
        sources=ANALYSIS_SOURCES,
    output:
        "results/analysis/bifurcation.nc",
    params:
        runs=lambda wc: files(final_bifurcation_runs()),
        settings=ANALYSIS_SETTINGS,
    log:
        "results/logs/summarise/bifurcation.log",
    benchmark:
        "results/benchmarks/summarise/bifurcation.tsv"
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis summarise --runs {params.runs} --dims U branch {params.settings}"
        " --out {output} > {log} 2>&1"


for _name, _runs, _dims in (("dynamics", DYNAMICS, ["U"]),
                            ("gust", GUST_RUNS, ["U", "gust_amplitude"]),
                            ("stiffness", STIFFNESS, ["U", "k_alpha2"])):

    rule:
        name:
            f"summarise_{_name}"
        input:
            runs=[run_target(r) for r in _runs],
            sources=ANALYSIS_SOURCES,
        output:
            f"results/analysis/{_name}.nc",
        params:
            runs=files(_runs),
            dims=" ".join(_dims),
            settings=ANALYSIS_SETTINGS,
        log:
            f"results/logs/summarise/{_name}.log",
        benchmark:
            f"results/benchmarks/summarise/{_name}.tsv"
        conda:
            ENVIRONMENT
        shell:
            "python -m analysis summarise --runs {params.runs} --dims {params.dims} {params.settings}"
            " --out {output} > {log} 2>&1"


_PAIRS = [r for U in LYAPUNOV_U for r in TWINS[U]]


rule lyapunov_table:
    """results/analysis/lyapunov.nc: the largest Lyapunov exponent (1/s) against U, by the
    twin runs' separation slope and by Benettin's method."""
    input:
        runs=[run_target(r) for r in _PAIRS],
        benettin=BENETTIN_FILES,
        sources=ANALYSIS_SOURCES,
    output:
        "results/analysis/lyapunov.nc",
    params:
        pairs=files(_PAIRS),
        benettin=quoted(BENETTIN_FILES),
    log:
        "results/logs/lyapunov_table.log",
    benchmark:
        "results/benchmarks/lyapunov_table.tsv"
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis lyapunov-table --pairs {params.pairs} --benettin {params.benettin} --out {output}"
        " > {log} 2>&1"


# The equilibrium branches and their stability (`python -m analysis equilibria`).
# `snakemake --cores 2 equilibria` makes only this. It is part of the default target, and
# Fig. 7 draws the unstable branches dashed from it (EQUILIBRIA).
rule equilibria:
    input:
        "results/analysis/equilibria.nc",


rule equilibria_file:
    """Static equilibria on the trivial and both mirror branches, with the linear stability
    of each, on the speeds of sweeps.equilibria."""
    input:
        warm=WARM_MARKER,
        sources=SOLVER_SOURCES + ANALYSIS_SOURCES,
    output:
        "results/analysis/equilibria.nc",
    params:
        speeds=" ".join(number_text(u) for u in EQUILIBRIA_U),
        aero=SW.aero("bifurcation"),
        parameters=parameter_options(SW.aero("bifurcation")),
        locate=" --locate --tol 0.01" if SWEEPS["equilibria"]["locate"] else "",
    log:
        "results/logs/equilibria.log",
    benchmark:
        "results/benchmarks/equilibria.tsv"
    threads: 1
    resources:
        runtime=240,
        mem_mb=4000,
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis equilibria --aero {params.aero} --speeds {params.speeds}{params.locate} {params.parameters}"
        " --out {output} > {log} 2>&1"


rule period_doubling:
    """One period-doubling speed of the LCO branch by Floquet multipliers:
    the orbit at sweeps.period_doubling.orbits[i].U (or the period-2 orbit switched onto at its
    switch_at), continued in U, a multiplier through -1."""
    input:
        warm=WARM_MARKER,
        sources=SOLVER_SOURCES + ANALYSIS_SOURCES,
    output:
        "results/analysis/period_doubling/pd{i}.json",
    wildcard_constraints:
        i="[0-9]+",
    params:
        orbit=lambda wc: period_doubling_options(PD["orbits"][int(wc.i)]),
        aero=SW.aero("period_doubling"),
        tol=number_text(PD["tol"]),
        parameters=parameter_options(SW.aero("period_doubling")),
    log:
        "results/logs/period_doubling/pd{i}.log",
    benchmark:
        "results/benchmarks/period_doubling/pd{i}.tsv"
    threads: 1
    resources:
        runtime=120,
        mem_mb=4000,
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis floquet --system wing --aero {params.aero} {params.orbit}"
        " --tol {params.tol} {params.parameters}"
        " --json {output} > {log} 2>&1"


rule benettin:
    """Benettin's largest Lyapunov exponent at one speed of sweeps.lyapunov.U (renormalised
    twin of the whole solver state; settings sweeps.lyapunov.benettin)."""
    input:
        warm=WARM_MARKER,
        sources=SOLVER_SOURCES + ANALYSIS_SOURCES,
    output:
        "results/analysis/lyapunov/benettin_U~{U}.nc",
    params:
        aero=SW.aero("twins"),
        initial=initial_state_text(),
        settings=(f"--transient {number_text(BENETTIN['transient'])} --interval {number_text(BENETTIN['interval'])}"
                  f" --n {BENETTIN['renormalisations']} --segments {BENETTIN['segments']}"
                  f" --perturbation {number_text(TWIN_OFFSET)}"),
        parameters=parameter_options(SW.aero("twins")),
    log:
        "results/logs/lyapunov/benettin_U~{U}.log",
    benchmark:
        "results/benchmarks/lyapunov/benettin_U~{U}.tsv"
    threads: 1
    resources:
        runtime=30,
        mem_mb=1000,
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis lyapunov --model wing --aero {params.aero} --U {wildcards.U}"
        " --initial-state {params.initial} {params.settings} {params.parameters}"
        " --out {output} > {log} 2>&1"


# The lifetimes of chaotic transients where the coarse sweep found irregular
# motion. A checkpoint (plan_lifetimes) lists the speeds; one job per speed runs
# `python -m analysis lifetimes`; lifetimes.nc gathers them over U for the orbit diagram,
# the LLE(U) figure and R7.


checkpoint plan_lifetimes:
    """Speeds of the lifetimes: the coarse sweep's irregular upper-branch speeds (when
    sweeps.lifetimes.from_sweep) and sweeps.lifetimes.U."""
    input:
        summary=["results/analysis/bifurcation_coarse.nc"] if LIFE["from_sweep"] else [],
        sources=ANALYSIS_SOURCES,
    output:
        LIFETIMES_PLAN,
    params:
        summary=" --summary results/analysis/bifurcation_coarse.nc" if LIFE["from_sweep"] else "",
        also=" ".join(number_text(u) for u in LIFETIMES_ALSO),
    priority: BIFURCATION_PRIORITY
    log:
        "results/logs/plan_lifetimes.log",
    benchmark:
        "results/benchmarks/plan_lifetimes.tsv"
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis plan-lifetimes{params.summary} --also {params.also} --out {output} > {log} 2>&1"


rule lifetimes:
    """Lifetimes at one speed: sweeps.lifetimes.n_runs runs from the aperiodic set, each
    stopped once settled, escape times and the fitted tau (analysis.wing.lifetimes)."""
    input:
        warm=WARM_MARKER,
        sources=SOLVER_SOURCES + ANALYSIS_SOURCES,
    output:
        data="results/analysis/lifetimes/lifetimes_U~{U}.nc",
        png="results/figures/lifetimes_U{U}.png",
        pdf="results/figures/lifetimes_U{U}.pdf",
    params:
        aero=SW.aero("lifetimes"),
        initial=initial_state_text(),
        settings=(f"--n {LIFE['n_runs']} --horizon {number_text(LIFE['horizon'])} --t0 {number_text(LIFE['t0'])}"
                  f" --seed-time {number_text(LIFE['seed_time'])} --spread {number_text(LIFE['spread'])}"
                  f" --seed {LIFE['seed']} --survivors {LIFE['survivors']}"
                  f" --interval {number_text(BENETTIN['interval'])} --renormalisations {BENETTIN['renormalisations']}"
                  f" --segments {BENETTIN['segments']} --plunge-offset {number_text(TWIN_OFFSET)}"),
        parameters=parameter_options(SW.aero("lifetimes")),
        analysis=ANALYSIS_SETTINGS,
    priority: LIFETIMES_PRIORITY
    log:
        "results/logs/lifetimes/lifetimes_U~{U}.log",
    benchmark:
        "results/benchmarks/lifetimes/lifetimes_U~{U}.tsv"
    threads: 1
    resources:
        runtime=lambda wc: runtime_minutes([SW.lifetimes_cost_run(float(wc.U))]),
        mem_mb=2000,
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis lifetimes --aero {params.aero} --U {wildcards.U} --initial-state {params.initial}"
        " {params.settings} {params.parameters} {params.analysis} --out {output.data} --figure {output.png}"
        " > {log} 2>&1"


rule lifetimes_table:
    """results/analysis/lifetimes.nc: each planned speed's tau and kind over U (zero speeds
    when the plan names none)."""
    input:
        lifetimes=planned_lifetimes,
        sources=ANALYSIS_SOURCES,
    output:
        LIFETIMES_TABLE,
    params:
        files=lambda wc: quoted(planned_lifetimes()),
    log:
        "results/logs/lifetimes_table.log",
    benchmark:
        "results/benchmarks/lifetimes_table.tsv"
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis lifetimes-table --lifetimes {params.files} --out {output} > {log} 2>&1"
