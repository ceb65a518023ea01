"""Nothing lost: checkpoints, resume bit for bit, atomic writes under SIGKILL, SIGTERM,
unstable runs, refusal to overwrite, and the ParaView / animation outputs.

The resume tests run the real command line (``python -m sph2d run``) in subprocesses on
a coarse laigle-a (dp = 2 cm, 0.6 s, eq. 12, explicit and implicit viscosity, about 800 / 550
SPH steps, a few seconds each), kill
them at a random step after the gate opens, resume, and compare every output file and
every particle frame with an uninterrupted run, byte for byte / bit for bit. The step is
drawn at random per run and printed in the failure message, so a failure can be replayed.
"""
import filecmp
import random
import signal
import subprocess
import sys
import textwrap
import time
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import numpy as np
import pytest

import verification.__main__ as cli
from verification.casefile import OutputOptions, case_file_text
from verification.cases import CASES
from verification.overrides import apply_overrides

ROOT = Path(__file__).resolve().parents[1]
SMALL = ["dp=0.02", "t_end=0.6", "relax_steps=300", "momentum=eq12"]
INTEGRATIONS = ("explicit", "implicit")      # the paper's viscous step and sph2d.implicit
LABEL = "sph-eq12"
OUTPUTS = ("gauges.csv", "front.csv", "profiles.csv", "metrics.json")
KILLER = textwrap.dedent("""
    import os, signal, sys
    import sph2d.solver

    kill_at, how = int(sys.argv[1]), sys.argv[2]
    original_step = sph2d.solver.Simulation.step

    def step(self, dt=None):
        taken = original_step(self, dt)
        if self.step_count == kill_at:       # counts steps after the gate opens only
            os.kill(os.getpid(), signal.SIGKILL if how == "kill" else signal.SIGTERM)
        return taken

    sph2d.solver.Simulation.step = step
    from verification.__main__ import main_single_model
    sys.exit(main_single_model("sph", sys.argv[3:]))
""")


def _small_case_file(folder: Path, integration: str = "explicit") -> Path:
    case = CASES["laigle-a"]
    params = apply_overrides(case.parameters, SMALL + [f"viscous.integration={integration}"])
    output = OutputOptions(figures=False, snapshot_interval=0.1, vtk=True, checkpoint_minutes=0.0002)
    path = folder / "small.toml"
    path.write_text(case_file_text(case, params, output))
    return path


def _run(args, timeout=300):
    return subprocess.run([sys.executable, *args], cwd=ROOT, capture_output=True, text=True,
                          timeout=timeout)


@pytest.fixture(scope="module", params=INTEGRATIONS)
def uninterrupted(request, tmp_path_factory):
    """(case file, run folder, SPH steps after the gate opened) of an uninterrupted run,
    explicit (~800 steps) and implicit (~550 steps) viscosity."""
    import json

    folder = tmp_path_factory.mktemp(f"uninterrupted-{request.param}")
    case_file = _small_case_file(folder, request.param)
    completed = _run(["-m", "sph2d", "run", str(case_file), "--out", str(folder / "run"), "--quiet"])
    # exit 1 = a metric failed: at dp = 2 cm the implicit path's damped start stays 12 % from
    # hydrostatic (a resolution floor: 4.4 % at 8 mm, 2.2 % at 3 mm), over its 5 % bound; the
    # resume tests compare outputs, not metrics
    assert completed.returncode in (0, 1), completed.stderr
    steps = json.loads((folder / "run" / "case.json").read_text())["derived"][f"{LABEL}_steps"]
    return case_file, folder / "run", steps, completed.returncode


