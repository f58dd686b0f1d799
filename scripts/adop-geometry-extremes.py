#!/usr/bin/python3
"""Independent numpy check of docs/adop.md §4: epochs to ADOP 0.3 (thesis eq. 5.14/5.18 with
K q_p, K q_phi, K q_delta(t_K), Table 5.1 absolute INS variance, A = 0.1 m/s^2) over random
5-satellite constellations above a 10 deg mask, and for dgpos' fixed good/poor geometries.
Usage: /usr/bin/python3 scripts/adop-geometry-extremes.py [N=3000] [seed=7]"""
import sys
import numpy as np

deg, g0, lam = np.pi / 180, 9.80665, 0.19029367
ug, dph = 1e-6 * g0, deg / 3600
GRADES = {"navigation": dict(r0=.4, v0=.02, a0=.03 * deg, ab=50 * ug, gb=.01 * dph, vrw=.001, arw=.001 * dph, tau=7200),
          "tactical": dict(r0=.6, v0=.02, a0=.35 * deg, ab=200 * ug, gb=1 * dph, vrw=.01, arw=.05 * dph, tau=60)}


def los(az, el):
    az, el = az * deg, el * deg
    return np.array([np.cos(el) * np.sin(az), np.cos(el) * np.cos(az), np.sin(el)])


def ins_variance(p, accel, T, h=0.01):
    """tr(P_rr)/3 + sigma_r0^2 at t = 1..T s of the 15-state model (docs/adop.md §3)."""
    F = np.zeros((15, 15)); F[0:3, 3:6] = np.eye(3)
    f = np.array([accel, 0, g0])
    F[3:6, 6:9] = np.array([[0, -f[2], f[1]], [f[2], 0, -f[0]], [-f[1], f[0], 0]])
    F[3:6, 9:12] = np.eye(3); F[6:9, 12:15] = -np.eye(3)
    F[9:12, 9:12] = F[12:15, 12:15] = -np.eye(3) / p["tau"]
    Q = np.diag([0] * 3 + [p["vrw"] ** 2] * 3 + [p["arw"] ** 2] * 3 + [2 * p["ab"] ** 2 / p["tau"]] * 3 +
                [2 * p["gb"] ** 2 / p["tau"]] * 3)
    P = np.diag([0] * 3 + [p["v0"] ** 2] * 3 + [p["a0"] ** 2] * 3 + [p["ab"] ** 2] * 3 + [p["gb"] ** 2] * 3)
    Fh = F * h; Phi = np.eye(15) + Fh + Fh @ Fh / 2; Qd = 0.5 * (Phi @ Q @ Phi.T + Q) * h
    out = []
    for _ in range(T):
        for _ in range(int(round(1 / h))):
            P = Phi @ P @ Phi.T + Qd
        out.append(np.trace(P[0:3, 0:3]) / 3 + p["r0"] ** 2)
    return out


def adop(L, sp, sf, qvar):
    m = len(L); Dt = np.zeros((m - 1, m)); Dt[:, 0] = -1; Dt[np.arange(m - 1), np.arange(1, m)] = 1
    A = -L; N = A.T @ (np.eye(m) - 1.0 / m) @ A
    qp, qd = 1 / sp ** 2, 1 / qvar
    Qb = (qp * np.linalg.inv(N) + qd * np.eye(3)) / (qp + qd) ** 2  # eq. 5.12
    Qa = Dt @ (sf ** 2 * np.eye(m) + A @ Qb @ A.T) @ Dt.T / lam ** 2  # eq. 5.14
    return np.linalg.det(Qa) ** (0.5 / (m - 1))


def epochs(L, var, T=40):
    for K in range(1, T + 1):
        if adop(L, 0.6 / np.sqrt(K), 0.003 / np.sqrt(K), var[K - 1] / K) <= 0.3:
            return K
    return None


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 3000
    rng = np.random.default_rng(int(sys.argv[2]) if len(sys.argv) > 2 else 7)
    var = {k: ins_variance(p, 0.1, 40) for k, p in GRADES.items()}
    good = np.array([los(40.0 * i / 4, 38 if i % 2 else 16) for i in range(5)])
    poor = np.array([los(360.0 * i / 5 + 20, 64 if i % 2 else 12) for i in range(5)])
    for k in GRADES:
        print(f"{k}: fixed good {epochs(good, var[k])}, poor {epochs(poor, var[k])}")
    for k in GRADES:
        ks = []
        for _ in range(n):
            el = np.degrees(np.arcsin(rng.uniform(np.sin(10 * deg), 1, 5)))
            L = np.array([los(a, e) for a, e in zip(rng.uniform(0, 360, 5), el)])
            ks.append(epochs(L, var[k]) or 99)
        print(f"{k}: {n} random constellations: min {min(ks)}, median {int(np.median(ks))}, max {max(ks)}")


if __name__ == "__main__":
    main()
