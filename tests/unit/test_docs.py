"""The documentation as a reader meets it: every relative link resolves (anchors included), no
tracked file points outside the repository, and the pages keep to their sizes (README at most
150 lines, a docs page at most 400) with no date in a heading."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PAGES = [ROOT / "README.md", ROOT / "CONTRIBUTING.md", *sorted((ROOT / "docs").rglob("*.md"))]
LINK = re.compile(r"\]\(([^)\s]+)\)")
FENCE = re.compile(r"```.*?```", re.S)
ISO_DATE = re.compile(r"\b20\d\d-[01]\d-[0-3]\d\b")


def _slug(heading: str) -> str:
    """The anchor GitHub gives a heading: lower case, punctuation dropped, spaces to hyphens."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def _anchors(page: Path) -> set[str]:
    return {_slug(m.group(1)) for m in re.finditer(r"^#+\s+(.*)$", FENCE.sub("", page.read_text()), re.M)}


def _tracked_text_files() -> list[Path]:
    listed = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    suffixes = {".py", ".md", ".yaml", ".yml", ".smk", ".rst", ".toml", ".txt", ".sh", ".json"}
    return [ROOT / name for name in listed if Path(name).suffix in suffixes or name in ("Snakefile", ".ci/run")]


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_relative_link_resolves_inside_the_repository(page):
    broken = []
    for link in LINK.findall(FENCE.sub("", page.read_text())):
        if re.match(r"[a-z]+:", link):
            continue  # a web address
        path, _, anchor = link.partition("#")
        target = (page.parent / path).resolve() if path else page
        if ROOT not in (target, *target.parents):
            broken.append(f"{link} (outside the repository)")
        elif not target.exists():
            broken.append(f"{link} (no such file)")
        elif anchor and target.suffix == ".md" and anchor not in _anchors(target):
            broken.append(f"{link} (no such heading)")
    assert not broken, f"{page.relative_to(ROOT)}: " + ", ".join(broken)


def test_no_tracked_file_points_outside_the_repository():
    """The model the table is judged against is docs/model.md; nothing names a path a user's clone lacks."""
    hits = [f"{path.relative_to(ROOT)}: {m.group(0)}" for path in _tracked_text_files() if path.name != Path(__file__).name
            for m in re.finditer(r"\.\./shared|/work/|MODEL\.md", path.read_text(errors="replace"))]
    assert not hits, "\n".join(hits)


def test_pages_keep_to_their_sizes_and_no_heading_carries_a_date():
    assert len((ROOT / "README.md").read_text().splitlines()) <= 150
    long = [f"{p.relative_to(ROOT)} ({n} lines)" for p in PAGES if p.parent.name == "docs"
            and (n := len(p.read_text().splitlines())) > 400]
    assert not long, long
    dated = [f"{p.relative_to(ROOT)}: {line}" for p in PAGES for line in p.read_text().splitlines()
             if line.startswith("#") and ISO_DATE.search(line)]
    assert not dated, dated
