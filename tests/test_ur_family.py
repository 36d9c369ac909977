"""The UR family shipped in robots/ (UR3, UR5, UR10 and the e-series UR3e, UR5e, UR10e,
UR16e) against two descriptions by the maker that share nothing with the generator:

- the DH table of Universal Robots' support article "DH Parameters for calculations
  of kinematics and dynamics", typed here;
- the joint origins of the maker's ROS 2 description (tests/data/ur_ros2/, a URDF
  chain of xyz/rpy origins and z axes, not DH), whose product is compared with the
  generated fk, in Python and in C.

The closed-form IK of each is verified in full by test_ik_parallel.py (its VARIANTS
hold every robots/ur*.yaml), as for the shipped UR5."""

from __future__ import annotations

import ctypes
import math

import numpy as np
import pytest
import yaml

from clib import CLibrary
from conftest import ROOT
from dh_reference import Robot, rot_x, rot_y, rot_z, trans

# Universal Robots' table (m): d1, a2, a3, d4, d5, d6; alpha = 90, 0, 0, 90, -90, 0 deg.
# The UR16e row is the ROS 2 description's (the stored copy of the article stops at the UR10e).
PUBLISHED = {
    "ur3": (0.1519, -0.24365, -0.21325, 0.11235, 0.08535, 0.0819),
    "ur5": (0.089159, -0.425, -0.39225, 0.10915, 0.09465, 0.0823),
    "ur10": (0.1273, -0.612, -0.5723, 0.163941, 0.1157, 0.0922),
    "ur3e": (0.15185, -0.24355, -0.2132, 0.13105, 0.08535, 0.0921),
    "ur5e": (0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996),
    "ur10e": (0.1807, -0.6127, -0.57155, 0.17415, 0.11985, 0.11655),
    "ur16e": (0.1807, -0.4784, -0.36, 0.17415, 0.11985, 0.11655),
}
TWISTS = (math.pi / 2, 0.0, 0.0, math.pi / 2, -math.pi / 2, 0.0)
ROS = ROOT / "tests" / "data" / "ur_ros2"
LINKS = ("shoulder", "upper_arm", "forearm", "wrist_1", "wrist_2", "wrist_3")


def test_every_ur_of_the_table_is_shipped():
    assert sorted(p.stem for p in (ROOT / "robots").glob("ur*.yaml")) == sorted(PUBLISHED)


@pytest.mark.parametrize("model", sorted(PUBLISHED))
def test_the_robot_file_is_the_published_table(model):
    robot = Robot(ROOT / "robots" / f"{model}.yaml")
    assert robot.convention == "standard"
    d1, a2, a3, d4, d5, d6 = PUBLISHED[model]
    assert [j["a"] for j in robot.joints] == [0, a2, a3, 0, 0, 0]
    assert [j["d"] for j in robot.joints] == [d1, 0, 0, d4, d5, d6]
    assert np.allclose([j["alpha"] for j in robot.joints], TWISTS, rtol=0, atol=1e-15)
    assert all(j["offset"] == 0 for j in robot.joints)
    assert np.array_equal(robot.base, np.eye(4)) and np.array_equal(robot.tool, np.eye(4))


def _rpy(r, p, y):
    return rot_z(y) @ rot_y(p) @ rot_x(r)


def ros_fk(model, q):
    """base_link_inertia -> tool0 of the maker's URDF: each joint's origin, then Rz(q)."""
    data = yaml.safe_load((ROS / f"{model}.yaml").read_text())["kinematics"]
    t = np.eye(4)
    for link, qi in zip(LINKS, q):
        o = data[link]
        t = t @ trans(o["x"], o["y"], o["z"]) @ _rpy(o["roll"], o["pitch"], o["yaw"]) @ rot_z(qi)
    flange = _rpy(0.0, -math.pi / 2, -math.pi / 2)
    tool0 = _rpy(math.pi / 2, 0.0, math.pi / 2)
    return t @ flange @ tool0


@pytest.mark.parametrize("model", sorted(PUBLISHED))
def test_fk_is_the_ros_description(model, python_module, c_library):
    """The generated fk (Python and C) equals the URDF chain to 1e-9: its rounded
    roll (1.570796327) and calibration residues (2e-11 m) are that large."""
    robot = Robot(ROOT / "robots" / f"{model}.yaml")
    module = python_module(model)
    lib = CLibrary(str(c_library(model)))
    fk = getattr(lib, f"{model}_fk")
    fk.argtypes = [ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_double)]
    fk.restype = None
    worst = 0.0
    for q in robot.random_q(np.random.default_rng(41), 300):
        expected = ros_fk(model, q)
        qc, out = (ctypes.c_double * 6)(*q), (ctypes.c_double * 16)()
        fk(qc, out)
        for got in (np.asarray(module.fk(q)), np.array(out[:]).reshape(4, 4)):
            worst = max(worst, float(np.abs(got - expected).max()))
    assert worst < 1e-9, worst


@pytest.mark.parametrize("model", sorted(PUBLISHED))
def test_the_oracle_is_not_vacuous(model):
    """The URDF chain tells a UR from its neighbour: d4 changed by 1 mm is seen."""
    robot = Robot(ROOT / "robots" / f"{model}.yaml", overrides={"d4": PUBLISHED[model][3] + 1e-3})
    q = robot.random_q(np.random.default_rng(42), 1)[0]
    assert np.abs(robot.fk(q) - ros_fk(model, q)).max() > 1e-4
