"""examples/explore_sweeps.py, run whole as a newcomer runs it, against the session's quick-DAG
results (conftest.quick_workflow), so that a change that breaks the example fails here.

The example adds a run to the results tree and rewrites the dynamics aggregate, which the other
workflow tests assert on, so it runs in a copy of that tree; its own cost is the copy, the
example's reads and figures, two Snakemake calls and the one batch of strip runs they make.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from .workflow_run import ENVIRONMENT, REPO, TIMEOUT

#: With the quick-DAG tests: the fixture's run happens once per session, on this worker.
pytestmark = pytest.mark.xdist_group("workflow")

EXAMPLE = Path("examples") / "explore_sweeps.py"
NEW_SPEED = 20.25  # the example's own
FIGURES = ("bifurcation.png", "run_U21_spectrum_poincare.png", "dynamics_with_new_speed.png")


def run_example(clone: Path, results: Path) -> subprocess.CompletedProcess:
    """The example as `python examples/explore_sweeps.py` in ``clone``, importing that clone's
    packages (as `pip install -e .` there would) and reading ``results``."""
    environment = {**ENVIRONMENT, "PYTHONPATH": str(clone), "MPLBACKEND": "Agg", "WINGFLUTTER_RESULTS": str(results)}
    return subprocess.run([sys.executable, str(EXAMPLE)], cwd=clone, env=environment, capture_output=True, text=True,
                          timeout=TIMEOUT)


def test_example_runs_on_the_quick_results_and_reruns_only_the_new_speed(quick_workflow, tmp_path):
    clone = Path(shutil.copytree(quick_workflow, tmp_path / "repo", symlinks=True))
    result = run_example(clone, clone / "results")
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-5000:]
    for name in FIGURES:
        assert (clone / "results" / "examples" / name).read_bytes()[:4] == b"\x89PNG", name

    # the dry run's plan, as the example prints it: the new run's one batch and what reads it
    plan = {rule: int(count) for count, rule in re.findall(r"^\s+(\d+)  (\w+)$", result.stdout, re.MULTILINE)}
    assert plan.get("simulate_batch") == 1 and plan.get("summarise_dynamics") == 1, result.stdout
    for untouched in ("warm_numba_cache", "simulate", "simulate_wake", "summarise_bifurcation_coarse",
                      "summarise_bifurcation", "summarise_stiffness", "summarise_lyapunov", "period_doubling"):
        assert untouched not in plan, (untouched, plan)

    quick_speeds = yaml.safe_load((REPO / "config" / "quick.yaml").read_text(encoding="utf-8"))["sweeps"]["dynamics"]["U"]
    with (xr.open_dataset(clone / "results" / "analysis" / "dynamics.nc") as after,
          xr.open_dataset(quick_workflow / "results" / "analysis" / "dynamics.nc") as before):
        assert after["U"].values.tolist() == sorted([*quick_speeds, NEW_SPEED])
        assert str(after["regime"].sel(U=NEW_SPEED).values) not in ("no run", "failed")
        assert f"U = {NEW_SPEED} m/s: {after['regime'].sel(U=NEW_SPEED).item()}" in result.stdout
        # the batch's old runs, run again with the new one, are the same numbers: the same
        # commands on the same inputs with deterministic numerics
        old = after.sel(U=quick_speeds)
        for name in ("alpha_max", "alpha_min", "mean_alpha", "frequency"):
            np.testing.assert_array_equal(old[name].values, before[name].values, err_msg=name)
        assert before["U"].values.tolist() == quick_speeds  # the shared quick results are left as they were


def test_example_without_quick_results_names_the_command_that_makes_them(tmp_path):
    (tmp_path / "results").mkdir()
    result = run_example(REPO, tmp_path / "results")
    assert result.returncode != 0
    assert "no quick results" in result.stderr and "snakemake --cores 2 --configfile config/quick.yaml" in result.stderr
    assert not (tmp_path / "results" / "examples").exists()  # it stops before writing anything
