"""Run files: netCDF output with CF-1.10 attributes, provenance and atomic writes; reading them back.

Every file the project writes (run files, aggregates, checkpoints, JSON, tables, figures)
goes through :func:`atomic_path`: it is written under a temporary name in the destination
folder and renamed into place, so an interrupted write never leaves a file that looks
complete, and it gets the mode a plain ``open()`` would give it (``0o666`` less the umask),
so that collaborators on a shared project folder can read the results.
:func:`write_dataset` (netCDF) and :func:`write_text` are built on it; datasets carry
:func:`provenance` attributes (package version, git commit, command line, time).

Every netCDF file a command line reads goes through :func:`read_dataset` (or
:func:`read_run` for a coupled-wing run), which turns a missing, unreadable, truncated
or foreign file, and a dataset of another kind than the command needs (a polar where a
run is needed, a strip-model run where a UVLM run is), into a ``ValueError`` that names
the file and what was expected.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import json
import math
import os
import secrets
import shlex
import subprocess
import sys
from pathlib import Path
from typing import Any, Iterator, Mapping, Sequence

import numpy as np
import xarray as xr

from . import __version__

CONVENTIONS = "CF-1.10"


def git_commit() -> str:
    """Commit hash of the source tree this package was imported from, or ``"unknown"``."""
    here = Path(__file__).resolve().parent
    try:
        out = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True, timeout=5
        )
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    if out.returncode != 0:
        return "unknown"
    commit = out.stdout.strip()
    dirty = subprocess.run(
        ["git", "status", "--porcelain", "--untracked-files=no", "--", str(here)],
        cwd=here, capture_output=True, text=True, timeout=5,
    )
    return commit + ("-dirty" if dirty.returncode == 0 and dirty.stdout.strip() else "")


def provenance(parameters: Mapping[str, Any] | None = None, command: str | None = None) -> dict:
    """Global attributes that say where a dataset came from.

    ``parameters`` (any JSON-serialisable mapping) is stored whole as the JSON string
    attribute ``parameters``, and its scalar entries are also flattened into
    attributes of their own so that ``ds.attrs["U"]`` works.
    """
    attrs: dict[str, Any] = {
        "Conventions": CONVENTIONS,
        "source": f"solver {__version__}",
        "solver_version": __version__,
        "git_commit": git_commit(),
        "command": command if command is not None else " ".join(shlex.quote(a) for a in sys.argv),
        "history": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ") + " created",
    }
    if parameters:
        attrs["parameters"] = json.dumps(parameters, sort_keys=True, default=_json_default)
        for key, value in _flatten(parameters).items():
            attrs.setdefault(key, value)
    return attrs


def _json_default(obj: Any) -> Any:
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    return str(obj)


def _flatten(mapping: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Scalar leaves of a nested mapping as ``{"a.b": value}``; netCDF attribute types only."""
    flat: dict[str, Any] = {}
    for key, value in mapping.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            flat.update(_flatten(value, name + "."))
        elif isinstance(value, bool):
            flat[name] = int(value)
        elif isinstance(value, (int, float, str, np.integer, np.floating)):
            flat[name] = value
        elif value is None:
            flat[name] = "none"
    return flat


#: Suffix of the temporary file :func:`atomic_path` writes beside its target.
PARTIAL_SUFFIX = ".part"


