"""The one atomic writer (solver.io.atomic_path) and the writers built on it."""

from __future__ import annotations

import os

import numpy as np
import pytest
import xarray as xr

from solver.io import PARTIAL_SUFFIX, atomic_path, canonical, json_safe, write_dataset, write_text

#: 022 and 002 (the usual defaults), 027 and 077 (private groups/users): each gives another
#: mode, so a writer that fixed one mode (0644, or mkstemp's 0600) fails at least three.
UMASKS = [0o022, 0o002, 0o027, 0o077]


def _mode(path) -> int:
    return os.stat(path).st_mode & 0o777


def _dataset() -> xr.Dataset:
    return xr.Dataset({"h": ("time", np.linspace(0.0, 1.0, 5), {"units": "m"})})


@pytest.mark.parametrize("umask", UMASKS, indirect=True)
def test_written_files_get_the_mode_of_a_plain_open(umask, plain_open_mode, tmp_path):
    # the reference is what open() does here: 0o666 & ~umask, or what a default ACL of the
    # folder says; compared exactly (permission bits are integers)
    expected = plain_open_mode
    nc = write_dataset(_dataset(), tmp_path / "deep" / "run.nc")  # the folder is made
    text = write_text(tmp_path / "note.json", "{}\n")
    with atomic_path(tmp_path / "blob.npz") as partial, open(partial, "wb") as handle:
        np.savez(handle, x=np.arange(3))
    for path in (nc, text, tmp_path / "blob.npz"):
        assert _mode(path) == expected, f"{path.name}: {oct(_mode(path))} under umask {oct(umask)}"


@pytest.mark.parametrize("umask", [0o022], indirect=True)
def test_replacing_a_file_gives_the_new_mode_not_the_old_one(umask, plain_open_mode, tmp_path):
    """The rename puts a new inode in place: an old private file (as the old writer left
    them) becomes as readable as a new file."""
    target = tmp_path / "table.csv"
    target.write_text("old\n")
    target.chmod(0o600)
    write_text(target, "new\n")
    assert target.read_text() == "new\n" and _mode(target) == plain_open_mode != 0o600


def test_the_partial_file_is_beside_the_target_and_hidden_from_globs(tmp_path):
    with atomic_path(tmp_path / "run.nc") as partial:
        assert partial.parent == tmp_path and partial.name.startswith(".run.nc.")
        assert partial.name.endswith(PARTIAL_SUFFIX) and partial.is_file()
        assert list(tmp_path.glob("*.nc")) == [] and not (tmp_path / "run.nc").exists()
        partial.write_text("x")
    assert [p.name for p in tmp_path.iterdir()] == ["run.nc"]


def test_a_failing_write_leaves_no_target_and_no_partial_file(tmp_path):
    with pytest.raises(RuntimeError, match="disk on fire"):
        with atomic_path(tmp_path / "out" / "a.txt") as partial:
            partial.write_text("half of it")
            raise RuntimeError("disk on fire")
    assert list((tmp_path / "out").iterdir()) == []
    # a writer that fails inside the library: netCDF refuses an unknown encoding key
    with pytest.raises(ValueError):
        write_dataset(_dataset(), tmp_path / "out" / "b.nc", encoding={"h": {"no_such_option": 1}})
    assert list((tmp_path / "out").iterdir()) == []


def test_a_failing_write_keeps_the_previous_file_whole(tmp_path):
    target = write_text(tmp_path / "plan.json", '{"complete": true}\n')
    with pytest.raises(KeyboardInterrupt):  # BaseException too: Ctrl-C mid-write
        with atomic_path(target) as partial:
            partial.write_text('{"compl')
            raise KeyboardInterrupt
    assert target.read_text() == '{"complete": true}\n'
    assert [p.name for p in tmp_path.iterdir()] == ["plan.json"]


def test_partial_names_do_not_collide(tmp_path):
    """Two writers of one target at once (e.g. a re-submitted job) each get their own file."""
    with atomic_path(tmp_path / "a.nc") as first, atomic_path(tmp_path / "a.nc") as second:
        assert first != second and first.is_file() and second.is_file()
        first.write_text("first")
        second.write_text("second")
    assert (tmp_path / "a.nc").read_text() == "first"  # the last rename wins (the outer one)
    assert [p.name for p in tmp_path.iterdir()] == ["a.nc"]


def test_json_safe_gives_strict_json():
    import json

    value = {1: [np.float64(np.nan), np.int64(3), np.bool_(True)], "z": 1 + 2j, "a": np.array([0.5, np.inf])}
    safe = json_safe(value)
    assert safe == {"1": [None, 3, True], "z": [1.0, 2.0], "a": [0.5, None]}
    json.dumps(safe, allow_nan=False)  # raises if anything non-strict is left


def test_canonical_rounds_to_ten_significant_digits():
    assert canonical(15 + 7 * 0.1) == 15.7 and canonical(-0.0) == 0.0 and str(canonical(-0.0)) == "0.0"
    assert canonical(1.23456789012345) == 1.234567890
