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
          -v S="$(col $TS solid_fraction)" '
      NR == 1 { next }
      NR == 2 { pmin = $P; pp = $S; pf = $F; next }
      { if ($P > pmin + 1e-6) exit; if ($P < pmin) pmin = $P
        if (!done && pp < 0.1 && $S >= 0.1) { v = pf + (0.1 - pp) / ($S - pp) * ($F - pf); done = 1 }
        pp = $S; pf = $F }
      END { printf "%.10g\n", v }' $TS)
    maxref=$(awk -F, -v F="$(col $TS piston_force_N)" 'NR > 1 && (m == "" || $F > m) { m = $F } END { printf "%.10g\n", m }' $TS)
    row=$(grep "^$C," $T)
    got=$(echo "$row" | cut -d, -f"$(col $T piston_force_N_at_phi_0.1)")
    gotmax=$(echo "$row" | cut -d, -f"$(col $T max_piston_force_N)")
    awk -v a="$got" -v b="$ref" 'BEGIN { exit !(b != 0 && (a - b) / b < 1e-6 && (b - a) / b < 1e-6) }' ||
      fail "F_p at phi 0.1: table $got, recomputed $ref"
    awk -v a="$gotmax" -v b="$maxref" 'BEGIN { exit !(b > 0 && (a - b) / b < 1e-6 && (b - a) / b < 1e-6) }' ||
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
          -v S="$(col $TS solid_fraction)" '
      NR == 1 { next }
      NR == 2 { pmin = $P }
      { if ($P > pmin + 1e-6) exit; if ($P < pmin) pmin = $P
        if ($S >= 0.09 && $S <= 0.11) { s += $F; n++ } }
      END { printf "%.10g\n", s / n }' $TS)
    got=$(grep "^$C," $T | cut -d, -f"$(col $T piston_force_N_at_phi_0.1)")
    awk -v a="$got" -v b="$ref" 'BEGIN { exit !(b != 0 && (a - b) / b < 1e-6 && (b - a) / b < 1e-6) }' ||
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
  *)
    echo "FAIL [$CASE]: unknown case"
    exit 1
    ;;
esac
echo "PASS [$CASE]"
