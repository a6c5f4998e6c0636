# Stage 3: figures, PNG and PDF, named by the paper's numbering (results/figures/figNN_*.png)
# plus the beyond-the-paper diagrams, drawn by `python -m analysis figures --jobs JOBS.json`
# (analysis/cli/figures.py); the rules only name inputs, outputs and each figure's options.
# Figures drawn from the same data are one job, so that a group pays for importing the stack
# (about 2.5 s) once: figures_uvlm, figures_bifurcation, figures_dynamics, figures_gust,
# figures_stiffness. A group's options cross to the command as data: the job writes them as a
# JSON list of typed values (results/figures/jobs/GROUP.json, keys = the options of
# `python -m analysis figure`), which the command checks before drawing.

#: The analysis settings of every figure job (typed, from the config's `analysis` key).
_ANALYSIS = dict(sorted(WF["analysis"].items()))


@dataclasses.dataclass
class Figure:
    """One figure rule: its file stem, the figure kind of `python -m analysis figure`, inputs
    (name -> file list or input function), the figure's options (option name -> JSON value, or
    a function of the wildcards giving them), a report category and the caption file in
    workflow/report/."""

    name: str
    kind: str
    inputs: dict
    options: object
    category: str
    caption: str
    group: str

    def job(self, wildcards) -> dict:
        """The figure's entry of its group's jobs file."""
        options = self.options(wildcards) if callable(self.options) else self.options
        label = {"label": f"Fig. {int(self.name[3:5])}"} if self.name.startswith("fig") else {}
        return figure_job(self.kind, f"results/figures/{self.name}.png", **options, **label)


def figure_job(kind: str, out: str, **options) -> dict:
    """One entry of a jobs file: the figure ``kind``, its PNG, its options, the workflow's
    analysis settings and resolution."""
    return {"kind": kind, **options, "settings": _ANALYSIS, "dpi": FIG["dpi"], "out": out}


def run_files(runs) -> list[str]:
    """The runs' files, a figure's ``runs`` or ``pairs`` option (the rule's input is the batch)."""
    return [run_file(r) for r in runs]


def jobs_text(jobs: list) -> str:
    """A figure group's jobs file, as the text its shell command writes (a few kB: the options
    name aggregates and a handful of run files, far below the kernel's 128 kB per argument)."""
    return json.dumps(jobs, indent=1)


#: The command of a figure group's job: write its jobs file, then draw them in one process. A
#: shell command, not a `run:` block, so that the job's benchmark file measures its own process
#: tree (the default profile runs `run:` blocks as threads of Snakemake itself: force-use-threads).
# the jobs file is written beside its name, then renamed (write, then rename: never half a file)
DRAW_FIGURES = ("printf '%s\\n' {params.jobs:q} > {output.jobs:q}.part && mv {output.jobs:q}.part {output.jobs:q}"
                " && python -m analysis figures --jobs {output.jobs:q} > {log:q} 2>&1")


def _upper_coarse(U: float) -> Run:
    return next(r for r in BIF_COARSE if r.U == canonical(U) and r.branch == 1)


def _final_upper(U: float) -> Run:
    return next(r for r in final_bifurcation_runs() if r.U == canonical(U) and r.branch == 1)


def _gust_case_runs(U: float) -> list:
    return [r for r in GUST_CASE_RUNS if r.U == U]


_BIFURCATION = "results/analysis/bifurcation.nc"
_EQUILIBRIA = ["results/analysis/equilibria.nc"] if EQUILIBRIA else []
_equilibria_option = {"equilibria": "results/analysis/equilibria.nc"} if EQUILIBRIA else {}
#: the period-doubling speeds of the stability machinery, marked on Figs. 7, 8 and the orbit diagram
_pd_option = {"period_doubling": PD_FILES} if PD_FILES else {}
_history = [_upper_coarse(U) for U in FIG["time_history_U"]]
_stiff_history = [r for r in STIFFNESS if r.U == canonical(FIG["stiffness_history_U"])]
_twins = [r for U in TWIN_U for r in TWINS[U]]

