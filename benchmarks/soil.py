"""Soil benchmarks: Green's function throughput, point mobilities, Lamb's step-load problem.

Rows:

* (k, ω) evaluations per second of the layered Green's function for a halfspace alone and for
  1, 2, 3 and 6 layers (2 m each) over a halfspace. One evaluation is one (k, ω) point: all five
  components (zz, rz, zr, rr, tt) for a load and a receiver at the surface. The 1e6 points are
  a 1000 x 1000 grid, k = 0.01-40 rad/m by f = 1-200 Hz, run on numba's default thread count
  (all cores). Where a layer is opaque (min Re ν h > 30, at large k) the system ends there
  (exact to round-off, see ``railvib.soil.assembly``), so the rate depends on the grid; the
  row "3 layers ..., k <= 5 rad/m" uses a grid where no layer is opaque (every layer computed);
* ``point_mobility`` at 100 frequencies x 10 distances for 3 layers over a halfspace;
* the surface response to a vertical step point load on a halfspace (Lamb's problem, ν = 1/4)
  at 1, 2 and 3 m over 80 ms, synthesized from point mobilities, and its error against the
  closed form of Pekeris (1955). Both are low-pass filtered by the same Gaussian (σ = 1 ms),
  because the exact response is infinite at the Rayleigh arrival.

Run with ``python benchmarks/run.py soil``.
"""

from __future__ import annotations

import numpy as np
from scipy.special import ndtr

from _timing import measure
from railvib.soil import Layer, SoilProfile, point_mobility
from railvib.soil.green import evaluate
from railvib.soil.layers import discretize

N_POINTS = 1_000_000


def _profile(n_layers: int) -> SoilProfile:
    """n layers (2 m each, stiffening with depth) over a halfspace; estimates, for timing."""
    layers = [Layer(2.0, 150.0 + 40.0 * i, 320.0 + 80.0 * i, 1850.0, 0.03)
              for i in range(n_layers)]
    return SoilProfile((*layers, Layer(np.inf, 450.0, 900.0, 2000.0, 0.02)))


