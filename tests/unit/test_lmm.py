"""Linear mixed model of the Study 2 mixed design, checked against analytic truths of balanced
designs (cell-mean contrasts, the ANOVA's mean squares) and against the mixed ANOVA."""
import numpy as np
import pandas as pd
import pytest

from stabmargin.stats import mixed_anova, mixed_lmm, run_mixed_lmm

LEVELS = ["Hof", "S", "Ppeak"]
GROUPS = ["fBoS", "dBoS"]
#: cell means μ_gw (cm), rows GROUPS, columns LEVELS: main effects and an interaction
MU = np.array([[-10.0, -12.5, -4.0],
               [-11.0, -13.0, -5.5]])


def simulate(n_participants, both, sd_u=1.0, sd_v=0.5, sd_e=0.3, seed=0):
    """Long table of cell means y = μ_gw + u_p + v_pg + ε (cm).

    ``both``: every participant contributes a case in both groups; otherwise participant i
    is in group i % 2 only (a balanced design with cases = participants).
    """
    rng = np.random.default_rng(seed)
    rows = []
    for i in range(n_participants):
        u = rng.normal(0, sd_u)
        for g, group in enumerate(GROUPS):
            if not both and i % 2 != g:
                continue
            v = rng.normal(0, sd_v)
            for w, level in enumerate(LEVELS):
                rows.append({"participant": f"P{i:03d}", "strategy": group, "fsr_model": level,
                             "mos_cm": MU[g, w] + u + v + rng.normal(0, sd_e)})
    return pd.DataFrame(rows)


def fit(data, **kwargs):
    return mixed_lmm(data, "mos_cm", "fsr_model", "strategy", "participant", **kwargs)


def coefficients(fixed):
    return fixed[fixed["effect"] == "fixed"].set_index("term")["estimate"]


def variances(fixed):
    return fixed[fixed["effect"] == "random"].set_index("term")["estimate"]


@pytest.mark.parametrize("both, random_effects", [(False, "participant"),
                                                  (True, "participant"),
                                                  (True, "participant_and_case")])
def test_balanced_fixed_effects_are_the_cell_mean_contrasts(both, random_effects):
    """In a balanced design GLS equals OLS: with sum-to-zero coding the intercept is the mean
    of the cell means, a main effect a marginal mean minus it, an interaction the cell's
    double difference (levels sorted; the last of each factor is the omitted one)."""
    data = simulate(16, both, seed=3)
    fixed, tests = fit(data, random_effects=random_effects)
    assert (fixed["status"] == "ok").all(), fixed["note"].iloc[0]
    cells = data.groupby(["strategy", "fsr_model"])["mos_cm"].mean().unstack()
    levels, groups = sorted(LEVELS), sorted(GROUPS)  # Hof, Ppeak, S; dBoS, fBoS
    cells = cells.loc[groups, levels].to_numpy()
    grand, rows, cols = cells.mean(), cells.mean(axis=1), cells.mean(axis=0)
    b = coefficients(fixed)
    assert len(b) == 6
    assert b["Intercept (mean of the cell means)"] == pytest.approx(grand, abs=1e-6)
    for w, level in enumerate(levels[:-1]):
        assert b[f"fsr_model[{level}]"] == pytest.approx(cols[w] - grand, abs=1e-6)
        inter = cells[0, w] - rows[0] - cols[w] + grand
        assert b[f"fsr_model[{level}]:strategy[dBoS]"] == pytest.approx(inter, abs=1e-6)
    assert b["strategy[dBoS]"] == pytest.approx(rows[0] - grand, abs=1e-6)
    assert list(tests["source"]) == ["strategy", "fsr_model", "interaction"]
    assert list(tests["df"]) == [1, 2, 2]


