"""Configuration values that would give silently wrong numbers are refused by validation, with
the key named (issue 16): a non-positive gravity (MoS of -inf), a zero leg factor (division by
zero), reversed onset-fit fractions, a misspelled key."""
import pytest
import yaml

from stabmargin.config import validate_config

BAD_CONFIG = {
    "gravity zero": ({"stability": {"gravity_m_s2": 0}}, "stability/gravity_m_s2"),
    "gravity negative": ({"stability": {"gravity_m_s2": -9.81}}, "stability/gravity_m_s2"),
    "leg factor zero": ({"stability": {"leg_factor_ml": 0}}, "stability/leg_factor_ml"),
    "step threshold zero": ({"stability": {"step_threshold_m": 0}}, "stability/step_threshold_m"),
    "reversed onset fractions": ({"stability": {"onset_fit_fractions": [0.7, 0.25]}},
                                 "stability/onset_fit_fractions: [0.7, 0.25] must rise"),
    "misspelled key": ({"stability": {"window": 2.0}}, "Additional properties"),
    "odd filter order": ({"preprocessing": {"filter_order": 3}}, "preprocessing/filter_order"),
}


@pytest.mark.parametrize("case", sorted(BAD_CONFIG))
def test_bad_configuration_is_refused_naming_the_key(root, case):
    change, message = BAD_CONFIG[case]
    cfg = yaml.safe_load((root / "config/config.yaml").read_text())
    for section, values in change.items():
        cfg.setdefault(section, {}).update(values)
    with pytest.raises(ValueError) as err:
        validate_config(cfg)
    assert message in str(err.value)


def test_the_bundled_configurations_are_valid(root):
    for name in ("config.yaml", "config.plugin_gait.yaml"):
        validate_config(yaml.safe_load((root / "config" / name).read_text()))
