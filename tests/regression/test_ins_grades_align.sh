#!/bin/bash
# Grade YAMLs (data/grades) equal the built-in presets; dgpos align on simulated static data:
# navigation grade aligns within the thesis' 1'-3' azimuth, tactical is refused (exit 1).
set -euo pipefail
DGPOS=${DGPOS:-dgpos}
SRC=${DGPOS_SOURCE_DIR:-$(dirname "$0")/../..}
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
short=(--set static.duration_s=30 --set strips.order=[4] --set turns.figure_eights=0)
for g in ideal navigation tactical consumer; do
  "$DGPOS" simulate --grade "$g" "${short[@]}" --out "$D/$g-a" -q
  "$DGPOS" simulate "$SRC/data/grades/$g.yaml" "${short[@]}" --out "$D/$g-b" -q
  cmp "$D/$g-a/imu.txt" "$D/$g-b/imu.txt" || { echo "data/grades/$g.yaml differs from --grade $g"; exit 1; }
done
# Alignment: the default 20-min engines-off static, then a one-strip flight.
one=(--set strips.order=[4] --set turns.figure_eights=0)
"$DGPOS" simulate "${one[@]}" --out "$D/nav" -q
"$DGPOS" align --imu "$D/nav/imu.txt" --gps-week 1590 --static 381600,382800 --gyro-bias-sd 0.005 \
  --pos 50.83706394451,6.40321807331,150 --out "$D/nav/align.json" -q
/usr/bin/python3 - "$D/nav/align.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
# Truth: level, heading 0 (runway heading of the default scenario).
dh = (j['fine']['heading_deg'] + 180.0) % 360.0 - 180.0
print('fine alignment: heading error %.2f arcmin, roll %.1f", pitch %.1f"' % (dh * 60, j['fine']['roll_deg'] * 3600, j['fine']['pitch_deg'] * 3600))
assert j['heading_valid'] and abs(dh) * 60 < 3.0 and abs(j['fine']['roll_deg']) * 3600 < 60 and abs(j['fine']['pitch_deg']) * 3600 < 60
PY
"$DGPOS" simulate --grade tactical "${one[@]}" --out "$D/tac" -q
set +e
"$DGPOS" align --imu "$D/tac/imu.txt" --gps-week 1590 --static 381600,382800 --gyro-bias-sd 1 --out "$D/tac/align.json" -q 2> "$D/tac/err"
rc=$?
set -e
[ "$rc" = 1 ] || { echo "tactical alignment should be refused with exit 1, got $rc"; exit 1; }
grep -q "too noisy for gyrocompassing" "$D/tac/err" || { echo "no refusal message"; cat "$D/tac/err"; exit 1; }
grep -q '"heading_valid": false' "$D/tac/align.json"
# Bad input: a window outside the record is a usage error (exit 2).
set +e
"$DGPOS" align --imu "$D/tac/imu.txt" --gps-week 1590 --static 1,2 --out "$D/x.json" -q 2>/dev/null
rc=$?
set -e
[ "$rc" = 2 ] && [ ! -e "$D/x.json" ]
echo OK
