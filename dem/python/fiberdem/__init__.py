"""fiberdem: DEM of flexible fibers (Guo et al.) from Python.

Scenes are dicts with the keys of the TOML scene format (docs/scene-format.md)
and go through the same reader and validation as the command line, so a scene
built here runs bit for bit like the TOML file it mirrors. See docs/python.md.

    import fiberdem
    scene = fiberdem.Scene.load("data/scenes/examples/head_on.toml")
    scene.set("simulation.duration", 1e-3)
    sim = fiberdem.Simulation(scene, threads=1)
    sim.run(observers=[(100, lambda s: print(s.time, s.energies()["kinetic"]))])
    print(sim.positions[:3])
"""
from __future__ import annotations

import copy
import csv
import json
import math
import os
import tomllib
from typing import Any, Callable, Iterable

from . import _fiberdem
from ._fiberdem import CheckpointError, SceneError


class SimulationError(RuntimeError):
    """A run stopped by a blow-up (the diagnostic of docs/stability.md)."""

__all__ = [
    "Scene", "Simulation", "SceneError", "CheckpointError", "SimulationError", "read_output", "run",
    "calibrate", "elastica", "to_toml", "CONTACT_TYPES", "WALL_KINDS", "__version__",
]
__version__ = _fiberdem.__version__

#: Contact type codes of Simulation.contacts()["type"] and of the `type`
#: column of contact_forces.csv: CONTACT_TYPES[code] is the name (paper
#: Fig. 3 and Section 3; docs/python.md has the table).
CONTACT_TYPES: tuple = _fiberdem.CONTACT_TYPES
#: Wall kinds of Simulation.walls()["kind"].
WALL_KINDS: tuple = ("plane", "cylinder")


# --------------------------------------------------------------------------
# TOML text from a dict (the scene format's subset: tables, arrays of tables,
# strings, booleans, integers, floats incl. inf/nan, arrays of those).

def _toml_value(v: Any, key: str) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)  # a JSON string is a valid TOML basic string
    if hasattr(v, "tolist"):  # numpy arrays and scalars
        return _toml_value(v.tolist(), key)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x, key) for x in v) + "]"
    raise SceneError(f"{key}: a value of type {type(v).__name__} has no TOML form")


def _is_table_array(v: Any) -> bool:
    return isinstance(v, (list, tuple)) and len(v) > 0 and all(isinstance(x, dict) for x in v)


def _toml_table(d: dict, path: str, out: list[str]) -> None:
    for k, v in d.items():
        if not isinstance(k, str):
            raise SceneError(f"{path + '.' if path else ''}{k!r}: keys must be strings")
        if not isinstance(v, dict) and not _is_table_array(v):
            out.append(f"{json.dumps(k) if not k.replace('_', '').isalnum() else k} = "
                       f"{_toml_value(v, path + '.' + k if path else k)}")
    for k, v in d.items():
        sub = f"{path}.{k}" if path else k
        if isinstance(v, dict):
            out.append("")
            out.append(f"[{sub}]")
            _toml_table(v, sub, out)
        elif _is_table_array(v):
            for item in v:
                out.append("")
                out.append(f"[[{sub}]]")
                _toml_table(item, sub, out)


def to_toml(d: dict) -> str:
    """TOML text of a scene dict (the inverse of tomllib.loads for scenes)."""
    out: list[str] = []
    _toml_table(d, "", out)
    return "\n".join(out) + "\n"


# --------------------------------------------------------------------------

