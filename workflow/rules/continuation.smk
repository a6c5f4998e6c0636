# Two-parameter bifurcation curves: `snakemake --cores 2 continuation`. Not part of `all`.
#
# For every parameter, model and kind of the config's `continuation` section, one job
# (`python -m analysis curve`) follows the located speed through the parameter's values
# (analysis.wing.curves); the period doubling starts from the Hopf curve of the same wing.
# Then one figure per parameter with the paper's speeds marked, and the codim-2 points with
# where each curve passes the paper's speed (`python -m analysis curve-points`). Per model, the
# large LCO's branch through its fold and the small LCO's branch with its doublings (`python -m
# analysis continue`, the default wing; the strip wing's as a symmetric orbit, with its pitchfork's
# asymmetric orbits), the model's static branches, and the full bifurcation diagram of them all
# (`python -m analysis figure bifurcation_diagram`); with `diagram_sweep`,
# the diagram of the sweeps' model also draws the default target's sweep, equilibria and doublings.

CONTINUATION = WF["continuation"]
CURVE_FILES = [f"results/analysis/curves/{parameter}/{kind}-{aero}.nc" for parameter in CONTINUATION["parameters"]
               for aero in CONTINUATION["models"] for kind in CONTINUATION["kinds"]]
CURVE_FIGURES = [f"results/figures/curves-{parameter}.png" for parameter in CONTINUATION["parameters"]]
CURVE_POINTS = "results/analysis/curves/points.json"
LARGE_LCO = [f"results/analysis/curves/large-lco-{aero}.nc" for aero in CONTINUATION["models"]]
DIAGRAMS = [f"results/figures/bifurcation-diagram-{aero}.png" for aero in CONTINUATION["models"]]


#: The pieces of each model's bifurcation diagram: its continued branches, its static branches
#: (the default target's equilibria.nc for the sweeps' model with `diagram_sweep`, else its own
#: file), and for that model the sweep's summary and the doublings' results.
DIAGRAM_SHARED = {aero: CONTINUATION["diagram_sweep"] and aero == SW.aero("bifurcation") for aero in ("strip", "uvlm")}
#: The strip wing is odd in its whole state, so its large LCO's fold and unstable partner are also
#: continued as symmetric orbits, with the pitchfork's asymmetric orbits (large_lco_symmetric_branch).
SYMMETRIC_BRANCHES = {"strip": ["results/analysis/curves/symmetric-lco-strip.nc",
                                "results/analysis/curves/pitchfork-orbits-strip.nc"], "uvlm": []}
DIAGRAM_INPUTS = {
    aero: {"continued": [f"results/analysis/curves/large-lco-{aero}.nc", f"results/analysis/curves/small-lco-{aero}.nc",
                         *SYMMETRIC_BRANCHES[aero]],
           "equilibria": ["results/analysis/equilibria.nc" if shared else f"results/analysis/curves/equilibria-{aero}.nc"],
           "sweep": ["results/analysis/bifurcation.nc"] if shared else [],
           "doublings": list(PD_FILES) if shared and SW.aero("period_doubling") == aero else []}
    for aero, shared in DIAGRAM_SHARED.items()
}


HOLD_DIVERGENCE = CONTINUATION["hold_divergence_speed"]
SYMMETRIC = CONTINUATION["symmetric_lco"]
#: The `curve` command's options of each (parameter, model, kind) job, from the config; every
#: kind has them, since a doubling needs the Hopf curve whether `kinds` lists it or not.
CURVE_OPTIONS = {
    (parameter, aero, kind): shlex.join([
        "--values", *(repr(float(v)) for v in values),
        "--width", repr(float(CONTINUATION["width"])), "--tol", repr(float(CONTINUATION["tol"])),
        *([] if HOLD_DIVERGENCE is None else ["--hold-divergence-speed", repr(float(HOLD_DIVERGENCE))]),
        *([] if kind == "doubling" else ["--start", repr(float(CONTINUATION["start"][aero][kind]))])])
    for parameter, values in CONTINUATION["parameters"].items()
    for aero in CONTINUATION["models"]
    for kind in ("pitchfork", "hopf", "restabilisation", "doubling")
}


