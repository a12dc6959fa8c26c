"""Issue #19 in MuJoCo: the Panda picks up 2 kg; the nominal design fails, the design for the
uncertainty set passes, as in satrise's own simulator.

1. The scenario of the acceptance test ``robustness_report_on_a_panda_with_payload``:
   example-robot-data's Panda (fingers locked), a sinusoid around the home pose from 0.1 rad
   off, 1 kHz, gains from ``satrise gains --scenario F --effort-limits``, and an
   ``[uncertainty]`` set of 0 to 2 kg at ``panda_hand`` (centre of mass 0.1 m along z).
2. ``satrise.robustness(..., design=True)`` picks the controller's model and gains for the
   whole set in satrise's simulator (the ``designed.toml`` of ``satrise robustness --design``).
3. The same URDF loaded into MuJoCo (meshes dropped, fingers fixed, the payload a fixed link),
   the controller in MuJoCo's loop as in ``examples/own_robot_mujoco.py``: ``mj_step1``, the
   controller's ``M`` and ``Mdot`` (central difference) from the controller's model, the
   torque to ``qfrc_applied``, ``mj_step2``. The controller's model is MuJoCo's Panda
   without the payload (the nominal design) or the designed one (its payloads with
   ``on = "model"`` and its ``model.inertia_scale``); the plant carries 2 kg.
4. Each run is judged as the robustness report judges a case: the largest per-joint RMS
   ``e1`` from ``window_start`` at most ``tolerance`` and the time near the torque bound
   (``|u_i| >= 0.95 gamma1_i``) at most ``max_bound_share``.

Run: ``python examples/panda_payload_mujoco.py [--duration 6]`` (needs ``pip install mujoco
pin example-robot-data``). Prints satrise's verdicts and MuJoCo's.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import sys
import sysconfig
import tempfile
import tomllib
from pathlib import Path
from typing import Any, Optional

import numpy as np

try:
    import mujoco
except ImportError:  # pragma: no cover - the test skips without mujoco
    sys.exit("this example needs MuJoCo: pip install mujoco")

import satrise

HOME = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
PAYLOAD_MASS = 2.0
PAYLOAD_COM = [0.0, 0.0, 0.1]


def panda_urdf() -> Optional[Path]:
    """example-robot-data's Panda URDF (installed by its cmeel wheel), or None."""
    p = (
        Path(sysconfig.get_paths()["purelib"])
        / "cmeel.prefix/share/example-robot-data/robots/panda_description/urdf/panda.urdf"
    )
    return p if p.is_file() else None


def scenario_toml(urdf: Path, duration: float, window_start: float) -> str:
    """The acceptance test's scenario without its ``[controller]`` table."""
    joints = "\n".join(
        f'  {{ kind = "sine", offset = {q}, amplitude = 0.2, omega = {0.8 + 0.1 * i}, start_rate = 1.0 }},'
        for i, q in enumerate(HOME)
    )
    q0 = ", ".join(str(q + 0.1) for q in HOME)
    return f"""[plant]
kind = "urdf"
path = "{urdf}"
locked = {{ panda_finger_joint1 = 0.0, panda_finger_joint2 = 0.0 }}

[trajectory]
joints = [
{joints}
]

[simulation]
duration = {duration}
period = 0.001
q0 = [{q0}]
monitor = false

[metrics]
window_start = {window_start}
"""


def designer_gains(text: str) -> str:
    """``satrise gains --scenario F --effort-limits`` as a ``[controller]`` table."""
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "panda.toml")
        Path(path).write_text(text)
        code, out, err = satrise._satrise.cli_main(["gains", "--scenario", path, "--effort-limits"])
    if code != 0:
        raise RuntimeError(f"satrise gains failed: {err}")
    keys = ("alpha1", "alpha2", "alpha3", "gamma1", "gamma2", "beta")
    lines = [line for line in out.splitlines() if line.split(" = ")[0] in keys]
    return "[controller]\n" + "\n".join(lines) + "\n"


