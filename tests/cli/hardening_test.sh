#!/bin/sh
# Bad inputs of issue 18, one category per case:
#   hardening_test.sh <fiberdem> <work dir> <category>
# Every input is refused by `check` and by `run` with exit code 2 and a
# message naming file, line (where one exists), key, value and rule, and the
# requested and default output folders are never created. Each case prints
# how many inputs it tried (docs/reliability.md).
set -u
EXE=$1
WORK=$2
CASE=$3
. "$(dirname "$0")/cli_lib.sh"

N=0
# scene FILE SIM FIB [TAIL]: a 3-node fiber scene whose line 4 is SIM (inside
# [simulation]), line 6 is FIB (inside [[fibers]], default "nodes = 3") and
# lines 7.. are TAIL.
scene() {
  printf '[simulation]\ndt = 1e-5\nduration = 1e-4\n%s\n[[fibers]]\n%s\n%s\n' "${2:-}" "${3:-nodes = 3}" "${4:-}" >"$1"
}
# refused FILE MESSAGE [ARGS...]: check and run both exit 2 with MESSAGE on
# stderr; nothing appears under $WORK/res (--out) or $WORK/out (the default).
refused() {
  f=$1
  msg=$2
  shift 2
  run check "$f" "$@"
  expect_rc 2
  expect_err "$msg"
  run run "$f" --out "$WORK/res" "$@"
  expect_rc 2
  expect_err "$msg"
  run run "$f" "$@"
  expect_rc 2
  expect_absent "$WORK/res"
  expect_absent "$WORK/out"
  N=$((N + 1))
}
# accepted FILE [ARGS...]: a valid edge case passes check.
accepted() {
  run check "$@"
  expect_rc 0
  expect_out "check: OK"
}
done_case() { echo "hardening $CASE: $N inputs refused cleanly"; }

WALL='[[walls]]
name = "piston"
point = [0, 0, 0.1]
normal = [0, 0, -1]'

case "$CASE" in
  finite)
    # NaN and inf in numbers and vector components (no key documents inf).
    scene a.toml 'gravity = [nan, 0, 0]'
    refused a.toml "a.toml:4: simulation.gravity = [nan, 0, 0]: every component must be finite (m/s^2)"
    scene b.toml '' 'nodes = 3' '[[materials]]
youngs = inf'
    refused b.toml "b.toml:8: materials[0].youngs = inf: must be finite; must be > 0 (Pa)"
    scene c.toml '' 'start = [0, inf, 0]'
    refused c.toml "c.toml:6: fibers[0].start = [0, inf, 0]: every component must be finite (m)"
    scene d.toml '' 'nodes = 3' '[contact]
kappa = nan'
    refused d.toml "d.toml:8: contact.kappa = nan: must be finite; must be > 0"
    scene e.toml
    refused e.toml "e.toml (--set): simulation.dt = inf: must be finite; must be > 0 (s)" --set simulation.dt=inf
    scene f.toml '' 'nodes = 3' '[[loads]]
force = [0, 0, -inf]'
    refused f.toml "f.toml:8: loads[0].force = [0, 0, -inf]: every component must be finite (N)"
    scene g.toml '' 'nodes = 3' "$WALL
[[walls.motion]]
velocity = nan
duration = 1"
    refused g.toml "g.toml:12: walls[0].motion[0].velocity = nan: must be finite"
    scene h.toml '' 'nodes = 3' '[[materials]]
density = -inf'
    refused h.toml "h.toml:8: materials[0].density = -inf: must be finite; must be > 0 (kg/m^3)"
    done_case
    ;;
  integers)
    # 64-bit integers, range-checked, never wrapped.
    scene a.toml '' 'nodes = 4294967298'
    refused a.toml "a.toml:6: fibers[0].nodes = 4294967298: is out of range: an integer in [-2147483648, 2147483647]"
    scene b.toml '' 'nodes = 3' '[[fixed]]
fiber = 4294967296'
    refused b.toml "b.toml:8: fixed[0].fiber = 4294967296: is out of range"
    scene c.toml '' 'nodes = 3' '[packing]
count = 10
seed = -1'
    refused c.toml "c.toml:9: packing.seed = -1: must be >= 0"
    scene d.toml 'seed = -5'
    refused d.toml "d.toml:4: simulation.seed = -5: must be >= 0"
    scene e.toml '' 'nodes = 3' '[stop]
check_interval = 2147483648'
    refused e.toml "e.toml:8: stop.check_interval = 2147483648: is out of range"
    scene f.toml '' 'nodes = 3' '[packing]
count = 4294967297'
    refused f.toml "f.toml:8: packing.count = 4294967297: is out of range"
    scene g.toml '' 'nodes = 3' '[[fixed]]
