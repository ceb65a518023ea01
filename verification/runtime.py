"""Running for real: checkpoints, resume, particle frames (npz/vtu/pvd), signals, run.log.

A case's SPH time loop calls :func:`run_sph` instead of ``Simulation.run``. Without a
:class:`RunContext` (tests, ``pytest verification/``) it is exactly ``Simulation.run``.
Inside ``with run_context(ctx):`` (the command lines) it also

* writes a checkpoint ``DIR/checkpoints/LABEL.npz`` every ``checkpoint_minutes`` of
  wall time, when the run ends, when it goes unstable (the last good state) and on
  Ctrl-C / SIGTERM (then stops with :class:`RunInterrupted`). Each write is atomic
  (:func:`sph2d.io.save_checkpoint`): a SIGKILL mid-write leaves the previous one;
* with ``resume=True`` continues from that checkpoint: the case rebuilds the same
  simulation (deterministically: same parameters, same relaxation), then
  :meth:`sph2d.Simulation.restore` replaces its state and the case's own samples are
  restored from the checkpoint, so the resumed run gives the same numbers, bit for bit,
  as an uninterrupted one (``tests/test_resume.py`` kills a run with SIGKILL to check);
* writes particle frames every ``snapshot_interval`` of simulated time, at the case's
  own sampling times (so frames never change the trajectory): ``DIR/snapshots/LABEL/
  frame_NNNNN.npz`` and, with ``vtk``, ``DIR/vtk/LABEL/frame_NNNNN.vtu``, the walls in
  ``DIR/vtk/LABEL_walls.vtu`` and the time collection ``DIR/vtk/LABEL.pvd`` for ParaView;
* logs what the run decided (relaxation, gate opening, binding time-step limits,
  checkpoints) to ``DIR/run.log`` through the ``muddy`` and ``sph2d`` loggers.

Checkpoints hold a pickle of the case's samples: they are trusted files written by
this program, not an exchange format.
"""
from __future__ import annotations

import contextlib
import contextvars
import logging
import math
import pickle
import signal
import time
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

__all__ = ["RunContext", "RunInterrupted", "ResumeError", "run_context", "run_sph", "LOGGER",
           "current_context"]

LOGGER = logging.getLogger("muddy")
"""Logger of run decisions; :func:`run_context` sends it to ``DIR/run.log``."""

_CURRENT: contextvars.ContextVar = contextvars.ContextVar("muddy_run_context", default=None)


class RunInterrupted(RuntimeError):
    """Ctrl-C or SIGTERM: the checkpoint is written; ``--resume DIR`` continues."""


class ResumeError(ValueError):
    """A checkpoint that does not belong to this case and these parameters."""


@dataclass
class RunContext:
    """Where and how a command-line run writes (see the module docstring)."""

    out_dir: Path
    output: object                    # verification.casefile.OutputOptions
    fingerprint: str                  # case name and resolved parameters
    resume: bool = False
    progress: bool = True
    stop_signal: int | None = None
    stepping: bool = False            # inside run_sph's loop: signals wait for a safe point

    @property
    def checkpoint_dir(self) -> Path:
        return Path(self.out_dir) / "checkpoints"


def current_context() -> RunContext | None:
    return _CURRENT.get()


@contextlib.contextmanager
def run_context(ctx: RunContext):
    """Install ``ctx`` (signal handlers, ``run.log``) for the duration of a run."""
    out_dir = Path(ctx.out_dir)
    handler = logging.FileHandler(out_dir / "run.log", encoding="utf-8")
    handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(name)s: %(message)s"))
    loggers = (LOGGER, logging.getLogger("sph2d"))
    for logger in loggers:
        logger.addHandler(handler)
        logger.setLevel(logging.INFO)

    def on_signal(number, frame):
        if ctx.stepping:          # stop at the end of the current step, after a checkpoint
            ctx.stop_signal = number
            return
        raise RunInterrupted(f"stopped by {signal.Signals(number).name} before the SPH time "
                             "loop (no checkpoint to write yet)")

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    token = _CURRENT.set(ctx)
    try:
        yield ctx
    finally:
        _CURRENT.reset(token)
        for number, old in previous.items():
            signal.signal(number, old)
        for logger in loggers:
            logger.removeHandler(handler)
        handler.close()


class _Frames:
    """Particle frames at the sampling times, every ``interval`` of simulated time."""

    def __init__(self, ctx: RunContext, label: str):
        self.interval = float(ctx.output.snapshot_interval)
        self.vtk = bool(ctx.output.vtk)
        self.npz_dir = Path(ctx.out_dir) / "snapshots" / label
        self.vtk_dir = Path(ctx.out_dir) / "vtk"
        self.label = label
        self.written = []         # (time, file stem)
        self.next_time = 0.0

    def state(self) -> dict:
        return {"written": list(self.written), "next_time": self.next_time}

    def restore(self, saved: dict) -> None:
        self.written, self.next_time = list(saved["written"]), float(saved["next_time"])

    def maybe_write(self, sim) -> None:
        from sph2d.io import atomic_savez, write_vtu, write_wall_vtu

        if self.interval <= 0.0 or sim.time < self.next_time - 1e-9 * max(1.0, self.interval):
            return
        stem = f"frame_{len(self.written):05d}"
        snapshot = sim.snapshot()
        self.npz_dir.mkdir(parents=True, exist_ok=True)
        atomic_savez(self.npz_dir / f"{stem}.npz", snapshot)
        if self.vtk:
            (self.vtk_dir / self.label).mkdir(parents=True, exist_ok=True)
            write_vtu(self.vtk_dir / self.label / f"{stem}.vtu", snapshot)
            if not self.written:
                write_wall_vtu(self.vtk_dir / f"{self.label}_walls.vtu", snapshot["wall_positions"])
        self.written.append((float(sim.time), stem))
        # the next multiple of the interval (an output time may sit a hair below one)
        self.next_time = (math.floor(sim.time / self.interval + 1e-6) + 1) * self.interval
        if self.vtk:
            self.write_collection()

    def write_collection(self) -> None:
        from sph2d.io import write_pvd

        if self.vtk and self.written:
            write_pvd(self.vtk_dir / f"{self.label}.pvd",
                      [(t, f"{self.label}/{stem}.vtu") for t, stem in self.written])


