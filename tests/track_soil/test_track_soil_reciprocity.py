"""Reciprocity (Maxwell–Betti) of the radiated field of the 2.5D model (derivation in the
test's docstring)."""

from __future__ import annotations

import numpy as np
import pytest

from _shared import BRUSSELS, TRAM
from railvib.soil.green import green_wavenumber
from railvib.track_soil import mobility as mobility_module
from railvib.track_soil import radiation

N_ELEMENT = 12
RECEIVERS = np.array([[3.0, 0.0, 1.5], [-2.0, 0.0, 2.0], [0.3, 0.0, 1.0]])   # (x, y, z)


def _reciprocal(frequency, ky, receiver, centres, width):
    """The reciprocal side for every element and component, shape (n_e, 3)."""
    x_b, z_b = receiver[0], receiver[2]
    k_max, step = 60.0 / z_b, 2e-3
    kx = np.arange(-k_max, k_max + step / 2, step)
    k_r = np.hypot(kx, ky)
    green = green_wavenumber(BRUSSELS, k_r, frequency, source_depth=z_b, receiver_depth=0.0)
    # G̃_zc at (k_x, -k_y): x, y, z components of the vertical motion per horizontal or
    # vertical load at depth
    g = np.stack([kx / k_r * green.zr, -ky / k_r * green.zr, green.zz])          # (3, n_k)
    element = width * np.sinc(kx * width / (2 * np.pi)) * np.exp(
        -1j * np.outer(centres, kx))                                             # N̂_j*, (n_e, n_k)
    return (element * np.exp(1j * kx * x_b)) @ g.T * step / (2 * np.pi)


# n_element 12 and 10: six and five elements in each half, which the kernel's load transform
# (four elements per pass) finishes with a partial pass
@pytest.mark.parametrize(("frequency", "ky", "n_element"),
                         [(12.0, 0.3, N_ELEMENT), (60.0, 1.1, N_ELEMENT), (60.0, 1.1, 10)])
def test_radiated_field_is_reciprocal_to_a_load_at_the_receiver(frequency, ky, n_element):
    r"""The displacement at a buried receiver per unit traction on one interface element
    equals the work of that element's traction in the reciprocal problem, a unit load at the
    receiver.

    Statement and derivation
    ------------------------
    Fix ω and k_y. State 1: a uniform unit vertical traction on interface element j,
    :math:`|x - x_j| < Δ/2` at z = 0, varying as :math:`e^{-ik_y y}` along the track. State 2: a
    unit line load at a buried receiver B = (x_B, z_B) in direction c (x, y or z), varying as
    :math:`e^{+ik_y y}`. Betti's theorem for the two states (the products of their y-dependences
    are constant, so the y integral of the work terms factors out of both sides) gives

    .. math:: u_c^{(1)}(B) = \int_{x_j-Δ/2}^{x_j+Δ/2} u_z^{(2)}(x, 0)\, dx ,

    the displacement at B of the radiation problem (what
    :func:`railvib.track_soil.radiation.radiated_field` computes, with its k_x grid, Filon
    weights, symmetric/antisymmetric load transform and Green's-function tables at depth; its
    tail terms beyond K are negligible here, e^{-K z_B} < e^{-20}) equals the work of the
    element's traction in the reciprocal problem, a load at depth. Writing the reciprocal side in
    the wavenumber domain, with the element transform :math:`\int_{el} e^{-ik_x x} dx =
    \hat N_j^*(k_x) = Δ\,\mathrm{sinc}(k_xΔ/2)\, e^{-ik_x x_j}`,

    .. math:: \int_{el} u_z^{(2)} dx = \frac{1}{2\pi}\int \tilde G_{zc}^{(z_B \to 0)}(k_x, -k_y)\,
              \hat N_j^*(k_x)\, e^{+ik_x x_B}\, dk_x ,

    with :math:`\tilde G_{zz} = G_{zz}(k_r)`, :math:`\tilde G_{zx} = (k_x/k_r) G_{zr}`,
    :math:`\tilde G_{zy} = (k_y/k_r) G_{zr}` of the soil module for a *source at depth z_B* and a
    receiver at the surface (the soil's own reciprocity, :math:`G_{zz}^{0\to z} =
    G_{zz}^{z\to 0}` and :math:`G_{rz}^{0\to z} = -G_{zr}^{z \to 0}`, turns it into the radiation
    integral after k_x → −k_x). The reference integral is a dense trapezoid sum on the whole real
    line, independent of the model's quadrature: for a buried receiver the integrand decays as
    :math:`e^{-|k| z_B}`, and for an analytic integrand the trapezoid error is
    :math:`e^{-2\pi \delta / h}` with δ the distance of the nearest (damped) pole from the real
    axis (δ ≈ β k_R ≈ 0.05 rad/m here, h = 2e-3 rad/m: negligible).
    """
    integrand, *_ = mobility_module.coupled_integrand(TRAM, BRUSSELS, np.array([frequency]),
                                                      RECEIVERS, "both_rails", n_element)
    # state 1 for each element: unit traction on element j (an asymmetric load, so both the
    # symmetric and the antisymmetric halves of the load transform are used)
    tractions = np.eye(n_element, dtype=complex)[None]                       # (1, n_e, n_e)
    direct = radiation.radiated_field(integrand.table, integrand.receiver_grid,
                                      integrand.receiver_tables, np.array([0]),
                                      np.full((1, n_element), ky), tractions)[0]  # (n_e, r, 3)
    centres = integrand.receiver_grid.centres
    width = 2 * 0.5 * TRAM.footprint_width / n_element
    for i, receiver in enumerate(RECEIVERS):
        reference = _reciprocal(frequency, ky, receiver, centres, width)
        scale = np.abs(reference).max(axis=0)                                  # per component
        # 1e-5: for a buried receiver e^{-k z} ends the k_x integral well inside the model's
        # grid, so its error is far below the 1e-3 claimed in general (observed 3e-7); the
        # reference's own error is smaller still (module docstring)
        np.testing.assert_array_less(np.abs(direct[:, i] - reference) / scale, 1e-5)
