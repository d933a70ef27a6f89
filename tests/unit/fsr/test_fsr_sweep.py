"""FSR outputs: Hof's FSR, task list, continuous spline, failed points, CLI batch + combine."""
import argparse
import warnings

import numpy as np
import pandas as pd
import pytest

from stabmargin.study2 import fsr_run as cli
from stabmargin.fsr.continuous import continuous_fsr
from stabmargin.fsr.hof import hof_boundary
from stabmargin.fsr.sweep import fsr_chains, fsr_tasks, plan_starts, run_fsr, solve_condition
from stabmargin.fsr.guesses import resample_to_mesh
from stabmargin.fsr.parameters import load_params


@pytest.fixture(scope="module")
def params():
    return load_params()


def test_hof_fsr_is_exact(params):
    """xCoM = c + cdot/omega0 lands exactly on the right (upper) / left (lower) BoS boundary."""
    l_b, w0 = params.bos_width_m, params.omega0_per_s
    b_r = -0.5 * params.foot_width_m
    cbar = np.random.default_rng(0).uniform(0, 1.5, 50)
    c = b_r + cbar * l_b
    for bound, edge in (("upper", b_r), ("lower", b_r + l_b)):
        cdot = w0 * hof_boundary(cbar, l_b, bound)
        assert np.abs(c + cdot / w0 - edge).max() < 1e-15
    assert l_b == pytest.approx(params.stance_width_m + params.foot_width_m)


def test_study_has_27_nlps(params):
    tasks = fsr_tasks(params.raw)
    assert len(tasks) == 27
    assert {t[0] for t in tasks if t[2] == "lower"} == {"S_left", "S_right"}


def test_chains_cover_every_nlp_once_longest_first(params):
    """Independent warm-start sweeps: every NLP in exactly one chain; the three conditions that
    start in double support (two NLP structures per point) are scheduled first."""
    chains = fsr_chains(params.raw)
    covered = [t for c, b in chains for t in fsr_tasks(params.raw, [c]) if b is None or t[2] in b]
    assert sorted(covered) == sorted(fsr_tasks(params.raw))
    assert [c for c, _ in chains[:3]] == ["S", "Pmid", "Ppeak"]
    assert ("S_left", ["upper"]) in chains and ("S_left", ["lower"]) in chains


def test_parallel_run_equals_serial_run(params):
    """The pool returns the rows of the serial run, in the same order (max_iter 3: only the
    bookkeeping is under test, every point may fail)."""
    cfg = load_params().raw
    cfg["ocp"]["ipopt"]["max_iter"] = 3
    kw = dict(conditions=("S_right",), cbars=[1.0], n_starts=1)
    serial, pooled = run_fsr(cfg, workers=1, **kw), run_fsr(cfg, workers=2, **kw)
    keys = ["condition", "cbar", "bound", "status", "iterations", "objective"]
    assert [[r[k] for k in keys] for r in serial] == [[r[k] for k in keys] for r in pooled]
    assert [(r["condition"], r["bound"]) for r in serial] == \
        [("S_right", "lower"), ("S_right", "upper")]


def test_start_budget_counts_both_structures():
    """n starts per point in all: the DS-phase structure's share comes out of the same budget."""
    assert plan_starts(3, neighbour=True, trial=False, ds_available=True) == \
        (["neighbour", "interp"], 1)
    assert plan_starts(3, neighbour=False, trial=False, ds_available=False) == \
        (["interp", "interp_short", "interp_long"], 0)
    assert plan_starts(1, neighbour=False, trial=False, ds_available=True) == (["interp"], 0)
    assert plan_starts(4, neighbour=True, trial=True, ds_available=True, ds_starts=2) == \
        (["trial", "neighbour"], 2)
    for n in range(1, 7):
        for nb in (False, True):
            names, n_ds = plan_starts(n, nb, False, True)
            assert len(names) + n_ds == n and len(names) >= 1


def test_continuous_fsr_leaves_out_failed_points():
    cb = [0.0, 0.25, 0.5, 0.75, 1.0]
    rows = [dict(condition="S", bound="upper", cbar=c, boundary_m=-0.5 * c - 0.02, success=True)
            for c in cb]
    out = continuous_fsr(rows, 0.443, 0.01, conditions=("S",))
    assert len(out["cbar"]) == 101 and out["cbar"][-1] == pytest.approx(1.0)
    assert np.allclose(out["S"], -0.5 * out["cbar"] - 0.02, atol=1e-12)   # linear data, exact
    assert np.allclose(out["Hof"], -out["cbar"] * 0.443)
    rows[2].update(success=False, boundary_m=99.0)   # a failed point with garbage must not leak
    with pytest.warns(UserWarning, match="failed points left out"):
        out = continuous_fsr(rows, 0.443, 0.01, conditions=("S",))
    gap = (out["cbar"] > 0.25 + 1e-9) & (out["cbar"] < 0.75 - 1e-9)
    assert np.isnan(out["S"][gap]).all()       # never bridged across the failed point
    assert np.allclose(out["S"][~gap], -0.5 * out["cbar"][~gap] - 0.02, atol=1e-12)
    rows[0].update(success=False)   # a failed end point: no extrapolation below cbar = 0.25
    with pytest.warns(UserWarning, match="NaN outside converged"):
        out = continuous_fsr(rows, 0.443, 0.01, conditions=("S",))
    assert np.isnan(out["S"][:25]).all() and np.isfinite(out["S"][25]) and \
        np.isnan(out["S"][26:75]).all() and np.isfinite(out["S"][75:]).all()


