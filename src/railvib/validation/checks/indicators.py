"""Validation checks of railvib.indicators: weightings against the standards' tables and
transfer functions, the one-third-octave bands and the class-1 filter bank (IEC 61260-1),
running RMS / MTVV and the velocity levels against closed forms."""

from __future__ import annotations

import numpy as np
from scipy.signal.windows import tukey

from railvib.indicators import (
    band_mean_square_filter_bank,
    kb_fmax,
    mtvv,
    running_rms,
    third_octave_bands,
    vdb,
    velocity_level_db,
    weighting_magnitude,
)
from railvib.validation.check import CheckResult, Comparison, Curve, Plot, check
from railvib.validation.checks import references_indicators as ref

MODULE = "indicators"


def _relative(reference, computed):
    """Worst point of a curve: (reference, computed, relative error) there."""
    reference, computed = np.asarray(reference, float), np.asarray(computed, float)
    error = np.abs(computed - reference) / np.abs(reference)
    i = int(np.argmax(error))
    return float(reference.flat[i]), float(computed.flat[i]), float(error.flat[i])


@check("indicators.weightings")
def weightings() -> CheckResult:
    """Wk, Wd (ISO 2631-1), Wm (ISO 2631-2) and KB (DIN 45669-1) weighting factors."""
    comparisons = []
    table_f = ref.ISO_2631_1_NOMINAL
    for name, table in (("Wk", ref.ISO_2631_1_WK_X1000), ("Wd", ref.ISO_2631_1_WD_X1000)):
        computed = 1000 * weighting_magnitude(name, table_f)
        digit = 10.0 ** (np.floor(np.log10(table)) - 2)      # one unit of the last digit
        i = int(np.argmax(np.abs(computed - table) / digit))
        comparisons.append(Comparison(
            f"{name} x 1000 against ISO 2631-1 Table 3, worst of the 30 nominal frequencies "
            f"0.1-80 Hz (at {table_f[i]:g} Hz; tolerance one unit of the printed last digit)",
            float(table[i]), float(computed[i]), float(abs(computed[i] - table[i])),
            float(digit[i]), "1/1000", "absolute"))
    f = np.logspace(-1, np.log10(400.0), 200)
    curves = []
    for name in ("Wk", "Wd", "Wm", "KB"):
        expected = ref.weighting_reference(name, f)
        computed = weighting_magnitude(name, f)
        comparisons.append(Comparison(
            f"{name}: max relative error over 0.1-400 Hz against the transfer function",
            *_relative(expected, computed), 1e-12))
        curves += [Curve(f"{name} railvib", f, computed),
                   Curve(f"{name} transfer function", f[::8], expected[::8], "reference")]
    for name, table in (("Wk", ref.ISO_2631_1_WK_X1000), ("Wd", ref.ISO_2631_1_WD_X1000)):
        curves.append(Curve(f"{name} ISO 2631-1 Table 3", table_f, table / 1000, "reference"))
    comparisons.append(Comparison("KB at f0 = 5.6 Hz (1/sqrt 2)", 2**-0.5,
                                  float(weighting_magnitude("KB", 5.6)),
                                  abs(float(weighting_magnitude("KB", 5.6)) * 2**0.5 - 1),
                                  1e-12))
    return CheckResult(
        "indicators.weightings", MODULE, "Frequency weightings Wk, Wd, Wm, KB",
        "ISO 2631-1:1997 Table 3 (Wk, Wd factors at the nominal one-third-octave frequencies); "
        "the defining transfer functions written from the master parameters of ISO 2631-1:1997 "
        "Annex A / ISO 8041-1:2017 Table 3 (Wk, Wd), ISO 2631-2:2003 Annex A (Wm) and "
        "DIN 45669-1 (KB: 1/sqrt(1 + (5.6 Hz/f)^2)).",
        tuple(comparisons),
        (Plot("frequency [Hz]", "weighting factor |W| [1]", tuple(curves), "log", "log"),),
        "The table is printed to 3 significant digits and computed at the nominal (not exact) "
        "frequencies: one unit of the last digit is its resolution (Wk at 16 Hz prints 768 for "
        "768.7). The transfer functions are the same analytic functions: 1e-12 is rounding.")