rule continuation:
    """Every curve, its figure per parameter, the codim-2 points and the large LCO's branch."""
    input:
        CURVE_FILES,
        CURVE_FIGURES,
        CURVE_POINTS,
        LARGE_LCO,
        DIAGRAMS,


rule large_lco_branch:
    """The default wing's large symmetric LCO followed in U through its fold, stable and unstable."""
    input:
        sources=SOLVER_SOURCES + ANALYSIS_SOURCES,
    output:
        "results/analysis/curves/large-lco-{aero}.nc",
    wildcard_constraints:
        aero="uvlm|strip",
    params:
        speeds=lambda wc: f"--from {float(CONTINUATION['large_lco'][0])!r} --to {float(CONTINUATION['large_lco'][1])!r}",
    log:
        "results/logs/curves/large-lco-{aero}.log",
    benchmark:
        "results/benchmarks/curves/large-lco-{aero}.tsv"
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis continue --system wing --aero {wildcards.aero} --param initial_state.alpha=0.3"
        " --continue U {params.speeds} --out {output} > {log} 2>&1"


rule large_lco_symmetric_branch:
    """The strip wing's large LCO as a symmetric orbit, x(t + T/2) = -x(t), on the reflected
    half-period map: from `symmetric_lco`'s first speed down through its fold and up its unstable
    partner, whose symmetry-breaking pitchfork's asymmetric orbits are followed for
    `switch_points` points."""
    input:
        sources=SOLVER_SOURCES + ANALYSIS_SOURCES,
    output:
        branch="results/analysis/curves/symmetric-lco-strip.nc",
        pitchfork="results/analysis/curves/pitchfork-orbits-strip.nc",
    params:
        speeds="--from {!r} --to {!r} --range {!r} {!r}".format(*(float(u) for u in (
            SYMMETRIC["start"], SYMMETRIC["low"], SYMMETRIC["low"], SYMMETRIC["high"]))),
        switch_points=int(SYMMETRIC["switch_points"]),
    log:
        "results/logs/curves/symmetric-lco-strip.log",
    benchmark:
        "results/benchmarks/curves/symmetric-lco-strip.tsv"
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis continue --system wing --aero strip --symmetric --param initial_state.alpha=0.3"
        " --continue U {params.speeds} --tol 1e-7 --step 0.1 --max-step 1 --min-step 1e-3 --locate-tol 1e-4"
        " --max-points 300 --out {output.branch} --switch-out {output.pitchfork}"
        " --switch-points {params.switch_points} > {log} 2>&1"


rule small_lco_branch:
    """The default wing's small LCO about the static branch, followed in U through its period doublings."""
    input:
        sources=SOLVER_SOURCES + ANALYSIS_SOURCES,
    output:
        "results/analysis/curves/small-lco-{aero}.nc",
    wildcard_constraints:
        aero="uvlm|strip",
    params:
        speeds=lambda wc: " ".join(f"{flag} {float(u)!r}" for flag, u in zip(("--from", "--to"),
                                                                              CONTINUATION["small_lco"][wc.aero])),
    log:
        "results/logs/curves/small-lco-{aero}.log",
    benchmark:
        "results/benchmarks/curves/small-lco-{aero}.tsv"
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis continue --system wing --aero {wildcards.aero} --param initial_state.alpha=0.01"
        " --continue U {params.speeds} --out {output} > {log} 2>&1"


rule diagram_equilibria:
    """The default wing's static branches and their stability for one model's diagram, on the
    speeds of sweeps.equilibria."""
    input:
        sources=SOLVER_SOURCES + ANALYSIS_SOURCES,
    output:
        "results/analysis/curves/equilibria-{aero}.nc",
    wildcard_constraints:
        aero="uvlm|strip",
    params:
        speeds=" ".join(number_text(u) for u in EQUILIBRIA_U),
    log:
        "results/logs/curves/equilibria-{aero}.log",
    benchmark:
        "results/benchmarks/curves/equilibria-{aero}.tsv"
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis equilibria --aero {wildcards.aero} --speeds {params.speeds} --locate --tol 0.01"
        " --out {output} > {log} 2>&1"


