r"""Soil layers and profiles: the validated input of the soil kernels.

A :class:`SoilProfile` is a stack of horizontal :class:`Layer` objects over a halfspace (the last
layer; its thickness is ignored). Each layer is isotropic, linear and viscoelastic with
*hysteretic* (frequency-independent) damping, carried by complex Lamé parameters (railvib's time
dependence is :math:`e^{+i\omega t}`, so damping gives a positive imaginary part):

.. math:: \mu^* = \rho C_s^2 (1 + 2 i \beta_s), \qquad
          (\lambda + 2\mu)^* = \rho C_p^2 (1 + 2 i \beta_p).

Notation
--------
=========  ==========================  ====================================  ========
h          thickness                   layer thickness                       m
C_s        shear_wave_velocity         shear wave velocity                   m/s
C_p        compression_wave_velocity   compression (P) wave velocity         m/s
ρ          density                     mass density                          kg/m^3
β_s        shear_damping_ratio         hysteretic damping ratio, S waves     -
β_p        compression_damping_ratio   hysteretic damping ratio, P waves     -
ν          poisson_ratio               Poisson's ratio                       -
=========  ==========================  ====================================  ========
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any, NamedTuple

import numpy as np

from railvib.conventions import DEPTH
from railvib.errors import InputError
from railvib.quantities import Quantity, check_quantities, quantity

__all__ = ["POISSON_RATIO", "KernelProfile", "Layer", "SoilProfile", "compression_wave_velocity",
           "discretize", "poisson_ratio"]

POISSON_RATIO = Quantity(unit="-", gt=-1.0, lt=0.5, description="Poisson's ratio")
"""Poisson's ratio ν of an isotropic elastic solid: in (-1, 0.5), where both the bulk and the
shear modulus are positive (a stable material). A layer's C_p/C_s must give a ν in this range."""


def poisson_ratio(shear_wave_velocity: float, compression_wave_velocity: float) -> float:
    """Poisson's ratio ν = (r² − 2) / (2 (r² − 1)), r = C_p/C_s [-], of wave speeds [m/s].

    >>> round(poisson_ratio(100.0, 100.0 * 3**0.5), 12)   # C_p = sqrt(3) C_s: ν = 1/4
    0.25
    """
    r2 = (compression_wave_velocity / shear_wave_velocity) ** 2
    return (r2 - 2.0) / (2.0 * (r2 - 1.0))


def compression_wave_velocity(shear_wave_velocity: float, poisson_ratio: float) -> float:
    """C_p = C_s sqrt(2 (1 − ν) / (1 − 2ν)) [m/s], from C_s [m/s] and ν [-] in
    :data:`POISSON_RATIO` (an :class:`~railvib.errors.InputError` naming ``poisson_ratio``
    otherwise).

    >>> round(compression_wave_velocity(100.0, 1 / 3), 9)   # ν = 1/3: C_p = 2 C_s
    200.0
    """
    return shear_wave_velocity * _speed_ratio(POISSON_RATIO.check("poisson_ratio", poisson_ratio))


def _speed_ratio(nu: float) -> float:
    """C_p/C_s of Poisson's ratio ν, also at the bounds of :data:`POISSON_RATIO` (infinite at
    ν = 0.5)."""
    return math.inf if nu == 0.5 else math.sqrt(2.0 * (1.0 - nu) / (1.0 - 2.0 * nu))