def _assert_same_results(reference: Path, resumed: Path, context: str):
    for name in OUTPUTS:
        assert filecmp.cmp(reference / name, resumed / name, shallow=False), f"{name} differs ({context})"
    frames = sorted((reference / "snapshots" / LABEL).glob("frame_*.npz"))
    assert len(frames) == 7    # t = 0, 0.1, ..., 0.6
    for frame in frames:
        with np.load(frame) as a, np.load(resumed / "snapshots" / LABEL / frame.name) as b:
            assert a.files == b.files
            for key in a.files:
                assert np.array_equal(a[key], b[key]), f"{frame.name}:{key} differs ({context})"
    for vtu in sorted((reference / "vtk" / LABEL).glob("*.vtu")):
        assert filecmp.cmp(vtu, resumed / "vtk" / LABEL / vtu.name, shallow=False), context


def _checkpoint_time(folder: Path) -> float:
    from sph2d.io import load_checkpoint

    state, _, _ = load_checkpoint(folder / "checkpoints" / f"{LABEL}.npz")
    return float(state["time"])


@pytest.mark.parametrize("how", ["kill", "term"])
def test_resume_after_sigkill_or_sigterm_equals_the_uninterrupted_run(how, uninterrupted, tmp_path):
    case_file, reference, steps, status = uninterrupted
    kill_at = random.randint(int(0.2 * steps), int(0.8 * steps))
    context = f"{how} at step {kill_at}"
    out = tmp_path / "run"
    killed = _run(["-c", KILLER, str(kill_at), how, "run", str(case_file), "--out", str(out), "--quiet"])
    if how == "kill":
        assert killed.returncode == -signal.SIGKILL, (context, killed.stderr)
    else:
        assert killed.returncode == cli.EXIT_INTERRUPTED, (context, killed.stderr)
        assert "--resume" in killed.stderr and "Traceback" not in killed.stderr
    stopped_at = _checkpoint_time(out)
    assert 0.0 < stopped_at < 0.6, f"no mid-run checkpoint to resume from ({context})"
    resumed = _run(["-m", "sph2d", "run", "--resume", str(out), "--quiet"])
    assert resumed.returncode == status, (context, resumed.stderr)
    assert f"resumed from {LABEL}.npz" in (out / "run.log").read_text()
    _assert_same_results(reference, out, context)


