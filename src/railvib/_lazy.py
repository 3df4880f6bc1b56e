"""Packages whose heavy public names are imported on first use.

The scenario schema reads the field declarations of the model dataclasses (a track section, a
soil layer, a defect) when it is imported; those modules need only numpy, but importing them
runs their package's ``__init__``. A package therefore imports its light model modules at once
and the compiled kernels (numba, scipy) when one of their names is first used, so that
``railvib validate``, ``schema`` and ``init`` start in a fraction of a second.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys


def lazy_exports(package: str, exports: dict[str, str]):
    """``__getattr__`` and ``__dir__`` for the package named `package`: `exports` maps a public
    name to the submodule that defines it; submodules are reachable as attributes too."""

    def __getattr__(name: str):
        if name in exports:
            value = getattr(importlib.import_module(f"{package}.{exports[name]}"), name)
            setattr(sys.modules[package], name, value)
            return value
        if not name.startswith("__") and importlib.util.find_spec(f"{package}.{name}") is not None:
            return importlib.import_module(f"{package}.{name}")
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | set(exports))

    return __getattr__, __dir__