def mujoco_panda(urdf: Path, payloads: list[tuple[float, list[float]]]) -> mujoco.MjModel:
    """The Panda in MuJoCo from the same URDF: visuals and collisions dropped (the meshes
    are not needed for dynamics), the fingers fixed at 0 (as ``locked``), each payload
    ``(mass, com)`` a fixed link on ``panda_hand`` (a point mass; MuJoCo fuses it into the
    hand's body)."""
    text = urdf.read_text()
    text = re.sub(r"<visual\b.*?</visual>", "", text, flags=re.S)
    text = re.sub(r"<collision\b.*?</collision>", "", text, flags=re.S)
    text = text.replace('type="prismatic"', 'type="fixed"')
    extra = '<mujoco><compiler discardvisual="true" fusestatic="true"/></mujoco>\n'
    for k, (mass, com) in enumerate(payloads):
        xyz = " ".join(str(c) for c in com)
        extra += (
            f'<link name="payload{k}"><inertial><origin xyz="0 0 0"/><mass value="{mass}"/>'
            '<inertia ixx="1e-9" ixy="0" ixz="0" iyy="1e-9" iyz="0" izz="1e-9"/></inertial></link>\n'
            f'<joint name="payload{k}_joint" type="fixed"><parent link="panda_hand"/>'
            f'<child link="payload{k}"/><origin xyz="{xyz}" rpy="0 0 0"/></joint>\n'
        )
    text = text.replace("</robot>", extra + "</robot>")
    model = mujoco.MjModel.from_xml_string(text)
    model.opt.timestep = 1e-3
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_EULER
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    return model


