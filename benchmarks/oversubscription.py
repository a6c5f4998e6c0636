"""Two jobs on two cores: one numba thread each against two each.

The workflow runs one job per core (``snakemake --cores 2``, every rule ``threads: 1``). A
job whose kernels run on two numba threads then shares its cores with the other job's two:
four busy threads on two cores. This script starts two identical UVLM runs side by side
(``python -m solver simulate --threads T``), for T = 1 and T = 2 alternately, and prints the
wall time of each pair and the median per setting. The ratio is what a sweep's jobs gain or
lose by ``--threads`` (`python -m analysis --threads`, default 1).

Usage::

    python benchmarks/oversubscription.py [--t-end 5] [--repeats 3]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

U = 24.0


def pair(threads: int, t_end: float, folder: Path) -> float:
    """Wall seconds of two runs started together, each with ``threads`` numba threads."""
    command = [sys.executable, "-m", "solver", "simulate", "--quiet", "--aero", "uvlm", "--set", f"U={U}",
               "--t-end", str(t_end), "--threads", str(threads)]
    start = time.perf_counter()
    jobs = [subprocess.Popen([*command, "--out", str(folder / f"run{i}_{threads}.nc")]) for i in range(2)]
    codes = [job.wait() for job in jobs]
    wall = time.perf_counter() - start
    if any(codes):
        raise SystemExit(f"a run failed (exit codes {codes})")
    return wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--t-end", type=float, default=5.0, help="simulated seconds of each run (default 5)")
    parser.add_argument("--repeats", type=int, default=3, help="pairs per setting, alternated (default 3)")
    args = parser.parse_args()
    walls: dict[int, list[float]] = {1: [], 2: []}
    with tempfile.TemporaryDirectory() as tmp:
        pair(1, 0.05, Path(tmp))  # load the numba cache before timing
        for _ in range(args.repeats):
            for threads in (1, 2):
                walls[threads].append(pair(threads, args.t_end, Path(tmp)))
                print(f"threads {threads}: pair of {args.t_end:g} s runs at {U:g} m/s in {walls[threads][-1]:.2f} s",
                      flush=True)
    one, two = statistics.median(walls[1]), statistics.median(walls[2])
    print(f"median: 1 thread each {one:.2f} s, 2 threads each {two:.2f} s; ratio 2/1 = {two / one:.2f}")


if __name__ == "__main__":
    main()
