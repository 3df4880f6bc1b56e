"""The skyline factor and solve against dense linear algebra on the track matrix (the product
of the time loop is tested in test_linalg_symmetric.py)."""

from __future__ import annotations

import numpy as np

from railvib._linalg import skyline
from railvib.track import Foundation, OneRailTrack, assemble_track
from railvib.validation.checks.references_dynamics import preset_passage_track

TRACK, FOUNDATION = preset_passage_track()   # the default track, Lysmer foundation estimate


def test_skyline_solve_matches_dense():
    track = OneRailTrack.from_track(TRACK)
    foundation = Foundation(mass=400.0, stiffness=3e8, damping=1e6, coupling_stiffness=5e7,
                            coupling_damping=1e5)
    model = assemble_track(track, foundation, y_start=0.0, n_sleeper=12, elements_per_bay=3)
    A = model.stiffness + 1e5 * model.damping + 1e9 * model.mass
    dense = A.toarray()
    rng = np.random.default_rng(0)
    b = rng.standard_normal(model.n_dof)
    x = np.empty_like(b)
    skyline.solve(skyline.factor(model.skyline(A), model.top, model.start), model.top,
                  model.start, b, x)
    # the matrix is well conditioned (~1e7): a backward-stable solve is good to ~1e-9
    np.testing.assert_allclose(x, np.linalg.solve(dense, b), rtol=1e-9, atol=0)
