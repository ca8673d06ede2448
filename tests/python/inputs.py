"""Reusable input signals for the plant FMU (shared by the Python tests and, later, the
Rust-side comparison, which reads the same CSV).

CSV format written by gimbal_profile_csv() (FMI cross-check style, as read by
fmpy.util.read_csv and accepted by `fmpy simulate --input-file`):

    header : time,delta_dot_cmd[1],delta_dot_cmd[2],delta_dot_cmd[3],delta_dot_cmd[4]
    rows   : one per communication point t_i = i*h, i = 0..N with N = round(stop/h),
             t_i computed as i*h in double precision; every value printed with repr()
             (17 significant digits, so it reads back bit-exactly)
    units  : time in s, delta_dot_cmd[k] = gimbal-rate command of gimbal k in rad/s

Because a row exists at every communication point, fmpy's linear interpolation returns
exactly the row's value at t_i; the FMU therefore sees delta_dot_cmd(t_i) held over
[t_i, t_i+h]. The other inputs (tau_u, d_ext) are not in the file and keep their start
values (tau_u = 2 N, d_ext = 0).
"""

import math
from pathlib import Path

import numpy as np

COLUMNS = ["time"] + [f"delta_dot_cmd[{k}]" for k in range(1, 5)]


def gimbal_rates(t: float) -> np.ndarray:
    """The gimbal-rate command profile (rad/s): a different sinusoid on each gimbal plus
    two steps; small enough that the default vehicle (J0 = 300 N m s) stays well behaved."""
    step1 = 0.01 if 4.0 <= t < 9.0 else 0.0
    step3 = -0.015 if 12.0 <= t < 15.0 else 0.0
    return np.array([
        0.02 * math.sin(0.6 * t) + step1,
        -0.015 * math.sin(0.9 * t + 0.4),
        0.012 * math.cos(0.5 * t) - 0.012 + step3,
        0.01 * math.sin(1.3 * t + 1.0),
    ])


def grid(h: float, stop: float) -> np.ndarray:
    n = int(round(stop / h))
    return np.array([i * h for i in range(n + 1)])


def gimbal_profile(h: float, stop: float) -> np.ndarray:
    """Structured array (fields COLUMNS) sampled at t_i = i*h, i = 0..round(stop/h)."""
    t = grid(h, stop)
    arr = np.zeros(len(t), dtype=[(c, np.float64) for c in COLUMNS])
    arr["time"] = t
    vals = np.array([gimbal_rates(ti) for ti in t])
    for k in range(4):
        arr[COLUMNS[k + 1]] = vals[:, k]
    return arr


def gimbal_profile_csv(path, h: float, stop: float) -> np.ndarray:
    """Write the gimbal-rate profile to the CSV `path` (format in the module docstring)
    and return it as a structured array (the same values)."""
    arr = gimbal_profile(h, stop)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="\n") as f:
        f.write(",".join(COLUMNS) + "\n")
        for row in arr:
            f.write(",".join(repr(float(row[c])) for c in COLUMNS) + "\n")
    return arr


def read_profile_csv(path) -> np.ndarray:
    """Read a profile CSV back with fmpy's own reader (what simulate_fmu users do)."""
    from fmpy.util import read_csv
    return read_csv(str(path))
