"""Saturated RISE on a robot of one's own modelled in Pinocchio: ``satrise.simulate(plant=...)``.

The arm is an inline URDF loaded by Pinocchio. The plant object gives the three terms the
simulator needs, each from Pinocchio:

- ``mass_matrix(q)``: ``pin.crba`` (which fills only the upper triangle: symmetrise it);
- ``mass_matrix_dot(q, qdot)``: ``C + C^T`` with ``C = pin.computeCoriolisMatrix``, whose
  ``C`` is the Christoffel one, so ``Mdot = C + C^T`` exactly (checked below against a finite
  difference of ``M``);
- ``forward_dynamics(q, qdot, tau)``: ``pin.aba``.

The simulator integrates this model (RK4, 1 ms) and uses it as the controller's model, and
returns the usual ``SimResult``. Run: ``python examples/own_robot_pinocchio.py`` (needs
``pip install pin``); docs/own-robot.md explains it.
"""

from __future__ import annotations

import math
import sys

import numpy as np

try:
    import pinocchio as pin
except ImportError:  # pragma: no cover - the test skips without Pinocchio
    sys.exit("this example needs Pinocchio: pip install pin")

import satrise

URDF = """<?xml version="1.0"?>
<robot name="two_link_arm">
  <link name="base"/>
  <link name="upper">
    <inertial>
      <origin xyz="0.25 0 0"/><mass value="2.0"/>
      <inertia ixx="0.002" iyy="0.0425" izz="0.0425" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="fore">
    <inertial>
      <origin xyz="0.2 0 0"/><mass value="1.0"/>
      <inertia ixx="0.001" iyy="0.0138" izz="0.0138" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/><axis xyz="0 1 0"/>
    <limit effort="30" velocity="10" lower="-3.14" upper="3.14"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/><origin xyz="0.5 0 0"/><axis xyz="0 1 0"/>
    <limit effort="8" velocity="10" lower="-3.14" upper="3.14"/>
  </joint>
</robot>
"""

LIMIT = np.array([30.0, 8.0])


class PinocchioArm:
    """The plant for ``satrise.simulate(plant=...)``: M, Mdot and forward dynamics."""

    def __init__(self, urdf: str) -> None:
        self.model = pin.buildModelFromXML(urdf)
        self.data = self.model.createData()

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        m = pin.crba(self.model, self.data, q)
        return np.triu(m) + np.triu(m, 1).T  # crba fills the upper triangle

    def mass_matrix_dot(self, q: np.ndarray, qdot: np.ndarray) -> np.ndarray:
        c = pin.computeCoriolisMatrix(self.model, self.data, q, qdot)
        return c + c.T  # Mdot = C + C^T for the Christoffel C

    def forward_dynamics(self, q: np.ndarray, qdot: np.ndarray, tau: np.ndarray) -> np.ndarray:
        return pin.aba(self.model, self.data, q, qdot, tau)


def reference(t: float) -> np.ndarray:
    """Rows qd, qd_dot of qd = A sin(t) (1 - exp(-c t^3))."""
    a, c = np.array([0.7, 1.2]), 0.3
    s, ds = 1.0 - math.exp(-c * t**3), 3.0 * c * t**2 * math.exp(-c * t**3)
    return np.array([a * math.sin(t) * s, a * (math.cos(t) * s + math.sin(t) * ds)])


def main() -> dict[str, float]:
    arm = PinocchioArm(URDF)
    # Mdot = C + C^T agrees with a central difference of M along qdot.
    q, qdot, h = np.array([0.3, -0.7]), np.array([1.1, -0.4]), 1e-6
    fd = (arm.mass_matrix(q + h * qdot) - arm.mass_matrix(q - h * qdot)) / (2 * h)
    assert np.allclose(arm.mass_matrix_dot(q, qdot), fd, atol=1e-7), "Mdot != C + C^T"

    gains = satrise.Gains(6.0, 1.0, 40.0, LIMIT, 40.0, 26.0)
    result = satrise.simulate(
        plant=arm, reference=reference, gains=gains,
        **{"simulation.duration": 10.0, "simulation.q0": [0.5, -0.5]},
    )
    m = result.metrics
    print("Pinocchio two-link arm through satrise.simulate(plant=...), 10 s at 1 kHz:")
    print(f"  RMS |e1| after {m['window_start']:g} s: {m['rms_e1']:.3e} rad")
    for i in range(2):
        print(f"  joint {i + 1}: max |u| = {m['max_u'][i]:.3f} N m <= gamma1 = {LIMIT[i]:g} N m")
    print(f"  bound violations: {m['bound_violations']}")
    return {"rms_e1": m["rms_e1"], "bound_violations": m["bound_violations"],
            "u_peak_1": m["max_u"][0], "u_peak_2": m["max_u"][1]}


if __name__ == "__main__":
    main()
