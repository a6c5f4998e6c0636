# %% [markdown]
# # Exploring the sweeps: from the quick run to a speed of your own
#
# The step after the quick run. It reads the quick config's results, plots them, looks at one
# run closely, then adds a speed to a sweep in a config file of your own and lets Snakemake run
# only what that speed changes. In a terminal, from the repository root:
#
#     snakemake --cores 2 --configfile config/quick.yaml     # the results this reads
#     python examples/explore_sweeps.py
#
# or open this file as a notebook (it is in the percent format: VS Code, or Jupyter with jupytext).
# It reads the repository's `results/` (or the folder `WINGFLUTTER_RESULTS` names: another clone's
# `results/`) and saves its figures in that folder's `examples/`. The quick config runs the
# cheap Wagner strip model, whose bifurcations come at lower speeds than the UVLM's: the
# numbers are not the paper's.

# %%
import os
import re
import subprocess
import sys
from pathlib import Path

import matplotlib.pyplot as plt
import xarray as xr
import yaml

from analysis.response.poincare import poincare_section
from analysis.response.spectra import power_spectrum, spectral_lines
from solver.io import read_run

# `results` of the repository root; a notebook's kernel starts in the notebook's folder, examples/
DEFAULT_RESULTS = "../results" if Path.cwd().name == "examples" else "results"
RESULTS = Path(os.environ.get("WINGFLUTTER_RESULTS", DEFAULT_RESULTS)).resolve()
QUICK_COMMAND = "snakemake --cores 2 --configfile config/quick.yaml"
ANALYSIS = RESULTS / "analysis"
FIGURES = RESULTS / "examples"

# The workflow writes `results/` in the folder it runs in, so the clone is the folder above.
if RESULTS.name != "results":
    raise SystemExit(f"WINGFLUTTER_RESULTS={RESULTS} must be a clone's 'results' folder: the workflow writes there")
CLONE = RESULTS.parent
missing = [name for name in ("analysis/bifurcation.nc", "analysis/dynamics.nc", "config.yaml")
           if not (RESULTS / name).is_file()]
if missing:
    raise SystemExit(f"no quick results in {RESULTS} (missing {', '.join(missing)}): "
                     f"make them with `{QUICK_COMMAND}` in {CLONE}")
QUICK = yaml.safe_load((CLONE / "config" / "quick.yaml").read_text(encoding="utf-8"))
# results/config.yaml is the config the results were made with; another config's grids lack the speeds used here
made_with = yaml.safe_load((RESULTS / "config.yaml").read_text(encoding="utf-8"))
if made_with["sweeps"]["bifurcation"]["U"] != QUICK["sweeps"]["bifurcation"]["U"]:
    raise SystemExit(f"the results in {RESULTS} are not the quick config's: make them with `{QUICK_COMMAND}` in {CLONE}")
FIGURES.mkdir(exist_ok=True)

# %% [markdown]
# ## 1. The aggregates: one dataset per sweep
#
# Each sweep is reduced to one netCDF file in `results/analysis/` with the sweep's dims. The
# bifurcation sweep's are the flow speed `U` and the `branch` (+1 and -1: the sign of the
# initial pitch). Every variable carries its `units` and `long_name`.

# %%
bifurcation = xr.load_dataset(ANALYSIS / "bifurcation.nc")
print(dict(bifurcation.sizes))
point = bifurcation.sel(U=21.0, branch=1.0)
print(f"U = 21 m/s, branch +1: {point['regime'].item()}")
for name in ("mean_alpha", "alpha_max", "frequency"):
    print(f"  {point[name].attrs['long_name']}: {point[name].item():.4g} {point[name].attrs['units']}")

# %% [markdown]
# ## 2. The bifurcation diagram
#
# The mean pitch and the pitch's extremes against U, one colour per branch. A row without a
# settled mean is NaN and left out: a run still drifting at its end ("unsettled"), or a refined
# speed run on the other branch only ("no run").

# %%
fig, ax = plt.subplots(figsize=(6, 4))
for branch, color in ((1.0, "tab:blue"), (-1.0, "tab:red")):
    rows = bifurcation.sel(branch=branch).dropna("U", subset=["mean_alpha"])
    ax.plot(rows["U"], rows["mean_alpha"], "o-", color=color, label=f"branch {branch:+.0f}: mean")
    ax.fill_between(rows["U"], rows["alpha_min"], rows["alpha_max"], color=color, alpha=0.2,
                    label=f"branch {branch:+.0f}: min to max")
ax.set(xlabel=f"U ({bifurcation['U'].attrs['units']})", ylabel=f"pitch ({bifurcation['mean_alpha'].attrs['units']})",
       title="bifurcation diagram (quick config)")
ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(FIGURES / "bifurcation.png", dpi=100)

# %% [markdown]
# ## 3. One run's time history: spectrum and Poincare points
#
# Every aggregate names the run file behind each of its rows (`source_file`). Here the dynamics
# sweep's run at 21 m/s, read with `solver.io.read_run`, its pitch spectrum after a 5 s
# transient (`analysis.response.spectra`) and its Poincare section, the pitch maxima
# (`analysis.response.poincare`).

