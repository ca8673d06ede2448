"""Open-loop input profiles for comparing the AuvCmgPlant FMU with the oracle.

Each profile is sampled at the communication points t_i = i*h and held over
[t_i, t_{i+1}] (that is what the FMU sees when a master sets inputs before doStep).
Rows are [delta_dot_cmd1..4, tau_u, d_ext1..3] (oracle.plant.INPUT_NAMES order).
"""

import math
from dataclasses import dataclass, field
from typing import Callable, Dict

import numpy as np

from oracle import plant as op


@dataclass
class Profile:
    name: str
    description: str
    inputs: Callable[[float], np.ndarray]  # t -> 8-vector
    params: Dict[str, float] = field(default_factory=dict)  # start values that differ from the defaults

    def full_params(self):
        p = op.default_params()
        p.update(self.params)
        return p

    def table(self, h, n_steps):
        return np.array([self.inputs(i * h) for i in range(n_steps)])


def _row(cmd, tau_u=2.0, d_ext=(0.0, 0.0, 0.0)):
    return np.array(list(cmd) + [tau_u] + list(d_ext), dtype=float)


def _sines(t):
    # different amplitude, frequency and phase on each gimbal (rad/s)
    return _row([
        0.020 * math.sin(0.7 * t),
        0.015 * math.sin(1.1 * t + 0.5),
        -0.018 * math.sin(0.4 * t + 1.0),
        0.010 * math.cos(1.7 * t),
    ])


def _steps(t):
    def box(t0, t1, a):
        return a if t0 <= t < t1 else 0.0
    cmd = [
        box(1.0, 4.0, 0.02) + box(9.0, 12.0, -0.03),
        box(2.5, 6.0, -0.015) + box(14.0, 15.0, 0.04),
        box(5.0, 8.5, 0.025),
        box(0.5, 1.5, -0.02) + box(11.0, 18.0, 0.01),
    ]
    tau_u = 2.0 if t < 10.0 else 5.0
    d_ext = (0.3 * math.sin(0.5 * t), -0.5 if t >= 3.0 else 0.0, 0.2 * math.cos(0.3 * t))
    return _row(cmd, tau_u, d_ext)


def _clamp(t):
    # +-3 rad/s peaks against rate_max = 2: the clamp is active a good part of the time
    return _row([
        3.0 * math.sin(0.5 * t),
        -2.5 * math.sin(0.3 * t + 0.2),
        2.2 * math.cos(0.45 * t),
        1.0 + 2.0 * math.sin(0.8 * t),
    ])


def _case2(t):
    return _row([
        0.02 * math.sin(0.9 * t),
        -0.02 * math.sin(0.6 * t),
        0.015 * math.sin(1.3 * t + 0.3),
        -0.01 * math.sin(0.5 * t + 1.2),
    ])


def _initial(t):
    return _row([0.01 * math.sin(0.8 * t), 0.0, -0.01 * math.sin(0.8 * t), 0.005])


_IC = {}
for name, vals in {
    "eta1_0": [1.0, -2.0, 3.0],
    "q_0": [0.1, -0.2, 0.3, math.sqrt(1 - 0.14)],
    "nu1_0": [0.5, 0.05, -0.02],
    "nu2_0": [0.05, -0.03, 0.02],
    "delta_0": [0.3, -0.2, 0.5, 0.1],
}.items():
    for i, v in enumerate(vals, start=1):
        _IC[f"{name}[{i}]"] = v


def _case2_params():
    c2 = op.case2()
    d = op.default_params()
    return {k: v for k, v in c2.items() if d[k] != v}


PROFILES = [
    Profile("sines", "per-gimbal sinusoids, preset A, Case 1 disturbance", _sines),
    Profile("steps_tau_dext", "gimbal steps, tau_u step 2->5 N at 10 s, nonzero d_ext", _steps),
    Profile("clamp", "commands up to 3 rad/s against rate_max = 2 (J0 = 0.5)", _clamp, {"J0": 0.5}),
    Profile("case2", "Case 2 disturbance + time-varying inertia", _case2, _case2_params()),
    Profile("presetB_ic", "preset B coefficients, nonzero initial states, J0 = 50",
            _initial, {**op.PRESET_B_CHANGES, **_IC, "J0": 50.0}),
]
