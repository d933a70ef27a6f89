"""Statistics core, checked against computations that do not use pingouin."""
import numpy as np
import pandas as pd
import pytest
from scipy import stats as sps
from scipy.linalg import helmert
from statsmodels.stats.anova import AnovaRM

from stabmargin.io.tables import write_csv_atomic
from stabmargin.stats import (case_ids, complete_cases, exclude_outliers, format_f,
                              mixed_anova, mixed_posthoc, pairwise_bonferroni,
                              rm_anova_oneway, run_mixed_design)

LEVELS = ["WFM", "NAr", "HTP", "CoMp"]


def long_from_wide(wide: np.ndarray, levels=LEVELS, prefix="p") -> pd.DataFrame:
    n, k = wide.shape
    return pd.DataFrame({"participant": np.repeat([f"{prefix}{i:02d}" for i in range(n)], k),
                         "model": np.tile(levels[:k], n), "y": wide.ravel()})


def sample(cov, n, seed, means=(0.0, 0.3, 0.5, 1.2)):
    rng = np.random.default_rng(seed)
    return rng.multivariate_normal(np.asarray(means[:len(cov)]), cov, size=n)


NONSPHERICAL = np.diag([0.05, 0.5, 2.0, 8.0]) + 0.02
SPHERICAL = 0.5 * np.eye(4) + 0.5


def gg_epsilon_numpy(wide: np.ndarray) -> float:
    """GG epsilon from the covariance of orthonormal (Helmert) contrasts."""
    k = wide.shape[1]
    s = np.cov(wide @ helmert(k).T, rowvar=False)
    return np.trace(s) ** 2 / ((k - 1) * np.trace(s @ s))


def mauchly_numpy(wide: np.ndarray) -> tuple[float, float]:
    """Mauchly's W and its first-order (Bartlett) chi-square p.

    pingouin, like R's mauchly.test, adds a second-order term to p; so p is compared loosely.
    """
    n, k = wide.shape
    p = k - 1
    s = np.cov(wide @ helmert(k).T, rowvar=False)
    w = np.linalg.det(s) / (np.trace(s) / p) ** p
    chi2 = -(n - 1 - (2 * p ** 2 + p + 2) / (6 * p)) * np.log(w)
    return w, sps.chi2.sf(chi2, p * (p + 1) / 2 - 1)


@pytest.mark.parametrize("cov, seed", [(NONSPHERICAL, 1), (SPHERICAL, 2)])
def test_rm_anova_matches_statsmodels_and_numpy(cov, seed):
    wide = sample(cov, 12, seed)
    data = long_from_wide(wide)
    res = rm_anova_oneway(data, "y", "model", "participant", correction="always")
    ref = AnovaRM(data, "y", "participant", within=["model"]).fit().anova_table.iloc[0]
    assert res["F"] == pytest.approx(ref["F Value"], abs=1e-6)
    assert res["p"] == pytest.approx(ref["Pr > F"], abs=1e-6)
    assert (res["df1"], res["df2"]) == (ref["Num DF"], ref["Den DF"])
    eps = gg_epsilon_numpy(wide)
    assert res["epsilon_gg"] == pytest.approx(eps, abs=1e-6)
    p_gg = sps.f.sf(ref["F Value"], eps * ref["Num DF"], eps * ref["Den DF"])
    assert res["p_corrected"] == pytest.approx(p_gg, abs=1e-6)
    assert res["p_report"] == res["p_corrected"]
    w, p_m = mauchly_numpy(wide)
    assert res["mauchly_W"] == pytest.approx(w, abs=1e-6)
    assert res["mauchly_p"] == pytest.approx(p_m, rel=5e-3, abs=1e-4)


def test_effect_sizes_from_sums_of_squares():
    wide = sample(NONSPHERICAL, 10, 3)
    res = rm_anova_oneway(long_from_wide(wide), "y", "model", "participant")
    n, k = wide.shape
    grand = wide.mean()
    ss_model = n * ((wide.mean(axis=0) - grand) ** 2).sum()
    ss_subj = k * ((wide.mean(axis=1) - grand) ** 2).sum()
    ss_err = ((wide - grand) ** 2).sum() - ss_model - ss_subj
    assert res["eta2_partial"] == pytest.approx(ss_model / (ss_model + ss_err), abs=1e-9)
    assert res["eta2_generalised"] == pytest.approx(ss_model / (ss_model + ss_subj + ss_err),
                                                    abs=1e-9)