@dataclass(frozen=True)
class Layer:
    """One horizontal soil layer (or, last in a profile, the halfspace).

    Each parameter declares its unit, description and limits once, in the field declarations
    below (:mod:`railvib.quantities`); the scenario's ``[[soil.layers]]`` tables take them from
    there.

    Parameters
    ----------
    thickness
        Layer thickness [m] (``math.inf`` is allowed; ignored for the halfspace).
    shear_wave_velocity
        Shear wave velocity C_s [m/s].
    compression_wave_velocity
        Compression wave velocity C_p [m/s]; with C_s it must give a Poisson's ratio that
        :data:`POISSON_RATIO` allows.
    density
        Mass density [kg/m^3].
    shear_damping_ratio
        Hysteretic damping ratio of S waves β_s [-].
    compression_damping_ratio
        Hysteretic damping ratio of P waves β_p [-]; ``None`` means the same as β_s.

    Examples
    --------
    >>> layer = Layer(2.0, 150.0, 300.0, 1800.0, shear_damping_ratio=0.03)
    >>> round(layer.poisson_ratio, 4), layer.compression_damping_ratio
    (0.3333, 0.03)
    """

    thickness: float = quantity(unit="m", gt=0, finite=False, description="layer thickness")
    shear_wave_velocity: float = quantity(unit="m/s", gt=0, description="shear wave speed Cs")
    compression_wave_velocity: float = quantity(
        unit="m/s", gt=0, description="compression wave speed Cp")
    density: float = quantity(unit="kg/m^3", gt=0, description="mass density")
    shear_damping_ratio: float = quantity(
        0.0, unit="-", ge=0, lt=1, description="hysteretic damping ratio of shear waves")
    compression_damping_ratio: float | None = quantity(
        None, unit="-", ge=0, lt=1,
        description="hysteretic damping ratio of compression waves; same as shear when absent")

    def __post_init__(self) -> None:
        check_quantities(self)
        cs, cp = self.shear_wave_velocity, self.compression_wave_velocity
        # ν rises with r = C_p/C_s from -1 at r² = 4/3 to 0.5 as r -> inf: compare the speeds,
        # not ν, which rounds to 0.5 for r > 1e8 and has a pole at r = 1
        lowest, highest = _speed_ratio(POISSON_RATIO.lower), _speed_ratio(POISSON_RATIO.upper)
        if not lowest * cs < cp < highest * cs:
            bound = (f"> {lowest:.4g} x shear_wave_velocity = {lowest * cs:.1f} m/s"
                     if cp <= lowest * cs else
                     f"< {highest:.4g} x shear_wave_velocity = {highest * cs:.1f} m/s")
            raise InputError("compression_wave_velocity", cp,
                             f"must be {bound} (Poisson's ratio {POISSON_RATIO.allowed})",
                             unit="m/s")
        if self.compression_damping_ratio is None:
            object.__setattr__(self, "compression_damping_ratio", self.shear_damping_ratio)

    @property
    def poisson_ratio(self) -> float:
        """Poisson's ratio ν of C_s and C_p [-] (:func:`poisson_ratio`)."""
        return poisson_ratio(self.shear_wave_velocity, self.compression_wave_velocity)

    @property
    def shear_modulus(self) -> float:
        """Elastic shear modulus μ = ρ C_s² [Pa] (real part of the complex modulus)."""
        return self.density * self.shear_wave_velocity**2

    @property
    def complex_shear_modulus(self) -> complex:
        """μ* = ρ C_s² (1 + 2iβ_s) [Pa]."""
        return self.shear_modulus * (1.0 + 2.0j * self.shear_damping_ratio)

    @property
    def complex_p_wave_modulus(self) -> complex:
        """(λ + 2μ)* = ρ C_p² (1 + 2iβ_p) [Pa]."""
        return (self.density * self.compression_wave_velocity**2
                * (1.0 + 2.0j * self.compression_damping_ratio))


