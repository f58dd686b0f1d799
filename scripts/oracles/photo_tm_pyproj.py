#!/usr/bin/python3
"""Golden Transverse Mercator values for dgpos photo tests (data/golden/photo/tm_pyproj.csv).

Oracle: python3-pyproj (Debian). For each point: grid E, N from the TM projection used by dgpos
(+proj=tmerc +lat_0=0 +lon_0=6.46 +k=1 +x_0=0 +y_0=0 +ellps=WGS84), the meridian convergence
from pyproj's Proj.get_factors, and independently the convergence from finite differences of
the forward projection (grid azimuth of a 1 m northward step along the meridian): the angle
from true north to grid north, positive clockwise, i.e. atan2(-dE, dN) of the step.
Run: /usr/bin/python3 scripts/oracles/photo_tm_pyproj.py > data/golden/photo/tm_pyproj.csv
"""
import math
import pyproj

DEF = "+proj=tmerc +lat_0=0 +lon_0=6.46 +k=1 +x_0=0 +y_0=0 +ellps=WGS84 +units=m +no_defs"
p = pyproj.Proj(DEF)
print("# pyproj %s, PROJ %s; definition: %s" % (pyproj.__version__, pyproj.proj_version_str, DEF))
print("lat_deg,lon_deg,easting_m,northing_m,convergence_deg,convergence_fd_deg")
pts = [(50.9, 6.46), (50.9, 6.50), (50.88, 6.43), (50.93, 6.49), (50.9, 7.46), (45.0, 3.0), (60.0, 9.0), (-33.9, 4.0)]
for lat, lon in pts:
    e, n = p(lon, lat)
    f = p.get_factors(lon, lat)
    # 1 m north step along the meridian: dlat = 1 m / M
    a, f_ = 6378137.0, 1 / 298.257223563
    e2 = f_ * (2 - f_)
    M = a * (1 - e2) / (1 - e2 * math.sin(math.radians(lat)) ** 2) ** 1.5
    dlat = math.degrees(1.0 / M)
    e1, n1 = p(lon, lat + dlat / 2)
    e0, n0 = p(lon, lat - dlat / 2)
    gamma_fd = math.degrees(math.atan2(-(e1 - e0), n1 - n0))
    print("%.9f,%.9f,%.6f,%.6f,%.12f,%.12f" % (lat, lon, e, n, f.meridian_convergence, gamma_fd))
