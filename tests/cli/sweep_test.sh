#!/bin/sh
# Tests of `fiberdem sweep` (docs/sweep.md) and `fiberdem tradeoff` (docs/tradeoffs.md): sweep_test.sh <fiberdem> <work dir> <case>
# A tiny study (6 fibers of 3 nodes poured into a 30 mm cylinder, then
# pressed by a piston) run as child processes. Exit 0 = pass; a failed check
# prints "FAIL [case]: ..." with the captured output.
set -u
EXE=$1
WORK=$2
CASE=$3
. "$(dirname "$0")/cli_lib.sh"
# The sweep table's metrics against the same metric recomputed here from the
# case's time series (printed %.10g): 1e-6 relative, the printed digits with
# a wide margin; a wrong interpolation or row is off by far more.
METRIC_REL_TOL=1e-6
# The first loading ends where the piston has risen more than 1 um (m) above
# its lowest position: a margin over the printed digits of the positions.
RISE_SLACK=1e-6
expect_file() { [ -f "$1" ] || fail "$1 is missing"; }

# The two scenes: a short pour, and a compression that starts from it.
scenes() {
  common='gravity = [0, 0, -9.81]
[[materials]]
bond_damping = 0.0335
contact_damping = 0.016
[contact]
max_overlap_ratio = 2.0
[[walls]]
name = "bottom"
normal = [0, 0, 1]
[[walls]]
name = "container"
type = "cylinder"
radius = 0.015'
  packing='[packing]
count = 6
batch = 6
length = 0.03
nodes = 3'
  cat >pour.toml <<EOF
[simulation]
dt = 1e-5
duration = 0.15
global_damping = 10.0
$common
[output]
interval = 0.01
vtk = false
$packing
EOF
  cat >compress.toml <<EOF
[simulation]
dt = 1e-5
duration = 1.0
$common
[[walls]]
name = "piston"
point = [0, 0, 0.2]
normal = [0, 0, -1]
start_gap = 1e-3
[walls.cycles]
speed = ${1:-0.2}
lower = 0.009
[output]
interval = 0.001
vtk = false
checkpoint_interval = 0.01
$packing
EOF
}

# col FILE NAME: the 1-based index of column NAME in the CSV header.
col() { head -1 "$1" | tr ',' '\n' | grep -nxF -- "$2" | cut -d: -f1; }

# without FILE NAME...: the CSV without the named columns (these tables
# quote no field: checked).
without() {
  f=$1
  shift
  ! grep -q '"' "$f" || fail "$f has quoted fields"
  drop=""
  for c in "$@"; do drop="$drop $(col "$f" "$c")"; done
  awk -F, -v drop="$drop" 'BEGIN { n = split(drop, d, " "); for (i = 1; i <= n; i++) skip[d[i]] = 1 }
    { o = ""; for (i = 1; i <= NF; i++) if (!(i in skip)) o = o (o == "" ? "" : ",") $i; print o }' "$f"
}

# mpi_sweep NP ARGS...: `mpirun -np NP fiberdem sweep ARGS` (FIBERDEM_MPIEXEC,
# oversubscribed; root needs the OMPI_ALLOW_RUN_AS_ROOT variables ctest sets).
mpi_sweep() {
  np=$1
  shift
  [ -n "${FIBERDEM_MPIEXEC:-}" ] || fail "FIBERDEM_MPIEXEC is not set"
  "$FIBERDEM_MPIEXEC" --oversubscribe -np "$np" "$EXE" sweep "$@" >out.txt 2>err.txt
  RC=$?
}