def test_reml_variances_are_the_anova_mean_square_estimators():
    """Balanced split plot, one case per participant: REML gives σ² = MS_error (within
    subjects) and σ_u² = (MS_subjects − MS_error)/k whenever that is positive."""
    data = simulate(20, both=False, sd_u=1.0, sd_e=0.4, seed=5)
    k, n, g = len(LEVELS), 20, len(GROUPS)
    y = data.pivot_table(index=["strategy", "participant"], columns="fsr_model",
                         values="mos_cm")[LEVELS]
    groups = y.index.get_level_values("strategy")
    subj = y.mean(axis=1)
    group_of = subj.groupby(groups).transform("mean")
    cell_of = y.groupby(groups).transform("mean")
    resid = y.to_numpy() - subj.to_numpy()[:, None] - cell_of.to_numpy() + group_of.to_numpy()[:, None]
    ms_err = (resid ** 2).sum() / ((k - 1) * (n - g))
    ms_subj = k * ((subj - group_of) ** 2).sum() / (n - g)
    fixed, _ = fit(data, method="reml", random_effects="participant")
    var = variances(fixed)
    assert var["residual variance"] == pytest.approx(ms_err, rel=1e-4)
    assert var["participant intercept variance"] == pytest.approx((ms_subj - ms_err) / k, rel=1e-4)
    ml, _ = fit(data, method="ml", random_effects="participant")
    assert (ml["method"] == "ml").all() and (fixed["method"] == "reml").all()
    assert np.allclose(coefficients(ml), coefficients(fixed), atol=1e-6)  # balanced
    assert variances(ml)["participant intercept variance"] < var["participant intercept variance"]


def test_wald_tests_equal_the_mixed_anova_when_cases_are_participants():
    """With one case per participant the random-intercept model is the split-plot ANOVA's
    (compound symmetry): each Wald χ² is df × the ANOVA's uncorrected F."""
    data = simulate(14, both=False, seed=7)
    _, tests = fit(data, random_effects="participant")
    aov = mixed_anova(data, "mos_cm", "fsr_model", "strategy", "participant").set_index("source")
    for _, row in tests.iterrows():
        assert row["chi2"] / row["df"] == pytest.approx(aov.loc[row["source"], "F"], rel=1e-4)


def test_variances_of_participant_and_case_are_recovered():
    """Every participant in both strategies (as the repeated participants of Study 2), known
    σ_u = 1.0, σ_v = 0.5, σ = 0.3 cm: REML recovers the three variances (tolerances ≈ 2.5
    sampling SEs at 150 participants)."""
    data = simulate(150, both=True, sd_u=1.0, sd_v=0.5, sd_e=0.3, seed=11)
    fixed, _ = fit(data, random_effects="participant_and_case")
    var = variances(fixed)
    assert var["participant intercept variance"] == pytest.approx(1.0, rel=0.3)
    assert var["case intercept variance"] == pytest.approx(0.25, rel=0.3)
    assert var["residual variance"] == pytest.approx(0.09, rel=0.15)
    assert fixed["n_participants"].iloc[0] == 150 and fixed["n_cases"].iloc[0] == 300


def test_a_person_with_both_strategies_is_one_participant_two_cases():
    data = simulate(10, both=False, seed=2)
    extra = data[data["participant"] == "P000"].assign(strategy="dBoS", mos_cm=lambda d: d.mos_cm - 1)
    fixed, tests = run_mixed_lmm(pd.concat([data, extra]), "mos_cm", "fsr_model", "strategy")
    assert (tests["n_participants"] == 10).all() and (tests["n_cases"] == 11).all()
    assert (tests["status"] != "not estimable").all()


def _drop_cell(d):
    return d[~((d.strategy == "dBoS") & (d.fsr_model == "Ppeak"))]


@pytest.mark.parametrize("make, random_effects, reason", [
    (lambda d: d[d.participant == "P000"], "participant", "fewer than two participants"),
    (lambda d: d[d.strategy == "fBoS"], "participant", "two levels"),
    (_drop_cell, "participant_and_case", "empty cell"),
    (lambda d: d[((d.participant == "P000") & (d.strategy == "fBoS"))
                 | ((d.participant == "P001") & (d.strategy == "dBoS"))],
     "participant", "too few observations"),
])
def test_not_estimable_is_reported_with_its_reason(make, random_effects, reason):
    data = make(simulate(8, both=True, seed=4))
    fixed, tests = fit(data, random_effects=random_effects)
    assert len(fixed) == 1 and fixed["estimate"].isna().all()
    assert len(tests) == 3 and tests["chi2"].isna().all() and not tests["significant"].any()
    for t in (fixed, tests):
        assert (t["status"] == "not estimable").all()
        assert t["note"].str.contains(reason).all(), t["note"].iloc[0]


def test_case_variance_needs_a_participant_with_two_cases():
    data = simulate(12, both=False, seed=6)
    _, nested = fit(data, random_effects="participant_and_case")
    assert (nested["status"] == "not estimable").all()
    assert nested["note"].str.contains("two cases").all()
    _, alone = fit(data, random_effects="participant")
    assert (alone["status"] == "ok").all()


