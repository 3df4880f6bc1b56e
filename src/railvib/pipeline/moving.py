r"""The moving-source steps of the pipeline: wavenumber-domain mobilities and their combination.

With ``analysis.source_model = "moving"`` every wheel force travels with the vehicle
(:mod:`railvib.propagation.moving_source` has the derivation): the receiver velocity needs the
transform along the track of the transfer mobility, :math:`\tilde M(x_r, k_y, z_r, \omega)`, on a
uniform k_y grid, from :func:`railvib.track_soil.transfer_mobility_wavenumber`.

The grid
--------
* Spacing :math:`\Delta k = 2\pi / L`, with L = ``analysis.moving_period_length``: the discrete
  problem is periodic along the track with period L (images of the vehicle every L), so L must
  exceed the distance over which a wheel's response matters. A Rayleigh wave at f decays as
  :math:`e^{-\beta\omega r / C_R}`: with L = 200 m and C_R ≈ 140 m/s an image is at 17 % of
  the direct wave at 10 Hz for β = 0.02 (3 % for β = 0.04) and below 0.1 % at 40 Hz, before
  geometric spreading. Measured on the default case (the fixed-source mobility rebuilt from the
  grid against the direct k_y integral): at 2 m, 2.4 % at 5 Hz, 1.3 % at 10 Hz, 2e-3 at 20 Hz,
  below 1e-5 above 80 Hz; at 8 m, 13 % at 5 Hz and 5 % at 10 Hz.
  The combination's sum runs on wavenumbers at most Δk apart (its FFT period is at least L/v,
  rounded up to a fast length) and interpolates M̃ linearly between the grid's nodes.
* Extent: :math:`k \le k_{cut}(f) = 1.5\,\omega / C_{s,min} + 12 / c`, with c the clearance of
  the nearest receiver from the footprint
  (:func:`railvib.track_soil.sections.receiver_clearance`):
  beyond the slowest shear wave the field is evanescent and decays as :math:`e^{-k c}`, so 12/c
  leaves a factor below 1e-5. Above :math:`k_{cut}` M̃ is zero. The frequencies are split into a
  few bands, each computed up to the cut of its highest frequency.
* Frequencies: those of the fixed-source mobilities (``MOBILITY_FREQUENCY_STEP``).

Cost: about :math:`n_f \bar n_k` coupled track/soil solves (about 80,000 for the default case with
L = 200 m), cached on disk like the fixed-source mobilities.

Notation
--------
=====  ======================  ================================================  =====
L      moving_period_length    period of the wavenumber grid along the track      m
Δk     wavenumber_step         2π / L                                             rad/m
M̃      mobility_wavenumber     iω ũ per unit rail force, per receiver/component   m²/(N s)
=====  ======================  ================================================  =====
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

__all__ = ["MOBILITY_BANDS", "moving_source_velocity", "wavenumber_mobilities"]

MOBILITY_BANDS = 6
"""Frequency bands of the wavenumber grid, each with its own wavenumber cut."""
EVANESCENT_DECAY = 12.0
"""k c above which the evanescent field is below e^-12 of its value at the footprint edge."""
SHEAR_MARGIN = 1.5
"""Wavenumbers up to this factor above the slowest shear wave's."""


def wavenumber_cut(frequency, *, slowest_shear_speed: float, clearance: float) -> np.ndarray:
    """k_cut(f) [rad/m] (module docstring) for frequencies `frequency` [Hz]."""
    omega = 2.0 * np.pi * np.asarray(frequency, dtype=float)
    return SHEAR_MARGIN * omega / slowest_shear_speed + EVANESCENT_DECAY / clearance