def inertia(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """The dense M(q) of ``data`` (valid after mj_step1 / mj_fwdPosition)."""
    m = np.zeros((model.nv, model.nv))
    try:
        mujoco.mj_fullM(model, data, m)  # MuJoCo 4: (model, data, dst)
    except TypeError:
        mujoco.mj_fullM(model, m, data.qM)  # MuJoCo 3: (model, dst, qM)
    return m


def model_inertia(model: mujoco.MjModel, scratch: mujoco.MjData, q: np.ndarray,
                  qdot: np.ndarray, scale: float, h: float = 1e-6) -> tuple[np.ndarray, np.ndarray]:
    """The controller's model at (q, qdot): ``scale M(q)`` and its rate by a central
    difference along ``q +- h qdot``."""
    scratch.qpos[:] = q
    mujoco.mj_fwdPosition(model, scratch)
    m = inertia(model, scratch)
    out = []
    for sign in (1.0, -1.0):
        scratch.qpos[:] = q + sign * h * qdot
        mujoco.mj_fwdPosition(model, scratch)
        out.append(inertia(model, scratch))
    return scale * m, scale * (out[0] - out[1]) / (2.0 * h)


def reference(t: float) -> tuple[np.ndarray, np.ndarray]:
    """The scenario's trajectory: ``offset + 0.2 sin(omega_i t) (1 - exp(-t^3))``."""
    omega = 0.8 + 0.1 * np.arange(7)
    s, ds = 1.0 - math.exp(-(t**3)), 3.0 * t**2 * math.exp(-(t**3))
    qd = np.array(HOME) + 0.2 * np.sin(omega * t) * s
    qd_dot = 0.2 * (omega * np.cos(omega * t) * s + np.sin(omega * t) * ds)
    return qd, qd_dot


def run_mujoco(urdf: Path, design: dict[str, Any], duration: float, window_start: float,
               tolerance: float, max_bound_share: float) -> dict[str, Any]:
    """The Panda with 2 kg in MuJoCo under the design's controller (model and gains)."""
    plant = mujoco_panda(urdf, [(PAYLOAD_MASS, PAYLOAD_COM)])
    model_payloads = [
        (p["mass"], p.get("com", [0.0, 0.0, 0.0]))
        for p in design.get("payloads", [])
        if p.get("on", "plant") in ("model", "both")
    ]
    ctrl_model = mujoco_panda(urdf, model_payloads)
    scale = float(design.get("model", {}).get("inertia_scale", 1.0))
    c = design["controller"]
    gains = satrise.Gains(c["alpha1"], c["alpha2"], c["alpha3"], c["gamma1"], c["gamma2"], c["beta"])
    ctrl = satrise.Controller(gains)
    gamma1 = np.asarray(c["gamma1"], dtype=float)
    data, scratch = mujoco.MjData(plant), mujoco.MjData(ctrl_model)
    data.qpos[:] = np.array(HOME) + 0.1
    dt = plant.opt.timestep
    steps = round(duration / dt)
    u = np.zeros(7)
    e1 = np.zeros((steps, 7))
    near = np.zeros(steps, dtype=bool)
    for k in range(steps):
        t = k * dt
        mujoco.mj_step1(plant, data)
        q, qdot = data.qpos.copy(), data.qvel.copy()
        m, m_dot = model_inertia(ctrl_model, scratch, q, qdot, scale)
        qd, qd_dot = reference(t)
        ctrl.update_into(u, q, qdot, qd, qd_dot, m, m_dot, dt)
        data.qfrc_applied[:] = u
        mujoco.mj_step2(plant, data)
        e1[k] = qd - q
        near[k] = bool(np.any(np.abs(u) >= 0.95 * gamma1))
        if not np.all(np.isfinite(data.qpos)):
            return {"passed": False, "worst_joint_rms": math.inf, "bound_share": math.nan,
                    "error": f"diverged at t = {t:.3f} s"}
    window = slice(round(window_start / dt), steps)
    rms = np.sqrt(np.mean(e1[window] ** 2, axis=0))
    share = float(np.mean(near[window]))
    worst = float(rms.max())
    return {
        "passed": worst <= tolerance and share <= max_bound_share,
        "worst_joint_rms": worst,
        "rms_e1_joint": rms.tolist(),
        "bound_share": share,
        "error": None,
    }


def main(duration: float = 6.0, window_start: float = 3.0) -> Optional[dict[str, Any]]:
    urdf = panda_urdf()
    if urdf is None:
        print("skipped: example-robot-data is not installed (pip install pin example-robot-data)")
        return None
    base = scenario_toml(urdf, duration, window_start)
    tolerance, share = 1e-3, 0.01
    text = (
        base
        + designer_gains(base)
        + f"""
[uncertainty]
payload = {{ link = "panda_hand", mass = [0.0, {PAYLOAD_MASS}], com = {PAYLOAD_COM} }}
points = 3
tolerance = {tolerance}
max_bound_share = {share}
"""
    )
    nominal_scenario = tomllib.loads(text)
    d = satrise.robustness(nominal_scenario, design=True)
    nominal_report = satrise.robustness(nominal_scenario)
    print("satrise's simulator, the nominal design:")
    print("  " + nominal_report["summary"].replace("\n", "\n  ").rstrip())
    if d["designed_toml"] is None:
        print(f"the designer found nothing: {d['impossible']}")
        return None
    designed = tomllib.loads(d["designed_toml"])
    print(f"satrise's simulator, the design for the set ({d['chosen']}):")
    print("  " + d["summary"].replace("\n", "\n  ").rstrip())
    out: dict[str, Any] = {"satrise_nominal": nominal_report, "satrise_designed": d, "chosen": d["chosen"]}
    for name, design in (("nominal", nominal_scenario), ("designed", designed)):
        r = run_mujoco(urdf, design, duration, window_start, tolerance, share)
        out[f"mujoco_{name}"] = r
        verdict = "PASS" if r["passed"] else "FAIL"
        print(
            f"MuJoCo, {PAYLOAD_MASS:g} kg on the plant, {name} design: largest per-joint RMS e1 "
            f"{r['worst_joint_rms']:.3e} rad, time near the bound {100 * r['bound_share']:.2f}%: {verdict}"
            + (f" ({r['error']})" if r["error"] else "")
        )
    return out


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=6.0)
    parser.add_argument("--window-start", type=float, default=3.0)
    a = parser.parse_args()
    main(a.duration, a.window_start)
