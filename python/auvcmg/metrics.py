"""The run metrics of the Python side, in one module (the Rust side's are `fmu_host::metrics`):

- the figures of the claims table (`claims_metrics`, docs/CLAIMS.md, auvcmg.claims);
- the chattering figures (`chatter_metrics`), for the claims and the campaign;
- one row of campaign metrics (`run_metrics`, auvcmg.campaign).

They take a recorded closed-loop run (the structured array of `auvcmg.loop.run_closed_loop`
/ `auvcmg.loop.simulate`) and share the settling rule (`settle_time`: the first sample below
the threshold after the last one at or above it) and the total variation rates.

Campaign row (`run_metrics`). All figures are taken on the recorded samples (every
`record_dt`, 10 ms by default), so times (settling, saturation, singular) have that
resolution, except the chattering columns:

- `tv_tau_d`, `tv_tau_d_worst4` (N m/s): total variation per second of `tau_d`,
  `sum_k sum_axes |tau_d(t_k) - tau_d(t_{k-1})| / duration`, over `[t_settle, T]` and as the
  worst 4 s window `[t_i, t_i + 4]` with `t_i >= t_settle`; `tv_dd_cmd`, `tv_dd_cmd_worst4`
  (rad/s^2) the same for the four `delta_dot_cmd`. Sampled at EVERY communication step (the
  `fine` record of `auvcmg.loop.simulate`, 1 ms), with `t_settle` the settling time of those
  samples (docs/GAINS.md "Chattering"; the study tool and the claims compute the same).
  NaN when the run does not settle (or, without a fine record, from the recorded samples).

Failure: a run fails for the first of these reasons that applies (all of them are in
`fail_reasons`):
- `fmu_error`: an FMI call raised (the FMU refused a step, initialisation failed, ...);
- `nan`: a recorded output is not finite;
- `singular`: the steering's singular flag rose (|det(C Theta)| < sing_eps, the damped
  inverse engaged) at some sample;
- `not_settled`: ||xi_e|| >= settle (0.01) at some sample at or after `settle_by` (20 s;
  when the run is shorter, the final sample is the window).
"""

import math
from typing import Dict, Iterable, Optional

import numpy as np

from .campaign.sampling import REACH

REASONS = ("fmu_error", "nan", "singular", "not_settled")
SETTLE = 0.01  # ||xi_e|| threshold of the issue
WINDOW = 4.0  # s, the worst-window length of the chattering metric


def vec(res, prefix, n):
    """The columns `prefix[1..n]` of a record as an (samples, n) array."""
    return np.stack([res[f"{prefix}[{i + 1}]"] for i in range(n)], axis=1)


def settle_time(t, nxi, settle=SETTLE):
    """Time of the first sample below `settle` after the last one at or above it (0 if none
    is above, inf if the last one is)."""
    above = np.nonzero(nxi >= settle)[0]
    if len(above) == 0:
        return 0.0
    if above[-1] == len(t) - 1:
        return math.inf
    return float(t[above[-1] + 1])


def total_variation_rates(t, x, t_a, window=WINDOW):
    """`(mean, worst)` total variation per second of the rows of `x` (summed over columns)
    over `[t_a, T]` and over the worst full window `[t_i, t_i + window]`, `t_i >= t_a` on the
    sample grid (the whole remainder when it is shorter than a window). NaN if `t_a` is not
    finite or nothing is left."""
    nan = float("nan")
    if len(t) < 2 or not np.isfinite(t_a):
        return nan, nan
    cum = np.concatenate([[0.0], np.cumsum(np.sum(np.abs(np.diff(x, axis=0)), axis=1))])
    a = int(np.searchsorted(t, t_a - 1e-9, side="left"))
    last = len(t) - 1
    if a >= last:
        return nan, nan
    mean = float((cum[last] - cum[a]) / (t[last] - t[a]))
    i = np.arange(a, last + 1)
    j = np.searchsorted(t, t[i] + window + 1e-9, side="right") - 1
    full = (t[j] - t[i]) >= window - 1e-9
    if not np.any(full):
        return mean, mean
    i, j = i[full], j[full]
    worst = float(np.max((cum[j] - cum[i]) / (t[j] - t[i])))
    return mean, worst