def wavenumber_mobilities(track, soil, frequency, receivers, *, period_length: float,
                          load: str = "both_rails") -> xr.Dataset:
    """M̃ on the uniform grid k = 0, Δk, ... for every receiver's (x, z) [m] (`receivers`, shape
    (n_receiver, 2)), zero above k_cut(f), at `frequency` [Hz]; Δk = 2π / `period_length`;
    `load` is the load case (a unit force on each rail, ``"both_rails"``, or on the rail at
    x = +gauge/2, ``"one_rail"``).

    Returns a Dataset with ``mobility_wavenumber`` (receiver, component, wavenumber,
    frequency) [m²/(N s)], coordinates ``wavenumber`` [rad/m] and ``frequency`` [Hz], and the
    attribute ``moving_period_length`` [m].
    """
    from railvib.track_soil import transfer_mobility_wavenumber
    from railvib.track_soil.sections import receiver_clearance

    frequency = np.asarray(frequency, dtype=float)
    receivers = np.asarray(receivers, dtype=float)  # (x, z): the grid is along y
    points = np.column_stack([receivers[:, 0], np.zeros(len(receivers)), receivers[:, 1]])
    clearance = float(receiver_clearance(points, 0.5 * track.footprint_width).min())
    slowest = min(layer.shear_wave_velocity for layer in soil.layers)
    period = period_length
    step = 2.0 * np.pi / period
    cut = wavenumber_cut(frequency, slowest_shear_speed=slowest, clearance=clearance)
    n_k = math.floor(cut.max() / step) + 1
    wavenumber = step * np.arange(n_k)
    table = np.zeros((len(receivers), 3, n_k, frequency.size), dtype=complex)
    for band in np.array_split(np.arange(frequency.size), min(MOBILITY_BANDS, frequency.size)):
        n_band = math.floor(cut[band].max() / step) + 1
        part = transfer_mobility_wavenumber(track, soil, frequency[band], receivers,
                                            wavenumber[:n_band], load=load)
        table[:, :, :n_band, band] = part["mobility_wavenumber"].values
    return xr.Dataset(
        {"mobility_wavenumber": (("receiver", "component", "wavenumber", "frequency"), table,
                                 {"units": "m2/(N s)", "long_name": "transfer mobility in the "
                                  "wavenumber domain along the track"})},
        coords={"wavenumber": ("wavenumber", wavenumber,
                               {"units": "rad/m", "long_name": "wavenumber along the track"}),
                "frequency": ("frequency", frequency, {"units": "Hz", "long_name": "frequency"})},
        attrs={"accuracy_note": part.attrs["accuracy_note"], "load": load,
               "moving_period_length": float(period), "wavenumber_step": step})


def moving_source_velocity(scenario, forces: xr.Dataset, force_parts: dict, output_step: float,
                           mobilities: dict):
    """Receiver velocities [m/s] of the moving source, (n_receiver, 3, n_time_out) each:
    ``(quasi_static, dynamic)``, either None when ``analysis.contributions`` leaves it out.

    `force_parts` are the dynamic wheel forces by load case, sampled every `output_step` [s]
    (:func:`railvib.pipeline.rails.force_parts`), `mobilities` the (k_y, f) mobilities by load
    case (:func:`wavenumber_mobilities`); each part moves over its load case's mobility, the
    static axle loads over the symmetric one (both rails)."""
    from railvib.propagation import full_wavenumber_grid, receiver_velocity_moving

    analysis = scenario.analysis
    want_static = "quasi_static" in analysis.contributions
    want_dynamic = "dynamic" in analysis.contributions
    zero = np.zeros_like(next(iter(force_parts.values())))
    calls = {load: [part, None] for load, part in force_parts.items()} if want_dynamic else {}
    if want_static:
        calls.setdefault("both_rails", [zero, None])[1] = forces["static_wheel_load"].values
    quasi_static = dynamic = None
    for load, (force, static_load) in calls.items():
        table = mobilities[load]
        full, wavenumber = full_wavenumber_grid(table["mobility_wavenumber"].values,
                                                table["wavenumber"].values)
        result = receiver_velocity_moving(
            force, output_step, full, wavenumber, table["frequency"].values,
            speed=analysis.speed, wheel_position=forces["wheel_position"].values[:, 0],
            receiver_position=[r.y for r in scenario.receivers], static_load=static_load,
            period_length=float(table.attrs["moving_period_length"]))
        if static_load is not None:
            quasi_static = result.quasi_static
        if want_dynamic:
            dynamic = result.dynamic if dynamic is None else dynamic + result.dynamic
    return quasi_static, dynamic