def test_auto_policy_corrects_only_non_spherical_data():
    bad = rm_anova_oneway(long_from_wide(sample(NONSPHERICAL, 20, 4)), "y", "model",
                          "participant", correction="auto")
    good = rm_anova_oneway(long_from_wide(sample(SPHERICAL, 20, 5)), "y", "model",
                           "participant", correction="auto")
    assert bad["mauchly_p"] < 0.05 and bad["sphericity_corrected"]
    assert bad["F_report"] == format_f(bad["F"], bad["df1_corrected"], bad["df2_corrected"])
    assert good["mauchly_p"] >= 0.05 and not good["sphericity_corrected"]
    assert good["F_report"].startswith("F(3, 57) = ")
    never = rm_anova_oneway(long_from_wide(sample(NONSPHERICAL, 20, 4)), "y", "model",
                            "participant", correction="never")
    assert not never["sphericity_corrected"] and never["p_report"] == never["p"]
    with pytest.raises(ValueError, match="correction"):
        rm_anova_oneway(long_from_wide(sample(SPHERICAL, 5, 5)), "y", "model", "participant",
                        correction="sometimes")


def test_auto_policy_follows_the_sphericity_alpha():
    """The auto policy corrects exactly when Mauchly's p is below sphericity_alpha."""
    data = long_from_wide(sample(SPHERICAL, 20, 5))
    mauchly_p = rm_anova_oneway(data, "y", "model", "participant")["mauchly_p"]
    assert 0.05 <= mauchly_p < 1
    below = rm_anova_oneway(data, "y", "model", "participant", sphericity_alpha=mauchly_p / 2)
    above = rm_anova_oneway(data, "y", "model", "participant",
                            sphericity_alpha=min(1.0, mauchly_p * 1.01))
    assert not below["sphericity_corrected"] and above["sphericity_corrected"]
    assert above["p_report"] == above["p_corrected"] and below["p_report"] == below["p"]


def test_two_levels_equal_squared_paired_t():
    wide = sample(np.eye(2), 9, 13)
    res = rm_anova_oneway(long_from_wide(wide, LEVELS[:2]), "y", "model", "participant")
    t = sps.ttest_rel(wide[:, 0], wide[:, 1])
    assert res["F"] == pytest.approx(t.statistic ** 2, rel=1e-9)
    assert res["p"] == pytest.approx(t.pvalue, rel=1e-9)
    assert res["epsilon_gg"] == 1.0 and not res["sphericity_corrected"]
    assert res["F_report"].startswith("F(1, 8) = ")


def test_format_f():
    assert format_f(118.6123, 1.4512, 13.0449) == "F(1.45, 13.04) = 118.6"
    assert format_f(2.24651, 3, 27) == "F(3, 27) = 2.25"


def test_bonferroni_is_raw_p_times_comparisons_capped():
    wide = sample(NONSPHERICAL, 10, 6, means=(0.0, 0.1, 1.0, 3.0))
    data = long_from_wide(wide)
    post = pairwise_bonferroni(data, "y", "model", "participant", levels=LEVELS)
    assert len(post) == 6
    assert list(zip(post["A"], post["B"]))[:3] == [("WFM", "NAr"), ("WFM", "HTP"),
                                                   ("WFM", "CoMp")]
    for _, row in post.iterrows():
        a, b = wide[:, LEVELS.index(row["A"])], wide[:, LEVELS.index(row["B"])]
        ref = sps.ttest_rel(a, b)
        assert row["T"] == pytest.approx(ref.statistic, abs=1e-9)
        assert row["p_unc"] == pytest.approx(ref.pvalue, abs=1e-9)
        assert row["p_bonf"] == pytest.approx(min(1.0, 6 * ref.pvalue), abs=1e-12)
        assert row["significant"] == (row["p_bonf"] < 0.05)
    assert (post["p_bonf"] == 1.0).any()  # the cap is exercised (NaN-free fixture)


def test_complete_cases_drops_and_reports():
    data = long_from_wide(sample(SPHERICAL, 6, 7))
    data.loc[3, "y"] = np.nan
    kept, dropped = complete_cases(data, "y", "model", "participant")
    assert dropped == ["p00"] and "p00" not in set(kept["participant"])
    assert rm_anova_oneway(kept, "y", "model", "participant")["n"] == 5
    assert rm_anova_oneway(data, "y", "model", "participant")["n"] == 5


