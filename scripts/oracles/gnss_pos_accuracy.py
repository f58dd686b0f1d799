#!/usr/bin/env python3
"""RMS E/N/U error of an RTKLIB-layout .pos against a reference ECEF point (numpy only).
Usage: gnss_pos_accuracy.py SOL.pos X Y Z  -> prints fixed fraction and RMS of fixed epochs."""
import sys, math
import numpy as np
a, f = 6378137.0, 1/298.257223563
e2 = f*(2-f)
def ecef(lat, lon, h):
    N = a/math.sqrt(1-e2*math.sin(lat)**2)
    return np.array([(N+h)*math.cos(lat)*math.cos(lon), (N+h)*math.cos(lat)*math.sin(lon), (N*(1-e2)+h)*math.sin(lat)])
ref = np.array([float(v) for v in sys.argv[2:5]])
rows = [l.split() for l in open(sys.argv[1]) if not l.startswith('%') and l.strip()]
lat0 = math.atan2(ref[2], math.hypot(ref[0], ref[1])*(1-e2)); lon0 = math.atan2(ref[1], ref[0])
for _ in range(5):
    N = a/math.sqrt(1-e2*math.sin(lat0)**2); h0 = math.hypot(ref[0], ref[1])/math.cos(lat0)-N
    lat0 = math.atan2(ref[2], math.hypot(ref[0], ref[1])*(1-e2*N/(N+h0)))
sl, cl, so, co = math.sin(lat0), math.cos(lat0), math.sin(lon0), math.cos(lon0)
R = np.array([[-so, co, 0], [-sl*co, -sl*so, cl], [cl*co, cl*so, sl]])
err = []; q = []
for r in rows:
    d = R @ (ecef(math.radians(float(r[2])), math.radians(float(r[3])), float(r[4])) - ref)
    err.append(d); q.append(int(r[5]))
err = np.array(err); q = np.array(q)
fx = err[q == 1]
print(f"epochs {len(q)} fixed {int((q==1).sum())} ({100*(q==1).mean():.1f} %)")
if len(fx):
    hz = math.sqrt(np.mean(fx[:,0]**2+fx[:,1]**2)); up = math.sqrt(np.mean(fx[:,2]**2))
    print(f"fixed RMS horizontal {hz*100:.2f} cm vertical {up*100:.2f} cm; mean E N U {fx.mean(0)*100} cm")
