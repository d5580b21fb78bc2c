#!/usr/bin/env bash
# usage: relocatable_install.sh BUILD_DIR WORK_DIR SOURCE_DIR
set -euo pipefail
build=$1 work=$2 src=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
mv "$work/prefix" "$work/moved"  # the tree works wherever it lands
root=$work/moved
[ -x "$root/bin/fiberdem" ] || fail "no bin/fiberdem"
[ -f "$root/share/fiberdem/data/scenes/examples/head_on.toml" ] || fail "no shipped data"
# Nothing compiled in points at the source tree.
if grep -aqF "$src/" "$root/bin/fiberdem"; then fail "bin/fiberdem contains the source path $src"; fi
cd "$work"  # not the source tree
"$root/bin/fiberdem" verify head_on_example --out "$work/verify_out" --json "$work/verify.json" \
  || fail "installed fiberdem verify head_on_example"
grep -q '"pass": true' "$work/verify.json" || fail "no passing check in verify.json"
FIBERDEM_DEMO_OUT="$work/demo" "$root/bin/fiberdem-demo" -q --set simulation.duration=0.002 \
  >"$work/demo.log" 2>&1 || { cat "$work/demo.log"; fail "installed fiberdem-demo"; }
[ -f "$work/demo/compress/summary.json" ] || fail "demo wrote no compress/summary.json"

# The Python module (issue 20), when the build has it: DIR/python imports with
# PYTHONPATH and through DIR/bin/fiberdem-python, and runs a tiny scene (a
# fiber falling onto a floor) from there, away from the build and source trees.
msg="verify and demo ran"
if grep -q '^FIBERDEM_BUILD_PYTHON:BOOL=ON' "$build/CMakeCache.txt" && [ -d "$build/python/fiberdem" ]; then
  py=$(sed -n 's/^FIBERDEM_PYTHON:FILEPATH=//p' "$build/CMakeCache.txt")
  [ -x "$py" ] || fail "no Python interpreter '$py' (FIBERDEM_PYTHON)"
  ls "$root"/python/fiberdem/_fiberdem*.so >/dev/null 2>&1 || fail "no python/fiberdem/_fiberdem*.so"
  [ -f "$root/python/fiberdem/__init__.py" ] || fail "no python/fiberdem/__init__.py"
  [ -x "$root/bin/fiberdem-python" ] || fail "no bin/fiberdem-python"
  if grep -aqF "$src/" "$root"/python/fiberdem/_fiberdem*.so; then
    fail "python/fiberdem/_fiberdem contains the source path $src"
  fi
  cat >"$work/tiny.py" <<'PY'
import sys
import fiberdem
prefix = sys.argv[1]
assert fiberdem.__file__.startswith(prefix + "/python/fiberdem/"), fiberdem.__file__
scene = fiberdem.Scene.from_dict({
    "simulation": {"dt": 2e-6, "duration": 2e-3, "gravity": [0.0, 0.0, -9.81]},
    "output": {"vtk": False},
    "contact": {"mu_fw": 0.5},
    "fibers": [{"start": [-0.01, 0.0, 1.2e-3], "direction": [1.0, 0.0, 0.0], "length": 0.02,
                "radius": 1.2e-3, "nodes": 5}],
    "walls": [{"name": "floor", "type": "plane"}],
})
sim = fiberdem.Simulation(scene)
summary = sim.run()
assert summary["status"] == "success" and sim.step_count == 1000, summary
c = sim.contacts()
floor = sim.wall("floor")["normal_force"]
# The wall's force sum against the sum of its contacts' F_n (a handful of
# terms summed in another order): round-off, 1e-9 relative.
FORCE_SUM_REL_TOL = 1e-9
assert len(c) > 0 and floor > 0.0 and abs(floor - c["fn"].sum()) <= FORCE_SUM_REL_TOL * floor, (floor, c)
print("tiny scene from", fiberdem.__file__, ":", summary["brief"])
PY
  PYTHONPATH="$root/python" "$py" "$work/tiny.py" "$root" >"$work/python.log" 2>&1 \
    || { cat "$work/python.log"; fail "import fiberdem from DIR/python with PYTHONPATH"; }
  env -u PYTHONPATH "$root/bin/fiberdem-python" "$work/tiny.py" "$root" >>"$work/python.log" 2>&1 \
    || { cat "$work/python.log"; fail "DIR/bin/fiberdem-python"; }
  msg="verify, demo and the Python module ran"
fi
echo "installed tree at $root: $msg"
