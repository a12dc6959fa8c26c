"""A saturated run: the default two-link scenario with a larger initial error and a
disturbance pulse, so that both joints ride their torque bounds during the transient.
Writes a four-panel figure (tracking, error, torque with its bounds, Lyapunov V_L) into the
given directory.

Usage: python examples/saturated_run.py OUT_DIR
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import satrise  # noqa: E402


def main(out_dir: Path) -> Path:
    result = satrise.simulate(
        **{
            "simulation.duration": 6.0,
            "simulation.q0": [1.2, -1.0],
            "disturbance.joints": [
                [{"kind": "bump", "amplitude": 20.0, "center": 3.0, "half_width": 0.3}],
                [{"kind": "bump", "amplitude": -6.0, "center": 3.0, "half_width": 0.3}],
            ],
        }
    )
    m = result.metrics
    assert m["bound_violations"] == 0
    print(f"saturated {100 * m['saturation_share']:.1f}% of the time, last at t = {m['last_saturated']} s")
    print(f"max |u| = {m['max_u']} against gamma1 = {m['limit']}")

    fig, axes = plt.subplots(4, 1, sharex=True, figsize=(8, 10))
    t = result.t
    for i in range(result.dof):
        line = axes[0].plot(t, result.q[:, i], label=f"q_{i}")[0]
        axes[0].plot(t, result.qd[:, i], "--", color=line.get_color(), label=f"qd_{i}")
        axes[1].plot(t, result.e1[:, i], label=f"e1_{i}")
        line = axes[2].plot(t, result.u[:, i], label=f"u_{i}")[0]
        for sign in (1, -1):
            axes[2].axhline(sign * result.limit[i], color=line.get_color(), linestyle=":")
    mon = result.monitor
    if mon is not None:
        axes[3].plot(mon["t"], mon["v_l"], label="V_L")
    for ax, label in zip(axes, ["rad", "rad", "N m", "V_L"]):
        ax.set_ylabel(label)
        ax.legend(loc="upper right")
    axes[-1].set_xlabel("t (s)")
    fig.suptitle("saturated RISE: |u_i| <= gamma1_i through the transient and the pulse")
    fig.tight_layout()
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "saturated_run.png"
    fig.savefig(path)
    plt.close(fig)
    print(f"wrote {path}")
    return path


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "out"))
