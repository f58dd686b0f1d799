#!/bin/bash
# Real data (../shared/data/drive-0708, consumer MEMS in a car, 34.5 s static at the start):
# dgpos align must refuse gyrocompassing (exit 1, heading null, "too noisy" said) and still
# level: pitch near the IMU mounting pitch the data's repository quotes (-6.79 deg; the car's
# standing slope is unknown, hence 1 deg), measured -6.69 deg.
set -euo pipefail
DGPOS=${DGPOS:-dgpos}
SHARED=${DGPOS_SHARED_DIR:-$(dirname "$0")/../../../shared}
F="$SHARED/data/drive-0708/converted/imu_frd_increments.txt"
if [ ! -f "$F" ]; then echo "SKIP: $F absent"; exit 0; fi
if ! /usr/bin/python3 -c "import json" 2>/dev/null; then echo "SKIP: no /usr/bin/python3"; exit 0; fi
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
set +e
"$DGPOS" align --imu "$F" --gps-week 2374 --static 243262,243295 --pos 40.0966,-105.1474,1601 \
  --gyro-bias-sd 100 --accel-bias-sd 5000 --out "$D/align.json" -q 2> "$D/err"
rc=$?
set -e
[ "$rc" = 1 ] || { echo "expected exit 1 (gyrocompassing refused), got $rc"; cat "$D/err"; exit 1; }
grep -q "too noisy for gyrocompassing" "$D/err"
/usr/bin/python3 - "$D/align.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
c = j['coarse']
print('drive-0708 static: roll %.3f deg, pitch %.3f deg, heading %s' % (c['roll_deg'], c['pitch_deg'], c['heading_deg']))
assert j['heading_valid'] is False and c['heading_deg'] is None
assert abs(c['pitch_deg'] - (-6.79)) < 1.0 and abs(c['roll_deg']) < 5.0
PY
