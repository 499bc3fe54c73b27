"""The one read-only array helper: results, systems, grids and modes are immutable."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, DTypeLike, NDArray

__all__ = ["readonly_array"]


def readonly_array(values: ArrayLike, dtype: DTypeLike = float) -> NDArray[Any]:
    """A copy of ``values`` as ``dtype`` that cannot be written."""
    out: NDArray[Any] = np.array(values, dtype=dtype)
    out.setflags(write=False)
    return out
