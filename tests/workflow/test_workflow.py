"""The Snakemake workflow: lint, dry run, a small end-to-end run, and bad input."""
import os
import re
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
import yaml

from stabmargin.viz.rerun_common import verify_rrd

from .conftest import ENV, snakemake



def test_lint_is_clean(root):
    result = snakemake(root, "--lint")
    assert "Lints for" not in result.stdout + result.stderr


def test_dry_run_lists_the_jobs_of_the_main_job(workdir):
    out = snakemake(workdir, "-n", "--configfile", "config/config.yaml").stdout
    assert "process_participant" in out and "simulate_cohort" in out
    assert re.search(r"^process_participant\s+10$", out, re.M), out
    assert re.search(r"^fsr_trial_guess\s+1$", out, re.M), out  # the thesis' trial guess
    # one job per warm-start chain and start-state rule: S, Pmid, Ppeak under each of the three
    # rules, and both boundaries of S' and S'' (single support: no rule applies)
    assert re.search(r"^fsr_solve\s+13$", out, re.M), out
    # beyond the thesis: the time-resolved FSR (one chain per anchor, rule free) and the
    # subject-specific FSRs (10 participants x S, Pmid, Ppeak x rule free)
    assert re.search(r"^fsr_surface_chain\s+2$", out, re.M), out
    assert re.search(r"^fsr_subject_solve\s+30$", out, re.M), out


def test_fsr_jobs_are_the_packages_warm_start_chains(workdir):
    """One fsr_solve job per chain of stabmargin.fsr.sweep.fsr_chains, the double-support ones
    once per start-state rule, the single-support ones (S', S'') once."""
    from stabmargin.fsr.parameters import load_params
    from stabmargin.fsr.sweep import fsr_chains, starts_on_both_feet
    cfg = load_params().raw
    out = snakemake(workdir, "-n", "--configfile", "config/config.yaml").stdout
    jobs = set(re.findall(r"wildcards: chain=(\S+)", out))
    expected = set()
    for c, bounds in fsr_chains(cfg):
        if starts_on_both_feet(c, cfg):
            expected |= {f"{c}.{rule}" for rule in ("free", "lift_only", "foot_at_rest")}
        else:
            expected.add(f"{c}_{bounds[0]}")
    assert jobs == expected and len(jobs) == 13


def test_plugin_gait_example_end_to_end(pig_run):
    workdir = pig_run
    results = workdir / "results/plugin_gait/study1"
    outcomes = pd.read_parquet(results / "trial_outcomes.parquet")
    qc = pd.read_parquet(results / "qc.parquet")
    assert set(outcomes["participant"]) == {"BTK01", "PYCGM01"}
    assert set(outcomes["model"]) == {"WFM", "NAr", "HTP", "CoMp", "PiG"}
    assert outcomes["mos_ml_mean_m"].notna().all()
    assert {"n_gaps_filled", "n_gaps_left", "cfg_cutoff_hz"} <= set(qc.columns)
    assert (workdir / "results/plugin_gait/logs/study1/participants/BTK01.log").exists()
    recordings = workdir / "reports/plugin_gait/recordings"
    assert sorted(p.name for p in (recordings / "PYCGM01").glob("*.rrd")) == ["stair_descent.rrd", "static.rrd"]
    verify_rrd(*sorted(recordings.glob("*/*.rrd")))
    # Snakemake's own report works on the run
    snakemake(workdir, "--configfile", "config/config.plugin_gait.yaml", "--report", "smk-report.html")
    assert (workdir / "smk-report.html").stat().st_size > 10_000
    # a second run has nothing to do
    assert "Nothing to be done" in snakemake(workdir, "-n", "--configfile",
                                             "config/config.plugin_gait.yaml").stdout + \
        snakemake(workdir, "-n", "--configfile", "config/config.plugin_gait.yaml").stderr


