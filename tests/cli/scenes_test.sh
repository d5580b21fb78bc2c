#!/bin/sh
# The shipped pour -> compress sequences with their default output folders
# (issue 18, item 3): scenes_test.sh <fiberdem> <source dir> <work dir> <case>
#   order_elsewhere  absolute scene paths from an unrelated working directory
#   order_root       relative paths from a folder laid out as the repo root
#   missing_pour     compress before its pour: exit 2 naming packing.from_scene
#                    and the pour to run, nothing written; with packing.from=""
#                    `check` places the fibers itself
#   bad_keys         output.vtk_format, vtk_contacts, dir and packing.from_scene
#                    refused with file:line and key, nothing written
# The quick preset shortened with --set (10 fibers, 0.02 s of pour, 0.01 s
# of compression). Exit 0 = pass.
set -u
EXE=$1
SRC=$2
WORK=$3
CASE=$4
. "$(dirname "$0")/cli_lib.sh"

# The compression's first node against the pour's last (m): the ASCII .vtp
# prints 9 digits of coordinates up to a few cm (~1e-10 m), so 1e-8 m.
FIRST_NODE_TOL=1e-8
# The time series' last time against summary.json's simulated_time_s (s):
# printed digits of a time of 0.01 s, 1e-9 s.
END_TIME_TOL=1e-9

POUR_SET="--set packing.count=10 --set simulation.duration=0.02 --set stop.min_time=0 --set output.vtk_interval=0.01"
COMP_SET="--set packing.count=10 --set simulation.duration=0.01 --set output.vtk_interval=0.005 --set output.vtk_contacts=true"

pour_then_compress() {  # scene-prefix
  run run "$1/pack.toml" $POUR_SET --threads 1
  expect_rc 0
  [ -f out/quick/pack/checkpoint.bin ] || fail "the pour wrote no out/quick/pack/checkpoint.bin in $(pwd)"
  run run "$1/compress.toml" $COMP_SET --threads 1
  expect_rc 0
  [ -f out/quick/compress/summary.json ] || fail "no out/quick/compress/summary.json in $(pwd)"
  grep -q '"status": "SUCCESS"' out/quick/compress/summary.json || fail "compress did not succeed"
  # It started from the pour's final state: its first snapshot's first node
  # is the pour's (nodes.csv, 17 digits; the ASCII .vtp has 9).
  a=$(sed -n 2p out/quick/pack/nodes.csv | cut -d, -f3-5 | tr , ' ')
  b=$(grep -A1 'Name="Points"' out/quick/compress/fibers_000000.vtp | tail -1)
  awk -v a="$a" -v b="$b" -v tol="$FIRST_NODE_TOL" 'BEGIN { split(a, x, " "); split(b, y, " ");
      for (i = 1; i <= 3; ++i) { d = x[i] - y[i]; if (d < 0) d = -d; if (d > tol) exit 1 } }' ||
    fail "compress did not start from the pour: first node $b, the pour ended at $a"
  [ -f out/quick/compress/walls.pvd ] || fail "no walls.pvd (walls and piston geometry)"
  [ -f out/quick/compress/contacts_000002.vtp ] || fail "no contacts_000002.vtp (output.vtk_contacts)"
  # The end row of the time series, also when the run ends early (here: the
  # piston program is complete at the last, interval, step).
  t=$(tail -1 out/quick/compress/timeseries.csv | cut -d, -f1)
  e=$(sed -n 's/.*"simulated_time_s": \([0-9.e+-]*\).*/\1/p' out/quick/compress/summary.json)
  awk -v a="$t" -v b="$e" -v tol="$END_TIME_TOL" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(b > 0 && d < tol) }' ||
    fail "timeseries.csv ends at t = $t, not at the run's end t = $e"
}

case "$CASE" in
  order_elsewhere)
    mkdir -p elsewhere && cd elsewhere || exit 1
    pour_then_compress "$SRC/data/scenes/quick"
    ;;
  order_root)
    # A folder with the repo's layout (data/ linked): the README's commands.
    mkdir -p root && ln -s "$SRC/data" root/data && cd root || exit 1
    pour_then_compress data/scenes/quick
    ;;
  missing_pour)
    run run "$SRC/data/scenes/quick/compress.toml" $COMP_SET
    expect_rc 2
    expect_err "packing.from_scene"
    expect_err "run \`fiberdem run $SRC/data/scenes/quick/pack.toml\` first"
    expect_absent out
    # An explicit packing.from, even empty, wins over from_scene: check's
    # estimate before the pour exists (README).
    run check "$SRC/data/scenes/quick/compress.toml" --set 'packing.from=""' --set packing.count=10
    expect_rc 0
    expect_absent out
    ;;
  bad_keys)
    # The new output and packing keys: exit 2, file:line and key, nothing written.
    refused() {  # file message
      run run "$1" --out "$WORK/o"
      expect_rc 2
      expect_err "$2"
      expect_absent "$WORK/o"
      expect_absent out
    }
    head='[simulation]\ndt = 1e-5\nduration = 1e-4\n'
    printf "${head}[output]\nvtk_format = \"bin\"\n[[fibers]]\nnodes = 3\n" >a.toml
    refused a.toml 'a.toml:5: output.vtk_format = "bin": must be "ascii" or "binary"'
    printf "${head}[output]\nvtk_contacts = 1\n[[fibers]]\nnodes = 3\n" >b.toml
    refused b.toml 'b.toml:5: output.vtk_contacts'
    printf "${head}[output]\ndir = \"\"\n[[fibers]]\nnodes = 3\n" >c.toml
    refused c.toml 'c.toml:5: output.dir = "": must not be empty'
    printf "${head}[[walls]]\ntype = \"plane\"\n[packing]\ncount = 2\nfrom_scene = \"nope.toml\"\n" >d.toml
    refused d.toml 'packing.from_scene = "nope.toml": no such scene file'
    printf "${head}[[walls]]\ntype = \"plane\"\n[packing]\ncount = 2\nfrom_scene = \"c.toml\"\n" >e.toml
    refused e.toml 'packing.from_scene = "c.toml": no checkpoint'
    ;;
  *) fail "unknown case $CASE" ;;
esac
echo "PASS [$CASE]"
