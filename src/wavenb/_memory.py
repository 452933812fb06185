"""Frequency chunks that keep the working memory of a sweep bounded.

A sweep over ``F`` frequencies of a cell whose one frequency needs ``b`` bytes runs in chunks
of ``max(1, budget // b)`` frequencies, so that its peak memory is about the budget, whatever
``F``.  The budget is :data:`DEFAULT_BUDGET`, or the environment variable ``WAVENB_MEMORY``
(bytes, with an optional suffix ``K``, ``M``, ``G``).  Where even one frequency does not fit in
the memory this process can have, :func:`frequency_chunks` raises :class:`MemoryError` with
the cell's size and what would fit.
"""

from __future__ import annotations

import os
import resource
from collections.abc import Callable, Iterator, Sequence

DEFAULT_BUDGET = 512 * 2**20
"""Working memory a sweep aims at when ``WAVENB_MEMORY`` is not set: 512 MiB."""

_SUFFIX = {"": 1, "K": 2**10, "M": 2**20, "G": 2**30}


def memory_budget() -> int:
    """The sweep budget in bytes: ``WAVENB_MEMORY`` if set, else :data:`DEFAULT_BUDGET`.

    Raises
    ------
    ValueError
        If ``WAVENB_MEMORY`` is not a positive size such as ``2e9`` or ``800M``.
    """
    text = os.environ.get("WAVENB_MEMORY", "").strip().upper()
    if not text:
        return DEFAULT_BUDGET
    unit = text[-1] if text[-1] in "KMG" else ""
    try:
        value = float(text[: len(text) - len(unit)]) * _SUFFIX[unit]
    except ValueError:
        value = -1.0
    if not value >= 1:
        raise ValueError(f"WAVENB_MEMORY must be a positive size in bytes such as 2e9 or 800M, "
                         f"got {os.environ['WAVENB_MEMORY']!r}")
    return int(value)


def available_memory() -> int:
    """Bytes this process can still allocate: the smaller of the free physical memory
    (``MemAvailable``) and what the address-space limit (``ulimit -v``) leaves."""
    limit = 1 << 62
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    limit = int(line.split()[1]) * 1024
                    break
    except OSError:  # pragma: no cover - not Linux
        pass
    soft, _ = resource.getrlimit(resource.RLIMIT_AS)
    if soft != resource.RLIM_INFINITY:
        try:
            with open("/proc/self/statm") as f:
                used = int(f.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
        except OSError:  # pragma: no cover
            used = 0
        limit = min(limit, soft - used)
    return max(limit, 0)


def frequency_chunks(count: int, per_frequency: int, what: str,
                     fits: Callable[[int], str] | None = None) -> Iterator[slice]:
    """Slices of ``range(count)`` whose working memory stays near the budget.

    Parameters
    ----------
    count : int
        Number of frequencies.
    per_frequency : int
        Working memory of one frequency in bytes.
    what : str
        What is being computed, for the error (e.g. ``"the waves of a cell with 216 DOFs,
        108 per face"``).
    fits : callable, optional
        ``fits(bytes)`` describes what would fit in that many bytes, for the error.

    Yields
    ------
    slice
        Consecutive chunks covering ``0 … count − 1``.

    Raises
    ------
    MemoryError
        If one frequency needs more than :func:`available_memory`.

    Examples
    --------
    >>> from wavenb._memory import frequency_chunks
    >>> [(s.start, s.stop) for s in frequency_chunks(5, 2**28, "x")]   # 256 MiB each
    [(0, 2), (2, 4), (4, 5)]
    """
    free = available_memory()
    if per_frequency > free:
        hint = f"; {fits(free)}" if fits is not None else ""
        raise MemoryError(f"{what} needs about {per_frequency / 2**30:.3g} GiB for one "
                          f"frequency, and this process can have {free / 2**30:.3g} GiB{hint}")
    step = max(1, min(memory_budget(), free) // max(per_frequency, 1))
    for start in range(0, count, step):
        yield slice(start, min(start + step, count))


def map_chunks(fn: Callable, arguments: Sequence[tuple], executor=None) -> list:
    """``[fn(*a) for a in arguments]``, in this process or on ``executor``.

    ``executor`` is anything with ``submit(fn, *args)`` returning a future with
    ``result()``: a :class:`concurrent.futures.Executor`, or a ``dask.distributed.Client``.
    The results come back in the order of ``arguments``.

    Examples
    --------
    >>> from concurrent.futures import ThreadPoolExecutor
    >>> from wavenb._memory import map_chunks
    >>> with ThreadPoolExecutor(2) as pool:
    ...     map_chunks(pow, [(2, 3), (3, 2)], pool)
    [8, 9]
    """
    if executor is None:
        return [fn(*a) for a in arguments]
    if not callable(getattr(executor, "submit", None)):
        raise ValueError(f"executor must have a submit method (a concurrent.futures.Executor "
                         f"or a dask.distributed.Client), got {executor!r}")
    futures = [executor.submit(fn, *a) for a in arguments]
    return [future.result() for future in futures]
