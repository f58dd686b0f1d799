#!/usr/bin/env bash
# The generic CSV IMU format end to end (docs/formats.md "Generic delimited text"): a simulated
# mission's kfgins IMU file rewritten as a semicolon CSV with a header, named and permuted
# columns and RFU axes gives the same `dgpos run` results as the original; so does
# `dgpos integrate` on drive-0708 (when ../shared is there) with --imu-format csv --imu-csv.
# Bad column maps stop with FILE:LINE:key and leave no output folder.
set -u
DGPOS=${DGPOS:?}; SRC=${DGPOS_SOURCE_DIR:-.}
SHARED=${DGPOS_SHARED_DIR:-$SRC/../shared}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
ok() { pass=$((pass+1)); }
bad() { echo "FAIL: $*"; fail=$((fail+1)); }

# kfgins (sow, dtheta FRD, dv FRD) -> "dvR;dvF;dvU;t;dthR;dthF;dthU" in RFU, moving the digits
# as text (R = right = FRD y, F = FRD x, U = -FRD z), so every value stays bit-identical.
to_csv() {
  awk 'function neg(x) { return substr(x, 1, 1) == "-" ? substr(x, 2) : "-" x }
       BEGIN { print "# converted from kfgins"; print "dvR;dvF;dvU;t;dthR;dthF;dthU" }
       /^#/ || NF == 0 { next }
       { print $6 ";" $5 ";" neg($7) ";" $1 ";" $3 ";" $2 ";" neg($4) }' "$1" > "$2"
}
MAP='{delimiter: ";", header_lines: 2, time_col: t, gyro_cols: [dthR, dthF, dthU], accel_cols: [dvR, dvF, dvU], gyro_unit: rad, axes: RFU}'
same() {  # data lines of two CSV outputs identical
  cmp -s <(grep -v '^#' "$1") <(grep -v '^#' "$2")
}

# 1. dgpos run: kfgins vs csv on a simulated mission (two strips to keep it short; too few
# photos for the delay scan, so without calibration).
"$DGPOS" simulate -q --set seed=5 --set 'strips.order=[0,1]' --out "$tmp/m" > /dev/null 2>&1 && ok || bad "simulate"
to_csv "$tmp/m/imu.txt" "$tmp/m/imu.csv"
NOCAL="--set processing.calibrate=false"
"$DGPOS" run -q --no-report "$tmp/m/mission.yaml" --out "$tmp/a" $NOCAL > "$tmp/a.txt" 2>&1 && ok || { bad "run kfgins"; cat "$tmp/a.txt"; }
"$DGPOS" run -q --no-report "$tmp/m/mission.yaml" --out "$tmp/b" $NOCAL --set imu.file=imu.csv --set imu.format=csv \
  --set "imu.csv=$MAP" > "$tmp/b.txt" 2>&1 && ok || { bad "run csv"; cat "$tmp/b.txt"; }
for f in trajectory.csv eo.csv checkpoints.csv ground.csv; do
  [ -s "$tmp/a/$f" ] && same "$tmp/a/$f" "$tmp/b/$f" && ok || bad "run: $f differs between kfgins and csv input"
done
grep -q '"format": "csv"' "$tmp/b/summary.json" && ok || bad "summary.json does not record imu format csv"

# 2. Bad column maps in the mission: exit 2, FILE:LINE and the key; no output folder left.
sed -e 's/^  file: imu.txt/  file: imu.csv/' -e 's/^  format: kfgins/  format: csv\n  csv:\n    gyro_colums: [1, 2, 3]/' \
  "$tmp/m/mission.yaml" > "$tmp/m/badkey.yaml"
line=$(grep -n gyro_colums "$tmp/m/badkey.yaml" | cut -d: -f1)
"$DGPOS" run -q "$tmp/m/badkey.yaml" --out "$tmp/bad1" 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "badkey.yaml:$line:.*imu.csv.gyro_colums" "$tmp/err" && [ ! -e "$tmp/bad1" ] && ok ||
  { bad "unknown column-map key rc=$rc"; cat "$tmp/err"; }
"$DGPOS" run -q "$tmp/m/mission.yaml" --out "$tmp/bad2" --set imu.file=imu.csv --set imu.format=csv \
  --set "imu.csv={delimiter: ';', header_lines: 2, time_col: time}" 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "imu.csv:2:.*time" "$tmp/err" && grep -q "no column named 'time'" "$tmp/err" && [ ! -e "$tmp/bad2" ] && ok ||
  { bad "missing header name rc=$rc"; cat "$tmp/err"; }
"$DGPOS" run -q "$tmp/m/mission.yaml" --out "$tmp/bad3" --set imu.format=xsens 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "imu.format" "$tmp/err" && ok || { bad "unknown imu.format rc=$rc"; cat "$tmp/err"; }

# 3. dgpos integrate on real data: kfgins vs --imu-format csv --imu-csv.
CFG="$SRC/configs/drive-0708.yaml"
I="$SHARED/data/drive-0708/converted/imu_frd_increments.txt"
if [ -f "$I" ]; then
  to_csv "$I" "$tmp/drive.csv"
  "$DGPOS" integrate -q --config "$CFG" --out "$tmp/k.csv" 2> "$tmp/err" && ok || { bad "integrate kfgins"; cat "$tmp/err"; }
  "$DGPOS" integrate -q --config "$CFG" --imu "$tmp/drive.csv" --imu-format csv --imu-csv "$MAP" --out "$tmp/c.csv" 2> "$tmp/err" &&
    ok || { bad "integrate csv"; cat "$tmp/err"; }
  [ -s "$tmp/k.csv" ] && same "$tmp/k.csv" "$tmp/c.csv" && ok || bad "integrate: csv input gives another trajectory"
  "$DGPOS" integrate -q --config "$CFG" --imu "$tmp/drive.csv" --imu-format csv --imu-csv '{axes: FRX}' --out "$tmp/e.csv" 2> "$tmp/err"; rc=$?
  [ $rc -eq 2 ] && grep -q -- "--imu-csv:1:.*axes" "$tmp/err" && [ ! -e "$tmp/e.csv" ] && ok || { bad "bad --imu-csv rc=$rc"; cat "$tmp/err"; }
  "$DGPOS" integrate -q --config "$CFG" --imu-csv "$MAP" --out "$tmp/e.csv" 2> "$tmp/err"; rc=$?
  [ $rc -eq 2 ] && grep -q -- "--imu-format csv" "$tmp/err" && ok || { bad "--imu-csv without csv format rc=$rc"; cat "$tmp/err"; }
else
  echo "SKIP integrate part: $I absent"
fi

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
