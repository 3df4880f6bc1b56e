"""Scenario files: the TOML schema (pydantic), the preset library, the default case.

The scenario is validated once, here, at the boundary; the rest of railvib sees model objects in
SI units (``section.to_model()``), never the file format.
"""

from railvib.scenario.loading import (
    default_scenario,
    default_scenario_text,
    load_scenario,
    read_toml,
    scenario_from_dict,
)
from railvib.scenario.model import Scenario
from railvib.scenario.presets import (
    DEFAULT_TRACK,
    library,
    preset_names,
    preset_values,
    soil_preset,
    track_preset,
)

__all__ = [
    "DEFAULT_TRACK",
    "Scenario",
    "default_scenario",
    "default_scenario_text",
    "library",
    "load_scenario",
    "preset_names",
    "preset_values",
    "read_toml",
    "scenario_from_dict",
    "soil_preset",
    "track_preset",
]
