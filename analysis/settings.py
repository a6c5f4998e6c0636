"""Settings of the response analysis: one typed, validated object with reasoned defaults.

Every threshold the classification uses lives here, with its unit and the reason for
its default, so that a summary dataset can record exactly how it was made
(:meth:`AnalysisSettings.as_dict` goes into its attributes).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, Mapping

__all__ = ["AnalysisSettings"]


@dataclass(frozen=True)
class AnalysisSettings:
    """Settings of :func:`analysis.response.classify.classify_response` and :func:`analysis.response.response.analyse_run`.

    Attributes (units; default; why)
    --------------------------------
    transient
        s; 0. Time cut from the start of every run before anything is measured. The
        automatic settling detection then finds where the response is settled inside
        what is left, so 0 is safe; a positive cut saves work and removes start-up
        transients that happen to look regular.
    section_variable, section_direction, section_level
        The Poincare section: ``alpha_dot = 0`` crossed downwards (-1), i.e. pitch maxima,
        as in the paper.
    section_state
        Variables recorded at each crossing and compared by the periodicity test:
        ``(alpha, h, h_dot)``.
    recurrence_rel_tol
        1; 1e-3. Tolerance of ``|P(i+k) - P(i)|`` per section variable, as a fraction of
        that variable's peak-to-peak range over the analysed record. Hermite location
        errors (O(dt^4), ~1e-8 relative at 100 samples per cycle) are far below it; the
        splitting of a newly period-doubled branch grows like sqrt(U - U_pd), so 1e-3 of
        the amplitude is resolved within ~1e-6 relative of the bifurcation, and each
        further doubling shrinks the splitting by Feigenbaum's 2.5, so periods up to ~64
        stay above it.
    k_max
        1; 64. Largest period tested (the issue's k <= 64).
    min_cycles
        1; 4. A period-k claim needs the settled section points to cover at least this many
        repetitions of the k-cycle (so k = 1 needs 4 points, k = 64 needs 256).
    min_points
        1; 8. Fewest settled section points for any oscillatory classification.
    fixed_point_rel_tol
        1; 1e-3. The response is a fixed point when, over the final window, every section
        state variable moves by less than this fraction of its largest excursion from its
        final value over the analysed record (a decaying transient has fallen 1000-fold).
    fixed_point_window
        1; 0.2. Final fraction of the analysed record used by the fixed-point test. Inside
        the band the residual motion must also be dying out (its late half moving less
        than 0.95 of its early half), so a small limit cycle is not called a fixed point.
    fixed_point_floor
        1; 1e-6. Residual motion below this fraction of the excursion is numerical noise
        (corrector tolerance, wake truncation) and counts as a fixed point, decaying or not.
    stationarity_windows
        1; 8. Non-periodic section points are split into this many consecutive windows;
        the response is settled from the first window whose mean and every later window's
        agree with the last window's within ``stationarity_z`` standard errors plus the
        recurrence tolerance (the running mean stops drifting).
    stationarity_z
        1; 4. Standard errors allowed between window means (chaotic points are correlated,
        so a generous 4 rather than 2).
    zero_one_min_points
        1; 200. Fewest settled section points for the 0-1 test. On the Rossler attractor
        K is already > 0.98 with 256 points; below ~100 the correlation is too noisy.
    zero_one_threshold
        1; 0.5. K above it reads chaotic ("aperiodic"); K is ~0 or ~1 in practice.
    zero_one_frequencies
        1; 100. Number of random frequencies c whose K_c are medianed (Gottwald & Melbourne).
    spectrum_variable
        The variable whose spectrum gives the dominant frequency: ``alpha``.
    resolution_cycles
        1; 40. The record (periodogram) or segment (Welch) must give a frequency resolution
        df <= f0 / resolution_cycles, i.e. span that many cycles of the fundamental.
    amplitude_variables
        Variables whose peaks are reported (``v_max``, ``v_min``): ``(alpha, h)``.
    max_points
        1; 512. Section points kept per run in a summary (the last, settled ones).
    seed
        Seed of the 0-1 test's random frequencies (deterministic output).
    """

    transient: float = 0.0
    section_variable: str = "alpha_dot"
    section_direction: int = -1
    section_level: float = 0.0
    section_state: tuple[str, ...] = ("alpha", "h", "h_dot")
    recurrence_rel_tol: float = 1e-3
    k_max: int = 64
    min_cycles: int = 4
    min_points: int = 8
    fixed_point_rel_tol: float = 1e-3
    fixed_point_window: float = 0.2
    fixed_point_floor: float = 1e-6
    stationarity_windows: int = 8
    stationarity_z: float = 4.0
    zero_one_min_points: int = 200
    zero_one_threshold: float = 0.5
    zero_one_frequencies: int = 100
    spectrum_variable: str = "alpha"
    resolution_cycles: float = 40.0
    amplitude_variables: tuple[str, ...] = ("alpha", "h")
    max_points: int = 512
    seed: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "section_state", tuple(self.section_state))
        object.__setattr__(self, "amplitude_variables", tuple(self.amplitude_variables))
        _real("transient", self.transient, 0.0, math.inf)
        _real("section_level", self.section_level, -math.inf, math.inf)
        if self.section_direction not in (-1, 0, 1):
            raise ValueError(f"section_direction must be -1, 0 or +1, got {self.section_direction!r}")
        for name in ("section_variable", "spectrum_variable"):
            if not isinstance(getattr(self, name), str) or not getattr(self, name):
                raise ValueError(f"{name} must be a non-empty variable name")
        for name in ("section_state", "amplitude_variables"):
            value = getattr(self, name)
            if not value or not all(isinstance(v, str) and v for v in value):
                raise ValueError(f"{name} must be a non-empty sequence of variable names, got {value!r}")
        _real("recurrence_rel_tol", self.recurrence_rel_tol, 0.0, 0.5, low_open=True)
        _integer("k_max", self.k_max, 1, 1024)
        _integer("min_cycles", self.min_cycles, 2, 100)
        _integer("min_points", self.min_points, 3, 10_000)
        _real("fixed_point_rel_tol", self.fixed_point_rel_tol, 0.0, 0.5, low_open=True)
        _real("fixed_point_window", self.fixed_point_window, 0.0, 1.0, low_open=True)
        _real("fixed_point_floor", self.fixed_point_floor, 0.0, 0.5)
        if self.fixed_point_floor >= self.fixed_point_rel_tol:
            raise ValueError(f"fixed_point_floor ({self.fixed_point_floor:g}) must be below "
                             f"fixed_point_rel_tol ({self.fixed_point_rel_tol:g})")
        _integer("stationarity_windows", self.stationarity_windows, 3, 1000)
        _real("stationarity_z", self.stationarity_z, 0.0, 100.0, low_open=True)
        _integer("zero_one_min_points", self.zero_one_min_points, 50, 10**9)
        _real("zero_one_threshold", self.zero_one_threshold, 0.0, 1.0, low_open=True, high_open=True)
        _integer("zero_one_frequencies", self.zero_one_frequencies, 1, 10_000)
        _real("resolution_cycles", self.resolution_cycles, 1.0, 10_000.0)
        _integer("max_points", self.max_points, 1, 10**7)
        _integer("seed", self.seed, 0, 2**63 - 1)

    def as_dict(self) -> dict[str, Any]:
        """The settings as a JSON-serialisable dict (tuples become lists)."""
        return {k: list(v) if isinstance(v, tuple) else v for k, v in dataclasses.asdict(self).items()}

    def replace(self, **changes: Any) -> "AnalysisSettings":
        """A copy with some settings changed (validated)."""
        return dataclasses.replace(self, **changes)

    @classmethod
    def from_strings(cls, pairs: Mapping[str, str]) -> "AnalysisSettings":
        """Build from ``{"name": "text"}`` (the CLI's ``--set name=value``), converting types."""
        fields = {f.name: f for f in dataclasses.fields(cls)}
        defaults = cls()
        values: dict[str, Any] = {}
        for key, text in pairs.items():
            if key not in fields:
                raise ValueError(f"unknown analysis setting {key!r}; valid: {sorted(fields)}")
            default = getattr(defaults, key)
            try:
                if isinstance(default, tuple):
                    values[key] = tuple(part.strip() for part in text.split(",") if part.strip())
                elif isinstance(default, bool):
                    values[key] = text.lower() in ("1", "true", "yes")
                elif isinstance(default, int):
                    values[key] = int(text)
                elif isinstance(default, float):
                    values[key] = float(text)
                else:
                    values[key] = text
            except ValueError:
                kind = {int: "an integer", float: "a real number"}.get(type(default), type(default).__name__)
                raise ValueError(f"setting {key!r} needs {kind}, got {text!r}") from None
        return cls(**values)


def _real(name: str, value: Any, low: float, high: float, *, low_open: bool = False, high_open: bool = False) -> None:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if ok:
        ok = (value > low if low_open else value >= low) and (value < high if high_open else value <= high)
    if not ok:
        lo = "(" if low_open else "["
        hi = ")" if high_open else "]"
        raise ValueError(f"{name} must be a real number in {lo}{low:g}, {high:g}{hi}, got {value!r}")


def _integer(name: str, value: Any, low: int, high: int) -> None:
    if not (isinstance(value, int) and not isinstance(value, bool) and low <= value <= high):
        raise ValueError(f"{name} must be an integer in [{low}, {high}], got {value!r}")
