#!/bin/sh
# Resume that cannot be fooled (issue 18, item 2; docs/reliability.md):
#   resume_test.sh <fiberdem> <work dir> <case>
# identity:  a run with force samples and VTK (fibers, walls, contacts) on, stopped after a step that
#            is no checkpoint, its scene file then edited (youngs x 10), and
#            resumed: every output file equals the uninterrupted run's (cmp;
#            summary.json outside its "timing" section).
# kill9:     the same after SIGKILL at an arbitrary moment.
# disk_full: writes fail mid-run (a file size limit: the "disk" is full for
#            the growing contact_forces.csv); the resumed run's outputs equal
#            the uninterrupted run's, header and first rows included.
# refusals:  --out, --force, a --set outside the whitelist, an edited scene
#            copy, a corrupt checkpoint, an old run folder, a finished run:
#            exit 2, the message, the folder untouched (md5 of every file).
# lock:      a second run (--force) and a resume on a folder that a run is
#            writing are refused.
# provenance: run.json's provenance, the scene copy, every warning in run.log;
#            --force leaves nothing of the earlier run.
set -u
EXE=$1
WORK=$2
CASE=$3
. "$(dirname "$0")/cli_lib.sh"
PY=/usr/bin/python3

# 60 short fibers poured into a small cylinder: 6,000 steps of 1e-5 s,
# contacts from the first milliseconds, a checkpoint every 500 steps.
cat >scene.toml <<'EOF'
[simulation]
dt = 1e-5
duration = 0.06
gravity = [0, 0, -50]
global_damping = 10.0
seed = 5
[output]
interval = 0.001
vtk_interval = 0.01
vtk_contacts = true
checkpoint_interval = 0.005
force_sample_interval = 0.0005
force_sample_phi_min = 0.0
force_sample_phi_max = 1.0
[[materials]]
name = "m"
contact_damping = 0.1
bond_damping = 0.05
[contact]
fiber_fiber = true
mu_ff = 0.8
mu_fw = 0.5
[[walls]]
name = "bottom"
type = "plane"
point = [0, 0, 0]
normal = [0, 0, 1]
[[walls]]
name = "container"
type = "cylinder"
point = [0, 0, 0]
axis = [0, 0, 1]
radius = 0.012
[packing]
count = 60
batch = 5
material = "m"
length = 0.02
radius = 0.001
nodes = 4
column_fraction = 0.15
gap = 1e-4
EOF
cp scene.toml original.toml

# summary.json without its "timing" section (wall clock: differs by design).
untimed() { $PY -c 'import json,sys; d=json.load(open(sys.argv[1])); d.pop("timing"); print(json.dumps(d, indent=1, sort_keys=True))' "$1"; }
# same_outputs A B: the same files, each byte-identical; run.json and run.log
# record dates and command lines, summary.json is compared without timing,
# the lock file holds a pid.
same_outputs() {
  (cd "$1" && ls -A | grep -v -e '^run.json$' -e '^run.log$' -e '^.fiberdem.lock$' | sort) >files_a.txt
  (cd "$2" && ls -A | grep -v -e '^run.json$' -e '^run.log$' -e '^.fiberdem.lock$' | sort) >files_b.txt
  cmp -s files_a.txt files_b.txt || { diff files_a.txt files_b.txt; fail "$2: other files than $1"; }
  for stem in fibers walls contacts; do
    grep -q "^${stem}_000003.vtp\$" files_a.txt || fail "$1: fewer $stem VTK snapshots than expected"
  done
  [ "$(wc -l <"$1/contact_forces.csv")" -gt 1000 ] || fail "$1: too few force samples to test"
  for f in $(cat files_a.txt); do
    [ "$f" = summary.json ] && continue
    cmp "$1/$f" "$2/$f" || fail "$2/$f differs from the uninterrupted run's"
  done
  untimed "$1/summary.json" >sa.txt && untimed "$2/summary.json" >sb.txt || fail "summary.json unreadable"
  # The summary names its checkpoint by folder.
  sed -i "s|\"checkpoint\": \"$2/|\"checkpoint\": \"$1/|" sb.txt
  cmp sa.txt sb.txt || { diff sa.txt sb.txt; fail "$2/summary.json differs outside timing"; }
}
# fingerprint DIR: md5 of every file (a refused command must not change
# any; the lock file names the pid of the last process that held it).
fingerprint() { (cd "$1" && md5sum $(ls -A | grep -v '^.fiberdem.lock$' | sort)) ; }
reference() {
  run run scene.toml --out ref -q "$@"
  expect_rc 0
  grep -q '"status": "SUCCESS"' ref/summary.json || fail "reference run did not succeed"
}

