"""Wavenumber-domain transfer mobilities: the inverse transform along the track gives back the
space-domain mobilities and the track receptance, the parity of each component, the rail's
large-k limit, and the labelled, cached dataset."""

from __future__ import annotations

import numpy as np
import pytest

from _shared import TRAM
from railvib.errors import InputError
from railvib.propagation.symmetry import full_wavenumber_grid
from railvib.soil.layers import SoilProfile
from railvib.soil.rayleigh import halfspace_rayleigh_velocity
from railvib.track_soil import mobility as mobility_module
from railvib.track_soil import (
    track_receptance,
    transfer_mobility,
    transfer_mobility_wavenumber,
)

DAMPING = 0.05
SOIL = SoilProfile.homogeneous(200.0, 400.0, 1900.0, DAMPING)
FREQUENCY = np.array([30.0, 80.0])
RECEIVERS_XZ = np.array([[4.0, 0.0], [8.0, 1.0]])
K_STEP, K_MAX = 0.02, 12.0
WAVENUMBER = np.arange(0.0, K_MAX + 0.5 * K_STEP, K_STEP)
N_ELEMENT = 24


@pytest.fixture(scope="module")
def spectrum():
    return transfer_mobility_wavenumber(TRAM, SOIL, FREQUENCY, RECEIVERS_XZ, WAVENUMBER,
                                        n_element=N_ELEMENT)


def _trapezoid_weights(k):
    w = np.full(k.size, K_STEP)
    w[[0, -1]] = 0.5 * K_STEP
    return w


def test_inverse_transform_gives_the_space_domain_mobility(spectrum):
    """v(y) = (1/2π) ∫ M̃(k) e^{-iky} dk by the trapezoid rule on the mirrored grid. By Poisson's
    summation formula the rule is exact for the problem made periodic along the track with
    period L = 2π/Δk = 314 m, so its error is (i) the image sources at ±L: the Rayleigh wave
    decays as e^{-Im k_R* L} ≈ e^{-β k_R L} = e^{-16} (30 Hz; β = 0.05) ≈ 1e-7 relative, and
    (ii) the truncation at k_max = 12 rad/m, where |M̃| is below 1e-7 of its peak (checked
    below); the reference integral is adaptive to 1e-7."""
    m = spectrum["mobility_wavenumber"].values
    assert spectrum["mobility_wavenumber"].dims == ("receiver", "component", "wavenumber",
                                                    "frequency")
    peak = np.abs(m).max(axis=(1, 2))
    assert np.all(np.abs(m[:, :, -1]).max(axis=1) < 1e-7 * peak)       # truncation (ii)
    full, k = full_wavenumber_grid(m, WAVENUMBER)
    along = np.array([0.0, 3.0, 6.0])
    kernel = np.exp(-1j * np.outer(along, k)) * _trapezoid_weights(k) / (2 * np.pi)
    inverse = np.einsum("rckf,yk->rycf", full, kernel)
    receivers = np.array([[x, y, z] for x, z in RECEIVERS_XZ for y in along])
    reference = transfer_mobility(TRAM, SOIL, FREQUENCY, receivers, n_element=N_ELEMENT,
                                  tolerance=1e-7).reshape(inverse.shape)
    scale = np.abs(reference).max(axis=2, keepdims=True)
    # 1e-5: the aliasing (i) and truncation (ii) are ~1e-7, the reference 1e-7 (observed 7e-7)
    np.testing.assert_array_less(np.abs(inverse - reference) / scale, 1e-5)
    # a coarser step halves L: the images at L = 157 m give e^{-β k_R L} ≈ 4e-4 at 30 Hz, as
    # observed: the error above is the aliasing the theory predicts, not a chance agreement
    k_r = 2 * np.pi * FREQUENCY[0] / float(halfspace_rayleigh_velocity(200.0, 400.0))
    coarse = full[:, :, ::2, :1]
    k2 = k[::2]
    w2 = np.full(k2.size, 2 * K_STEP)
    w2[[0, -1]] = K_STEP
    kernel2 = np.exp(-1j * np.outer(along, k2)) * w2 / (2 * np.pi)
    error = np.abs(np.einsum("rckf,yk->rycf", coarse, kernel2) - reference[..., :1])
    predicted = np.exp(-DAMPING * k_r * np.pi / K_STEP)
    # within a factor 5 of the prediction: spreading and the source's extent alter the images
    assert predicted / 5 < np.max(error / scale[..., :1]) < 5 * predicted


