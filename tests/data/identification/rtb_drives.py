"""Synthetic measurements of the Puma 560 with its drives (motor inertia, gears, viscous and
Coulomb friction on), simulated by the Robotics Toolbox for Python 1.5.0 (`DHRobot.rne`), the
model of `tests/data/puma560_drives.toml`.

    python3 rtb_drives.py   # writes puma560_drives_excitation_noisy.csv, puma560_drives_validation.csv

Trajectories: per joint q_j(t) = q0_j + sum_k (a_jk sin(k w t) - b_jk cos(k w t)) / (k w),
w = 2 pi / T, exact derivatives. Noise: N(0, s_j^2) on the torques, s_j 1 % of joint j's range.
"""
import numpy as np
import roboticstoolbox as rtb

robot = rtb.models.DH.Puma560()  # Jm, G, B, Tc as the toolbox ships them


def series(seed, harmonics, period, samples, rate):
    rng = np.random.default_rng(seed)
    n = 6
    a = rng.uniform(-0.5, 0.5, (n, harmonics))
    b = rng.uniform(-0.5, 0.5, (n, harmonics))
    q0 = rng.uniform(-0.5, 0.5, n)
    w = 2 * np.pi / period
    t = np.arange(samples) / rate
    q = np.tile(q0, (samples, 1)).astype(float)
    qd = np.zeros((samples, n))
    qdd = np.zeros((samples, n))
    for k in range(1, harmonics + 1):
        s, c = np.sin(k * w * t)[:, None], np.cos(k * w * t)[:, None]
        q += (a[:, k - 1] * s - b[:, k - 1] * c) / (k * w)
        qd += a[:, k - 1] * c + b[:, k - 1] * s
        qdd += k * w * (-a[:, k - 1] * s + b[:, k - 1] * c)
    return t, q, qd, qdd


def write(name, t, q, qd, qdd, tau):
    n = 6
    header = ["t"] + [f"{p}{j + 1}" for p in ["q", "qd", "qdd", "tau"] for j in range(n)]
    with open(name, "w") as f:
        f.write(",".join(header) + "\n")
        for i in range(len(t)):
            row = [f"{t[i]:.4f}"] + [f"{x:.12g}" for x in np.concatenate([q[i], qd[i], qdd[i], tau[i]])]
            f.write(",".join(row) + "\n")


t, q, qd, qdd = series(2031, 5, 10.0, 2000, 200.0)
tau = robot.rne(q, qd, qdd)
sigma = 0.01 * (tau.max(axis=0) - tau.min(axis=0))
noisy = tau + np.random.default_rng(7).normal(0.0, sigma, tau.shape)
write("puma560_drives_excitation_noisy.csv", t, q, qd, qdd, noisy)
t, q, qd, qdd = series(2032, 3, 5.0, 1000, 200.0)
write("puma560_drives_validation.csv", t, q, qd, qdd, robot.rne(q, qd, qdd))
print("sigma", sigma)
