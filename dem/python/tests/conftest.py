# Shared fixtures of the Python tests (ctest label `python`): the source tree,
# the fiberdem executable (for CLI comparisons) and small scenes.
import os
import pathlib

import pytest

SOURCE = pathlib.Path(os.environ.get("FIBERDEM_SOURCE", pathlib.Path(__file__).resolve().parents[3]))
EXE = os.environ.get("FIBERDEM_EXE", str(SOURCE / "build" / "bin" / "fiberdem"))


@pytest.fixture
def source():
    return SOURCE


@pytest.fixture
def exe():
    return EXE


def falling_fiber(nodes=5, duration=2e-3, **material):
    """A 20 mm fiber falling 0.1 mm onto a floor under gravity (walls, contacts, friction)."""
    mat = {"name": "fiber", "contact_damping": 0.3}
    mat.update(material)
    return {
        "title": "python test: falling fiber",
        "simulation": {"dt": 2e-6, "duration": duration, "gravity": [0.0, 0.0, -9.81]},
        "output": {"vtk": False},
        "materials": [mat],
        "contact": {"tangential_model": "mindlin", "mu_fw": 0.5},
        "fibers": [{"start": [-0.01, 0.0, 1.3e-3], "direction": [1.0, 0.0, 0.0], "length": 0.02,
                    "radius": 1.2e-3, "nodes": nodes}],
        "walls": [{"name": "floor", "type": "plane", "point": [0.0, 0.0, 0.0], "normal": [0.0, 0.0, 1.0]}],
    }
