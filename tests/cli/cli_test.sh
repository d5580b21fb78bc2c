#!/bin/sh
# Driver of the command-line tests: cli_test.sh <fiberdem> <source dir> <work dir> <case>
# Each case runs the real executable in a fresh work dir and checks exit codes,
# messages and what is (not) written. Exit 0 = pass; a failed check prints
# "FAIL: ..." with the captured output.
set -u
EXE=$1
SRC=$2
WORK=$3
CASE=$4
. "$(dirname "$0")/cli_lib.sh"

# The cantilever's tip within 1 % of the elastica (the issue's acceptance,
# as tests/model/elastica_test.cpp).
TIP_ELASTICA_TOL=0.01

# A valid small scene (one free 3-node fiber at rest, 10 steps).
good_scene() {
  cat >"$1" <<'TOML'
[simulation]
dt = 1e-5
duration = 1e-4
[[fibers]]
nodes = 3
TOML
}

case "$CASE" in
  bad_scene)
    # A rule violation: exit 2, the message names file, line, key and rule,
    # and neither the requested nor the default output directory appears.
    printf '[simulation]\ndt = 1e-5\n[[fibers]]\nnodes = 11\nradius = -1.2e-3\n' >bad.toml
    run run bad.toml --out "$WORK/out"
    expect_rc 2
    expect_err "bad.toml:5: fibers[0].radius = -0.0012: must be > 0 (m)"
    expect_absent "$WORK/out"
    run run bad.toml
    expect_rc 2
    expect_absent "$WORK/out"
    ;;
  bad_initial_velocity)
    # Initial velocities are validated like every other key: exit 2, file,
    # line and key in the message, nothing written.
    good_scene v.toml
    printf 'velocity = [0.1, 0]\n' >>v.toml
    run run v.toml --out "$WORK/out"
    expect_rc 2
    expect_err "v.toml:6: fibers[0].velocity: must be an array of 3 numbers [x, y, z]"
    expect_absent "$WORK/out"
    good_scene w.toml
    printf 'node_angular_velocities = [[0, 0, 1], [0, 0, 1]]\n' >>w.toml
    run run w.toml --out "$WORK/out"
    expect_rc 2
    expect_err "w.toml:6: fibers[0].node_angular_velocities: must have one [x, y, z] per node: 3 (nodes), got 2"
    expect_absent "$WORK/out"
    good_scene v.toml
    run run v.toml --set 'fibers.0.velocity=[0, nan, 0]' --out "$WORK/out"
    expect_rc 2
    expect_err "v.toml (--set): fibers[0].velocity = [0, nan, 0]: every component must be finite (m/s)"
    expect_absent "$WORK/out"
    ;;
  syntax_error)
    printf '[simulation]\ndt = 1e-5\nduration = = 1\n' >bad.toml
    run run bad.toml --out "$WORK/out"
    expect_rc 2
    expect_err "bad.toml:3"
    expect_err "TOML syntax error"
    expect_absent "$WORK/out"
    ;;
  unknown_key)
    good_scene scene.toml
    printf '[stop]\nmax_force_belwo = 1e-6\n' >>scene.toml
    run run scene.toml --out "$WORK/out"
    expect_rc 2
    expect_err "scene.toml:7: stop.max_force_belwo: unknown key (did you mean 'max_force_below'?)"
    expect_absent "$WORK/out"
    # The same through --set.
    good_scene ok.toml
    run run ok.toml --set simulation.dtt=1e-5 --out "$WORK/out"
    expect_rc 2
    expect_err "simulation.dtt: unknown key (did you mean 'dt'?)"
    expect_absent "$WORK/out"
    ;;
  unstable_dt)
    # dt above the critical estimate is refused before anything is written;
    # allow_unstable_dt lets it through (and the run then fails: exit 1).
    good_scene scene.toml
    run run scene.toml --set simulation.dt=1e-3 --out "$WORK/out"
    expect_rc 2
    expect_err "simulation.dt = 0.001: exceeds the critical time step estimate"
    expect_err "allow_unstable_dt"
    expect_absent "$WORK/out"
    run check scene.toml --set simulation.dt=1e-3
    expect_rc 2
    expect_out "ratio"
    ;;
  missing_scene)
    run run nosuch.toml --out "$WORK/out"
    expect_rc 2
    expect_err "nosuch.toml: cannot open scene file"
    expect_absent "$WORK/out"
    run
    expect_rc 2
    run run
    expect_rc 2
    ;;
  existing_output)
    # A non-empty output directory is refused without --force (exit 2) and
    # left exactly as it was.
    good_scene scene.toml
    mkdir out
    echo "precious" >out/keep.txt
    run run scene.toml --out "$WORK/out" -q
    expect_rc 2
    expect_err "output directory exists; use --force"
    [ "$(cat out/keep.txt)" = "precious" ] || fail "out/keep.txt was modified"
    [ "$(ls -A out)" = "keep.txt" ] || fail "files were added to out/: $(ls -A out)"
    # With --force the run proceeds.
    run run scene.toml --out "$WORK/out" -q --force
    expect_rc 0
    [ -f out/summary.json ] || fail "no summary.json with --force"
    # An empty existing directory is fine without --force.
    mkdir empty
    run run scene.toml --out "$WORK/empty" -q
    expect_rc 0
    ;;
  check_ratio)
    run check "$SRC/data/scenes/cantilever.toml"
    expect_rc 0
    # dt = 3.5e-5 s against the 7.04e-5 s estimate of the clamped fiber.
    expect_out "critical estimate"
    grep -Eq "ratio 0\.4[0-9]+" out.txt || fail "no 'ratio 0.4..' in check output"
    expect_out "check: OK"
    ;;
  verify_unknown)
    run verify nosuchcase
    expect_rc 2
    expect_err "unknown verification case 'nosuchcase'"
    ;;
  run_cantilever)
    run run "$SRC/data/scenes/cantilever.toml" --out "$WORK/out" -q
    expect_rc 0
    for f in summary.json timeseries.csv nodes.csv fibers.pvd; do
      [ -s "out/$f" ] || fail "out/$f missing or empty"
    done
    [ "$(head -n 1 out/nodes.csv)" = "fiber,node,x,y,z" ] || fail "nodes.csv header: $(head -n 1 out/nodes.csv)"
    [ "$(wc -l <out/nodes.csv)" -eq 12 ] || fail "nodes.csv should hold 11 nodes"
    grep -q '"status": "SUCCESS"' out/summary.json || fail "summary.json status"
    grep -q '"termination": "max_force"' out/summary.json || fail "not converged (termination)"
    head -n 1 out/timeseries.csv | grep -q "^time_s," || fail "timeseries.csv header"
    # Tip deflection: -y of node 10 over Lb = 57.6 mm within 1 % of the
    # elastica's y0/L = 0.30172 at alpha = 1 (tests/model/elastica_test.cpp).
    awk -F, -v tol="$TIP_ELASTICA_TOL" '$2 == 10 { r = -$4 / 0.0576; e = r / 0.30172 - 1;
                        if (e < 0) e = -e; if (e > tol) { print "tip " r; exit 1 } }' out/nodes.csv ||
      fail "tip deflection off the elastica by more than 1 %"
    ;;
  *)
    echo "unknown case $CASE"
    exit 1
    ;;
esac
echo "PASS [$CASE]"
exit 0
