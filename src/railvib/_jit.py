"""``jitted``: the one spelling of numba's compilation for every kernel of railvib.

Every kernel is cached on disk (``cache=True``): numba stores the machine code next to the
source file of the decorated function (``__pycache__``), keyed by that file and the function's
line, so a later process loads it instead of compiling; where this decorator is defined does
not matter. The options a kernel may ask for are spelled once here, and only those it asks for
reach numba (the others keep numba's defaults)::

    @jitted                                   # nopython, cached
    @jitted(fastmath=True)                    # all fast-math flags
    @jitted(fastmath={"reassoc", "contract"}) # some of them
    @jitted(parallel=True)                    # prange loops on threads
    @jitted(inline=True)                      # inlined into its callers (numba IR)
    @jitted(SIGNATURE)                        # compiled at import for one explicit signature

A kernel with many arrays takes them grouped in NamedTuples (numba passes their fields as
separate arguments, at no cost); :func:`named_tuple_type` spells such a group's numba type for
an explicit signature.
"""

from __future__ import annotations

import inspect

import numba
from numba import types


def jitted(signature=None, *, fastmath: bool | set[str] = False, parallel: bool = False,
           inline: bool = False):
    """Decorator compiling a function with ``numba.njit(cache=True)`` and the options given
    (module docstring); also usable bare, ``@jitted``.

    `signature`: an explicit numba signature (compiled eagerly, for that type only) or None
    (compiled lazily for the types of each call); `fastmath`: True for every fast-math flag, or
    a set of LLVM flag names; `parallel`: parallel loops (``numba.prange``); `inline`: inline
    the function into its compiled callers (numba's ``inline="always"``).
    """
    if inspect.isfunction(signature):                     # bare @jitted
        return jitted()(signature)
    options = {"cache": True}
    if fastmath:
        options["fastmath"] = fastmath
    if parallel:
        options["parallel"] = True
    if inline:
        options["inline"] = "always"
    if signature is None:
        return numba.njit(**options)
    return numba.njit(signature, **options)


def named_tuple_type(cls, **field_types) -> types.Type:
    """The numba type of the NamedTuple class `cls` whose fields have the numba types given by
    name (all of them, in the order of ``cls._fields``): the type :func:`numba.typeof` gives
    an instance of it with values of those types."""
    if tuple(field_types) != cls._fields:
        raise TypeError(f"{cls.__name__} has the fields {cls._fields}, got {tuple(field_types)}")
    return types.BaseTuple.from_types(tuple(field_types.values()), cls)