def _green_rows() -> list[dict]:
    rows = []
    omega2 = np.repeat((2 * np.pi * np.linspace(1.0, 200.0, N_POINTS // 1000)) ** 2, 1000)
    cases = [(n, 40.0) for n in (0, 1, 2, 3, 6)] + [(3, 5.0)]
    for n_layers, k_max in cases:
        k = np.tile(np.linspace(0.01, k_max, 1000), N_POINTS // 1000).astype(complex)
        profile = discretize(_profile(n_layers), (0.0, 0.0))
        evaluate(profile, k[:100], omega2[:100], 0, 0)  # compile

        def run(profile=profile, k=k):
            return evaluate(profile, k, omega2, 0, 0)

        wall, peak, _ = measure(run, repeat=3)
        label = "halfspace alone" if n_layers == 0 else f"{n_layers} layers over a halfspace"
        if k_max != 40.0:
            label += f", k <= {k_max:g} rad/m (no layer opaque)"
        rows.append(dict(stage=f"green's function, {label}", size="1e6 (k, omega) points",
                         wall_s=wall, throughput=N_POINTS / wall, unit="evaluations/s",
                         peak_mb=peak))
    return rows


def _mobility_row() -> dict:
    soil = _profile(3)
    frequency = np.linspace(1.0, 100.0, 100)
    distance = np.linspace(2.0, 32.0, 10)
    point_mobility(soil, frequency[:2], distance)  # compile

    def run():
        return point_mobility(soil, frequency, distance)

    wall, peak, _ = measure(run, repeat=3)
    return dict(stage="point_mobility zz, 3 layers over a halfspace",
                size="100 frequencies x 10 distances (2-32 m)", wall_s=wall,
                throughput=1000 / wall, unit="mobilities/s", peak_mb=peak)


# --- Lamb's problem -----------------------------------------------------------------------

CS, RHO = 100.0, 2000.0
MU = RHO * CS**2
S3 = np.sqrt(3.0)
SIGMA = 1e-3     # Gaussian low-pass of both curves [s]
DELAY = 6e-3     # delay of the filter so that it is causal to 1e-8 [s]
DT = 1.0 / 2400  # sample interval of the synthesis [s]; the filter is 1e-9 at 1200 Hz
RECORD = 0.16    # record length [s]; the impulse response ends at the Rayleigh arrival
DURATION = 0.08  # compared duration [s]


def _pekeris_step(tau):
    """Surface vertical displacement x pi mu r / P under a downward step load, ν = 1/4."""
    g2 = (3 + S3) / 4
    out = np.zeros_like(tau)
    early = (tau > 1 / S3) & (tau < 1)
    t = tau[early]
    out[early] = (6 - np.sqrt(3 / (t**2 - 0.25)) - np.sqrt((3 * S3 + 5) / (g2 - t**2))
                  + np.sqrt((3 * S3 - 5) / (t**2 - (3 - S3) / 4))) / 32
    mid = (tau >= 1) & (tau < np.sqrt(g2))
    out[mid] = (6 - np.sqrt((3 * S3 + 5) / (g2 - tau[mid] ** 2))) / 16
    out[tau >= np.sqrt(g2)] = 6 / 16
    return out


def _pekeris_filtered(r, time):
    """Pekeris step response convolved with the delayed Gaussian [m/N], on `time` [s]."""
    t_p, t_s = r / (CS * S3), r / CS
    t_r = r * np.sqrt((3 + S3) / 4) / CS
    x, w = np.polynomial.legendre.leggauss(4000)

    def kernel(u):
        s = time[:, None] - DELAY - u[None, :]
        return np.exp(-0.5 * (s / SIGMA) ** 2) / (np.sqrt(2 * np.pi) * SIGMA)

    # [t_P, t_S]: smooth; [t_S, t_R]: u = t_R - v^2 removes the 1/sqrt singularity
    u1 = t_p + (t_s - t_p) * 0.5 * (x + 1)
    part1 = kernel(u1) @ (_pekeris_step(CS * u1 / r) * w * 0.5 * (t_s - t_p))
    v_max = np.sqrt(t_r - t_s)
    v = v_max * 0.5 * (x + 1)
    u2 = t_r - v**2
    part2 = kernel(u2) @ (_pekeris_step(CS * u2 / r) * 2 * v * w * 0.5 * v_max)
    late = 6 / 16 * ndtr((time - DELAY - t_r) / SIGMA)
    return (part1 + part2 + late) / (np.pi * MU * r)


def _lamb_synthesis(distance):
    """Filtered step responses [m/N] from point mobilities, shape (n_distance, n_time)."""
    soil = SoilProfile.homogeneous(CS, CS * S3, RHO)
    n = round(RECORD / DT)
    frequency = np.fft.rfftfreq(n, DT)
    frequency[0] = 1e-6  # the static value, from the mobility at a negligible frequency
    mobility = point_mobility(soil, frequency, distance)
    displacement = mobility / (2j * np.pi * frequency)  # per unit impulse = velocity per step
    spectrum = displacement * np.exp(-0.5 * (2 * np.pi * frequency * SIGMA) ** 2
                                     - 2j * np.pi * frequency * DELAY)
    fine = 8 * n  # band-limited interpolation, then the running integral of the velocity
    velocity = np.fft.irfft(spectrum, n=fine, axis=-1) * fine / RECORD
    step = np.cumsum(velocity, axis=-1) * (RECORD / fine)
    step -= 0.5 * velocity * (RECORD / fine)  # trapezoid rule
    return step


def _lamb_rows() -> list[dict]:
    distance = np.array([1.0, 2.0, 3.0])
    _lamb_synthesis(distance[:1])  # compile
    wall, peak, step = measure(lambda: _lamb_synthesis(distance), repeat=3)
    fine = step.shape[-1]
    time = np.arange(fine) * (RECORD / fine)
    keep = time <= DURATION + DELAY
    errors = []
    for i, r in enumerate(distance):
        ref = _pekeris_filtered(r, time[keep])
        errors.append(np.max(np.abs(step[i, keep] - ref)) / np.max(np.abs(ref)))
    error = 100 * max(errors)
    return [
        dict(stage="lamb step load (nu=1/4) from point mobilities, 1, 2, 3 m",
             size=f"80 ms, {fine} samples, 193 frequencies", wall_s=wall, throughput=None,
             unit="", peak_mb=peak),
        dict(stage="  its max error vs Pekeris (both low-passed, sigma = 1 ms)",
             size="max over 1, 2, 3 m, % of the peak", wall_s=0.0, throughput=error,
             unit="%", peak_mb=None),
    ]


def run() -> list[dict]:
    return [*_green_rows(), _mobility_row(), *_lamb_rows()]


if __name__ == "__main__":
    for row in run():
        print(row)