# descendants PID: every process below PID (from /proc; no procps needed).
descendants() {
  for c in $(cat /proc/"$1"/task/*/children 2>/dev/null); do
    echo "$c"
    descendants "$c"
  done
}

# kill_worker_mid_case OUT: SIGKILL to a rank other than 0 (the pid in
# OUT/sweep.lock) whose case child has written a checkpoint; sets vcase (the
# case) and victim. $MP is the background launcher (mpirun, or timeout).
kill_worker_mid_case() {
  victim=""
  n=0
  while [ -z "$victim" ] && [ $n -lt 600 ]; do
    sleep 0.05
    n=$((n + 1))
    [ -f "$1/sweep.lock" ] || continue
    r0=$(sed -n 's/^pid=//p' "$1/sweep.lock")
    for c in $(descendants $MP); do
      d=$(tr '\0' '\n' <"/proc/$c/cmdline" 2>/dev/null | grep '/cases/' | head -1)
      [ -n "$d" ] && [ -f "$d/checkpoint.bin" ] || continue
      p=$(cut -d' ' -f4 "/proc/$c/stat" 2>/dev/null)
      [ -n "$p" ] && [ "$p" != "$r0" ] || continue
      victim=$p
      vcase=$(basename "$d")
    done
  done
  [ -n "$victim" ] || { kill $MP; fail "no worker rank ran a case with a checkpoint"; }
  kill -KILL "$victim"
}

# The tiny study of the MPI cases: one pour per replicate, a grid of two.
mpi_sweep_file() {
  cat >sweep.toml <<EOF
title = "tiny"
scene = "compress.toml"
replicates = $1
[pour]
scene = "pour.toml"
[grid]
contact.mu_ff = [0.5, 1.0]
[metrics]
phi = [0.08, 0.1]
window = [0.07, 0.12]
EOF
}

case "$CASE" in
  run_skip_fail_table)
    scenes
    cat >sweep.toml <<'EOF'
title = "tiny"
scene = "compress.toml"
replicates = 2
[pour]
scene = "pour.toml"
[[cases]]
name = "stable"
[[cases]]
name = "unstable"      # blows up: a failed case that must not stop the others
set = { simulation.dt = 2e-3, simulation.allow_unstable_dt = true, stop.check_interval = 5 }
[grid]
contact.mu_ff = [0.5, 1.0]
[metrics]
phi = [0.08, 0.1]
window = [0.07, 0.12]
EOF
    run sweep sweep.toml --out out --jobs 2
    expect_rc 1
    # Layout: one folder per pour replicate and per case, stable names.
    for d in pour/rep1 pour/rep2 cases/stable_mu_ff-0.5_rep1 cases/stable_mu_ff-1.0_rep1 \
             cases/stable_mu_ff-0.5_rep2 cases/stable_mu_ff-1.0_rep2 cases/unstable_mu_ff-0.5_rep1 \
             cases/unstable_mu_ff-1.0_rep2; do
      expect_file "out/$d/summary.json"
    done
    expect_out "[FAILED] unstable_mu_ff-0.5_rep1"
    # The blown-up case says why, not a JSON error (its bed metrics are null).
    for l in out/logs/unstable_*.log; do
      ! grep -q "json.exception" "$l" || fail "$l: a JSON error instead of the diagnostic"
      grep -q "^error: .*likely cause" "$l" || fail "$l: no diagnostic on stderr"
    done
    for c in stable_mu_ff-0.5_rep1 stable_mu_ff-1.0_rep1 stable_mu_ff-0.5_rep2 stable_mu_ff-1.0_rep2; do
      expect_out "[done] $c: SUCCESS"
      grep -q '"status": "SUCCESS"' "out/cases/$c/summary.json" || fail "$c did not succeed"
    done
    # Every case of replicate 2 starts from the pour of replicate 2 (seed 2).
    grep -qF "simulation.seed=2" out/cases/stable_mu_ff-0.5_rep2/run.json || fail "rep2 seed"
    grep -qF "pour/rep2/checkpoint.bin" out/cases/stable_mu_ff-0.5_rep2/run.json || fail "rep2 bed"
    # The table: a header and 8 rows, parameters and metrics.
    T=out/sweep.csv
    expect_file $T
    [ "$(wc -l <$T)" -eq 9 ] || fail "sweep.csv has $(wc -l <$T) lines, expected 9"
    for c in case replicate cases_name contact.mu_ff status max_piston_force_N \
             piston_force_N_at_phi_0.08 piston_force_N_at_phi_0.1 sigma_rr_Pa_at_phi_0.1 \
             mean_stress_ratio_phi_0.07_0.12 mean_ff_static_fraction_phi_0.07_0.12 bed_height_m; do
      [ -n "$(col $T $c)" ] || fail "sweep.csv lacks column $c"
    done
    grep -q '^unstable_mu_ff-1.0_rep2,2,unstable,.*FAILURE' $T || fail "failed row"
    # One metric recomputed here from the case's own time series: F_p at
    # phi = 0.1 interpolated on the first loading (piston going down), and
    # the largest F_p.
    C=stable_mu_ff-1.0_rep1
    TS=out/cases/$C/timeseries.csv
    ref=$(awk -F, -v P="$(col $TS piston_position_m)" -v F="$(col $TS piston_force_N)" \
          -v S="$(col $TS solid_fraction)" -v slack="$RISE_SLACK" '
      NR == 1 { next }
      NR == 2 { pmin = $P; pp = $S; pf = $F; next }
      { if ($P > pmin + slack) exit; if ($P < pmin) pmin = $P
        if (!done && pp < 0.1 && $S >= 0.1) { v = pf + (0.1 - pp) / ($S - pp) * ($F - pf); done = 1 }
        pp = $S; pf = $F }
      END { printf "%.10g\n", v }' $TS)
    maxref=$(awk -F, -v F="$(col $TS piston_force_N)" 'NR > 1 && (m == "" || $F > m) { m = $F } END { printf "%.10g\n", m }' $TS)
    row=$(grep "^$C," $T)
    got=$(echo "$row" | cut -d, -f"$(col $T piston_force_N_at_phi_0.1)")
    gotmax=$(echo "$row" | cut -d, -f"$(col $T max_piston_force_N)")
    awk -v a="$got" -v b="$ref" -v tol="$METRIC_REL_TOL" 'BEGIN { exit !(b != 0 && (a - b) / b < tol && (b - a) / b < tol) }' ||
      fail "F_p at phi 0.1: table $got, recomputed $ref"
    awk -v a="$gotmax" -v b="$maxref" -v tol="$METRIC_REL_TOL" 'BEGIN { exit !(b > 0 && (a - b) / b < tol && (b - a) / b < tol) }' ||
      fail "max F_p: table $gotmax, recomputed $maxref"
    # Second invocation: finished cases are skipped (nothing runs, nothing
    # is rewritten), the failed ones reported again.
    stamp=$(ls --full-time out/cases/$C/summary.json out/pour/rep1/summary.json)
    sleep 1
    run sweep sweep.toml --out out --jobs 2
    expect_rc 1
    expect_out "[skip] $C: finished"
    expect_out "[skip] pour/rep1: finished"
    expect_out "[FAILED] unstable_mu_ff-0.5_rep1: failed in an earlier sweep"
    expect_no_out "[run]"
    expect_no_out "[resume]"
    [ "$stamp" = "$(ls --full-time out/cases/$C/summary.json out/pour/rep1/summary.json)" ] ||
      fail "finished cases were rewritten"
    # --table-only rewrites the same table.
    cp $T first.csv
    run sweep sweep.toml --out out --table-only
    expect_rc 0
    cmp -s first.csv $T || fail "--table-only gave another table"
    # metrics.band: the value at phi is the mean over phi +- band on the first loading.
    sed 's/^window = .*/&\nband = 0.01/' sweep.toml >band.toml
    run sweep band.toml --out out --table-only
    expect_rc 0
    ref=$(awk -F, -v P="$(col $TS piston_position_m)" -v F="$(col $TS piston_force_N)" \
          -v S="$(col $TS solid_fraction)" -v slack="$RISE_SLACK" '
      NR == 1 { next }
      NR == 2 { pmin = $P }
      { if ($P > pmin + slack) exit; if ($P < pmin) pmin = $P
        if ($S >= 0.09 && $S <= 0.11) { s += $F; n++ } }
      END { printf "%.10g\n", s / n }' $TS)
    got=$(grep "^$C," $T | cut -d, -f"$(col $T piston_force_N_at_phi_0.1)")
    awk -v a="$got" -v b="$ref" -v tol="$METRIC_REL_TOL" 'BEGIN { exit !(b != 0 && (a - b) / b < tol && (b - a) / b < tol) }' ||
      fail "band mean of F_p at phi 0.1: table $got, recomputed $ref"
    cmp -s first.csv $T && fail "band did not change the table"
    # A changed case definition is not mixed with an old result.
    sed -i 's/mu_ff = \[0.5, 1.0\]/mu_ff = [0.5, 1.0, 2.0]/' sweep.toml
    run sweep sweep.toml --out out --jobs 2 --dry-run
    expect_rc 0
    expect_out "stable_mu_ff-2.0_rep1"
    expect_absent out/cases/stable_mu_ff-2.0_rep1
    ;;
  resume)
    # A slow case interrupted by SIGTERM to the sweep keeps its checkpoint;
    # the next invocation resumes it (run --resume) to the end.
    scenes 0.02
    cat >sweep.toml <<'EOF'
scene = "compress.toml"
[pour]
scene = "pour.toml"
EOF
    "$EXE" sweep sweep.toml --out out --jobs 1 >out.txt 2>err.txt &
    PID=$!
    n=0
    while [ ! -f out/cases/base_rep1/run.json ] && [ $n -lt 300 ]; do sleep 0.05; n=$((n + 1)); done
    [ -f out/cases/base_rep1/run.json ] || fail "the case did not start"
    # A second sweep on the same folder is refused while the first runs.
    "$EXE" sweep sweep.toml --out out --jobs 1 >out2.txt 2>err2.txt
    [ $? -eq 2 ] || fail "second concurrent sweep not refused"
    grep -qF "another fiberdem sweep is running in this folder" err2.txt || fail "lock message"
    sleep 1
    kill -TERM $PID
    wait $PID
    RC=$?
    expect_rc 1
    expect_out "[interrupted] base_rep1"
    grep -q '"status": "INTERRUPTED"' out/cases/base_rep1/summary.json || fail "not interrupted"
    t1=$(grep '"simulated_time_s"' out/cases/base_rep1/summary.json)
    run sweep sweep.toml --out out --jobs 1
    expect_rc 0
    expect_out "[skip] pour/rep1: finished"
    expect_out "[resume] base_rep1"
    expect_out "[done] base_rep1: SUCCESS"
    grep -q '"status": "SUCCESS"' out/cases/base_rep1/summary.json || fail "resumed case did not succeed"
    [ "$t1" != "$(grep '"simulated_time_s"' out/cases/base_rep1/summary.json)" ] || fail "no progress"
    # The resumed time series continues without repeated or missing rows.
    awk -F, 'NR > 2 && !($1 > prev) { bad = 1 } NR > 1 { prev = $1 } END { exit bad }' \
      out/cases/base_rep1/timeseries.csv || fail "time column not increasing after resume"
    ;;
  tradeoff)
    # fiberdem tradeoff (docs/tradeoffs.md): a reference with 2 replicates,
    # a knob that changes no physics (error exactly 0), a time-step knob
    # (error > 0), a case with a pour of its own (pour_set) and a
    # two-key case whose keys are valid only together (lower and upper).
    scenes
    cat >study.toml <<'EOF'
title = "tiny study"
scene = "compress.toml"
replicates = 2
[pour]
scene = "pour.toml"
[tradeoff]
phi = [0.06, 0.12]
points = 21
[[cases]]
name = "reference"
[[cases]]
name = "ckpt"
knob = "checkpoints"
replicates = 1
set = { output.checkpoint_interval = 0.02 }
[[cases]]
name = "dt-5e-6"
knob = "time step"
set = { simulation.dt = 5e-6 }
[[cases]]
name = "nodes-4"
knob = "nodes"
replicates = 1
set = { packing.nodes = 4 }
pour_set = { packing.nodes = 4 }
[[cases]]
name = "deep"
knob = "stroke"
replicates = 1
set = { walls.2.cycles.lower = 0.0085, walls.2.cycles.upper = 0.0095 }
EOF
    run tradeoff study.toml --out out --jobs 2
    expect_rc 0
    for d in pour/rep1 pour/rep2 pour/nodes-4_rep1 cases/reference_rep1 cases/reference_rep2 \
             cases/ckpt_rep1 cases/dt-5e-6_rep1 cases/dt-5e-6_rep2 cases/nodes-4_rep1 cases/deep_rep1; do
      expect_file "out/$d/summary.json"
    done
    expect_absent out/cases/ckpt_rep2
    expect_absent out/pour/nodes-4_rep2
    grep -qF "pour/nodes-4_rep1/checkpoint.bin" out/cases/nodes-4_rep1/run.json || fail "nodes-4 bed"
    grep -qF "packing.nodes=4" out/pour/nodes-4_rep1/run.json || fail "nodes-4 pour overrides"
    T=out/tradeoff.csv
    expect_file $T
    expect_file out/tradeoff.md
    ce=$(col $T err_pressure_loading)
    cu=$(col $T err_pressure_unloading)
    cc=$(col $T cpu_time_s)
    [ -n "$ce" ] && [ -n "$cu" ] && [ -n "$cc" ] || fail "tradeoff.csv lacks error or cost columns"
    field() { awk -F, -v k="$1" -v r="$2" -v c="$3" '$2 == k && $3 == r { print $c }' $T; }
    # The checkpoint interval changes nothing: the curves are identical.
    e=$(field ckpt 1 "$ce")
    [ "$e" = "0" ] || fail "checkpoint knob: loading error '$e', expected exactly 0"
    [ "$(field ckpt 1 "$cu")" = "0" ] || fail "checkpoint knob: unloading error not 0"
    # Half the time step moves the curve, by less than the curve itself.
    e=$(field dt-5e-6 1 "$ce")
    awk -v e="$e" 'BEGIN { exit !(e > 0 && e < 1) }' || fail "dt knob: loading error '$e' not in (0, 1)"
    # The replicate scatter: two rows, positive.
    s=$(awk -F, -v c="$ce" '$1 == "scatter_mean" { print $c }' $T)
    awk -v e="$s" 'BEGIN { exit !(e > 0) }' || fail "scatter_mean '$s' not > 0"
    grep -q '^scatter_max,' $T || fail "no scatter_max row"
    c=$(field reference 1 "$cc")
    awk -v e="$c" 'BEGIN { exit !(e > 0) }' || fail "reference CPU time '$c' not > 0"
    for h in "## time step" "## nodes" "## checkpoints" "## stroke" "Replicate scatter"; do
      grep -qF "$h" out/tradeoff.md || fail "tradeoff.md lacks '$h'"
    done
    # --analyze-only rewrites the tables from the folders and runs nothing.
    rm out/tradeoff.csv
    run tradeoff study.toml --out out --analyze-only
    expect_rc 0
    expect_file $T
    expect_no_out "[run]"
    ;;
  tradeoff_bad)
    scenes
    cat >study.toml <<'EOF'
