#!/usr/bin/env bash
# Records the outputs of a fixed set of runs, with wall times taken out, so that a refactoring
# can be checked to change no behaviour: run it before and after, then `diff -r` the folders.
#
#   scripts/golden.sh OUT_DIR        (uses the dev profile; set CARGO_TARGET_DIR as you like)
#
# Runs: frf-run on the paper's config (default and seed models, OBJ exports) and on every scene
# in scenes/ (both models appear there), and the rapier examples' text output.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: scripts/golden.sh OUT_DIR}
mkdir -p "$out"
cargo build --quiet --bin frf-run --example drop_blobs --example props
bin=${CARGO_TARGET_DIR:-target}/debug
# Wall times are the only outputs that may differ between identical runs: frf-run leaves them
# out itself (--no-wall-times), the examples' are cut out here.
strip() { sed -E 's/ +frf [0-9.]+ us//'; }

run() { # name, args...
  local name=$1; shift
  mkdir -p "$out/$name"
  "$bin/frf-run" "$@" --no-wall-times --obj-dir "$out/$name" 2>"$out/$name.err" >"$out/$name.jsonl"
}
run config Data/config.txt --duration 12 --interval 0.25 --obj-at 0,1,3,6,12
run config_seed Data/config.txt --seed --duration 6 --interval 0.25 --obj-at 2,6
run config_calibrated Data/config.txt --set model=calibrated --set material=honey --duration 6 --interval 0.25 --obj-at 6
for s in scenes/*.scene; do
  run "scene_$(basename "$s" .scene)" "$s" --duration 6 --interval 0.25 --obj-at 3,6
done
"$bin/examples/drop_blobs" --seconds 8 | strip >"$out/drop_blobs.txt"
"$bin/examples/props" --seconds 8 | strip >"$out/props.txt"
echo "golden outputs in $out: $(find "$out" -type f | wc -l) files"
