"""Running OpenFOAM: finding it, blockMesh, (decomposePar, mpirun,) interFoam, with progress.

:func:`openfoam_environment` finds interFoam on PATH and sets ``WM_PROJECT_DIR`` (the folder
holding ``etc/controlDict``, which every OpenFOAM tool reads at start) when it is not set:
Debian's package puts it in /usr/share/openfoam. :func:`run_openfoam` runs the tools in a
case folder, each with its log (``log.blockMesh``, ``log.interFoam``, ...), and shows one
progress line read from interFoam's ``Time = `` lines. A tool that fails raises
:class:`~verification.openfoam.errors.AdapterError` quoting the last line of its log.
"""
import glob
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

from .errors import INSTALL_HINT, AdapterError

__all__ = ["openfoam_environment", "run_openfoam", "run_tool", "last_line"]

_PROJECT_DIR_CANDIDATES = ("/usr/share/openfoam", "/usr/lib/openfoam/openfoam*", "/opt/openfoam*",
                           "/usr/lib/openfoam")


def _has_controldict(folder) -> bool:
    return folder is not None and Path(folder, "etc", "controlDict").is_file()


def _find_project_dir():
    for pattern in _PROJECT_DIR_CANDIDATES:
        for folder in sorted(glob.glob(pattern), reverse=True):
            if _has_controldict(folder):
                return folder
    try:   # a Debian package in another place: ask dpkg where it put etc/controlDict
        listing = subprocess.run(["dpkg", "-L", "openfoam"], capture_output=True, text=True, timeout=30).stdout
    except (OSError, subprocess.SubprocessError):
        return None
    for line in listing.splitlines():
        if line.endswith("/etc/controlDict"):
            return str(Path(line).parent.parent)
    return None


def openfoam_environment(threads: int = 1) -> dict:
    """The environment the OpenFOAM tools need, or AdapterError naming the package to install."""
    env = dict(os.environ)
    if shutil.which("interFoam", path=env.get("PATH")) is None:
        raise AdapterError(f"interFoam is not on PATH: install OpenFOAM ({INSTALL_HINT})")
    if not _has_controldict(env.get("WM_PROJECT_DIR")):
        folder = _find_project_dir()
        if folder is None:
            raise AdapterError("interFoam is on PATH but no OpenFOAM etc/controlDict was found: set "
                               f"WM_PROJECT_DIR to the folder that holds it, or reinstall ({INSTALL_HINT})")
        env["WM_PROJECT_DIR"] = folder
    if threads > 1:
        if shutil.which("mpirun", path=env.get("PATH")) is None:
            raise AdapterError(f"--threads {threads} needs mpirun: install OpenMPI (apt-get install openmpi-bin)")
        if hasattr(os, "geteuid") and os.geteuid() == 0:   # OpenMPI refuses root without these
            env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
            env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    return env


def last_line(log_path) -> str:
    """The last non-empty line of a log (what a failed tool said last)."""
    try:
        lines = [line.strip() for line in Path(log_path).read_text(errors="replace").splitlines() if line.strip()]
    except OSError:
        return "(no log)"
    return lines[-1] if lines else "(empty log)"


def _fatal_line(log_path) -> str:
    """The first line after '--> FOAM FATAL' (OpenFOAM's own reason), else the last line."""
    try:
        lines = [line.strip() for line in Path(log_path).read_text(errors="replace").splitlines()]
    except OSError:
        return "(no log)"
    for k, line in enumerate(lines):
        if "FOAM FATAL" in line:
            reason = next((later for later in lines[k + 1:] if later), "")
            return f"{line} {reason}".strip()
    return last_line(log_path)


def run_tool(command, case_dir, env, log_name, on_line=None) -> None:
    """Run ``command`` in ``case_dir``, its stdout and stderr into ``log_name``; raise on failure."""
    log_path = Path(case_dir) / log_name
    with log_path.open("w") as log:
        process = subprocess.Popen(command, cwd=case_dir, env=env, stdout=subprocess.PIPE,
                                   stderr=subprocess.STDOUT, text=True, bufsize=1)
        try:
            for line in process.stdout:
                log.write(line)
                if on_line is not None:
                    on_line(line)
            code = process.wait()
        except BaseException:
            process.kill()
            process.wait()
            raise
    if code != 0:
        raise AdapterError(f"{log_name.removeprefix('log.')} failed (exit {code}): {_fatal_line(log_path)} "
                           f"(log: {log_path})")


class _Progress:
    """One line on stderr: simulated time / t_end and wall seconds, from the ``Time = `` lines."""

    def __init__(self, t_end, enabled):
        self.t_end, self.enabled, self.start, self.shown = t_end, enabled, time.monotonic(), 0.0
        self.steps = 0

    def __call__(self, line):
        if not line.startswith("Time = "):
            return
        self.steps += 1
        now = time.monotonic()
        if self.enabled and (now - self.shown > 1.0):
            self.shown = now
            try:
                t = float(line.split("=", 1)[1])
            except ValueError:
                return
            sys.stderr.write(f"\rinterFoam: t = {t:.4g} / {self.t_end:g} s ({100 * t / self.t_end:3.0f} %), "
                             f"{self.steps} steps, {now - self.start:.0f} s")
            sys.stderr.flush()

    def done(self):
        if self.enabled:
            sys.stderr.write(f"\rinterFoam: t = {self.t_end:g} s done, {self.steps} steps, "
                             f"{time.monotonic() - self.start:.0f} s\n")


def run_openfoam(case_dir, t_end: float, threads: int = 1, progress: bool = True) -> dict:
    """blockMesh, then interFoam (serial) or decomposePar, mpirun -np N interFoam -parallel and
    reconstructPar; returns {"steps", "wall_s"} of interFoam."""
    env = openfoam_environment(threads)
    run_tool(["blockMesh"], case_dir, env, "log.blockMesh")
    meter = _Progress(t_end, progress)
    start = time.monotonic()
    if threads == 1:
        run_tool(["interFoam"], case_dir, env, "log.interFoam", on_line=meter)
    else:
        run_tool(["decomposePar"], case_dir, env, "log.decomposePar")
        run_tool(["mpirun", "--oversubscribe", "-np", str(threads), "interFoam", "-parallel"], case_dir, env,
                 "log.interFoam", on_line=meter)
        run_tool(["reconstructPar"], case_dir, env, "log.reconstructPar")
    wall = time.monotonic() - start
    meter.done()
    if not any(line.strip() == "End" for line in Path(case_dir, "log.interFoam").read_text().splitlines()[-20:]):
        raise AdapterError(f"interFoam stopped before t_end: {_fatal_line(Path(case_dir) / 'log.interFoam')}")
    return {"steps": meter.steps, "wall_s": wall}
