# Shared helpers of the shell tests that drive the real fiberdem executable
# (tests/cli/cli_test.sh, tests/cli/sweep_test.sh,
# tests/stability/check_cli_test.sh). Source it after setting EXE, WORK and
# CASE; it starts in a fresh $WORK. run <args...>: stdout -> out.txt,
# stderr -> err.txt, exit code -> $RC. fail prints "FAIL [case]: ..." with
# the captured output and exits 1.
rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK" || exit 1

fail() {
  echo "FAIL [$CASE]: $*"
  echo "--- stdout"; cat out.txt 2>/dev/null
  echo "--- stderr"; cat err.txt 2>/dev/null
  exit 1
}
run() {
  "$EXE" "$@" >out.txt 2>err.txt
  RC=$?
}
expect_rc() { [ "$RC" -eq "$1" ] || fail "exit code $RC, expected $1"; }
expect_err() { grep -qF -- "$1" err.txt || fail "stderr lacks: $1"; }
expect_out() { grep -qF -- "$1" out.txt || fail "stdout lacks: $1"; }
expect_no_out() { ! grep -qF -- "$1" out.txt || fail "stdout has: $1"; }
expect_absent() { [ ! -e "$1" ] || fail "$1 was created"; }
