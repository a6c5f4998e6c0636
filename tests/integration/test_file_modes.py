"""Files the project writes are as readable as the user's umask says.

Every output goes through ``solver.io.atomic_path`` (temporary file beside the target, then a
rename). Its temporary file is created as ``open()`` creates one, so the result has the mode
a plain ``open()`` gives: ``0o666 & ~umask``, not ``tempfile.mkstemp``'s private ``0o600``.
Checked here on the commands' real outputs under two masks: 022 (the result must be
``0o644``, readable by collaborators) and 077 (``0o600``: the umask is followed, no mode is
fixed).
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from analysis.cli import main as analysis_main
from analysis.paper.table import Row, write_table
from solver.__main__ import main as solver_main

REPO = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("umask", [0o022, 0o077], indirect=True, ids=["umask022", "umask077"])
def test_run_files_aggregates_figures_and_tables_follow_the_umask(umask, plain_open_mode, tmp_path):
    out = tmp_path / "results"
    # A run file and its checkpoint from a fresh process (it inherits the umask set here),
    # as a workflow job makes them; the cheap strip model, 0.5 s of simulated time.
    done = subprocess.run([sys.executable, "-m", "solver", "simulate", "--aero", "strip", "--quiet",
                           "--t-end", "0.5", "--set", "U=16", "--checkpoint", str(out / "runs" / "U16.npz"),
                           "--out", str(out / "runs" / "U16.nc")],
                          capture_output=True, text=True, cwd=REPO, timeout=300)
    assert done.returncode == 0, done.stderr
    # the other outputs in this process (same writers, without paying a start-up each)
    assert solver_main(["simulate", "--aero", "strip", "--quiet", "--t-end", "0.5", "--set", "U=18",
                        "--out", str(out / "runs" / "U18.nc")]) == 0
    runs = [str(out / "runs" / "U16.nc"), str(out / "runs" / "U18.nc")]
    assert analysis_main(["summarise", "--runs", *runs, "--out", str(out / "analysis" / "summary.nc")]) == 0
    assert analysis_main(["figure", "time_histories", "--runs", *runs, "--out", str(out / "figures" / "th.png")]) == 0
    assert analysis_main(["classify", runs[0], "--json", str(out / "analysis" / "U16.json")]) == 0
    assert analysis_main(["floquet", "--system", "vdp", "--p", "0.2", "--json", str(out / "analysis" / "vdp.json")]) == 0
    write_table([Row("R0", "a check", "1", "1", "1", "0", "")], out / "table.csv", out / "table.md")

    written = {p.relative_to(out).as_posix(): p.stat().st_mode & 0o777 for p in out.rglob("*") if p.is_file()}
    assert set(written) == {"runs/U16.nc", "runs/U16.npz", "runs/U18.nc", "analysis/summary.nc",
                            "figures/th.png", "figures/th.pdf", "analysis/U16.json", "analysis/vdp.json",
                            "table.csv", "table.md"}, "a file is missing, or a temporary .part file was left"
    wrong = {name: oct(mode) for name, mode in written.items() if mode != plain_open_mode}
    assert not wrong, f"under umask {umask:03o} a plain open() gives {plain_open_mode:o}; these differ: {wrong}"
