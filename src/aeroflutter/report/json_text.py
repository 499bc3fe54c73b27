"""Standard JSON text of results: never NaN or Infinity."""

from __future__ import annotations

import json
from typing import Any

import numpy as np

__all__ = ["strict_json"]


def _finite(value: Any) -> Any:
    """``value`` with every non-finite float replaced by None (JSON null)."""
    if isinstance(value, float):
        return value if np.isfinite(value) else None
    if isinstance(value, dict):
        return {key: _finite(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(item) for item in value]
    return value


def strict_json(data: dict[str, Any]) -> str:
    """Standard JSON: a non-finite number becomes null (never NaN or Infinity)."""
    return json.dumps(_finite(data), indent=2, allow_nan=False)
