"""Which turn of each angle ik reports, under limits that the shipped robots and the
drawn arms never have: limits that leave out 0, a narrow window around pi, limits
past +-3 pi. ik reports each revolute angle as its turn within the limits nearest 0,
or, where no turn is within, wrapped into (-pi, pi] with IK_OUTSIDE_LIMITS. The C and
C++ solvers try the turns one away from the wrapped angle before their general case
and stop early where the limits are within (-3 pi, 3 pi]; a first version of that
tried only the nearer of the two (-+ 2 pi), and a wrapped x = 0.5 under limits
[1, 7] came out of limits instead of at 0.5 + 2 pi. The oracle (verify.in_limit_turn)
counts the turns one by one; C, C++ and Python must agree with it and with each other."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from conftest import ROOT
from helpers import check_ik_languages_agree, ik_arms
from verify import ik_misses, in_limit_turn

OUTSIDE_LIMITS = 64
# rad, one per joint: 0 left out (both signs), past +-3 pi, a window around pi, plain,
# a window of the -2 pi turns only
LIMITS = [(1.0, 7.0), (-7.0, -1.0), (-10.0, 10.0), (2.5, 3.9), (-2.0, 2.0), (-9.5, -8.0)]


def _with_limits(text: str, name: str) -> str:
    """The robot file renamed, LIMITS in place of its joints' limits, in its own unit."""
    scale = 180 / math.pi if "angle_unit: deg" in text else 1.0
    text = re.sub(r"^name: .*$", f"name: {name}", text, count=1, flags=re.M)
    pieces = re.split(r"limits: \[[^\]]*\]", text)
    assert len(pieces) == 7
    out = pieces[0]
    for (low, high), rest in zip(LIMITS, pieces[1:]):
        out += f"limits: [{low * scale!r}, {high * scale!r}]" + rest
    return out


VARIANTS = {
    "puma_turns": _with_limits((ROOT / "robots" / "puma560.yaml").read_text(), "puma_turns"),
    "ur5_turns": _with_limits((ROOT / "robots" / "ur5.yaml").read_text(), "ur5_turns"),
}
KINDS = {"puma_turns": "spherical wrist", "ur5_turns": "three parallel axes"}


def _limits_rad(robot):
    return [j["limits"] for j in robot.joints]


@pytest.fixture(scope="module")
def arms(tmp_path_factory):
    out = {}
    for name, text in VARIANTS.items():
        out.update(ik_arms(tmp_path_factory, {name: text}, KINDS[name]))
    return out


def test_limits_are_the_intended_ones(arms):
    """The files read back with LIMITS (in radians): else the cases are not the ones named."""
    for robot, *_ in arms.values():
        assert np.allclose(_limits_rad(robot), LIMITS, atol=1e-9), _limits_rad(robot)


@pytest.mark.parametrize("name", sorted(VARIANTS))
def test_each_angle_is_its_turn_nearest_zero(arms, name):
    robot, module, c, cpp = arms[name]
    limits = _limits_rad(robot)
    rng = np.random.default_rng(20261217)
    seen_outside = seen_turned = 0
    for _ in range(300):
        q = np.array([rng.uniform(lo, hi) for lo, hi in limits])
        T = robot.fk(q)
        for language, sols in (("python", module.ik(T)), ("c", c.ik(T)), ("c++", cpp.ik(T))):
            assert sols, (language, q)
            assert ik_misses(robot, [s for s, _ in sols], T).max() < 1e-10, (language, q)
            for s, flags in sols:
                outside = False
                for j, (lo, hi) in enumerate(limits):
                    want = in_limit_turn(s[j], (lo, hi))
                    if want is None:
                        outside = True
                        assert -math.pi < s[j] <= math.pi + 1e-15, (language, j, s[j])
                    else:
                        assert abs(s[j] - want) < 1e-12, (language, j, s[j], want, (lo, hi))
                        seen_turned += abs(want) > math.pi
                assert bool(flags & OUTSIDE_LIMITS) == outside, (language, s, flags)
                seen_outside += outside
        # q (within every limit) is among the solutions, as its turns nearest 0
        q_reported = np.array([in_limit_turn(v, (lo, hi)) for v, (lo, hi) in zip(q, limits)])
        assert min(np.abs(s - q_reported).max() for s, _ in module.ik(T)) < 1e-8, q
    assert seen_outside and seen_turned      # both cases were met


@pytest.mark.parametrize("name", sorted(VARIANTS))
def test_languages_agree_under_odd_limits(arms, name):
    robot, module, c, cpp = arms[name]
    rng = np.random.default_rng(7)
    qs = [np.array([rng.uniform(lo, hi) for lo, hi in _limits_rad(robot)]) for _ in range(200)]
    check_ik_languages_agree(robot, module, c, cpp, qs)
