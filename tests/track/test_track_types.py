"""The one-rail track of every section type (ballasted with under-sleeper pads and ballast
mats, slab and embedded, floating slab): its halving, its statics against the exact beam on
discrete supports and the closed-form beams on smeared layers, and its lumped receptance
against the 2.5D cross-section equations (:mod:`railvib.track_soil.track_model`) on a Winkler
base, integrated over k_y."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from track_references import beam_receptance, bending, winkler_receptance

from railvib.scenario import soil_preset, track_preset
from railvib.track import Foundation, OneRailTrack, assemble_track, lumped_receptance
from railvib.track.support import lysmer_foundation, pinned_pinned_frequency
from railvib.track_soil.track_model import track_response
from railvib.validation.checks.references_dynamics import discrete_support_deflection

STIFF = Foundation(mass=300.0, stiffness=2e9, damping=2e6)
"""A stiff, damped Winkler base per support point (a few times the soil's)."""

FREQUENCIES = [0.5, 5.0, 20.0]
"""Hz: below the first track resonances, where smeared and discrete supports differ by their
static ratio."""

BELOW_SLAB_RESONANCE = [0.5, 5.0, 12.0]
"""Hz: below the 20 Hz resonance of the floating slab, near which its waves travel further than
the finite track of the lumped receptance (a tenth of a percent at 20 Hz: not the model's
accuracy but its length)."""


def floating_slab_on_soil():
    """The floating slab preset without its base slab: the mat rests on the soil."""
    return dataclasses.replace(track_preset("floating_slab_tram"), base_slab_bending_stiffness=0.0,
                               base_slab_mass_per_length=0.0, base_slab_width=0.0)


def without_loss(track):
    """`track` with the beam loss factors at 0: the 2.5D model's are hysteretic, the mesh's
    stiffness-proportional, so only the discretisation separates the two."""
    names = [n for n in ("rail_loss_factor", "slab_loss_factor", "base_slab_loss_factor")
             if hasattr(track, n)]
    return dataclasses.replace(track, **dict.fromkeys(names, 0.0))


def winkler_base(omega, d):
    """S_v [N/m^2]: the stiff base smeared per metre of track (both rails)."""
    return (STIFF.stiffness + 1j * omega * STIFF.damping - omega**2 * STIFF.mass) / d


def response_2p5d(track, frequency):
    """The rail receptance of the 2.5D cross-section equations on the Winkler base,
    (1/π) ∫_0^∞ u_r(k_y) dk_y, symmetric load (the one-rail model's)."""
    d = getattr(track, "fastening_spacing", None) or track.sleeper_spacing
    out = []
    for f in frequency:
        w = 2 * np.pi * f
        def matrix(k, w=w):
            u = track_response(track, k, w, soil_vertical=winkler_base(w, d),
                               soil_rocking=1e30).rail_symmetric
            return np.array([[1.0 / u]])
        out.append(beam_receptance(matrix, w, scale=1e-9))
    return np.array(out)


def smeared_chain(one_rail, frequency):
    """The one-rail slab track with every support smeared per metre (d the support spacing),
    solved in k_y and integrated: rail, slab and base slab beams coupled by the pads and the
    resilient layer, on the base."""
    o, d = one_rail, one_rail.support_spacing
    out = []
    for f in frequency:
        w = 2 * np.pi * f
        base = winkler_base(w, d) / 2                        # one rail
        kp = (o.pad_stiffness + 1j * w * o.pad_damping) / d
        def beam(b, k, w=w):
            return bending(b.bending_stiffness, b.mass_per_length, b.loss_factor, k, w)

        def matrix(k, w=w, kp=kp, base=base):
            rail = bending(o.rail_bending_stiffness, o.rail_mass_per_length,
                           o.rail_loss_factor, k, w)
            if o.kind == "slab":
                return np.array([[rail + kp, -kp], [-kp, beam(o.slab, k) + kp + base]])
            kl = (o.resilient_stiffness + 1j * w * o.resilient_damping) / d
            if o.base_slab is None:
                return np.array([[rail + kp, -kp, 0], [-kp, beam(o.slab, k) + kp + kl, -kl],
                                 [0, -kl, kl + base]])
            return np.array([[rail + kp, -kp, 0], [-kp, beam(o.slab, k) + kp + kl, -kl],
                             [0, -kl, beam(o.base_slab, k) + kl + base]])
        out.append(beam_receptance(matrix, w, scale=1e-9))
    return np.array(out)


def discrete_ratio(one_rail, support_stiffness):
    """Static receptance of the rail on discrete supports of `support_stiffness` [N/m] every d
    over a support, to the rail on the same supports smeared (Winkler): the part of a
    difference between discrete and smeared that is the support discretisation itself."""
    d, ei = one_rail.support_spacing, one_rail.rail_bending_stiffness
    exact = discrete_support_deflection([0.0], force=1.0, offset=0.0, bending_stiffness=ei,
                                        spacing=d, support_stiffness=support_stiffness)[0]
    return exact / winkler_receptance(bending_stiffness=ei, dynamic_stiffness=support_stiffness / d).real


def series(*stiffnesses):
    return 1.0 / sum(1.0 / k for k in stiffnesses)


# ---- halving and layout ---------------------------------------------------------------------

def test_zero_optional_fields_give_the_plain_ballasted_track_entry_by_entry():
    track = track_preset("ballasted_tram_54e1")
    one = OneRailTrack.from_track(track)
    assert one == OneRailTrack.from_track(dataclasses.replace(
        track, under_sleeper_pad_stiffness=0.0, ballast_mat_stiffness=0.0))
    foundation = Foundation(mass=400.0, stiffness=3e8, damping=1e6, coupling_stiffness=2e7,
                            coupling_damping=1e4)
    model = assemble_track(one, foundation, y_start=0.0, n_sleeper=5, elements_per_bay=3)
    # rail (w, θ) per node, a sleeper and a foundation mass per support: nothing else
    assert model.n_dof == 2 * (4 * 3 + 1) + 2 * 5
    w, s, f = model.sleeper_dofs[2]
    K, M, C = (a.toarray() for a in (model.stiffness, model.mass, model.damping))
    # the exact sums of the one-rail values (pad as given, sleeper, ballast and foundation
    # halved; two couplings at an inner mass), to the last bit
    assert K[s, s] == track.pad_stiffness + track.ballast_stiffness / 2
    assert K[s, f] == -track.ballast_stiffness / 2 and K[w, s] == -track.pad_stiffness
    assert K[f, f] == track.ballast_stiffness / 2 + foundation.stiffness / 2 + foundation.coupling_stiffness
    assert M[s, s] == track.sleeper_mass / 2 and M[f, f] == foundation.mass / 2
    assert C[f, f] == (track.ballast_damping / 2 + foundation.damping / 2
                       + foundation.coupling_damping)


def test_stiff_under_sleeper_pads_and_mats_give_the_track_without_them():
    """A stiff pad or mat is a rigid joint: the chain is the one without them, with the
    ballast mass split half on the sleeper and half on the foundation mass as the 2.5D model
    has it (the plain chain lumps it all on the foundation mass)."""
    plain = dataclasses.replace(track_preset("ballasted_tram_54e1"), ballast_mass=80.0)
    stiff = dataclasses.replace(plain, under_sleeper_pad_stiffness=1e6 * plain.ballast_stiffness,
                                ballast_mat_stiffness=1e6 * plain.ballast_stiffness
                                / (plain.footprint_width * plain.sleeper_spacing))
    one = OneRailTrack.from_track(plain)
    split = dataclasses.replace(one, sleeper_mass=one.sleeper_mass + one.ballast_mass / 2,
                                ballast_mass=one.ballast_mass / 2)
    frequency = [*FREQUENCIES, 80.0]
    # springs 1e6 times the ballast leave 1e-6 of their compliance in the series chain
    np.testing.assert_allclose(lumped_receptance(stiff, STIFF, frequency),
                               lumped_receptance(split, STIFF, frequency), rtol=1e-5)
    assert not np.allclose(lumped_receptance(one, STIFF, [80.0]),
                           lumped_receptance(split, STIFF, [80.0]), rtol=1e-3, atol=0)


def test_one_rail_share_of_each_type():
    usp = OneRailTrack.from_track(track_preset("ballasted_tram_54e1_usp"))
    assert usp.under_sleeper_pad_stiffness == 30e6 and usp.under_sleeper_pad_damping == 5e3
    mat = track_preset("ballasted_tram_54e1_mat")
    one = OneRailTrack.from_track(mat)
    # N/m^3 x footprint 2.7 m x bay 0.75 m / 2 rails
    assert one.ballast_mat_stiffness == pytest.approx(2e7 * 2.7 * 0.75 / 2, rel=1e-15)
    floating = track_preset("floating_slab_tram")
    one = OneRailTrack.from_track(floating)
    assert one.kind == "floating_slab" and one.support_spacing == 0.65
    assert one.slab.bending_stiffness == floating.slab_bending_stiffness / 2
    assert one.base_slab.mass_per_length == floating.base_slab_mass_per_length / 2
    assert one.resilient_stiffness == pytest.approx(1.5e7 * 2.6 * 0.65 / 2, rel=1e-15)
    assert OneRailTrack.from_track(floating_slab_on_soil()).base_slab is None


def test_embedded_rail_is_read_as_a_continuous_embedding_and_fastenings_as_discrete():
    embedded, metro = track_preset("embedded_tram_grooved"), track_preset("slab_metro")
    # 1 m of grooved rail has its pinned-pinned resonance at 535 Hz: discrete springs there
    # would put one inside the mesh's 1 kHz; the 0.65 m metro fastenings put it at 1.2 kHz
    assert pinned_pinned_frequency(embedded) == pytest.approx(535.0, abs=1.0)
    assert OneRailTrack.from_track(embedded).continuous_pads
    assert not OneRailTrack.from_track(metro).continuous_pads
    assert not OneRailTrack.from_track(embedded, continuous_pads=False).continuous_pads
    assert not OneRailTrack.from_track(track_preset("floating_slab_tram")).continuous_pads


def test_lysmer_footprint_is_the_width_times_the_support_spacing():
    layer = soil_preset("homogeneous_halfspace").layers[0]
    slab = track_preset("slab_metro")
    r0 = math.sqrt(slab.slab_width * slab.fastening_spacing / math.pi)
    expected = 4 * layer.shear_modulus * r0 / (1 - layer.poisson_ratio)
    assert lysmer_foundation(slab, layer).stiffness == pytest.approx(expected, rel=1e-14)
    floating = track_preset("floating_slab_tram")             # on its 3 m base slab
    r0 = math.sqrt(floating.base_slab_width * floating.fastening_spacing / math.pi)
    assert lysmer_foundation(floating, layer).mass == pytest.approx(
        0.27 * layer.density * r0**3 / (1 - layer.poisson_ratio), rel=1e-14)


# ---- statics --------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["ballasted_tram_54e1_usp", "ballasted_tram_54e1_mat"])
def test_static_deflection_with_pads_and_mats_matches_the_beam_on_discrete_supports(name):
    track = track_preset(name)
    one = OneRailTrack.from_track(track)
    foundation = Foundation(mass=400.0, stiffness=3e8, damping=1e6)
    model = assemble_track(one, foundation, y_start=-30 * 0.75, n_sleeper=61, elements_per_bay=4)
    u = model.static_displacement([0.0], [50e3])
    points = np.array([0.0, 0.375, 0.75, 1.5])
    # one rail seat: pad, half the under-sleeper pads, half the ballast, half the mat under a
    # bay, half the foundation, in series
    k = series(track.pad_stiffness, track.under_sleeper_pad_stiffness / 2 or np.inf,
               track.ballast_stiffness / 2,
               track.ballast_mat_stiffness * track.footprint_width * 0.75 / 2 or np.inf,
               foundation.stiffness / 2)
    exact = discrete_support_deflection(points, force=50e3, offset=0.0,
                                        bending_stiffness=track.rail_bending_stiffness,
                                        spacing=0.75, support_stiffness=k)
    # Hermite elements are nodally exact and the ends are 30 decay lengths away: round-off
    np.testing.assert_allclose(model.rail_displacement(u, points), exact, rtol=1e-8)


@pytest.mark.parametrize("offset", [0.0, 0.325], ids=["above_fastening", "midspan"])
def test_rail_on_fastenings_of_a_held_slab_is_the_beam_on_discrete_supports(offset):
    one = OneRailTrack.from_track(track_preset("slab_metro"))
    held = Foundation(mass=1.0, stiffness=1e18, damping=0.0)
    model = assemble_track(one, held, y_start=-40 * 0.65, n_sleeper=81, elements_per_bay=4)
    u = model.static_displacement([offset], [50e3])
    points = np.array([0.0, 0.1625, 0.65, 1.3])
    exact = discrete_support_deflection(points, force=50e3, offset=offset,
                                        bending_stiffness=one.rail_bending_stiffness,
                                        spacing=0.65, support_stiffness=one.pad_stiffness)
    # the slab on 1e18 N/m moves 1e-13 of the rail: round-off and that
    np.testing.assert_allclose(model.rail_displacement(u, offset + points), exact, rtol=1e-7)


@pytest.mark.parametrize("name", ["embedded_tram_grooved", "slab_metro", "floating_slab_tram",
                                  "floating_slab_on_soil"])
def test_static_deflection_of_slab_tracks_matches_the_smeared_beams(name):
    """Rail on pads spread along it, on the slab (on a resilient layer, on the base slab), on
    springs: the closed-form coupled beams in k_y, at a static 1e-3 Hz."""
    track = floating_slab_on_soil() if name == "floating_slab_on_soil" else track_preset(name)
    one = OneRailTrack.from_track(track, continuous_pads=True)
    lumped = lumped_receptance(one, STIFF, [1e-3])
    reference = smeared_chain(one, [1e-3])
    # the pads are consistent layer matrices (mesh error h^4, 1e-6); what is left is the
    # foundation (and the resilient layer) at the fastenings under the slab, where β d < 0.5:
    # 1e-4 measured, 5e-4 asserted
    np.testing.assert_allclose(lumped, reference, rtol=5e-4)
    assert 5e-9 < abs(reference[0]) < 5e-8          # 0.5-5 mm per 100 kN: a real track


# ---- lumped receptance against the 2.5D cross-section --------------------------------------

@pytest.mark.parametrize("name", ["embedded_tram_grooved", "slab_metro"])
def test_lumped_receptance_of_slab_track_matches_the_2p5d_equations(name):
    track = without_loss(track_preset(name))
    one = OneRailTrack.from_track(track, continuous_pads=True)
    lumped = lumped_receptance(one, STIFF, [*FREQUENCIES, 60.0])
    reference = response_2p5d(track, [*FREQUENCIES, 60.0])
    # the same cross-section (half slab, one rail's pads, the base per support), pads spread
    # along the rail: only the foundation at the fastenings under the slab differs (β d < 0.5):
    # 4e-4 measured, 1e-3 asserted
    np.testing.assert_allclose(lumped, reference, rtol=1e-3)


def test_lumped_receptance_of_ballasted_track_matches_the_2p5d_equations():
    track = track_preset("ballasted_tram_54e1")
    one = OneRailTrack.from_track(track)
    lumped = lumped_receptance(track, STIFF, FREQUENCIES)
    reference = response_2p5d(without_loss(track), FREQUENCIES)
    ratio = discrete_ratio(one, series(track.pad_stiffness, track.ballast_stiffness / 2,
                                       STIFF.stiffness / 2))
    assert 0.985 < ratio < 0.995
    # discrete sleepers against smeared: their static ratio (0.991), which holds to 3e-4 below
    # 20 Hz; the rail damping laws differ by 1e-3 in phase at 0.5 Hz: 2e-3
    np.testing.assert_allclose(lumped, reference * ratio, rtol=2e-3)


@pytest.mark.parametrize("name", ["ballasted_tram_54e1_usp", "ballasted_tram_54e1_mat",
                                  "floating_slab_tram", "floating_slab_on_soil"])
def test_lumped_receptance_of_pads_mats_and_floating_slabs_matches_the_2p5d_equations(name):
    track = floating_slab_on_soil() if name == "floating_slab_on_soil" else track_preset(name)
    if name.startswith("ballasted"):
        track = dataclasses.replace(track, ballast_mass=80.0)   # where the ballast mass sits
    one = OneRailTrack.from_track(track, continuous_pads=None if name.startswith("ballasted")
                                  else True)
    frequency = FREQUENCIES if one.kind == "ballasted" else BELOW_SLAB_RESONANCE
    lumped = lumped_receptance(one, STIFF, frequency)
    reference = response_2p5d(without_loss(track), frequency)
    if one.kind == "ballasted":
        k = series(one.pad_stiffness, one.under_sleeper_pad_stiffness or np.inf,
                   one.ballast_stiffness, one.ballast_mat_stiffness or np.inf,
                   STIFF.stiffness / 2)
        reference = reference * discrete_ratio(one, k)
        # discrete sleepers against smeared, by their static ratio (0.996, 0.997), which holds
        # to 3e-4 below 20 Hz; the rail damping laws differ by 1e-3 in phase at 0.5 Hz: 2e-3
        tolerance = 2e-3
    else:
        # pads spread along the rail; the resilient layer and foundation at the fastenings
        # under the slab (β d < 0.3); the loss factors at 0, the mat's damping viscous in both:
        # 1e-4 measured below the slab resonance, 1e-3 asserted
        tolerance = 1e-3
    np.testing.assert_allclose(lumped, reference, rtol=tolerance)
