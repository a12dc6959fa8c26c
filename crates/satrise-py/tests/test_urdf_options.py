"""UrdfRobot's loader options from Python: joint order, indefinite inertias and warnings."""

import pytest

import satrise


def link(name: str, ixx: float = 0.01) -> str:
    return f"""
  <link name="{name}">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="1.0"/>
      <inertia ixx="{ixx}" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>"""


def joint(name: str, parent: str, child: str) -> str:
    return f"""
  <joint name="{name}" type="revolute">
    <parent link="{parent}"/>
    <child link="{child}"/>
    <origin xyz="0 0 0.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="50" velocity="5"/>
  </joint>"""


def robot(ixx_b: float = 0.01) -> str:
    # Two branches from the base; in the file "z_joint" comes before "a_joint".
    return (
        '<robot name="branches">'
        + link("base")
        + link("arm_z")
        + link("arm_a", ixx=ixx_b)
        + joint("z_joint", "base", "arm_z")
        + joint("a_joint", "base", "arm_a")
        + "</robot>"
    )


def test_joint_order_urdf_is_the_file_order_and_pinocchio_sorts_by_name() -> None:
    assert satrise.UrdfRobot.from_string(robot()).joint_names == ["z_joint", "a_joint"]
    pin_order = satrise.UrdfRobot.from_string(robot(), joint_order="pinocchio")
    assert pin_order.joint_names == ["a_joint", "z_joint"]


def test_bad_joint_order_names_the_argument() -> None:
    with pytest.raises(satrise.InputError, match="joint_order"):
        satrise.UrdfRobot.from_string(robot(), joint_order="alphabetical")


def test_an_indefinite_inertia_fails_unless_accepted_and_then_warns() -> None:
    # ixx = -0.05 violates the triangle inequality: the tensor is indefinite.
    xml = robot(ixx_b=-0.05)
    with pytest.raises(satrise.UrdfError, match="arm_a"):
        satrise.UrdfRobot.from_string(xml)
    r = satrise.UrdfRobot.from_string(xml, accept_indefinite_inertia=True)
    assert len(r.warnings) == 1
    assert "arm_a" in r.warnings[0]
    assert satrise.UrdfRobot.from_string(robot()).warnings == []


def test_zero_friction_sharpness_is_accepted() -> None:
    r = satrise.UrdfRobot.from_string(robot(), friction_sharpness=0.0)
    assert r.dof == 2
