"""Hertz drop test: a rigid mass under a constant load meets a rigid flat with a velocity v0;
the compiled loop against the closed form of the conservative Hertz impact (energy at the peak,
contact time by quadrature: :func:`railvib.validation.checks.references_dynamics.hertz_impact`,
shared with the validation report)."""

from __future__ import annotations

import numpy as np
import pytest

from railvib.contact import hertz_constant
from railvib.dynamics.rigid import rigid_rail_passage
from railvib.validation.checks.references_dynamics import hertz_impact  # the closed form

G = 9.81


def test_hertz_drop_against_closed_form(single_wheel):
    wheel = single_wheel
    m = float(wheel.unsprung_mass[0])
    W = float(wheel.static_wheel_loads()[0])              # sprung load + m g
    K = hertz_constant(0.34, 0.3)
    v0 = 0.5
    peak, force_peak, contact_time = hertz_impact(mass=m, load=W, hertz=K, v0=v0)
    dt = contact_time / 4000
    grid = np.array([-1.0, 0.0, 1.0])
    time, force, wheel_z, _ = rigid_rail_passage(
        wheel, hertz=[K], grid=grid, irregularity=np.zeros((1, 3)), wheel_start=[0.0],
        speed=0.0, time_step=dt, n_step=4400, q0=[0.0], qdot0=[v0], qddot0=[W / m],
        force0=[0.0])
    f = force[0]
    # Newmark's average acceleration is second order: the relative error (π dt/t_c)²/12 is
    # 5e-8, and the peak falls between samples by at most (π dt/t_c)²/2 = 3e-7: 1e-5
    assert f.max() == pytest.approx(force_peak, rel=1e-5, abs=0)
    assert wheel_z[0].max() == pytest.approx(peak, rel=1e-5, abs=0)
    touching = time[f > 0]
    # the contact ends between two samples: within one time step (2.5e-4 relative)
    assert touching[-1] - touching[0] == pytest.approx(contact_time, rel=0, abs=1.5 * dt)
    assert 1e5 < force_peak < 1e6                        # a real wheel impact, 0.1-1 MN
