"""Argument checks shared by the wavenb modules (private).

Every check raises :class:`ValueError` with a message that names the parameter and the rule
it breaks (``"EI must be positive, got -1.0"``), and returns the validated value.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "check_finite",
    "check_positive",
    "check_nonnegative",
    "check_int",
    "check_positive_int",
    "check_instance",
    "check_finite_array",
    "as_frequencies",
    "check_nonnegative_int",
    "check_real_array",
]


def check_finite(name: str, value: float) -> float:
    """``value`` as a finite Python float (booleans and strings are rejected)."""
    if isinstance(value, (bool, np.bool_, str, bytes)):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return value


def check_positive(name: str, value: float) -> float:
    """``value`` as a finite float ``> 0``."""
    value = check_finite(name, value)
    if value <= 0.0:
        raise ValueError(f"{name} must be positive, got {value!r}")
    return value


def check_nonnegative(name: str, value: float) -> float:
    """``value`` as a finite float ``≥ 0``."""
    value = check_finite(name, value)
    if value < 0.0:
        raise ValueError(f"{name} must be non-negative, got {value!r}")
    return value


def check_int(name: str, value: Any, minimum: int = 0, even: bool = False) -> int:
    """``value`` as an ``int ≥ minimum`` (and even, if asked): the one check of a count.

    It must be a Python or NumPy integer: not a bool, and not a float, even an integral one
    (``3.0`` is refused, as a wrong type is a mistake worth saying).  The message names
    ``name``: "a non-negative integer" (``minimum`` 0), "a positive integer" (1), otherwise
    "an integer ≥ minimum"; "even" is said where asked.
    """
    kind = "even integer" if even else "integer"
    if minimum == 0:
        want = f"a non-negative {kind}"
    elif minimum == 1:
        want = f"a positive {kind}"
    else:
        want = f"an {kind} ≥ {minimum}"
    if (isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum
            or (even and value % 2)):
        raise ValueError(f"{name} must be {want}, got {value!r}")
    return int(value)


def check_positive_int(name: str, value: Any) -> int:
    """``value`` as an ``int ≥ 1`` (:func:`check_int`)."""
    return check_int(name, value, minimum=1)


def check_instance(name: str, value: Any, cls: type) -> Any:
    """``value`` itself if it is an instance of ``cls``."""
    if not isinstance(value, cls):
        raise ValueError(f"{name} must be a {cls.__name__}")
    return value


def check_finite_array(name: str, value: ArrayLike) -> NDArray:
    """``value`` as a numeric array with only finite entries."""
    arr = np.asarray(value)
    if arr.dtype.kind not in "biufc":
        raise ValueError(f"{name} must be numeric, got dtype {arr.dtype}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite")
    return arr


def as_frequencies(omega: ArrayLike, name: str = "omega", allow_zero: bool = False
                   ) -> NDArray[np.float64]:
    """Validate angular frequencies once, at a public boundary: a non-empty, finite, real array.

    Booleans, strings, complex values (even with a zero imaginary part) and NaN are refused,
    so that nothing is silently dropped; ``ω > 0`` unless ``allow_zero`` (then ``ω ≥ 0``).

    Raises
    ------
    ValueError
        Naming ``name`` and the rule that failed.
    """
    arr = np.asarray(omega)
    if arr.dtype.kind == "c":
        raise ValueError(f"{name} must be real (rad/s), got a complex array")
    if arr.dtype.kind not in "iuf":
        raise ValueError(f"{name} must be real numbers, got {omega!r}")
    arr = arr.astype(float)
    if arr.size == 0:
        raise ValueError(f"{name} must not be empty")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite")
    if allow_zero:
        if np.any(arr < 0):
            raise ValueError(f"{name} must be non-negative")
    elif np.any(arr <= 0):
        raise ValueError(
            f"{name} must be positive (the wave decomposition has no static limit; "
            "use the global finite-element model for ω = 0)")
    return arr


def check_nonnegative_int(name: str, value: Any) -> int:
    """``value`` as an ``int ≥ 0`` (:func:`check_int`)."""
    return check_int(name, value, minimum=0)


def check_real_array(name: str, value: ArrayLike) -> NDArray[np.float64]:
    """``value`` as a float array of finite real numbers.

    Complex values are refused even with a zero imaginary part (so that nothing is silently
    dropped), and so are booleans and strings.
    """
    arr = np.asarray(value)
    if arr.dtype.kind == "c":
        raise ValueError(f"{name} must be real, got a complex array")
    if arr.dtype.kind not in "iuf":
        raise ValueError(f"{name} must be real numbers, got {value!r}")
    arr = arr.astype(float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite")
    return arr
