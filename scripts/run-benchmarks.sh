#!/usr/bin/env bash
# Runs every benchmark program in BUILD/bench and writes JSON + console output to out/bench/.
# Figures are compared as ratios to baselines measured in the same run (see each *_bench.cpp).
set -euo pipefail
build=${1:-build}
mkdir -p out/bench
for b in "$build"/bench/dgpos_*_bench; do
  [ -x "$b" ] || continue
  n=$(basename "$b")
  echo "== $n"
  "$b" --benchmark_min_time=0.5 --benchmark_out="out/bench/$n.json" --benchmark_out_format=json | tee "out/bench/$n.txt"
done
