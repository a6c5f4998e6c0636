"""The figure API (analysis.figures): figures drawn from tiny synthetic datasets with typed
options, the options' checks, the atomic PNG + PDF writer, and the command line's two doors
(``figure KIND ...`` and ``figures --jobs JOBS.json``), which must draw the same files."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import xarray as xr

from analysis.__main__ import main
from analysis.cli.figures import load_jobs
from analysis.figures import bifurcation, chaos, histories, style
from analysis.figures.basins import BasinOptions
from analysis.settings import AnalysisSettings
from solver.io import write_dataset


def _run(U: float, *, frequency: float = 2.0, gust: float = 0.0) -> xr.Dataset:
    """A run file's layout: a 2 s pitch-plunge oscillation at ``frequency`` Hz, 200 samples per second."""
    t = np.arange(0.0, 2.0, 0.005)
    phase = 2 * math.pi * frequency * t
    return xr.Dataset(
        {"alpha": ("time", 0.05 * np.sin(phase)), "alpha_dot": ("time", 0.1 * math.pi * frequency * np.cos(phase)),
         "h": ("time", 0.01 * np.cos(phase)), "h_dot": ("time", -0.02 * math.pi * frequency * np.sin(phase)),
         "U": ((), U), "gust_amplitude": ((), gust), "k_alpha2": ((), 500.0)},
        coords={"time": t}, attrs={"aero_model": "strip", "status": "ok"})


def _summary() -> xr.Dataset:
    """A two-branch sweep summary over three speeds: static, then oscillating (period 1)."""
    U = np.array([16.0, 18.0, 20.0])
    one = np.ones((2, 3))
    sign = np.array([1.0, -1.0])[:, None]
    return xr.Dataset(
        {"regime": (("branch", "U"), np.array([["fixed_point", "periodic", "periodic"]] * 2)),
         "period_number": (("branch", "U"), np.array([[0, 1, 1]] * 2)),
         "branch_sign": (("branch", "U"), np.array([[1, 1, 1], [-1, -1, -1]])),
         "mean_alpha": (("branch", "U"), sign * 0.01 * one), "mean_h": (("branch", "U"), -sign * 0.001 * one),
         "alpha_max": (("branch", "U"), 0.05 * one), "alpha_min": (("branch", "U"), -0.05 * one),
         "h_max": (("branch", "U"), 0.01 * one), "h_min": (("branch", "U"), -0.01 * one)},
        coords={"branch": [1.0, -1.0], "U": U})


# ----------------------------------------------------------------------------- options
def test_options_check_their_fields_naming_them():
    with pytest.raises(ValueError, match="label must be text or None, got 7"):
        style.FigureOptions(label=7)
    for bad in ((20.0, 20.0), (22.0, 18.0), (18.0,), ("18", 22.0), (True, 22.0)):
        with pytest.raises(ValueError, match=r"U_range needs \(LOW, HIGH\) in m/s with LOW < HIGH"):
            bifurcation.LcoAmplitudeOptions(U_range=bad)
    assert bifurcation.LcoAmplitudeOptions(U_range=[18, 22.5]).U_range == (18.0, 22.5)  # a list from JSON: floats
    for bad in (math.nan, math.inf, "20", True):
        with pytest.raises(ValueError, match="U must be a finite speed in m/s"):
            BasinOptions(U=bad)
    with pytest.raises(TypeError, match="settings must be an AnalysisSettings, got dict"):
        chaos.DynamicsOptions(settings={"transient": 1.0})
    assert style.FigureOptions().title("Fig. 7") == "Fig. 7" and style.FigureOptions("Mine").title("Fig. 7") == "Mine"


def test_output_checks_name_the_option():
    with pytest.raises(ValueError, match=r"--out must end in \.png"):
        style.check_output("figure.jpg", 150)
    for dpi in (49, 601, 150.0, True):
        with pytest.raises(ValueError, match=r"--dpi must be an integer in \[50, 600\]"):
            style.check_output("figure.png", dpi)


