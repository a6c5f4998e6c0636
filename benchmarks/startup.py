"""Where a ``python -m solver simulate`` process spends its time before its first step.

Each repetition starts a fresh Python process (``--child``) that does what
``python -m solver simulate --config FILE`` does, in the same order, with a clock between
the stages: the imports of numpy, numba, scipy, xarray (with pandas), netCDF4 and jsonschema,
the rest of the ``solver`` package, the command modules that build the parser, reading and
validating the run configuration, setting up the model with its first time step (lattice,
influence matrix and its LU factors, the numba kernels' cache loads), and writing the run
file. The model set-up and the write are then repeated in the same process: the difference is
what only the first run of a process pays. Numba cache loads are timed by wrapping
``numba.core.caching.Cache.load_overload`` (index read and code loading), one entry per
compiled entry point loaded. The parent also times the whole command, a bare
``python -c pass`` and the interpreter's exit (a process importing what ``simulate`` imports,
ending normally against ending with ``os._exit``), and prints medians over the repetitions
(wall and CPU seconds; CPU is the steadier on a shared machine). Each child runs twice, once
registering every command's parser and once only the command it runs, which is what
``python -m solver`` does: the before and after of that cut.

Usage::

    python benchmarks/startup.py                 # UVLM, 5 repetitions
    python benchmarks/startup.py --aero strip --repeats 7

The numba cache must be warm (any earlier run of the solver from this checkout), otherwise
the first repetition compiles and the median hides it only with three or more repetitions.
"""

from __future__ import annotations

import argparse
import json
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def child(config_file: Path, t_end: float, folder: Path, every_command: bool) -> dict:
    """One process's stages (wall and CPU s, in order) and its numba cache loads. The imports
    are made here, one stage at a time, because their cost is what this measures.
    ``every_command``: register every command's parser, as ``python -m solver`` did before it
    registered only the command it runs (the comparison)."""
    marks: list[tuple[str, float, float]] = []
    clock = [time.perf_counter(), time.process_time()]

    def mark(label: str) -> None:
        now = [time.perf_counter(), time.process_time()]
        marks.append((label, now[0] - clock[0], now[1] - clock[1]))
        clock[:] = now

    import numpy  # noqa: F401

    mark("import numpy")
    import numba
    from numba.core import caching

    mark("import numba")
    loads: list[tuple[str, float, float, bool]] = []
    original_load = caching.Cache.load_overload

    def timed_load(self, sig, target_context):
        start = time.perf_counter(), time.process_time()
        result = original_load(self, sig, target_context)
        loads.append((self._py_func.__name__, time.perf_counter() - start[0], time.process_time() - start[1],
                      result is not None))
        return result

    caching.Cache.load_overload = timed_load
    numba.set_num_threads(1)  # as `simulate --threads 1`, the default
    import scipy.linalg  # noqa: F401
    import scipy.special  # noqa: F401

    mark("import scipy.linalg, scipy.special")
    import xarray  # noqa: F401

    mark("import xarray (pandas)")
    import netCDF4  # noqa: F401

    mark("import netCDF4")
    import jsonschema  # noqa: F401

    mark("import jsonschema")
    import solver
    from solver.cli.main import build_parser

    argv = ["simulate", "--quiet", "--config", str(config_file), "--t-end", repr(t_end), "--out", str(folder / "run.nc")]
    mark("import solver (its own modules, the rest)")
    parser = build_parser(None if every_command else argv)
    mark("command modules (build the parser)")
    import dask.array  # noqa: F401
    import distributed  # noqa: F401

    mark("import dask.array, distributed (xarray's)")
    from solver.cli.simulate import _run_settings
    from solver.coupled import simulate, write_run

    args = parser.parse_args(argv)
    mark("parse the command line")
    settings = _run_settings(args)
    mark("read and validate the run configuration")
    loads_before = len(loads)
    ds = simulate(**settings, progress=False, command=None)
    mark("model set-up and first step")
    write_run(ds, folder / "run.nc")
    mark("write the run file")
    first_loads = loads[loads_before:]
    _run_settings(parser.parse_args(argv))
    mark("again: read and validate the run configuration")
    ds = simulate(**settings, progress=False, command=None)
    mark("again: model set-up and first step")
    write_run(ds, folder / "run2.nc")
    mark("again: write the run file")
    dispatchers = {name: value for module in (solver.kernels, solver.loads, solver.uvlm, solver.gust)
                   for name, value in vars(module).items() if isinstance(value, numba.core.registry.CPUDispatcher)}
    return {"marks": marks, "loads": loads, "first_run_loads": len(first_loads),
            "cached_dispatchers": sorted(name for name, d in dispatchers.items() if d._cache.__class__.__name__
                                         != "NullCache"),
            "called_dispatchers": sorted(name for name, d in dispatchers.items() if d.signatures)}


