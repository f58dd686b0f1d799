#!/usr/bin/env python3
"""Kinematic RTK accuracy against a simulated truth (numpy only; docs/gnss.md §10).

Usage: gnss_kinematic_eval.py SOL.pos TRUTH.csv [--lever R,F,U] [--tmin SOW] [--bad M]

TRUTH.csv is a dgpos trajectory (IMU centre, roll/pitch/heading of FRD w.r.t. NED); the
antenna truth is r_IMU + C_e_n C_n_f l_frd with the lever arm given IMU -> antenna in body
RFU (dgpos simulate: gnss.lever_arm_m, default 0,0.5,1.6), linearly interpolated at the .pos
time. Prints epochs, fixed %, fixed 3-D RMS / max and the wrong-fix count (fixed epochs whose
3-D error exceeds --bad, default 0.05 m) with its runs (longest run of consecutive wrong
fixed epochs), float RMS."""
import sys, math, calendar, argparse
import numpy as np

a, f = 6378137.0, 1 / 298.257223563
e2 = f * (2 - f)


def ecef(lat, lon, h):
    N = a / np.sqrt(1 - e2 * np.sin(lat) ** 2)
    return np.stack([(N + h) * np.cos(lat) * np.cos(lon), (N + h) * np.cos(lat) * np.sin(lon),
                     (N * (1 - e2) + h) * np.sin(lat)], axis=-1)


def gps_sow(date, clock):
    y, mo, d = (int(v) for v in date.split("/"))
    hh, mm, ss = clock.split(":")
    days = (calendar.timegm((y, mo, d, 0, 0, 0)) - calendar.timegm((1980, 1, 6, 0, 0, 0))) // 86400
    return (days % 7) * 86400 + int(hh) * 3600 + int(mm) * 60 + float(ss)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("pos")
    ap.add_argument("truth")
    ap.add_argument("--lever", default="0,0.5,1.6")
    ap.add_argument("--tmin", type=float, default=-1.0)
    ap.add_argument("--bad", type=float, default=0.05)
    ap.add_argument("--series", type=int, default=0, help="also print every N-th epoch's error")
    g = ap.parse_args()
    lr, lf, lu = (float(v) for v in g.lever.split(","))
    l_frd = np.array([lf, lr, -lu])
    with open(g.truth) as fh:
        lines = [l for l in fh if not l.startswith("#")]
    names = lines[0].strip().split(",")
    data = np.loadtxt(lines[1:], delimiter=",")
    T = {k: data[:, i] for i, k in enumerate(names)}
    lat, lon, h = np.radians(T["lat_deg"]), np.radians(T["lon_deg"]), T["h_m"]
    ro, pi, hd = np.radians(T["roll_deg"]), np.radians(T["pitch_deg"]), np.radians(T["heading_deg"])
    cr, sr, cp, sp, ch, sh = np.cos(ro), np.sin(ro), np.cos(pi), np.sin(pi), np.cos(hd), np.sin(hd)
    # C_n_f = R3(h) R2(p) R1(r) applied to l_frd -> NED
    x, y, z = l_frd
    n = ch * cp * x + (ch * sp * sr - sh * cr) * y + (ch * sp * cr + sh * sr) * z
    e = sh * cp * x + (sh * sp * sr + ch * cr) * y + (sh * sp * cr - ch * sr) * z
    d = -sp * x + cp * sr * y + cp * cr * z
    u = -d
    sl, cl, so, co = np.sin(lat), np.cos(lat), np.sin(lon), np.cos(lon)
    dx = -so * e - sl * co * n + cl * co * u
    dy = co * e - sl * so * n + cl * so * u
    dz = cl * n + sl * u
    r_t = ecef(lat, lon, h) + np.stack([dx, dy, dz], axis=-1)
    t_t = T["gps_sow"]
    rows = [l.split() for l in open(g.pos) if not l.startswith("%") and l.strip()]
    t = np.array([gps_sow(r[0], r[1]) for r in rows])
    q = np.array([int(r[5]) for r in rows])
    r_s = ecef(np.radians([float(r[2]) for r in rows]), np.radians([float(r[3]) for r in rows]),
               np.array([float(r[4]) for r in rows]))
    keep = (t >= g.tmin) & (t >= t_t[0]) & (t <= t_t[-1])
    t, q, r_s = t[keep], q[keep], r_s[keep]
    r_i = np.stack([np.interp(t, t_t, r_t[:, k]) for k in range(3)], axis=-1)
    dv = r_s - r_i
    err = np.linalg.norm(dv, axis=1)
    la0, lo0 = lat.mean(), lon.mean()
    R = np.array([[-np.sin(lo0), np.cos(lo0), 0],
                  [-np.sin(la0) * np.cos(lo0), -np.sin(la0) * np.sin(lo0), np.cos(la0)],
                  [np.cos(la0) * np.cos(lo0), np.cos(la0) * np.sin(lo0), np.sin(la0)]])
    enu = dv @ R.T
    fx = q == 1
    nf = int(fx.sum())
    print(f"epochs {len(q)} fixed {nf} ({100 * nf / max(len(q), 1):.1f} %)", end="")
    if nf:
        print(f" fixed 3-D RMS {100 * math.sqrt(np.mean(err[fx] ** 2)):.2f} cm max {100 * err[fx].max():.2f} cm"
              f" wrong (>{100 * g.bad:.0f} cm) {int((err[fx] > g.bad).sum())}", end="")
    if (~fx).any():
        print(f" float 3-D RMS {100 * math.sqrt(np.mean(err[~fx] ** 2)):.1f} cm", end="")
    print()
    print(f"  all epochs: mean E N U {100 * enu[:, 0].mean():.1f} {100 * enu[:, 1].mean():.1f} {100 * enu[:, 2].mean():.1f} cm,"
          f" RMS {100 * np.sqrt((enu[:, 0] ** 2).mean()):.1f} {100 * np.sqrt((enu[:, 1] ** 2).mean()):.1f}"
          f" {100 * np.sqrt((enu[:, 2] ** 2).mean()):.1f} cm")
    if nf:
        # Runs of consecutive fixed epochs beyond --bad: a held wrong integer is a long run of a
        # constant decimetre offset; excursions are short.
        bad = fx & (err > g.bad)
        runs, cur = [], 0
        for b in bad:
            if b:
                cur += 1
            elif cur:
                runs.append(cur)
                cur = 0
        if cur:
            runs.append(cur)
        print(f"  wrong-fix runs {len(runs)}, longest {max(runs) if runs else 0} epochs;"
              f" fixed U mean {100 * enu[fx, 2].mean():.1f} cm, fixed E N U RMS"
              f" {100 * np.sqrt((enu[fx, 0] ** 2).mean()):.1f} {100 * np.sqrt((enu[fx, 1] ** 2).mean()):.1f}"
              f" {100 * np.sqrt((enu[fx, 2] ** 2).mean()):.1f} cm")
    if g.series:
        for i in range(0, len(t), g.series):
            print(f"  t {t[i]:.0f} q {q[i]} err {100 * err[i]:.1f} cm")


if __name__ == "__main__":
    main()
