# Stage 1: runs. Every job calls `python -m solver ...`; none computes anything itself. A run
# crosses into the solver as data: its full run configuration (results/configs/...), written
# by the workflow from workflow/sweeps.py, read by `simulate --config` or, for a batch, by
# `simulate-batch --manifest`.
#
# run_config        one single run's full configuration: results/configs/FOLDER/NAME.yaml
# batch_manifest    one batch's configurations and the mirror images it writes:
#                   results/configs/AERO/batch~ID.yaml
# simulate          one coupled-wing run per job: results/runs/AERO/NAME.nc (a run priced at
#                   batching.min_job_seconds or more, or every run when batching is off)
# simulate_batch    short runs of one sweep in one process and one job, priced together at
#                   batching.min_job_seconds or more (or batching.runs_per_job of them), and
#                   the mirror images of its runs: results/runs/AERO/batch~ID/NAME.nc
# mirror_run        a lower-branch bifurcation run as the mirror image of its upper twin
#                   (sweeps.bifurcation.mirror_lower_branch), where the twin is a job of its
#                   own: results/runs/AERO/mirror/NAME.nc
# simulate_wake     a UVLM run that also saves its final state (wake geometry) for Fig. 3
# uvlm_polar, uvlm_heave   the UVLM alone (Figs. 4 and 5)
# warm_numba_cache  compiles the numba kernels once, before the fan-out


rule warm_numba_cache:
    """Compile (or load) the numba kernels once, so that parallel jobs do not compile them
    side by side (numba's on-disk cache beside the solver sources; cache=True kernels)."""
    input:
        SOLVER_SOURCES,
    output:
        WARM_MARKER,
    log:
        "results/logs/warm_numba_cache.log",
    benchmark:
        "results/benchmarks/warm_numba_cache.tsv"
    params:
        scratch="results/.cache/warm",
    conda:
        ENVIRONMENT
    shell:
        "mkdir -p {params.scratch} && ("
        " python -m solver simulate --quiet --aero uvlm --t-end 0.02 --set gust.amplitude=0.05"
        " --set gust.front_time=0 --out {params.scratch}/uvlm.nc"
        " && python -m solver simulate --quiet --aero strip --t-end 0.02 --set gust.amplitude=0.05"
        " --set gust.front_time=0 --out {params.scratch}/strip.nc"
        " && python -m solver polar --aspect-ratio 2 --n-chord 2 --n-span 4 --alpha 0,2"
        " --out {params.scratch}/polar.nc"
        " && python -m solver prescribed --quiet --aspect-ratio 2 --n-chord 2 --n-span 4"
        " --plunge-amplitude 0.1 --reduced-frequency 0.3 --t-end 0.5 --out {params.scratch}/heave.nc"
        " ) > {log} 2>&1 && rm -rf {params.scratch} && date -u > {output}"


rule run_config:
    """The full run configuration of one single run (solver.parameters.RunConfig.dump), looked
    up by its name in workflow/sweeps.py; a changed configuration changes params, and reruns."""
    output:
        f"{CONFIG_DIR}/{{folder}}/{{name}}.yaml",
    wildcard_constraints:
        folder="uvlm|strip|none|wake",
        name=RUN_NAME_PATTERN,
    params:
        config=single_run_config,
    priority: lambda wc: SW.job_priority([SW.run_named(wc.folder, wc.name)])
    log:
        "results/logs/configs/{folder}/{name}.log",
    run:
        write_configs(output[0], log[0], params.config)


rule batch_manifest:
    """The run manifest of one batch: name -> full run configuration of each of its runs."""
    output:
        f"{CONFIG_DIR}/{{aero}}/batch~{{batch}}.yaml",
    wildcard_constraints:
        aero="uvlm|strip|none",
        batch="[0-9a-f]{10}",
    params:
        configs=batch_configs,
        mirrors=lambda wc: SW.batch_mirrors(wc.aero, wc.batch),
    priority: lambda wc: SW.job_priority(SW.batch(wc.aero, wc.batch))
    log:
        "results/logs/configs/{aero}/batch~{batch}.log",
    run:
        write_configs(output[0], log[0], params.configs, params.mirrors)


rule simulate:
    """One coupled-wing run. Exit code 1 (the run failed, e.g. the corrector diverged) is a
    result, not an error: the file is written with status "failed: ..." and the analysis
    reports it as such. The solver writes atomically, so a killed job leaves no file."""
    input:
        config=f"{CONFIG_DIR}/{{aero}}/{{name}}.yaml",
        warm=WARM_MARKER,
        sources=SOLVER_SOURCES,
    output:
        "results/runs/{aero}/{name}.nc",
    wildcard_constraints:
        aero="uvlm|strip|none",
        name=RUN_NAME_PATTERN,
    log:
        "results/logs/simulate/{aero}/{name}.log",
    benchmark:
        "results/benchmarks/simulate/{aero}/{name}.tsv"
    threads: 1
    priority: lambda wc: SW.job_priority([SW.run_named(wc.aero, wc.name)])
    resources:
        runtime=lambda wc: runtime_minutes([SW.run_named(wc.aero, wc.name)]),
        mem_mb=1000,
    conda:
        ENVIRONMENT
    shell:
        "python -m solver simulate --quiet --config {input.config} --out {output} > {log} 2>&1 || [ $? -eq 1 ]"