def test_bad_sheet_rows_are_reported_together_before_any_job(workdir):
    sheet = workdir / "data/real/trials.tsv"
    sheet.write_text(sheet.read_text()
                     + "BTK01\tgone\tbtk-pig/nope.c3d\tgait\t\t\ttrue\t\n"
                     + "NOBODY\twalk2\tbtk-pig/PiG_Motion-FlatFoot-Full.c3d\tgait\t\t\ttrue\t\n")
    result = snakemake(workdir, "--cores", "1", "--configfile", "config/config.plugin_gait.yaml",
                       check=False)
    text = result.stdout + result.stderr
    assert result.returncode != 0
    assert "row 6" in text and "nope.c3d" in text and "row 7" in text and "NOBODY" in text
    assert not (workdir / "results").exists()


def test_unreadable_trial_fails_cleanly_with_no_partial_output(workdir):
    (workdir / "data/real/btk-pig/PiG_Motion-FlatFoot-Full.c3d").write_bytes(b"")
    result = subprocess.run([sys.executable, "-m", "stabmargin", "process", "--config",
                             "config/config.plugin_gait.yaml", "--participant", "BTK01",
                             "--out-dir", "out"], cwd=workdir, env=ENV, capture_output=True, text=True)
    assert result.returncode == 1
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "PiG_Motion-FlatFoot-Full.c3d" in lines[0]
    assert not (workdir / "out").exists()


def test_reduced_main_job_end_to_end(reduced_run):
    """The main job on 3 simulated participants: cohort, trial chain, statistics, FSR, lateral
    MoS, recordings, report."""
    results = reduced_run / "results/ci"
    anova = pd.read_csv(results / "study1/anova.csv")
    assert set(anova["direction"]) == {"forward", "backward", "left", "right"}
    assert (anova["n"] == 3).all()
    points = pd.read_csv(results / "fsr/fsr_points.csv")
    assert set(points["condition"]) == {"S", "S_left", "S_right", "Pmid", "Ppeak"}
    # one complete FSR per start-state rule; the rule applies to double-support starts only
    rules = ["free", "lift_only", "foot_at_rest"]
    assert list(dict.fromkeys(points["start_state"])) == rules
    for rule in rules:
        mine = points[points["start_state"] == rule]
        assert set(mine["condition"]) == {"S", "S_left", "S_right", "Pmid", "Ppeak"}
    single = points[points["condition"].isin(["S_left", "S_right"])]
    assert single.groupby(["condition", "bound", "cbar"])["boundary_m"].nunique(dropna=False).max() == 1
    by_rule = pd.read_csv(results / "fsr/fsr_start_states.csv")
    assert {"hof_cm", "free_cm", "lift_only_cm", "foot_at_rest_cm"} <= set(by_rule.columns)
    assert len(by_rule) == len(points) // 3
    continuous = pd.read_csv(results / "fsr/fsr_continuous.csv")
    assert list(dict.fromkeys(continuous["start_state"])) == rules
    sensitivity = pd.read_csv(results / "lateral/table_6_3_start_states.csv")
    assert {f"mos_cm_{r}" for r in rules} <= set(sensitivity.columns)
    assert (pd.read_csv(results / "lateral/mos.csv")["start_state"] == "free").all()
    converged = points[points["status"] == "Solve_Succeeded"]
    assert (converged["max_violation"] < 1e-6).all() and (converged["defect_max"] < 1e-6).all()
    # wall times live apart from the results (reruns give identical result tables)
    timing = pd.read_csv(results / "fsr/fsr_timing.csv")
    assert "wall_time_s" not in points and len(timing) == len(points)
    assert (timing["wall_time_s"].fillna(0) >= 0).all()
    starts = [e for log in points["start_log"].dropna() for e in log.split(";")]
    assert starts and all(e.rsplit(":", 1)[-1] in ("ok", "failed") for e in starts)
    mos = pd.read_csv(results / "lateral/mos.csv")
    assert set(mos["event"]) == {"P1", "P2", "quiet"}
    hof = mos[mos["fsr_model"] == "Hof"]
    assert hof["mos_cm"].notna().mean() > 0.9
    index = (results / "reports/index.html").read_text()
    assert "These data are simulated" in index and "Table 4.3" in index
    assert "Feasible stability regions beside Hof" in index and "Table 6.3" in index
    assert "Start-state rule" in index and "Table 6.3 under each start-state rule" in index
    assert "FSR boundaries under each start-state rule" in index and "joint_velocity_max_rad_s" in index
    fsr_recordings = sorted((results / "reports/recordings/fsr").glob("*.rrd"))
    # one recording per solution: S'/S'' rows repeat under every rule but are solved once
    is_single = converged["condition"].isin(["S_left", "S_right"])
    n_solutions = (~is_single).sum() + len(converged[is_single].drop_duplicates(["condition", "bound", "cbar"]))
    assert len(fsr_recordings) == n_solutions
    assert "recordings/fsr/" in index
    # every recording of the run loads in this Rerun version
    verify_rrd(*sorted((results / "reports/recordings").glob("*/*.rrd")))
    # quiet + 16 small + 4 large per participant (the static calibration trial is not recorded)
    assert len(list((results / "reports/recordings").glob("P0*/*.rrd"))) == 3 * (1 + 16 + 4)