# ----------------------------------------------------------------------------- figures
def test_a_figure_from_datasets_is_saved_as_png_and_pdf_atomically_and_deterministically(tmp_path):
    runs = [_run(20.0), _run(16.0, frequency=1.5)]
    fig = histories.time_histories(runs, style.FigureOptions(label="Test"))
    # sorted by speed: the first row is U = 16; the label prefixes the title
    assert fig.axes[0].get_title(loc="left") == "U = 16 m/s" and fig._suptitle.get_text().startswith("Test:")
    png, pdf = style.save_figure(fig, tmp_path / "th.png", dpi=60)
    assert png.read_bytes()[:4] == b"\x89PNG" and pdf.read_bytes()[:4] == b"%PDF"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["th.pdf", "th.png"]  # no .part left
    # the same figure again gives the same bytes: no timestamp or version in either file
    again = style.save_figure(histories.time_histories(runs, style.FigureOptions(label="Test")),
                              tmp_path / "again.png", dpi=60)
    assert [p.read_bytes() for p in again] == [png.read_bytes(), pdf.read_bytes()]


def test_a_failing_save_keeps_the_previous_figure_and_leaves_no_partial_file(tmp_path):
    out = tmp_path / "th.png"
    style.save_figure(histories.time_histories([_run(18.0)]), out, dpi=60)
    before = out.read_bytes()
    fig = histories.time_histories([_run(20.0)])

    def broken(*args, **kwargs):
        raise OSError("disk full")

    fig.savefig = broken
    with pytest.raises(OSError, match="disk full"):
        style.save_figure(fig, out, dpi=60)
    assert out.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["th.pdf", "th.png"]
    assert not style.pyplot().fignum_exists(fig.number)  # closed even so


def test_lco_amplitudes_draws_only_the_oscillations_inside_the_range():
    fig = bifurcation.lco_amplitudes(_summary(), bifurcation.LcoAmplitudeOptions(U_range=(17.0, 19.0)))
    axes = fig.axes[0]
    assert axes.get_xlim() == (16.5, 19.5)  # the range +- 0.5 m/s
    # per branch a max and a min marker line; only U = 18 is oscillating inside [17, 19]
    drawn = [line.get_xdata() for line in axes.get_lines() if line.get_marker() in ("^", "v")]
    assert len(drawn) == 4 and all(list(x) == [18.0] for x in drawn)
    style.pyplot().close(fig)


def test_a_figure_needs_its_data_and_says_so():
    with pytest.raises(ValueError, match="figure 'time_histories' needs at least one run"):
        histories.time_histories([])
    with pytest.raises(ValueError, match="figure 'dynamics' needs at least one run"):
        chaos.dynamics([])


def test_house_style_is_restored_after_the_block():
    rc = style.pyplot().rcParams
    before = rc["font.size"]
    with style.house_style():
        assert rc["font.size"] == 9 and rc["axes.titlesize"] == 10
    assert rc["font.size"] == before


# ----------------------------------------------------------------------------- command line
@pytest.fixture
def run_files(tmp_path):
    return [str(write_dataset(_run(U), tmp_path / f"U{U:g}.nc")) for U in (16.0, 20.0)]


