"""The CasADi backend: the `.casadi` file, derive/numeric.py's function saved."""

from __future__ import annotations

import os
import tempfile

from ..derive.numeric import function
from ..spec import RobotSpec


def serialized(spec: RobotSpec) -> str:
    """The text casadi.Function.save writes (ASCII, deterministic for one CasADi version)."""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, f"{spec.name}.casadi")
        function(spec).save(path)
        with open(path, encoding="ascii") as handle:
            return handle.read()
