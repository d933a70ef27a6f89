"""Issue 19: force plates decide foot contact where one foot stands on a plate."""
import numpy as np
import pandas as pd
import pytest

from stabmargin.config import load_config
from stabmargin.io.sheets import participant_sheets
from stabmargin.pipeline.participant import process_participant
from stabmargin.stability.contact import plate_contact

# one plate, 0.5 m square from the origin, corners in file order (around the plate)
PLATE = np.array([[[0.5, 0.5, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 0.0], [0.5, 0.0, 0.0]]])
N = 8


def _foot(x, y=0.25):
    """A foot of two markers (heel at x, toe 0.2 m ahead) in every frame, (N, 2, 3)."""
    foot = np.zeros((N, 2, 3))
    foot[:, 0, :2] = [x, y]
    foot[:, 1, :2] = [x + 0.2, y]
    return foot


def test_a_plate_under_one_foot_decides_it_and_the_markers_the_other():
    feet = {"left": _foot(0.1), "right": _foot(0.8)}      # left on the plate, right beside it
    markers = {"left": np.ones(N, bool), "right": np.r_[np.ones(4, bool), np.zeros(4, bool)]}
    loaded = np.r_[np.ones(3, bool), np.zeros(5, bool)][:, None]
    contact, decided = plate_contact(feet, markers, loaded, PLATE)
    assert decided["left"].all() and not decided["right"].any()
    np.testing.assert_array_equal(contact["left"], loaded[:, 0])      # the plate, not markers
    np.testing.assert_array_equal(contact["right"], markers["right"])


def test_two_feet_on_one_plate_fall_back_to_the_markers():
    feet = {"left": _foot(0.05, 0.1), "right": _foot(0.05, 0.4)}
    feet["right"][4:, :, 0] += 1.0                          # the right foot leaves in frame 4
    markers = {"left": np.zeros(N, bool), "right": np.ones(N, bool)}
    contact, decided = plate_contact(feet, markers, np.ones((N, 1), bool), PLATE)
    np.testing.assert_array_equal(decided["left"], np.arange(N) >= 4)
    assert not decided["right"].any()
    np.testing.assert_array_equal(contact["left"], np.arange(N) >= 4)  # plate loaded: True
    np.testing.assert_array_equal(contact["right"], markers["right"])


def test_a_foot_across_the_edge_is_decided_only_while_the_plate_is_loaded():
    feet = {"left": _foot(0.4), "right": _foot(-1.0)}       # heel on, toe off (0.6 > 0.5)
    markers = {"left": np.r_[np.zeros(4, bool), np.ones(4, bool)], "right": np.ones(N, bool)}
    loaded = np.r_[np.ones(4, bool), np.zeros(4, bool)][:, None]
    contact, decided = plate_contact(feet, markers, loaded, PLATE)
    np.testing.assert_array_equal(decided["left"], loaded[:, 0])
    assert contact["left"].all()           # loaded: in contact; unloaded: the markers say so


def test_unseen_markers_do_not_count_and_a_moving_plate_moves_its_outline():
    feet = {"left": _foot(0.1)}
    feet["left"][:, 1] = np.nan                             # only the heel seen: still on it
    feet["left"][:2] = np.nan                               # nothing seen: markers decide
    corners = np.broadcast_to(PLATE, (N, 1, 4, 3)).copy()
    corners[6:, :, :, 0] += 1.0                             # the plate has moved away
    contact, decided = plate_contact(feet, {"left": np.ones(N, bool)}, np.zeros((N, 1), bool),
                                     corners)
    np.testing.assert_array_equal(decided["left"], [False, False, True, True, True, True,
                                                    False, False])
    np.testing.assert_array_equal(contact["left"], ~decided["left"])


@pytest.fixture(scope="module")
def walk(root):
    """The real BTK walk (two plates) processed with and without plate-decided contact."""
    import os
    cwd = os.getcwd()
    os.chdir(root)  # the configuration's paths are relative to the checkout
    try:
        cfg = load_config(root / "config/config.plugin_gait.yaml")
        person, trials = participant_sheets(cfg["dataset"], "BTK01")
        on = process_participant(cfg, person, trials)
        cfg["force_plates"]["contact_from_plates"] = False
        off = process_participant(cfg, person, trials)
    finally:
        os.chdir(cwd)
    return on, off


def test_on_the_real_walk_plates_decide_some_frames_and_change_only_those(walk):
    on, off = walk
    qc_on, qc_off = on["qc"].set_index("trial").loc["walk"], off["qc"].set_index("trial").loc["walk"]
    ts_on = on["timeseries"].query("trial == 'walk' and model == 'WFM'")
    ts_off = off["timeseries"].query("trial == 'walk' and model == 'WFM'")
    for side in ("left", "right"):
        decided = qc_on[f"contact_plate_decided_frames_{side}"]
        agree = qc_on[f"contact_plate_agree_frames_{side}"]
        assert 20 <= decided <= 200 and 0 < agree <= decided   # a stance on a plate: 0.2-2 s
        assert qc_off[f"contact_plate_decided_frames_{side}"] == 0
        changed = int((ts_on[f"contact_{side}"].to_numpy() != ts_off[f"contact_{side}"].to_numpy()).sum())
        assert changed == decided - agree                      # nothing else moved
    assert isinstance(on["forceplates"], pd.DataFrame) and len(on["forceplates"])
