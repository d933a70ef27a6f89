import numpy as np
import pytest
from scipy import signal

from stabmargin.kinematics.filtering import (butterworth_coefficients, central_difference,
                                             fill_gaps, find_runs, gap_table, lowpass)


@pytest.mark.parametrize("order", [2, 4, 6, 8])
@pytest.mark.parametrize("correct, expected", [(False, 0.5), (True, 2 ** -0.5)])
def test_double_pass_gain_at_cutoff(order, correct, expected):
    """The forward-backward gain |H|² at the cut-off: 0.5 uncorrected, 1/√2 with Winter's
    correction, for every total order (one pass of order/2)."""
    b, a = butterworth_coefficients(6.0, 100.0, order=order, correct_double_pass=correct)
    _, h = signal.freqz(b, a, worN=[6.0], fs=100.0)
    assert abs(h[0]) ** 2 == pytest.approx(expected, rel=1e-9)


def test_filtfilt_gain_on_a_sine_at_cutoff():
    rate, fc = 100.0, 6.0
    t = np.arange(0, 20, 1 / rate)
    x = np.sin(2 * np.pi * fc * t)
    y, _ = lowpass(x, fc, rate)
    mid = slice(300, -300)
    assert np.std(y[mid]) / np.std(x[mid]) == pytest.approx(0.5, rel=0.01)


def test_filter_never_invents_zeros_across_gaps():
    x = np.linspace(1, 2, 200)[:, None] + 5.0
    x[80:90] = np.nan
    y, dropped = lowpass(x, 6.0, 100.0)
    assert np.isnan(y[80:90]).all()
    assert np.nanmin(y) > 5.5 and not dropped.any()


def test_fill_gaps_respects_limit_and_edges():
    t = np.arange(100) / 100
    pts = np.stack([np.sin(t), np.cos(t), t], axis=-1)[:, None, :].repeat(2, axis=1)
    pts[10:15, 0] = np.nan   # short interior gap: filled
    pts[40:70, 1] = np.nan   # long interior gap: kept
    pts[:3, 1] = np.nan      # edge gap: kept
    filled, mask = fill_gaps(pts, max_gap_frames=10)
    assert mask[10:15, 0].all() and not np.isnan(filled[:, 0]).any()
    assert np.isnan(filled[40:70, 1]).all() and np.isnan(filled[:3, 1]).all()
    np.testing.assert_allclose(filled[10:15, 0], np.stack([np.sin(t), np.cos(t), t], -1)[10:15], atol=1e-6)
    gaps = gap_table(pts, ["a", "b"], first_frame=1)
    assert list(gaps["n_frames"]) == [5, 3, 30]
    assert list(gaps["at_edge"]) == [False, True, False]


def test_central_difference_of_a_line():
    x = 3.0 * np.arange(10) / 100.0
    v = central_difference(x, 100.0)
    assert np.isnan(v[[0, -1]]).all()
    np.testing.assert_allclose(v[1:-1], 3.0)


def test_find_runs():
    assert find_runs(np.array([0, 1, 1, 0, 1], bool)) == [(1, 3), (4, 5)]
