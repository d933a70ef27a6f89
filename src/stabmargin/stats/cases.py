"""Which cases a test uses: complete cases of a repeated-measures design, one case per
participant × between-level, and an explicit outlier rule — each saying whom it dropped."""
from __future__ import annotations

import warnings

import numpy as np
import pandas as pd


def complete_cases(data: pd.DataFrame, dv: str, within: str, subject: str,
                   levels: list | None = None) -> tuple[pd.DataFrame, list]:
    """Keep subjects with a finite value in every level of ``within``.

    Returns the filtered long data and the list of dropped subjects, so the caller can report
    them (an ANOVA silently losing participants is a common, invisible error).
    """
    levels = list(levels) if levels is not None else list(pd.unique(data[within]))
    sub = data[data[within].isin(levels)]
    wide = sub.pivot_table(index=subject, columns=within, values=dv, aggfunc="mean")
    # pivot_table drops a subject whose every value is NaN: it must be dropped here, not kept
    wide = wide.reindex(index=wide.index.union(pd.Index(pd.unique(sub[subject]))),
                        columns=levels)  # union: sorted, as pivot_table's own index
    ok = np.isfinite(wide.to_numpy(dtype=float)).all(axis=1)
    dropped = [s for s, keep in zip(wide.index, ok) if not keep]
    return sub[~sub[subject].isin(dropped)], dropped


def case_ids(data: pd.DataFrame, participant: str = "participant", between: str = "strategy",
             out: str = "case", sep: str = "|") -> pd.DataFrame:
    """Add a subject id that is unique per participant × between-level.

    A participant who used both strategies then counts as one case in each strategy group
    (the thesis' rule for Study 2), and the two cases are never paired with each other.
    """
    data = data.copy()
    data[out] = data[participant].astype(str) + sep + data[between].astype(str)
    return data


def exclude_outliers(data: pd.DataFrame, dv: str, cell: list[str], subject: str,
                     rule: dict | None = None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Apply an explicit outlier rule and report what it removed.

    Parameters
    ----------
    rule : dict or None
        ``None`` or ``{'method': 'none'}`` keeps everything. ``{'method': 'z', 'k': 3.0}``
        flags values with ``|x − mean| / SD > k`` within each ``cell`` (SD with ddof=1).
        A flagged subject is removed from every cell, because a repeated-measures design
        needs complete cases. Note that in a cell of n values |z| ≤ (n − 1)/√n, so e.g.
        k = 3 can never flag anything when n ≤ 10; a ``UserWarning`` says so.

    Returns
    -------
    kept : DataFrame
    report : DataFrame
        One row per flagged value: subject, the cell columns, dv, value, z, rule.
    """
    rule = rule or {"method": "none"}
    cols = [subject, *cell, "dv", "value", "z", "rule"]
    if rule.get("method", "none") == "none":
        return data.copy(), pd.DataFrame(columns=cols)
    if rule["method"] != "z":
        raise ValueError(f"unknown outlier rule {rule['method']!r}; use 'none' or 'z'")
    k = float(rule["k"])
    grouped = data.groupby(cell, observed=True)[dv]
    n_max = int(grouped.count().max())
    if k >= (n_max - 1) / np.sqrt(n_max):
        warnings.warn(f"outlier rule |z| > {k:g} cannot flag anything in cells of at most "
                      f"{n_max} values (max |z| = {(n_max - 1) / np.sqrt(n_max):.2f})",
                      UserWarning, stacklevel=2)
    z = (data[dv] - grouped.transform("mean")) / grouped.transform("std", ddof=1)
    flagged = data.loc[z.abs() > k, [subject, *cell, dv]].rename(columns={dv: "value"})
    report = flagged.assign(dv=dv, z=z[flagged.index], rule=f"|z| > {k:g} within cell")
    kept = data[~data[subject].isin(flagged[subject])].copy()
    return kept, report[cols].reset_index(drop=True)
