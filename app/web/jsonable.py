"""Numbers to JSON: the engine's arrays as lists, and no NaN or ±inf ever sent."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from app.dynamics import DynamicsError


def finite_json(value: Any) -> Any:
    """``value`` with numpy arrays and scalars as lists and floats, ±inf and NaN as None."""
    if isinstance(value, dict):
        return {k: finite_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite_json(v) for v in value]
    if isinstance(value, np.ndarray):
        return finite_json(value.tolist())
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    return value


def result(array: Any, what: str) -> Any:
    """An engine result as JSON (a float or nested lists), refused if it is not finite.

    Finite inputs can still overflow (θ̇ = 1e200 squares to inf): that is the request's fault,
    so it is an engine error (422) naming the quantity, not a 500 from the JSON encoder.
    """
    a = np.asarray(array, dtype=float)
    if not np.isfinite(a).all():
        raise DynamicsError("result_overflow", what=what)
    return float(a) if a.ndim == 0 else a.tolist()
