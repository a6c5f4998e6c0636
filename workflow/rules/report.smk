# Stage 4: the reproduction table (R1-R14 of docs/model.md), the effective config, and the copy of
# the key figures into docs/figures/ and of the table into docs/results.md.


rule reproduction:
    """results/reproduction.csv and .md: each result of the paper, its value, ours, the difference."""
    input:
        bifurcation="results/analysis/bifurcation.nc",
        dynamics="results/analysis/dynamics.nc",
        gust="results/analysis/gust.nc",
        stiffness="results/analysis/stiffness.nc",
        lyapunov="results/analysis/lyapunov.nc",
        equilibria="results/analysis/equilibria.nc",
        period_doubling=PD_FILES,
        lifetimes=LIFETIMES_TABLE,
        compare=list(WF["reproduction"]["compare"].values()),
        sources=ANALYSIS_SOURCES,
    output:
        csv=report("results/reproduction.csv", caption="../report/reproduction.rst", category="Reproduction"),
        md="results/reproduction.md",
    params:
        settings=ANALYSIS_SETTINGS,
        twin_U=number_text(TWIN_U[0]),
        period_doubling=(" --period-doubling " + " ".join(PD_FILES)) if PD_FILES else "",
        readings=" ".join([f"--label {shlex.quote(WF['reproduction']['label'])}"]
                          + [f"--compare {shlex.quote(f'{k}={v}')}" for k, v in WF["reproduction"]["compare"].items()]),
    log:
        "results/logs/reproduction.log",
    benchmark:
        "results/benchmarks/reproduction.tsv"
    conda:
        ENVIRONMENT
    shell:
        "python -m analysis reproduce --bifurcation {input.bifurcation} --dynamics {input.dynamics}"
        " --gust {input.gust} --stiffness {input.stiffness} --lyapunov {input.lyapunov} --equilibria {input.equilibria}"
        "{params.period_doubling}"
        " --twin-U {params.twin_U} --lifetimes {input.lifetimes} {params.readings} {params.settings}"
        " --csv {output.csv} --md {output.md} > {log} 2>&1"


rule effective_config:
    """The merged config of this workflow run (run configuration and workflow keys), as YAML."""
    output:
        report("results/config.yaml", caption="../report/config.rst", category="Configuration"),
    params:
        text=yaml.safe_dump({"run_configuration": BASE.to_mapping(), **WF, "analysis": SW.analysis_effective},
                            sort_keys=False),
    log:
        "results/logs/effective_config.log",
    run:
        write_logged(output[0], log[0], EFFECTIVE_CONFIG_HEADER + params.text)


#: Figures copied into docs/figures/ for the README (`snakemake --cores 2 docs_figures`).
DOCS_FIGURES = ["fig07_bifurcation", "fig08_lco_amplitudes", "fig09_dynamics", "orbit_diagram", "gust_jump_map"]


rule docs_figures:
    """Copy the README's key figures into docs/figures/ and paste the reproduction table into
    docs/results.md (not in `all`: docs/ is version-controlled, so updating it is a deliberate step)."""
    input:
        figures=[f"results/figures/{name}.png" for name in DOCS_FIGURES],
        table="results/reproduction.md",
    output:
        figures=[f"docs/figures/workflow_{name}.png" for name in DOCS_FIGURES],
        # docs/results.md is a written page whose table part is replaced in place, so it cannot be
        # an output (Snakemake removes outputs before a job): this flag records the paste instead.
        pasted=touch("results/logs/docs_results_table.done"),
    params:
        page="docs/results.md",
    log:
        "results/logs/docs_figures.log",
    run:
        copy_files(input.figures, output.figures, log[0])
        shell("python -m analysis paste-table --table {input.table} --page {params.page} 2>> {log}")