def test_the_time_resolved_fsr_passes_through_the_thesis_instants(reduced_run):
    """fsr_surface.csv at P1/P2 holds the Pmid/Ppeak points of fsr_points.csv (the same NLPs and
    starts: equal to the solver's round-off), and ξ(t) is evaluated at the frames of the
    event-based ξ, with the same values there."""
    results = reduced_run / "results/ci"
    surface = pd.read_csv(results / "fsr/fsr_surface.csv")
    assert surface["platform_time_s"].nunique() == 5 and (surface["start_state"] == "free").all()
    assert surface["success"].all() and (surface["max_violation"] < 1e-6).all()
    points = pd.read_csv(results / "fsr/fsr_points.csv")
    points = points[points["start_state"] == "free"]
    for instant, condition in (("P1", "Pmid"), ("P2", "Ppeak")):
        mine = surface[surface["instant"] == instant].set_index("cbar")["boundary_m"]
        thesis = points[points["condition"] == condition].set_index("cbar")["boundary_m"]
        assert len(mine) == 2
        assert (mine - thesis.loc[mine.index]).abs().max() < 1e-9, instant
    series = pd.read_csv(results / "lateral/xi_series.csv")
    mos = pd.read_csv(results / "lateral/mos.csv")
    keys = ["participant", "trial", "event"]
    events = series[series["event"].isin(["P1", "P2"])].merge(
        mos[mos["fsr_model"].isin(["Pmid", "Ppeak"])], on=keys, suffixes=("", "_event"))
    assert len(events) == 2 * mos[mos["event"] == "P1"][["participant", "trial"]].drop_duplicates().shape[0]
    assert (events["frame"] == events["frame_event"]).all()
    both = events["xi_cm"].notna() | events["mos_cm"].notna()
    assert ((events.loc[both, "xi_cm"] - events.loc[both, "mos_cm"]).abs() < 1e-9).all()
    summary = pd.read_csv(results / "lateral/xi_summary.csv")
    assert {"xi_min_cm", "xi_min_time_s", "frames_defined"} <= set(summary.columns)
    assert (results / "lateral/figure_fsr_surface.svg").exists()
    assert (results / "lateral/figure_xi_series.svg").exists()
    xi_recordings = sorted((results / "reports/recordings/xi").glob("*.rrd"))
    assert len(xi_recordings) == summary[["participant", "trial"]].drop_duplicates().shape[0] == 12
    verify_rrd(*xi_recordings)


