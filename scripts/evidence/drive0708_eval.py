#!/usr/bin/python3
"""Compare a dgpos trajectory CSV (IMU centre) with the drive-0708 RTK fixes (antenna).

usage: drive0708_eval.py TRAJ.csv GNSS_RTK.txt [--outages CUT.txt] [--lever F,R,D] [--json OUT]
  --outages: the cut GNSS file fed to the filter; the RTK epochs missing from it are the
             outage epochs, and errors are reported inside them only.
Prints horizontal/vertical RMS and max of (trajectory antenna - RTK) [m], and the mean of
heading minus GNSS course at speed > 5 m/s on straight stretches [deg]."""
import argparse, json, sys
import numpy as np

A = 6378137.0; F = 1 / 298.257223563; E2 = F * (2 - F)


def read_traj(p):
    with open(p) as f:
        lines = [l for l in f if not l.startswith('#')]
    head = lines[0].strip().split(',')
    d = np.loadtxt(lines[1:], delimiter=',')
    return {k: d[:, i] for i, k in enumerate(head)}


def rot_n_f(roll, pitch, hdg):
    cr, sr, cp, sp, ch, sh = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(hdg), np.sin(hdg)
    # C_n_f = R3(heading) R2(pitch) R1(roll), aerospace 3-2-1
    R = np.empty((len(roll), 3, 3))
    R[:, 0, 0] = ch * cp; R[:, 0, 1] = ch * sp * sr - sh * cr; R[:, 0, 2] = ch * sp * cr + sh * sr
    R[:, 1, 0] = sh * cp; R[:, 1, 1] = sh * sp * sr + ch * cr; R[:, 1, 2] = sh * sp * cr - ch * sr
    R[:, 2, 0] = -sp;     R[:, 2, 1] = cp * sr;                R[:, 2, 2] = cp * cr
    return R


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('traj'); ap.add_argument('rtk')
    ap.add_argument('--outages'); ap.add_argument('--lever', default='0,-0.05,0'); ap.add_argument('--json')
    ap.add_argument('--label', default='')
    a = ap.parse_args()
    t = read_traj(a.traj)
    g = np.loadtxt(a.rtk)
    sow = t['gps_sow']
    lever = np.array([float(x) for x in a.lever.split(',')])
    deg = np.pi / 180
    R = rot_n_f(t['roll_deg'] * deg, t['pitch_deg'] * deg, t['heading_deg'] * deg)
    l_n = R @ lever  # N, E, D
    lat = t['lat_deg'] * deg
    M = A * (1 - E2) / (1 - E2 * np.sin(lat) ** 2) ** 1.5
    N = A / np.sqrt(1 - E2 * np.sin(lat) ** 2)
    ant_lat = lat + l_n[:, 0] / (M + t['h_m'])
    ant_lon = t['lon_deg'] * deg + l_n[:, 1] / ((N + t['h_m']) * np.cos(lat))
    ant_h = t['h_m'] - l_n[:, 2]
    gs = g[:, 0]
    sel = (gs >= sow[0]) & (gs <= sow[-1])
    if a.outages:
        cut = np.loadtxt(a.outages)[:, 0]
        sel &= ~np.isin(np.round(gs * 1000), np.round(cut * 1000))
    gs = gs[sel]; gg = g[sel]
    la = np.interp(gs, sow, ant_lat); lo = np.interp(gs, sow, ant_lon); hh = np.interp(gs, sow, ant_h)
    glat = gg[:, 1] * deg
    Mg = A * (1 - E2) / (1 - E2 * np.sin(glat) ** 2) ** 1.5
    Ng = A / np.sqrt(1 - E2 * np.sin(glat) ** 2)
    dn = (la - glat) * (Mg + gg[:, 3]); de = (lo - gg[:, 2] * deg) * (Ng + gg[:, 3]) * np.cos(glat)
    du = hh - gg[:, 3]
    dh = np.hypot(dn, de)
    res = {'label': a.label, 'epochs': int(len(gs)), 'h_rms_m': float(np.sqrt(np.mean(dh ** 2))),
           'h_max_m': float(np.max(dh)), 'v_rms_m': float(np.sqrt(np.mean(du ** 2))),
           'h_p95_m': float(np.percentile(dh, 95))}
    if a.outages:
        # per outage: split where the gap between outage epochs exceeds 1 s
        br = np.where(np.diff(gs) > 1.0)[0]
        starts = np.r_[0, br + 1]; ends = np.r_[br, len(gs) - 1]
        res['outages'] = int(len(starts))
        res['h_end_rms_m'] = float(np.sqrt(np.mean(dh[ends] ** 2)))  # error at the end of each outage
    # heading minus GNSS course at speed (course from the RTK track, central differences)
    full = np.loadtxt(a.rtk)
    fs = full[:, 0]
    flat = full[:, 1] * deg
    Mf = A * (1 - E2) / (1 - E2 * np.sin(flat) ** 2) ** 1.5
    Nf = A / np.sqrt(1 - E2 * np.sin(flat) ** 2)
    n_ = (flat - flat[0]) * Mf; e_ = (full[:, 2] * deg - full[0, 2] * deg) * Nf * np.cos(flat)
    vn = np.gradient(n_, fs); ve = np.gradient(e_, fs)
    spd = np.hypot(vn, ve)
    course = np.arctan2(ve, vn)
    yawrate = np.gradient(np.unwrap(course), fs)
    m = (spd > 5.0) & (np.abs(yawrate) < 2 * deg) & (fs >= sow[0]) & (fs <= sow[-1])
    hd = np.interp(fs[m], sow, np.unwrap(t['heading_deg'] * deg))
    diff = (hd - course[m] + np.pi) % (2 * np.pi) - np.pi
    res['heading_minus_course_deg'] = float(np.mean(diff) / deg)
    res['heading_minus_course_sd_deg'] = float(np.std(diff) / deg)
    res['heading_epochs'] = int(m.sum())
    print(json.dumps(res))
    if a.json:
        with open(a.json, 'w') as f:
            json.dump(res, f)


if __name__ == '__main__':
    main()