class Scene:
    """A scene: a dict with the TOML keys, validated by the C++ reader.

    Scene.load(path) reads a file; Scene.from_dict(d) takes a dict. set()
    changes one key ("section.key" or "fibers[0].nodes" paths like `--set`);
    validate() raises SceneError naming the key, value and rule."""

    def __init__(self, data: dict, source: str = "<dict>"):
        if not isinstance(data, dict):
            raise SceneError(f"{source}: a scene is a dict of tables, not {type(data).__name__}")
        self._data = copy.deepcopy(data)
        self._source = source
        self._path: str | None = None       # set by load(): parsed from the file itself
        self._overrides: list[str] = []     # set() on a loaded scene: the CLI's --set
        self._cpp = None

    @classmethod
    def load(cls, path: str | os.PathLike, overrides: dict | None = None) -> "Scene":
        """Read a scene file; `overrides` {key: value} are applied as the CLI's
        --set before validation (e.g. a packing.from that the file leaves to
        its caller)."""
        path = os.fspath(path)
        try:
            with open(path, "rb") as f:
                data = tomllib.load(f)
        except FileNotFoundError:
            raise SceneError(f"{path}: no such scene file") from None
        except IsADirectoryError:
            raise SceneError(f"{path}: is a directory, not a scene file") from None
        except tomllib.TOMLDecodeError as e:
            raise SceneError(f"{path}: not valid TOML: {e}") from None
        s = cls(data, source=path)
        s._path = path
        if overrides:
            for key, value in overrides.items():
                s._set_dict(key, value)
        s._cpp = _fiberdem._load_scene(path, s._overrides)  # validates with file:line messages
        return s

    @classmethod
    def from_dict(cls, d: dict, source: str = "<dict>") -> "Scene":
        """A scene from a dict with the TOML keys (docs/scene-format.md), validated
        (SceneError naming key, value and rule). Relative paths in it resolve
        against the working folder."""
        s = cls(d, source=source)
        s.validate()
        return s

    def to_dict(self) -> dict:
        """The scene's dict with the TOML keys (a copy)."""
        return copy.deepcopy(self._data)

    def to_toml(self) -> str:
        """The scene as TOML text (`fiberdem run` reads it to the same scene)."""
        return to_toml(self._data)

    @property
    def source(self) -> str:
        """The file the scene was loaded from, or "<dict>"."""
        return self._source

    def _set_dict(self, key: str, value: Any) -> tuple[dict, str]:
        """The dict with key set (a copy) and the CLI override string; on a
        loaded scene the override is also recorded (used by the next parse)."""
        data = copy.deepcopy(self._data)
        node = data
        # "fibers[0].nodes" or the CLI's "fibers.0.nodes".
        parts: list[str] = []
        for seg in key.split("."):
            if parts and seg.isdigit():
                parts[-1] += f"[{seg}]"
            else:
                parts.append(seg)
        cli_key = ".".join(p.replace("[", ".").replace("]", "") for p in parts)
        for i, part in enumerate(parts):
            name, index = part, None
            if part.endswith("]") and "[" in part:
                name, idx = part[:-1].split("[", 1)
                try:
                    index = int(idx)
                except ValueError:
                    raise SceneError(f"{key}: '{idx}' is not an index") from None
            last = i == len(parts) - 1
            if index is None:
                if last:
                    node[name] = value
                else:
                    node = node.setdefault(name, {})
                    if not isinstance(node, dict):
                        raise SceneError(f"{key}: '{name}' is not a table")
            else:
                arr = node.get(name)
                if not isinstance(arr, list) or not -len(arr) <= index < len(arr):
                    raise SceneError(f"{key}: '{name}' has no entry {index}")
                if last:
                    arr[index] = value
                else:
                    node = arr[index]
        override = f"{cli_key}={_toml_value(value, key)}"
        if self._path is not None and self._cpp is None:  # during load()
            self._overrides.append(override)
            self._data = data
        return data, override

    def set(self, key: str, value: Any) -> "Scene":
        """Set one key, e.g. set("contact.mu_ff", 0.6) or set("fibers[0].nodes", 21);
        the scene is validated again (SceneError on a broken rule, unchanged then)."""
        data, override = self._set_dict(key, value)
        if self._path is not None:
            # A loaded scene keeps its file: the change is the CLI's --set, so
            # errors name the file and the override exactly as `fiberdem run` would.
            overrides = self._overrides + [override]
            self._cpp = _fiberdem._load_scene(self._path, overrides)
            self._overrides = overrides
            self._data = data
            return self
        candidate = Scene(data, self._source)
        candidate.validate()
        self._data, self._cpp = candidate._data, candidate._cpp
        return self

    def _parse(self):
        if self._path is not None:
            return _fiberdem._load_scene(self._path, self._overrides)
        # Relative paths (packing.from) resolve against the scene file's folder.
        return _fiberdem._parse_scene(to_toml(self._data), self._source)

    def validate(self) -> None:
        """Raise SceneError (key, value, rule) unless the scene is valid."""
        self._cpp = self._parse()

    def cpp(self):
        """The validated C++ scene (fiberdem._fiberdem._Scene), parsed on first use."""
        if self._cpp is None:
            self.validate()
        return self._cpp

    def check(self) -> dict:
        """The derived quantities of `fiberdem check` as a dict."""
        sim = _fiberdem._Simulation(self.cpp(), 1, True)
        dtc = sim.critical_time_step()
        warnings = _fiberdem._check(self.cpp(), dtc)
        masses = sim.masses
        ranges = sim.fiber_ranges
        fibers = []
        for f, (first, nodes, first_bond) in enumerate(ranges):
            fibers.append({"nodes": int(nodes), "mass_kg": float(masses[first:first + nodes].sum())})
        end = sim.planned_end_time()
        return {
            "fibers": len(fibers),
            "nodes": int(len(masses)),
            "elements": int(sum(f["nodes"] - 1 for f in fibers)),
            "total_mass_kg": float(masses.sum()),
            "dt": sim.dt,
            "critical_dt": dtc,
            "dt_ratio": sim.dt / dtc,
            "duration": self.cpp().duration,
            "planned_end_time": end,
            "steps": int(round(end / sim.dt)),
            "warnings": warnings,
            "per_fiber": fibers,
        }


