#!/bin/sh
# `fiberdem check` stability warnings through the real executable:
# check_cli_test.sh <fiberdem> <source dir> <work dir> <case>. Each case
# writes a small scene, runs `check` and looks for the warning with its
# number (docs/stability.md). Exit 0 = pass; a failed check prints
# "FAIL [case]: ..." with the captured output.
set -u
EXE=$1
SRC=$2
WORK=$3
CASE=$4
. "$(dirname "$0")/../cli/cli_lib.sh"
expect_no_warning() { ! grep -q "^warning:" out.txt || fail "unexpected warning"; }

# The paper's compression cell in miniature: the paper fiber on the bottom,
# a piston of the paper's modulus at the paper's 5 mm/s, dt = 6e-6 s.
cell() {
  cat >"$1" <<'TOML'
[simulation]
dt = 6e-6
duration = 1e-3
[[materials]]
name = "rubber"
[[fibers]]
start = [-0.03, 0, 0.0012]
[contact]
[[walls]]
name = "bottom"
normal = [0, 0, 1]
[[walls]]
name = "piston"
point = [0, 0, 0.01]
normal = [0, 0, -1]
[[walls.motion]]
velocity = -0.005
until_position = 0.003
TOML
}

case "$CASE" in
  check_clean)
    cell cell.toml
    run check cell.toml
    expect_rc 0
    expect_no_warning
    expect_out "check: OK (0 warnings)"
    ;;
  check_quality)
    # simulation.quality = "fast" (dt 1.75e-5 s, model/quality.cpp):
    # check says what the preset chose; it stays under the 0.5 x warning on
    # the paper fiber (ratio 0.499); an explicit dt wins and is said so.
    cell cell.toml
    sed -i 's/^dt = 6e-6$/quality = "fast"/' cell.toml
    run check cell.toml
    expect_rc 0
    expect_out 'quality preset "fast": dt = 1.75e-05 s; measured: F_p/A error'
    expect_out "dt = 1.75e-05 s, critical estimate 3.509e-05 s, ratio 0.499"
    expect_no_warning
    run check cell.toml --set simulation.dt=6e-6
    expect_rc 0
    expect_out "(the scene's own dt is used)"
    run check cell.toml --set 'simulation.quality="best"'
    expect_rc 2
    expect_err 'simulation.quality = "best": must be one of "paper", "balanced", "fast"'
    ;;
  check_warn_dt)
    # 2.5e-5 s against the cell's estimate 3.509e-5 s: ratio 0.713.
    cell cell.toml
    run check cell.toml --set simulation.dt=2.5e-5
    expect_rc 0
    expect_out "warning: simulation.dt = 2.5e-05 s is 0.713 x the critical estimate 3.509e-05 s (> 0.5)"
    expect_out "check: OK (1 warning)"
    ;;
  check_warn_piston)
    # 1 m/s at dt = 2e-5 s: 2e-5 m per step against an impact overlap of
    # ~1e-4 m (Eq. 23, element mass 3.1e-5 kg).
    cell cell.toml
    run check cell.toml --set walls.1.motion.0.velocity=-1.0 --set simulation.dt=1.5e-5
    expect_rc 0
    expect_out "warning: walls[1] ('piston') moves at 1 m/s and advances v dt = 1.5e-05 m per step"
    grep -Eq "per step, 0\.[0-9]+ of the overlap" out.txt || fail "no fraction of the overlap"
    ;;
  check_warn_modulus)
    cell cell.toml
    run check cell.toml --set materials.0.bond_youngs=6.35e3
    expect_rc 0
    expect_out "warning: materials[0] ('rubber'): bond_youngs / youngs = 0.001 is outside 1e-02 .. 1e+03"
    run check cell.toml --set walls.0.youngs=1e11
    expect_rc 0
    expect_out "warning: walls[0] ('bottom'): youngs / fiber youngs ('rubber') = 1.57e+04 exceeds 1e+03"
    ;;
  check_warn_friction)
    cell cell.toml
    run check cell.toml --set walls.0.friction=10
    expect_rc 0
    expect_out "warning: walls[0] friction = 10: mu r = 0.012 m exceeds half the element length l_b / 2 = 0.00288 m"
    ;;
  *)
    echo "unknown case $CASE"
    exit 1
    ;;
esac
echo "PASS [$CASE]"
exit 0
