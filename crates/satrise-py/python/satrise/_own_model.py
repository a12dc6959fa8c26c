"""``simulate(plant=..., reference=..., gains=...)``: the closed loop around a model of one's
own, written in Python (see docs/own-robot.md). The loop is the simulator's (Rust); each step
calls back into Python for ``M(q)``, ``Mdot(q, qdot)`` and the forward dynamics."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from satrise._satrise import Gains, InputError, SimResult, simulate_model

METHODS = ("mass_matrix", "mass_matrix_dot", "forward_dynamics")

# The dotted keys a run of one's own model takes (the rest of a scenario describes the
# simulator's own plants, trajectories and disturbances).
_KEYS = {
    "simulation.duration": "duration",
    "simulation.period": "period",
    "simulation.substeps": "substeps",
    "simulation.q0": "q0",
    "simulation.qdot0": "qdot0",
    "simulation.decimation": "decimation",
    "controller.law": "law",
}


def plant_callables(plant: Any) -> tuple[Any, Any, Any]:
    """``(mass_matrix, mass_matrix_dot, forward_dynamics)`` of ``plant``: an object with those
    methods, a mapping with those keys, or a tuple of the three callables."""
    if isinstance(plant, tuple):
        if len(plant) != 3:
            raise InputError(
                "plant as a tuple must be (mass_matrix, mass_matrix_dot, forward_dynamics), "
                f"got {len(plant)} items"
            )
        return plant[0], plant[1], plant[2]
    found = []
    for name in METHODS:
        f = plant.get(name) if isinstance(plant, Mapping) else getattr(plant, name, None)
        if f is None:
            raise InputError(
                f"plant has no {name}: pass an object with methods mass_matrix(q), "
                "mass_matrix_dot(q, qdot) and forward_dynamics(q, qdot, tau), a dict with "
                "those keys, or a tuple of the three callables"
            )
        found.append(f)
    return found[0], found[1], found[2]


def simulate_own(
    scenario: Any,
    plant: Any,
    reference: Any,
    gains: Any,
    progress: Any,
    overrides: Mapping[str, Any],
) -> SimResult:
    """The ``plant=`` branch of :func:`satrise.simulate`."""
    if scenario is not None:
        raise InputError("plant= replaces the scenario's plant: pass scenario=None")
    if not isinstance(gains, Gains):
        raise InputError(
            "plant= needs gains=satrise.Gains(...) (a scenario's [controller] is not used), "
            f"got {type(gains).__name__}"
        )
    if reference is None:
        raise InputError("plant= needs reference=: a callable reference(t) or (t, qd[, qd_dot])")
    kwargs: dict[str, Any] = {}
    for key, value in overrides.items():
        dotted = key.replace("__", ".")
        if dotted not in _KEYS:
            raise InputError(
                f"{dotted!r} does not apply with plant=; the keys that do: {', '.join(_KEYS)}"
            )
        kwargs[_KEYS[dotted]] = value
    m, m_dot, fd = plant_callables(plant)
    return simulate_model(m, m_dot, fd, reference, gains, progress=progress, **kwargs)