# ---------------------------------------------------------------- mixed design
def mixed_fixture(sizes=(7, 5), k=3, seed=8):
    rng = np.random.default_rng(seed)
    cov = np.diag([0.2, 1.0, 3.0][:k]) + 0.3
    blocks, rows = [], []
    for g, n in enumerate(sizes):
        shift = (-1) ** g * 0.7 * np.arange(k)  # group × model interaction
        x = rng.multivariate_normal(np.array([0.0, 0.8, 1.5][:k]) + shift, cov, n)
        blocks.append(x)
        for i in range(n):
            for j in range(k):
                rows.append({"participant": f"s{i:02d}", "strategy": f"g{g}",
                             "fsr": f"m{j}", "y": x[i, j]})
    return blocks, case_ids(pd.DataFrame(rows), "participant", "strategy")


def split_plot_numpy(blocks):
    """F, p and pooled-covariance GG epsilon via orthonormal contrasts (multivariate form)."""
    k = blocks[0].shape[1]
    h = helmert(k).T
    ys = [b @ h for b in blocks]
    n_g = np.array([len(b) for b in blocks])
    n, g = n_g.sum(), len(blocks)
    y_all = np.vstack(ys)
    ss_within = n * (y_all.mean(axis=0) ** 2).sum()
    ss_inter = sum(m * ((y.mean(axis=0) - y_all.mean(axis=0)) ** 2).sum()
                   for m, y in zip(n_g, ys))
    resid = np.vstack([y - y.mean(axis=0) for y in ys])
    ss_err = (resid ** 2).sum()
    df_err = (k - 1) * (n - g)
    f_w = ss_within / (k - 1) / (ss_err / df_err)
    f_i = ss_inter / ((k - 1) * (g - 1)) / (ss_err / df_err)
    s = resid.T @ resid / (n - g)
    eps = np.trace(s) ** 2 / ((k - 1) * np.trace(s @ s))
    # Between: one-way ANOVA of subject totals / sqrt(k) is the between-subject stratum.
    f_b, p_b = sps.f_oneway(*[b.sum(axis=1) for b in blocks])
    return {"within": (f_w, sps.f.sf(f_w, k - 1, df_err),
                       sps.f.sf(f_w, eps * (k - 1), eps * df_err)),
            "interaction": (f_i, sps.f.sf(f_i, (k - 1) * (g - 1), df_err),
                            sps.f.sf(f_i, eps * (k - 1) * (g - 1), eps * df_err)),
            "between": (f_b, p_b), "eps": eps}


@pytest.mark.parametrize("sizes, ss_type", [((6, 6), 3), ((7, 5), 2)])
def test_mixed_anova_matches_split_plot_decomposition(sizes, ss_type):
    blocks, data = mixed_fixture(sizes)
    res = mixed_anova(data, "y", "fsr", "strategy", "case", correction="always",
                      ss_type=ss_type)
    ref = split_plot_numpy(blocks)
    by = res.set_index("source")
    for source, key in [("fsr", "within"), ("interaction", "interaction")]:
        f, p, p_gg = ref[key]
        assert by.loc[source, "F"] == pytest.approx(f, abs=1e-6)
        assert by.loc[source, "p"] == pytest.approx(p, abs=1e-6)
        assert by.loc[source, "p_corrected"] == pytest.approx(p_gg, abs=1e-6)
        assert by.loc[source, "epsilon_gg"] == pytest.approx(ref["eps"], abs=1e-6)
    assert by.loc["strategy", "F"] == pytest.approx(ref["between"][0], abs=1e-6)
    assert by.loc["strategy", "p"] == pytest.approx(ref["between"][1], abs=1e-6)
    assert by.loc["fsr", "n"] == sum(sizes)


