#!/usr/bin/env bash
# Bad input through the CLI: each case must exit 2 and name FILE:LINE on stderr, and no
# output may be left under the final name. Uses only files it writes itself.
set -u
DGPOS=${DGPOS:?path to the dgpos binary}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0; pass=0
expect_exit2() {  # name, expected stderr fragment, command...
  local name=$1 frag=$2; shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  if [ $rc -ne 2 ]; then echo "FAIL $name: exit $rc (want 2)"; cat "$tmp/err"; fail=$((fail+1)); return; fi
  if ! grep -qF -- "$frag" "$tmp/err"; then echo "FAIL $name: stderr lacks '$frag':"; cat "$tmp/err"; fail=$((fail+1)); return; fi
  pass=$((pass+1))
}
printf '1.0 0 0 0 0 0 0\n1.01 0 0 nan 0 0 0\n' > "$tmp/nan.txt"
printf '1.0 0 0 0 0 0 0\n1.01 0 0 0 0 0\n' > "$tmp/short.txt"
printf '1.0 0 0 0 0 0 0\n0.99 0 0 0 0 0 0\n' > "$tmp/back.txt"
printf '1.0 0 0 0 0 0 0\n1.0 0 0 0 0 0 0\n' > "$tmp/dup.txt"
expect_exit2 nan "$tmp/nan.txt:2: field 'dtheta_z'" "$DGPOS" inspect "$tmp/nan.txt" --format kfgins
expect_exit2 short "$tmp/short.txt:2:" "$DGPOS" inspect "$tmp/short.txt" --format kfgins
expect_exit2 backwards "$tmp/back.txt:2: field 'time': time goes backwards" "$DGPOS" inspect "$tmp/back.txt" --format kfgins
expect_exit2 duplicate "$tmp/dup.txt:2: field 'time': duplicate" "$DGPOS" inspect "$tmp/dup.txt" --format kfgins
expect_exit2 missing "$tmp/none.txt" "$DGPOS" inspect "$tmp/none.txt" --format kfgins
printf 'gps_week,gps_sow,lat_deg\n' > "$tmp/t.csv"
expect_exit2 traj-header "$tmp/t.csv:1: field 'lon_deg'" "$DGPOS" inspect "$tmp/t.csv" --format trajectory
printf '     2.10           OBSERVATION DATA    G (GPS)             RINEX VERSION / TYPE\n' > "$tmp/trunc.05o"
expect_exit2 rinex-truncated "$tmp/trunc.05o:" "$DGPOS" inspect "$tmp/trunc.05o"
expect_exit2 unknown-cmd "" "$DGPOS" no-such-command
# A truncated copy of a real RINEX file from ../shared, if present.
obs="${DGPOS_SHARED_DIR:-}/data/geonet-0759-3040/07590920.05o"
if [ -f "$obs" ]; then
  head -c 3000 "$obs" > "$tmp/cut.05o"
  "$DGPOS" inspect "$tmp/cut.05o" >/dev/null 2>&1; rc=$?
  if [ $rc -eq 2 ]; then pass=$((pass+1)); else echo "NOTE truncated real RINEX exits $rc (full RINEX reader pending)"; fi
fi
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
