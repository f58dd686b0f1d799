#!/usr/bin/python3
"""Golden exterior orientation for dgpos photo tests (data/golden/photo/eo_pyproj.csv).

An independent re-implementation of docs/photo.md §1-§3 with numpy + python3-pyproj:
IMU pose (geodetic, roll/pitch/heading of FRD w.r.t. NED) + lever arm + boresight ->
perspective centre (pyproj EPSG:4979 <-> EPSG:4978), TM grid E, N (pyproj), meridian
convergence (pyproj get_factors), and omega-phi-kappa of C_m_c = R3(gamma) C_l_c.
Run: /usr/bin/python3 scripts/oracles/photo_eo_pyproj.py > data/golden/photo/eo_pyproj.csv
"""
import math
import numpy as np
import pyproj

DEF = "+proj=tmerc +lat_0=0 +lon_0=6.46 +k=1 +x_0=0 +y_0=0 +ellps=WGS84 +units=m +no_defs"
tm = pyproj.Proj(DEF)
to_ecef = pyproj.Transformer.from_crs("EPSG:4979", "EPSG:4978", always_xy=True)
to_geo = pyproj.Transformer.from_crs("EPSG:4978", "EPSG:4979", always_xy=True)


def R1(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def R2(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def R3(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def C_e_l(lat, lon):  # columns: east, north, up
    sl, cl, so, co = math.sin(lat), math.cos(lat), math.sin(lon), math.cos(lon)
    return np.array([[-so, -sl * co, cl * co], [co, -sl * so, cl * so], [0, cl, sl]])


SWAP = np.array([[0, 1, 0], [1, 0, 0], [0, 0, -1]])  # ENU<->NED, RFU<->FRD

print("# pyproj %s, PROJ %s; crs: %s" % (pyproj.__version__, pyproj.proj_version_str, DEF))
print("# inputs: IMU lat/lon/h, roll/pitch/heading (FRD wrt NED), lever arm (RFU), boresight (about RFU axes)")
print("lat_deg,lon_deg,h_m,roll_deg,pitch_deg,heading_deg,lx_m,ly_m,lz_m,bo_deg,bp_deg,bk_deg,"
      "easting_m,northing_m,height_m,omega_deg,phi_deg,kappa_deg")
cases = [
    (50.9, 6.46, 1000.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    (50.9, 6.50, 1000.0, 2.0, -1.0, 90.0, 0.10, -0.52, -0.35, 0.1, 0.1, 0.1),
    (50.88, 6.43, 950.0, -3.0, 2.5, 271.0, 0.3, 1.2, -0.4, -0.2, 0.05, 0.3),
    (50.93, 6.49, 1020.0, 1.0, 0.5, 180.0, -0.2, 0.4, 0.6, 0.02, -0.03, -0.5),
    (50.90, 7.10, 1500.0, 10.0, 5.0, 45.0, 1.0, 2.0, -1.0, 1.0, -2.0, 3.0),
]
for c in cases:
    lat, lon, h, ro, pi, he, lx, ly, lz, bo, bp, bk = c
    la, lo = math.radians(lat), math.radians(lon)
    C_n_f = R3(math.radians(he)) @ R2(math.radians(pi)) @ R1(math.radians(ro))
    C_l_b = SWAP @ C_n_f @ SWAP
    C_b_c = R1(math.radians(bo)) @ R2(math.radians(bp)) @ R3(math.radians(bk)) @ R3(math.pi / 2)
    r_b = np.array(to_ecef.transform(lon, lat, h))
    C_eb = C_e_l(la, lo) @ C_l_b
    r_c = r_b + C_eb @ np.array([lx, ly, lz])
    C_ec = C_eb @ C_b_c
    clon, clat, ch = to_geo.transform(*r_c)
    e, n = tm(clon, clat)
    gamma = math.radians(tm.get_factors(clon, clat).meridian_convergence)
    C_mc = R3(gamma) @ C_e_l(math.radians(clat), math.radians(clon)).T @ C_ec
    om = math.atan2(-C_mc[1, 2], C_mc[2, 2])
    ph = math.asin(C_mc[0, 2])
    ka = math.atan2(-C_mc[0, 1], C_mc[0, 0])
    print(",".join("%.9f" % v for v in c) + ",%.6f,%.6f,%.6f,%.10f,%.10f,%.10f" %
          (e, n, ch, math.degrees(om), math.degrees(ph), math.degrees(ka)))
