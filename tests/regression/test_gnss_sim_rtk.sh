#!/usr/bin/env bash
# dgpos simulate-gnss -> dgpos rtk on a simulated 2 km baseline with real orbits
# (brdc1820.10n, 2010-07-01): >= 99 % fixed, fixed 3-D RMS below 3 cm.
set -euo pipefail
S="${DGPOS_SHARED_DIR:-$(dirname "$0")/../../../shared}/data/brdc-2010-182/brdc1820.10n"
[ -f "$S" ] || { echo "SKIP: $S absent"; exit 0; }
DGPOS="${DGPOS:-dgpos}"
PY=/usr/bin/python3
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
# Truth: 10 min circle (radius 600 m, 30 m/s) 1 km east of the base, 300 m up, 10 Hz, level.
"$PY" - "$T/truth.csv" <<'PYEOF'
import math, sys
a, f = 6378137.0, 1/298.257223563; e2 = f*(2-f)
lat0, lon0, h0 = math.radians(51.08), math.radians(-114.13), 1100.0
M = a*(1-e2)/(1-e2*math.sin(lat0)**2)**1.5; N = a/math.sqrt(1-e2*math.sin(lat0)**2)
with open(sys.argv[1], "w") as o:
    o.write("gps_week,gps_sow,lat_deg,lon_deg,h_m,ve_mps,vn_mps,vu_mps,roll_deg,pitch_deg,heading_deg\n")
    R, w = 600.0, 30.0/600.0
    for i in range(6001):
        t = 0.1*i; e = 1000+R*math.cos(w*t); n = R*math.sin(w*t)
        lat = lat0 + n/(M+h0); lon = lon0 + e/((N+h0)*math.cos(lat0))
        o.write(f"1590,{349200+t:.3f},{math.degrees(lat):.10f},{math.degrees(lon):.10f},{h0+300:.4f},"
                f"{-R*w*math.sin(w*t):.6f},{R*w*math.cos(w*t):.6f},0,0,0,90\n")
PYEOF
"$DGPOS" simulate-gnss --traj "$T/truth.csv" --nav "$S" --base-llh 51.08,-114.13,1100 \
  --lever-arm 0,0,-1.5 --set slip_rate_per_hour=2 --seed 7 --out "$T/sim" 2> "$T/sim.log"
XYZ=$(sed -n 's/.*base ECEF \([-0-9.,]*\).*/\1/p' "$T/sim.log")
"$DGPOS" rtk -q --rover "$T/sim/rover.obs" --base "$T/sim/base.obs" --nav "$S" --base-xyz "$XYZ" \
  --code-sigma 0.6 --out "$T/sol.pos"
"$PY" - "$T/sol.pos" "$T/truth.csv" <<'PYEOF'
import math, sys, bisect
a, f = 6378137.0, 1/298.257223563; e2 = f*(2-f)
def ecef(la, lo, h):
    N = a/math.sqrt(1-e2*math.sin(la)**2)
    return [(N+h)*math.cos(la)*math.cos(lo), (N+h)*math.cos(la)*math.sin(lo), (N*(1-e2)+h)*math.sin(la)]
tr = {}
for l in open(sys.argv[2]).readlines()[1:]:
    v = l.split(","); tr[round(float(v[1])*10)] = (float(v[2]), float(v[3]), float(v[4]) + 1.5)
rows = [l.split() for l in open(sys.argv[1]) if not l.startswith('%')]
n = fixed = 0; s2 = 0.0
for r in rows:
    hh, mm, ss = r[1].split(":"); sow = 4*86400 + int(hh)*3600 + int(mm)*60 + float(ss)
    n += 1
    if int(r[5]) != 1: continue
    fixed += 1
    la, lo, h = tr[round(sow*10)]
    t = ecef(math.radians(la), math.radians(lo), h); x = ecef(math.radians(float(r[2])), math.radians(float(r[3])), float(r[4]))
    s2 += sum((x[i]-t[i])**2 for i in range(3))
rms = math.sqrt(s2/max(fixed, 1))
print(f"epochs {n} fixed {100*fixed/n:.1f} % 3-D RMS {100*rms:.2f} cm")
sys.exit(0 if (n >= 590 and fixed >= 0.99*n and rms < 0.03) else 1)
PYEOF