def test_subject_specific_fsrs_of_the_reduced_run(reduced_run):
    """One FSR per participant (S, Pmid, Ppeak), scaled to the body in bodies.csv, and the
    comparison tables of the lateral analysis."""
    results = reduced_run / "results/ci"
    bodies = pd.read_csv(results / "fsr/subjects/bodies.csv")
    people = pd.read_csv(results / "cohort/participants.tsv", sep="\t")
    assert list(bodies["participant"]) == list(people["participant"])
    assert (bodies[["height_m", "mass_kg"]].to_numpy() == people[["height_m", "mass_kg"]].to_numpy()).all()
    assert bodies["bos_width_m"].between(0.2, 0.5).all() and (bodies["n_trials"] == 4).all()
    points = pd.read_csv(results / "fsr/subjects/fsr_points.csv")
    assert set(points["condition"]) == {"S", "Pmid", "Ppeak"}
    for pid, own in points.groupby("participant"):
        body = bodies.set_index("participant").loc[pid]
        assert np.allclose(own["l_B_m"], body["bos_width_m"]) and np.allclose(own["omega0_per_s"], body["omega0_per_s"])
    converged = points[points["status"] == "Solve_Succeeded"]
    assert len(converged) >= 0.8 * (points["status"] != "defined").sum()
    assert (converged["max_violation"] < 1e-6).all()
    for name in ("mos_subject", "subject_specific", "table_subject_specific", "strategy_effect_subject"):
        assert (results / f"lateral/{name}.csv").exists(), name
    effect = pd.read_csv(results / "lateral/strategy_effect_subject.csv")
    assert set(effect["fsr"]) == {"generic", "own"}


@pytest.mark.parametrize("change, reruns, untouched", [
    ({"lateral": {"strategy_threshold_m": 0.031}}, {"lateral_mos", "report"},
     {"process_participant", "record_participant", "study1_statistics", "fsr_solve"}),
    ({"statistics": {"alpha": 0.01}}, {"study1_statistics", "lateral_mos", "report"},
     {"process_participant", "record_participant", "fsr_solve"}),
    # the FSR's trial guess is read from a processed trial (config.ci.yaml): it follows
    ({"preprocessing": {"cutoff_hz": 5.0}},
     {"process_participant", "fsr_trial_guess", "fsr_solve", "report"}, {"fsr_model"}),
])
def test_a_config_change_reruns_only_the_stages_that_read_it(reduced_run, tmp_path, change,
                                                             reruns, untouched):
    """Each stage gets its slice of the configuration (config.STAGE_SECTIONS): a dry run after a
    change of one section plans the stages that read it, and no other."""
    extra = tmp_path / "change.yaml"
    extra.write_text(yaml.safe_dump(change))
    out = snakemake(reduced_run, "-n", "--cores", "2", "--configfile", "config/config.yaml",
                    "config/config.ci.yaml", str(extra)).stdout
    planned = set(re.findall(r"^\s*(?:local)?rule (\w+):", out, flags=re.M))  # grouped jobs are indented
    assert reruns <= planned, (reruns - planned, out[-2000:])
    assert not untouched & planned, untouched & planned


def test_a_changed_definition_file_reruns_the_stages_that_read_it(reduced_run):
    """The marker set and the segment model are declared inputs: an edited marker set reruns the
    participants (dry run: nothing is written), an edited segment model also the statistics."""
    args = ("-n", "--cores", "2", "--configfile", "config/config.yaml", "config/config.ci.yaml")
    assert "Nothing to be done" in snakemake(reduced_run, *args).stdout
    for name, rules in (("config/markersets/thesis.yaml", {"process_participant"}),
                        ("config/segment_models/winter_variants.yaml",
                         {"process_participant", "study1_statistics", "lateral_mos"})):
        path = reduced_run / name
        before, text = path.stat(), path.read_text()
        # Snakemake reruns on a newer input only if its content changed (it compares checksums)
        path.write_text(text + "# edited\n")
        try:
            out = snakemake(reduced_run, *args).stdout
        finally:
            path.write_text(text)
            os.utime(path, (before.st_atime, before.st_mtime))
        for rule in rules:
            assert f"rule {rule}:" in out, (name, rule)
        assert f"Updated input files: {name}" in out