def _binding_limit(sim) -> str:
    """Which term of eq. (19) set the next dt: acoustic, viscous or boundary (the implicit
    viscous path drops the viscous term, ``sph2d.Simulation.binding_limit``)."""
    return sim.binding_limit


def _restore_samples(keep: dict, saved: dict) -> None:
    for key, value in saved.items():
        target = keep[key]
        if isinstance(target, dict):
            target.clear()
            target.update(value)
        else:
            target[:] = value


def run_sph(label: str, sim, t_end: float, output_times, on_output, keep: dict,
            progress: bool = False) -> None:
    """``sim.run(t_end, output_times, on_output)`` with checkpoints, frames and resume.

    ``keep`` maps names to the mutable containers (lists, dicts) in which ``on_output``
    collects the case's samples; they are saved in every checkpoint and restored, in
    place, on resume.
    """
    ctx = current_context()
    if ctx is None:
        sim.run(t_end, output_times=output_times, on_output=on_output, progress=progress)
        return
    from sph2d import SimulationUnstable
    from sph2d.io import load_checkpoint, save_checkpoint, save_snapshot

    ctx.checkpoint_dir.mkdir(parents=True, exist_ok=True)
    checkpoint = ctx.checkpoint_dir / f"{label}.npz"
    fingerprint = f"{ctx.fingerprint}|{label}"
    frames = _Frames(ctx, label)
    binding = Counter()
    resumed = False
    if ctx.resume and checkpoint.is_file():
        state, extra, saved_fingerprint = load_checkpoint(checkpoint)
        if saved_fingerprint != fingerprint:
            raise ResumeError(f"{checkpoint} was written for other parameters or another case; "
                              "resume with the case file the run started with")
        saved = pickle.loads(extra)
        sim.restore(state)
        _restore_samples(keep, saved["keep"])
        frames.restore(saved["frames"])
        binding.update(saved["binding"])
        for stale in ctx.checkpoint_dir.glob(f".{label}.npz.*.tmp"):   # a write cut by SIGKILL
            stale.unlink()
        LOGGER.info("%s: resumed from %s at t = %.6g s, step %d%s", label, checkpoint.name,
                    sim.time, sim.step_count, " (already finished)" if saved["finished"] else "")
        if saved["finished"]:
            return
        resumed = True

    def write_checkpoint(finished: bool, why: str) -> None:
        payload = pickle.dumps({"keep": keep, "frames": frames.state(), "binding": dict(binding),
                                "finished": finished})
        save_checkpoint(checkpoint, sim, payload, fingerprint)
        LOGGER.info("%s: checkpoint (%s) at t = %.6g s, step %d", label, why, sim.time,
                    sim.step_count)

    def output(s):
        on_output(s)
        frames.maybe_write(s)

    interval_s = 60.0 * float(ctx.output.checkpoint_minutes)
    last_checkpoint = time.perf_counter()

    def on_step(s):
        nonlocal last_checkpoint
        binding[_binding_limit(s)] += 1
        if ctx.stop_signal is not None:
            write_checkpoint(False, signal.Signals(ctx.stop_signal).name)
            raise RunInterrupted(f"{label} stopped by {signal.Signals(ctx.stop_signal).name} at "
                                 f"t = {s.time:.6g} s; checkpoint written")
        if time.perf_counter() - last_checkpoint >= interval_s:
            write_checkpoint(False, f"every {ctx.output.checkpoint_minutes:g} min")
            last_checkpoint = time.perf_counter()

    LOGGER.info("%s: time loop from t = %.6g s to %.6g s, viscous terms %s, dt limits now %s (binding: %s)",
                label, sim.time, t_end, sim.params.viscous_integration,
                {k: f"{v:.3g} s" for k, v in sim.dt_limits.items()}, sim.binding_limit)
    ctx.stepping = True
    try:
        sim.run(t_end, output_times=output_times, on_output=output, progress=progress,
                on_step=on_step, emit_initial=not resumed)
    except SimulationUnstable as error:
        ctx.stepping = False
        write_checkpoint(False, "unstable: last good state")
        frames.npz_dir.mkdir(parents=True, exist_ok=True)
        save_snapshot(frames.npz_dir / "last_good.npz", sim)
        LOGGER.error("%s: %s", label, error)
        raise
    finally:
        ctx.stepping = False
    write_checkpoint(True, "end of run")
    total = sum(binding.values()) or 1
    LOGGER.info("%s: %d steps; binding dt limit (eq. 19): %s", label, sim.step_count,
                ", ".join(f"{name} {100 * count / total:.1f} %" for name, count in binding.most_common()))