def timed(command: list[str]) -> tuple[float, float]:
    """(wall s, CPU s) of a command run to its end from the checkout's root."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(command, cwd=ROOT, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    seconds = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return seconds, (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--aero", choices=("uvlm", "strip"), default="uvlm", help="aerodynamic model of the run")
    parser.add_argument("--repeats", type=int, default=5, help="fresh processes per measurement (median)")
    parser.add_argument("--child", nargs=2, metavar=("CONFIG", "T_END"), help=argparse.SUPPRESS)
    parser.add_argument("--every-command", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.repeats < 1:
        parser.error(f"--repeats must be >= 1; got {args.repeats}")
    if args.child:
        sys.path.insert(0, str(ROOT))  # this checkout's solver, as `python -m solver` from its root
        with tempfile.TemporaryDirectory() as folder:
            print(json.dumps(child(Path(args.child[0]), float(args.child[1]), Path(folder), args.every_command)))
        return

    stages: dict[bool, dict[str, list[tuple[float, float]]]] = {True: {}, False: {}}
    loads: list[tuple[float, int]] = []
    bare, whole, exits = [], [], []
    result: dict = {}
    with tempfile.TemporaryDirectory() as folder:
        config_file = Path(folder) / "run.yaml"
        # written by another process, so that the child's first validation is the one it times
        t_end = subprocess.run(
            [sys.executable, "-c", "import sys; sys.path.insert(0, '.'); from solver.parameters import RunConfig; "
             f"c = RunConfig.from_mapping({{'aero': '{args.aero}'}}); c.dump('{config_file}'); "
             "print(repr(c.parameters.time_step(c.U)))"],
            cwd=ROOT, check=True, capture_output=True, text=True).stdout.strip()
        command = [sys.executable, "-m", "solver", "simulate", "--quiet", "--config", str(config_file), "--t-end",
                   t_end, "--out", str(Path(folder) / "whole.nc")]
        # the interpreter's exit: a process that imports what `simulate` does, ending normally
        # against one that ends with os._exit (no module teardown)
        imports = "import sys; sys.path.insert(0, '.'); import os, solver, dask.array, distributed, netCDF4"
        for _ in range(args.repeats):  # alternated, so that the machine's load drifts into all alike
            bare.append(timed([sys.executable, "-c", "pass"]))
            whole.append(timed(command))
            exits.append(tuple(a - b for a, b in zip(timed([sys.executable, "-c", imports]),
                                                     timed([sys.executable, "-c", imports + "; os._exit(0)"]))))
            for every_command in (True, False):
                out = subprocess.run([sys.executable, __file__, "--child", str(config_file), t_end]
                                     + ["--every-command"] * every_command,
                                     cwd=ROOT, check=True, capture_output=True, text=True).stdout
                result = json.loads(out)
                for label, seconds, cpu in result["marks"]:
                    stages[every_command].setdefault(label, []).append((seconds, cpu))
            hits = [(seconds, cpu) for _, seconds, cpu, hit in result["loads"] if hit]
            loads.append((sum(s for s, _ in hits), sum(c for _, c in hits), len(hits)))

    def medians(samples: list[tuple[float, float]]) -> tuple[float, float]:
        return tuple(statistics.median(column) for column in zip(*samples))

    def row(label: str, samples: list[tuple[float, float]]) -> None:
        print(f"  {label:52s} {medians(samples)[0]:7.3f} {medians(samples)[1]:7.3f}")

    after = stages[False]
    first = [label for label in after if not label.startswith("again")]
    print(f"python -m solver simulate ({args.aero}, one step): medians of {args.repeats} fresh processes")
    print(f"  {'stage':52s} {'wall s':>7s} {'CPU s':>7s}")
    row("python -c pass (interpreter start)", bare)
    for label in first:
        row(label, after[label])
    totals = {mode: [tuple(map(sum, zip(*column))) for column in zip(*(stages[mode][label] for label in first))]
              for mode in stages}
    row("sum of the stages above", totals[False])
    for label in after:
        if label.startswith("again"):
            row(label, after[label])
    row("interpreter exit (normal exit less os._exit)", exits)
    row("whole command (python -m solver simulate, one step)", whole)
    print(f"  numba cache loads: {statistics.median(s for s, _, _ in loads):.3f} s wall, "
          f"{statistics.median(c for _, c, _ in loads):.3f} s CPU for {statistics.median(n for _, _, n in loads):.0f} "
          f"entry points ({result['first_run_loads']} during the first step)")
    label = "command modules (build the parser)"
    print("every command's parser registered (before) against the run's command only (after), CPU s: "
          f"parser {medians(stages[True][label])[1]:.3f} -> {medians(after[label])[1]:.3f}; "
          f"sum of the stages {medians(totals[True])[1]:.3f} -> {medians(totals[False])[1]:.3f}")
    print(f"numba dispatchers with cache=True: {len(result['cached_dispatchers'])}; called by this run: "
          f"{len(result['called_dispatchers'])} ({', '.join(result['called_dispatchers'])})")
    per_kernel: dict[str, float] = {}
    for name, _, cpu, hit in result["loads"]:
        if hit:
            per_kernel[name] = per_kernel.get(name, 0.0) + cpu
    print("cache loads of the last process (CPU s): " + ", ".join(f"{name} {s:.3f}" for name, s in per_kernel.items()))


if __name__ == "__main__":
    main()