@check("indicators.third_octave_bands")
def bands() -> CheckResult:
    """Mid-band and edge frequencies and nominal labels of the bands 1-100 Hz."""
    b = third_octave_bands(1.0, 100.0)
    x = np.arange(21)
    g = ref.OCTAVE_RATIO
    mid = 1000 * g ** ((x - 30) / 3)                         # IEC 61260-1 Formula 2 (b odd)
    lower, upper = mid * g ** (-1 / 6), mid * g ** (1 / 6)   # Formulae 4, 5
    mismatch = int(np.sum(b.nominal != ref.IEC_61260_NOMINAL_1_TO_100))
    comparisons = (
        Comparison("mid-band frequencies 1-100 Hz: max relative error (Formula 2)",
                   *_relative(mid, b.mid), 1e-13),
        Comparison("lower band edges: max relative error (Formula 4)",
                   *_relative(lower, b.lower), 1e-13),
        Comparison("upper band edges: max relative error (Formula 5)",
                   *_relative(upper, b.upper), 1e-13),
        Comparison("31.5 Hz band: exact mid-band frequency 10^1.5", 10**1.5,
                   float(b.mid[15]), abs(float(b.mid[15]) / 10**1.5 - 1), 1e-13, "Hz"),
        Comparison("nominal labels differing from IEC 61260-1 Annex E (count of 21)", 0.0,
                   float(mismatch), float(mismatch), 0.0, "", "absolute"),
    )
    curves = (Curve("railvib mid-band", b.index.astype(float), b.mid),
              Curve("railvib lower edge", b.index.astype(float), b.lower),
              Curve("railvib upper edge", b.index.astype(float), b.upper),
              Curve("IEC 61260-1 mid-band 1000 G^((x-30)/3)", x.astype(float), mid,
                    "reference"),
              Curve("IEC 61260-1 Annex E nominal", x.astype(float),
                    ref.IEC_61260_NOMINAL_1_TO_100.astype(float), "reference"))
    return CheckResult(
        "indicators.third_octave_bands", MODULE, "One-third-octave bands (IEC 61260-1)",
        "IEC 61260-1:2014 Formulae 1, 2, 4, 5 (base 10, b = 3: f_m = 1000 G^((x-30)/3), "
        "f_1,2 = f_m G^(-/+1/6), G = 10^0.3) and the nominal frequencies of Annex E (ISO 266).",
        comparisons, (Plot("band number x [1]", "frequency [Hz]", curves, "linear", "log"),),
        "Two exact expressions of the same powers of ten: only rounding (1e-13) separates them; "
        "the nominal labels must be identical.")


def _tapered_tone(frequency, fs, *, amplitude=1e-3, tone_s=30.0, silence_s=20.0):
    """A tone with 7.5 s raised-cosine ramps, then silence so that the filters ring out."""
    n_tone = round(tone_s * fs)
    t = np.arange(n_tone) / fs
    tone = amplitude * np.sin(2 * np.pi * frequency * t) * tukey(n_tone, alpha=0.5)
    return np.concatenate([tone, np.zeros(round(silence_s * fs))])


@check("indicators.filter_bank_class_1")
def filter_bank() -> CheckResult:
    """A tone at a band centre passes its band and is rejected by the neighbours as class 1."""
    fs = 1000
    bank = third_octave_bands(1.0, 160.0)
    comparisons, curves = [], []
    for i_band in (6, 15):                                   # 4 Hz and 31.5 Hz bands
        v = _tapered_tone(bank.mid[i_band], fs)
        total = np.mean(v**2)
        mean_square = band_mean_square_filter_bank(v, fs, bank)
        attenuation = -10 * np.log10(mean_square / total)
        label = bank.labels[i_band]
        comparisons.append(Comparison(
            f"tone at the {label} Hz band centre: attenuation of its own band (class 1: "
            f"within ±{ref.CLASS_1_PASS_BAND} dB)", 0.0, float(attenuation[i_band]),
            float(abs(attenuation[i_band])), ref.CLASS_1_PASS_BAND, "dB", "dB"))
        for step in (1, 2):
            limit = float(ref.class_1_minimum_attenuation(ref.OCTAVE_RATIO ** (step / 3)))
            rejection = min(attenuation[i_band - step], attenuation[i_band + step]) \
                - attenuation[i_band]
            comparisons.append(Comparison(
                f"tone at {label} Hz: rejection by the bands {step} away, against the class-1 "
                f"minimum (error = minimum - rejection, passes at <= 0)", limit,
                float(rejection), float(limit - rejection), 0.0, "dB", "dB"))
        # the bank is the order-6 Butterworth design: its energies in closed form
        power = np.abs(np.fft.rfft(v)[1:]) ** 2
        f = np.fft.rfftfreq(v.size, 1 / fs)[1:]
        expected = np.array([10 * np.log10(np.sum(power * ref.butterworth_band_gain(
            f, lower=bank.lower[j], upper=bank.upper[j], fs=fs)) / np.sum(power))
            for j in range(len(bank))])
        near = slice(i_band - 1, i_band + 2)
        worst = int(np.argmax(np.abs(-attenuation[near] - expected[near])))
        comparisons.append(Comparison(
            f"tone at {label} Hz: band levels of the band and its two neighbours against the "
            f"closed-form 6th-order Butterworth response (worst of 3)",
            float(expected[near][worst]), float(-attenuation[near][worst]),
            float(abs(-attenuation[near][worst] - expected[near][worst])), 1e-3, "dB", "dB"))
        if i_band == 15:
            omega = bank.mid / bank.mid[i_band]
            mask = np.where(omega > ref.OCTAVE_RATIO ** (1 / 6),
                            ref.class_1_minimum_attenuation(np.maximum(omega, 1.0)),
                            np.where(omega < ref.OCTAVE_RATIO ** (-1 / 6),
                                     ref.class_1_minimum_attenuation(1 / np.minimum(omega, 1.0)),
                                     np.nan))
            curves = [Curve("railvib band attenuation, 31.5 Hz tone", bank.mid, attenuation),
                      Curve("6th-order Butterworth closed form", bank.mid, -expected,
                            "reference"),
                      Curve("IEC 61260-1 class-1 minimum", bank.mid, mask, "reference")]
    return CheckResult(
        "indicators.filter_bank_class_1", MODULE, "One-third-octave filter bank, class 1",
        "IEC 61260-1:2014 Table 1, class-1 limits (pass band ±0.4 dB at mid-band; stop-band "
        "minima mapped to one-third octaves by Formula 9, interpolated by Formula 11), and the "
        "closed-form response of the 6th-order Butterworth band-pass (bilinear transform, "
        "prewarped edges) integrated over the tone's spectrum.",
        tuple(comparisons),
        (Plot("band mid frequency [Hz]", "attenuation re the tone's mean square [dB]",
              tuple(curves), "log", "linear"),),
        "The class-1 limits are the standard's; the Butterworth energies are a spectral sum on "
        "the record's grid (the record ends at rest): 1e-3 dB is ten times their agreement.")


