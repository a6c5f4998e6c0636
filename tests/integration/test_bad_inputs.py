"""Bad input on every entry point: ``python -m solver``, ``python -m analysis`` and
``snakemake --config``.

Each case is refused before any work with a message that names the key, option or file
and what is valid, a non-zero exit code (2 for the command lines' usage errors), no Python
traceback, and no output file. Most cases call the command line's ``main`` in this
process (the same parser and runner as ``python -m``, without 1-2 s of imports per case);
the cases marked ``subprocess`` and the Snakemake ones run as real processes.

The module writes the table of every case and the message it printed to docs/errors.md
(sorted, relative paths, no timings, so a rerun leaves git clean). Regenerate it with

    pytest tests/integration/test_bad_inputs.py
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import os
import shlex
import subprocess
import sys
import traceback
from dataclasses import dataclass
from pathlib import Path

import pytest

from analysis.cli import main as analysis_main
from solver.__main__ import main as solver_main

from .workflow_run import ENVIRONMENT, QUICK, REPO, copy_repository

DOC = REPO / "docs" / "errors.md"


@dataclass(frozen=True)
class Case:
    entry: str  # "solver", "analysis" or "snakemake"
    arguments: str  # shell-quoted, as typed after `python -m solver` / `python -m analysis` / `snakemake -n`
    words: tuple[str, ...]  # must all appear in the message
    out: str | None = "out.nc"  # an output the command would write: must not exist afterwards
    subprocess: bool = False

    @property
    def command(self) -> str:
        if self.entry == "snakemake":
            return f"snakemake -n --configfile config/quick.yaml {self.arguments}"
        return f"python -m {self.entry} {self.arguments}"


S, A = "solver", "analysis"
#: Files the cases read (made by the `workdir` fixture):
#: strip.nc, strip.npz  a 0.3 s strip-model run and its checkpoint (python -m solver simulate)
#: uvlm.nc              a 0.02 s UVLM run at the same speed
#: polar.nc             a steady UVLM polar (python -m solver polar), prescribed.nc a prescribed-motion run
#: truncated.nc, truncated.npz  the first part of strip.nc and strip.npz (an interrupted copy)
#: text.nc              a text file; folder/ a folder; file.txt a plain file; bad.yaml YAML with a syntax error
CASES: dict[str, Case] = {
    # ------------------------------------------------------------------ python -m solver
    "solver: a config value of the wrong type": Case(
        S, "simulate --aero strip --set U=fast --out out.nc", ("'U'", "'fast' is not a number", "(0, 100] m s-1"),
        subprocess=True),
    "solver: a config value out of range": Case(
        S, "simulate --aero strip --set k_alpha2=-1 --out out.nc", ("'k_alpha2'", "out of range", "[0, 1e+12]")),
    "solver: an unknown config key": Case(
        S, "simulate --aero strip --set damping=0.1 --out out.nc", ("unknown config key 'damping'", "valid keys")),
    "solver: an end time that is not finite": Case(
        S, "simulate --aero strip --t-end nan --out out.nc", ("'t_end'", "not finite", "(0, 100000] s")),
    "solver: a missing config file": Case(
        S, "simulate --config missing.yaml --out out.nc", ("'missing.yaml'", "does not exist")),
    "solver: a folder as the config file": Case(
        S, "simulate --config folder --out out.nc", ("'folder'", "is a folder", "a YAML file")),
    "solver: a config file that is not YAML": Case(
        S, "simulate --config bad.yaml --out out.nc", ("'bad.yaml'", "is not valid YAML")),
    "solver: an output below a plain file": Case(
        S, "simulate --aero strip --t-end 0.1 --out file.txt/run.nc", ("--out", "'file.txt' is a file, not a folder"),
        out="file.txt/run.nc", subprocess=True),
    "solver: an output that is a folder": Case(
        S, "simulate --aero strip --t-end 0.1 --out folder", ("--out", "'folder' is a folder"), out=None),
    "solver: a checkpoint path below a plain file": Case(
        S, "simulate --aero strip --t-end 0.1 --checkpoint file.txt/c.npz --out out.nc",
        ("--checkpoint", "'file.txt' is a file, not a folder")),
    "solver: zero threads": Case(S, "simulate --aero strip --threads 0 --out out.nc", ("--threads", ">= 1")),
    "solver: an unknown aerodynamic model": Case(
        S, "simulate --aero vortex --out out.nc", ("--aero", "invalid choice: 'vortex'", "'strip', 'uvlm', 'none'")),
    "solver: a run file given as the checkpoint": Case(
        S, "simulate --resume strip.nc --out out.nc", ("'strip.nc'", "is not a run checkpoint")),
    "solver: a truncated checkpoint": Case(
        S, "simulate --resume truncated.npz --out out.nc", ("'truncated.npz'", "is not a run checkpoint")),
    "solver: a strip-model checkpoint resumed as UVLM": Case(
        S, "simulate --resume strip.npz --aero uvlm --out out.nc", ("--aero uvlm", "aero = strip")),
    "solver: a polar with a zero angle step": Case(
        S, "polar --aspect-ratio 4 --alpha 0:8:0 --out out.nc", ("--alpha", "STEP > 0")),
    "solver: a polar past 90 degrees": Case(
        S, "polar --aspect-ratio 4 --alpha 95 --out out.nc", ("--alpha", "(-90, 90) degrees", "'95'")),
    "solver: a negative reduced frequency": Case(
        S, "prescribed --aspect-ratio 4 --reduced-frequency -0.1 --out out.nc", ("--reduced-frequency", ">= 0")),
    "solver: a negative divergence speed": Case(
        S, "calibrate --divergence-speed -5", ("--divergence-speed", "(0, 100] m/s"), out=None),
    "solver: a static point with a nose-down pitch": Case(
        S, "calibrate --divergence-speed 19 --static-point 32 -0.157 0.032",
        ("--static-point", "alpha", "(0, pi/2) rad", "-0.157"), out=None),
    "solver: a batch without its manifest": Case(
        S, "simulate-batch --manifest missing.yaml --out-dir batch",
        ("run manifest", "'missing.yaml'", "does not exist"), out="batch"),
    "solver: a polar given to mirror": Case(
        S, "mirror --run polar.nc --out out.nc", ("--run", "'polar.nc'", "a steady UVLM polar", "a coupled-wing run")),
    "solver: a missing run to mirror": Case(
        S, "mirror --run missing.nc --out out.nc", ("--run", "'missing.nc'", "does not exist")),
    # ------------------------------------------------------------------ python -m analysis
    "analysis: a missing run file": Case(
        A, "classify missing.nc --json out.json", ("'missing.nc'", "does not exist", "a coupled-wing run"), out="out.json"),
    "analysis: a truncated netCDF file": Case(
        A, "classify truncated.nc --json out.json", ("truncated.nc", "cannot be read", "cut short"),
        out="out.json", subprocess=True),
    "analysis: a file that is not netCDF": Case(
        A, "poincare text.nc --out out.nc", ("text.nc", "cannot be read", "not a netCDF file")),
    "analysis: a folder as the run file": Case(
        A, "spectrum folder --out out.nc", ("folder", "is a folder, not a file")),
    "analysis: a polar given as a run": Case(
        A, "classify polar.nc --json out.json", ("polar.nc", "a steady UVLM polar", "not a coupled-wing run"),
        out="out.json"),
    "analysis: a prescribed-motion run given as a coupled run": Case(
        A, "spectrum prescribed.nc --out out.nc",
        ("prescribed.nc", "a prescribed-motion UVLM run", "not a coupled-wing run", "h_dot")),
    "analysis: a truncated run among good ones": Case(
        A, "summarise --runs strip.nc truncated.nc --out out.nc", ("truncated.nc", "cannot be read")),
    "analysis: twin runs of two aerodynamic models": Case(
        A, "separation strip.nc uvlm.nc --out out.nc", ("uvlm.nc", "aero_model 'uvlm'", "valid here: aero_model 'strip'")),
    "analysis: a negative transient": Case(
        A, "poincare strip.nc --set transient=-1 --out out.nc", ("'transient'", "[0, 100000] s")),
    "analysis: an unknown analysis setting": Case(
        A, "poincare strip.nc --set cut=5 --out out.nc", ("unknown analysis setting 'cut'", "'transient'")),
    "analysis: a setting of the wrong type": Case(
        A, "classify strip.nc --set k_max=many --json out.json", ("'k_max'", "an integer", "'many'"), out="out.json"),
    "analysis: an output below a plain file": Case(
        A, "poincare strip.nc --out file.txt/section.nc", ("--out", "'file.txt' is a file, not a folder"),
        out="file.txt/section.nc", subprocess=True),
    "analysis: a run given as the polar of Fig. 4": Case(
        A, "figure polar --polar strip.nc --out out.png", ("strip.nc", "a coupled-wing run", "not a steady UVLM polar"),
        out="out.png"),
    "analysis: a coupled run given as the heave run of Fig. 5": Case(
        A, "figure heave --runs strip.nc --out out.png", ("strip.nc", "not a prescribed-motion UVLM run"), out="out.png"),
    "analysis: a run given as a sweep summary": Case(
        A, "figure bifurcation --bifurcation strip.nc --out out.png", ("strip.nc", "not a sweep summary", "regime"),
        out="out.png"),
    "analysis: a strip-model checkpoint for the UVLM wake figure": Case(
        A, "figure wake --states strip.npz --out out.png", ("'strip.npz'", "aero = strip", "aero = uvlm"),
        out="out.png"),
    "analysis: a run given as a basin map": Case(
        A, "basins-table --basins strip.nc --csv out.csv --md out.md", ("strip.nc", "not a basin map"), out="out.md"),
    "analysis: a run given as a Benettin exponent": Case(
        A, "lyapunov-table --benettin strip.nc --out out.nc", ("strip.nc", "not a Benettin exponent")),
    "analysis: zero renormalisations": Case(
        A, "lyapunov --model lorenz --n 0", ("--n", ">= --segments (10)", "got 0"), out=None),
    "analysis: a negative speed": Case(
        A, "equilibria --aero strip --speeds -5 --no-stability --out out.nc", ("speeds", "> 0 m/s")),
    "analysis: an unknown wing parameter": Case(
        A, "stability --aero strip --U 22 --param damping=3 --json out.json", ("unknown config key 'damping'",),
        out="out.json"),
    "analysis: a speed that is not a number": Case(
        A, "stability --aero strip --U fast", ("--U", "invalid float value: 'fast'"), out=None),
    "analysis: an empty period-doubling bracket": Case(
        A, "floquet --system wing --aero strip --U 24 --pd 22 21 --json out.json", ("--pd", "LOW < HIGH"),
        out="out.json"),
    # ------------------------------------------------------------------ snakemake --config
    "snakemake: an unknown key": Case(
        "snakemake", "--config damping=0.1", ("unknown config key 'damping'", "valid keys"), out="results"),
    "snakemake: a nested value out of range": Case(
        "snakemake", "--config 'batching={runs_per_job: 0}'", ("'batching.runs_per_job'", "an integer in [1, 10000]"),
        out="results"),
    "snakemake: a value of the wrong type": Case(
        "snakemake", "--config t_end=long", ("'t_end'", "'long' is not a number", "(0, 100000] s"), out="results"),
}


@dataclass(frozen=True)
class Outcome:
    code: int | None
    output: str  # stderr (and stdout) as printed
    message: str  # the line that says what is wrong
    wrote_output: bool = False  # the case's `out` exists afterwards

    @property
    def traceback(self) -> bool:
        return "Traceback (most recent call last)" in self.output


def _message(output: str, entry: str) -> str:
    lines = [line.strip() for line in output.splitlines() if line.strip()]
    if entry == "snakemake":
        # Snakemake prints "ConfigError in file ".../common.smk", line N:", the message, then
        # the location of the check: the message is the line after the header.
        header = next((i for i, line in enumerate(lines) if line.startswith("ConfigError")), None)
        return lines[header + 1] if header is not None and header + 1 < len(lines) else (lines or [""])[-1]
    errors = [line for line in lines if "error:" in line]
    return (errors or lines or [""])[-1]


def _in_process(case: Case) -> Outcome:
    main = solver_main if case.entry == S else analysis_main
    stream = io.StringIO()
    with contextlib.redirect_stderr(stream), contextlib.redirect_stdout(stream):
        try:
            code = main(shlex.split(case.arguments))
        except SystemExit as stop:  # argparse's usage errors
            code = stop.code
        except Exception:  # what would reach the user as a traceback
            code = None
            stream.write(traceback.format_exc())
    output = stream.getvalue()
    return Outcome(code, output, _message(output, case.entry))


def _subprocess(case: Case, cwd: Path) -> Outcome:
    if case.entry == "snakemake":
        argv = [sys.executable, "-m", "snakemake", "-n", *QUICK, *shlex.split(case.arguments)]
    else:
        argv = [sys.executable, "-m", case.entry, *shlex.split(case.arguments)]
    result = subprocess.run(argv, cwd=cwd, capture_output=True, text=True, timeout=180, env=ENVIRONMENT)
    output = result.stderr + result.stdout
    return Outcome(result.returncode, output, _message(output, case.entry))


def _make_inputs(folder: Path) -> None:
    """The files the cases read; real outputs of the solver, made in this process."""
    quick = ["--quiet", "--set", "U=24"]
    assert solver_main(["simulate", "--aero", "strip", "--t-end", "0.3", *quick, "--checkpoint", "strip.npz",
                        "--out", "strip.nc"]) == 0
    assert solver_main(["simulate", "--aero", "uvlm", "--t-end", "0.02", *quick, "--out", "uvlm.nc"]) == 0
    wing = ["--aspect-ratio", "4", "--n-chord", "2", "--n-span", "4"]
    assert solver_main(["polar", *wing, "--alpha", "0,2", "--out", "polar.nc"]) == 0
    assert solver_main(["prescribed", *wing, "--alpha", "2", "--U", "10", "--t-end", "0.2", "--quiet",
                        "--out", "prescribed.nc"]) == 0
    for name in ("strip.nc", "strip.npz"):
        data = (folder / name).read_bytes()
        (folder / f"truncated{Path(name).suffix}").write_bytes(data[: len(data) // 3])
    (folder / "text.nc").write_text("time,h\n0,0\n", encoding="utf-8")
    (folder / "folder").mkdir()
    (folder / "file.txt").write_text("a plain file\n", encoding="utf-8")
    (folder / "bad.yaml").write_text("U: [24,\n", encoding="utf-8")


def _table(cases: dict[str, Case], outcomes: dict[str, Outcome]) -> str:
    def cell(text: str) -> str:
        return text.replace("|", "\\|")

    lines = [
        "# Bad input: what each entry point says",
        "",
        "Generated by `pytest tests/integration/test_bad_inputs.py` (rerun it to regenerate this file;",
        "do not edit by hand). Each command is refused before any work, with a non-zero exit code",
        "(2: a usage error of `python -m solver` / `python -m analysis`; Snakemake exits 1), no",
        "Python traceback and no output file. The message is the line that says what is wrong:",
        "argparse prints the usage above it, Snakemake a `ConfigError in file ...` header above it",
        "and the location of the check below it.",
        "",
        "The files named: `strip.nc` and `strip.npz` a strip-model run and its checkpoint,",
        "`uvlm.nc` a UVLM run, `polar.nc` a steady polar, `prescribed.nc` a prescribed-motion UVLM",
        "run, `truncated.nc` / `truncated.npz` the first third of `strip.nc` / `strip.npz`, `text.nc` a",
        "text file, `folder` a folder, `file.txt` a plain file, `bad.yaml` a YAML syntax error.",
        "Snakemake runs in a copy of the repository.",
        "",
        "Snakemake itself refuses one-letter `--config` keys (`--config U=24`: \"Config entry must",
        "start with a valid identifier\", with its own traceback); set `U` in a `--configfile`.",
        "",
        "| case | command | exit | message |",
        "|---|---|---|---|",
    ]
    for name in sorted(cases):
        case, outcome = cases[name], outcomes[name]
        lines.append(f"| {cell(name)} | `{cell(case.command)}` | {outcome.code} | {cell(outcome.message)} |")
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def repository(tmp_path_factory) -> Path:
    """A copy of the repository without results, where the Snakemake cases run."""
    return copy_repository(tmp_path_factory.mktemp("bad-config") / "repo")


@pytest.fixture(scope="module")
def outcomes(tmp_path_factory, repository) -> dict[str, Outcome]:
    """Every case's outcome (all cases run together, so that docs/errors.md is whole)."""
    folder = tmp_path_factory.mktemp("bad-inputs")
    here = Path.cwd()
    os.chdir(folder)  # relative paths in the commands and the messages
    try:
        _make_inputs(folder)
        results = {}
        for name, case in CASES.items():
            if case.entry == "snakemake":
                results[name] = _subprocess(case, repository)
            elif case.subprocess:
                results[name] = _subprocess(case, folder)
            else:
                results[name] = _in_process(case)
    finally:
        os.chdir(here)
    for name, case in CASES.items():
        base = repository if case.entry == "snakemake" else folder
        if case.out is not None and (base / case.out).exists():
            results[name] = dataclasses.replace(results[name], wrote_output=True)
    text = _table(CASES, results)
    if not DOC.is_file() or DOC.read_text(encoding="utf-8") != text:
        DOC.write_text(text, encoding="utf-8")
    return results