def test_continuous_fsr_is_shape_preserving():
    """Monotone boundary points with a kink: PCHIP stays monotone and between neighbouring
    points; the thesis' not-a-knot cubic overshoots (so the check can tell them apart)."""
    cb = [0.0, 0.25, 0.5, 0.75, 1.0]
    y = [0.0, -0.01, -0.02, -0.30, -0.31]
    rows = [dict(condition="S", bound="upper", cbar=c, boundary_m=b, success=True)
            for c, b in zip(cb, y)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        pchip = continuous_fsr(rows, 0.443, 0.01, conditions=("S",))
        cubic = continuous_fsr(rows, 0.443, 0.01, conditions=("S",), interpolant="cubic")
    grid = pchip["cbar"]
    assert np.all(np.diff(pchip["S"]) <= 1e-15)
    assert np.allclose(pchip["S"][::25], y, atol=1e-15)
    for a, b, ya, yb in zip(cb, cb[1:], y, y[1:]):
        inside = (grid >= a) & (grid <= b)
        assert pchip["S"][inside].min() >= yb - 1e-15 and pchip["S"][inside].max() <= ya + 1e-15
    assert cubic["S"].max() > 1e-3 or np.any(np.diff(cubic["S"]) > 1e-4)   # overshoot
    with pytest.raises(ValueError, match="interpolant 'akima'"):
        continuous_fsr(rows, 0.443, interpolant="akima")


def test_resample_trial_to_mesh():
    t = np.linspace(0, 3.0, 301)
    y = np.column_stack([np.sin(t), t ** 2])
    mesh = np.linspace(0.0, 1.5, 29)
    r = resample_to_mesh(t, y, mesh)
    assert r.shape == (29, 2)
    assert np.allclose(r[:, 0], np.sin(mesh * 2.0), atol=1e-6)   # time axis scaled to the mesh
    assert r[0, 1] == pytest.approx(0.0) and r[-1, 1] == pytest.approx(9.0)


def test_failed_point_is_marked_and_excluded(params):
    cfg = load_params().raw
    cfg["ocp"]["ipopt"]["max_iter"] = 2
    rows = solve_condition("S_right", cfg, cbars=[1.0], bounds=["upper"], n_starts=1)
    assert len(rows) == 1 and not rows[0]["success"]
    assert np.isnan(rows[0]["boundary_m"]) and rows[0]["winning_start"] == ""
    # the constraint the least-violating start could not meet, with its violation
    label, value = rows[0]["worst_constraint"].split(" (")
    assert label and float(value.rstrip(")")) == pytest.approx(rows[0]["max_violation"], rel=1e-2)


def test_cli_solve_batch_and_combine(tmp_path):
    ap = argparse.ArgumentParser()
    cli.add_parser(ap.add_subparsers(dest="command"))
    out = tmp_path / "batch.csv"
    args = ap.parse_args(["fsr", "solve", "--condition", "S_right", "--cbar", "1.0",
                          "--bound", "upper", "--starts", "1", "--out", str(out)])
    code = args.func(args)
    df = pd.read_csv(out)
    assert list(df.columns) == cli.COLUMNS and len(df) == 1
    row = df.iloc[0]
    assert code == (0 if row["success"] else 3)
    if row["success"]:
        assert row["status"] == "Solve_Succeeded" and row["defect_max"] < 1e-6
        assert row["omega0_per_s"] == 2.74
        assert row["boundary_m"] == pytest.approx(row["rel_velocity_m_s"] / 2.74)
    args = ap.parse_args(["fsr", "combine", str(out), "--out-dir", str(tmp_path / "fsr")])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert args.func(args) == 0
    pts = pd.read_csv(tmp_path / "fsr" / "fsr_points.csv")
    cont = pd.read_csv(tmp_path / "fsr" / "fsr_continuous.csv")
    assert len(pts) == 1 and {"cbar", "Hof", "S", "Pmid", "Ppeak", "l_B_m"} <= set(cont.columns)
    assert cont["S"].isna().all()    # no S points in this batch: never invented


@pytest.mark.parametrize("cbar, contact", [(0.25, "ds"), (1.0, "ds"), (1.25, "ss")])
def test_reference_configuration(params, cbar, contact):
    from stabmargin.fsr.guesses import reference_configuration
    from stabmargin.fsr.model import Model, relative_angles
    m = Model(params)
    q = reference_configuration(m, cbar, contact)
    c = np.asarray(m.f_com(q, np.zeros(5), np.zeros(5))[0]).ravel()
    assert (c[0] + 0.5 * params.foot_width_m) / params.bos_width_m == pytest.approx(cbar, abs=1e-9)
    th = np.asarray(relative_angles(q)).ravel()
    assert np.all(th >= params.rom_lo) and np.all(th <= params.rom_hi)
    pts = np.asarray(m.f_points(q))
    z_edges = pts[1, [m.point_names.index("edge_l_a"), m.point_names.index("edge_l_b")]]
    if contact == "ds":
        assert np.abs(np.asarray(m.f_phi(q))).max() < 1e-9
    else:
        assert z_edges.min() >= 0.001


def test_left_stance_beyond_rom_is_reported(params):
    """In double support the left ankle's eversion range (0.34 rad) caps cbar near 1.07."""
    from stabmargin.fsr.guesses import reference_configuration
    from stabmargin.fsr.model import Model
    with pytest.raises(RuntimeError, match="no reference configuration"):
        reference_configuration(Model(params), 1.25, "ds")