def test_mixed_anova_type3_matches_ols_on_contrasts():
    """Type III within effect = sum over orthonormal contrasts of the OLS intercept SS
    under sum-to-zero coding of the groups (statsmodels anova_lm typ=3)."""
    import statsmodels.formula.api as smf
    from statsmodels.stats.anova import anova_lm
    blocks, data = mixed_fixture((8, 4, 5), seed=11)
    res = mixed_anova(data, "y", "fsr", "strategy", "case", correction="always")
    by = res.set_index("source")
    y = np.vstack(blocks) @ helmert(3).T
    groups = np.repeat(["g0", "g1", "g2"], [8, 4, 5])
    ss = ss_err = 0.0
    for c in range(y.shape[1]):
        fit = smf.ols("v ~ C(g, Sum)", pd.DataFrame({"v": y[:, c], "g": groups})).fit()
        table = anova_lm(fit, typ=3)
        ss += table.loc["Intercept", "sum_sq"]
        ss_err += table.loc["Residual", "sum_sq"]
    df_err = 2 * (17 - 3)
    f = (ss / 2) / (ss_err / df_err)
    eps = split_plot_numpy(blocks)["eps"]
    assert by.loc["fsr", "F"] == pytest.approx(f, abs=1e-6)
    assert by.loc["fsr", "p"] == pytest.approx(sps.f.sf(f, 2, df_err), abs=1e-6)
    assert by.loc["fsr", "p_corrected"] == pytest.approx(
        sps.f.sf(f, 2 * eps, df_err * eps), abs=1e-6)
    assert by.loc["fsr", "eta2_partial"] == pytest.approx(ss / (ss + ss_err), abs=1e-9)
    type2 = mixed_anova(data, "y", "fsr", "strategy", "case", ss_type=2).set_index("source")
    assert abs(type2.loc["fsr", "F"] - f) > 1e-3  # unbalanced: the two types really differ
    assert type2.loc["interaction", "F"] == pytest.approx(by.loc["interaction", "F"])


def test_case_ids_make_one_case_per_strategy():
    df = pd.DataFrame({"participant": ["P1", "P1", "P2"], "strategy": ["fBoS", "dBoS", "fBoS"]})
    assert list(case_ids(df)["case"]) == ["P1|fBoS", "P1|dBoS", "P2|fBoS"]


def test_mixed_posthoc_runs_for_significant_sources():
    blocks, data = mixed_fixture((8, 8), seed=9)
    aov = mixed_anova(data, "y", "fsr", "strategy", "case")
    post = mixed_posthoc(data, "y", "fsr", "strategy", "case", aov)
    sig = set(aov.loc[aov["significant"], "source"])
    assert ("fsr" in sig) == (post["effect"] == "fsr").any()
    assert ("interaction" in sig) == (post["effect"] == "interaction").any()
    within = post[post["effect"] == "fsr"]
    if len(within):
        assert np.allclose(within["p_bonf"], np.minimum(1, within["p_unc"] * 3))


def test_interaction_simple_effects_are_corrected_as_one_family():
    """The simple effects of a significant interaction (3 pairs in each of 2 groups) are one
    family of 6: p_bonf equals statsmodels' Bonferroni over all 6 raw p values together (the
    per-group correction of the old code multiplied by 3), and p_unc is the raw paired t-test."""
    from statsmodels.stats.multitest import multipletests
    blocks, data = mixed_fixture((8, 8), seed=9)
    aov = mixed_anova(data, "y", "fsr", "strategy", "case")
    assert aov.set_index("source").loc["interaction", "significant"]  # the fixture's premise
    post = mixed_posthoc(data, "y", "fsr", "strategy", "case", aov)
    simple = post[post["effect"] == "interaction"]
    assert len(simple) == 6
    raw = [sps.ttest_rel(block[:, i], block[:, j]).pvalue
           for block in blocks for i, j in [(0, 1), (0, 2), (1, 2)]]
    assert np.allclose(np.sort(simple["p_unc"]), np.sort(raw), rtol=1e-9)
    expected = multipletests(simple["p_unc"], method="bonferroni")[1]
    assert np.allclose(simple["p_bonf"], expected, rtol=1e-12)
    assert (simple["significant"] == (expected < 0.05)).all()
    assert (simple["family_size"] == 6).all()
    # the within main effect is its own family of 3
    within = post[post["effect"] == "fsr"]
    assert (within["family_size"] == 3).all()
    assert np.allclose(within["p_bonf"], multipletests(within["p_unc"], method="bonferroni")[1])


