r"""Transfer mobilities in the wavenumber domain along the track, for the moving source.

The moving-source combination (:mod:`railvib.propagation.moving_source`) needs the transform
along the track of the receiver velocity per unit force on the rails at y = 0,

.. math:: \tilde M_c(x_r, z_r, k_y, \omega) = i\omega\, \tilde u_c(x_r, k_y, z_r, \omega),
          \qquad \tilde u(k_y) = \int u(y)\, e^{+ik_y y}\, dy ,

on a uniform grid of k_y ≥ 0 (the negative half follows from the parity of each component,
:func:`railvib.propagation.symmetry.full_wavenumber_grid`). These are the values that the
coupled model computes per (k_y, ω) before the inverse transform of
:func:`~railvib.track_soil.transfer_mobility`
(:meth:`railvib.track_soil.coupled.CoupledIntegrand.transform`), so both use the same
interface mesh, k_x grids and Green's-function tables, and

.. math:: \hat v_c(x_r, y_r, z_r, \omega) = \frac{1}{2\pi}\int \tilde M_c\,
          e^{-ik_y y_r}\, dk_y .

The (k_y, ω) pairs are evaluated in blocks of at most
:data:`~railvib.track_soil.coupled.CHUNK_ELEMENTS` (pair, k_x node) values, so the memory is
bounded whatever the grid; the only Python loops are over interface meshes and blocks.

Notation
--------
=====  ===================  ================================================  ==========
M̃      mobility_wavenumber  iω ũ at a receiver per unit force on the rails    m²/(N s)
ũ_r    -                    transform of the loaded rail's displacement       m²/N
k_y    wavenumber           wavenumber along the track, uniform from 0        rad/m
f      frequency            frequency                                         Hz
x_r    receivers[:, 0]      receiver abscissa from the track centre line      m
z_r    receivers[:, 1]      receiver depth (z down)                           m
=====  ===================  ================================================  ==========
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from railvib.conventions import COMPONENTS
from railvib.errors import InputError
from railvib.track_soil import mobility as mob

__all__ = ["transfer_mobility_wavenumber"]


def _check_wavenumber(wavenumber) -> np.ndarray:
    k = np.asarray(wavenumber, dtype=float)
    if k.ndim != 1 or k.size < 2 or not np.all(np.isfinite(k)):
        raise InputError("wavenumber", np.shape(wavenumber), "at least 2 finite values in 1-D",
                         unit="rad/m")
    step = (k[-1] - k[0]) / (k.size - 1)
    if step <= 0 or np.max(np.abs(np.diff(k) - step)) > 1e-6 * step:
        raise InputError("wavenumber", "a non-uniform grid", "a uniform, increasing grid",
                         unit="rad/m")
    if abs(k[0]) > 1e-9 * step:
        raise InputError("wavenumber[0]", float(k[0]), "= 0 (the grid starts at 0)",
                         unit="rad/m")
    k = k.copy()
    k[0] = 0.0
    return k


def _check_receivers_xz(receivers, half_width) -> np.ndarray:
    r = np.asarray(receivers, dtype=float)
    if r.ndim == 1 and r.size == 2:
        r = r[None, :]
    if r.ndim != 2 or r.shape[1] != 2 or r.shape[0] == 0:
        raise InputError("receivers", np.shape(receivers), "an array of shape (n_receiver, 2): "
                         "x, z", unit="m")
    xyz = np.stack([r[:, 0], np.zeros(r.shape[0]), r[:, 1]], axis=1)
    return mob._check_receivers(xyz, half_width)


def _wavenumber_transform(track, soil, frequency, receivers, wavenumber, load, n_element):
    """ũ at every (k_y, f): rail (n_k, n_f) and receivers (n_receiver, 3, n_k, n_f) [m²/N],
    and the interface elements per frequency (n_f,)."""
    counts = mob.element_counts(track, soil, frequency, n_element)
    n_k, n_f, n_rec = wavenumber.size, frequency.size, receivers.shape[0]
    rail = np.empty((n_k, n_f), dtype=complex)
    field = np.empty((n_rec, 3, n_k, n_f), dtype=complex)
    for n_e in np.unique(counts):  # a few meshes
        part = np.flatnonzero(counts == n_e)
        integrand, _, _, _ = mob.coupled_integrand(track, soil, frequency[part], receivers,
                                                   load, int(n_e))
        i_freq = np.repeat(np.arange(part.size), n_k)
        ky = np.tile(wavenumber, part.size)
        values = integrand.transform(i_freq, ky).reshape(part.size, n_k, 1 + 3 * n_rec)
        rail[:, part] = values[..., 0].T
        field[..., part] = values[..., 1:].reshape(part.size, n_k, n_rec, 3).transpose(2, 3, 1, 0)
    return rail, field, counts


def transfer_mobility_wavenumber(track, soil, frequency, receivers, wavenumber, *,
                                 load: str = "both_rails", n_element: int | None = None
                                 ) -> xr.Dataset:
    """Transfer mobilities in the wavenumber domain along the track (module docstring).

    Parameters
    ----------
    track
        A :class:`~railvib.track_soil.BallastedTrack`, :class:`~railvib.track_soil.SlabTrack`
        or :class:`~railvib.track_soil.FloatingSlabTrack`.
    soil
        The :class:`railvib.soil.SoilProfile` (damping ratios >= 0.005).
    frequency
        Frequencies [Hz], shape (n_frequency,), > 0.
    receivers
        Shape (n_receiver, 2): x from the track centre line and depth z >= 0 [m]; at least
        0.1 m outside the footprint or below the surface (as for
        :func:`~railvib.track_soil.transfer_mobility`).
    wavenumber
        k_y [rad/m], shape (n_wavenumber,), uniform and increasing from 0.
    load
        "both_rails" (a unit force on each rail), "one_rail" (on the rail at x = +gauge/2) or
        "antisymmetric" (+1 on the rail at x = +gauge/2, −1 on the other).
    n_element
        Interface elements (even); default per frequency as for
        :func:`~railvib.track_soil.transfer_mobility`.

    Returns
    -------
    xarray.Dataset
        ``mobility_wavenumber`` (receiver, component, wavenumber, frequency) complex
        [m²/(N s)], components (x, y, z): x and z even in k_y, y odd;
        ``track_receptance_wavenumber`` (wavenumber, frequency) complex [m²/N], the loaded
        rail's ũ per unit force; ``interface_elements`` (frequency); coordinates
        ``receiver_x``, ``receiver_z`` [m], ``wavenumber`` [rad/m], ``frequency`` [Hz];
        attributes ``load``, ``n_element`` (the largest mesh), ``accuracy_note``.

    Examples
    --------
    >>> from railvib.propagation.symmetry import full_wavenumber_grid
    >>> data = transfer_mobility_wavenumber(track, soil, [10.0, 20.0], [[4.0, 0.0]],
    ...                                     np.linspace(0.0, 8.0, 801))    # doctest: +SKIP
    >>> m, k = full_wavenumber_grid(data["mobility_wavenumber"].values,
    ...                             data["wavenumber"].values)            # doctest: +SKIP
    """
    mob._check_track(track)
    mob._check_soil(soil, required=True)
    f = mob._check_frequency(frequency)
    mob._check_options(load, 1e-3, n_element)
    r = _check_receivers_xz(receivers, 0.5 * track.footprint_width)
    k = _check_wavenumber(wavenumber)
    rail, field, counts = _wavenumber_transform(track, soil, f, r, k, load, n_element)
    mobility = 2j * np.pi * f * field
    attrs = mob._attrs
    data = xr.Dataset(
        {"mobility_wavenumber": (("receiver", "component", "wavenumber", "frequency"), mobility,
                                 attrs("m^2/(N s)", "transfer mobility transformed along the "
                                       "track, velocity per unit rail force")),
         "track_receptance_wavenumber": (("wavenumber", "frequency"), rail,
                                         attrs("m^2/N", "loaded rail's displacement "
                                               "transformed along the track, per unit force")),
         "interface_elements": (("frequency",), counts,
                                attrs("1", "boundary elements under the track footprint"))},
        coords={"receiver": ("receiver", np.arange(r.shape[0]), attrs("1", "receiver index")),
                "component": ("component", list(COMPONENTS), attrs("1", "velocity component")),
                "wavenumber": ("wavenumber", k, attrs("rad/m", "wavenumber along the track")),
                "frequency": ("frequency", f, attrs("Hz", "frequency")),
                "receiver_x": ("receiver", r[:, 0], attrs("m", "distance from the track axis")),
                "receiver_z": ("receiver", r[:, 2], attrs("m", "depth"))},
        attrs={"load": load, "n_element": int(counts.max()),
               "accuracy_note": ("k_x grids, Green's-function tables and interface mesh as for "
                                 "transfer_mobility: " + mob.ACCURACY_NOTE.split("; ", 1)[1])})
    return data