def test_a_nested_config_value_is_read_with_its_type(repository):
    """`--config 'batching={runs_per_job: 3}'`: Snakemake hands the nested 3 over as the string
    '3' (YAML BaseLoader); the workflow reads it typed, so the dry run is accepted."""
    result = subprocess.run([sys.executable, "-m", "snakemake", "-n", *QUICK, "--config", "batching={runs_per_job: 3}"],
                            cwd=repository, capture_output=True, text=True, timeout=180, env=ENVIRONMENT)
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-3000:]
    assert "ConfigError" not in result.stdout + result.stderr


def test_there_are_at_least_twenty_cases_on_each_kind_of_entry_point():
    assert len(CASES) >= 20
    assert {case.entry for case in CASES.values()} == {S, A, "snakemake"}
    assert any(case.subprocess for case in CASES.values() if case.entry == S)
    assert any(case.subprocess for case in CASES.values() if case.entry == A)


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_input_is_refused_naming_what_is_valid(outcomes, name):
    case, outcome = CASES[name], outcomes[name]
    assert not outcome.traceback, outcome.output
    assert outcome.code not in (0, None), outcome.output
    if case.entry != "snakemake":
        assert outcome.code == 2, outcome.output  # the command lines' usage error
    for word in case.words:
        assert word in outcome.message, f"{word!r} not in {outcome.message!r}\n{outcome.output}"
    assert not outcome.wrote_output, f"{case.out} was written"