def test_outlier_rule_reports_and_removes_whole_case():
    _, data = mixed_fixture((10, 10), seed=10)
    idx = data.index[(data["case"] == "s03|g0") & (data["fsr"] == "m1")][0]
    data.loc[idx, "y"] = 1e3
    kept, report = exclude_outliers(data, "y", ["strategy", "fsr"], "case",
                                    {"method": "z", "k": 2.5})
    assert list(report["case"]) == ["s03|g0"]
    assert report["z"].iloc[0] > 2.5 and "s03|g0" not in set(kept["case"])
    with pytest.warns(UserWarning, match="cannot flag"):
        exclude_outliers(data, "y", ["strategy", "fsr"], "case", {"method": "z", "k": 3.0})
    kept_all, none = exclude_outliers(data, "y", ["strategy", "fsr"], "case", None)
    assert len(kept_all) == len(data) and none.empty


def test_run_mixed_design_counts_both_strategy_cases_and_reports_outliers():
    _, data = mixed_fixture((6, 6), seed=12)
    data = data.drop(columns="case")
    # Every sNN id occurs in both groups, i.e. is two cases; plant an outlier in s05 of g1.
    # (k = 2: with n = 6 a cell's |z| cannot exceed 5/√6 ≈ 2.04.)
    data.loc[(data.participant == "s05") & (data.strategy == "g1") & (data.fsr == "m2"),
             "y"] = 50.0
    rule = {"method": "z", "k": 2.0}
    anova, posthoc, excluded = run_mixed_design(data, "y", "fsr", "strategy",
                                                outlier_rule=rule)
    assert list(excluded["case"]) == ["s05|g1"] and excluded["value"].iloc[0] == 50.0
    assert (anova["n"] == 11).all()
    anova_all, _, none = run_mixed_design(data, "y", "fsr", "strategy")
    assert none.empty and (anova_all["n"] == 12).all()
    assert set(posthoc.columns) >= {"effect", "group", "A", "B", "p_bonf"}


def test_write_csv_atomic_leaves_no_temp(tmp_path):
    out = write_csv_atomic(pd.DataFrame({"a": [1]}), tmp_path / "sub" / "x.csv")
    assert out.read_text() == "a\n1\n"
    assert [p.name for p in out.parent.iterdir()] == ["x.csv"]


def test_with_fewer_cases_than_levels_mauchly_is_not_made_and_auto_corrects():
    """Mauchly's W needs n >= k; with 3 participants and 4 levels pingouin returns W ~ 1e-17 and
    a spurious p < 0.05. The test is not made (NaN), 'auto' applies GG's epsilon (computed
    here from the double-centred covariance, independently of pingouin), and 2 cases are an
    error naming the outcome, not a ZeroDivisionError."""
    rng = np.random.default_rng(1)
    y = rng.normal(size=(3, 4)) + np.arange(4)
    data = pd.DataFrame([{"participant": f"P{i}", "model": "ABCD"[j], "y": y[i, j]}
                         for i in range(3) for j in range(4)])
    res = rm_anova_oneway(data, "y", "model", "participant")
    assert np.isnan(res["mauchly_W"]) and np.isnan(res["mauchly_p"])
    s = np.cov(y, rowvar=False)
    c = s - s.mean(0) - s.mean(1)[:, None] + s.mean()
    eps = np.trace(c) ** 2 / (3 * np.sum(c * c))
    assert res["epsilon_gg"] == pytest.approx(eps, rel=1e-9)
    assert res["sphericity_corrected"] and res["df1_corrected"] == pytest.approx(3 * eps)
    assert rm_anova_oneway(data, "y", "model", "participant", correction="never")[
        "sphericity_corrected"] is False
    with pytest.raises(ValueError, match="ANOVA of y: 2 complete case"):
        rm_anova_oneway(data[data["participant"] != "P0"], "y", "model", "participant")


def test_complete_cases_drops_a_subject_whose_every_value_is_missing():
    """A participant whose reference model had a gap in every trial of a direction has NaN
    errors for every model. Old code: pivot_table left that participant out of its table, so it
    was not dropped and its NaN rows reached the ANOVA (ZeroDivisionError in pingouin)."""
    from stabmargin.stats import complete_cases

    data = pd.DataFrame({"participant": ["a"] * 3 + ["b"] * 3 + ["c"] * 3,
                         "model": ["x", "y", "z"] * 3,
                         "rms_m": [1.0, 2.0, 3.0, 1.5, 2.5, 3.5, np.nan, np.nan, np.nan]})
    kept, dropped = complete_cases(data, "rms_m", "model", "participant")
    assert dropped == ["c"] and set(kept["participant"]) == {"a", "b"}