scene = "compress.toml"
[pour]
scene = "pour.toml"
[[cases]]
name = "fast"
set = { simulation.dt = 2e-5 }
EOF
    run tradeoff study.toml --out out
    expect_rc 2
    expect_err "tradeoff.reference: no [[cases]] entry is named 'reference'"
    expect_absent out
    cat >study.toml <<'EOF'
scene = "compress.toml"
[pour]
scene = "pour.toml"
[tradeoff]
phi = [0.5, 0.2]
[[cases]]
name = "reference"
EOF
    run tradeoff study.toml --out out
    expect_rc 2
    expect_err "study.toml:5"
    expect_err "tradeoff.phi"
    expect_absent out
    cat >study.toml <<'EOF'
scene = "compress.toml"
replicates = 2
[[cases]]
name = "reference"
replicates = 3
EOF
    run tradeoff study.toml --out out
    expect_rc 2
    expect_err "cases[0].replicates = 3: must be an integer in [1, replicates]"
    cat >study.toml <<'EOF'
scene = "compress.toml"
[[cases]]
name = "reference"
pour_set = { packing.nodes = 4 }
EOF
    run tradeoff study.toml --out out
    expect_rc 2
    expect_err "pour_set: needs a [pour] table"
    expect_absent out
    ;;
  bad_file)
    scenes
    printf 'scene = "compress.toml"\nreplicate = 2\n' >bad1.toml
    run sweep bad1.toml --out out
    expect_rc 2
    expect_err "bad1.toml:2: replicate: unknown key (did you mean 'replicates'?)"
    printf 'scene = "compress.toml"\n[grid]\ncontact.mu_fff = [0.1, 0.2]\n' >bad2.toml
    run sweep bad2.toml --out out
    expect_rc 2
    expect_err "bad2.toml:3: grid.contact.mu_fff[0]:"
    expect_err "contact.mu_fff: unknown key (did you mean 'mu_ff'?)"
    printf 'scene = "compress.toml"\n[grid]\ncontact.mu_ff = [0.1, -1.0]\n' >bad3.toml
    run sweep bad3.toml --out out
    expect_rc 2
    expect_err "bad3.toml:3: grid.contact.mu_ff[1]:"
    expect_err "contact.mu_ff = -1: must be >= 0"
    printf 'scene = "compress.toml"\n[zip]\ncontact.mu_ff = [0.1, 0.2]\ncontact.mu_fw = [0.1]\n' >bad4.toml
    run sweep bad4.toml --out out
    expect_rc 2
    expect_err "bad4.toml:4: zip.contact.mu_fw: has 1 values, the first zip list 2"
    printf 'scene = "compress.toml"\n[pour]\nscene = "pour.toml"\n[grid]\nsimulation.seed = [1, 2]\n' >bad5.toml
    run sweep bad5.toml --out out
    expect_rc 2
    expect_err "bad5.toml:5: grid.simulation.seed: set by the sweep"
    printf 'scene = "nothere.toml"\n' >bad6.toml
    run sweep bad6.toml --out out
    expect_rc 2
    expect_err "bad6.toml:1: scene = \"nothere.toml\": no such scene file"
    printf 'scene = "compress.toml"\n[grid\n' >bad7.toml
    run sweep bad7.toml --out out
    expect_rc 2
    expect_err "bad7.toml:2"
    expect_err "TOML syntax error"
    expect_absent out
    ;;
  lock)
    # DIR/sweep.lock (docs/sweep.md, "Locks"): host and pid of the holder;
    # stale when its pid is gone on this host or its heartbeat is old.
    scenes
    printf 'scene = "compress.toml"\n[pour]\nscene = "pour.toml"\n' >sweep.toml
    mkdir -p out
    sh -c 'echo $$ >dead.pid'
    printf 'host=%s\npid=%s\nstarted=2026-01-01T00:00:00Z\n' "$(uname -n)" "$(cat dead.pid)" >out/sweep.lock
    run sweep sweep.toml --out out
    expect_rc 0
    expect_out "taking over the stale lock out/sweep.lock (host $(uname -n), pid $(cat dead.pid): no such process on this host)"
    expect_out "[done] base_rep1: SUCCESS"
    expect_absent out/sweep.lock
    # A live holder on another host (fresh heartbeat) is named and refused.
    printf 'host=elsewhere\npid=4242\nstarted=2026-01-01T00:00:00Z\n' >out/sweep.lock
    run sweep sweep.toml --out out
    expect_rc 2
    expect_err "out: another fiberdem sweep is running in this folder (out/sweep.lock: host elsewhere, pid 4242"
    expect_err "after 120 s without heartbeat from another host"
    [ -f out/sweep.lock ] || fail "a refused sweep removed the holder's lock"
    # Its heartbeat 10 minutes old: stale.
    touch -d '-10 minutes' out/sweep.lock
    run sweep sweep.toml --out out
    expect_rc 0
    expect_out "taking over the stale lock out/sweep.lock (host elsewhere, pid 4242: no heartbeat for"
    expect_out "[skip] base_rep1: finished"
    expect_absent out/sweep.lock
    # A run of a case left by an earlier sweep (its case lock held: here by
    # flock(1)) is waited for, then the case runs.
    rm -rf out/cases/base_rep1
    flock out/logs/base_rep1.lock sleep 2 &
    FL=$!
    sleep 0.3
    run sweep sweep.toml --out out
    wait $FL
    expect_rc 0
    expect_out "[wait] base_rep1: a run of it from an earlier sweep is still ending (out/logs/base_rep1.lock held)"
    expect_out "[done] base_rep1: SUCCESS"
    ;;
  mpi_matches_single)
    # `mpirun -np 3 fiberdem sweep` (docs/sweep.md, "Many hosts: MPI"): the
    # same cases as the one-process sweep, spread over the ranks, the same
    # bits: the table (but wall times), every case's time series and final
    # checkpoint byte for byte.
    scenes
    mpi_sweep_file 2
    run sweep sweep.toml --out single --jobs 2
    expect_rc 0
    mpi_sweep 3 sweep.toml --out mpi
    expect_rc 0
    expect_out "3 ranks x 1 at a time"
    expect_out "order (longest first by the check estimate): pour/rep"
    for r in 0 1 2; do
      grep -q "^\[done\] .*(rank $r on " out.txt || fail "rank $r ran no job"
    done
    [ "$(grep -c '^\[done\] .*: SUCCESS' out.txt)" -eq 6 ] || fail "not 6 jobs done"
    without single/sweep.csv wall_time_s >single.csv
    without mpi/sweep.csv wall_time_s >mpi.csv
    [ "$(wc -l <mpi.csv)" -eq 5 ] || fail "mpi sweep.csv has $(wc -l <mpi.csv) lines, expected 5"
    cmp -s single.csv mpi.csv || fail "sweep.csv differs from the one-process sweep's: $(diff single.csv mpi.csv)"
    for c in mu_ff-0.5_rep1 mu_ff-1.0_rep1 mu_ff-0.5_rep2 mu_ff-1.0_rep2; do
      for f in timeseries.csv checkpoint.bin; do
        cmp -s single/cases/$c/$f mpi/cases/$c/$f || fail "$c/$f differs from the one-process sweep's"
      done
    done
    # Again: everything finished, nothing runs.
    mpi_sweep 2 sweep.toml --out mpi
    expect_rc 0
    expect_out "[skip] mu_ff-1.0_rep2: finished"
    expect_no_out "[run]"
    expect_absent mpi/sweep.lock
    ;;
  mpi_kill_rank)
    # A worker rank killed (SIGKILL) in the middle of its case: OpenMPI ends
    # the whole job; the same command again resumes the interrupted cases
    # from their checkpoints and completes the table, equal to the
    # one-process sweep's.
    scenes 0.05
    mpi_sweep_file 1
    run sweep sweep.toml --out single --jobs 2
    expect_rc 0
    [ -n "${FIBERDEM_MPIEXEC:-}" ] || fail "FIBERDEM_MPIEXEC is not set"
    "$FIBERDEM_MPIEXEC" --oversubscribe -np 2 "$EXE" sweep sweep.toml --out mpi >out.txt 2>err.txt &
    MP=$!
    kill_worker_mid_case mpi
    wait $MP
    RC=$?
    [ $RC -ne 0 ] || fail "mpirun exited 0 after a rank was killed"
    ! grep -q '"status": "SUCCESS"' "mpi/cases/$vcase/summary.json" 2>/dev/null ||
      fail "$vcase finished although its rank was killed"
    mpi_sweep 2 sweep.toml --out mpi
    expect_rc 0
    expect_out "[resume] $vcase"
    expect_out "[skip] pour/rep1: finished"
    for c in mu_ff-0.5_rep1 mu_ff-1.0_rep1; do
      grep -q '"status": "SUCCESS"' "mpi/cases/$c/summary.json" || fail "$c did not succeed"
      cmp -s single/cases/$c/checkpoint.bin mpi/cases/$c/checkpoint.bin ||
        fail "$c: final state differs from the one-process sweep's"
    done
    # The window means average the time series rows, and an interrupted run
    # adds one at its stop time (until resumed outputs are cut back to the
    # checkpoint, issue 18 item 2): they are left out here; every other
    # column is compared bit for bit.
    means="mean_stress_ratio_phi_0.07_0.12 mean_ff_static_fraction_phi_0.07_0.12"
    without single/sweep.csv wall_time_s $means >single.csv
    without mpi/sweep.csv wall_time_s $means >mpi.csv
    [ "$(wc -l <mpi.csv)" -eq 3 ] || fail "mpi sweep.csv has $(wc -l <mpi.csv) lines, expected 3"
    cmp -s single.csv mpi.csv || fail "sweep.csv differs from the one-process sweep's: $(diff single.csv mpi.csv)"
    ;;
  mpi_lost_rank_recovery)
    # With an MPI that keeps the job going when a rank dies (OpenMPI's
    # mpirun --enable-recovery), rank 0 takes the silent worker as dead
    # after kWorkerSilence (15 s) and resumes its case on another rank: the one
    # job completes, equal to the one-process sweep (as mpi_kill_rank).
    scenes 0.05
    mpi_sweep_file 1
    run sweep sweep.toml --out single --jobs 2
    expect_rc 0
    [ -n "${FIBERDEM_MPIEXEC:-}" ] || fail "FIBERDEM_MPIEXEC is not set"
    # (timeout: MPI_Finalize with a dead peer would spin; the sweep leaves without it)
    timeout 120 "$FIBERDEM_MPIEXEC" --oversubscribe --enable-recovery -np 3 "$EXE" sweep sweep.toml --out mpi \
      >out.txt 2>err.txt &
    MP=$!
    kill_worker_mid_case mpi
    wait $MP
    RC=$?
    expect_rc 0
    expect_out "sweep: rank "
    expect_out "sent nothing for 15 s; taken as dead, its cases go to other ranks"
    expect_out "[resume] $vcase"
    expect_out "sweep: 3 of 3 jobs finished"
    for c in mu_ff-0.5_rep1 mu_ff-1.0_rep1; do
      cmp -s single/cases/$c/checkpoint.bin mpi/cases/$c/checkpoint.bin ||
        fail "$c: final state differs from the one-process sweep's"
    done
    means="mean_stress_ratio_phi_0.07_0.12 mean_ff_static_fraction_phi_0.07_0.12"
    without single/sweep.csv wall_time_s $means >single.csv
    without mpi/sweep.csv wall_time_s $means >mpi.csv
    cmp -s single.csv mpi.csv || fail "sweep.csv differs from the one-process sweep's: $(diff single.csv mpi.csv)"
    ;;
  *)
    echo "FAIL [$CASE]: unknown case"
    exit 1
    ;;
esac
echo "PASS [$CASE]"
