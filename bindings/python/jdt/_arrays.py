"""Checks for numpy arrays that cross into C without a copy."""
from __future__ import annotations

import numpy as np

from ._jdt_cffi import ffi


def as_rows3(name: str, a, n: int | None = None) -> np.ndarray:
    """A C-contiguous float64 array of shape (N, 3) (or (3,), seen as (1, 3)).

    Non-arrays (lists, tuples) are converted; an ndarray must already be
    float64 (TypeError otherwise) and C-contiguous of the right shape
    (ValueError otherwise), so that it is passed to C without a copy.
    """
    if not isinstance(a, np.ndarray):
        a = np.asarray(a, dtype=np.float64)
    if a.dtype != np.float64:
        raise TypeError(f"{name}: dtype {a.dtype}, expected float64")
    if a.ndim == 1:
        a = a.reshape(1, -1)
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"{name}: shape {a.shape}, expected (N, 3) or (3,)")
    if n is not None and a.shape[0] != n:
        raise ValueError(f"{name}: {a.shape[0]} rows, expected {n} like q")
    if not a.flags.c_contiguous:
        raise ValueError(f"{name}: array is not C-contiguous")
    return a


def ptr(a: np.ndarray, ctype: str = "double *"):
    """A cdata pointer into a's buffer (no copy; the caller keeps a alive)."""
    return ffi.cast(ctype, ffi.from_buffer(a, require_writable=False))
