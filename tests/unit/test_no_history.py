"""The code speaks of the project, not of its history: no issue number, ISO date or commit
hash in the packages, the workflow, the configs or the README (code, comments, docstrings,
schema descriptions, CLI help, rules). A sentence says what the code does and why; where a
change came from belongs to the version history.

The patterns are tested on strings that must and must not match, so that a pattern too
loose (a hexadecimal constant, a scientific number) or too narrow fails here first.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
#: What the check reads: the folders and the top-level files.
FOLDERS = ("solver", "analysis", "workflow", "config")
FILES = ("Snakefile", "README.md")
#: Text files among them (numba's caches and compiled Python are not read).
SUFFIXES = {".py", ".yaml", ".yml", ".smk", ".rst", ".sh", ".md", ".json", ".toml", ".txt", ".cfg"}

#: "issue 16", "Issue #5", "issues 5 and 8", "issue §4", "the issue's tolerance".
ISSUE = re.compile(r"\bissues?\s*(?:#?\d|§)|\bthe issue's\b", re.IGNORECASE)
#: A calendar date, year 1900-2099, month 01-12, day 01-31.
ISO_DATE = re.compile(r"\b(?:19|20)\d\d-(?:0[1-9]|1[0-2])-(?:0[1-9]|[12]\d|3[01])\b")
#: A commit hash: a word of 7-40 lower-case hex digits with at least one digit and one
#: letter (a run of digits alone is a number, of letters alone a word such as "deadbeef"),
#: not part of a longer word, a decimal number or an exponent. A hash such as 110e324 reads
#: like a number in scientific notation, so such a number is written with its sign (1e+06).
_HEX_WORD = re.compile(r"(?<![\w.+-])[0-9a-f]{7,40}(?![\w])")


def commit_hashes(text: str) -> list[str]:
    """The words of ``text`` that read as a commit hash."""
    return [word for word in _HEX_WORD.findall(text)
            if re.search(r"\d", word) and re.search(r"[a-f]", word)]


def history_marks(text: str) -> list[str]:
    """Every issue number, ISO date and commit hash in ``text``."""
    return ISSUE.findall(text) + ISO_DATE.findall(text) + commit_hashes(text)


@pytest.mark.parametrize("text", [
    "the default (issue 16) takes rk4",
    "Issue #5's machinery",
    "see issues 5 and 8",
    "Issue §4f: to 1e-10",
    "1e-8 (the issue's tolerance)",
    "measured 2026-12-24 on the default",
    "the run at 9762d3a",
    "commit 2c6a519 computed it",
    "(at 110e324)",
    "full hash 4b137dc3f1e2a9b0c8d7e6f5a4b3c2d1e0f9a8b7",
])
def test_the_patterns_find_a_history_mark(text):
    assert history_marks(text), text


@pytest.mark.parametrize("text", [
    "a known issue of the lattice",
    "maximum: 1000000",
    "maximum: 9223372036854775807",
    "x_ea: 0.08572188",
    "rho: 0.810086489",
    "lift_slope: 6.283185307179586",
    "minimum: -1.5707963267948966",
    "a tolerance of 1e-10 and a size of 1e+06",
    "the word deadbeef and facade",
    "canonical(1.23456789012345)",
    "U = 15.700000000000001 m/s",
    "a 64-digit sha256 " + "ab12" * 16,
    "an identifier run_1a2b3c4d",
    "the interval 2026-13-40 is no date",
])
def test_the_patterns_pass_what_is_no_history_mark(text):
    assert not history_marks(text), history_marks(text)


def _checked_files() -> list[Path]:
    files = [REPO / name for name in FILES if (REPO / name).is_file()]
    for folder in FOLDERS:
        files += sorted(path for path in (REPO / folder).rglob("*")
                        if path.is_file() and path.suffix in SUFFIXES and "__pycache__" not in path.parts)
    return files


def test_the_checked_files_are_found():
    names = {path.relative_to(REPO).as_posix() for path in _checked_files()}
    assert {"Snakefile", "solver/config.schema.yaml", "solver/coupled.py", "workflow/rules/common.smk",
            "config/workflow.yaml"} <= names


def test_no_issue_number_date_or_commit_hash_in_the_code_configs_or_readme():
    found = []
    for path in _checked_files():
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
            marks = history_marks(line)
            if marks:
                found.append(f"{path.relative_to(REPO)}:{number}: {', '.join(marks)}: {line.strip()[:120]}")
    assert not found, ("history marks (say what the code does and why, in the present tense):\n"
                       + "\n".join(found))
