#!/usr/bin/env python3
"""How much of the paper's pedipulation command box the Go2's front-right foot can reach with a level
trunk, under the joint limits of go2_rl_ws' monitor (soft zone and hard limits) and under the model's
own limits (assets/go2/go2.xml: hip at (0.1934, -0.0465), thigh offset -0.0955, thigh and calf 0.213 m).
Samples joint space, then, for targets uniform in x [0.35, 0.55], y [-0.30, -0.10], z [0, 0.30] m (z
above the terrain), the distance to the nearest reachable foot position. numpy only; ~1 min.
Used by assets/policies/pedipulation.md ("What we noticed")."""
import numpy as np

rng = np.random.default_rng(0)


def fk(h, t, c):
    x = -0.213 * np.sin(t) - 0.213 * np.sin(t + c)
    z = -0.213 * np.cos(t) - 0.213 * np.cos(t + c)
    y = -0.0955
    return np.stack([x + 0.1934, y * np.cos(h) - z * np.sin(h) - 0.0465, y * np.sin(h) + z * np.cos(h)], -1)


N, M = 60000, 1500
box = np.stack([rng.uniform(0.35, 0.55, M), rng.uniform(-0.30, -0.10, M), rng.uniform(0, 0.30, M)], -1)
limits = {  # thigh lo, hi, calf lo, hi (rad); hips +-0.95 in all
    "monitor soft zone": (-0.25, 1.9, -2.80, -0.94),
    "monitor hard": (-0.35, 2.0, -2.9, -0.84),
    "model limits": (-1.57, 3.49, -2.72, -0.84),
}
for name, (tlo, thi, clo, chi) in limits.items():
    P = fk(rng.uniform(-0.95, 0.95, N), rng.uniform(tlo, thi, N), rng.uniform(clo, chi, N))
    for base_h in [0.22, 0.25, 0.28]:
        Q = P.copy()
        Q[:, 2] += base_h
        d = np.array([np.min(np.linalg.norm(Q - b, axis=1)) for b in box])
        sel = np.abs(Q[:, 2] - 0.05) < 0.01
        print(f"{name:18s} base {base_h:.2f} m: box within 2 cm {np.mean(d < 0.02) * 100:.0f} %, "
              f"mean distance {d.mean():.3f} m, forward reach at z = 0.05 m: {Q[sel][:, 0].max():.3f} m")
