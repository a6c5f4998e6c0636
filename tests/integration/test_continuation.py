"""The `continuation` target (workflow/rules/continuation.smk): a dry run plans one job per
(parameter, model, kind) of the config's `continuation` section, a figure per parameter, the
points file, and per model the large and small LCOs' branches, the static branches and the
bifurcation diagram, none of the default DAG's jobs (with `diagram_sweep` false); a bad
parameter is refused before any job; `snakemake --lint` passes."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from .test_workflow import planned_jobs
from .workflow_run import REPO, copy_repository, snakemake


@pytest.fixture(scope="module")
def bare(tmp_path_factory) -> Path:
    return copy_repository(tmp_path_factory.mktemp("continuation") / "repo")


def test_the_continuation_target_plans_a_job_per_curve_and_nothing_else(bare, tmp_path):
    section = yaml.safe_load((REPO / "config" / "workflow.yaml").read_text(encoding="utf-8"))["continuation"]
    section["models"] = ["strip", "uvlm"]
    section["diagram_sweep"] = False  # true: the UVLM diagram would take the default target's sweep
    extra = tmp_path / "both.yaml"
    extra.write_text(yaml.safe_dump({"continuation": section}), encoding="utf-8")
    jobs = planned_jobs(snakemake(bare, "-n", "continuation", "--configfile", "config/config.yaml",
                                  "config/workflow.yaml", str(extra)).stdout)
    parameters, models = len(section["parameters"]), 2
    curves_per_model = len([k for k in section["kinds"] if k != "doubling"])
    assert jobs == {"curve": parameters * models * curves_per_model, "curve_doubling": parameters * models,
                    "curve_figure": parameters, "curve_points": 1, "large_lco_branch": models,
                    "large_lco_symmetric_branch": 1, "continuation": 1,
                    "small_lco_branch": models, "diagram_equilibria": models, "bifurcation_diagram": models}


def test_a_bad_continuation_parameter_is_refused_before_any_job(bare, tmp_path):
    extra = tmp_path / "bad.yaml"
    extra.write_text("continuation:\n  parameters:\n    U: [20.0, 21.0]\n", encoding="utf-8")
    result = snakemake(bare, "-n", "continuation", "--configfile", "config/config.yaml", "config/workflow.yaml",
                       str(extra), check=False, timeout=120)
    output = result.stdout + result.stderr
    assert result.returncode != 0 and "continuation.parameters" in output, output[-3000:]
    assert "Job stats" not in output


def test_the_workflow_passes_snakemake_lint(bare):
    snakemake(bare, "--lint")
