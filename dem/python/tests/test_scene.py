# Scenes from Python (issue 20): the round trip TOML -> Scene -> dict, dicts
# through the CLI's reader, set(), check(), and refusals with the reader's
# messages (key, value, rule).
import tomllib

import numpy as np
import pytest

import fiberdem
from conftest import falling_fiber


def test_toml_scene_dict_round_trip(source):
    path = source / "data" / "scenes" / "examples" / "head_on.toml"
    with open(path, "rb") as f:
        expect = tomllib.load(f)
    scene = fiberdem.Scene.load(path)
    assert scene.to_dict() == expect
    # ... and back: the dict's TOML parses to the same dict and the same scene.
    again = fiberdem.Scene.from_dict(scene.to_dict())
    assert tomllib.loads(again.to_toml()) == expect
    assert again.cpp().dt == scene.cpp().dt and again.cpp().duration == scene.cpp().duration


def test_set_changes_the_dict_and_the_validated_scene(source):
    scene = fiberdem.Scene.load(source / "data" / "scenes" / "examples" / "head_on.toml")
    scene.set("simulation.duration", 1e-4)
    assert scene.cpp().duration == 1e-4
    assert scene.to_dict()["simulation"]["duration"] == 1e-4
    scene.set("fibers[1].nodes", 3).set("fibers.0.nodes", 4)  # both index spellings
    assert [f["nodes"] for f in scene.to_dict()["fibers"]] == [4, 3]
    assert fiberdem.Simulation(scene).positions.shape == (7, 3)


def test_numpy_values_are_accepted_in_dicts():
    d = falling_fiber()
    d["fibers"][0]["start"] = np.array([-0.01, 0.0, 1.3e-3])
    d["simulation"]["dt"] = np.float64(2e-6)
    scene = fiberdem.Scene.from_dict(d)
    assert scene.cpp().dt == 2e-6


def test_check_returns_the_derived_quantities():
    info = fiberdem.Scene.from_dict(falling_fiber(nodes=5)).check()
    assert info["fibers"] == 1 and info["nodes"] == 5 and info["elements"] == 4
    # Mass of the fiber from its geometry (docs/model.md): rho (pi r^2 (L - 2r) + 4/3 pi r^3).
    r, length, rho = 1.2e-3, 0.02, 1157.5
    mass = rho * (np.pi * r * r * (length - 2 * r) + 4.0 / 3.0 * np.pi * r ** 3)
    assert info["total_mass_kg"] == pytest.approx(mass, rel=1e-12)
    assert info["steps"] == round(2e-3 / 2e-6)
    assert 0 < info["dt_ratio"] < 1


BAD = [
    # (change to the falling-fiber dict, text the message must contain)
    (lambda d: d["simulation"].update(dt=-1e-6), ["simulation.dt", "must be > 0"]),
    (lambda d: d["simulation"].update(dtt=1e-6), ["simulation.dtt", "dt"]),  # unknown, nearest key
    (lambda d: d["materials"][0].update(density=-5.0), ["materials[0].density", "must be > 0"]),
    (lambda d: d["materials"][0].update(contact_damping=1.5), ["materials[0].contact_damping", "[0, 1)"]),
    (lambda d: d["materials"][0].update(damping_length=-1.0), ["materials[0].damping_length", ">= 0"]),
    (lambda d: d["fibers"][0].update(nodes=1), ["fibers[0].nodes"]),
    (lambda d: d["fibers"][0].update(radius=0.0), ["fibers[0].radius"]),
    (lambda d: d["contact"].update(mu_fw=-0.1), ["contact.mu_fw"]),
    (lambda d: d["contact"].update(tangential_model="magic"), ["contact.tangential_model", "magic"]),
    (lambda d: d["walls"][0].update(type="sphere"), ["walls[0].type", "sphere"]),
    (lambda d: d["walls"][0].update(normal=[0.0, 0.0, 0.0]), ["walls[0].normal"]),
    (lambda d: d["simulation"].update(dt="fast"), ["simulation.dt"]),
]


@pytest.mark.parametrize("change,words", BAD)
def test_bad_scenes_raise_scene_error_with_key_and_rule(change, words):
    d = falling_fiber()
    change(d)
    with pytest.raises(fiberdem.SceneError) as e:
        fiberdem.Scene.from_dict(d)
    for w in words:
        assert w in str(e.value)


def test_bad_set_leaves_the_scene_unchanged(source):
    scene = fiberdem.Scene.load(source / "data" / "scenes" / "examples" / "head_on.toml")
    before = scene.to_dict()
    with pytest.raises(fiberdem.SceneError) as e:
        scene.set("simulation.dt", -1.0)
    assert "head_on.toml" in str(e.value) and "simulation.dt" in str(e.value)
    with pytest.raises(fiberdem.SceneError):
        scene.set("fibers[7].nodes", 3)  # no such fiber
    assert scene.to_dict() == before and scene.cpp().dt == before["simulation"]["dt"]


def test_files_that_are_not_scenes(tmp_path):
    with pytest.raises(fiberdem.SceneError, match="no such scene file"):
        fiberdem.Scene.load(tmp_path / "missing.toml")
    with pytest.raises(fiberdem.SceneError, match="directory"):
        fiberdem.Scene.load(tmp_path)
    bad = tmp_path / "bad.toml"
    bad.write_text("[simulation\ndt = 1\n")
    with pytest.raises(fiberdem.SceneError, match="TOML"):
        fiberdem.Scene.load(bad)
    with pytest.raises(fiberdem.SceneError):
        fiberdem.Scene.from_dict({"simulation": {"dt": object()}})
    with pytest.raises(fiberdem.SceneError):
        fiberdem.Scene.from_dict(["not", "a", "dict"])


def test_threads_below_one_are_refused():
    scene = fiberdem.Scene.from_dict(falling_fiber())
    with pytest.raises(ValueError, match="threads"):
        fiberdem.Simulation(scene, threads=0)
