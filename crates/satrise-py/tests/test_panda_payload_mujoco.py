"""examples/panda_payload_mujoco.py (issue #19's optional MuJoCo extra): the Panda with 2 kg
in MuJoCo, the nominal design fails and the design for the uncertainty set passes, as in
satrise's own simulator. Skipped, with the package's name, without MuJoCo or
example-robot-data (the test command installs both)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def load(name: str):  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_mujoco_shows_what_satrise_shows() -> None:
    pytest.importorskip("mujoco", reason="MuJoCo is not installed (pip install mujoco)")
    example = load("panda_payload_mujoco")
    if example.panda_urdf() is None:
        pytest.skip("example-robot-data is not installed (pip install example-robot-data)")
    out = example.main()
    assert out is not None
    # satrise's simulator: the nominal design fails on 2 kg, the design passes the set.
    assert not out["satrise_nominal"]["passed"]
    assert out["satrise_designed"]["passed"]
    # MuJoCo, 2 kg on the plant: the same verdicts.
    assert not out["mujoco_nominal"]["passed"], out["mujoco_nominal"]
    assert out["mujoco_designed"]["passed"], out["mujoco_designed"]