def test_the_jobs_file_and_the_figure_command_draw_the_same_files(run_files, tmp_path):
    assert main(["figure", "time_histories", "--runs", *run_files, "--label", "Fig. 6", "--dpi", "60",
                 "--set", "transient=0.5", "--out", str(tmp_path / "a" / "th.png")]) == 0
    jobs = tmp_path / "jobs.json"
    jobs.write_text(json.dumps([
        {"kind": "time_histories", "runs": run_files, "label": "Fig. 6", "dpi": 60, "settings": {"transient": 0.5},
         "out": str(tmp_path / "b" / "th.png")},
        {"kind": "decay", "runs": run_files[:1], "out": str(tmp_path / "b" / "decay.png")},
    ]))
    assert main(["figures", "--jobs", str(jobs)]) == 0
    for name in ("th.png", "th.pdf"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
    assert (tmp_path / "b" / "decay.pdf").is_file()


def test_a_jobs_file_is_read_with_typed_values(run_files, tmp_path):
    jobs = tmp_path / "jobs.json"
    jobs.write_text(json.dumps([{"kind": "lco_amplitudes", "bifurcation": "b.nc", "U_range": [18, 22.5],
                                 "settings": {"transient": 5, "k_max": 32}, "out": str(tmp_path / "f.png")}]))
    [(options, settings)] = load_jobs(jobs)
    assert options.kind == "lco_amplitudes" and options.U_range == [18, 22.5] and options.dpi == 150
    assert options.runs is None and options.label is None
    # a whole number for a real-valued setting is that real, as `--set transient=5` gives
    assert settings == AnalysisSettings(transient=5.0, k_max=32) and isinstance(settings.transient, float)


@pytest.mark.parametrize(("job", "message"), [
    ({"kind": "spaghetti", "out": "f.png"}, r"job 0, key 'kind': must be a figure kind, one of basin_fractions"),
    ({"kind": "polar", "out": "f.png", "colour": "red"}, r"job 0: unknown key 'colour'; valid: kind, out"),
    ({"kind": "polar", "polar": ["p.nc"], "out": "f.png"}, r"job 0 \(polar\), key 'polar': must be a file name"),
    ({"kind": "time_histories", "runs": "r.nc", "out": "f.png"}, r"key 'runs': must be a non-empty list of file"),
    ({"kind": "lco_amplitudes", "U_range": [18], "out": "f.png"}, r"key 'U_range': must be a list of two numbers"),
    ({"kind": "basins", "U": "20", "out": "f.png"}, r"key 'U': must be a number \(m/s\)"),
    ({"kind": "polar", "dpi": 1000, "out": "f.png"}, r"job 0 \(polar\): --dpi must be an integer in \[50, 600\]"),
    ({"kind": "polar", "out": "f.jpg"}, r"job 0 \(polar\): --out must end in \.png"),
    ({"kind": "polar"}, r"key 'out': must be the PNG to write"),
    ({"kind": "polar", "out": "f.png", "settings": {"transient": -1.0}}, r"'transient': -1.0 is out of range; valid: \[0, "),
    ({"kind": "polar", "out": "f.png", "settings": {"transit": 1.0}}, r"key 'settings.transit': not an analysis setting"),
    ("polar", r"job 0, key '\(the job\)': must be an object of figure options"),
])
def test_a_bad_job_is_refused_naming_the_file_job_and_key(job, message, tmp_path):
    jobs = tmp_path / "jobs.json"
    # a good job first: every job is checked before any is drawn
    good = {"kind": "polar", "polar": "p.nc", "out": str(tmp_path / "g.png")}
    jobs.write_text(json.dumps([job, good]))
    with pytest.raises(ValueError, match=message) as err:
        load_jobs(jobs)
    assert str(jobs) in str(err.value)
    assert main(["figures", "--jobs", str(jobs)]) == 2
    assert not (tmp_path / "g.png").exists()


def test_a_jobs_file_that_is_not_a_list_of_jobs_is_refused(tmp_path):
    with pytest.raises(ValueError, match="jobs file .* does not exist"):
        load_jobs(tmp_path / "missing.json")
    bad = tmp_path / "bad.json"
    bad.write_text("[{")
    with pytest.raises(ValueError, match="is not JSON"):
        load_jobs(bad)
    bad.write_text("[]")
    with pytest.raises(ValueError, match="must hold a non-empty JSON list of figure jobs"):
        load_jobs(bad)


def test_the_figure_command_checks_its_output_before_reading(tmp_path, capsys):
    # the run file does not exist either: the bad --dpi is what is reported, before any read
    assert main(["figure", "time_histories", "--runs", str(tmp_path / "none.nc"), "--dpi", "10",
                 "--out", str(tmp_path / "f.png")]) == 2
    assert "--dpi must be an integer in [50, 600], got 10" in capsys.readouterr().err
    assert main(["figure", "time_histories", "--runs", str(tmp_path / "none.nc"), "--out", str(tmp_path / "f.png")]) == 2
    assert "none.nc" in capsys.readouterr().err and not (tmp_path / "f.png").exists()
