"""The one batch mechanism of the engine.

Every public engine function takes joint states of shape ``(n,)`` (one state) or ``(N, n)``
(N states), and a model whose body parameters are either one robot (``mass`` of shape ``(n,)``)
or P edited copies of it (``mass`` of shape ``(P, n)``, see :meth:`RobotModel.stack`). The
decorator :func:`batched` turns every state argument into a ``(B, n)`` array, checks its shape
and values once, broadcasts the state batch against the parameter batch, calls the algorithm,
and removes the batch axis again when nothing was batched. The algorithms themselves are written
once, for ``(B, ...)`` arrays, with no ``if batched`` branch anywhere.
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
import math
import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np

from .errors import DynamicsError, StateError, subject

# The state arguments whose meaning and unit messages say (``engine.what.<name>``: "θ (rad or m)").
_STATE_UNITS = frozenset({"q", "qd", "qdd", "tau", "f_ext", "x", "z"})


def as_numbers(
    value: Any, what: str, error: type[DynamicsError] = StateError, who: Any = None
) -> np.ndarray:
    """``value`` as a float array, or ``error`` naming ``what`` (and ``who``) if it is not made
    of numbers. ``what`` is a quantity (``"mass_kg"``, worded by ``engine.what.mass_kg``) or a
    name shown as is; ``who`` the error's subject (see :mod:`app.dynamics.errors`).

    Strings are refused even when they spell a number: a state or a mass typed as text is a
    mistake to report, not to guess.
    """
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError):
        raise error("not_numbers", who=who, what=what, got=type(value).__name__) from None
    if arr.dtype.kind not in "biuf":
        got = f"{type(value).__name__} {_short(value)}"
        raise error("not_numbers", who=who, what=what, got=got)
    return arr.astype(float, copy=False)


def _listed(sizes: dict[str, int]) -> list[tuple[str, int]]:
    return list(sizes.items())


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


SMALL = 64
"""Up to this many numbers, an array is checked for NaN and inf in Python (~0.5 µs for one
state) rather than by numpy's ufunc (~2.5 µs of call overhead whatever the size): every
public engine call checks each of its states."""


def _all_finite(arr: np.ndarray) -> bool:
    if arr.size <= SMALL:
        return all(map(math.isfinite, arr.ravel().tolist()))
    return bool(np.isfinite(arr).all())


def as_state(value: Any, name: str, width: int) -> tuple[np.ndarray, bool]:
    """Check one state argument and return it as a ``(B, width)`` float array.

    Returns:
        The array and whether the caller gave a single state (1-D input).

    Raises:
        StateError: wrong type, wrong shape, NaN or inf, with the argument named.
    """
    what = name if name in _STATE_UNITS else None
    who = subject("state", name)
    if type(value) is np.ndarray and value.dtype == np.float64:
        arr = value  # the common case, already numbers
    elif value is None:
        raise StateError("state_required", who=who, what=what or name)
    else:
        arr = as_numbers(value, what or name, who=who)
    if arr.ndim == 1 and arr.shape[0] == width:
        single = True
        arr = arr[None, :]
    elif arr.ndim == 2 and arr.shape[1] == width and arr.shape[0] >= 1:
        single = False
    else:
        raise StateError("state_shape", who=who, what=what or name, width=width, shape=arr.shape)
    if not _all_finite(arr):
        bad = np.argwhere(~np.isfinite(arr))[0]
        if single:
            raise StateError("state_not_finite", who=who, what=what or name, index=int(bad[1]))
        raise StateError(
            "states_not_finite", who=who, what=what or name, state=int(bad[0]), index=int(bad[1])
        )
    return arr, single


# Large batches run in chunks of this many states (the arrays of one chunk stay in the CPU
# cache), spread over a small pool of threads (numpy releases the GIL inside its loops).
CHUNK = 2048
WORKERS = max(1, min(4, os.cpu_count() or 1))
_pool: ThreadPoolExecutor | None = None


def _get_pool() -> ThreadPoolExecutor:
    global _pool
    if _pool is None:
        _pool = ThreadPoolExecutor(max_workers=WORKERS, thread_name_prefix="dynamics")
    return _pool


def _concat(parts: list) -> Any:
    """Join chunk results along their batch axis (arrays, tuples, dataclasses)."""
    first = parts[0]
    if isinstance(first, np.ndarray):
        return np.concatenate(parts, axis=0)
    if isinstance(first, tuple):
        return tuple(_concat([p[i] for p in parts]) for i in range(len(first)))
    if dataclasses.is_dataclass(first):
        return dataclasses.replace(
            first,
            **{
                f.name: _concat([getattr(p, f.name) for p in parts])
                for f in dataclasses.fields(first)
                if f.init
            },
        )
    return first


def _drop_batch_axis(out: Any) -> Any:
    """Remove the leading batch axis of every array in an algorithm's result."""
    if isinstance(out, np.ndarray):
        return out[0]
    if isinstance(out, tuple):
        return tuple(_drop_batch_axis(o) for o in out)
    if dataclasses.is_dataclass(out):
        return dataclasses.replace(
            out,
            **{
                f.name: _drop_batch_axis(getattr(out, f.name))
                for f in dataclasses.fields(out)
                if f.init
            },
        )
    return out