FIGURES = [
    Figure("fig03_wake", "wake", {"runs": [wake_file(r, ".state.npz") for r in WAKE_RUNS]},
           {"states": [wake_file(r, ".state.npz") for r in WAKE_RUNS]}, "UVLM", "fig03_wake", "uvlm"),
    Figure("fig04_polar", "polar", {"polar": ["results/runs/uvlm-alone/polar.nc"]},
           {"polar": "results/runs/uvlm-alone/polar.nc"}, "UVLM", "fig04_polar", "uvlm"),
    Figure("fig05_heave", "heave",
           {"runs": [f"results/runs/uvlm-alone/heave_k~{number_text(k)}.nc" for k in HEAVE_K]},
           {"runs": [f"results/runs/uvlm-alone/heave_k~{number_text(k)}.nc" for k in HEAVE_K]},
           "UVLM", "fig05_heave", "uvlm"),
    Figure("fig06_time_histories", "time_histories", {"runs": [run_target(r) for r in _history]},
           {"runs": run_files(_history)}, "Bifurcation", "fig06_time_histories", "bifurcation"),
    Figure("fig07_bifurcation", "bifurcation",
           {"summary": [_BIFURCATION], "equilibria": _EQUILIBRIA, "period_doubling": PD_FILES},
           {"bifurcation": _BIFURCATION, **_equilibria_option, **_pd_option}, "Bifurcation", "fig07_bifurcation",
           "bifurcation"),
    Figure("fig08_lco_amplitudes", "lco_amplitudes", {"summary": [_BIFURCATION], "period_doubling": PD_FILES},
           {"bifurcation": _BIFURCATION, "U_range": list(FIG["lco_U"]), **_pd_option},
           "Bifurcation", "fig08_lco_amplitudes", "bifurcation"),
    Figure("fig09_dynamics", "dynamics", {"runs": [run_target(r) for r in DYNAMICS]},
           {"runs": run_files(DYNAMICS)}, "Dynamics", "fig09_dynamics", "dynamics"),
    Figure("fig10_separation", "separation", {"runs": [run_target(r) for r in _twins]},
           {"pairs": run_files(_twins)}, "Dynamics", "fig10_separation", "dynamics"),
    Figure("fig11_decay", "decay", {"runs": lambda wc: [run_target(_final_upper(FIG["decay_U"]))]},
           lambda wc: {"runs": run_files([_final_upper(FIG["decay_U"])])}, "Dynamics", "fig11_decay", "bifurcation"),
]
for _i, _U in enumerate(sorted(GUST_CASES)):
    _runs = _gust_case_runs(_U)
    FIGURES.append(Figure(f"fig{13 + _i:02d}_gust_U{number_text(_U)}" if _i < 4 else f"gust_U{number_text(_U)}",
                          "gust_response", {"runs": [run_target(r) for r in _runs]}, {"runs": run_files(_runs)},
                          "Gust", "gust_response", "gust"))
FIGURES += [
    Figure("fig17_stiffness_histories", "stiffness_histories", {"runs": [run_target(r) for r in _stiff_history]},
           {"runs": run_files(_stiff_history)}, "Stiffness", "fig17_stiffness_histories", "stiffness"),
    Figure("fig18_stiffness_means", "stiffness_means", {"summary": ["results/analysis/stiffness.nc"]},
           {"stiffness": "results/analysis/stiffness.nc"}, "Stiffness", "fig18_stiffness_means", "stiffness"),
    Figure("fig19_stiffness_amplitudes", "stiffness_amplitudes", {"summary": ["results/analysis/stiffness.nc"]},
           {"stiffness": "results/analysis/stiffness.nc"}, "Stiffness", "fig19_stiffness_amplitudes", "stiffness"),
    Figure("orbit_diagram", "orbit_diagram",
           {"summary": [_BIFURCATION, "results/analysis/dynamics.nc"], "period_doubling": PD_FILES,
            "lifetimes": [LIFETIMES_TABLE]},
           {"bifurcation": _BIFURCATION, "dynamics": "results/analysis/dynamics.nc", **_pd_option,
            "lifetimes_table": LIFETIMES_TABLE},
           "Beyond the paper", "orbit_diagram", "bifurcation"),
    Figure("lyapunov_exponent", "lyapunov", {"table": ["results/analysis/lyapunov.nc"], "lifetimes": [LIFETIMES_TABLE]},
           {"lyapunov": "results/analysis/lyapunov.nc", "lifetimes_table": LIFETIMES_TABLE}, "Beyond the paper",
           "lyapunov_exponent", "dynamics"),
    Figure("gust_jump_map", "gust_jump_map", {"summary": ["results/analysis/gust.nc"]},
           {"gust": "results/analysis/gust.nc"}, "Beyond the paper", "gust_jump_map", "gust"),
]
FIGURE_FILES = [f"results/figures/{f.name}.{ext}" for f in FIGURES for ext in ("png", "pdf")]

FIGURE_GROUPS: dict = {}
for _figure in FIGURES:
    FIGURE_GROUPS.setdefault(_figure.group, []).append(_figure)


def _group_jobs(figures):
    return lambda wildcards: jobs_text([f.job(wildcards) for f in figures])


for _group, _figures in FIGURE_GROUPS.items():

    rule:
        name:
            f"figures_{_group}"
        input:
            **{f"{f.name}_{key}": value for f in _figures for key, value in f.inputs.items()},
            sources=ANALYSIS_SOURCES,
        output:
            **{f"{f.name}_png": report(f"results/figures/{f.name}.png", caption=f"../report/{f.caption}.rst",
                                       category=f.category) for f in _figures},
            **{f"{f.name}_pdf": f"results/figures/{f.name}.pdf" for f in _figures},
            jobs=f"results/figures/jobs/{_group}.json",
        params:
            jobs=_group_jobs(_figures),
            equilibria="with" if EQUILIBRIA else "without",
        log:
            f"results/logs/figures/{_group}.log",
        benchmark:
            f"results/benchmarks/figures/{_group}.tsv"
        conda:
            ENVIRONMENT
        shell:
            DRAW_FIGURES