case "$CASE" in
  identity)
    reference
    run run scene.toml --out a -q --stop-after-step 2345
    expect_rc 0
    expect_out "INTERRUPTED"
    grep -q '"steps": 2345' a/summary.json || fail "not stopped at step 2345"
    # Editing the scene after the first run changes nothing (frozen copy):
    # this edit alone would change every force.
    sed -i 's/^name = "m"$/name = "m"\nyoungs = 1e8/' scene.toml
    grep -q 'youngs = 1e8' scene.toml || fail "scene edit"
    run run --resume a -q
    expect_rc 0
    expect_out "SUCCESS"
    same_outputs ref a
    # Twice interrupted, resumed twice (the second from a resumed run).
    cp original.toml scene.toml
    run run scene.toml --out b -q --stop-after-step 1200
    expect_rc 0
    run run --resume b -q --stop-after-step 4100
    expect_rc 0
    run run --resume b -q
    expect_rc 0
    same_outputs ref b
    grep -c '"command_line"' b/run.json | grep -q '^3$' || fail "run.json does not record the two resumes"
    ;;
  kill9)
    reference
    "$EXE" run scene.toml --out k -q >out.txt 2>err.txt &
    PID=$!
    # Kill at a moment set by the machine, after a checkpoint beyond the start.
    n=0
    while ! grep -q '"step": [1-9][0-9][0-9][0-9]' k/checkpoint_outputs.json 2>/dev/null && [ $n -lt 600 ]; do
      sleep 0.01
      n=$((n + 1))
    done
    kill -KILL $PID
    wait $PID
    [ -f k/summary.json ] && fail "the run ended before the kill (make the scene longer)"
    run run --resume k -q
    expect_rc 0
    same_outputs ref k
    ;;
  disk_full)
    reference
    # A file size limit makes the growing contact_forces.csv fail like a full
    # disk (EFBIG instead of ENOSPC; SIGXFSZ ignored so write() returns the
    # error). 180 blocks are 90 KiB (dash) or 180 KiB (bash): more than any
    # VTK snapshot or checkpoint (80 KiB), less than the final force samples.
    [ "$(wc -c <ref/contact_forces.csv)" -gt 185000 ] || fail "force samples too small for the limit"
    [ "$(wc -c <ref/checkpoint.bin)" -lt 90000 ] || fail "checkpoint too large for the limit"
    (trap '' XFSZ; ulimit -f 180; exec "$EXE" run scene.toml --out d -q) >out.txt 2>err.txt
    RC=$?
    expect_rc 1
    expect_err "write failed"
    expect_err "contact_forces.csv"
    [ -f d/summary.json ] && fail "a failed write produced a summary"
    ls d/*.tmp 2>/dev/null && fail "temporary files left behind"
    run run --resume d -q
    expect_rc 0
    same_outputs ref d
    head -1 d/timeseries.csv | grep -q '^time_s,' || fail "timeseries.csv lost its header"
    grep -q "error: write failed" d/run.log || fail "run.log lacks the write failure"
    ;;
  refusals)
    run run scene.toml --out a -q --stop-after-step 1500
    expect_rc 0
    fingerprint a >before.txt
    untouched() { fingerprint a >after.txt; cmp -s before.txt after.txt || { diff before.txt after.txt; fail "a refused resume changed the folder ($1)"; }; }
    run run --resume a --out elsewhere
    expect_rc 2
    expect_err "--out cannot be used with --resume"
    expect_absent elsewhere
    untouched --out
    run run --resume a --force
    expect_rc 2
    expect_err "--force cannot be used with --resume"
    untouched --force
    run run --resume a --set contact.mu_ff=0.1
    expect_rc 2
    expect_err "--set contact.mu_ff=0.1: 'contact.mu_ff' cannot be changed on --resume"
    expect_err "allowed: simulation.duration, output.interval"
    untouched mu_ff
    run run --resume a --set 'materials[0].youngs=1e8'
    expect_rc 2
    expect_err "cannot be changed on --resume"
    untouched youngs
    # A whitelisted key with a bad value is refused by validation (--set).
    run run --resume a --set simulation.duration=-1
    expect_rc 2
    expect_err "simulation.duration"
    untouched duration
    # A duration at or before the checkpoint leaves nothing to run.
    run run --resume a --set simulation.duration=0.01
    expect_rc 2
    expect_err "nothing to run"
    untouched short
    # The frozen copy edited by hand.
    cp a/scene.toml keep.toml
    sed -i 's/mu_ff = 0.8/mu_ff = 0.1/' a/scene.toml
    fingerprint a >before.txt
    run run --resume a
    expect_rc 2
    expect_err "a/scene.toml: edited after the run started"
    untouched edited
    cp keep.toml a/scene.toml
    fingerprint a >before.txt
    # A corrupt checkpoint: refused before any output is cut back.
    cp a/checkpoint.bin keep.bin
    printf 'X' | dd of=a/checkpoint.bin bs=1 seek=100 conv=notrunc 2>/dev/null
    fingerprint a >before.txt
    run run --resume a
    expect_rc 2
    expect_err "checkpoint refused: checksum mismatch"
    untouched corrupt
    cp keep.bin a/checkpoint.bin
    # A run folder of an older fiberdem (no scene copy in run.json).
    mkdir old
    printf '{"scene": "%s/scene.toml", "overrides": [], "threads": 1}\n' "$WORK" >old/run.json
    run run --resume old
    expect_rc 2
    expect_err "old/run.json: the run has no frozen scene copy"
    [ "$(ls -A old)" = "run.json" ] || fail "old was written to"
    # Force samples off for a while (whitelisted): the samples so far stay,
    # and the file continues when they are on again.
    n1=$(wc -l <a/contact_forces.csv)
    run run --resume a -q --set output.force_sample_interval=0 --stop-after-step 3000
    expect_rc 0
    [ "$(wc -l <a/contact_forces.csv)" -eq "$n1" ] || fail "force samples changed while off"
    # A whitelisted change is taken: a longer run (force samples on again:
    # a resume's overrides stay for the later resumes).
    run run --resume a -q --set simulation.duration=0.07 --set output.force_sample_interval=0.0005
    expect_rc 0
    expect_out "7000 steps"
    [ "$(wc -l <a/contact_forces.csv)" -gt "$n1" ] || fail "force samples did not continue"
    head -1 a/contact_forces.csv | grep -q '^time_s,' || fail "contact_forces.csv lost its header"
    grep -q '"simulation.duration=0.07"' a/run.json || fail "run.json lacks the resume's override"
    # The run has ended: a resume neither reruns nor touches it.
    fingerprint a >before.txt
    run run --resume a
    expect_rc 2
    expect_err "the run has ended (SUCCESS"
    untouched finished
    run run --resume a --set simulation.duration=0.08
    expect_rc 2
    expect_err "the run has ended (SUCCESS"
    untouched finished2
    ;;
  lock)
    "$EXE" run scene.toml --out l -q --set simulation.duration=5 >out1.txt 2>err1.txt &
    PID=$!
    n=0
    while [ ! -f l/checkpoint_outputs.json ] && [ $n -lt 600 ]; do sleep 0.01; n=$((n + 1)); done
    [ -f l/checkpoint_outputs.json ] || { kill -KILL $PID; fail "the first run did not start"; }
    run run scene.toml --out l --force -q
    RC2=$RC
    cp err.txt err_force.txt
    run run --resume l -q
    RC3=$RC
    cp err.txt err_resume.txt
    kill -INT $PID
    wait $PID
    RC1=$?
    [ $RC2 -eq 2 ] || fail "a second run (--force) on a locked folder: exit $RC2"
    grep -qF "l: another fiberdem run (pid $PID) is writing this output folder" err_force.txt ||
      fail "lock message (--force): $(cat err_force.txt)"
    [ $RC3 -eq 2 ] || fail "a resume of a locked folder: exit $RC3"
    grep -qF "is writing this output folder" err_resume.txt || fail "lock message (resume)"
    [ $RC1 -eq 0 ] || fail "the first run, interrupted: exit $RC1"
    grep -q '"status": "INTERRUPTED"' l/summary.json || fail "the first run's summary"
    # The lock is released with the process: the folder resumes.
    run run --resume l -q --stop-after-step 3000
    expect_rc 0
    ;;
  provenance)
    # A time step near the critical one: the pre-run stability warning.
    run check scene.toml
    expect_rc 0
    dtc=$(sed -n 's/.*critical estimate \([0-9.e+-]*\) s.*/\1/p' out.txt)
    [ -n "$dtc" ] || fail "no critical time step in check"
    dt=$(awk -v c="$dtc" 'BEGIN { printf "%.6g", 0.9 * c }')
    run run scene.toml --out p --set simulation.dt=$dt --set simulation.duration=0.002
    expect_rc 0
    grep '^warning: ' err.txt >warn_printed.txt
    [ -s warn_printed.txt ] || fail "no warning printed at dt = 0.9 x critical"
    grep '^warning: ' p/run.log >warn_logged.txt
    cmp warn_printed.txt warn_logged.txt || fail "run.log does not hold every printed warning"
    grep -q "SUCCESS" p/run.log || fail "run.log lacks the outcome"
    cmp scene.toml p/scene.toml || fail "scene.toml is not the scene as read"
    $PY - p/run.json "$dt" <<'EOF' || fail "run.json provenance"
