"""All cores, deterministically: every sph2d kernel runs serially or on numba's threads and
gives the same bits either way.

How the bits stay the same:

* per-particle loops (a fluid particle's own fields, its wall pairs) write only that
  particle: any thread may take any particle;
* pair loops write both particles of a pair. They run cell by cell in *colour classes*:
  cell (cx, cy) has colour (cx mod 3) + 3 (cy mod 3); the pairs of a cell touch only that
  cell and its neighbours, so two cells of one colour never touch the same particle
  (:func:`sph2d.implicit.cell_colour_schedule`). The colours run one after the other,
  the cells of one colour in parallel, each cell's pairs in their fixed order: every
  particle receives its contributions in the same order whatever the thread count;
* sums over particles (kinetic energy, conjugate-gradient dot products) are summed in
  blocks of fixed length (:data:`BLOCK`), then the block sums in order.

Each kernel is compiled twice from one source (:func:`twin_kernel`): without
``parallel`` (``prange`` is then ``range``) and with it; calls take the parallel one when
more than one thread is asked for. The two follow the same order, so they agree bit for
bit (``tests/sph2d/test_threads.py`` compares every array on 1 and 2 threads). The serial
twin has no thread start-up cost, which matters for small runs.

The thread count: :func:`set_threads` (the command lines' ``--threads N``), else
``NUMBA_NUM_THREADS`` if it is set in the environment, else 1.
"""
from __future__ import annotations

import os
import types

import numba

__all__ = ["twin_kernel", "set_threads", "threads", "BLOCK"]

BLOCK = 2048
"""Block length of the ordered sums over particles."""

_threads = None


def _default_threads() -> int:
    value = os.environ.get("NUMBA_NUM_THREADS")
    if value is None:
        return 1
    try:
        return max(1, min(int(value), numba.config.NUMBA_NUM_THREADS))
    except ValueError:
        return 1


def threads() -> int:
    """The number of threads sph2d's kernels use now."""
    global _threads
    if _threads is None:
        _threads = _default_threads()
        if _threads > 1:
            numba.set_num_threads(_threads)
    return _threads


def set_threads(count: int) -> int:
    """Use ``count`` threads (1 = serial); at most numba's pool size (NUMBA_NUM_THREADS,
    default the number of cores). Returns the count."""
    global _threads
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise ValueError(f"threads must be an integer >= 1, got {count!r}")
    limit = numba.config.NUMBA_NUM_THREADS
    if count > limit:
        raise ValueError(f"threads = {count} exceeds numba's thread pool of {limit} "
                         "(set NUMBA_NUM_THREADS before starting Python to raise it)")
    numba.set_num_threads(count)
    _threads = count
    return count


def _renamed(func, suffix: str):
    """A copy of ``func`` under another name, so that numba caches its compilation apart
    (a cache entry is keyed by the function's qualified name, not by its flags)."""
    code = func.__code__.replace(co_name=func.__name__ + suffix,
                                 co_qualname=func.__qualname__ + suffix)
    clone = types.FunctionType(code, func.__globals__, func.__name__ + suffix, func.__defaults__,
                               func.__closure__)
    clone.__qualname__ = func.__qualname__ + suffix
    clone.__module__ = func.__module__
    clone.__doc__ = func.__doc__
    return clone


class TwinKernel:
    """A kernel compiled serially and in parallel from one source; called from Python."""

    def __init__(self, func):
        self.__wrapped__ = func
        self.__doc__ = func.__doc__
        self.__name__ = func.__name__
        self.serial = numba.njit(cache=True)(func)
        self.parallel = numba.njit(cache=True, parallel=True)(_renamed(func, "_parallel"))

    def __call__(self, *args):
        if threads() > 1:
            return self.parallel(*args)
        return self.serial(*args)

    def __repr__(self):
        return f"<sph2d twin kernel {self.__name__}>"


def twin_kernel(func):
    """Decorator: compile ``func`` as a serial and a parallel numba kernel (see the module)."""
    return TwinKernel(func)
