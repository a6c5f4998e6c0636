"""The reproduction table as files: its rows, written as CSV and Markdown and read back.

:class:`Row` is one result of the paper against ours; :func:`write_table` writes the rows (and,
beside them, other readings' rows read back by :func:`read_table`, each matched to the same
result by :func:`matching_row`).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Sequence

from solver.io import atomic_path, write_text

__all__ = ["TABLE_MARKERS", "VERDICTS", "Row", "matching_row", "paste_table", "read_table", "write_table"]

#: The words a verdict starts with (:mod:`analysis.paper.reproduction` states each row's rule).
VERDICTS = ("agrees", "agrees in kind at another speed", "differs", "not judged")


@dataclass
class Row:
    """One row of the reproduction table: the paper's value, ours by time marching and by the
    stability machinery, their difference, the verdict by the row's rule, and a note (the rule,
    then the readings study's explanation where the row does not agree)."""

    result: str
    quantity: str
    paper: str
    ours: str
    stability: str = "not available"
    difference: str = ""
    verdict: str = ""
    note: str = ""

    FIELDS = ("result", "quantity", "paper", "ours", "stability", "difference", "verdict", "note")

    def as_dict(self) -> dict:
        return {name: getattr(self, name) for name in self.FIELDS}


def read_table(path: str | Path) -> list[Row]:
    """The rows of a reproduction CSV (:func:`write_table`), e.g. another reading's full run."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"file not found: {path} (a results/reproduction.csv of another reading's full run)")
    with open(path, newline="", encoding="utf-8") as handle:
        reader = csv.DictReader(handle)
        if reader.fieldnames is None or tuple(reader.fieldnames) != Row.FIELDS:
            raise ValueError(f"{path} is not a reproduction table: columns {reader.fieldnames}, expected {Row.FIELDS}")
        return [Row(**entry) for entry in reader]


def matching_row(row: Row, occurrence: int, others: Sequence[Row]) -> Row | None:
    """The row of ``others`` that answers the same result as ``row``: the same result and
    quantity, else the ``occurrence``-th row (from 0) with the same result (a quantity that
    names another speed), else None."""
    same = [o for o in others if o.result == row.result]
    exact = [o for o in same if o.quantity == row.quantity]
    if exact:
        return exact[0]
    return same[occurrence] if occurrence < len(same) else None


def write_table(rows: Iterable[Row], csv_path: str | Path, md_path: str | Path, *, header: str = "",
                label: str = "ours", compare: dict[str, Sequence[Row]] | None = None) -> None:
    """Write the rows as CSV (one column per field) and as a Markdown table. ``label`` names
    this run's reading in the Markdown's column titles; ``compare`` (label -> rows of other
    readings, :func:`read_table`) adds each one's time-marching, stability and verdict columns beside
    this run's, row by row (:func:`matching_row`). The CSV holds this run's rows only."""
    rows = list(rows)
    compare = dict(compare or {})
    with atomic_path(csv_path) as partial, open(partial, "w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, fieldnames=Row.FIELDS)
        writer.writeheader()
        for row in rows:
            writer.writerow(row.as_dict())
    titles = ["#", "what", "paper", f"{label} (time marching)", f"{label} (stability)"]
    for other in compare:
        titles += [f"{other} (time marching)", f"{other} (stability)", f"{other} (verdict)"]
    titles += [f"difference ({label})" if compare else "difference", f"verdict ({label})" if compare else "verdict", "note"]
    lines = [header.rstrip() + "\n" if header else "", "| " + " | ".join(titles) + " |",
             "|" + "---|" * len(titles)]
    seen: dict[str, int] = {}
    for row in rows:
        occurrence = seen.get(row.result, 0)
        seen[row.result] = occurrence + 1
        values = [row.result, row.quantity, row.paper, row.ours, row.stability]
        for other_rows in compare.values():
            match = matching_row(row, occurrence, other_rows)
            values += [match.ours, match.stability, match.verdict] if match is not None else ["n/a"] * 3
        values += [row.difference, row.verdict, row.note]
        cells = [str(v).replace("|", "\\|").replace("\n", " ") for v in values]
        lines.append("| " + " | ".join(cells) + " |")
    write_text(md_path, "\n".join(line for line in lines if line is not None) + "\n")



#: The lines between which a documentation page holds the generated table (docs/results.md).
TABLE_MARKERS = ("<!-- reproduction-table:start -->", "<!-- reproduction-table:end -->")


def paste_table(table_md: str | Path, page: str | Path) -> None:
    """Replace what stands between :data:`TABLE_MARKERS` in ``page`` with the Markdown table
    ``table_md`` (:func:`write_table`'s), atomically; ValueError naming the page when it lacks
    the two markers in order."""
    text = Path(page).read_text(encoding="utf-8")
    start, end = (text.find(marker) for marker in TABLE_MARKERS)
    if start < 0 or end < start:
        raise ValueError(f"{page} has no {TABLE_MARKERS[0]} ... {TABLE_MARKERS[1]} lines to paste the table between")
    table = Path(table_md).read_text(encoding="utf-8").strip()
    head = text[: start + len(TABLE_MARKERS[0])]
    write_text(page, f"{head}\n{table}\n{text[end:]}")
