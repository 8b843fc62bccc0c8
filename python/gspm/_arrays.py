"""Argument checks shared by the functions: arrays become contiguous 1-D float64."""

import numpy as np


def as_float_array(name, values):
    """``values`` as a contiguous 1-D float64 array; integers and floats are converted
    (a non-contiguous array is copied), any other dtype is refused with ValueError."""
    a = np.asarray(values)
    if a.dtype.kind not in "iuf":
        raise ValueError(
            f"{name}: dtype {a.dtype} is not a float or integer type (gspm reads numbers)"
        )
    if a.ndim != 1:
        raise ValueError(f"{name}: shape {a.shape}; a 1-D array (one value per particle)")
    return np.ascontiguousarray(a, dtype=np.float64)