import json, re, sys
r = json.load(open(sys.argv[1]))
p = r["provenance"]
assert re.fullmatch(r"\d+\.\d+\.\d+", p["fiberdem_version"]), p
assert re.fullmatch(r"[0-9a-f]{40}(-dirty)?|unknown.*", p["git_commit"]), p
assert p["build_type"], p
assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", p["started_utc"]), p
assert "--out p" in p["command_line"] and "simulation.dt=" + sys.argv[2] in p["command_line"], p
assert r["scene_copy"] == "scene.toml" and len(r["scene_copy_hash"]) == 16, r
assert r["overrides"] == ["simulation.dt=" + sys.argv[2], "simulation.duration=0.002"], r
EOF
    run --version
    expect_rc 0
    expect_out "commit "
    # --force over a longer run: none of its outputs is left to be taken
    # for this run's (its later VTK snapshots, its force samples).
    run run scene.toml --out f -q
    expect_rc 0
    # t = 0, 0.01, ..., 0.06: 7 snapshots per series (the end is a due
    # step, so no second snapshot of it).
    for stem in fibers walls contacts; do
      [ -f f/${stem}_000006.vtp ] || fail "the long run has 7 $stem snapshots"
    done
    expect_absent f/fibers_000007.vtp
    run run scene.toml --out f -q --force --set simulation.duration=0.015 --set output.force_sample_interval=0
    expect_rc 0
    [ -f f/fibers_000002.vtp ] || fail "the short run's snapshots"
    expect_absent f/fibers_000003.vtp
    expect_absent f/walls_000003.vtp
    expect_absent f/contacts_000003.vtp
    expect_absent f/contact_forces.csv
    [ "$(grep -c '"command_line"' f/run.json)" -eq 1 ] || fail "run.json of the earlier run kept"
    ;;
  *)
    fail "unknown case $CASE"
    ;;
esac
echo "PASS [$CASE]"