def test_rail_transform_integrates_to_the_transfer_receptances(spectrum):
    """u_rail(y) = (1/π) ∫_0^∞ ũ_rail cos(k y) dk on the soil, y = d and 2d: the trapezoid sum
    of the spectrum plus the tail (1/π) ∫_{k_max}^∞ cos(k y) dk / (EI(1 + iη) k⁴), by QAWF."""
    from scipy.integrate import quad

    rail = spectrum["track_receptance_wavenumber"].values
    bending = TRAM.rail_bending_stiffness * (1 + 1j * TRAM.rail_loss_factor)
    y = np.array([TRAM.sleeper_spacing, 2 * TRAM.sleeper_spacing])
    weights = _trapezoid_weights(WAVENUMBER)           # on [0, k_max]
    inverse = np.stack([
        2 * (rail * (weights * np.cos(WAVENUMBER * position))[:, None]).sum(axis=0)
        / (2 * np.pi)
        + quad(lambda k: k**-4, K_MAX, np.inf, weight="cos", wvar=position,
               epsabs=1e-16, epsrel=1e-10)[0] / (np.pi * bending)
        for position in y])
    reference = track_receptance(TRAM, SOIL, FREQUENCY, n_element=N_ELEMENT, tolerance=1e-8,
                                 positions=y)
    # 1e-5 of the driving point (the transfer receptance at 2d is a few tenths of it): the tail
    # is 9e-4 of the driving point, its first correction 2e-3 of the tail (as for y = 0 below)
    scale = np.abs(track_receptance(TRAM, SOIL, FREQUENCY, n_element=N_ELEMENT, tolerance=1e-8))
    np.testing.assert_array_less(np.abs(inverse - reference) / scale, 1e-5)
    assert np.all(np.abs(reference[1]) < 0.7 * scale)     # a transfer value, not the driving one


def test_rail_transform_integrates_to_the_track_receptance(spectrum):
    """u_rail(0) = (1/2π) ∫ ũ_rail dk: the trapezoid sum on [−k_max, k_max] plus the closed-
    form tail 2 (1/2π) ∫_{k_max}^∞ dk / (EI(1 + iη) k⁴) = 1/(3π EI (1 + iη) k_max³) (the rail
    alone at large k: the track's other terms are k̄_p/(EI k⁴) ≈ 2e-3 smaller there)."""
    rail = spectrum["track_receptance_wavenumber"].values
    assert spectrum["track_receptance_wavenumber"].attrs["units"] == "m^2/N"
    full = np.concatenate([rail[:0:-1], rail])
    k = np.concatenate([-WAVENUMBER[:0:-1], WAVENUMBER])
    bending = TRAM.rail_bending_stiffness * (1 + 1j * TRAM.rail_loss_factor)
    tail = 1 / (3 * np.pi * bending * K_MAX**3)
    inverse = (full * _trapezoid_weights(k)[:, None]).sum(axis=0) / (2 * np.pi) + tail
    reference = track_receptance(TRAM, SOIL, FREQUENCY, n_element=N_ELEMENT, tolerance=1e-8)
    # 5e-6: the tail is 9e-4 of the receptance and its first correction 2e-3 of the tail
    # (observed 2e-7); without the tail the error would be 9e-4
    np.testing.assert_allclose(inverse, reference, rtol=5e-6, atol=0)
    # the large-k limit itself: ũ_rail (D_r + k̄_p) → 1 with D_r = EI(1+iη)k⁴ − m ω²
    omega = 2 * np.pi * FREQUENCY
    d_r = bending * K_MAX**4 - TRAM.rail_mass_per_length * omega**2
    product = rail[-1] * (d_r + TRAM.pad_stiffness_per_length)
    # k̄_p²/(q D_r) with q ≥ k̄_p: at most k̄_p/|D_r| = 2e-3
    np.testing.assert_allclose(product, 1.0, rtol=TRAM.pad_stiffness_per_length / abs(d_r[0]))


