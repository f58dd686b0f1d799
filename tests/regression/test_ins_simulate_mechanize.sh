#!/bin/bash
# issue 3 "done when": dgpos simulate --grade ideal, then dgpos mechanize --init-from truth
# closes on the ~57-min default flight within 5 cm anywhere (measured: ~2 mm, docs/ins.md).
set -euo pipefail
DGPOS=${DGPOS:-dgpos}
if ! /usr/bin/python3 -c "import numpy" 2>/dev/null; then echo "SKIP: /usr/bin/python3 lacks numpy"; exit 0; fi
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
"$DGPOS" simulate --grade ideal --out "$D" -q
"$DGPOS" mechanize --imu "$D/imu.txt" --imu-format kfgins --init-from "$D/truth.csv" --out "$D/T.csv" -q
# Same seed -> bit-identical files (docs/simulator.md "Seeds").
"$DGPOS" simulate --grade navigation --set static.duration_s=60 --set strips.order=[0] --out "$D/n1" -q
"$DGPOS" simulate --grade navigation --set static.duration_s=60 --set strips.order=[0] --out "$D/n2" -q
cmp "$D/n1/imu.txt" "$D/n2/imu.txt"
cmp "$D/n1/truth.csv" "$D/n2/truth.csv"
# The resolved scenario reproduces the run.
"$DGPOS" simulate "$D/n1/scenario.yaml" --out "$D/n3" -q
cmp "$D/n1/imu.txt" "$D/n3/imu.txt"
# --init at rest on the 20-min static part (first 72000 samples of the ideal 100-Hz file).
head -n 72000 "$D/imu.txt" > "$D/static.txt"
"$DGPOS" mechanize --imu "$D/static.txt" --gps-week 1590 --init 50.83706394451,6.40321807331,150,0,0,0 --out "$D/S.csv" -q
tail -n 1 "$D/S.csv" | awk -F, '{ d = ($3 - 50.83706394451) * 111000; e = ($4 - 6.40321807331) * 70000;
  if (d < -0.01 || d > 0.01 || e < -0.01 || e > 0.01) { print "static drift", d, e; exit 1 } }'
# A gap in the IMU file: exit 2 naming the file, no output under the final name.
awk 'NR != 5000' "$D/static.txt" > "$D/gap.txt"
set +e
"$DGPOS" mechanize --imu "$D/gap.txt" --gps-week 1590 --init 50.8,6.4,150,0,0,0 --out "$D/G.csv" -q 2> "$D/gap.err"
rc=$?
set -e
[ "$rc" = 2 ] || { echo "gap: expected exit 2, got $rc"; exit 1; }
grep -q "gap.txt" "$D/gap.err" || { echo "gap error does not name the file"; cat "$D/gap.err"; exit 1; }
[ ! -e "$D/G.csv" ] && [ ! -e "$D/G.csv.partial" ] || { echo "partial output left"; exit 1; }
# Bad input: unknown key -> exit 2 naming the key, nothing written under the final name.
set +e
"$DGPOS" simulate --set strips.headng_deg=10 --out "$D/bad" -q 2> "$D/err.txt"
rc=$?
set -e
[ "$rc" = 2 ] || { echo "expected exit 2 for an unknown key, got $rc"; exit 1; }
grep -q "strips.headng_deg" "$D/err.txt" || { echo "error does not name the key:"; cat "$D/err.txt"; exit 1; }
[ ! -e "$D/bad/imu.txt" ] || { echo "partial output left"; exit 1; }
/usr/bin/python3 - "$D/truth.csv" "$D/T.csv" 0.05 0.05 0.0001 <<'PY'
import sys
import numpy as np


def load(path):
    with open(path) as f:
        lines = [l for l in f if not l.startswith('#')]
    names = lines[0].strip().split(',')
    data = np.loadtxt(lines[1:], delimiter=',')
    return {n: data[:, i] for i, n in enumerate(names)}


a, b = load(sys.argv[1]), load(sys.argv[2])
ta = np.round((a['gps_week'] * 604800.0 + a['gps_sow']) * 1e6).astype(np.int64)
tb = np.round((b['gps_week'] * 604800.0 + b['gps_sow']) * 1e6).astype(np.int64)
_, ia, ib = np.intersect1d(ta, tb, return_indices=True)
if len(ia) < 2:
    print('fewer than 2 common epochs')
    sys.exit(1)
a = {k: v[ia] for k, v in a.items()}
b = {k: v[ib] for k, v in b.items()}
n = len(ia)
R = 6378137.0
lat = np.radians(a['lat_deg'][:n])
dn = np.radians(b['lat_deg'][:n] - a['lat_deg'][:n]) * R
de = np.radians(b['lon_deg'][:n] - a['lon_deg'][:n]) * R * np.cos(lat)
du = b['h_m'][:n] - a['h_m'][:n]
dh = (b['heading_deg'][:n] - a['heading_deg'][:n] + 180.0) % 360.0 - 180.0
datt = np.max(np.abs(np.stack([b['roll_deg'][:n] - a['roll_deg'][:n], b['pitch_deg'][:n] - a['pitch_deg'][:n], dh])))
horiz, vert = np.max(np.hypot(de, dn)), np.max(np.abs(du))
print('epochs %d  max horizontal %.4f m  max vertical %.4f m  max attitude %.2e deg' % (n, horiz, vert, datt))
if len(sys.argv) > 5:
    ok = horiz <= float(sys.argv[3]) and vert <= float(sys.argv[4]) and datt <= float(sys.argv[5])
    sys.exit(0 if ok else 1)
PY
