"""Bad FSR inputs give one clear error naming the input, before any output is written."""
import argparse

import pandas as pd
import pytest

from stabmargin.study2 import fsr_run as cli
from stabmargin.fsr.parameters import default_config_path, load_params, read_model_config
from stabmargin.fsr.sweep import model_hash, solve_condition, with_start_state


def _run(argv):
    ap = argparse.ArgumentParser()
    cli.add_parser(ap.add_subparsers(dest="command"))
    args = ap.parse_args(argv)
    return args.func(args)


@pytest.mark.parametrize("argv, message", [
    (["--cbar", "5"], r"cbar \[5.0\] not in its grid \[1.0, 1.25, 1.5\]"),
    (["--starts", "0"], "starts per point must be at least 1, got 0"),
])
def test_solve_rejects_points_and_budgets_that_do_not_exist(tmp_path, argv, message):
    out = tmp_path / "batch.csv"
    with pytest.raises(ValueError, match=message):
        _run(["fsr", "solve", "--condition", "S_right", *argv, "--out", str(out)])
    assert not out.exists()


def test_override_of_the_wrong_type_is_an_error():
    with pytest.raises(ValueError, match=r"override 'body.mass_kg' = '75' \(str\) where the model "
                                         r"file has 75.0 \(float\)"):
        read_model_config(None, {"body.mass_kg": "75"})
    assert read_model_config(None, {"ocp.joint_velocity_max_rad_s": None})["ocp"][
        "joint_velocity_max_rad_s"] is None          # "null disables it" stays possible


def _batch(tmp_path, name, cfg, **change):
    row = dict(condition="S_right", category="S''", start_state="none", terminal="thesis",
               cbar=1.0, bound="upper", boundary_m=-0.5, hof_boundary_m=-0.4428, l_B_m=0.4428,
               status="Solve_Succeeded", success=True, model_hash=model_hash(cfg))
    row.update(change)
    path = tmp_path / name
    pd.DataFrame([row]).to_csv(path, index=False)
    return path


def test_combine_refuses_a_batch_of_another_model(tmp_path):
    cfg = load_params().raw
    other = read_model_config(None, {"joints.hip.peak_torque_Nm_per_kg.positive": 1.8})
    assert model_hash(with_start_state(cfg, "lift_only")) == model_hash(cfg)   # rule excluded
    good = _batch(tmp_path, "a.csv", cfg)
    alien = _batch(tmp_path, "b.csv", other, bound="lower")
    out = tmp_path / "fsr"
    with pytest.raises(ValueError, match=r"b.csv: FSR batch of another model"):
        cli.combine([good, alien], out, cfg)
    assert not out.exists() or not any(out.iterdir())


def test_combine_refuses_a_point_twice_and_empty_batches(tmp_path):
    cfg = load_params().raw
    a, b = _batch(tmp_path, "a.csv", cfg), _batch(tmp_path, "b.csv", cfg, boundary_m=-0.6)
    out = tmp_path / "fsr"
    with pytest.raises(ValueError, match=r"a.csv, .*b.csv: point S_right none c̄=1 upper in more "
                                         "than one batch"):
        cli.combine([a, b], out, cfg)
    empty = tmp_path / "empty.csv"
    pd.DataFrame(columns=cli.COLUMNS).to_csv(empty, index=False)
    with pytest.raises(ValueError, match="empty.csv: empty FSR batch"):
        cli.combine([a, empty], out, cfg)
    assert not out.exists() or not any(out.iterdir())
    cli.combine([a], out, cfg)                          # the good batch alone combines
    assert {p.name for p in out.iterdir()} == {"fsr_points.csv", "fsr_continuous.csv",
                                                "fsr_start_states.csv", "fsr_timing.csv"}


def test_bound_that_a_condition_lacks_is_an_error():
    with pytest.raises(ValueError, match=r"condition Pmid: no point with bound \['lower'\]"):
        solve_condition("Pmid", load_params().raw, bounds=["lower"])
    assert default_config_path().is_file()


def test_misspelled_fsr_key_of_the_workflow_config_is_an_error(root):
    import yaml

    from stabmargin.config import validate_config
    cfg = yaml.safe_load((root / "config/config.yaml").read_text())
    cfg["fsr"]["start_state"] = ["free"]           # the key is start_states
    with pytest.raises(ValueError, match="'start_state' was unexpected"):
        validate_config(cfg)
    cfg["fsr"] = {"start_states": ["lift_only"]}    # lateral.fsr_start_state defaults to free
    with pytest.raises(ValueError, match="'free' is not among fsr/start_states"):
        validate_config(cfg)