def test_a_failing_optimiser_is_reported_not_raised(monkeypatch):
    from statsmodels.regression.mixed_linear_model import MixedLM

    def broken(self, *args, **kwargs):
        raise np.linalg.LinAlgError("Singular matrix")

    monkeypatch.setattr(MixedLM, "fit", broken)
    fixed, tests = fit(simulate(8, both=True, seed=1))
    assert (tests["status"] == "not estimable").all()
    assert fixed["note"].iloc[0] == "fit failed: LinAlgError: Singular matrix"


def test_a_participant_variance_at_zero_is_a_boundary_fit():
    """Participant means made identical: the participant variance is 0 (boundary), the fit is
    reported as such, and its fixed effects are still the cell-mean contrasts."""
    data = simulate(12, both=False, seed=9)
    grand = data.groupby("strategy")["mos_cm"].transform("mean")
    data["mos_cm"] -= data.groupby("participant")["mos_cm"].transform("mean") - grand
    fixed, tests = fit(data, random_effects="participant")
    assert (tests["status"] == "boundary fit").all()
    assert "participant intercept variance estimated at 0" in tests["note"].iloc[0]
    assert variances(fixed)["participant intercept variance"] < 1e-6
    cells = data.groupby(["strategy", "fsr_model"])["mos_cm"].mean().unstack().loc[GROUPS, LEVELS]
    assert coefficients(fixed)["Intercept (mean of the cell means)"] == pytest.approx(
        cells.to_numpy().mean(), abs=1e-6)


def test_unknown_method_or_structure_is_refused():
    data = simulate(6, both=True)
    with pytest.raises(ValueError, match="method"):
        fit(data, method="bayes")
    with pytest.raises(ValueError, match="random_effects"):
        fit(data, random_effects="trial")


def test_lateral_stage_writes_the_model_beside_the_anova_for_every_event():
    """study2.run.event_anovas: P1 (two strategies, repeated participants) gets the mixed ANOVA
    and a fitted LMM of the same cases; quiet stance an LMM row that says why it was not
    fitted; the config's method is used."""
    from stabmargin.config import schema_defaults
    from stabmargin.study2.run import event_anovas

    p1 = simulate(8, both=True, seed=12).assign(event="P1")
    p1["fsr_model"] = p1["fsr_model"].replace({"Ppeak": "Pmid"})
    p1["trial"] = "left_large_" + p1["strategy"]  # one trial per case
    quiet = pd.DataFrame({"participant": np.repeat([f"P{i:03d}" for i in range(8)], 2),
                          "trial": "quiet", "strategy": "quiet", "event": "quiet",
                          "fsr_model": ["Hof", "S"] * 8,
                          "mos_cm": np.tile([15.0, 17.5], 8) + np.linspace(0, 1, 16)})
    cfg = {"statistics": schema_defaults("statistics"), "lateral": schema_defaults("lateral")}
    cfg["lateral"]["lmm"]["method"] = "ml"
    out = event_anovas(pd.concat([p1, quiet], ignore_index=True), cfg)
    assert set(out) == {"anova", "posthoc", "outliers", "lmm", "lmm_tests"}
    tests = out["lmm_tests"].set_index(["event", "source"])
    assert list(out["lmm_tests"].columns[:2]) == ["event", "source"]
    assert tests.loc[("P1", "fsr_model"), "status"] == "ok"
    assert tests.loc[("P1", "fsr_model"), "method"] == "ml"
    assert tests.loc[("P1", "strategy"), "n_participants"] == 8
    assert (out["anova"].query("event == 'P1'")["n"] == 16).all()  # the ANOVA: 16 cases
    assert (tests.loc["quiet", "status"] == "not fitted").all()
    assert (out["lmm"].query("event == 'quiet'")["note"].str.contains("no strategy")).all()


def test_methods_text_names_the_fit_and_the_post_hoc_family():
    from stabmargin.config import schema_defaults
    from stabmargin.report.methods import lateral_statistics_text

    cfg = {"statistics": schema_defaults("statistics"), "lateral": schema_defaults("lateral")}
    reml = lateral_statistics_text(cfg)
    assert "restricted maximum likelihood (REML)" in reml and "nested" in reml
    assert "over all pairs in all strategies together" in reml and "Wald χ²" in reml
    cfg["lateral"]["lmm"] = {"method": "ml", "random_effects": "participant"}
    ml = lateral_statistics_text(cfg)
    assert "maximum likelihood (ML)" in ml and "REML" not in ml and "nested" not in ml