@dataclass(frozen=True)
class SoilProfile:
    """Horizontal layers over a halfspace: ``layers[-1]`` is the halfspace.

    Parameters
    ----------
    layers
        The layers from the surface down, at least one; the thickness of the last is ignored.
    """

    layers: tuple[Layer, ...]

    def __post_init__(self) -> None:
        layers = tuple(self.layers) if isinstance(self.layers, Iterable) else None
        if not layers:
            raise InputError("layers", self.layers, "a non-empty sequence of Layer")
        for i, layer in enumerate(layers):
            if not isinstance(layer, Layer):
                raise InputError(f"layers[{i}]", layer, "a Layer")
            if i < len(layers) - 1 and not math.isfinite(layer.thickness):
                raise InputError(f"layers[{i}].thickness", layer.thickness,
                                 "finite (only the last layer, the halfspace, is unbounded)",
                                 unit="m")
        object.__setattr__(self, "layers", layers)

    @classmethod
    def from_values(cls, values: Sequence[Mapping[str, Any]]) -> SoilProfile:
        """Profile from raw values, one mapping of :class:`Layer` arguments per layer.

        The thickness of the last layer (the halfspace) may be left out. An error names the
        layer: ``layers[1].density = -5 [kg/m^3]: must be > 0 and finite``.
        """
        if isinstance(values, Mapping | str) or not isinstance(values, Sequence) or not values:
            raise InputError("layers", values, "a non-empty list of layer tables")
        names = [f.name for f in fields(Layer)]
        layers = []
        for i, raw in enumerate(values):
            if not isinstance(raw, Mapping):
                raise InputError(f"layers[{i}]", raw, "a table of layer properties")
            unknown = sorted(set(raw) - set(names))
            if unknown:
                raise InputError(f"layers[{i}].{unknown[0]}", raw[unknown[0]],
                                 "is not a layer property; allowed: " + ", ".join(names))
            args = dict(raw)
            if i == len(values) - 1:
                args.setdefault("thickness", math.inf)
            missing = [n for n in names[:4] if n not in args]
            if missing:
                raise InputError(f"layers[{i}].{missing[0]}", None, "is required")
            try:
                layers.append(Layer(**args))
            except InputError as error:
                raise InputError(f"layers[{i}].{error.field}", error.value, error.allowed,
                                 unit=error.unit) from None
        return cls(tuple(layers))

    @classmethod
    def homogeneous(cls, shear_wave_velocity: float, compression_wave_velocity: float,
                    density: float, shear_damping_ratio: float = 0.0,
                    compression_damping_ratio: float | None = None) -> SoilProfile:
        """A homogeneous halfspace (one layer of infinite thickness)."""
        return cls((Layer(math.inf, shear_wave_velocity, compression_wave_velocity, density,
                          shear_damping_ratio, compression_damping_ratio),))

    @property
    def interface_depths(self) -> np.ndarray:
        """Depths of the layer tops [m], shape (n_layer,); 0 first, the halfspace top last."""
        return np.concatenate(([0.0], np.cumsum([l.thickness for l in self.layers[:-1]])))

    def undamped(self) -> SoilProfile:
        """The same profile with every damping ratio set to zero."""
        return SoilProfile(tuple(Layer(l.thickness, l.shear_wave_velocity,
                                       l.compression_wave_velocity, l.density)
                                 for l in self.layers))


class KernelProfile(NamedTuple):
    """Plain arrays for the compiled kernels (sub-layered so that every depth is a node).

    ``thickness`` has shape (n_node - 1,) [m]; the other arrays have shape (n_node,): node ``i``
    is the top of sub-layer ``i`` and the last node is the top of the halfspace.
    """

    thickness: np.ndarray         # h [m]
    shear_modulus: np.ndarray     # μ* [Pa], complex
    p_slowness2: np.ndarray       # 1/C_p*² [s²/m²], complex
    s_slowness2: np.ndarray       # 1/C_s*² [s²/m²], complex
    density: np.ndarray           # ρ [kg/m^3]
    depth_nodes: tuple[int, ...]  # node index of each requested depth


def discretize(soil: SoilProfile, depths: Sequence[float] = (),
               *, names: Sequence[str] | None = None) -> KernelProfile:
    """Kernel arrays of `soil`, with an interface added at each of `depths` [m].

    A depth inside a layer splits it into two identical sub-layers (the response is unchanged);
    a depth below the halfspace top adds a layer of halfspace material above it. `names` are the
    argument names used in error messages (default ``depths[i]``).
    """
    names = list(names) if names is not None else [f"depths[{i}]" for i in range(len(depths))]
    wanted = []
    for name, depth in zip(names, depths, strict=True):
        wanted.append(DEPTH.check(name, depth))
    tops = soil.interface_depths
    scale = max(1.0, float(tops[-1]), *wanted) if wanted else max(1.0, float(tops[-1]))
    tolerance = 1e-12 * scale
    nodes = list(tops)
    for value in wanted:
        if min(abs(value - z) for z in nodes) > tolerance:
            nodes.append(value)
    nodes = np.array(sorted(nodes))
    # material of each node's sub-layer: the layer whose top is at or above the node
    i_layer = np.searchsorted(tops, nodes + tolerance, side="right") - 1
    layers = soil.layers
    mu = np.array([layers[i].complex_shear_modulus for i in i_layer])
    rho = np.array([layers[i].density for i in i_layer])
    m_p = np.array([layers[i].complex_p_wave_modulus for i in i_layer])
    index = tuple(int(np.argmin(np.abs(nodes - value))) for value in wanted)
    return KernelProfile(thickness=np.diff(nodes), shear_modulus=mu, p_slowness2=rho / m_p,
                         s_slowness2=rho / mu, density=rho, depth_nodes=index)
