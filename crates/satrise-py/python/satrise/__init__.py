"""satrise: saturated RISE control for robots, from Python.

A continuous robust tracking controller for uncertain Euler-Lagrange systems whose torque is
bounded a priori, ``|u_i| <= gamma1_i``. The controller, the gain designer, the robot
dynamics and the simulator are Rust (the native module ``satrise._satrise``); this package
re-exports them and adds matplotlib plots (``satrise.plot``, extra ``satrise[plot]``).

Quick start::

    import satrise
    result = satrise.simulate()                      # the default scenario
    result.u.shape                                   # (samples, 2)
    satrise.simulate(**{"controller.beta": 3.0})     # a dotted-key override
    table = satrise.sweep(base=None, grid={"controller.beta": [1.0, 2.0, 4.0]})

Errors are subclasses of :class:`SatriseError`; those caused by a bad argument
(:class:`GainError`, :class:`ShapeError`, :class:`InputError`, :class:`ScenarioError`) are
also :class:`ValueError`.
"""

from satrise._satrise import (
    ConditionCheck,
    ConditionReport,
    Controller,
    Design,
    FaultedError,
    GainError,
    Gains,
    InputError,
    NLinkArm,
    Pendulum,
    Plant,
    SatriseError,
    ScenarioError,
    ShapeError,
    SimResult,
    SimulationError,
    TwoLinkArm,
    UrdfError,
    UrdfRobot,
    __version__,
    check_conditions,
    design_gains,
    simulate,
    sweep,
)

__all__ = [
    "ConditionCheck",
    "ConditionReport",
    "Controller",
    "Design",
    "FaultedError",
    "GainError",
    "Gains",
    "InputError",
    "NLinkArm",
    "Pendulum",
    "Plant",
    "SatriseError",
    "ScenarioError",
    "ShapeError",
    "SimResult",
    "SimulationError",
    "TwoLinkArm",
    "UrdfError",
    "UrdfRobot",
    "__version__",
    "check_conditions",
    "design_gains",
    "simulate",
    "sweep",
]
