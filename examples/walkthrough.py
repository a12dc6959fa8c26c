# %% [markdown]
# # satrise walkthrough
#
# Design gains for a torque-limited two-link arm, check the paper's sufficient conditions and
# whether its Lyapunov function can decrease, step the controller by hand, simulate the closed loop, and plot it.
# Run as a script (`python examples/walkthrough.py OUT_DIR`) or cell by cell (`# %%`).

# %%
from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402

import satrise  # noqa: E402
from satrise import plot  # noqa: E402

out_dir = Path(sys.argv[1] if len(sys.argv) > 1 else "out")
out_dir.mkdir(parents=True, exist_ok=True)

# %% [markdown]
# ## 1. Design gains from the torque limits and the plant bounds
# `m_lower` bounds the eigenvalues of M(q) from below; zeta_Nd1 and zeta_Nd2 bound the
# lumped uncertainty Nd and its derivative (eq. 22) along the desired trajectory. Guessing
# them is how a design fails its own check: take them from the scenario instead. Nd depends
# only on the trajectory and the disturbance, not on the gains, so one run with any gains
# measures them (its Lyapunov monitor reports the maxima of ||Nd|| and ||Nd'||); a 20 %
# margin covers what the samples miss.

# %%
arm = satrise.TwoLinkArm()
qs = np.random.default_rng(0).uniform(-np.pi, np.pi, size=(200, 2))
m_lower = min(np.linalg.eigvalsh(arm.mass_matrix(q)).min() for q in qs)
probe = satrise.simulate(**{"simulation.duration": 8.0}).monitor
zeta_nd1, zeta_nd2 = 1.2 * probe["zeta_nd1"], 1.2 * probe["zeta_nd2"]
print(f"measured along the run: ||Nd|| <= {probe['zeta_nd1']:.3f}, ||Nd'|| <= {probe['zeta_nd2']:.3f}")
design = satrise.design_gains([30.0, 8.0], m_lower=m_lower, zeta_nd1=zeta_nd1, zeta_nd2=zeta_nd2)
print(design)

# %% [markdown]
# ## 2. Check conditions (25)-(26) for the designed gains, and for hand-picked ones

# %%
report = satrise.check_conditions(design.gains, m_lower=m_lower, zeta_nd1=zeta_nd1, zeta_nd2=zeta_nd2, zeta=design.zeta)
assert report.all_hold
hand = satrise.Gains(4.0, 1.0, 20.0, [30.0, 8.0], 20.0, 2.0)
print(satrise.check_conditions(hand, m_lower=m_lower, zeta_nd1=zeta_nd1, zeta_nd2=zeta_nd2, zeta=design.zeta))

# %% [markdown]
# ## 3. Can the paper's Lyapunov function decrease for these gains?
# (25)-(26) make P >= 0 but do not make V_L (31) decrease (docs/lyapunov.md). The local
# analysis, for one joint of constant inertia at either end of M's eigenvalue range: a positive
# rate means V_L rises at states arbitrarily close to the origin, whatever beta.

# %%
m_upper = max(np.linalg.eigvalsh(arm.mass_matrix(q)).max() for q in qs)
for m in (m_lower, m_upper):
    print(f"V_L'/V_L near e = 0 at inertia {m:.3f}: {satrise.lyapunov_origin_rate(design.gains, m):+.3e} /s")

# %% [markdown]
# ## 4. Step the controller by hand against the arm's model

# %%
ctrl = satrise.Controller(design.gains)
q, qdot = np.array([0.5, -0.5]), np.zeros(2)
u = ctrl.update(q, qdot, np.zeros(2), np.zeros(2), arm.mass_matrix(q), arm.mass_matrix_dot(q, qdot), 1e-3)
assert np.all(np.abs(u) <= design.gains.gamma1)
print("first torque", u, "mode", ctrl.mode)

# %% [markdown]
# ## 5. Simulate the default scenario with the designed gains

# %%
g = design.gains
result = satrise.simulate(
    **{
        "simulation.duration": 8.0,
        "controller.alpha1": g.alpha1,
        "controller.alpha2": g.alpha2,
        "controller.alpha3": g.alpha3,
        "controller.gamma2": g.gamma2,
        "controller.beta": g.beta,
    }
)
print(result)
print(result.summary("walkthrough"))
# The run's own check of (25)-(26), against the bounds measured along it, holds: the design
# used those bounds (with margin). (With guessed bounds below the measured ones, (26) fails
# here although the designer said it held.)
assert result.monitor["conditions"].all_hold, result.monitor["conditions"]

# %% [markdown]
# ## 6. A small sweep over beta (parallel, in Rust)

# %%
table = satrise.sweep(grid={"simulation.duration": [4.0], "controller.beta": [0.5, 1.0, 2.0, 4.0]})
for beta, rms in zip(table["controller.beta"], table["rms_e1"]):
    print(f"beta = {beta:4.1f}: RMS |e1| = {rms:.3e} rad")

# %% [markdown]
# ## 7. Plot

# %%
paths = plot.save_all(result, out_dir)
print("wrote", *paths)
