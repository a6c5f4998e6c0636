# Stage 4: the reproduction table (R1-R14 of MODEL.md), the effective config, and the copy of
# the key figures into docs/figures/ for the README.


rule reproduction:
    """results/reproduction.csv and .md: each result of the paper, its value, ours, the difference."""
    input:
        bifurcation="results/analysis/bifurcation.nc",
        dynamics="results/analysis/dynamics.nc",
        gust="results/analysis/gust.nc",
        stiffness="results/analysis/stiffness.nc",
        lyapunov="results/analysis/lyapunov.nc",
        equilibria=_EQUILIBRIA,
        period_doubling=PD_FILES,
        lifetimes=LIFETIMES_TABLE,
        sources=ANALYSIS_SOURCES,
    output:
        csv=report("results/reproduction.csv", caption="../report/reproduction.rst", category="Reproduction"),
        md="results/reproduction.md",
    params:
        equilibria=f" --equilibria {_EQUILIBRIA[0]}" if _EQUILIBRIA else "",
        settings=ANALYSIS_SETTINGS,
        twin_U=number_text(TWIN_U[0]),
        period_doubling=(" --period-doubling " + " ".join(PD_FILES)) if PD_FILES else "",
    log:
        "results/logs/reproduction.log",
    benchmark:
        "results/benchmarks/reproduction.tsv"
    shell:
        "python -m analysis reproduce --bifurcation {input.bifurcation} --dynamics {input.dynamics}"
        " --gust {input.gust} --stiffness {input.stiffness} --lyapunov {input.lyapunov}{params.equilibria}"
        "{params.period_doubling}"
        " --twin-U {params.twin_U} --lifetimes {input.lifetimes} {params.settings} --csv {output.csv} --md {output.md} > {log} 2>&1"


rule effective_config:
    """The merged config of this workflow run (run configuration and workflow keys), as YAML."""
    output:
        report("results/config.yaml", caption="../report/config.rst", category="Configuration"),
    params:
        text=yaml.safe_dump({"run_configuration": BASE.to_mapping(), **WF}, sort_keys=False),
    run:
        write_text(output[0],
            "# Effective config of this workflow run (config/config.yaml, config/workflow.yaml and\n"
            "# any --configfile/--config overrides, merged and validated).\n" + params.text)


#: Figures copied into docs/figures/ for the README (`snakemake --cores 2 docs_figures`).
DOCS_FIGURES = ["fig07_bifurcation", "fig08_lco_amplitudes", "fig09_dynamics", "orbit_diagram", "gust_jump_map"]


rule docs_figures:
    """Copy the README's key figures and the reproduction table into docs/ (not in `all`:
    docs/ is version-controlled, so updating it is a deliberate step)."""
    input:
        figures=[f"results/figures/{name}.png" for name in DOCS_FIGURES],
        table="results/reproduction.md",
    output:
        figures=[f"docs/figures/workflow_{name}.png" for name in DOCS_FIGURES],
        table="docs/reproduction.md",
    run:
        for source, target in zip([*input.figures, input.table], [*output.figures, output.table]):
            with atomic_path(target) as partial:
                shutil.copyfile(source, partial)
