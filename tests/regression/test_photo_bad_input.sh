#!/usr/bin/env bash
# Bad input to the photo commands: exit 2, message naming FILE:LINE and the field, no output.
set -uo pipefail
DGPOS=${DGPOS:-dgpos}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
"$DGPOS" simulate-block -q --demo-flight --write-demo-trajectory "$T/traj.csv" --out "$T/b" || fail "setup"
B="$T/b"

expect_error() {  # expect_error PATTERN OUTFILE -- command...
  local pat=$1 out=$2; shift 3
  "$@" > "$T/stdout" 2> "$T/stderr"
  local rc=$?
  [[ $rc == 2 ]] || fail "exit $rc (want 2) for: $* ($(cat "$T/stderr"))"
  grep -q -- "$pat" "$T/stderr" || fail "message lacks '$pat': $(cat "$T/stderr")"
  [[ ! -e "$out" && ! -e "$out.partial" ]] || fail "output left behind: $out"
}

eo() { "$DGPOS" eo -q --traj "$T/traj.csv" --camera "$B/camera.yaml" --out "$T/eo.csv" "$@"; }

# Events: a bad number at line 4, a duplicate id, time backwards, missing column.
sed '4s/,381[0-9.]*$/,38x1609.4/' "$B/events.csv" > "$T/e1.csv"
expect_error "e1.csv:4: field 'gps_sow': not a finite number" "$T/eo.csv" -- eo --events "$T/e1.csv"
sed '5s/^S1_003/S1_002/' "$B/events.csv" > "$T/e2.csv"
expect_error "e2.csv:5: field 'photo_id': duplicate photo_id 'S1_002'" "$T/eo.csv" -- eo --events "$T/e2.csv"
awk 'NR==4 { sub(/381605/, "381600") } { print }' "$B/events.csv" > "$T/e3.csv"
expect_error "e3.csv:4: field 'gps_sow': event time goes backwards" "$T/eo.csv" -- eo --events "$T/e3.csv"
sed '2s/gps_sow/sow/' "$B/events.csv" > "$T/e4.csv"
expect_error "e4.csv:2: field 'gps_sow': header lacks" "$T/eo.csv" -- eo --events "$T/e4.csv"
# Event outside the trajectory.
printf 'photo_id,gps_week,gps_sow\nX1,809,1000.0\n' > "$T/e5.csv"
expect_error "photo_id X1" "$T/eo.csv" -- eo --events "$T/e5.csv"

# Camera: missing focal length, bad boresight list.
grep -v focal_length_mm "$B/camera.yaml" > "$T/c1.yaml"
expect_error "field 'focal_length_mm': required key is missing" "$T/eo.csv" -- \
  "$DGPOS" eo -q --traj "$T/traj.csv" --events "$B/events.csv" --camera "$T/c1.yaml" --out "$T/eo.csv"
sed 's/^boresight_deg:.*/boresight_deg: [1, 2]/' "$B/camera.yaml" > "$T/c2.yaml"
expect_error "c2.yaml:[0-9]*: field 'boresight_deg': expected three values" "$T/eo.csv" -- \
  "$DGPOS" eo -q --traj "$T/traj.csv" --events "$B/events.csv" --camera "$T/c2.yaml" --out "$T/eo.csv"
# Unknown CRS.
expect_error "crs" "$T/eo.csv" -- eo --events "$B/events.csv" --crs "+proj=nonsense"

# Image points with a wrong column count at line 5; EO without a crs line and no --crs.
"$DGPOS" eo -q --traj "$T/traj.csv" --events "$B/events.csv" --camera "$B/camera.yaml" --out "$T/eo_ok.csv" || fail "eo"
sed '5s/$/,7/' "$B/image_points.csv" > "$T/p1.csv"
expect_error "p1.csv:5: expected 4 columns" "$T/g.csv" -- "$DGPOS" georef -q --eo "$T/eo_ok.csv" --camera "$B/camera.yaml" \
  --image-points "$T/p1.csv" --intersect --out "$T/g.csv"
grep -v '^# crs' "$T/eo_ok.csv" > "$T/eo_nocrs.csv"
expect_error "field 'crs'" "$T/g.csv" -- "$DGPOS" georef -q --eo "$T/eo_nocrs.csv" --camera "$B/camera.yaml" \
  --image-points "$B/image_points.csv" --intersect --out "$T/g.csv"
expect_error "exactly one of" "$T/g.csv" -- "$DGPOS" georef -q --eo "$T/eo_ok.csv" --camera "$B/camera.yaml" \
  --image-points "$B/image_points.csv" --out "$T/g.csv"
# DEM with a missing node.
printf '0 0 100\n10 0 100\n0 10 100\n' > "$T/dem.xyz"
expect_error "dem.xyz: a DEM grid needs" "$T/g.csv" -- "$DGPOS" georef -q --eo "$T/eo_ok.csv" --camera "$B/camera.yaml" \
  --image-points "$B/image_points.csv" --dem "$T/dem.xyz" --out "$T/g.csv"

# Calibrate: a reference image without an event.
sed '4s/^S1_001/ZZ_999/' "$B/eo_truth.csv" > "$T/r1.csv"
expect_error "reference image 'ZZ_999' has no camera event" "$T/calib.json" -- "$DGPOS" calibrate -q --traj "$T/traj.csv" \
  --events "$B/events.csv" --camera "$B/camera.yaml" --reference "$T/r1.csv" --out "$T/calib.json"
expect_error "delay scan" "$T/calib.json" -- "$DGPOS" calibrate -q --traj "$T/traj.csv" --events "$B/events.csv" \
  --camera "$B/camera.yaml" --reference "$B/eo_truth.csv" --scan-step-ms 0 --out "$T/calib.json"

# simulate-block: bad option value names the key.
expect_error "field 'block'" "$T/x/events.csv" -- "$DGPOS" simulate-block -q --demo-flight --set block.forward_overlap=2 \
  --out "$T/x"
echo OK
