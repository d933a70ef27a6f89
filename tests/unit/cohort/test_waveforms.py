import numpy as np
import pytest

from stabmargin.cohort.waveforms import SquareWave, platform_motion

THESIS = {"forward": (0.07, 0.22, 0.73), "backward": (0.09, 0.30, 1.00),
          "left": (0.09, 0.29, 0.96), "right": (0.09, 0.29, 0.96), "large": (0.26, 0.87, 2.90)}


@pytest.mark.parametrize("name", list(THESIS))
def test_square_wave_reaches_the_thesis_magnitudes(name):
    dx, v, a = THESIS[name]
    w = SquareWave(a, v, dx, onset_s=1.0)
    t = np.linspace(0, 4, 400001)
    acc = w.acceleration(t)
    assert set(np.unique(acc)) <= {-a, 0.0, a}
    assert w.velocity(t).max() == pytest.approx(v, abs=1e-9)
    assert w.position(t)[-1] == pytest.approx(max(dx, v * v / a), abs=1e-9)
    # equal and opposite phases: the acceleration integrates to zero, each lasts v / a
    assert np.sum(acc > 0) == pytest.approx(np.sum(acc < 0), rel=1e-3)
    assert np.sum(acc > 0) * (t[1] - t[0]) == pytest.approx(v / a, rel=1e-3)
    # position is the integral of velocity, velocity of acceleration
    assert np.allclose(np.gradient(w.position(t), t), w.velocity(t), atol=1e-4)
    assert np.all(w.position(t[t <= 1.0]) == 0.0)


def test_direction_axes():
    w = SquareWave(0.96, 0.29, 0.09)
    t = np.array([0.0, 0.5, 2.0])
    assert platform_motion(w, "right", t)["pos"][-1, 1] == pytest.approx(-0.09)
    assert platform_motion(w, "backward", t)["pos"][-1, 0] == pytest.approx(-0.09)
    assert not platform_motion(None, None, t)["pos"].any()