_FLOAT64 = np.dtype(np.float64)


def _one_state(args: tuple, widths: list, n: int) -> list | None:
    """``args`` as (1, width) views when each is one finite float64 state of its width (or
    None where ``widths`` — (width, optional) pairs — says it may be); otherwise None, and the full checks of :func:`as_state` run (and say what is wrong).

    One sum stands for the NaN / inf test of all of them (a NaN or inf makes it non-finite);
    a sum that overflows from finite numbers only sends the call down the full checks."""
    out = []
    numbers = []
    for value, (width, optional) in zip(args, widths, strict=False):
        if value is None and optional:
            out.append(None)
            continue
        if type(value) is not np.ndarray or value.dtype is not _FLOAT64:
            return None
        if value.shape != ((n,) if width == "n" else (width,)):
            return None
        numbers += value.tolist()
        out.append(value[None])
    if not math.isfinite(sum(numbers)):
        return None
    return out


def batched(**state_widths: int | str) -> Callable:
    """Decorate an algorithm ``f(model, ...)`` written for ``(B, width)`` state arrays.

    Args:
        state_widths: for each state argument, its width: an int, or ``"n"`` for the number of
            joints of the model. An argument whose value is ``None`` is passed through.

    The decorated function accepts ``(width,)`` or ``(N, width)`` for each of them, checks them
    (:func:`as_state`), broadcasts all batch sizes (including the model's parameter batch P)
    to one B, and returns results without the batch axis when no input was batched.
    """

    def decorate(core: Callable) -> Callable:
        signature = inspect.signature(core).parameters
        params = list(signature)
        positions = {name: params.index(name) for name in state_widths}
        optional = {name for name in state_widths if signature[name].default is None}

        # The states that may come positionally, in order, right after the model: the common
        # call (one robot, one state per argument) is checked by :func:`_one_state` alone.
        leading = []
        for name in params[1:]:
            if name not in state_widths:
                break
            leading.append((state_widths[name], name in optional))

        @functools.wraps(core)
        def wrapper(model, *args, **kwargs):
            if not kwargs and model.param_batch is None and 0 < len(args) <= len(leading):
                one = _one_state(args, leading, model.n)
                if one is not None:
                    return _drop_batch_axis(core(model, *one))
            args = list(args)
            single = model.param_batch is None
            sizes = set() if single else {model.param_batch}
            checked = {}
            for name, width in state_widths.items():
                pos = positions[name] - 1  # position among *args (model is first)
                if pos < len(args):
                    value = args[pos]
                elif name in kwargs:
                    value = kwargs[name]
                elif name in optional:
                    continue
                else:
                    raise StateError("missing_argument", function=core.__name__, argument=name)
                if value is None and name in optional:
                    continue
                w = model.n if width == "n" else width
                arr, was_single = as_state(value, name, w)
                single = single and was_single
                if arr.shape[0] != 1:
                    sizes.add(arr.shape[0])
                checked[name] = (pos, arr)
            if len(sizes) > 1:
                sizes = {k: v[1].shape[0] for k, v in checked.items()}
                if model.param_batch is None:
                    raise StateError("batch_sizes", sizes=_listed(sizes))
                raise StateError(
                    "batch_sizes_model", sizes=_listed(sizes), copies=model.param_batch
                )
            B = sizes.pop() if sizes else 1
            for name, (pos, arr) in checked.items():
                if arr.shape[0] != B:
                    arr = np.broadcast_to(arr, (B, arr.shape[1]))
                if pos < len(args):
                    args[pos] = arr
                else:
                    kwargs[name] = arr
            if B <= CHUNK or model.param_batch is not None:
                out = core(model, *args, **kwargs)
                return _drop_batch_axis(out) if single else out

            def run(lo: int):
                a, kw = list(args), dict(kwargs)
                for name, (pos, _) in checked.items():
                    if pos < len(a):
                        a[pos] = a[pos][lo : lo + CHUNK]
                    else:
                        kw[name] = kw[name][lo : lo + CHUNK]
                return core(model, *a, **kw)

            return _concat(list(_get_pool().map(run, range(0, B, CHUNK))))

        wrapper.core = core  # the unchecked (B, width) version, for the engine's own use
        return wrapper

    return decorate
