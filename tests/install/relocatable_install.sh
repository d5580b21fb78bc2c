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
echo "installed tree at $root: verify and demo ran"