def _create_partial(path: Path) -> Path:
    """A new, empty, uniquely named file ``.NAME.RANDOM.part`` beside ``path``.

    It is created by ``os.open(..., 0o666)``, exactly as ``open(name, "w")`` creates a
    file, so the kernel gives it the mode ``0o666 & ~umask`` (or what a default ACL of the
    folder says). ``tempfile.mkstemp`` is not used because it creates ``0o600`` files on
    purpose, and neither is reading the umask to ``chmod`` afterwards: ``os.umask`` can only
    be read by setting it, which changes it for every thread of the process for a moment
    (dask's threaded scheduler and numba's threads write and create files too), and it
    would ignore default ACLs.
    """
    for _ in range(100):
        partial = path.with_name(f".{path.name}.{secrets.token_hex(6)}{PARTIAL_SUFFIX}")
        try:
            os.close(os.open(partial, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
        except FileExistsError:  # 48 random bits: a clash is a leftover of a killed writer
            continue
        return partial
    raise FileExistsError(f"no free temporary name beside {str(path)!r}")


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Write ``path`` atomically: yield a temporary path beside it to write to, then rename.

    The folder is made if missing. The temporary file exists (empty) when yielded and has
    the mode a plain ``open()`` would give (``0o666 & ~umask``; writers that open it by
    name truncate it and keep that mode). Its name starts with ``.`` and ends with
    ``.part``, so globbing ``*.nc`` never picks it up. On a normal exit it replaces
    ``path`` (``os.replace``, atomic within a file system); on an exception it is removed
    and ``path`` is left as it was, so a failed or interrupted write never leaves a file
    that looks complete (a ``kill -9`` leaves at most the stray ``.part`` file).

    Writers that pick the format from the file name (matplotlib's ``savefig``) must be
    given the format explicitly, and ``np.savez`` an open file (it appends ``.npz`` to a
    name that lacks it).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = _create_partial(path)
    try:
        yield partial
        os.replace(partial, path)
    except BaseException:
        partial.unlink(missing_ok=True)
        raise


def write_text(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically (:func:`atomic_path`)."""
    with atomic_path(path) as partial:
        partial.write_text(text, encoding="utf-8")
    return Path(path)


def write_dataset(ds: xr.Dataset, path: str | os.PathLike, *, encoding: dict | None = None) -> Path:
    """Write ``ds`` to ``path`` as netCDF-4, atomically (:func:`atomic_path`)."""
    with atomic_path(path) as partial:
        ds.to_netcdf(partial, engine="netcdf4", encoding=encoding)
    return Path(path)


# ----------------------------------------------------------------------------- reading
#: The state variables of a coupled-wing run (``python -m solver simulate``).
RUN_VARIABLES = ("h", "h_dot", "alpha", "alpha_dot")


def dataset_kind(ds: xr.Dataset) -> str:
    """What ``ds`` is, in words, from its content: one of the solver's outputs (with the
    command that makes it), else its ``title`` attribute, else its variables. Used in the
    messages that refuse a file of the wrong kind."""
    if "time" in ds.dims and all(name in ds.variables for name in RUN_VARIABLES) and "aero_model" in ds.attrs:
        return f"a coupled-wing run (python -m solver simulate, aero_model {ds.attrs['aero_model']})"
    if "alpha" in ds.dims and "CL" in ds.variables:
        return "a steady UVLM polar (python -m solver polar)"
    if "time" in ds.dims and "wake_rows" in ds.variables:
        return "a prescribed-motion UVLM run (python -m solver prescribed)"
    if "title" in ds.attrs:
        return f"a dataset titled {str(ds.attrs['title'])!r}"
    return f"a dataset with variables {sorted(map(str, ds.data_vars))}"


def existing_file(path: str | os.PathLike, what: str, expected: str | None = None) -> Path:
    """``path`` as a ``Path`` when it is a file; else a ``ValueError`` that names it as
    ``what`` (e.g. "config file") and, with ``expected``, says what it should be."""
    file, name = Path(path), str(path)
    suffix = f"; expected {expected}" if expected else ""
    if not file.exists():
        raise ValueError(f"{what} {name!r} does not exist{suffix}")
    if not file.is_file():
        raise ValueError(f"{what} {name!r} is a folder, not a file{suffix}")
    return file


def read_dataset(path: str | os.PathLike, expected: str = "a netCDF file", *,
                 variables: Sequence[str] = (), dims: Sequence[str] = ()) -> xr.Dataset:
    """Read the netCDF file ``path`` whole into memory (the file is closed on return).

    ``expected`` says in words what the caller needs (e.g. "a sweep summary (python -m
    analysis summarise)"), ``variables`` and ``dims`` the variables and dimensions it
    reads; a file without them is refused, saying what it is instead (:func:`dataset_kind`).
    Raises ``ValueError`` naming the file: missing, a folder, unreadable, not netCDF or cut
    short (a killed copy or write), or of the wrong kind.
    """
    name = str(path)
    file = existing_file(path, "file", expected)
    try:
        with xr.open_dataset(file, engine="netcdf4") as ds:
            ds = ds.load()
    except (OSError, RuntimeError) as err:
        # netCDF-C reports its own codes as negative errno values ("NetCDF: HDF error",
        # "Unknown file format"): a file that is not netCDF or that ends early. Their wording
        # varies between library versions, so the message says what they mean instead.
        errno = getattr(err, "errno", None)
        if isinstance(errno, int) and errno > 0:
            reason = err.strerror or str(err)
        else:
            reason = "not a netCDF file, or one cut short by an interrupted copy or write: remake it"
        raise ValueError(f"file {name!r} cannot be read ({reason}); expected {expected}") from None
    missing = [v for v in variables if v not in ds.variables] + [d for d in dims if d not in ds.dims]
    if missing:
        raise ValueError(f"file {name!r} is {dataset_kind(ds)}, not {expected}; it lacks {missing}")
    return ds


def read_run(path: str | os.PathLike, aero: str | Sequence[str] | None = None) -> xr.Dataset:
    """Read a coupled-wing run file (``python -m solver simulate``) whole: ``time`` and the
    state variables :data:`RUN_VARIABLES`.

    ``aero`` (a model name or several) refuses a run whose ``aero_model`` attribute is
    another model, e.g. a strip-model run where a UVLM run is needed (datasets laid out as
    runs by other means carry no ``aero_model`` and pass). Errors as :func:`read_dataset`.
    """
    ds = read_dataset(path, "a coupled-wing run (python -m solver simulate)", variables=RUN_VARIABLES, dims=("time",))
    model = ds.attrs.get("aero_model")
    if aero is not None and model is not None:
        valid = (aero,) if isinstance(aero, str) else tuple(aero)
        if str(model) not in valid:
            raise ValueError(f"file {str(path)!r} is a run of aero_model {str(model)!r}; valid here: aero_model "
                             f"{' or '.join(repr(v) for v in valid)}")
    return ds


def json_safe(value: Any) -> Any:
    """``value`` as strict JSON can hold it: NaN and infinities become ``null``, numpy
    scalars and arrays Python numbers and lists, a complex number ``[real, imag]``, mapping
    keys strings. The one converter of the command lines that print or write JSON."""
    if isinstance(value, dict):
        return {str(k): json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [json_safe(v) for v in value]
    if isinstance(value, (complex, np.complexfloating)):
        return [json_safe(value.real), json_safe(value.imag)]
    if isinstance(value, (float, np.floating)):
        return None if not math.isfinite(float(value)) else float(value)
    if isinstance(value, (np.integer, np.bool_)):
        return value.item()
    return value


def canonical(value: float) -> float:
    """``value`` rounded to 10 significant digits (so ``15 + 7 * 0.1`` is 15.7, not
    15.700000000000001); -0.0 becomes 0.0. The workflow's run file names, grids and command
    lines, and the analysis' tables keyed by speed, all round with it."""
    value = float(f"{float(value):.10g}")
    return 0.0 if value == 0 else value
