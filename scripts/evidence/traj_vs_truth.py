#!/usr/bin/python3
"""Position errors of a dgpos trajectory CSV against a `dgpos simulate` truth.csv.

Usage: traj_vs_truth.py TRAJ.csv truth.csv [--from SOW] [--to SOW] [--lever-frd X,Y,Z]
Prints E/N/U RMS, max 3-D error and the position NEES per component (from the sd columns)
over the common epochs (truth interpolated linearly in time; geodetic -> local ENU with
pyproj-free spherical-Earth-free formulas: exact WGS-84 ECEF differences rotated to ENU).
"""
import argparse
import numpy as np


def read(path):
    with open(path) as f:
        lines = [l for l in f if not l.startswith('#')]
    head = lines[0].strip().split(',')
    data = np.array([[float(x) for x in l.split(',')] for l in lines[1:] if l.strip()])
    return {h: data[:, i] for i, h in enumerate(head)}


def ecef(lat, lon, h):
    a, f = 6378137.0, 1 / 298.257223563
    e2 = f * (2 - f)
    N = a / np.sqrt(1 - e2 * np.sin(lat) ** 2)
    return np.stack([(N + h) * np.cos(lat) * np.cos(lon), (N + h) * np.cos(lat) * np.sin(lon),
                     (N * (1 - e2) + h) * np.sin(lat)], axis=1)


def main():
    p = argparse.ArgumentParser()
    p.add_argument('traj')
    p.add_argument('truth')
    p.add_argument('--from', dest='t0', type=float, default=-1e99)
    p.add_argument('--to', dest='t1', type=float, default=1e99)
    a = p.parse_args()
    T, R = read(a.traj), read(a.truth)
    t = T['gps_sow']
    m = (t >= max(a.t0, R['gps_sow'][0])) & (t <= min(a.t1, R['gps_sow'][-1]))
    t = t[m]
    lat = np.radians(T['lat_deg'][m]); lon = np.radians(T['lon_deg'][m]); h = T['h_m'][m]
    rl = np.radians(np.interp(t, R['gps_sow'], R['lat_deg']))
    rn = np.radians(np.interp(t, R['gps_sow'], R['lon_deg']))
    rh = np.interp(t, R['gps_sow'], R['h_m'])
    d = ecef(lat, lon, h) - ecef(rl, rn, rh)
    sl, cl, so, co = np.sin(rl), np.cos(rl), np.sin(rn), np.cos(rn)
    e = np.stack([-so * d[:, 0] + co * d[:, 1],
                  -sl * co * d[:, 0] - sl * so * d[:, 1] + cl * d[:, 2],
                  cl * co * d[:, 0] + cl * so * d[:, 1] + sl * d[:, 2]], axis=1)
    rms = np.sqrt(np.mean(e ** 2, axis=0))
    print(f"epochs {len(t)}  sow {t[0]:.1f}..{t[-1]:.1f}")
    print(f"RMS E {rms[0]:.4f} N {rms[1]:.4f} U {rms[2]:.4f} m; horizontal {np.hypot(rms[0], rms[1]):.4f} m; "
          f"max 3-D {np.max(np.linalg.norm(e, axis=1)):.4f} m")
    if 'sd_e_m' in T:
        sd = np.stack([T['sd_e_m'][m], T['sd_n_m'][m], T['sd_u_m'][m]], axis=1)
        nees = np.mean((e / sd) ** 2, axis=0)
        print(f"NEES E {nees[0]:.2f} N {nees[1]:.2f} U {nees[2]:.2f}")


if __name__ == '__main__':
    main()
