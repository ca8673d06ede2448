"""One row of metrics from a recorded closed-loop run (the structured array of
`scripts/closed_loop.run_closed_loop` / `campaign.sim.simulate`), in the spirit of
`scripts/claims.metrics` (same settling rule, same signals).

All figures are taken on the recorded samples (every `record_dt`, 10 ms by default), so
times (settling, saturation, singular) have that resolution.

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

from .sampling import REACH

REASONS = ("fmu_error", "nan", "singular", "not_settled")


def _vec(res, prefix, n):
    return np.stack([res[f"{prefix}[{i + 1}]"] for i in range(n)], axis=1)


def horizon_key(h: float) -> str:
    return f"min_det_T{h:g}"


def run_metrics(res: np.ndarray, *, J0: float, tau_max: float = 100.0, sing_eps: float = 0.435464843161454,
                settle: float = 0.01, settle_by: float = 20.0, horizons: Iterable[float] = (),
                stop: Optional[float] = None, error: str = "", t_fail: float = float("nan")) -> Dict[str, object]:
    """The metric columns of one run. `stop` is the requested run length (a run cut short by an
    FMU error has fewer samples); `error`/`t_fail` come from the master."""
    nan = float("nan")
    n = 0 if res is None else len(res)
    out: Dict[str, object] = {}
    t = res["time"] if n else np.zeros(0)
    t_end = float(t[-1]) if n else 0.0
    stop = t_end if stop is None else float(stop)
    out["t_end"] = t_end

    finite = bool(all(np.all(np.isfinite(res[c])) for c in res.dtype.names)) if n else True
    if n:
        xi = _vec(res, "ctrl.q_e", 3)
        nxi = np.linalg.norm(xi, axis=1)
        bad = ~np.isfinite(nxi)
        nxi = np.where(bad, np.inf, nxi)
        above = np.nonzero(nxi >= settle)[0]
        if error:
            settle_time = math.inf
        elif len(above) == 0:
            settle_time = 0.0
        elif above[-1] == n - 1:
            settle_time = math.inf
        else:
            settle_time = float(t[above[-1] + 1])
        t_win = min(settle_by, t_end)
        win = t >= t_win - 1e-9
        steady = float(np.max(nxi[win]))
        final = float(nxi[-1])
        # Saturation: a sample k >= 1 stands for the interval (t_{k-1}, t_k].
        tau_d = _vec(res, "ctrl.tau_d", 3)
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
        h = _vec(res, "plant.h_cmg", 3)
        max_h = [float(np.nanmax(np.abs(h[:, k]))) for k in range(3)]
        h_frac = [max_h[k] / (REACH[k] * J0) for k in range(3)]
        nu2 = _vec(res, "plant.nu2", 3)
        gyro = np.linalg.norm(np.cross(nu2, h), axis=1)
        max_gyro = float(np.nanmax(gyro))
        any_flag = bool(np.any(flag))
    else:
        settle_time, steady, final = math.inf, nan, nan
        sat_time, sat_time_axes, max_tau, first_sat = nan, [nan] * 3, [nan] * 3, nan
        min_det, sing_time, first_sing = nan, nan, nan
        max_h, h_frac, max_gyro, any_flag = [nan] * 3, [nan] * 3, nan, False
        det = np.zeros(0)

    out["settle_time"] = settle_time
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