@check("indicators.running_rms")
def running() -> CheckResult:
    """Running RMS and MTVV of a steady sine and a rectangular burst (ISO 2631-1 Eqs. 2-4)."""
    fs, amplitude = 1000.0, 2.0e-3
    comparisons = []
    # steady sine, whole periods in the window: the mean of sin² is exactly 1/2
    v = amplitude * np.sin(2 * np.pi * 10.0 * np.arange(4000) / fs)
    computed = float(mtvv(v, fs, tau=1.0, method="linear"))
    comparisons.append(Comparison("MTVV of a steady 10 Hz sine, linear 1 s window (A/sqrt 2)",
                                  amplitude / np.sqrt(2), computed,
                                  abs(computed * np.sqrt(2) / amplitude - 1), 1e-12, "m/s"))
    # steady sine, fractional periods in the linear 1 s window: ripple ±sin(ωτ)/(2ωτ)
    f, tau = 1.25, 1.0
    t = np.arange(6000) / fs
    v = amplitude * np.sin(2 * np.pi * f * t)
    steady = running_rms(v, fs, tau=tau, method="linear")[1000:]
    ripple = abs(np.sin(2 * np.pi * f * tau)) / (4 * np.pi * f * tau)
    for name, value, computed in (("maximum", np.sqrt(0.5 + ripple), steady.max()),
                                  ("minimum", np.sqrt(0.5 - ripple), steady.min())):
        comparisons.append(Comparison(
            f"linear 1 s running RMS of a 1.25 Hz sine: {name} of the ripple", amplitude * value,
            float(computed), abs(float(computed) / (amplitude * value) - 1), 1e-4, "m/s"))
    # steady sine, exponential: P = (A²/2)[1 - cos(2ωt - φ)/sqrt(1 + (2ωτ)²)]
    f, tau = 3.0, 0.125
    v = amplitude * np.sin(2 * np.pi * f * np.arange(4000) / fs)
    steady = running_rms(v, fs, tau=tau, method="exponential")[2000:]
    ripple = 1 / np.sqrt(1 + (4 * np.pi * f * tau) ** 2)
    peak = amplitude * np.sqrt(0.5 * (1 + ripple))
    comparisons.append(Comparison(
        "exponential 0.125 s running RMS of a 3 Hz sine: maximum", peak,
        float(steady.max()), abs(float(steady.max()) / peak - 1), 1e-3, "m/s"))
    # rectangular burst a over T_b < τ: linear MTVV a sqrt(T_b/τ), exponential
    # a sqrt(1 - exp(-T_b/τ))
    tau, a, t_burst = 1.0, 3.0e-3, 0.2
    v = np.zeros(3000)
    v[1000:1000 + round(t_burst * fs)] = a
    t = np.arange(v.size) / fs
    for method, value in (("linear", a * np.sqrt(t_burst / tau)),
                          ("exponential", a * np.sqrt(1 - np.exp(-t_burst / tau)))):
        computed = float(mtvv(v, fs, tau=tau, method=method))
        comparisons.append(Comparison(f"MTVV of a 0.2 s burst, {method} 1 s window", value,
                                      computed, abs(computed / value - 1), 1e-12, "m/s"))
    # the whole history of the burst (continuous closed forms, sampled)
    start, end = 1.0, 1.0 + t_burst
    inside = np.clip(np.minimum(t, end) - np.maximum(t - tau, start), 0, None)
    linear_exact = a * np.sqrt(inside / tau)
    rise = np.clip(np.minimum(t, end) - start, 0, None)
    exponential_exact = a * np.sqrt((1 - np.exp(-rise / tau))
                                    * np.exp(-np.clip(t - end, 0, None) / tau))
    plot = Plot("time [s]", "running RMS [m/s]", (
        Curve("railvib linear", t, running_rms(v, fs, tau=tau, method="linear")),
        Curve("railvib exponential", t, running_rms(v, fs, tau=tau, method="exponential")),
        Curve("closed form, linear", t[::40], linear_exact[::40], "reference"),
        Curve("closed form, exponential", t[::40], exponential_exact[::40], "reference")),
        title="0.2 s rectangular burst of 3 mm/s, τ = 1 s")
    return CheckResult(
        "indicators.running_rms", MODULE, "Running RMS and MTVV",
        "Closed forms of ISO 2631-1:1997 Eqs. 2-4: the linear window's mean of sin² "
        "(1/2 - cos(2ωt - ωτ) sin(ωτ)/(2ωτ)), the steady state of τP' = v² - P for a sine, "
        "and the step responses of both windows to a rectangular burst.",
        tuple(comparisons), (plot,),
        "The window sum replaces the integral (relative error (ω/fs)²/6) and sampled extremes "
        "miss the true ones by (2ω/fs)²/8 of the ripple: 1e-4 (linear), 1e-3 (the one-pole "
        "filter, O((2ω/fs)²)); whole periods and the burst of whole samples are exact: 1e-12.")


