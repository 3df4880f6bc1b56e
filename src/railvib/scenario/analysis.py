"""Scenario sections ``[analysis]`` and ``[output]``."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from railvib.errors import InputError
from railvib.scenario.defects import Rails, rails_field
from railvib.scenario.fields import Section, quantity

KMH = 3.6
"""km/h per m/s: reports show the speed in km/h, the scenario holds m/s."""


class AnalysisSection(Section):
    """Speed, time step and frequency range, and which contributions to compute."""

    speed: float = quantity(unit="m/s", gt=0, le=150,
                            description="vehicle speed (30 km/h = 8.333 m/s)")
    time_step: float | None = quantity(
        None, unit="s", gt=0, le=1e-3,
        description="time step of the vehicle/track simulation; chosen from the contact "
                    "stiffness and the defect when absent")
    frequency_min: float = quantity(1.0, unit="Hz", gt=0, description="lowest frequency of the results")
    frequency_max: float = quantity(100.0, unit="Hz", gt=0, le=2000,
                                    description="highest frequency of the results")
    track_start: float | None = quantity(
        None, unit="m", description="start of the simulated track along y (chosen when absent)")
    track_end: float | None = quantity(
        None, unit="m", description="end of the simulated track along y (chosen when absent)")
    source_model: Literal["fixed", "moving"] = Field(
        "fixed", description="fixed: wheel forces act at the defect (the paper's method); "
                             "moving: wheel forces move with the vehicle")
    moving_period_length: float = quantity(
        200.0, unit="m", ge=50, le=5000,
        description="moving source: period of the wavenumber grid along the track (images of "
                    "the vehicle every L); longer is more accurate at low frequency and costs "
                    "more")
    contributions: list[Literal["dynamic", "quasi_static"]] = Field(
        default_factory=lambda: ["dynamic"], min_length=1,
        description="dynamic: wheel/rail forces over the defect; quasi_static: the moving axle "
                    "loads (needs source_model = 'moving')")

    rails: Rails | None = rails_field("both")

    @model_validator(mode="after")
    def _consistent(self) -> AnalysisSection:
        if self.frequency_max <= self.frequency_min:
            raise InputError("frequency_max", self.frequency_max,
                             f"must be > frequency_min = {self.frequency_min:g} Hz", unit="Hz")
        if self.time_step is not None and self.frequency_max > 0.1 / self.time_step:
            raise InputError("time_step", self.time_step,
                             f"must be <= 0.1 / frequency_max = {0.1 / self.frequency_max:.3g} s "
                             "(ten steps per period of the highest frequency)", unit="s")
        if (self.track_start is None) != (self.track_end is None):
            raise InputError("track_end" if self.track_end is None else "track_start", ...,
                             "give both track_start and track_end, or neither", unit="m")
        if self.track_start is not None and self.track_end <= self.track_start:
            raise InputError("track_end", self.track_end,
                             f"must be > track_start = {self.track_start:g} m", unit="m")
        if len(set(self.contributions)) != len(self.contributions):
            raise InputError("contributions", self.contributions, "must not repeat an entry")
        if "quasi_static" in self.contributions and self.source_model != "moving":
            raise InputError("contributions", self.contributions,
                             "contains 'quasi_static', which needs source_model = 'moving'")
        return self

    @property
    def speed_kmh(self) -> float:
        """The vehicle speed in km/h, for reports."""
        return self.speed * KMH


class OutputSection(Section):
    """What `railvib run` writes besides results.nc and summary.csv."""

    figures: bool = Field(True, description="write the figures (PNG)")
    report: bool = Field(True, description="write report.html with the figures embedded")
    time_histories: bool = Field(True, description="store the velocity time histories in results.nc")
