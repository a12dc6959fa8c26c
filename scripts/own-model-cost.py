"""The cost of a Python plant in the simulator's loop, per control sample (docs/own-robot.md).

Runs the default scenario's arm for 5 s at 1 kHz (5,001 samples) three ways and prints the
wall time per sample, the best of 3 runs each:

- native: ``satrise.simulate`` of the scenario (Rust plant, monitor off);
- plant=satrise.TwoLinkArm(): the same arm's Rust terms called back through Python (so the
  difference is the callback machinery: GIL, array conversion, shape checks);
- plant=a NumPy class: the arm's M, Mdot and forward dynamics written in NumPy.

Usage: target/test-venv/bin/python scripts/own-model-cost.py
"""

from __future__ import annotations

import math
import time

import numpy as np

import satrise

GAINS = satrise.Gains(6.0, 1.0, 40.0, [30.0, 8.0], 40.0, 26.0)
KW = {"simulation.duration": 5.0, "simulation.q0": [0.5, -0.5]}


def reference(t: float) -> np.ndarray:
    a, c = np.array([0.7, 1.2]), 0.3
    s, ds = 1.0 - math.exp(-c * t**3), 3.0 * c * t**2 * math.exp(-c * t**3)
    return np.array([a * math.sin(t) * s, a * (math.cos(t) * s + math.sin(t) * ds)])


class NumpyArm:
    """The two-link arm (p1, p2, p3, viscous and Coulomb-like friction) in NumPy."""

    p1, p2, p3 = 3.473, 0.196, 0.242
    fd = np.array([5.3, 1.1])
    fs = np.array([8.45, 2.35])

    def mass_matrix(self, q):
        c2 = math.cos(q[1])
        m12 = self.p2 + self.p3 * c2
        return np.array([[self.p1 + 2 * self.p3 * c2, m12], [m12, self.p2]])

    def mass_matrix_dot(self, q, qdot):
        d = -self.p3 * math.sin(q[1]) * qdot[1]
        return np.array([[2 * d, d], [d, 0.0]])

    def forward_dynamics(self, q, qdot, tau):
        s2 = math.sin(q[1])
        vm = np.array([-self.p3 * s2 * qdot[1] * (2 * qdot[0] + qdot[1]), self.p3 * s2 * qdot[0] ** 2])
        friction = self.fd * qdot + self.fs * np.tanh(100.0 * qdot)
        return np.linalg.solve(self.mass_matrix(q), tau - vm - friction)


def best(run) -> float:
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        r = run()
        times.append(time.perf_counter() - t0)
    return min(times) / len(r)


native = best(lambda: satrise.simulate(gains=GAINS, **{**KW, "simulation.monitor": False}))
rust_terms = best(lambda: satrise.simulate(plant=satrise.TwoLinkArm(), reference=reference, gains=GAINS, **KW))
numpy_terms = best(lambda: satrise.simulate(plant=NumpyArm(), reference=reference, gains=GAINS, **KW))
print(f"native scenario run:                 {native * 1e6:8.2f} us per sample")
print(f"plant=satrise.TwoLinkArm() callbacks: {rust_terms * 1e6:8.2f} us per sample")
print(f"plant=NumPy class:                    {numpy_terms * 1e6:8.2f} us per sample")