def chatter_metrics(res, settle=SETTLE, nan_is_above=True):
    """The chattering columns (module doc) from a record with `time`, `ctrl.tau_d[1..3]`,
    `ctrl.delta_dot_cmd[1..4]` and `ctrl.q_e[1..3]`.

    `nan_is_above`: a non-finite ||xi_e|| counts as at or above the threshold (the campaign's
    rule, where blown-up runs are common); False takes it as it compares (NaN >= x is false,
    so below), the rule docs/CLAIMS.md was generated with (the claims' runs are finite, so
    both give the same figures there)."""
    nan = float("nan")
    keys = ("tv_tau_d", "tv_tau_d_worst4", "tv_dd_cmd", "tv_dd_cmd_worst4")
    if res is None or len(res) < 2:
        return dict.fromkeys(keys, nan)
    t = res["time"]
    nxi = np.linalg.norm(vec(res, "ctrl.q_e", 3), axis=1)
    if nan_is_above:
        nxi = np.where(np.isfinite(nxi), nxi, np.inf)
    t_a = settle_time(t, nxi, settle)
    a, b = total_variation_rates(t, vec(res, "ctrl.tau_d", 3), t_a)
    c, d = total_variation_rates(t, vec(res, "ctrl.delta_dot_cmd", 4), t_a)
    return dict(zip(keys, (a, b, c, d)))


def claims_metrics(res, tau_max=100.0):
    """The figures of the claims table (docs/CLAIMS.md), from a recorded run."""
    t = res["time"]
    xi_e = vec(res, "ctrl.q_e", 3)
    nxi = np.linalg.norm(xi_e, axis=1)
    settle = settle_time(t, nxi)
    last20 = t >= t[-1] - 20.0
    tau_d = vec(res, "ctrl.tau_d", 3)
    tau_sat = vec(res, "ctrl.tau_sat", 3)
    tau_cmg = vec(res, "plant.tau_cmg", 3)
    max_tau = np.max(np.abs(tau_d), axis=0)
    sat_axes = [bool(m >= tau_max) for m in max_tau]
    # Time of the first saturation per axis (the paper says "early on" for yaw in Case 1).
    first_sat = []
    for k in range(3):
        idx = np.nonzero(np.abs(tau_d[:, k]) >= tau_max)[0]
        first_sat.append(float(t[idx[0]]) if len(idx) else None)
    err = np.linalg.norm(tau_sat - tau_cmg, axis=1)
    eta1 = vec(res, "plant.eta1", 3)
    h = vec(res, "plant.h_cmg", 3)
    return {
        "run_length": float(t[-1]),
        "settle_time": settle,
        "max_xi_e_last20": float(np.max(nxi[last20])),
        "final_xi_e": float(nxi[-1]),
        "max_abs_tau_d": [float(x) for x in max_tau],
        "saturates": sat_axes,
        "first_saturation": first_sat,
        "min_det_C_theta": float(np.min(np.abs(res["ctrl.sing_measure"]))),
        "singular_flagged_fraction": float(np.mean(res["ctrl.singular"])) if "ctrl.singular" in res.dtype.names else None,
        "final_torque_error": float(err[-1]),
        "max_torque_error_last20": float(np.max(err[last20])),
        "displacement": float(np.linalg.norm(eta1[-1] - eta1[0])),
        "max_abs_h": [float(x) for x in np.max(np.abs(h), axis=0)],
        "all_finite": bool(all(np.all(np.isfinite(res[n])) for n in res.dtype.names)),
    }


def claims_chatter(fine):
    """The chattering figures of docs/CLAIMS.md (docs/GAINS.md "Chattering") from a run
    recorded at EVERY step: total variation per second of tau_d (N m/s) and of delta_dot_cmd
    (rad/s^2), after settling and in the worst 4 s window after settling. The claims' rule
    for a non-finite ||xi_e|| (see `chatter_metrics`)."""
    return chatter_metrics(fine, SETTLE, nan_is_above=False)


def horizon_key(h: float) -> str:
    return f"min_det_T{h:g}"


