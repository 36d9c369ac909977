"""The CasADi backend: the saved casadi.Function against the emitted code.

The .casadi file is built from the DH table by matrix products and its
Jacobian by CasADi's automatic differentiation, so agreeing with kinegen's
symbolic FK and Jacobian is a check by an independent derivation.
"""

from __future__ import annotations

import numpy as np
import pytest

from conftest import SHIPPED, robot_id

casadi = pytest.importorskip("casadi")


@pytest.mark.parametrize("path", SHIPPED, ids=robot_id)
def test_ad_jacobian_equals_symbolic_jacobian(path, generated, python_module):
    robot = path.stem
    function = casadi.Function.load(str(generated / robot / f"{robot}.casadi"))
    module = python_module(robot)
    assert function.name_in() == ["q"] and function.name_out() == ["T", "J"]
    rng = np.random.default_rng(5)
    for q in rng.uniform(-np.pi, np.pi, size=(200, module.NDOF)):
        T, J = (np.array(v) for v in function(q))
        assert np.abs(T - module.fk(q)).max() < 1e-12
        assert np.abs(J - module.jacobian(q)).max() < 1e-12


def test_saved_function_is_ascii_and_what_generate_wrote(generated):
    """(Byte-identical across hash seeds and directories: test_cli.)"""
    from generator import spec
    from generator.emit import casadi
    path = SHIPPED[0]
    text = casadi.serialized(spec.load(str(path)))
    assert text == (generated / path.stem / f"{path.stem}.casadi").read_text()
    assert text.isascii()
