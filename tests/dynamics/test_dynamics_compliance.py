"""The rows of the inverse effective track matrix kept in windows: equal to the dense inverse
inside, negligible outside, and a passage that gives the forces of the full rows."""

from __future__ import annotations

import numpy as np

from railvib._linalg import skyline
from railvib.contact import StepUp
from railvib.dynamics import compliance, simulate
from railvib.track import Foundation, OneRailTrack, assemble_track
from railvib.validation.checks.references_dynamics import preset_passage_track

TRACK, FOUNDATION = preset_passage_track()   # the default track, Lysmer foundation estimate


def test_windows_hold_the_inverse_and_drop_only_round_off():
    foundation = Foundation(mass=400.0, stiffness=3e8, damping=1e6, coupling_stiffness=5e7)
    model = assemble_track(OneRailTrack.from_track(TRACK), foundation, y_start=0.0,
                           n_sleeper=30, elements_per_bay=4)
    dt = 2.5e-5
    A = model.stiffness + 2 / dt * model.damping + 4 / dt**2 * model.mass
    u = skyline.factor(model.skyline(A), model.top, model.start)
    rail = model.rail_dofs
    window, first = compliance.rail_inverse_windows(u, model.top, model.start, rail)
    dense_inverse = np.linalg.inv(A.toarray())[rail]
    full = np.empty_like(dense_inverse)                     # the untruncated rows, by solves
    e = np.zeros(model.n_dof)
    for r, dof in enumerate(rail):
        e[dof] = 1.0
        skyline.solve(u, model.top, model.start, e, full[r])
        e[dof] = 0.0
    peak = np.abs(full).max(axis=1, keepdims=True)
    # the solves against LAPACK's inverse: backward stable, cond(A) ~2e4, so well below 1e-13
    # of the row's peak (measured ~1e-15)
    assert np.all(np.abs(full - dense_inverse) < 1e-13 * peak)
    n_rail, width = window.shape
    # the rows fall off fast at this time step: a window is a small part of the track
    assert width < model.n_dof / 2
    rebuilt = np.zeros_like(full)
    for r in range(n_rail):
        rebuilt[r, first[r]:first[r] + width] = window[r]
    kept = rebuilt != 0.0
    # kept entries are copies of the rows; every dropped one is below the tolerance of its peak
    np.testing.assert_array_equal(rebuilt[kept], full[kept])
    assert np.all(np.abs(np.where(kept, 0.0, full)) <= compliance.WINDOW_TOLERANCE * peak)

def test_a_passage_with_windows_gives_the_forces_of_the_full_rows(monkeypatch, single_wheel):
    def run():
        return simulate(single_wheel, TRACK, [StepUp(height=0.002, position=0.0)],
                        30 / 3.6, foundation=FOUNDATION, track_start=-0.3, track_end=0.2)

    windowed = run()
    monkeypatch.setattr(compliance, "WINDOW_TOLERANCE", 0.0)   # keep every nonzero entry
    full = run()
    f, f_full = windowed.contact_force.values, full.contact_force.values
    # terms of 1e-18 of the response dropped: the forces agree to round-off (measured 8e-13 of
    # the peak; tolerances from 1e-18 to 1e-12 all give ~1e-12, so it is round-off carried over
    # ~2600 steps by the Newton stopping rule, 1e-9 of the load, not the dropped terms)
    np.testing.assert_allclose(f, f_full, rtol=0, atol=1e-11 * np.abs(f_full).max())
    np.testing.assert_allclose(windowed.pad_force.values, full.pad_force.values, rtol=0,
                               atol=1e-11 * np.abs(full.pad_force.values).max())
