"""Scenario section ``[soil]``: horizontal layers over a halfspace.

``soil = "brussels"`` names a preset; ``[[soil.layers]]`` tables give the profile in full (or
replace the preset's layers). The last layer is the halfspace: its thickness is ignored.
"""

from __future__ import annotations

import math

from pydantic import Field, model_validator

from railvib.errors import InputError
from railvib.scenario.fields import NAME_LENGTH, Section, declared, text
from railvib.soil.layers import POISSON_RATIO, Layer, SoilProfile, compression_wave_velocity


class LayerSection(Section):
    """One soil layer; the last layer of the profile is the halfspace."""

    thickness: float | None = declared(
        Layer, "thickness", default=None,
        note="ignored (may be omitted) for the last layer, the halfspace")
    shear_wave_velocity: float = declared(Layer, "shear_wave_velocity")
    compression_wave_velocity: float | None = declared(
        Layer, "compression_wave_velocity", default=None, note="give it or poisson_ratio, not both")
    poisson_ratio: float | None = declared(
        POISSON_RATIO, default=None, note="an alternative to compression_wave_velocity")
    density: float = declared(Layer, "density")
    # a typical small-strain damping of soils; the kernel's Layer defaults to none
    shear_damping_ratio: float = declared(Layer, "shear_damping_ratio", default=0.02)
    compression_damping_ratio: float | None = declared(Layer, "compression_damping_ratio")

    @model_validator(mode="after")
    def _compression_speed(self) -> LayerSection:
        if self.compression_wave_velocity is not None and self.poisson_ratio is not None:
            raise InputError("poisson_ratio", self.poisson_ratio,
                             "is given together with compression_wave_velocity: give only one")
        if self.compression_wave_velocity is None and self.poisson_ratio is None:
            raise InputError("compression_wave_velocity", ...,
                             "is required (or give poisson_ratio)", unit="m/s")
        self.to_model()  # the rules between fields (C_p against C_s) are the kernel layer's
        return self

    @property
    def cp(self) -> float:
        """Compression wave speed [m/s], from Cp or from Poisson's ratio."""
        if self.compression_wave_velocity is not None:
            return self.compression_wave_velocity
        return compression_wave_velocity(self.shear_wave_velocity, self.poisson_ratio)

    def to_model(self) -> Layer:
        """The kernel object, :class:`railvib.soil.Layer` (SI, frozen); a missing thickness is
        the halfspace's, infinite."""
        return Layer(thickness=self.thickness if self.thickness is not None else math.inf,
                     shear_wave_velocity=self.shear_wave_velocity,
                     compression_wave_velocity=self.cp, density=self.density,
                     shear_damping_ratio=self.shear_damping_ratio,
                     compression_damping_ratio=self.compression_damping_ratio)


class SoilSection(Section):
    """The soil: a preset name, or layers from the surface down to the halfspace."""

    preset: str | None = text(
        None, max_length=NAME_LENGTH,
        description="name of a soil profile of the built-in library (railvib library)")
    layers: list[LayerSection] = Field(
        min_length=1, description="layers from the surface down; the last one is the halfspace")

    @model_validator(mode="after")
    def _thicknesses(self) -> SoilSection:
        for i, layer in enumerate(self.layers[:-1]):
            if layer.thickness is None:
                raise InputError(f"layers[{i}].thickness", ...,
                                 "is required for every layer above the halfspace", unit="m")
        return self

    def to_model(self):
        """The kernel object, :class:`railvib.soil.SoilProfile` (SI, frozen)."""
        return SoilProfile(tuple(layer.to_model() for layer in self.layers))