rule bifurcation_diagram:
    """One model's full bifurcation diagram: static branches, continued LCOs (stable and
    unstable), and for the sweeps' model with `diagram_sweep` the sweep's attractors and doublings."""
    input:
        unpack(lambda wc: DIAGRAM_INPUTS[wc.aero]),
        sources=ANALYSIS_SOURCES,
    output:
        png="results/figures/bifurcation-diagram-{aero}.png",
        pdf="results/figures/bifurcation-diagram-{aero}.pdf",
    wildcard_constraints:
        aero="uvlm|strip",
    params:
        optional=lambda wc, input: shlex.join([*(["--bifurcation", *input.sweep] if input.sweep else []),
                                               *(["--period-doubling", *input.doublings] if input.doublings else [])]),
    log:
        "results/logs/curves/bifurcation-diagram-{aero}.log",
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis figure bifurcation_diagram --model {wildcards.aero} --continued {input.continued}"
        " --equilibria {input.equilibria} {params.optional} --out {output.png} > {log} 2>&1"


rule curve:
    """One curve in (U, parameter): the pitchfork, Hopf or restabilisation speed located at each value."""
    input:
        sources=SOLVER_SOURCES + ANALYSIS_SOURCES,
    output:
        "results/analysis/curves/{parameter}/{kind}-{aero}.nc",
    wildcard_constraints:
        aero="uvlm|strip",
        kind="pitchfork|hopf|restabilisation",
    params:
        options=lambda wc: CURVE_OPTIONS[(wc.parameter, wc.aero, wc.kind)],
    log:
        "results/logs/curves/{parameter}/{kind}-{aero}.log",
    benchmark:
        "results/benchmarks/curves/{parameter}/{kind}-{aero}.tsv"
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis curve --kind {wildcards.kind} --parameter {wildcards.parameter} --aero {wildcards.aero}"
        " {params.options} --out {output} > {log} 2>&1"


rule curve_doubling:
    """The small LCO's first period doubling in (U, parameter), each value's orbit continued from the last."""
    input:
        hopf="results/analysis/curves/{parameter}/hopf-{aero}.nc",
        sources=SOLVER_SOURCES + ANALYSIS_SOURCES,
    output:
        "results/analysis/curves/{parameter}/doubling-{aero}.nc",
    wildcard_constraints:
        aero="uvlm|strip",
    params:
        options=lambda wc: CURVE_OPTIONS[(wc.parameter, wc.aero, "doubling")],
    log:
        "results/logs/curves/{parameter}/doubling-{aero}.log",
    benchmark:
        "results/benchmarks/curves/{parameter}/doubling-{aero}.tsv"
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis curve --kind doubling --parameter {wildcards.parameter} --aero {wildcards.aero}"
        " --hopf {input.hopf} {params.options} --out {output} > {log} 2>&1"


rule curve_figure:
    """The curves of one parameter in (U, parameter), both models, the paper's speeds marked."""
    input:
        curves=lambda wc: [f for f in CURVE_FILES if f.startswith(f"results/analysis/curves/{wc.parameter}/")],
        sources=ANALYSIS_SOURCES,
    output:
        png="results/figures/curves-{parameter}.png",
        pdf="results/figures/curves-{parameter}.pdf",
    log:
        "results/logs/curves/{parameter}/figure.log",
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis figure curves --curves {input.curves} --out {output.png} > {log} 2>&1"


rule curve_points:
    """Codim-2 points bracketed on the curves, and where each curve passes the paper's speed."""
    input:
        curves=CURVE_FILES,
        sources=ANALYSIS_SOURCES,
    output:
        CURVE_POINTS,
    log:
        "results/logs/curves/points.log",
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis curve-points --curves {input.curves} --json {output} > {log} 2>&1"
