"""Compiling the numeric kernels: numba when installed, plain numpy otherwise.

A kernel is written once, in the subset of numpy that numba compiles. With
numba (``requirements.txt``) it runs compiled, cached on disk
(``cache=True``); without numba, or with ``NUMBA_DISABLE_JIT=1``, the same
source runs as numpy. Division follows numpy (``error_model="numpy"``:
x / 0 is inf or nan, as in the numpy run), so both runs compute the same
values, up to the order of long sums (docs/decisions.md).
"""

from __future__ import annotations

import os

try:
    import numba
except ImportError:  # pragma: no cover - numba is in requirements.txt
    numba = None

__all__ = ["COMPILED", "kernel", "cached_on_disk"]

#: True when the kernels are compiled by numba.
COMPILED = numba is not None and not numba.config.DISABLE_JIT


def kernel(function):
    """``function`` compiled by numba (cached), or itself without numba."""
    if numba is None:
        return function
    return numba.njit(cache=True, nogil=True, error_model="numpy")(function)


def cached_on_disk(dispatcher) -> bool:
    """Whether numba's on-disk cache has an index for the kernel ``dispatcher`` (a process would only load it).

    The one place that reads numba's private layout; False without numba or
    for another numba's layout (then a caller compiles, as after an install).
    """
    try:
        return os.path.exists(dispatcher._cache._cache_file._index_path)
    except AttributeError:
        return False
