"""`python -m stabmargin`: exit statuses and error messages."""
import yaml

from stabmargin.cli import main


def test_failed_fsr_points_give_exit_status_3(tmp_path):
    """The workflow's fsr_solve rule tells "some points failed" (3, recorded in the CSV) from a
    crash by the exit status, so main must pass the stage's status through."""
    from stabmargin.fsr.parameters import default_config_path
    cfg = yaml.safe_load(default_config_path().read_text())
    cfg["ocp"]["ipopt"]["max_iter"] = 2
    model = tmp_path / "model.yaml"
    model.write_text(yaml.safe_dump(cfg))
    out = tmp_path / "points.csv"
    code = main(["fsr", "solve", "--config", str(model), "--condition", "S_right", "--cbar", "1.0",
                 "--bound", "upper", "--starts", "1", "--out", str(out)])
    assert code == 3 and out.exists()


def test_error_message_keeps_its_quotes(tmp_path, capsys):
    code = main(["fsr", "run", "--out-dir", str(tmp_path), "--conditions", "Foo"])
    assert code == 1
    assert "error: unknown condition 'Foo'" in capsys.readouterr().err