def test_vtk_output_opens_as_a_paraview_time_series(uninterrupted):
    import meshio

    _, run, _, _ = uninterrupted
    collection = ElementTree.parse(run / "vtk" / f"{LABEL}.pvd").getroot()
    datasets = collection.find("Collection").findall("DataSet")
    assert [round(float(d.get("timestep")), 9) for d in datasets] == [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    last = meshio.read(run / "vtk" / datasets[-1].get("file"))
    with np.load(run / "snapshots" / LABEL / "frame_00006.npz") as snapshot:
        assert np.array_equal(last.points[:, :2], snapshot["positions"])
        assert np.array_equal(last.point_data["pressure"], snapshot["pressure"])
    assert {"velocity", "speed", "density", "pressure", "viscosity", "shear_rate", "mass"} <= set(last.point_data)
    walls = meshio.read(run / "vtk" / f"{LABEL}_walls.vtu")
    assert walls.points.shape[0] > 0


def test_animate_renders_every_frame(uninterrupted, tmp_path):
    from PIL import Image

    _, run, _, _ = uninterrupted
    target = tmp_path / "movie.gif"
    assert cli.main(["animate", str(run), "--field", "pressure", "--format", "gif", "--out", str(target)]) == 0
    with Image.open(target) as movie:
        assert movie.n_frames == 7
    assert cli.main(["animate", str(tmp_path)]) == 2          # no frames: clear usage error


def test_checkpoint_writes_are_atomic_under_sigkill(tmp_path):
    """A writer loops over generations of an 8 MB checkpoint; SIGKILL at random moments;
    the file on disk is always one complete generation."""
    writer = textwrap.dedent(f"""
        import numpy as np
        from sph2d.io import save_checkpoint

        class Fake:
            def __init__(self): self.generation = 0
            def state(self): return {{"x": np.full(1_000_000, float(self.generation))}}

        fake = Fake()
        while True:
            fake.generation += 1
            save_checkpoint({str(tmp_path / 'ck.npz')!r}, fake, extra=str(fake.generation).encode(),
                            fingerprint="atomic-test")
    """)
    from sph2d.io import load_checkpoint

    for attempt in range(4):
        process = subprocess.Popen([sys.executable, "-c", writer], cwd=ROOT)
        try:
            started = time.monotonic()
            while not (tmp_path / "ck.npz").exists():
                assert process.poll() is None and time.monotonic() - started < 120, "writer died"
                time.sleep(0.05)
            time.sleep(random.uniform(0.05, 0.6))     # most likely in the middle of a write
        finally:
            process.send_signal(signal.SIGKILL)
            process.wait(timeout=30)
        state, extra, fingerprint = load_checkpoint(tmp_path / "ck.npz")
        generation = int(extra.decode())
        assert fingerprint == "atomic-test"
        assert np.all(state["x"] == generation), f"torn checkpoint after kill {attempt}"


def test_unstable_run_keeps_its_last_good_state(tmp_path):
    """Particles thrown out of the domain: SimulationUnstable, with the last good state in
    the checkpoint and in snapshots/LABEL/last_good.npz."""
    from sph2d import SPHParameters, Simulation, SimulationUnstable
    from sph2d.cases import lattice_in_box
    from sph2d.io import load_checkpoint, load_snapshot
    from verification.runtime import RunContext, run_context, run_sph
    from analytic import newtonian

    fluid = lattice_in_box(0.0, 0.1, 0.0, 0.1, 0.01)
    params = SPHParameters(dp=0.01, rho0=1000.0, rheology=newtonian(1e-3), sound_speed=20.0,
                           gravity=(0.0, 0.0), domain=(-0.05, 0.15, -0.05, 0.2))
    sim = Simulation(params, fluid, fluid_velocities=np.tile([0.0, 2.0], (len(fluid), 1)))
    ctx = RunContext(out_dir=tmp_path, output=OutputOptions(snapshot_interval=0.0),
                     fingerprint="unstable-test")
    with run_context(ctx), pytest.raises(SimulationUnstable, match="leaving the domain"):
        run_sph("sph", sim, 1.0, [0.5, 1.0], lambda s: None, {})
    state, _, _ = load_checkpoint(tmp_path / "checkpoints" / "sph.npz")
    last_good = load_snapshot(tmp_path / "snapshots" / "sph" / "last_good.npz")
    assert float(state["time"]) == float(last_good["time"]) == sim.time
    assert last_good["positions"][:, 1].max() <= 0.2
    assert "unstable" in (tmp_path / "run.log").read_text()


def test_unstable_run_exits_3_with_a_message(tmp_path, capsys, monkeypatch):
    from sph2d import SimulationUnstable

    def unstable(*args, **kwargs):
        raise SimulationUnstable("SPH run unstable at t = 0.1 s", 0.1, 10, 3, np.zeros(2))

    monkeypatch.setattr(cli, "run_case", unstable)
    code = cli.main(["run", "ritter", "--out", str(tmp_path / "out"), "--quiet"])
    err = capsys.readouterr().err
    assert code == cli.EXIT_UNSTABLE and "unstable" in err and "last_good.npz" in err
    assert "Traceback" not in err


def test_single_model_runs_refuse_a_non_empty_folder_and_a_bad_resume(tmp_path, capsys):
    results = tmp_path / "results"
    results.mkdir()
    (results / "old.txt").write_text("previous results")
    case_file = tmp_path / "case.toml"
    case_file.write_text(case_file_text(CASES["ritter"]))
    for model in ("sph", "sw1d"):
        assert cli.main_single_model(model, ["run", str(case_file), "--out", str(results)]) == 2
        assert "not empty" in capsys.readouterr().err
    assert sorted(p.name for p in results.iterdir()) == ["old.txt"]
    assert cli.main_single_model("sph", ["run", "--resume", str(results)]) == 2
    assert "no case.toml" in capsys.readouterr().err
    assert cli.main_single_model("sph", ["run", str(case_file), "--resume", str(results)]) == 2
    assert "drop CASE" in capsys.readouterr().err
