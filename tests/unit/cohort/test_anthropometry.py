"""The truth CoM is the simulated body's own: de Leva's links on the skeleton, the same mass
distribution the dynamics integrates, independent of the pipeline's segment model."""
from __future__ import annotations

import numpy as np
import pytest

from stabmargin.cohort import anthropometry as anth
from stabmargin.cohort.body import Body
from stabmargin.cohort.generate import truth_com
from stabmargin.cohort.models import sagittal_chain
from stabmargin.cohort.skeleton import compose, neutral_pose

BODY = Body(1.78, 74.0, 0.26, "M", (0.006, -0.003, -0.008, 0.012), 0.25)


@pytest.mark.parametrize("sex", ["F", "M"])
def test_de_leva_mass_fractions_sum_to_one(sex):
    """Table 4 as entered: the 16 links of each sex make up the body to the table's rounding."""
    assert sum(anth.table(name, sex)[0] for name in anth.LINKS) == pytest.approx(1.0, abs=2e-4)
    assert sum(anth.link_masses(70.0, sex).values()) == pytest.approx(70.0, abs=1e-12)


def _pose(n=40):
    pose = neutral_pose(BODY, n)
    t = np.linspace(0.0, 1.0, n)
    pose.theta_leg, pose.theta_hat = 0.04 * np.sin(5 * t), 0.2 * np.sin(3 * t)
    pose.arm_flex = {"left": 0.5 * t, "right": 0.5 * t}
    return pose


def test_truth_com_equals_an_independent_sum_over_the_links():
    lms, _ = compose(BODY, _pose(), np.zeros((40, 2)))
    com, links = truth_com(BODY, lms)
    masses = anth.link_masses(BODY.mass_kg, BODY.sex)
    for i in range(len(com)):                          # plain loops, one frame at a time
        moment, total = np.zeros(3), 0.0
        for name, (prox, dist) in anth.LINKS.items():
            frac = anth.DE_LEVA_1996[name.replace("_left", "").replace("_right", "")]["M"][1]
            point = lms[prox][i] * (1.0 - frac) + lms[dist][i] * frac
            moment, total = moment + masses[name] * point, total + masses[name]
        np.testing.assert_allclose(com[i], moment / total, rtol=0, atol=1e-12)


def test_truth_com_is_the_sagittal_dynamics_own_com():
    """The sagittal chain's CoM (from its integrated coordinates) and the 3-D skeleton's link
    sum agree: one mass distribution. Tolerance 0.1 mm (x), 0.5 mm (z): the 3-D legs are also
    tilted in the frontal plane by the stance width (cos φ ≈ 0.9995 of the leg's length)."""
    pose = _pose()
    lms, _ = compose(BODY, pose, np.zeros((40, 2)))
    com, _ = truth_com(BODY, lms)
    chain = sagittal_chain([BODY] * 40)
    q = np.stack([pose.theta_leg, pose.theta_hat, pose.theta_hat - pose.arm_flex["left"]], 1)
    x, z = chain.com(q)
    ankle = 0.5 * (lms["ankle_left"] + lms["ankle_right"])
    np.testing.assert_allclose(x, com[:, 0] - ankle[:, 0], rtol=0, atol=1e-4)
    np.testing.assert_allclose(z, com[:, 2] - ankle[:, 2], rtol=0, atol=5e-4)
    assert np.ptp(x) > 0.02                            # the pose really moved the CoM
