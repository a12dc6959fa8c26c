"""The shipped scenario tac2014_authors.toml against an independent implementation of the
authors' Simulink blocks (sat_rise.mdl: Plant, TrajGen, Controller, the v and ef integrators
with their Saturate blocks), written here in plain NumPy with its own fixed-step RK4 (ode4)
at 0.01 s over 35 s. Nothing of the simulator is used for the reference; the two must agree
to 1e-9 at every sample. The model's analytic Mdot of M_hat stands in for its Derivative
block, as in the scenario (docs/reproduction.md)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import satrise

SCENARIO = Path(__file__).resolve().parents[2] / "satrise-sim" / "scenarios" / "tac2014_authors.toml"

P = (3.473, 0.193, 0.242)  # the Plant block
P_HAT = (5.473, 2.193, 1.242)  # the Controller block's M
FD = np.diag([5.3, 1.1])
G1 = np.array([30.0, 10.0])
G2 = np.array([20.0, 15.0])
BETA, A1, A2, A3, KS = 3.0, 2.0, 1.0, 10.0, 0.1
V_SAT, EF_SAT = 3.0, 2.0
DEG = 3.1415 / 180.0  # TrajGen's pi


def inertia(p: tuple[float, float, float], q2: float) -> np.ndarray:
    c = math.cos(q2)
    return np.array([[p[0] + 2 * p[2] * c, p[1] + p[2] * c], [p[1] + p[2] * c, p[1]]])


def inertia_dot(p: tuple[float, float, float], q2: float, q2dot: float) -> np.ndarray:
    a = -p[2] * math.sin(q2) * q2dot
    return np.array([[2 * a, a], [a, 0.0]])


def coriolis(p: tuple[float, float, float], q2: float, qdot: np.ndarray) -> np.ndarray:
    s = p[2] * math.sin(q2)
    return np.array([[-s * qdot[1], -s * (qdot[0] + qdot[1])], [s * qdot[0], 0.0]])


def trajgen(t: float) -> tuple[np.ndarray, np.ndarray]:
    """qd = (45 + 60 sin 2t, -60 sin 2t)(1 - exp(-0.01 t^3)) 3.1415/180 and its derivative."""
    e = math.exp(-0.01 * t**3)
    f, fdot = 1.0 - e, 0.03 * t * t * e
    s, c = math.sin(2 * t), math.cos(2 * t)
    y = np.array([45 + 60 * s, -60 * s])
    ydot = np.array([120 * c, -120 * c])
    return DEG * y * f, DEG * (ydot * f + y * fdot)


def controller(t: float, q: np.ndarray, qdot: np.ndarray, v: np.ndarray, ef: np.ndarray):
    v_s, ef_s = np.clip(v, -V_SAT, V_SAT), np.clip(ef, -EF_SAT, EF_SAT)
    qd, qd_dot = trajgen(t)
    e = qd - q
    e_dot = qd_dot - qdot
    e2 = e_dot + A1 * np.tanh(e) + np.tanh(ef_s)
    m = inertia(P_HAT, q[1])
    m_dot = inertia_dot(P_HAT, q[1], qdot[1])
    h = m @ (A2 * np.tanh(e2)) + BETA * np.sign(e2) + m @ (A3 * e2) - A1 * e2 / np.cosh(e) ** 2 - m_dot @ e2 + G2 * e2
    v_dot = KS * np.cosh(v_s) ** 2 * h
    ef_dot = KS * np.cosh(ef_s) ** 2 * (-G1 * e2 + np.tanh(e) - G2 * np.tanh(ef_s))
    u = G1 * np.tanh(v_s)
    return u, v_dot, ef_dot


def rhs(t: float, x: np.ndarray) -> np.ndarray:
    q, qdot, v, ef = x[0:2], x[2:4], x[4:6], x[6:8]
    u, v_dot, ef_dot = controller(t, q, qdot, v, ef)
    td = np.array([2 * math.sin(t / 2), 0.2 * math.sin(t / 4)])
    qddot = np.linalg.solve(inertia(P, q[1]), u - coriolis(P, q[1], qdot) @ qdot - FD @ qdot - td)
    return np.concatenate([qdot, qddot, v_dot, ef_dot])


def reference() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """ode4 at 0.01 s over 35 s: times, states (q, q', v, ef) and torques at each sample."""
    h, steps = 0.01, 3500
    x = np.array([100 * math.pi / 180, 0, 0, 0, 0, 0, 0, 0], dtype=float)
    ts, xs, us = [], [], []
    for k in range(steps + 1):
        t = k * h
        ts.append(t)
        xs.append(x.copy())
        us.append(controller(t, x[0:2], x[2:4], x[4:6], x[6:8])[0])
        if k == steps:
            break
        k1 = rhs(t, x)
        k2 = rhs(t + h / 2, x + h / 2 * k1)
        k3 = rhs(t + h / 2, x + h / 2 * k2)
        k4 = rhs(t + h, x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return np.array(ts), np.array(xs), np.array(us)


def test_the_shipped_scenario_is_the_authors_blocks_to_1e_9() -> None:
    t, x, u = reference()
    res = satrise.simulate(str(SCENARIO))
    assert len(res.t) == len(t) == 3501
    assert np.max(np.abs(np.asarray(res.t) - t)) < 1e-12
    for name, ours, theirs in [
        ("q", np.asarray(res.q), x[:, 0:2]),
        ("q'", np.asarray(res.qdot), x[:, 2:4]),
        ("u", np.asarray(res.u), u),
    ]:
        err = np.max(np.abs(ours - theirs))
        assert err < 1e-9, f"{name}: max difference {err:.3e}"
    # The figures docs/reproduction.md states, from the reference itself.
    qd = np.array([trajgen(ti)[0] for ti in t])
    e1 = qd - x[:, 0:2]
    window = t >= 20.0
    rms = np.sqrt(np.mean(e1[window] ** 2, axis=0))
    assert np.allclose(rms, res.metrics["rms_e1_joint"], rtol=1e-7, atol=1e-12)
    assert np.allclose(np.max(np.abs(u), axis=0), res.metrics["max_u"], rtol=1e-7, atol=1e-12)
