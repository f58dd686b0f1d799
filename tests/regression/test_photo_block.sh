#!/usr/bin/env bash
# Photogrammetry end to end through the CLI: simulate a block (85 ms delay, 0.1 deg boresight),
# calibrate, compute EO with the calibration, georeference the check points without ground
# control; exports and single-ray modes. Tolerances in physical units.
set -euo pipefail
DGPOS=${DGPOS:-dgpos}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$DGPOS" simulate-block -q --demo-flight --write-demo-trajectory "$T/traj.csv" --out "$T/b"
for f in events.csv eo_truth.csv image_points.csv checkpoints.csv camera.yaml sim_truth.json; do
  [[ -s "$T/b/$f" ]] || fail "simulate-block did not write $f"
done
[[ $(grep -c ',check,' "$T/b/checkpoints.csv") == 50 ]] || fail "expected 50 check points"
[[ $(grep -c ',control,' "$T/b/checkpoints.csv") == 47 ]] || fail "expected 47 control points"

# Strips found from the trajectory file itself (no windows given) = same block.
"$DGPOS" simulate-block -q --traj "$T/traj.csv" --out "$T/b2"
# (The file rounds velocities to 1e-5 m/s, so exposure times may differ by a few µs.)
/usr/bin/python3 - "$T/b/events.csv" "$T/b2/events.csv" <<'PY' || fail "strip detection from the trajectory file differs from the demo"
import sys
def ev(p):
    return [l.strip().split(",") for l in open(p) if not l.startswith("#") and not l.startswith("photo_id")]
a, b = ev(sys.argv[1]), ev(sys.argv[2])
assert len(a) == len(b) == 136, (len(a), len(b))
for x, y in zip(a, b):
    assert x[0] == y[0] and abs(float(x[2]) - float(y[2])) < 1e-4, (x, y)
PY

"$DGPOS" calibrate -q --traj "$T/traj.csv" --events "$T/b/events.csv" --camera "$T/b/camera.yaml" \
  --reference "$T/b/eo_truth.csv" --out "$T/calib.json" > "$T/calib.txt"
/usr/bin/python3 - "$T/calib.json" <<'PY' || fail "calibration off"
import json, sys
c = json.load(open(sys.argv[1]))
assert abs(c["delay_s"] - 0.085) < 1e-3, c["delay_s"]
for b in c["boresight_deg"]:
    assert abs(b - 0.1) < 3 / 3600, c["boresight_deg"]
assert len(c["delay_scan"]["delay_s"]) == 41
assert all(s > 0 for s in c["boresight_std_deg"])
PY

"$DGPOS" eo -q --traj "$T/traj.csv" --events "$T/b/events.csv" --camera "$T/b/camera.yaml" --calib "$T/calib.json" \
  --out "$T/eo.csv"
n_img=$(grep -vc '^#' "$T/b/events.csv")
for fmt in pix4d metashape micmac; do
  "$DGPOS" eo -q --traj "$T/traj.csv" --events "$T/b/events.csv" --camera "$T/b/camera.yaml" --calib "$T/calib.json" \
    --format $fmt --out "$T/eo.$fmt.txt"
  [[ $(grep -vc '^#' "$T/eo.$fmt.txt") == $((n_img - 1)) ]] || fail "$fmt export line count"
done
head -1 "$T/eo.micmac.txt" | grep -q '^#F=N X Y Z W P K$' || fail "MicMac format line"

"$DGPOS" georef -q --eo "$T/eo.csv" --camera "$T/b/camera.yaml" --image-points "$T/b/image_points.csv" --intersect \
  --checkpoints "$T/b/checkpoints.csv" --image-sigma-um 4.5 --out "$T/g.csv" > "$T/stats.txt"
cat "$T/stats.txt"
awk '$1=="RMS" { if ($2 > 0.03 || $3 > 0.03 || $4 > 0.05) exit 1; found=1 } END { exit !found }' "$T/stats.txt" \
  || fail "check-point RMS above the image-noise level"
[[ $(grep -vc '^#' "$T/g.csv") == 98 ]] || fail "expected 97 intersected points"

# The same in UTM 32N (EPSG code): the check-point statistics do not depend on the mapping frame.
"$DGPOS" eo -q --traj "$T/traj.csv" --events "$T/b/events.csv" --camera "$T/b/camera.yaml" --calib "$T/calib.json" \
  --crs EPSG:32632 --out "$T/eo_utm.csv"
grep -q '^# crs: EPSG:32632$' "$T/eo_utm.csv" || fail "crs line"
"$DGPOS" georef -q --eo "$T/eo_utm.csv" --camera "$T/b/camera.yaml" --image-points "$T/b/image_points.csv" --intersect \
  --checkpoints "$T/b/checkpoints.csv" --image-sigma-um 4.5 --out "$T/g_utm.csv" > "$T/stats_utm.txt"
diff <(grep -E '^(Mean|STD|RMS|MaxDev)' "$T/stats.txt") <(grep -E '^(Mean|STD|RMS|MaxDev)' "$T/stats_utm.txt") \
  || fail "statistics differ between TM and UTM"

# Single rays onto the mean ground height and onto a DEM (flat grid at the ground height).
"$DGPOS" georef -q --eo "$T/eo.csv" --camera "$T/b/camera.yaml" --image-points "$T/b/image_points.csv" --height 100 \
  --out "$T/g1.csv"
[[ $(grep -vc '^#' "$T/g1.csv") == $(grep -vc '^#' "$T/b/image_points.csv") ]] || fail "single ray: one row per measurement"
awk 'BEGIN { for (e = -4000; e <= 4000; e += 100) for (n = 5636000; n <= 5646000; n += 100) print e, n, 100.0 }' > "$T/dem.xyz"
"$DGPOS" georef -q --eo "$T/eo.csv" --camera "$T/b/camera.yaml" --image-points "$T/b/image_points.csv" --dem "$T/dem.xyz" \
  --out "$T/g2.csv"
/usr/bin/python3 - "$T/g1.csv" "$T/g2.csv" <<'PY' || fail "DEM and height modes disagree on a flat DEM"
import sys
def rows(p):
    return [l.split(",") for l in open(p) if not l.startswith("#") and not l.startswith("point_id")]
a, b = rows(sys.argv[1]), rows(sys.argv[2])
assert len(a) == len(b)
for x, y in zip(a, b):
    assert abs(float(x[1]) - float(y[1])) < 1e-3 and abs(float(x[3]) - 100.0) < 1e-3 and abs(float(y[3]) - 100.0) < 1e-3
PY
echo OK
