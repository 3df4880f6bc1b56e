"""Foundation fitting: the lumped receptance against the 2.5D model on a rigid base (two
independent codes, the same halving of the track), the recovery of known foundation values,
and the fit to a real site."""

from __future__ import annotations

import numpy as np
import pytest
from test_track_static import exact_deflection

from railvib.pipeline import site_foundation
from railvib.scenario import soil_preset, track_preset
from railvib.track import Foundation, fit_foundation, lumped_receptance
from railvib.track.fitting import FIT_FREQUENCIES
from railvib.track.support import lysmer_foundation

TRACK = track_preset("ballasted_tram_54e1")
HALFSPACE = soil_preset("homogeneous_halfspace")


def test_lumped_receptance_on_a_rigid_base_matches_the_2p5d_model():
    from railvib.track_soil import track_receptance

    frequency = np.array([2.0])
    rigid = Foundation(mass=1.0, stiffness=1e14, damping=0.0)
    lumped = lumped_receptance(TRACK, rigid, frequency)[0]
    continuous = track_receptance(TRACK, None, frequency, load="both_rails")[0]
    # the 2.5D model smears the pads along the rail; the lumped one has them discrete. Their
    # static ratio is that of the exact discrete-support beam to the Winkler beam, 0.9906 here
    k = 1 / (1 / TRACK.pad_stiffness + 2 / TRACK.ballast_stiffness)
    d, EI = TRACK.sleeper_spacing, TRACK.rail_bending_stiffness
    beta = (k / d / (4 * EI)) ** 0.25
    ratio = exact_deflection([0.0], force=1.0, offset=0.0, k=k)[0] / (beta / (2 * k / d))
    # at 2 Hz both are static to 3e-4 (the first resonance is near 100 Hz): 1e-3
    assert abs(lumped) == pytest.approx(abs(continuous) * ratio, rel=1e-3, abs=0)


def _fit_to_lumped(true: Foundation) -> Foundation:
    """The fit to the lumped receptance of `true` itself, from the Lysmer start."""
    target = lumped_receptance(TRACK, true, FIT_FREQUENCIES)
    start = lysmer_foundation(TRACK, HALFSPACE.layers[0])   # G = 1900 x 200^2 Pa, nu = 1/3
    return fit_foundation(TRACK, FIT_FREQUENCIES, target, initial=start)


def test_fit_recovers_known_foundation_values():
    true = Foundation(mass=800.0, stiffness=4e8, damping=9e5, coupling_stiffness=1e8,
                      coupling_damping=2e5)
    fit = _fit_to_lumped(true)
    # the target is exactly representable: the optimiser's tolerances (1e-10 in the
    # log-parameters) leave 1e-8 relative in the values and the error
    for name in ("mass", "stiffness", "damping", "coupling_stiffness", "coupling_damping"):
        assert getattr(fit, name) == pytest.approx(getattr(true, name), rel=1e-6, abs=0)
    assert fit.fitting_error < 1e-8
    assert fit.source == "fitted"


def test_a_coupling_the_receptance_does_not_determine_is_dropped():
    true = Foundation(mass=800.0, stiffness=4e8, damping=9e5, coupling_stiffness=0.0,
                      coupling_damping=0.0)
    fit = _fit_to_lumped(true)
    # no coupling in the target: the fit drops the one it cannot determine, exactly
    assert fit.coupling_stiffness == 0.0 and fit.coupling_damping == 0.0
    # the other values as in the exact case above: the optimiser's 1e-6
    for name in ("mass", "stiffness", "damping"):
        assert getattr(fit, name) == pytest.approx(getattr(true, name), rel=1e-6, abs=0)
    assert fit.fitting_error < 1e-6


@pytest.mark.slow
def test_fit_to_the_site_reports_its_error():
    fit = site_foundation(TRACK, HALFSPACE)
    # the lumped model reproduces the halfspace receptance within a few percent below
    # 100 Hz (Kouroussis et al. 2011); 2.3 % was measured, 5 % is the claim tested
    assert 0 < fit.fitting_error < 0.05
    assert fit.source == "fitted" and fit.stiffness > 0 and fit.mass > 0


def test_a_second_fit_of_the_same_site_is_read_from_the_cache(monkeypatch):
    """The fit is stored by site key: the second call must not fit again, and returns the same
    values exactly."""
    from railvib.pipeline import foundation

    first = site_foundation(TRACK, HALFSPACE)

    def no_fit(*args, **kwargs):
        raise AssertionError("fitted again")

    monkeypatch.setattr(foundation, "fit_foundation", no_fit)
    second = site_foundation(TRACK, HALFSPACE)
    assert second == first
