"""ξ(t): the adjusted lateral MoS at every frame of a large leftward trial, from the onset to the
end of the analysis window, against the time-resolved FSR at the trial's own platform time
(beyond the thesis, which evaluated ξ at P1 and P2 only).

The trial's platform time maps its own waveform onto the model's: the trial's onset, P1 and P2
(``stability.events.platform_events``, as the event-based ξ uses them) go to the model
waveform's 0, t_P1 and t_P2 (piecewise linear in between), and after P2 the platform time runs
with the trial's clock up to the end of the model's deceleration; from then on the platform is
at rest, which the surface's last instant describes. So at the P1 and P2 frames ξ(t) uses the
surface's P1 and P2 instants, which are the Pmid and Ppeak conditions, and it equals the
event-based ξ there (up to the solver tolerance of the two solves).
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from stabmargin.stability.events import platform_events
from stabmargin.study2.analysis import adjusted_mos, normalised_com


def platform_time(time_s: np.ndarray, onset: int, p1: int, p2: int, t_p1_s: float,
                  t_p2_s: float, end_s: float) -> np.ndarray:
    """The trial's platform time (s after the model waveform's onset) at each sample.

    Parameters
    ----------
    time_s : (n,) sample times, s.
    onset, p1, p2 : sample indices of the trial's onset, P1 and P2 (onset <= p1 <= p2).
    t_p1_s, t_p2_s, end_s : the model waveform's P1, P2 and end of deceleration, s.

    Returns
    -------
    (n,) platform time, s: 0 at the onset (and before it), t_p1_s at P1, t_p2_s at P2, then
    the trial's time since P2 added, never past ``end_s``.
    """
    t = np.asarray(time_s, float)
    knots_t = [t[onset], t[p1], t[p2]]
    knots_tau = [0.0, t_p1_s, t_p2_s]
    keep = np.concatenate([[True], np.diff(knots_t) > 0])  # P1 on the onset sample: no slope
    tau = np.interp(t, np.array(knots_t)[keep], np.array(knots_tau)[keep])
    after = t > t[p2]
    tau[after] = t_p2_s + (t[after] - t[p2])
    return np.clip(tau, 0.0, end_s)


def trial_xi_series(ts: pd.DataFrame, surface, model_l_b_m: float, omega0_rad_s: float,
                    onset_frame: int, window_s: float, anchors: dict[str, float], end_s: float,
                    ids: dict) -> pd.DataFrame:
    """ξ(t) of one trial (its WFM time series) from the onset to the end of the window.

    Parameters
    ----------
    ts : the trial's time series (frame, time_s, com_y_m, com_vy_rel_m_s, lateral_right_y_m,
        lateral_left_y_m, platform_vy_m_s).
    surface : callable (c̄, platform time s) -> boundary (m) for the model's BoS width
        (``fsr.surface.BoundarySurface``).
    model_l_b_m : the FSR model's BoS width, m: a trial's boundary is the model's in BoS widths
        times the trial's own width (as for the event-based ξ).
    omega0_rad_s : the participant's ω0, 1/s.
    onset_frame, window_s : the trial's onset (C3D frame) and analysis window, s.
    anchors : {"P1": t_P1, "P2": t_P2} of the model waveform, s; ``end_s`` its end.
    ids : identifying columns (participant, trial, start_state, strategy).

    Returns
    -------
    One row per frame: frame, time_s (since the onset), platform_time_s, event (P1/P2 at those
    frames, else ""), c_bar, l_b_m, xcom_velocity_m, boundary_m, xi_cm.
    """
    ts = ts.sort_values("frame")
    frame = ts["frame"].to_numpy()
    t = ts["time_s"].to_numpy(float)
    onset = int(np.searchsorted(frame, onset_frame))
    rate = 1.0 / np.median(np.diff(t))
    stop = min(onset + int(round(window_s * rate)) + 1, len(ts))
    events = platform_events(ts["platform_vy_m_s"].to_numpy(), onset, stop)
    tau = platform_time(t, onset, events["P1"], events["P2"], anchors["P1"], anchors["P2"],
                        end_s)
    window = slice(onset, stop)
    c_bar, l_b = normalised_com(ts["com_y_m"].to_numpy()[window],
                                ts["lateral_right_y_m"].to_numpy()[window],
                                ts["lateral_left_y_m"].to_numpy()[window])
    v = ts["com_vy_rel_m_s"].to_numpy()[window]
    boundary = surface(c_bar, tau[window]) / model_l_b_m * l_b
    event = np.full(stop - onset, "", dtype=object)
    for name, i in events.items():
        event[i - onset] = name
    return pd.DataFrame({**ids, "frame": frame[window], "time_s": t[window] - t[onset],
                         "platform_time_s": tau[window], "event": event, "c_bar": c_bar,
                         "l_b_m": l_b, "xcom_velocity_m": v / omega0_rad_s,
                         "boundary_m": boundary,
                         "xi_cm": 100 * adjusted_mos(c_bar, v, omega0_rad_s, boundary)})


def xi_summary(series: pd.DataFrame) -> pd.DataFrame:
    """Per trial: the minimum of ξ(t) (cm) and its time after the onset (s), ξ at P1 and P2, and
    the frames where ξ(t) is defined (the surface is NaN where its points failed)."""
    keys = ["start_state", "participant", "trial", "strategy"]
    rows = []
    for key, g in series.groupby(keys, sort=True):
        ok = g.dropna(subset=["xi_cm"])
        at = {e: g.loc[g["event"] == e, "xi_cm"] for e in ("P1", "P2")}
        low = ok.loc[ok["xi_cm"].idxmin()] if len(ok) else None
        rows.append({**dict(zip(keys, key)),
                     "xi_min_cm": float(low["xi_cm"]) if low is not None else np.nan,
                     "xi_min_time_s": float(low["time_s"]) if low is not None else np.nan,
                     "xi_min_platform_time_s": float(low["platform_time_s"]) if low is not None
                     else np.nan,
                     "xi_P1_cm": float(at["P1"].iloc[0]) if len(at["P1"]) else np.nan,
                     "xi_P2_cm": float(at["P2"].iloc[0]) if len(at["P2"]) else np.nan,
                     "frames": len(g), "frames_defined": len(ok)})
    return pd.DataFrame(rows)


def xi_strategy_table(summary: pd.DataFrame) -> pd.DataFrame:
    """Mean ± SD over trials of min ξ(t), its time, and ξ at P1/P2, per start-state rule and
    strategy."""
    cols = ["xi_min_cm", "xi_min_time_s", "xi_P1_cm", "xi_P2_cm"]
    g = summary.groupby(["start_state", "strategy"])
    out = g[cols].agg(["mean", "std"])
    out.columns = [f"{c}_{s}" for c, s in out.columns]
    return out.join(g.size().rename("n")).reset_index()


__all__ = ["platform_time", "trial_xi_series", "xi_strategy_table",
           "xi_summary"]
