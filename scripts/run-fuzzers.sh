#!/usr/bin/env bash
# Runs every libFuzzer target in BUILD_DIR for SECONDS each, seeded from data/fuzz-seeds/<target>
# (if present). A crash fails the script and leaves the reproducer in build-fuzz/crashes/.
set -euo pipefail
dir=${1:-build-fuzz}; secs=${2:-30}
mkdir -p "$dir/crashes"
n=0
for f in $(find "$dir" -maxdepth 3 -type f -name '*_fuzz' -perm -u+x | sort); do
  name=$(basename "$f")
  corpus="$dir/corpus/$name"; mkdir -p "$corpus"
  seeds="data/fuzz-seeds/${name%_fuzz}"
  [ -d "$seeds" ] && cp -n "$seeds"/* "$corpus"/ 2>/dev/null || true
  echo "fuzz: $name for ${secs}s"
  "$f" -max_total_time="$secs" -max_len=8192 -rss_limit_mb=2048 -artifact_prefix="$dir/crashes/$name-" "$corpus" 2>"$dir/$name.log" \
    || { tail -40 "$dir/$name.log"; echo "fuzz: $name FAILED"; exit 1; }
  tail -1 "$dir/$name.log"
  n=$((n+1))
done
echo "fuzz: $n targets clean"