rule simulate_batch:
    """Short runs of one sweep (workflow/sweeps.py Sweeps._make_batches), one after the other
    in one process, which pays Python's and the solver's start-up once for them all
    (`python -m solver simulate-batch` runs every row of the batch's manifest), each followed
    by its mirror image where the lower branch is mirrored (the manifest's mirrors)."""
    input:
        manifest=f"{CONFIG_DIR}/{{aero}}/batch~{{batch}}.yaml",
        warm=WARM_MARKER,
        sources=SOLVER_SOURCES,
    output:
        directory("results/runs/{aero}/batch~{batch}"),
    wildcard_constraints:
        aero="uvlm|strip|none",
        batch="[0-9a-f]{10}",
    log:
        "results/logs/simulate/{aero}/batch~{batch}.log",
    benchmark:
        "results/benchmarks/simulate/{aero}/batch~{batch}.tsv"
    threads: 1
    priority: lambda wc: SW.job_priority(SW.batch(wc.aero, wc.batch))
    resources:
        runtime=lambda wc: runtime_minutes(SW.batch(wc.aero, wc.batch)),
        mem_mb=1000,
    conda:
        ENVIRONMENT
    shell:
        "python -m solver simulate-batch --quiet --manifest {input.manifest} --out-dir {output} > {log} 2>&1"


rule mirror_run:
    """A lower-branch bifurcation run as the mirror image (h, alpha) -> (-h, -alpha) of its
    upper-branch twin, where the model is symmetric (sweeps.bifurcation.mirror_lower_branch;
    solver.symmetry): the twin's file with the odd variables negated, in about a second."""
    input:
        source=lambda wc: run_target(SW.mirror_source(SW.run_named(wc.aero, wc.name))),
        sources=SOLVER_SOURCES,
    output:
        "results/runs/{aero}/mirror/{name}.nc",
    wildcard_constraints:
        aero="uvlm|strip|none",
        name=RUN_NAME_PATTERN,
    params:
        run=lambda wc: run_file(SW.mirror_source(SW.run_named(wc.aero, wc.name))),
    log:
        "results/logs/simulate/{aero}/mirror/{name}.log",
    benchmark:
        "results/benchmarks/simulate/{aero}/mirror/{name}.tsv"
    threads: 1
    priority: lambda wc: SW.job_priority([SW.run_named(wc.aero, wc.name)])
    resources:
        mem_mb=500,
    conda:
        ENVIRONMENT
    shell:
        "python -m solver mirror --run {params.run} --out {output} > {log} 2>&1"


rule simulate_wake:
    """A UVLM run that also writes its final solver state (the wake geometry) for Fig. 3."""
    input:
        config=f"{CONFIG_DIR}/wake/{{name}}.yaml",
        warm=WARM_MARKER,
        sources=SOLVER_SOURCES,
    output:
        run="results/runs/wake/{name}.nc",
        state="results/runs/wake/{name}.state.npz",
    wildcard_constraints:
        name=RUN_NAME_PATTERN,
    log:
        "results/logs/simulate/wake/{name}.log",
    benchmark:
        "results/benchmarks/simulate/wake/{name}.tsv"
    threads: 1
    resources:
        runtime=lambda wc: runtime_minutes([SW.run_named("wake", wc.name)]),
        mem_mb=1000,
    conda:
        ENVIRONMENT
    shell:
        "python -m solver simulate --quiet --config {input.config} --checkpoint {output.state}"
        " --out {output.run} > {log} 2>&1 || [ $? -eq 1 ]"


rule uvlm_polar:
    """Steady UVLM polar of a rectangular wing (Fig. 4)."""
    input:
        warm=WARM_MARKER,
        sources=SOLVER_SOURCES,
    output:
        "results/runs/uvlm-alone/polar.nc",
    params:
        options=(f"--aspect-ratio {POLAR['aspect_ratio']} --camber {POLAR['camber']} "
                 + lattice_options(POLAR["n_chord"], POLAR["n_span"])
                 + " --alpha " + ",".join(number_text(a) for a in POLAR["alpha_deg"])),
    log:
        "results/logs/uvlm_polar.log",
    benchmark:
        "results/benchmarks/uvlm_polar.tsv"
    conda:
        ENVIRONMENT
    shell:
        "python -m solver polar {params.options} --out {output} > {log} 2>&1"


rule uvlm_heave:
    """UVLM of a plunging rectangular wing at reduced frequency k (Fig. 5)."""
    input:
        warm=WARM_MARKER,
        sources=SOLVER_SOURCES,
    output:
        "results/runs/uvlm-alone/heave_k~{k}.nc",
    wildcard_constraints:
        k=FLOAT_PATTERN,
    params:
        options=(f"--aspect-ratio {HEAVE['aspect_ratio']} "
                 + lattice_options(HEAVE["n_chord"], HEAVE["n_span"])
                 + f" --alpha {HEAVE['alpha_deg']} --plunge-amplitude {HEAVE['plunge_amplitude']}"
                 + f" --periods {HEAVE['periods']}"),
    log:
        "results/logs/uvlm_heave/k~{k}.log",
    benchmark:
        "results/benchmarks/uvlm_heave/k~{k}.tsv"
    conda:
        ENVIRONMENT
    shell:
        "python -m solver prescribed --quiet {params.options} --reduced-frequency {wildcards.k}"
        " --out {output} > {log} 2>&1"
