#!/usr/bin/env bash
# CLI regression of the signal commands: fir (vs scipy), spectrum, noise, denoise, and bad input
# (exit 2, FILE:LINE:field, no partial output). Needs $DGPOS; the scipy comparisons run when
# /usr/bin/python3 has numpy + scipy (else they are skipped with a message).
set -euo pipefail
DGPOS=${DGPOS:?set DGPOS to the dgpos executable}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
PY=/usr/bin/python3
have_scipy=0
if [ -x "$PY" ] && "$PY" -c "import numpy, scipy.signal" 2>/dev/null; then have_scipy=1; fi

# --- fir: every method runs and has unit DC gain (low-pass) --------------------------------
for m in rectangular bartlett hann hamming blackman kaiser remez ls firls; do
  "$DGPOS" fir --method $m --taps 121 --rate 64 --cutoff 8 --transition 2 --weights 1,10 --out "$T/$m.csv" -q
  [ "$(wc -l < "$T/$m.csv")" -eq 121 ] || fail "fir $m: not 121 taps"
  awk -v m=$m '{s+=$1} END {if (s < 0.99 || s > 1.01) {print "fir " m ": DC gain " s; exit 1}}' "$T/$m.csv" || fail "fir $m DC gain"
done
"$DGPOS" fir --method hamming --taps 121 --rate 64 --cutoff 2 --highpass --out "$T/hp.csv" -q
awk '{s+=$1} END {if (s > 5e-3 || s < -5e-3) exit 1}' "$T/hp.csv" || fail "high-pass passes DC (Hamming ripple is 2e-3)"
if [ $have_scipy = 1 ]; then
  "$PY" - "$T" <<'PYEOF' || fail "fir differs from scipy"
import sys, numpy as np, scipy.signal as ss
T = sys.argv[1]
ref = {"hamming": ss.firwin(121, 8, window="hamming", fs=64), "kaiser": ss.firwin(121, 8, window=("kaiser", 5.0), fs=64),
       "remez": ss.remez(121, [0, 8, 10, 32], [1, 0], weight=[1, 10], fs=64),
       "firls": ss.firls(121, [0, 8, 10, 32], [1, 1, 0, 0], weight=[1, 10], fs=64)}
tol = {"hamming": 1e-15, "kaiser": 1e-15, "remez": 1e-8, "firls": 1e-10}
for k, r in ref.items():
    h = np.loadtxt(f"{T}/{k}.csv")
    e = np.max(np.abs(h - r))
    print(f"fir {k}: max |dgpos - scipy| = {e:.2e}")
    assert e < tol[k], k
PYEOF
else
  echo "SKIP: scipy comparison (no /usr/bin/python3 with scipy)"
fi

# --- spectrum: a 5 Hz sinusoid of amplitude 2 at 64 Hz ------------------------------------
awk 'BEGIN {pi = atan2(0, -1); for (i = 0; i < 4096; i++) printf "%.17g\n", 2 * sin(2 * pi * 5 * i / 64)}' > "$T/sin.txt"
"$DGPOS" spectrum --in "$T/sin.txt" --rate 64 --kind amplitude --out "$T/amp.csv" --plot "$T/amp.svg" -q
awk -F, 'NR > 1 && $2 > m {m = $2; f = $1} END {if (f != 5 || m < 1.999 || m > 2.001) {print f, m; exit 1}}' "$T/amp.csv" ||
  fail "amplitude spectrum peak"
grep -q "<svg" "$T/amp.svg" || fail "no svg plot"
"$DGPOS" spectrum --in "$T/sin.txt" --rate 64 --out "$T/psd.csv" -q
head -1 "$T/psd.csv" | grep -q "^f_hz,psd$" || fail "psd header"

# --- noise + denoise on white noise (variance 1): gamma ~ 0 or white floor ~ 1 -------------
awk 'BEGIN {srand(7); for (i = 0; i < 16384; i++) {u = rand(); v = rand(); printf "%.17g\n", sqrt(-2 * log(u + 1e-300)) * cos(6.283185307179586 * v)}}' > "$T/white.txt"
"$DGPOS" noise --in "$T/white.txt" --rate 64 --window 4096 --step 1024 --wavelet db6 --out "$T/params.csv" -q
head -1 "$T/params.csv" | grep -q "^t_s,gamma,sigma2,sigma_w2$" || fail "noise header"
[ "$(wc -l < "$T/params.csv")" -eq 14 ] || fail "noise: expected 13 windows"
# the model variance at the finest band used (m = levels - 1 = 7) must be ~1 (white, variance 1)
awk -F, 'NR > 1 {v = $3 * 2 ^ (-$2 * 7) + $4; if (v < 0.85 || v > 1.15) {print "window", NR, v; bad = 1}} END {exit bad}' "$T/params.csv" ||
  fail "noise variance of white noise"
"$DGPOS" denoise --in "$T/white.txt" --rate 64 --wavelet db10 --levels 5 --threshold sure --out "$T/dn.txt" -q
[ "$(wc -l < "$T/dn.txt")" -eq 16384 ] || fail "denoise changed the length"
"$DGPOS" denoise --in "$T/white.txt" --rate 64 --wavelet order20 --levels 4 --threshold universal --noise 0,0,1 --out "$T/dn2.txt" -q
# pure white noise, true model, universal threshold: the details vanish, the untouched
# approximation band keeps 2^-4 = 0.0625 of the unit variance
awk '{s += $1 * $1} END {if (s / NR < 0.05 || s / NR > 0.075) {print s / NR; exit 1}}' "$T/dn2.txt" ||
  fail "universal threshold: residual variance not 1/16"

# --- bad input: FILE:LINE:field, exit 2, no output under the final name --------------------
printf '1.0\n2.0\nnan\n4.0\n' > "$T/bad.txt"
set +e
"$DGPOS" spectrum --in "$T/bad.txt" --rate 64 --out "$T/bad.csv" 2> "$T/err.txt"
rc=$?
set -e
[ $rc -eq 2 ] || fail "bad series: exit $rc, expected 2"
grep -q "bad.txt:3: field 'value'" "$T/err.txt" || fail "bad series: message $(cat "$T/err.txt")"
[ ! -e "$T/bad.csv" ] && [ ! -e "$T/bad.csv.partial" ] || fail "partial output left behind"
set +e
"$DGPOS" fir --method triangle --taps 121 --rate 64 --cutoff 8 --out "$T/x.csv" 2> /dev/null; rc1=$?
"$DGPOS" fir --method hann --taps 121 --rate 64 --cutoff 40 --out "$T/x.csv" 2> /dev/null; rc2=$?
"$DGPOS" denoise --in "$T/white.txt" --rate 64 --wavelet db33 --levels 5 --out "$T/x.csv" 2> /dev/null; rc3=$?
set -e
[ $rc1 -eq 2 ] && [ $rc2 -eq 2 ] && [ $rc3 -eq 2 ] || fail "invalid options must exit 2 ($rc1 $rc2 $rc3)"
[ ! -e "$T/x.csv" ] || fail "output written despite invalid options"
echo "test_signal_cli: OK"
