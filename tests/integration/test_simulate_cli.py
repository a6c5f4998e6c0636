"""``python -m solver simulate`` end to end (strip model: the UVLM has its own tests)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from solver.__main__ import main
from solver.parameters import RunConfig, dump_manifest

REPO = Path(__file__).resolve().parents[2]
CONFIG = str(REPO / "config" / "config.yaml")


def test_documented_command_in_a_fresh_process(tmp_path):
    out = tmp_path / "runs" / "U16.nc"
    cmd = [sys.executable, "-m", "solver", "simulate", "--config", CONFIG, "--set", "U=16", "--set", "k_alpha2=500",
           "--set", "gust.amplitude=0.1", "--set", "gust.front_time=0.2", "--t-end", "0.5", "--aero", "strip",
           "--out", str(out)]
    done = subprocess.run(cmd, capture_output=True, text=True, cwd=REPO, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "simulate: t = " in done.stderr and "%" in done.stderr and "ETA" in done.stderr
    with xr.open_dataset(out) as ds:
        assert ds.attrs["status"] == "ok" and float(ds.U) == 16.0 and float(ds.gust_amplitude) == 0.1
        assert ds.attrs["command"].startswith("python -m solver simulate --config")
        assert ds.time.values[-1] == pytest.approx(0.5, abs=ds.attrs["dt"])
    assert [p.name for p in out.parent.iterdir()] == ["U16.nc"]  # no temporary file left


def test_bad_input_in_a_fresh_process_prints_one_line_and_writes_nothing(tmp_path):
    out = tmp_path / "bad.nc"
    cmd = [sys.executable, "-m", "solver", "simulate", "--set", "gust.amplitude=1.5", "--aero", "strip",
           "--out", str(out)]
    done = subprocess.run(cmd, capture_output=True, text=True, cwd=REPO, timeout=120)
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "'gust.amplitude'" in lines[0] and "[0, 1)" in lines[0]
    assert "Traceback" not in done.stderr and not out.exists()


@pytest.mark.parametrize("args, key", [
    (["--set", "U=0"], "'U'"),
    (["--set", "U=abc"], "'U'"),
    (["--set", "m_total=-3"], "'m_total'"),
    (["--set", "k_alpha2=-1"], "'k_alpha2'"),
    (["--set", "numerics.nope=1"], "'numerics.nope'"),
    (["--t-end", "nan"], "'t_end'"),
    (["--t-end", "-2"], "'t_end'"),
    (["--config", "/nonexistent/config.yaml"], "does not exist"),
])
def test_bad_input_exit_code_2(args, key, tmp_path, capsys):
    out = tmp_path / "x.nc"
    code = main(["simulate", "--aero", "strip", "--quiet", "--t-end", "0.1", "--out", str(out), *args])
    err = capsys.readouterr().err
    assert code == 2 and key in err and len(err.strip().splitlines()) == 1
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_quiet_is_silent(tmp_path, capsys):
    code = main(["simulate", "--aero", "strip", "--quiet", "--t-end", "0.1", "--set", "U=15",
                 "--out", str(tmp_path / "q.nc")])
    captured = capsys.readouterr()
    assert code == 0 and captured.err == "" and captured.out == ""


def test_failed_run_writes_a_file_marked_failed(tmp_path, capsys):
    out = tmp_path / "f.nc"
    code = main(["simulate", "--aero", "strip", "--quiet", "--t-end", "0.2", "--set", "numerics.corrector_max_iter=1",
                 "--set", "numerics.corrector_tol=1e-15", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 1 and "corrector did not converge" in err
    with xr.open_dataset(out) as ds:
        assert ds.attrs["status"].startswith("failed: corrector did not converge at t=")


def test_checkpoint_and_resume_match_an_uninterrupted_run(tmp_path, capsys):
    base = ["simulate", "--aero", "strip", "--quiet", "--set", "U=17", "--set", "gust.amplitude=0.08",
            "--set", "gust.front_time=0.1"]
    assert main([*base, "--t-end", "0.6", "--out", str(tmp_path / "full.nc")]) == 0
    assert main([*base, "--t-end", "0.25", "--checkpoint", str(tmp_path / "c.npz"),
                 "--out", str(tmp_path / "part.nc")]) == 0
    assert main(["simulate", "--quiet", "--resume", str(tmp_path / "c.npz"), "--t-end", "0.6",
                 "--out", str(tmp_path / "resumed.nc")]) == 0
    with xr.open_dataset(tmp_path / "full.nc") as a, xr.open_dataset(tmp_path / "resumed.nc") as b:
        for name in ("h", "alpha", "lift", "moment", "corrector_iterations"):
            np.testing.assert_array_equal(a[name].values, b[name].values)
        assert b.attrs["gust.amplitude"] == 0.08
    # a checkpoint fixes the configuration
    code = main(["simulate", "--quiet", "--resume", str(tmp_path / "c.npz"), "--set", "U=18",
                 "--out", str(tmp_path / "no.nc")])
    assert code == 2 and "--resume" in capsys.readouterr().err


def test_a_batch_computes_what_the_single_runs_do(tmp_path):
    """`simulate-batch` runs every row of a run manifest through the same function as
    `simulate`: the files equal those of separate calls (from `--set`, from the row's own
    `--config` dump and from `--manifest --run`), and each records how to compute it alone."""
    configs = {f"U{U}": RunConfig.load(None, [f"U={U}", "aero=strip", "t_end=1"]) for U in (16, 20)}
    manifest = dump_manifest(tmp_path / "batch.yaml", configs)
    assert main(["simulate-batch", "--quiet", "--manifest", str(manifest), "--out-dir", str(tmp_path / "batch")]) == 0
    for name, config in configs.items():
        U = int(config.U)
        config.dump(tmp_path / f"{name}.yaml")
        singles = {
            "--set": ["--aero", "strip", "--t-end", "1", "--set", f"U={U}"],
            "--config": ["--config", str(tmp_path / f"{name}.yaml")],
            "--manifest": ["--manifest", str(manifest), "--run", name],
        }
        batched = tmp_path / "batch" / f"{name}.nc"
        for how, options in singles.items():
            single = tmp_path / f"single-{name}-{how.strip('-')}.nc"
            assert main(["simulate", "--quiet", *options, "--out", str(single)]) == 0, how
            with xr.open_dataset(single) as a, xr.open_dataset(batched) as b:
                xr.testing.assert_equal(a[["alpha", "h", "lift"]], b[["alpha", "h", "lift"]])  # bit-identical values
                assert a.attrs["parameters"] == b.attrs["parameters"], how
        with xr.open_dataset(batched) as b:
            assert b.attrs["command"].endswith(f"--run {name} --out {batched}"), b.attrs["command"]


def test_a_batch_writes_the_mirror_images_its_manifest_asks_for(tmp_path, capsys):
    """A manifest's ``mirrors`` (the lower bifurcation branch of a batch): each image is
    written beside its run and equals what `mirror` makes of that run's file, values and
    parameters; an image of a run that is not symmetric is refused before any run."""
    configs = {"up": RunConfig.load(None, ["U=18", "aero=strip", "t_end=1", "initial_state.alpha=0.05"])}
    manifest = dump_manifest(tmp_path / "batch.yaml", configs, {"down": "up"})
    out = tmp_path / "batch"
    assert main(["simulate-batch", "--quiet", "--manifest", str(manifest), "--out-dir", str(out)]) == 0
    assert main(["mirror", "--run", str(out / "up.nc"), "--out", str(tmp_path / "alone.nc")]) == 0
    with xr.open_dataset(out / "down.nc") as batched, xr.open_dataset(tmp_path / "alone.nc") as alone:
        xr.testing.assert_identical(batched.drop_attrs(), alone.drop_attrs())
        assert batched.attrs["parameters"] == alone.attrs["parameters"]
        assert batched.attrs["mirrored_from"] == str(out / "up.nc")
        assert float(batched.alpha[0]) == -0.05
    gusty = {"up": RunConfig.load(None, ["U=18", "aero=strip", "t_end=1", "gust.amplitude=0.05"])}
    manifest = dump_manifest(tmp_path / "gusty.yaml", gusty, {"down": "up"})
    assert main(["simulate-batch", "--manifest", str(manifest), "--out-dir", str(tmp_path / "g")]) == 2
    assert "mirror image 'down' of run 'up' cannot be made: a gust" in capsys.readouterr().err
    assert not (tmp_path / "g").exists()
    with pytest.raises(ValueError, match="names 'other', which is not a run of the manifest"):
        dump_manifest(tmp_path / "bad.yaml", configs, {"down": "other"})
    with pytest.raises(ValueError, match="mirror image 'up' is also a run"):
        dump_manifest(tmp_path / "bad.yaml", configs, {"up": "up"})


def test_a_batch_refuses_a_bad_manifest_before_any_run(tmp_path, capsys):
    manifest = tmp_path / "bad.yaml"
    manifest.write_text("runs:\n  fine: {U: 18.0, aero: strip, t_end: 1.0}\n  bad: {U: 0.0}\n", encoding="utf-8")
    assert main(["simulate-batch", "--manifest", str(manifest), "--out-dir", str(tmp_path / "b")]) == 2
    assert "run 'bad': config key 'U': 0.0 is out of range" in capsys.readouterr().err
    assert not (tmp_path / "b").exists()  # nothing ran, not even the good row


def test_simulate_takes_a_manifest_row_and_nothing_else_with_it(tmp_path, capsys):
    manifest = dump_manifest(tmp_path / "m.yaml", {"one": RunConfig.load(None, ["aero=strip", "t_end=1"])})
    out = str(tmp_path / "x.nc")
    assert main(["simulate", "--manifest", str(manifest), "--run", "two", "--out", out]) == 2
    assert "--run 'two' is not a run of the manifest" in capsys.readouterr().err
    assert main(["simulate", "--manifest", str(manifest), "--run", "one", "--set", "U=20", "--out", out]) == 2
    assert "drop --config, --set and --resume" in capsys.readouterr().err
    assert main(["simulate", "--manifest", str(manifest), "--out", out]) == 2
    assert "--manifest and --run go together" in capsys.readouterr().err
    assert not (tmp_path / "x.nc").exists()


def test_mirror_writes_the_image_of_a_run_and_refuses_another_kind_of_file(tmp_path, capsys):
    """`python -m solver mirror` (the workflow's lower bifurcation branch): the image of a
    strip run equals the simulated run from the mirrored start, bit for bit (the model is odd
    in the state, tests/unit/test_symmetry.py); a file that is not a run is refused, exit 2."""
    upper, lower, image = (tmp_path / name for name in ("upper.nc", "lower.nc", "mirror/image.nc"))
    for alpha, out in ((0.01, upper), (-0.01, lower)):
        assert main(["simulate", "--quiet", "--aero", "strip", "--set", "U=21", "--set", f"initial_state.alpha={alpha}",
                     "--t-end", "2", "--out", str(out)]) == 0
    assert main(["mirror", "--run", str(upper), "--out", str(image)]) == 0
    with xr.open_dataset(image) as mirrored, xr.open_dataset(lower) as simulated:
        for name in ("h", "h_dot", "alpha", "alpha_dot", "lift", "moment"):
            np.testing.assert_array_equal(mirrored[name].values, simulated[name].values)
        assert mirrored.attrs["mirrored_from"] == str(upper)
        assert mirrored.attrs["command"].startswith("python -m solver mirror --run")
    polar = tmp_path / "polar.nc"
    assert main(["polar", "--aspect-ratio", "2", "--n-chord", "2", "--n-span", "4", "--alpha", "0,2",
                 "--out", str(polar)]) == 0
    capsys.readouterr()
    assert main(["mirror", "--run", str(polar), "--out", str(tmp_path / "bad.nc")]) == 2
    assert "is a steady UVLM polar" in capsys.readouterr().err and not (tmp_path / "bad.nc").exists()
