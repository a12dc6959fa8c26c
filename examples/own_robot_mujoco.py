"""Saturated RISE on a robot of one's own in MuJoCo: the controller in the simulator's loop.

The arm is an inline MJCF (two hinges, gravity, joint damping the controller does not know).
Each control period (1 ms):

1. ``mj_step1`` computes the kinematics and the joint-space inertia ``qM`` at the current
   ``qpos`` (so ``M`` matches ``q``: read it after ``mj_step1``, not after ``mj_step2``,
   which has already advanced ``qpos``);
2. ``M`` from ``mj_fullM`` (the dense form of the sparse ``qM``); ``Mdot`` by a central finite difference of ``M`` along
   ``q +- h qdot`` on a scratch ``MjData`` (MuJoCo has no analytic ``Mdot``);
3. the controller's torque goes to ``ctrl`` (motors with gear 1);
4. ``mj_step2`` integrates (Euler; the split is not available for RK4).

Run: ``python examples/own_robot_mujoco.py`` (needs ``pip install mujoco``). Prints the
tracking error and the torque peaks against their bounds; docs/own-robot.md explains it.
"""

from __future__ import annotations

import math
import sys

import numpy as np

try:
    import mujoco
except ImportError:  # pragma: no cover - the test skips without mujoco
    sys.exit("this example needs MuJoCo: pip install mujoco")

import satrise

MJCF = """
<mujoco model="two_link_arm">
  <option timestep="0.001" gravity="0 0 -9.81" integrator="Euler"/>
  <worldbody>
    <body name="upper">
      <joint name="shoulder" type="hinge" axis="0 1 0" damping="0.5"/>
      <geom type="capsule" fromto="0 0 0 0.5 0 0" size="0.04" mass="2"/>
      <body name="fore" pos="0.5 0 0">
        <joint name="elbow" type="hinge" axis="0 1 0" damping="0.2"/>
        <geom type="capsule" fromto="0 0 0 0.4 0 0" size="0.03" mass="1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="shoulder" gear="1"/>
    <motor joint="elbow" gear="1"/>
  </actuator>
</mujoco>
"""

LIMIT = np.array([30.0, 8.0])  # |u_i| <= gamma1_i, N m
DURATION = 10.0


def reference(t: float) -> tuple[np.ndarray, np.ndarray]:
    """qd = A sin(t) (1 - exp(-c t^3)) and its derivative (rad, rad/s)."""
    a, c = np.array([0.7, 1.2]), 0.3
    s, ds = 1.0 - math.exp(-c * t**3), 3.0 * c * t**2 * math.exp(-c * t**3)
    return a * math.sin(t) * s, a * (math.cos(t) * s + math.sin(t) * ds)


def inertia(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """The dense M(q) of ``data`` (valid after mj_step1 / mj_forward / mj_fwdPosition)."""
    m = np.zeros((model.nv, model.nv))
    try:
        mujoco.mj_fullM(model, data, m)  # MuJoCo 4: (model, data, dst)
    except TypeError:
        mujoco.mj_fullM(model, m, data.qM)  # MuJoCo 3: (model, dst, qM)
    return m


def inertia_rate(model: mujoco.MjModel, scratch: mujoco.MjData, q: np.ndarray, qdot: np.ndarray,
                 h: float = 1e-6) -> np.ndarray:
    """Mdot(q, qdot) = (M(q + h qdot) - M(q - h qdot)) / (2 h), on a scratch MjData."""
    out = []
    for sign in (1.0, -1.0):
        scratch.qpos[:] = q
        mujoco.mj_integratePos(model, scratch.qpos, qdot, sign * h)  # quaternion-safe
        mujoco.mj_fwdPosition(model, scratch)
        out.append(inertia(model, scratch))
    return (out[0] - out[1]) / (2.0 * h)


def main() -> dict[str, float]:
    model = mujoco.MjModel.from_xml_string(MJCF)
    data, scratch = mujoco.MjData(model), mujoco.MjData(model)
    data.qpos[:] = [0.5, -0.5]
    gains = satrise.Gains(6.0, 1.0, 40.0, LIMIT, 40.0, 26.0)
    ctrl = satrise.Controller(gains)
    dt = model.opt.timestep
    u = np.zeros(2)
    steps = round(DURATION / dt)
    e1 = np.zeros((steps, 2))
    u_peak = np.zeros(2)
    for k in range(steps):
        t = data.time
        mujoco.mj_step1(model, data)  # kinematics and qM at the current qpos
        q, qdot = data.qpos.copy(), data.qvel.copy()
        m = inertia(model, data)
        m_dot = inertia_rate(model, scratch, q, qdot)
        qd, qd_dot = reference(t)
        ctrl.update_into(u, q, qdot, qd, qd_dot, m, m_dot, dt)
        data.ctrl[:] = u
        mujoco.mj_step2(model, data)  # integrate with the torque applied
        e1[k] = qd - q
        u_peak = np.maximum(u_peak, np.abs(u))
    last = e1[-round(2.0 / dt):]
    out = {
        "rms_e1_last_2s": float(np.sqrt(np.mean(last**2))),
        "max_e1_last_2s": float(np.abs(last).max()),
        "u_peak_1": float(u_peak[0]),
        "u_peak_2": float(u_peak[1]),
    }
    print(f"MuJoCo two-link arm, {DURATION:g} s at 1 kHz:")
    print(f"  RMS |e1| over the last 2 s: {out['rms_e1_last_2s']:.3e} rad "
          f"(max {out['max_e1_last_2s']:.3e} rad)")
    for i in range(2):
        print(f"  joint {i + 1}: max |u| = {u_peak[i]:.3f} N m <= gamma1 = {LIMIT[i]:g} N m")
    return out


if __name__ == "__main__":
    main()