node = -4'
    refused g.toml "g.toml:8: fixed[0].node = -4: must index a node of the fiber (0..2, or -1 for the last)"
    # Valid edge cases: seeds above 2^32 - 1 are not wrapped or refused.
    scene ok.toml 'seed = 4294967295'
    accepted ok.toml
    accepted ok.toml --set simulation.seed=9223372036854775807
    done_case
    ;;
  steps)
    # Derived step counts and output intervals.
    scene a.toml
    refused a.toml "a.toml (--set): simulation.duration = inf: must be finite; must be >= 0 (s)" --set simulation.duration=inf
    refused a.toml "a.toml:3: simulation.duration = 1e-04: is 1e+296 time steps of dt = 1e-300 s; at most 1e+15" --set simulation.dt=1e-300
    scene b.toml '' 'nodes = 3' '[output]
interval = 1e308'
    refused b.toml "b.toml:8: output.interval = 1e+308: is inf time steps of dt = 1e-05 s; at most 1e+15 (use 0 for the end of the run only)"
    scene c.toml '' 'nodes = 3' '[output]
vtk_interval = 1e300'
    refused c.toml "c.toml:8: output.vtk_interval = 1e+300: is 1e+305 time steps"
    scene d.toml '' 'nodes = 3' '[output]
checkpoint_interval = inf'
    refused d.toml "d.toml:8: output.checkpoint_interval = inf: must be finite; must be >= 0 (s)"
    refused a.toml "a.toml (--set): simulation.duration = 1e+12: is 1e+17 time steps of dt = 1e-05 s" --set simulation.duration=1e12
    scene e.toml '' 'nodes = 3' '[output]
force_sample_interval = 1e200'
    refused e.toml "e.toml:8: output.force_sample_interval = 1e+200: is 1e+205 time steps"
    done_case
    ;;
  files)
    # Empty, comment-only and non-regular scene files.
    : >empty.toml
    refused empty.toml "empty.toml: empty scene file (no keys, only comments or blanks)"
    printf '# a comment\n\n   # another\n' >comments.toml
    refused comments.toml "comments.toml: empty scene file"
    printf '  \n\t\n\n' >blank.toml
    refused blank.toml "blank.toml: empty scene file"
    printf '\357\273\277# only a byte order mark and a comment\n' >bom.toml
    refused bom.toml "bom.toml: empty scene file"
    mkdir folder.toml
    refused folder.toml "folder.toml: not a scene file (a directory)"
    refused /dev/null "/dev/null: not a scene file (not a regular file)"
    refused nosuch.toml "nosuch.toml: cannot open scene file"
    # A NUL byte in a table header (toml++ asserted on it; found by scene_fuzz).
    printf '[simulation]\ndt = 1e-5\n[[\000zx]]\n' >nul.toml
    refused nul.toml "nul.toml:3: TOML syntax error: a NUL byte (U+0000) is not allowed"
    # A UTF-8 byte order mark before real keys is fine.
    printf '\357\273\277[simulation]\ndt = 1e-5\nduration = 1e-4\n[[fibers]]\nnodes = 3\n' >bom_ok.toml
    accepted bom_ok.toml
    done_case
    ;;
  sizes)
    # Sizes beyond the machine: refused before allocating, with the estimate.
    scene a.toml '' 'nodes = 1000000000'
    refused a.toml "a.toml:6: fibers[0].nodes = 1000000000: the scene has 1e+09 nodes, an estimated"
    expect_err "GB of memory; this machine has"
    scene b.toml '' 'nodes = 3' '[packing]
count = 1000000000'
    refused b.toml "b.toml:8: packing.count = 1000000000: must lie in [1, 20000] (the placement is quadratic in count)"
    scene c.toml '' 'nodes = 3' '[packing]
count = 200000'
    refused c.toml "c.toml:8: packing.count = 200000: must lie in [1, 20000]"
    scene d.toml '' 'nodes = 3' "$WALL
[walls.cycles]
count = 1000000000
speed = 0.01
lower = 0.05"
    refused d.toml "d.toml:12: walls[0].cycles.count = 1000000000: must lie in [1, 1000000] (1000000000 cycles would be"
    scene e.toml '' 'nodes = 3' '[packing]
count = 20000
nodes = 20000'
    refused e.toml "e.toml:8: packing.count = 20000: the scene has 400000003 nodes, an estimated"
    scene f.toml '' 'nodes = 2000000000'
    refused f.toml "f.toml:6: fibers[0].nodes = 2000000000: the scene has 2e+09 nodes"
    done_case
    ;;
  initial)
    # The state at t = 0: fibers overlapping each other or crossing walls.
    CONTACT='[contact]
fiber_fiber = true'
    scene a.toml '' 'nodes = 3' "$CONTACT
