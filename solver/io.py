"""Run files: netCDF output with CF-1.10 attributes, provenance and atomic writes.

Every dataset the project writes goes through :func:`write_dataset`, which

- stamps provenance attributes (package version, git commit, command line, time),
- writes to a temporary file in the destination folder and renames it into place,
  so an interrupted write never leaves a file that looks complete.
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import shlex
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any, Mapping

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


def write_dataset(ds: xr.Dataset, path: str | os.PathLike, *, encoding: dict | None = None) -> Path:
    """Write ``ds`` to ``path`` atomically: a temporary file beside it, then a rename.

    The temporary name starts with ``.`` and ends with ``.part``, so globbing
    ``*.nc`` never picks it up; a crash leaves at most that stray file.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent)
    os.close(fd)
    try:
        ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path
