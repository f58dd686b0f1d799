#!/usr/bin/env bash
# GEONET 0759-3040: dgpos inspect (120 epochs; truncated file -> exit 2, FILE:LINE) and
# dgpos rtk kinematic (>= 95 % fixed, fixed RMS <= 1 cm horizontal / 2 cm vertical).
set -euo pipefail
D="${DGPOS_SHARED_DIR:-$(dirname "$0")/../../../shared}/data/geonet-0759-3040"
[ -f "$D/07590920.05o" ] || { echo "SKIP: $D absent"; exit 0; }
DGPOS="${DGPOS:-dgpos}"
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
"$DGPOS" inspect "$D/07590920.05o" > "$T/inspect.txt"
grep -q "epochs: 120" "$T/inspect.txt"
grep -q "interval: 30 s" "$T/inspect.txt"
head -c 30000 "$D/07590920.05o" > "$T/cut.05o"
set +e
"$DGPOS" inspect "$T/cut.05o" 2> "$T/err.txt"; rc=$?
"$DGPOS" rtk -q --rover "$T/cut.05o" --base "$D/30400920.05o" --nav "$D/07590920.05n" \
  --base-xyz -3978241.958,3382840.234,3649900.853 --out "$T/cut.pos" 2> "$T/err2.txt"; rc2=$?
set -e
[ "$rc" -eq 2 ] && [ "$rc2" -eq 2 ] || { echo "truncated file: exit $rc/$rc2, expected 2"; exit 1; }
grep -q "cut.05o:[0-9]*:" "$T/err.txt"
[ ! -e "$T/cut.pos" ] && [ ! -e "$T/cut.pos.partial" ]
"$DGPOS" rtk -q --rover "$D/07590920.05o" --base "$D/30400920.05o" --nav "$D/07590920.05n" \
  --base-xyz -3978241.958,3382840.234,3649900.853 --mode kinematic --out "$T/sol.pos"
PY=/usr/bin/python3
"$PY" - "$T/sol.pos" <<'PYEOF'
import math, sys
a, f = 6378137.0, 1/298.257223563; e2 = f*(2-f)
def ecef(la, lo, h):
    N = a/math.sqrt(1-e2*math.sin(la)**2)
    return [(N+h)*math.cos(la)*math.cos(lo), (N+h)*math.cos(la)*math.sin(lo), (N*(1-e2)+h)*math.sin(la)]
ref = [-3976219.1879, 3382371.6059, 3652511.1426]   # README static coordinate of 0759
rows = [l.split() for l in open(sys.argv[1]) if not l.startswith('%')]
la0, lo0 = math.radians(float(rows[0][2])), math.radians(float(rows[0][3]))
sl, cl, so, co = math.sin(la0), math.cos(la0), math.sin(lo0), math.cos(lo0)
q = [int(r[5]) for r in rows]; sh = su = 0.0; n = 0
for r in rows:
    if int(r[5]) != 1: continue
    x = ecef(math.radians(float(r[2])), math.radians(float(r[3])), float(r[4])); d = [x[i]-ref[i] for i in range(3)]
    e = -so*d[0]+co*d[1]; nn = -sl*co*d[0]-sl*so*d[1]+cl*d[2]; u = cl*co*d[0]+cl*so*d[1]+sl*d[2]
    sh += e*e+nn*nn; su += u*u; n += 1
fix = n/len(q); h = math.sqrt(sh/n); v = math.sqrt(su/n)
print(f"epochs {len(q)} fixed {100*fix:.1f} % RMS horizontal {100*h:.2f} cm vertical {100*v:.2f} cm")
sys.exit(0 if (len(q) == 120 and fix >= 0.95 and h <= 0.01 and v <= 0.02) else 1)
PYEOF