# --------------------------------------------------------------------------

Observer = Callable[["Simulation"], Any]


class Simulation:
    """A running simulation of a Scene.

    State arrays (positions, velocities, ...) are read-only numpy views of the
    C++ arrays: zero-copy, always current (they reflect every step)."""

    def __init__(self, scene: Scene, threads: int = 1, start: bool = True):
        if not isinstance(scene, Scene):
            raise TypeError("Simulation(scene): scene must be a fiberdem.Scene")
        self.scene = scene
        self._sim = _fiberdem._Simulation(scene.cpp(), int(threads), bool(start))

    @classmethod
    def resume(cls, scene: Scene, path: str | os.PathLike, threads: int = 1) -> "Simulation":
        """The simulation of `scene` continued from a checkpoint written by save() or
        `fiberdem run` (bitwise the same continuation)."""
        s = cls(scene, threads=threads, start=False)
        s._sim._restore(os.fspath(path))
        return s

    # stepping ----------------------------------------------------------
    def step(self, n: int = 1) -> None:
        """Advance n steps (the GIL is released while stepping)."""
        self._sim.step(int(n))

    def run(self, until: float | None = None, steps: int | None = None,
            observers: Iterable[tuple[int, Observer]] = ()) -> dict:
        """Run as `fiberdem run` does (health checks every stop.check_interval
        steps, the scene's stop criteria, the end of the wall program), up to
        simulated time `until` or `steps` more steps if given. Each observer
        (every_n_steps, callback(sim)) is called at step multiples of its
        interval, including the current step. Never past the scene's duration
        (as the CLI; step() has no such limit). Returns the run summary; raises
        SimulationError on a blow-up (the state stays as it was found)."""
        obs = []
        for o in observers:
            every, fn = o
            every = int(every)
            if every < 1:
                raise ValueError(f"observer interval {every}: must be >= 1 step")
            obs.append((every, fn))
        if steps is not None:
            target = self.step_count + int(steps)
        elif until is not None:
            target = int(round(float(until) / self.dt))
        else:
            target = 2 ** 62  # the scene's own end
        for every, fn in obs:
            if self.step_count % every == 0:
                fn(self)
        summary = self._sim._run_until(target, [(e, (lambda f: (lambda _s: f(self)))(fn)) for e, fn in obs])
        if summary["status"] == "failure":
            raise SimulationError(summary["message"])
        return summary

    # state ---------------------------------------------------------------
    time = property(lambda self: self._sim.time, doc="simulated time (s)")
    step_count = property(lambda self: self._sim.step_count, doc="steps taken")
    dt = property(lambda self: self._sim.dt, doc="time step (s)")
    threads = property(lambda self: self._sim.threads, doc="threads the simulation steps with")
    positions = property(lambda self: self._sim.positions, doc="node positions (N, 3) m")
    velocities = property(lambda self: self._sim.velocities, doc="node velocities (N, 3) m/s")
    angular_velocities = property(lambda self: self._sim.angular_velocities,
                                  doc="node angular velocities (N, 3) rad/s")
    forces = property(lambda self: self._sim.forces, doc="node forces of the last step (N, 3) N")
    moments = property(lambda self: self._sim.moments, doc="node moments of the last step (N, 3) N m")
    masses = property(lambda self: self._sim.masses, doc="node masses (N,) kg")
    inertias = property(lambda self: self._sim.inertias, doc="node inertias (N,) kg m^2")
    fiber_ranges = property(lambda self: self._sim.fiber_ranges,
                            doc="(F, 3) int: first node, node count, first element per fiber")
    element_radii = property(lambda self: self._sim.element_radii, doc="radius per element (m)")

    def energies(self) -> dict:
        """Kinetic (translational, rotational, total), bond and contact elastic energies (J)."""
        return self._sim.energies()

    # contacts and walls ----------------------------------------------------
    def contacts(self):
        """The active contacts of the last step as a numpy structured array (a
        copy; one record per contact; dtype in docs/python.md):

        a, b (int64 element ids; b = -1 for a wall contact), wall (int32 wall
        index in scene order, -1 for a fiber pair), fiber_a, fiber_b (int32),
        type (uint8 code: CONTACT_TYPES[code]), static (bool: |F_t| < mu F_n),
        point, normal (3 float64; the normal from b or the wall to a),
        normal_force, tangential_force (3 float64, N: the force on a split
        along the normal; b gets minus their sum), fn, ft (float64, N:
        |normal force| incl. damping and |tangential force|, the columns of
        contact_forces.csv), overlap (float64, m).

        Fiber pairs come first in ascending (a, b), the order of the rows of
        contact_forces.csv at that step, then wall contacts. After
        Simulation.resume, step once first (RuntimeError otherwise: a
        checkpoint stores no forces)."""
        return self._sim.contacts()

    def walls(self):
        """Per wall (scene order) a record of a numpy structured array (a copy):
        name (str), kind ("plane" or "cylinder"), point, normal (3 float64;
        plane: a point and the normal into the fibers; cylinder: a point on
        the axis and the axis), radius (m, cylinder), position (m, point .
        travel axis: the piston's height), velocity (3 float64, m/s, of the
        coming step), force (3 float64, N: the total contact force on the
        wall in the last step), normal_force (N: planes the compressive force
        along -normal, e.g. the piston force F_p or the floor force; the
        cylinder the outward radial sum), shear_axial (N, cylinder: force
        along -axis), contacts (int32), motion_segment (int64, -1 without a
        program), motion_finished (bool). The time-series columns
        <name>_position_m, <name>_force_N, <name>_fx_N ... are these values."""
        import numpy as np
        raw = self._sim.walls()
        fields = []
        for name in raw.dtype.names:
            fmt = raw.dtype.fields[name][0]
            fields.append((name, "U32" if name == "name" else "U8" if name == "kind" else fmt))
        out = np.empty(len(raw), dtype=fields)
        for name in raw.dtype.names:
            if name == "name":
                out[name] = [n.decode() for n in raw[name]]
            elif name == "kind":
                out[name] = [WALL_KINDS[k] for k in raw[name]]
            else:
                out[name] = raw[name]
        return out

    def wall(self, name: str) -> dict:
        """The record of walls() for one wall, as a dict of Python and numpy values."""
        w = self.walls()
        hit = w[w["name"] == name]
        if len(hit) == 0:
            raise KeyError(f"no wall named {name!r} (walls: {', '.join(w['name'])})")
        return {k: (hit[k][0].copy() if hit[k][0].shape else hit[k][0].item()) for k in w.dtype.names}

    def observables(self) -> dict:
        """The current time-series row (wall forces and positions, phi, contact counts, ...)."""
        return self._sim.observables()

    def health(self) -> str:
        """Empty when healthy, else the blow-up diagnostic."""
        return self._sim.health()

    def critical_time_step(self) -> float:
        """Critical time step estimate (s), as `fiberdem check` prints it."""
        return self._sim.critical_time_step()

    def save(self, path: str | os.PathLike) -> None:
        """Write a checkpoint (the CLI's format)."""
        self._sim.save(os.fspath(path))


