"""Shared fixtures. Numba's on-disk cache makes the kernels compile once per machine."""

from __future__ import annotations

import os

import pytest


@pytest.fixture
def umask(request) -> int:
    """The process umask set to ``request.param`` for one test (inherited by the
    subprocesses it starts), restored afterwards. Use with
    ``@pytest.mark.parametrize("umask", [0o022, ...], indirect=True)``."""
    previous = os.umask(request.param)
    try:
        yield request.param
    finally:
        os.umask(previous)


@pytest.fixture
def plain_open_mode(umask, tmp_path) -> int:
    """The permission bits a plain ``open(name, "w")`` gives a new file in ``tmp_path``
    under the ``umask`` fixture's mask: the reference the project's writers must match."""
    probe = tmp_path / ".plain-open-probe"
    with open(probe, "w", encoding="utf-8"):
        pass
    mode = os.stat(probe).st_mode & 0o777
    probe.unlink()
    return mode