# %%
dynamics = xr.load_dataset(ANALYSIS / "dynamics.nc")
run = read_run(CLONE / str(dynamics["source_file"].sel(U=21.0).values))
settled = run.sel(time=run["time"] >= 5.0)
spectrum = power_spectrum(settled["time"].values, settled["alpha"].values, units="rad", long_name="pitch")
lines = spectral_lines(spectrum)
section = poincare_section(run, t_start=5.0)
print(f"dominant pitch frequency {lines.dominant_frequency:.3f} Hz, {section.sizes['crossing']} Poincare points")

fig, (ax_spectrum, ax_section) = plt.subplots(1, 2, figsize=(9, 3.5))
ax_spectrum.semilogy(spectrum["frequency"], spectrum["power_spectral_density"])
ax_spectrum.axvline(lines.dominant_frequency, color="0.5", ls=":")
ax_spectrum.set(xlim=(0, 10), ylim=(1e-8 * float(spectrum["power_spectral_density"].max()), None), xlabel="frequency (Hz)",
                ylabel=f"PSD ({spectrum['power_spectral_density'].attrs['units']})", title="pitch spectrum")
ax_section.plot(section["alpha"], section["h"], ".")
ax_section.set(xlabel=f"alpha ({section['alpha'].attrs['units']})", ylabel=f"h ({section['h'].attrs['units']})",
               title="Poincare points (pitch maxima)")
fig.tight_layout()
fig.savefig(FIGURES / "run_U21_spectrum_poincare.png", dpi=100)

# %% [markdown]
# ## 4. A speed of your own, planned
#
# A config file of your own, given after the quick one, overrides what it names: here the
# dynamics sweep's speeds, the quick ones and one more. A dry run (`snakemake -n`) lists the
# jobs it plans, counted per rule below. The quick config runs its strip runs six to a job, so
# the new run goes with its batch (the other dynamics runs, about a second each); then the dynamics
# aggregate, and the gust aggregate, whose gust-free run at 18 m/s is the same file as the dynamics
# run there; then the figures and the table drawn from those two. No other sweep is run again.

# %%
NEW_SPEED = 20.25  # m/s, between the quick grid's 19.5 and 21.0
my_config = FIGURES / "my-speeds.yaml"
my_config.write_text(yaml.safe_dump({"sweeps": {"dynamics": {"U": sorted([*QUICK["sweeps"]["dynamics"]["U"], NEW_SPEED])}}}),
                     encoding="utf-8")


def snakemake(*args: str) -> str:
    """Snakemake in the clone with the quick config and yours; its output, or its last lines as the error."""
    command = [sys.executable, "-m", "snakemake", "--cores", "2", *args, "--configfile", "config/quick.yaml", str(my_config)]
    result = subprocess.run(command, cwd=CLONE, capture_output=True, text=True)
    if result.returncode != 0:
        raise SystemExit(f"{' '.join(command[2:])} failed:\n{(result.stdout + result.stderr)[-3000:]}")
    return result.stdout


def planned_jobs(output: str) -> dict[str, int]:
    """Job counts per rule from a dry run's "Job stats" table ({} when nothing is to be done)."""
    table = output.split("Job stats:", 1)[1] if "Job stats:" in output else ""
    return {rule: int(count) for rule, count in re.findall(r"^(\w+)\s+(\d+)$", table, re.MULTILINE) if rule != "total"}


plan = planned_jobs(snakemake("-n"))
print("planned jobs per rule:" if plan else "nothing to be done: the results already hold this config")
for rule, count in plan.items():
    print(f"{count:4d}  {rule}")

# %% [markdown]
# ## 5. Run it, and read the new point
#
# The same command without `-n`, for one target: the dynamics aggregate, which needs only the
# batch and the aggregate itself (seconds). It then has the new speed as one more row. The
# figures and the table follow at your next `snakemake` without a target (a minute or two).
# A run still unsettled at its end (the quick grid's 18 m/s in 20 s) has NaN extremes: no point.

# %%
snakemake("results/analysis/dynamics.nc")
dynamics = xr.load_dataset(ANALYSIS / "dynamics.nc")
new = dynamics.sel(U=NEW_SPEED)
print(f"U = {NEW_SPEED} m/s: {new['regime'].item()}, pitch {new['alpha_min'].item():.4f} to "
      f"{new['alpha_max'].item():.4f} {new['alpha_max'].attrs['units']}, {new['frequency'].item():.3f} Hz")

fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(dynamics["U"], dynamics["alpha_max"], "o-", label="dynamics sweep")
ax.plot(NEW_SPEED, new["alpha_max"], "s", ms=12, mfc="none", color="tab:red", label=f"your speed, {NEW_SPEED} m/s")
ax.set(xlabel="U (m/s)", ylabel=f"largest pitch ({dynamics['alpha_max'].attrs['units']})", title="dynamics sweep")
ax.legend()
fig.tight_layout()
fig.savefig(FIGURES / "dynamics_with_new_speed.png", dpi=100)
