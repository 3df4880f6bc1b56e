"""A site's track or soil given on its own, outside a scenario: a preset name or a TOML file.

The ``mobility`` command takes its ``--track`` and ``--soil`` this way. Each is validated by the
scenario's own section (:data:`~railvib.scenario.track.TrackSection`,
:class:`~railvib.scenario.soil.SoilSection`), so the limits, the preset overrides and the error
messages are those of a scenario file.
"""

from __future__ import annotations

from pathlib import Path

from pydantic import BaseModel, ConfigDict, ValidationError

from railvib.scenario.loading import read_toml
from railvib.scenario.messages import input_error
from railvib.scenario.model import resolve_presets
from railvib.scenario.presets import check_name, preset_names, preset_values
from railvib.scenario.soil import SoilSection
from railvib.scenario.track import TrackSection

__all__ = ["load_soil", "load_track"]


class _TrackDocument(BaseModel):
    """A document holding only a ``[track]`` section: the track section is a tagged union,
    validated as a field so that error messages name ``track.<field>``."""

    model_config = ConfigDict(extra="forbid")
    track: TrackSection


def load_track(source: str, *, field: str):
    """The kernel track (:class:`~railvib.track_soil.BallastedTrack`,
    :class:`~railvib.track_soil.SlabTrack` or :class:`~railvib.track_soil.FloatingSlabTrack`) of
    `source`: a track preset name, or a TOML file with
    a ``[track]`` section (a preset with overrides, or the track in full) or the track's fields
    at its top level. An unknown preset name is reported as `field` (the argument's name)."""
    if source in preset_names("track"):
        data = preset_values("track", source)
    elif _is_file(source):
        document = read_toml(source)
        data = resolve_presets({"track": document.get("track", document)})["track"]
    else:
        check_name("track", source, field=field)
    try:
        return _TrackDocument.model_validate({"track": data}).track.to_model()
    except ValidationError as error:
        raise input_error(error, _TrackDocument) from None


def load_soil(source: str, *, field: str):
    """The kernel soil (:class:`~railvib.soil.SoilProfile`) of `source`: a soil preset name, or
    a TOML file with a ``[soil]`` section, ``[[layers]]`` tables at its top level, or
    ``soil = "<preset or file>"``. An unknown preset name is reported as `field`."""
    if source in preset_names("soil"):
        data = preset_values("soil", source)
        prefix = "soil"
    elif _is_file(source):
        document = read_toml(source)
        data = document.get("soil", document)
        prefix = "soil" if "soil" in document else ""
        if isinstance(data, str):
            return load_soil(data, field=field)
    else:
        check_name("soil", source, field=field)
    try:
        return SoilSection.model_validate(data).to_model()
    except ValidationError as error:
        raise input_error(error, SoilSection, prefix=prefix) from None


def _is_file(source: str) -> bool:
    return source.endswith(".toml") or Path(source).exists()
