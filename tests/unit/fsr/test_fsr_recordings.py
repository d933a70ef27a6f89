"""FSR solution recordings: the stored solution reproduces its FSR point, and the .rrd verifies."""
import numpy as np
import pandas as pd
import pytest

from stabmargin.study2.fsr_run import save_solutions
from stabmargin.fsr.sweep import solve_condition
from stabmargin.fsr.model import Model
from stabmargin.fsr.parameters import load_params
from stabmargin.viz.fsr_solutions import record_solutions, solution_arrays
from stabmargin.viz.rerun_common import verify_rrd


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    params = load_params()
    rows = solve_condition("S_right", params.raw, cbars=[1.0], bounds=["upper"], n_starts=1)
    assert rows[0]["success"], rows[0]["status"]
    out = tmp_path_factory.mktemp("solutions")
    save_solutions(rows, out)
    return Model(params), rows[0], out


def test_stored_solution_starts_on_its_fsr_point_and_ends_at_rest_in_the_foot(solved):
    model, row, out = solved
    sol = np.load(out / "S_right_upper_1.00.npz")
    a = solution_arrays(model, sol["t"], sol["X"])
    assert a["c_bar"][0] == pytest.approx(row["cbar"], abs=1e-9)
    assert a["xcom_velocity_m"][0] == pytest.approx(row["boundary_m"], abs=1e-9)
    half_foot = 0.5 * model.p.foot_width_m
    assert abs(a["com"][-1, 0] - a["points"]["platform"][-1, 0]) <= half_foot
    assert abs(a["cop"][-1] - a["points"]["platform"][-1, 0]) <= half_foot + 1e-6


def test_fsr_recording_verifies(solved, tmp_path):
    model, row, out = solved
    grid = np.linspace(0, 1, 11)
    continuous = pd.DataFrame({"cbar": grid, "l_B_m": 0.4428, "Hof": -grid * 0.4428})
    index = record_solutions(model, list(out.glob("*.npz")), continuous, tmp_path)
    assert [r["file"] for r in index] == ["S_right_upper_1.00.rrd"]
    verify_rrd(tmp_path / "S_right_upper_1.00.rrd")