def run_metrics(res: np.ndarray, *, J0: float, tau_max: float = 100.0, sing_eps: float = 0.435464843161454,
                settle: float = 0.01, settle_by: float = 20.0, horizons: Iterable[float] = (),
                stop: Optional[float] = None, error: str = "", t_fail: float = float("nan"),
                fine: Optional[np.ndarray] = None) -> Dict[str, object]:
    """The metric columns of one run. `stop` is the requested run length (a run cut short by an
    FMU error has fewer samples); `error`/`t_fail` come from the master; `fine` is the
    every-step record of the chattering signals (`SimResult.fine`; without it the chattering
    columns are taken on `res`)."""
    nan = float("nan")
    n = 0 if res is None else len(res)
    out: Dict[str, object] = {}
    t = res["time"] if n else np.zeros(0)
    t_end = float(t[-1]) if n else 0.0
    stop = t_end if stop is None else float(stop)
    out["t_end"] = t_end

    finite = bool(all(np.all(np.isfinite(res[c])) for c in res.dtype.names)) if n else True
    if n:
        xi = vec(res, "ctrl.q_e", 3)
        nxi = np.linalg.norm(xi, axis=1)
        bad = ~np.isfinite(nxi)
        nxi = np.where(bad, np.inf, nxi)
        t_settle = math.inf if error else settle_time(t, nxi, settle)
        t_win = min(settle_by, t_end)
        win = t >= t_win - 1e-9
        steady = float(np.max(nxi[win]))
        final = float(nxi[-1])
        # Saturation: a sample k >= 1 stands for the interval (t_{k-1}, t_k].
        tau_d = vec(res, "ctrl.tau_d", 3)
        sat_axis = np.abs(tau_d) >= tau_max
        dt = np.diff(t)
        sat_any = np.any(sat_axis, axis=1)
        sat_time = float(np.sum(dt[sat_any[1:]]))
        sat_time_axes = [float(np.sum(dt[sat_axis[1:, k]])) for k in range(3)]
        max_tau = [float(np.nanmax(np.abs(tau_d[:, k]))) for k in range(3)]
        first_sat = float(t[np.nonzero(sat_any)[0][0]]) if np.any(sat_any) else nan
        det = np.abs(res["ctrl.sing_measure"])
        det = np.where(np.isfinite(det), det, 0.0)
        min_det = float(np.min(det))
        flag = (res["ctrl.singular"] > 0.5) if "ctrl.singular" in res.dtype.names else (det < sing_eps)
        sing_time = float(np.sum(dt[flag[1:]]))
        first_sing = float(t[np.nonzero(flag)[0][0]]) if np.any(flag) else nan
        h = vec(res, "plant.h_cmg", 3)
        max_h = [float(np.nanmax(np.abs(h[:, k]))) for k in range(3)]
        h_frac = [max_h[k] / (REACH[k] * J0) for k in range(3)]
        nu2 = vec(res, "plant.nu2", 3)
        gyro = np.linalg.norm(np.cross(nu2, h), axis=1)
        max_gyro = float(np.nanmax(gyro))
        any_flag = bool(np.any(flag))
    else:
        t_settle, steady, final = math.inf, nan, nan
        sat_time, sat_time_axes, max_tau, first_sat = nan, [nan] * 3, [nan] * 3, nan
        min_det, sing_time, first_sing = nan, nan, nan
        max_h, h_frac, max_gyro, any_flag = [nan] * 3, [nan] * 3, nan, False
        det = np.zeros(0)

    out["settle_time"] = t_settle
    out["steady_err"] = steady
    out["final_err"] = final
    out["sat_time"] = sat_time
    for k in range(3):
        out[f"sat_time[{k + 1}]"] = sat_time_axes[k]
    out["first_sat"] = first_sat
    for k in range(3):
        out[f"max_abs_tau_d[{k + 1}]"] = max_tau[k]
    out["min_det"] = min_det
    for hz in horizons:
        if n and t_end >= hz - 1e-9:
            out[horizon_key(hz)] = float(np.min(det[t <= hz + 1e-9]))
        else:
            out[horizon_key(hz)] = nan  # the run did not reach T (shorter, or an FMU error)
    out["singular_time"] = sing_time
    out["first_singular"] = first_sing
    for k in range(3):
        out[f"max_abs_h[{k + 1}]"] = max_h[k]
    for k in range(3):
        out[f"h_frac[{k + 1}]"] = h_frac[k]
    out["h_frac_max"] = float(np.nanmax(h_frac)) if n else nan
    out["max_gyro_torque"] = max_gyro
    ch = chatter_metrics(fine if fine is not None else res, settle)
    if error:
        ch = dict.fromkeys(ch, float("nan"))
    out.update(ch)
    out["all_finite"] = finite
    out["fmu_error"] = error
    out["t_fail"] = float(t_fail)

    reasons = []
    if error:
        reasons.append("fmu_error")
    if not finite:
        reasons.append("nan")
    if any_flag or (n and min_det < sing_eps):
        reasons.append("singular")
    if error or not (np.isfinite(steady) and steady < settle) or t_end + 1e-9 < stop:
        reasons.append("not_settled")
    out["failed"] = bool(reasons)
    out["fail_reason"] = reasons[0] if reasons else ""
    out["fail_reasons"] = ",".join(reasons)
    out["singular"] = "singular" in reasons
    out["settled"] = "not_settled" not in reasons
    return out

