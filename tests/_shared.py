"""Objects that many test modules use, defined once.

Import them where a fixture cannot reach: module-level constants, ``parametrize``, helpers and
module-scoped fixtures (``from _shared import TRAM``); inside a test, take the session fixtures
of tests/conftest.py, which return these same objects. The track and soil are frozen
dataclasses; the scenario model and data are shared too, so read them and copy before changing.
"""

from __future__ import annotations

import functools
import tomllib

from railvib.scenario import default_scenario, default_scenario_text, soil_preset, track_preset
from railvib.soil import SoilProfile

TRAM = track_preset("ballasted_tram_54e1")
"""The default track, preset ballasted_tram_54e1, as the kernel object."""

BRUSSELS = soil_preset("brussels")
"""The default soil, preset brussels: 3 m loam, 7 m sand, a stiffer halfspace."""

HALFSPACE = SoilProfile.homogeneous(200.0, 400.0, 1900.0, 0.025)
"""A homogeneous halfspace: Cs 200 m/s, Cp 400 m/s, 1900 kg/m^3, damping ratio 0.025."""

DEFAULT_SCENARIO = default_scenario()
"""The built-in default case, validated."""

DEFAULT_DATA = tomllib.loads(default_scenario_text())
"""The default case as the TOML data of a scenario file (``{**DEFAULT_DATA, ...}`` to vary it;
``copy.deepcopy`` before changing a nested table)."""


@functools.cache
def single_wheel():
    """The single_wheel vehicle preset, built once. A function, not a constant: the vehicle
    is compiled into the session's private cache folder, which exists only once tests run."""
    from railvib.vehicle import preset

    return preset("single_wheel")
