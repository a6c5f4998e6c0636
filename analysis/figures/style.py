"""What every figure shares: the Agg pyplot, the house style, the axis labels and colours,
the options every figure has (:class:`FigureOptions`) and the atomic PNG + PDF writer.

A figure function builds its figure with :func:`new_figure` or :func:`subplots` and returns
it; the caller writes it with :func:`save_figure` (the workflow's figures inside
:func:`house_style`, see :mod:`analysis.cli.figures`).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from solver.io import atomic_path

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "ALPHA",
    "ALPHA_DOT",
    "BRANCH_STYLE",
    "DEFAULT_OPTIONS",
    "DPI_RANGE",
    "K2",
    "PLUNGE",
    "SPEED",
    "TIME",
    "FigureOptions",
    "check_output",
    "house_style",
    "new_figure",
    "pyplot",
    "save_figure",
    "subplots",
]

ALPHA = r"$\alpha$ (rad)"
ALPHA_DOT = r"$\dot\alpha$ (rad/s)"
PLUNGE = r"$h$ (m, positive down)"
TIME = r"$t$ (s)"
SPEED = r"$U$ (m/s)"
K2 = r"$k_{\alpha 2}$ (N m/rad$^3$)"
BRANCH_STYLE = {1.0: {"color": "tab:blue", "label": "upper branch (initial pitch > 0)"},
                -1.0: {"color": "tab:red", "label": "lower branch (initial pitch < 0)"}}

#: The workflow's look: 9 pt text, 10 pt titles; a fixed SVG hash salt so that no output
#: depends on a random id.
HOUSE_STYLE = {"font.size": 9, "axes.titlesize": 10, "svg.hashsalt": "wingflutter"}
#: PNG resolutions accepted (dots per inch): below 50 the text is unreadable, above 600 a
#: full-page figure is tens of megabytes.
DPI_RANGE = (50, 600)

_pyplot = None


def pyplot():
    """``matplotlib.pyplot`` with the non-interactive Agg backend. Imported on first use
    (matplotlib is the heaviest import of the stack, about 1 s), so that commands that draw
    nothing do not pay for it."""
    global _pyplot
    if _pyplot is None:
        import matplotlib  # heavy: lazily, see the docstring

        matplotlib.use("Agg")
        import matplotlib.pyplot  # heavy: lazily, see the docstring

        _pyplot = matplotlib.pyplot
    return _pyplot


def new_figure(**kwargs) -> Figure:
    """An empty figure (``pyplot.figure(**kwargs)``, e.g. ``figsize`` in inches)."""
    return pyplot().figure(**kwargs)


def subplots(*args, **kwargs):
    """A figure and its axes (``pyplot.subplots``): ``(fig, axes)``."""
    return pyplot().subplots(*args, **kwargs)


@contextmanager
def house_style() -> Iterator[None]:
    """Draw and save inside this block for the workflow's look (:data:`HOUSE_STYLE`); the
    previous settings come back on exit. Text sizes are read both while drawing and while
    saving (tick labels are made when the figure is rendered), so both belong inside."""
    with pyplot().rc_context(HOUSE_STYLE):
        yield


def check_output(out: str | Path, dpi: int) -> Path:
    """``out`` as a path when it can be a figure's PNG (the PDF goes beside it) and ``dpi`` is
    in :data:`DPI_RANGE`; else a ``ValueError`` naming the option, so a caller can check
    before any work."""
    out = Path(out)
    if out.suffix.lower() != ".png":
        raise ValueError(f"--out must end in .png (the PDF is written beside it), got {out}")
    low, high = DPI_RANGE
    if isinstance(dpi, bool) or not isinstance(dpi, int) or not low <= dpi <= high:
        raise ValueError(f"--dpi must be an integer in [{low}, {high}], got {dpi!r}")
    return out


def save_figure(fig: Figure, out: str | Path, dpi: int = 150) -> list[Path]:
    """Write ``fig`` as the PNG ``out`` at ``dpi`` and a PDF beside it (same stem), each
    atomically (:func:`solver.io.atomic_path`: a killed job leaves no figure that looks
    complete), without timestamps or software versions, so that equal figures give equal
    files. Closes the figure; returns ``[png, pdf]``."""
    out = check_output(out, dpi)
    pdf = out.with_suffix(".pdf")
    try:
        # the temporary name ends in .part, so the format is given
        with atomic_path(out) as partial:
            fig.savefig(partial, format="png", dpi=dpi, metadata={"Software": None})
        with atomic_path(pdf) as partial:
            fig.savefig(partial, format="pdf", metadata={"CreationDate": None, "ModDate": None})
    finally:
        pyplot().close(fig)
    return [out, pdf]


@dataclass(frozen=True)
class FigureOptions:
    """Options every figure has. ``label``: the title's prefix (default, None or empty: the
    figure's own, e.g. the paper's number "Fig. 7")."""

    label: str | None = None

    def __post_init__(self) -> None:
        if self.label is not None and not isinstance(self.label, str):
            raise ValueError(f"label must be text or None, got {self.label!r}")

    def title(self, default: str) -> str:
        """The title's prefix: ``label`` if given, else ``default``."""
        return self.label or default


#: The default options of every figure: its own title.
DEFAULT_OPTIONS = FigureOptions()


def finite_speed(name: str, value: object) -> float:
    """``value`` as a speed in m/s when it is a finite real number; else a ``ValueError`` naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{name} must be a finite speed in m/s, got {value!r}")
    return float(value)
