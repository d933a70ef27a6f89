"""The stepping decision of a perturbation trial from the feet's displacements."""
import numpy as np
import pytest

from stabmargin.pipeline.trial import stepping


def feet(max_left, final_left, max_right, final_right):
    return {"max_left_foot_displacement_m": max_left, "final_left_foot_displacement_m": final_left,
            "max_right_foot_displacement_m": max_right, "final_right_foot_displacement_m": final_right}


def test_largest_displacement_does_not_depend_on_the_order_of_missing_feet():
    """Python's max(nan, x) is nan but max(x, nan) is x: the result must not hinge on which foot
    was listed first."""
    a = stepping(feet(np.nan, np.nan, 0.12, 0.10), 0.05, "t.c3d", 300)
    b = stepping(dict(reversed(list(feet(np.nan, np.nan, 0.12, 0.10).items()))), 0.05, "t.c3d", 300)
    assert a == b == {"stepped": True, "max_foot_displacement_m": 0.12}
    assert stepping(feet(0.02, 0.01, 0.03, 0.02), 0.05, "t.c3d", 300)["stepped"] is False


def test_no_foot_at_the_end_of_the_window_is_an_error_naming_file_and_frame():
    with pytest.raises(ValueError, match=r"t.c3d: no foot marker seen at the end of the analysis "
                                         r"window \(frame 300\)"):
        stepping(feet(0.1, np.nan, 0.2, np.nan), 0.05, "t.c3d", 300)
