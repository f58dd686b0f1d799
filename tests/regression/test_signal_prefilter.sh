#!/usr/bin/env bash
# `dgpos prefilter` on (1) a simulated 64 Hz navigation-grade record with known motion, a 20 Hz
# dither-like line, a 15 Hz vibration and white noise, and (2) the shared real drive IMU file
# (100 Hz, skipped when ../shared is absent). Checks from the report spectra (Welch PSD of the
# rates before/after): pass band untouched (power ratio within 1 %), stop band removed.
set -euo pipefail
DGPOS=${DGPOS:?set DGPOS to the dgpos executable}
SRC=${DGPOS_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
SHARED=${DGPOS_SHARED_DIR:-$SRC/../shared}
CFG=$SRC/configs/prefilter.yaml
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# Mean PSD ratio after/before over [f0, f1] for every channel of REPORT.spectra.csv.
ratio_ok() {  # file f0 f1 lo hi
  awk -F, -v f0=$2 -v f1=$3 -v lo=$4 -v hi=$5 'NR == 1 {nc = NF; next}
    $1 >= f0 && $1 <= f1 {for (c = 2; c < nc; c += 2) {b[c] += $c; a[c] += $(c + 1)}}
    END {for (c = 2; c < nc; c += 2) {r = a[c] / b[c]; if (r < lo || r > hi) {printf "channel %d ratio %g\n", c / 2, r; bad = 1}}; exit bad}' "$1"
}

# 1) Simulated 64 Hz nav-grade record: 600 s, FRD increments (kfgins layout).
awk 'BEGIN {srand(11); pi = atan2(0, -1); dt = 1 / 64;
  for (i = 1; i <= 38400; i++) {
    t = i * dt;
    n1 = (rand() - 0.5) * 3.5e-7; n2 = (rand() - 0.5) * 3.5e-7; n3 = (rand() - 0.5) * 3.5e-7;
    gx = (0.01 * sin(2 * pi * 0.3 * t) + 2e-3 * sin(2 * pi * 20 * t)) * dt + n1;
    gy = 5e-3 * cos(2 * pi * 0.7 * t) * dt + n2;
    gz = 1e-4 * dt + n3;
    ax = 0.2 * sin(2 * pi * 0.5 * t) * dt + (rand() - 0.5) * 3.5e-6;
    ay = 0.1 * dt + (rand() - 0.5) * 3.5e-6;
    az = (-9.81 + 0.3 * sin(2 * pi * 15 * t)) * dt + (rand() - 0.5) * 3.5e-6;
    printf "%.6f %.12e %.12e %.12e %.12e %.12e %.12e\n", 100000 + t, gx, gy, gz, ax, ay, az }}' > "$T/nav64.txt"
for m in bartlett hann hamming blackman kaiser remez ls butterworth; do
  "$DGPOS" prefilter --imu "$T/nav64.txt" --imu-format kfgins --config "$CFG" --method $m --week 2000 \
    --out "$T/out_$m.txt" --report "$T/rep_$m" -q
  [ "$(wc -l < "$T/out_$m.txt")" -eq 38400 ] || fail "$m: sample count changed"
  ratio_ok "$T/rep_$m.spectra.csv" 0 4 0.99 1.01 || fail "$m: pass band [0, 4] Hz changed"
  ratio_ok "$T/rep_$m.spectra.csv" 12 32 0 1e-3 || fail "$m: stop band [12, 32] Hz not removed"
done
# linear phase: tags shifted by L/2 = 60 samples, 60 fewer samples
"$DGPOS" prefilter --imu "$T/nav64.txt" --config "$CFG" --method hamming --set prefilter.phase=linear --week 2000 \
  --out "$T/lin.txt" -q
[ "$(wc -l < "$T/lin.txt")" -eq 38340 ] || fail "linear: expected 38340 samples"
first_in=$(head -1 "$T/nav64.txt" | cut -d' ' -f1); first_out=$(head -1 "$T/lin.txt" | cut -d' ' -f1)
awk -v a=$first_in -v b=$first_out 'BEGIN {if (a + 0 != b + 0) exit 1}' || fail "linear: first tag $first_out != $first_in"
# dither removal only: the 20 Hz line (file x = forward = dgpos RFU y: column gy) goes,
# the pass band stays
"$DGPOS" prefilter --imu "$T/nav64.txt" --config "$CFG" --method dither --week 2000 --out "$T/dit.txt" --report "$T/dit" -q
awk -F, 'NR > 1 && $1 >= 19.5 && $1 <= 20.5 {b += $4; a += $5} END {if (a / b > 0.05) {print a / b; exit 1}}' \
  "$T/dit.spectra.csv" || fail "dither: 20 Hz line not removed"
ratio_ok "$T/dit.spectra.csv" 0 4 0.999 1.001 || fail "dither: pass band changed"
# ls + de-noising: runs, writes noise windows with the documented header
"$DGPOS" prefilter --imu "$T/nav64.txt" --config "$CFG" --method ls+denoise --week 2000 --out "$T/dn.txt" --report "$T/dn" -q
head -1 "$T/dn.noise_gx.csv" | grep -q "^t_s,gamma,sigma2,sigma_w2$" || fail "ls+denoise: noise table"
ratio_ok "$T/dn.spectra.csv" 12 32 0 1e-3 || fail "ls+denoise: stop band"
# bad config value: exit 2 naming the file and key
set +e
"$DGPOS" prefilter --imu "$T/nav64.txt" --config "$CFG" --method median --week 2000 --out "$T/bad.txt" 2> "$T/err.txt"
rc=$?
set -e
[ $rc -eq 2 ] || fail "bad method: exit $rc"
grep -q "prefilter.method" "$T/err.txt" || fail "bad method: message $(cat "$T/err.txt")"
[ ! -e "$T/bad.txt" ] || fail "bad method: output written"

# 2) Real drive IMU (100 Hz consumer MEMS), cut-off 10 Hz.
DRIVE=$SHARED/data/drive-0708/converted/imu_frd_increments.txt
if [ -f "$DRIVE" ]; then
  n=$(wc -l < "$DRIVE")
  for m in ls remez ls+denoise; do
    "$DGPOS" prefilter --imu "$DRIVE" --config "$CFG" --method $m --set prefilter.cutoff_hz=10 --week 2374 \
      --out "$T/drive_$m.txt" --report "$T/drive_$m" -q
    [ "$(wc -l < "$T/drive_$m.txt")" -eq "$n" ] || fail "drive $m: sample count changed"
  done
  for m in ls remez; do
    ratio_ok "$T/drive_$m.spectra.csv" 0 5 0.99 1.01 || fail "drive $m: pass band changed"
    ratio_ok "$T/drive_$m.spectra.csv" 13 50 0 1e-3 || fail "drive $m: stop band not removed"
  done
else
  echo "SKIP: shared drive data not found at $DRIVE"
fi
echo "test_signal_prefilter: OK"
