#!/usr/bin/env bash
# dgpos inspect on the real files in ../shared (skipped when absent): the drive IMU file at
# 100 Hz with its span, the RTKLIB solution's epoch count and fix count.
set -u
DGPOS=${DGPOS:?}; S=${DGPOS_SHARED_DIR:-}/data
[ -d "$S/drive-0708" ] || { echo "skipped: no shared data"; exit 0; }
fail=0
out=$("$DGPOS" inspect "$S/drive-0708/converted/imu_frd_increments.txt" --format kfgins) || fail=1
echo "$out"
echo "$out" | grep -q "samples: 54860" || { echo "FAIL sample count"; fail=1; }
echo "$out" | grep -q "nominal 100 Hz" || { echo "FAIL rate"; fail=1; }
echo "$out" | grep -q "548.731 s" || { echo "FAIL span"; fail=1; }
out=$("$DGPOS" inspect "$S/drive-0708/gnss_1934_sf.pos") || fail=1
echo "$out" | grep -q "epochs: 2197" || { echo "FAIL pos epochs"; fail=1; }
echo "$out" | grep -q "fix 2189" || { echo "FAIL pos fixes"; fail=1; }
[ $fail -eq 0 ] && echo "1 passed, 0 failed" || echo "0 passed, 1 failed"
exit $fail