[[fibers]]
nodes = 3"
    refused a.toml "a.toml:9: fibers[1]: overlaps fibers[0] at t = 0 by 0.0024 m (element 0 with element 0); at most 6e-05 m (0.05 r) of overlap is allowed at the start"
    scene b.toml '' 'nodes = 3' "$CONTACT
[[fibers]]
nodes = 3
start = [0.03, -0.03, 0.0005]
direction = [0, 1, 0]"
    refused b.toml "b.toml:9: fibers[1]: overlaps fibers[0] at t = 0 by 0.0019 m"
    scene c.toml '' 'start = [0, 0, -0.01]' '[[walls]]
name = "floor"'
    refused c.toml "c.toml:5: fibers[0]: node 0 at t = 0 is 0.01 m behind (below) the plane of walls[0] ('floor')"
    scene d.toml '' 'start = [0, 0, 0.0006]' '[[walls]]
name = "floor"'
    refused d.toml "d.toml:5: fibers[0]: node 0 at t = 0 overlaps the plane by 0.0006 m of walls[0] ('floor')"
    scene e.toml '' 'start = [-0.03, 0, 0.01]' '[[walls]]
name = "container"
type = "cylinder"
radius = 0.02'
    refused e.toml "e.toml:5: fibers[0]: node 0 at t = 0 is outside the container, 0.0288 m from its axis (radius 0.02 m) of walls[0] ('container')"
    scene f.toml '' 'start = [0, 0, 0.01]' "$WALL"
    refused f.toml "f.toml:5: fibers[0]: node 0 at t = 0 is 0.09 m behind (below) the plane of walls[0] ('piston')" --set walls.0.point=[0,0,-0.08]
    # Valid edge cases: resting on the floor, touching fibers, no contact.
    scene ok1.toml '' 'start = [0, 0, 0.0012]' '[[walls]]
name = "floor"'
    accepted ok1.toml
    scene ok2.toml '' 'nodes = 3' "$CONTACT
[[fibers]]
nodes = 3
start = [0, 0, 0.0024]"
    accepted ok2.toml
    scene ok3.toml '' 'nodes = 3' '[[fibers]]
nodes = 3'
    accepted ok3.toml
    done_case
    ;;
  library)
    # Raw library text becomes a clear message with exit 2.
    scene a.toml
    refused a.toml "--set contact.tangential_model=\"coulomb: the value is not a TOML value" --set 'contact.tangential_model="coulomb'
    refused a.toml "--set simulation.gravity=[0,0: the value is not a TOML value" --set 'simulation.gravity=[0,0'
    refused a.toml "--set x={a: the value is not a TOML value" --set 'x={a'
    # Invalid UTF-8 in a bare --set value (found by tests/fuzz/scene_fuzz.cpp).
    refused a.toml ": the value is not a TOML value (" --set "$(printf 'simulation.dt=1e\3304')"
    mkdir r1 r2 r3
    printf '{bad' >r1/run.json
    printf '{}' >r2/run.json
    printf '{"scene": 3, "overrides": []}' >r3/run.json
    for d in r1 r2 r3; do
      run run --resume $d
      expect_rc 2
      expect_err "$d/run.json: not a valid run record (corrupt or edited:"
      [ "$(ls $d)" = "run.json" ] || fail "$d was written to"
      N=$((N + 1))
    done
    : >afile
    run run a.toml --out afile/sub
    expect_rc 2
    expect_err "afile/sub"
    expect_absent "$WORK/out"
    N=$((N + 1))
    done_case
    ;;
  commands)
    # The command line around the scene.
    scene a.toml
    run --version
    expect_rc 0
    expect_out "fiberdem "
    run rnu a.toml
    expect_rc 2
    expect_err "unknown subcommand 'rnu' (did you mean 'run'?)"
    run chekc a.toml
    expect_rc 2
    expect_err "unknown subcommand 'chekc' (did you mean 'check'?)"
    for t in 0 -3 100000; do
      run run a.toml --threads $t
      expect_rc 2
      expect_err "--threads: Value $t not in range 1 to 1024"
      expect_absent "$WORK/out"
      N=$((N + 1))
    done
    run verify --list
    expect_rc 0
    expect_out "cantilever "
    expect_absent "$WORK/out"
    run bench --list
    expect_rc 0
    expect_out "bed "
    # sweep --dry-run prints each job's estimated cost and the total; writes nothing.
    printf 'scene = "a.toml"\n[grid]\n"contact.mu_ff" = [0.5, 1.0]\n' >sw.toml
    run sweep sw.toml --dry-run
    expect_rc 0
    expect_out "cost: 10 steps to t = 0.0001 s"
    expect_out "estimated cost: "
    expect_absent "$WORK/out"
    N=$((N + 2))
    done_case
    ;;
  *)
    echo "FAIL [$CASE]: unknown case"
    exit 1
    ;;
esac
exit 0
