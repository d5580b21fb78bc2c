# Simulations from Python (issue 20): views that follow the state, callbacks
# at the right steps, checkpoints that continue bit for bit, and a Python-built
# scene that gives the command line's bits.
import subprocess

import numpy as np
import pytest

import fiberdem
from conftest import falling_fiber


def test_views_are_zero_copy_read_only_and_follow_the_steps():
    sim = fiberdem.Simulation(fiberdem.Scene.from_dict(falling_fiber()))
    x = sim.positions
    z0 = x[:, 2].copy()
    sim.step(200)
    # The same array object sees the new state (a view, not a copy) ...
    assert np.all(x[:, 2] < z0)
    # ... and after 200 steps of free fall from rest: z0 - g t^2 / 2 (no contact yet).
    t = sim.time
    assert t == pytest.approx(200 * 2e-6, rel=1e-12)
    np.testing.assert_allclose(x[:, 2], z0 - 0.5 * 9.81 * t * t, rtol=0, atol=1e-12)
    np.testing.assert_allclose(sim.velocities[:, 2], -9.81 * t, rtol=1e-9)
    with pytest.raises(ValueError):
        x[0, 0] = 1.0
    assert sim.masses.sum() == pytest.approx(fiberdem.Scene.from_dict(falling_fiber()).check()["total_mass_kg"])
    assert sim.fiber_ranges.tolist() == [[0, 5, 0]]
    assert sim.element_radii.tolist() == [1.2e-3] * 4


def test_callbacks_run_at_every_multiple_of_their_interval():
    sim = fiberdem.Simulation(fiberdem.Scene.from_dict(falling_fiber(duration=1e-3)))
    a, b = [], []
    sim.run(observers=[(100, lambda s: a.append(s.step_count)), (333, lambda s: b.append((s.step_count, s.time)))])
    assert sim.step_count == 500
    assert a == [0, 100, 200, 300, 400, 500]
    assert [k for k, _ in b] == [0, 333]
    assert b[1][1] == pytest.approx(333 * 2e-6, rel=1e-12)
    # run() ends at the scene's duration as `fiberdem run` does; step() goes on.
    summary = sim.run(steps=7)
    assert sim.step_count == 500 and summary["termination"] == "duration"
    sim.step(7)
    assert sim.step_count == 507
    with pytest.raises(ValueError):
        sim.run(steps=1, observers=[(0, print)])


def test_save_and_resume_continue_bit_for_bit(tmp_path):
    scene = fiberdem.Scene.from_dict(falling_fiber(duration=4e-3))
    ref = fiberdem.Simulation(scene)
    ref.run()  # 2000 steps: the fiber lands and bounces on the floor
    part = fiberdem.Simulation(scene)
    part.run(steps=1234)
    part.save(tmp_path / "cp.bin")
    resumed = fiberdem.Simulation.resume(scene, tmp_path / "cp.bin")
    assert resumed.step_count == 1234 and resumed.time == part.time
    resumed.run()
    assert resumed.step_count == ref.step_count
    assert np.array_equal(resumed.positions, ref.positions)
    assert np.array_equal(resumed.velocities, ref.velocities)
    assert np.array_equal(resumed.angular_velocities, ref.angular_velocities)
    # The observables are the time-series row: the contact energy of the landed fiber is > 0.
    obs = ref.observables()
    assert obs["time_s"] == ref.time and obs["contact_energy_J"] == ref.energies()["contact_elastic"]


def test_bad_checkpoints_raise_checkpoint_error(tmp_path):
    scene = fiberdem.Scene.from_dict(falling_fiber())
    bad = tmp_path / "bad.bin"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(fiberdem.CheckpointError):
        fiberdem.Simulation.resume(scene, bad)
    with pytest.raises(fiberdem.CheckpointError):
        fiberdem.Simulation.resume(scene, tmp_path / "missing.bin")


def test_python_scene_gives_the_bits_of_the_same_toml_through_the_cli(tmp_path, exe):
    d = falling_fiber(duration=3e-3)
    toml_file = tmp_path / "falling.toml"
    toml_file.write_text(fiberdem.Scene.from_dict(d).to_toml())
    out = tmp_path / "cli"
    subprocess.run([exe, "run", str(toml_file), "--out", str(out), "--threads", "1"], check=True,
                   capture_output=True)
    # The CLI's final state, read back through its own checkpoint ...
    cli = fiberdem.Simulation.resume(fiberdem.Scene.load(toml_file), out / "checkpoint.bin")
    # ... against the dict stepped from Python.
    py = fiberdem.Simulation(fiberdem.Scene.from_dict(d))
    py.run()
    assert cli.step_count == py.step_count == 1500
    assert np.array_equal(cli.positions, py.positions)
    assert np.array_equal(cli.velocities, py.velocities)
    # read_output: the time series as numpy columns, the summary as a dict.
    res = fiberdem.read_output(out)
    assert res["summary"]["status"] == "SUCCESS" and res["summary"]["steps"] == 1500
    ts = res["timeseries"]
    assert ts["time_s"][-1] == pytest.approx(3e-3, rel=1e-9)
    assert ts["kinetic_energy_J"].dtype == np.float64 and len(ts["kinetic_energy_J"]) == len(ts["time_s"])


def test_run_writes_the_cli_output_folder(tmp_path):
    scene = fiberdem.Scene.from_dict(falling_fiber(duration=1e-3))
    summary = fiberdem.run(scene, tmp_path / "run")
    assert summary["status"] == "success" and summary["steps"] == 500
    assert (tmp_path / "run" / "timeseries.csv").exists()
    assert (tmp_path / "run" / "checkpoint.bin").exists()