def run(scene: Scene, out: str | os.PathLike, threads: int = 1, force: bool = False,
        progress: bool = False) -> dict:
    """`fiberdem run`: the whole run with its output folder; returns the summary."""
    return _fiberdem._run(scene.cpp(), os.fspath(out), int(threads), bool(force), bool(progress))


# --------------------------------------------------------------------------

def _read_csv_columns(path: str) -> dict:
    """Columns of a CSV file with a header: float arrays where every value parses, else object arrays."""
    import numpy as np
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    cols = {}
    for j, name in enumerate(header):
        vals = [r[j] if j < len(r) else "" for r in body]
        try:
            cols[name] = np.array([float(v) for v in vals], dtype=float)
        except ValueError:
            cols[name] = np.array(vals, dtype=object)
    return cols


def read_output(directory: str | os.PathLike, pandas: bool = False) -> dict:
    """A run's output folder: {"timeseries": columns (dict of numpy arrays, or a
    pandas DataFrame with pandas=True), "summary": summary.json, "contact_forces":
    columns of contact_forces.csv if present, "run": run.json}."""
    d = os.fspath(directory)
    if not os.path.isdir(d):
        raise FileNotFoundError(f"{d}: no such output folder")
    out: dict = {}
    ts = os.path.join(d, "timeseries.csv")
    if os.path.exists(ts):
        cols = _read_csv_columns(ts)
        if pandas:
            import pandas as pd  # optional
            cols = pd.DataFrame(cols)
        out["timeseries"] = cols
    for name in ("summary", "run"):
        p = os.path.join(d, name + ".json")
        if os.path.exists(p):
            with open(p) as f:
                out[name] = json.load(f)
    cf = os.path.join(d, "contact_forces.csv")
    if os.path.exists(cf):
        out["contact_forces"] = _read_csv_columns(cf)
    return out


from . import calibrate, elastica  # noqa: E402  (submodules use the names above)
