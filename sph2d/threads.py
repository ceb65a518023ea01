"""All cores, deterministically: every sph2d kernel runs serially or on numba's threads and
gives the same bits either way.

How the bits stay the same:

* per-particle loops (a fluid particle's own fields, its wall pairs) write only that
  particle: any thread may take any particle;
* pair loops write both particles of a pair. Serially they scatter: pair after pair in
  pair-list order, each pair's term added to both particles. On threads they gather: each
  particle sums the terms of its own pairs (``PairList.rows``, in increasing pair index)
  with the same operations, so every particle receives the same terms in the same order
  as in the serial pass (:class:`PairKernel`). The gather computes each pair's term twice
  (once per particle), so 2 threads do as much work each as one serial pass: it pays where
  more cores are free (on the 2-core development machine, with the other core busy, 2
  threads measured 3.86 ms per step against 3.68 serially, ``benchmarks/sph_throughput.py
  --threads 1,2``), and it leaves the serial path as fast as it was (a colour-class scheme,
  cells coloured so that threads never share a particle, was tried first: it made the
  serial step 40 % slower). Loops that write wall particles
  (:func:`sph2d.boundaries.wall_stress`, the dummy walls) gather over each wall particle's
  pairs the same way;
* sums over particles (kinetic energy, conjugate-gradient dot products) are summed in
  blocks of fixed length (:data:`BLOCK`), then the block sums in order.

Per-particle kernels are compiled twice from one source (:func:`twin_kernel`): without
``parallel`` (``prange`` is then ``range``) and with it; pair loops are written twice
(:func:`pair_kernel`). Calls take the parallel version when more than one thread is asked
for; both follow the same order, so they agree bit for bit
(``tests/sph2d/test_threads.py`` compares every array on 1 and 2 threads). The serial
versions have no thread start-up cost, which matters for small runs.

The thread count: :func:`set_threads` (the command lines' ``--threads N``), else
``NUMBA_NUM_THREADS`` if it is set in the environment, else 1.
"""
from __future__ import annotations

import os
import types

import numba

__all__ = ["twin_kernel", "pair_kernel", "set_threads", "threads", "BLOCK"]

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


class PairKernel:
    """A loop over the fluid pair list, as a serial scatter and a threaded gather that give
    the same bits (see the module docstring); called as ``kernel(pairs, *args)`` with a
    :class:`sph2d.neighbours.PairList`. The scatter adds each pair's term to both of its
    particles in pair order; the gather visits each particle's pairs in the same order
    (``PairList.rows``) and adds the same terms with the same operations."""

    def __init__(self, serial, parallel, doc, by):
        self.serial, self.parallel, self.by = serial, parallel, by
        self.__doc__ = doc
        self.__name__ = serial.__name__.lstrip("_").replace("_scatter", "")

    def __call__(self, pairs, *args):
        if threads() > 1:
            offsets, pair = pairs.rows(pairs.n_particles)[::2] if self.by == "particles" else pairs.wall_rows()
            return self.parallel(offsets, pair, pairs.first, pairs.second, pairs.rx, pairs.ry, pairs.f, *args)
        return self.serial(pairs.count, pairs.first, pairs.second, pairs.rx, pairs.ry, pairs.f, *args)

    def __repr__(self):
        return f"<sph2d pair kernel {self.__name__}>"


def pair_kernel(serial, parallel, doc: str = "", by: str = "particles") -> PairKernel:
    """A pair loop from its serial scatter and threaded gather (see :class:`PairKernel`);
    ``by = "walls"``: a loop over fluid-wall pairs that writes the wall particles, gathered
    over each wall particle's pairs (``PairList.wall_rows``)."""
    return PairKernel(serial, parallel, doc, by)
