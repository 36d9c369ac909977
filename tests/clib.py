"""ctypes access to an emitted C library in either precision."""

from __future__ import annotations

import ctypes


class CLibrary(ctypes.CDLL):
    """A compiled robot library. A float build names its functions <name>_f32 (the
    header's macros, so that precisions cannot be mixed at link time); here the
    plain name finds them too, so a test calls <robot>_fk in double and float."""

    def __getattr__(self, name):
        try:
            return super().__getattr__(name)
        except AttributeError:
            if name.startswith("_") or name.endswith("_f32"):
                raise
            return super().__getattr__(name + "_f32")

    def __getitem__(self, name):
        try:
            return super().__getitem__(name)
        except AttributeError:
            if not isinstance(name, str) or name.endswith("_f32"):
                raise
            return super().__getitem__(name + "_f32")
