"""POST /v1/simulations through the client, checked against an independent integration."""

import math

import numpy as np

from geardyn_client import arrays
from geardyn_client.generated.models import MotionPeriodic, SimulationResult, SimulationSpec

# The paper preset (docs/model.md): ζ, fm, fah, ε, a, b.
ZETA, FM, FAH, EPS, A, B = 0.02, 0.1, 0.2, 1.68, 0.116, 0.414


def rk4_periods(omega: float, x: float, v: float, periods: int, steps: int = 5000):
    """x'' + 2ζx' + k(τ)f(x) = fm + fah Ω² sin Ωτ, by fixed-step RK4 from τ = 0 (a Poincaré
    instant), with the stiffness switch at θ = ε − 1 = 17/25 on a step boundary."""
    assert steps % 25 == 0
    T = 2 * math.pi / omega
    h = T / steps
    switch = round((EPS - 1) * steps)

    def acc(t, x, v, k):
        f = x - 1 if x > 1 else (x + 1 if x < -1 else 0.0)
        return FM + FAH * omega**2 * math.sin(omega * t) - 2 * ZETA * v - k * f

    t = 0.0
    for _ in range(periods):
        for n in range(steps):
            k = 1 + A if n < switch else 1 - B
            k1x, k1v = v, acc(t, x, v, k)
            k2x, k2v = v + h / 2 * k1v, acc(t + h / 2, x + h / 2 * k1x, v + h / 2 * k1v, k)
            k3x, k3v = v + h / 2 * k2v, acc(t + h / 2, x + h / 2 * k2x, v + h / 2 * k2v, k)
            k4x, k4v = v + h * k3v, acc(t + h, x + h * k3x, v + h * k3v, k)
            x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
            v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
            t += h
    return x, v


def test_paper_preset_is_period_2_at_omega_07_from_rest(gd):
    spec = SimulationSpec.from_dict(
        {
            "model": {"omega": 0.7},
            "initial": [0, 0],
            "transient_periods": 600,
            "record_periods": 16,
            "max_period": 8,
        }
    )
    r = gd.simulate(spec)
    assert isinstance(r, SimulationResult)
    assert isinstance(r.motion, MotionPeriodic)
    assert r.motion.period == 2
    assert r.impact == "single-sided"
    p = arrays.poincare(r)
    assert p.shape == (16, 2)
    # Two distinct points, each returning after two periods.
    assert np.linalg.norm(p[0] - p[1]) > 0.1
    assert np.max(np.abs(p[2:] - p[:-2])) < 1e-6
    # An independent integration (RK4, written here) maps the first Poincaré point through
    # one period onto the second and through two periods back onto itself.
    one = rk4_periods(0.7, p[0, 0], p[0, 1], 1)
    assert np.allclose(one, p[1], atol=1e-5), (one, p[1])
    two = rk4_periods(0.7, one[0], one[1], 1)
    assert np.allclose(two, p[0], atol=1e-5), (two, p[0])


def test_time_series_and_spectrum_as_arrays(gd):
    r = gd.simulate(record_periods=8, max_period=4, samples_per_period=32, spectrum=True)
    ts = arrays.time_series(r)
    T = 2 * math.pi / 0.7
    assert ts.tau.shape == ts.x.shape == ts.v.shape == (8 * 32 + 1,)
    assert math.isclose(ts.tau[-1] - ts.tau[0], 8 * T, rel_tol=1e-12)
    # The samples lie within the exact extremes, and the period-instant samples are the
    # Poincaré points.
    assert ts.x.min() >= r.x_min - 1e-12 and ts.x.max() <= r.x_max + 1e-12
    p = arrays.poincare(r)
    assert np.allclose(np.c_[ts.x[32::32], ts.v[32::32]], p, atol=1e-9)
    sp = arrays.spectrum(r)
    assert sp.frequency.shape == sp.amplitude.shape
    # Multiples of Ω, bin k of R = 8 recorded periods at k/8; a period-2 motion has lines
    # only at multiples of 1/2. The amplitudes agree with numpy's FFT of the time series
    # (an independent computation from the returned samples).
    assert np.allclose(sp.frequency[:5], np.arange(5) / 8)
    big = sp.amplitude > 1e-3 * sp.amplitude[1:].max()
    assert np.allclose((sp.frequency[big] * 2) % 1, 0, atol=1e-12), sp.frequency[big]
    n = 8 * 32
    fft = np.abs(np.fft.rfft(ts.x[:n])) / n
    fft[1:] *= 2
    m = min(len(fft), len(sp.amplitude))
    assert np.allclose(sp.amplitude[:m], fft[:m], atol=1e-3 * sp.amplitude.max()), (sp.amplitude[:6], fft[:6])