def test_x_and_z_are_even_in_k_and_y_is_odd():
    """The track and a vertical load at y = 0 are their own mirror images under y → −y: u_x,
    u_z even in y and u_y odd, hence the same parities of ũ in k (an odd function's transform
    vanishes at k = 0). The coupled model is evaluated directly at ±k."""
    receivers = np.array([[4.0, 0.0, 0.5], [-3.0, 0.0, 0.0]])
    integrand, *_ = mobility_module.coupled_integrand(TRAM, SOIL, FREQUENCY[:1], receivers,
                                                      "one_rail", N_ELEMENT)
    k = np.array([0.0, 0.3, 1.1, 4.0])
    i_freq = np.zeros(2 * k.size, dtype=int)
    values = integrand.transform(i_freq, np.concatenate([k, -k]))
    plus = values[: k.size, 1:].reshape(k.size, 2, 3)
    minus = values[k.size:, 1:].reshape(k.size, 2, 3)
    scale = np.abs(plus).max(axis=0)
    # 1e-12 of each component's scale: a mirror symmetry of the discrete model, round-off only
    even = np.abs(minus[..., [0, 2]] - plus[..., [0, 2]]) / scale[:, [0, 2]]
    odd = np.abs(minus[..., 1] + plus[..., 1]) / scale[:, 1]
    assert even.max() <= 1e-12 and odd.max() <= 1e-12
    assert np.all(np.abs(plus[1:3, :, 1]) > 1e-3 * scale[:, 1])         # y is not just zero
    assert np.all(plus[0, :, 1] == 0)


def test_dataset_labels():
    k = np.linspace(0.0, 2.0, 5)
    first = transfer_mobility_wavenumber(TRAM, SOIL, [20.0], [[3.0, 0.0]], k, n_element=8)
    assert first["mobility_wavenumber"].shape == (1, 3, 5, 1)
    assert list(first["component"].values) == ["x", "y", "z"]
    for name in [*first.data_vars, *first.coords]:
        assert first[name].attrs["units"] and first[name].attrs["long_name"]
    assert first["mobility_wavenumber"].attrs["units"] == "m^2/(N s)"


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"wavenumber": [0.1, 0.2, 0.3]}, "wavenumber[0] = 0.1 [rad/m]: must be = 0"),
    ({"wavenumber": [0.0, 0.1, 0.3]}, "wavenumber = 'a non-uniform grid' [rad/m]: must be"),
    ({"receivers": [[3.0, 0.0, 0.0]]}, "receivers = (1, 3) [m]: must be an array of shape (n_receiver, 2)"),
    ({"receivers": [[1.0, 0.0]]}, "receivers x = 1 [m]: must be at least 0.1 m outside"),
    ({"frequency": [-1.0]}, "frequency = -1 [Hz]: must be > 0"),
])
def test_bad_inputs_give_one_line_errors(kwargs, message):
    args = {"frequency": [10.0], "receivers": [[3.0, 0.0]], "wavenumber": [0.0, 0.5]}
    args.update(kwargs)
    with pytest.raises(InputError) as error:
        transfer_mobility_wavenumber(TRAM, SOIL, args["frequency"], args["receivers"],
                                     args["wavenumber"])
    assert str(error.value).startswith(message)