@check("indicators.levels")
def levels() -> CheckResult:
    """VdB (FTA), the level re 1 nm/s (ISO 1683) and KB_Fmax (DIN 4150-2) of known signals."""
    fs = 1000.0
    t = np.arange(5000) / fs
    rms = 1e-4
    v = np.sqrt(2) * rms * np.sin(2 * np.pi * 16 * t)     # whole periods in every 1 s window
    expected_vdb = 20 * np.log10(rms / 2.54e-8)
    computed_vdb = float(vdb(v, fs))
    level = float(velocity_level_db(1e-3))
    comparisons = [
        Comparison("VdB of a 16 Hz sine of RMS 0.1 mm/s (re 1 µin/s = 2.54e-8 m/s)",
                   expected_vdb, computed_vdb, abs(computed_vdb - expected_vdb), 1e-10, "dB",
                   "dB"),
        Comparison("level of 1 mm/s RMS re 1e-9 m/s (ISO 1683)", 120.0, level,
                   abs(level - 120.0), 1e-10, "dB", "dB")]
    frequencies = np.array([2.0, 5.6, 12.5, 40.0])
    computed, expected = [], []
    for f in frequencies:
        signal = 1e-3 * np.sin(2 * np.pi * f * np.arange(6000) / fs)
        a_w = 1e-3 / np.sqrt(1 + (5.6 / f) ** 2)
        expected.append(a_w / np.sqrt(2) * np.sqrt(1 + 1 / np.sqrt(1 + (4 * np.pi * f * 0.125)
                                                                    ** 2)))
        computed.append(float(kb_fmax(signal, fs)))
    comparisons.append(Comparison(
        "KB_Fmax of 1 mm/s sines at 2, 5.6, 12.5, 40 Hz: max relative error",
        *_relative(expected, computed), 1e-4, "m/s"))
    plot = Plot("frequency [Hz]", "KB_Fmax [m/s]", (
        Curve("railvib", frequencies, np.array(computed)),
        Curve("closed form", frequencies, np.array(expected), "reference")), "log", "linear",
        title="KB_Fmax of a 1 mm/s sine")
    return CheckResult(
        "indicators.levels", MODULE, "Velocity levels, VdB and KB_Fmax",
        "Definitions: L_v = 20 lg(v_rms / 1e-9 m/s) (ISO 1683), VdB = 20 lg(v_rms / 2.54e-8 m/s) "
        "(FTA 2018); KB_Fmax of a sine from the KB factor 1/sqrt(1 + (f0/f)²) and the maximum "
        "(A_w²/2)(1 + 1/sqrt(1 + (4πfτ)²)) of the 0.125 s exponential mean square (DIN 4150-2).",
        tuple(comparisons), (plot,),
        "Levels of exact RMS values: rounding only (1e-10 dB). KB_Fmax: the discrete one-pole "
        "average reproduces the ripple to O((2ω/fs)²): 1e-4.")
