"""The plant FMU's two interfaces on one open-loop input, in fmpy: Model Exchange with fmpy's
CVode or its forward Euler (`run_me`), and Co-Simulation (`run_cs`), so that the interfaces
of the one `AuvCmgPlant.fmu` can be compared (tests/python/test_model_exchange.py).

The input. A signal table sampled at communication points t_i (a structured array, first
field `time`, the other fields input names, e.g. tests/python/inputs.gimbal_profile) means
"row i held over [t_i, t_(i+1)]", which is what the Co-Simulation plant sees when a master sets
the row before `doStep(t_i, h)` (`run_cs` hands the table to `simulate_fmu` as it is). fmpy's
Model Exchange loop interpolates inputs linearly and applies them at output points and in
CVode's root function, so `run_me` gives it the same signal as a staircase (`held`): every
interior t_i appears twice, with the previous and the new row, which fmpy treats as an input
event (event mode, right-hand value, CVode restarted) and between which linear interpolation
returns the held row.

Events. fmpy records the outputs twice at every event (`record_events=True`: before and after
the event iteration). `run_me` keeps every sample (`Run.raw`), the samples on the output grid
(`Run.values`, the first of a pair: the outputs before the event, as the Co-Simulation plant
reports them after `doStep`), and the times of the events that are not input events
(`Run.state_events`): state events, the roots of the event indicators.
"""

import json
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence

import numpy as np

from .loop import CTRL_TO_PLANT, FMU_DIR, PLANT

# The 17 continuous states in the FMU's order (output variables of these names) and their
# derivatives (local variables der(...)).
STATES = ([f"eta1[{i}]" for i in range(1, 4)] + [f"q[{i}]" for i in range(1, 5)]
          + [f"nu1[{i}]" for i in range(1, 4)] + [f"nu2[{i}]" for i in range(1, 4)]
          + [f"delta[{i}]" for i in range(1, 5)])
DERIVATIVES = [f"der({s})" for s in STATES]
INPUTS = list(CTRL_TO_PLANT) + ["tau_u"] + [f"d_ext[{i}]" for i in range(1, 4)]


def plant_path(fmu_dir=FMU_DIR) -> Path:
    return Path(fmu_dir) / f"{PLANT}.fmu"


def parameter_set(name: str, fmu_dir=FMU_DIR) -> Dict[str, float]:
    """Plant start values of a named set: "A" (the start values: {}), or a set packaging wrote
    to target/fmu/parameters/AuvCmgPlant_<name>.json ("PresetB", "Case2")."""
    if name == "A":
        return {}
    with open(Path(fmu_dir) / "parameters" / f"{PLANT}_{name}.json") as f:
        return {k: float(v) for k, v in json.load(f).items()}


def held(signals: np.ndarray) -> np.ndarray:
    """The zero-order hold of a signal table as an fmpy input: rows (t_i, u_(i-1)) and (t_i, u_i)
    at every interior sample time (module doc)."""
    n = len(signals)
    if n < 2:
        return signals.copy()
    idx = np.concatenate([[0], np.repeat(np.arange(1, n), 2)])   # 0, 1,1, 2,2, ...
    src = idx.copy()
    src[1::2] = idx[1::2] - 1                                     # first of each pair: previous row
    out = signals[src].copy()
    out["time"] = signals["time"][idx]
    return out


@dataclass
class Run:
    time: np.ndarray                       # the output grid, t_k = k * output_interval
    values: Dict[str, np.ndarray]          # name -> samples on the grid
    raw: Optional[np.ndarray] = None       # every sample fmpy recorded (events twice)
    events: List[float] = field(default_factory=list)        # times sampled twice (every event)
    state_events: List[float] = field(default_factory=list)  # the events that are no input events
    wall_s: float = 0.0

    def __getitem__(self, name):
        return self.values[name]


def _n_steps(stop, h):
    n = int(round(stop / h))
    if n < 1 or abs(stop / h - n) > 1e-9 * n:
        raise ValueError(f"{stop} s is not a whole number of {h} s intervals")
    return n


def run_cs(signals: np.ndarray, stop: float, h: float, start_values: Optional[dict] = None,
           outputs: Sequence[str] = STATES, fmu=None) -> Run:
    """The Co-Simulation plant with communication step h (row i of `signals` held over
    [t_i, t_i + h]; its times must be the grid i*h); outputs after every step. Either FMI
    edition (`fmu`: an FMI 3.0 archive too, `auvcmg.editions`)."""
    from .editions import simulate_fmu

    n = _n_steps(stop, h)
    started = time.perf_counter()
    res = simulate_fmu(str(fmu or plant_path()), fmi_type="CoSimulation", start_time=0.0, stop_time=n * h,
                       output_interval=h, input=signals, start_values=dict(start_values or {}),
                       output=list(outputs))
    wall = time.perf_counter() - started
    if len(res) != n + 1:
        raise RuntimeError(f"simulate_fmu returned {len(res)} rows, expected {n + 1}")
    return Run(np.asarray(res["time"]), {k: np.asarray(res[k], dtype=float) for k in outputs}, res, wall_s=wall)


def run_me(signals: np.ndarray, stop: float, output_interval: float, solver: str = "CVode",
           rtol: float = 1e-8, start_values: Optional[dict] = None, outputs: Sequence[str] = STATES,
           fmu=None) -> Run:
    """The Model Exchange plant in fmpy's `solver` ("CVode": BDF, `rtol`, atol = rtol * nominals;
    "Euler": one forward-Euler step per output interval, so the interval is the step) on the zero-
    order hold of `signals` (`held`), from 0 to stop; samples on the grid k * output_interval.
    Either FMI edition (`auvcmg.editions`)."""
    from .editions import simulate_fmu

    n = _n_steps(stop, output_interval)
    stair = held(signals)
    started = time.perf_counter()
    res = simulate_fmu(str(fmu or plant_path()), fmi_type="ModelExchange", solver=solver,
                       relative_tolerance=rtol, step_size=output_interval if solver == "Euler" else None,
                       start_time=0.0, stop_time=n * output_interval,
                       output_interval=output_interval, input=stair, record_events=True,
                       start_values=dict(start_values or {}), output=list(outputs))
    wall = time.perf_counter() - started

    t = np.asarray(res["time"])
    first = np.concatenate([[True], t[1:] != t[:-1]])
    # fmpy's regular points are start + k * output_interval (start = 0), hit exactly: an event
    # 1e-13 s after a grid time (the sign latching when starting at rest) is not one of them
    on_grid = t == np.rint(t / output_interval) * output_interval
    keep = first & on_grid
    if int(keep.sum()) != n + 1:
        raise RuntimeError(f"{int(keep.sum())} samples on the output grid, expected {n + 1}")
    twice = [float(a) for a in t[1:][t[1:] == t[:-1]]]
    inputs_at = np.asarray(signals["time"])[1:]
    state_events = [a for a in twice
                    if not np.any(np.abs(inputs_at - a) <= 1e-9 * max(1.0, abs(a)))]
    return Run(t[keep], {name: np.asarray(res[name], dtype=float)[keep] for name in outputs}, res,
               twice, state_events, wall)


def event_jumps(run: Run, name: str) -> List[float]:
    """Per state event of `run`, the jump of the output `name` across it (after - before)."""
    t = np.asarray(run.raw["time"])
    y = np.asarray(run.raw[name], dtype=float)
    out = []
    for te in run.state_events:
        i = int(np.flatnonzero(t == te)[0])
        out.append(float(y[i + 1] - y[i]))
    return out


def quaternion_norm_defect(run: Run) -> np.ndarray:
    """| |q| - 1 | at every grid sample of a run that recorded q[1..4] (the ME states)."""
    q = np.stack([run[f"q[{i}]"] for i in range(1, 5)])
    return np.abs(np.sqrt(np.sum(q * q, axis=0)) - 1.0)


class MePoint:
    """One Model Exchange instance of the plant held in Continuous-Time Mode, for evaluating
    the right-hand side, the outputs and the directional derivatives at chosen states, inputs
    and times (no integration)."""

    def __init__(self, fmu=None, instance_name="plant-me"):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Model

        path = str(fmu or plant_path())
        self.md = read_model_description(path)
        self.unzip = extract(path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.fmu = FMU2Model(guid=self.md.guid, unzipDirectory=self.unzip,
                             modelIdentifier=self.md.modelExchange.modelIdentifier, instanceName=instance_name)
        self.nx = self.md.numberOfContinuousStates
        self.active = False

    def start(self, start_values: Optional[dict] = None, t0: float = 0.0):
        """Instantiate, set start values, initialise, settle the initial event iteration, enter
        Continuous-Time Mode."""
        self.stop()
        f = self.fmu
        f.instantiate()
        self.active = True
        f.setupExperiment(startTime=t0)
        sv = dict(start_values or {})
        if sv:
            f.setReal([self.vr[k] for k in sv], [float(v) for v in sv.values()])
        f.enterInitializationMode()
        f.exitInitializationMode()
        while f.newDiscreteStates()[0]:
            pass
        f.enterContinuousTimeMode()

    def set(self, t: float, x: np.ndarray, inputs: Dict[str, float]):
        from ctypes import POINTER, c_double

        x = np.ascontiguousarray(x, dtype=float)
        self.fmu.setTime(float(t))
        self.fmu.setContinuousStates(x.ctypes.data_as(POINTER(c_double)), self.nx)
        if inputs:
            self.fmu.setReal([self.vr[k] for k in inputs], [float(v) for v in inputs.values()])

    def states(self) -> np.ndarray:
        from ctypes import POINTER, c_double
        x = np.zeros(self.nx)
        self.fmu.getContinuousStates(x.ctypes.data_as(POINTER(c_double)), self.nx)
        return x

    def derivatives(self) -> np.ndarray:
        from ctypes import POINTER, c_double
        dx = np.zeros(self.nx)
        self.fmu.getDerivatives(dx.ctypes.data_as(POINTER(c_double)), self.nx)
        return dx

    def nominals(self) -> np.ndarray:
        from ctypes import POINTER, c_double
        x = np.zeros(self.nx)
        self.fmu.getNominalsOfContinuousStates(x.ctypes.data_as(POINTER(c_double)), self.nx)
        return x

    def event_indicators(self) -> np.ndarray:
        from ctypes import POINTER, c_double
        nz = self.md.numberOfEventIndicators
        z = np.zeros(nz)
        self.fmu.getEventIndicators(z.ctypes.data_as(POINTER(c_double)), nz)
        return z

    def get(self, names: Sequence[str]) -> np.ndarray:
        return np.asarray(self.fmu.getReal([self.vr[k] for k in names]), dtype=float)

    def directional(self, unknowns: Sequence[str], knowns: Sequence[str], seed: Sequence[float]) -> np.ndarray:
        return np.asarray(self.fmu.getDirectionalDerivative([self.vr[k] for k in unknowns],
                                                            [self.vr[k] for k in knowns],
                                                            [float(s) for s in seed]), dtype=float)

    def stop(self):
        if self.active:
            try:
                self.fmu.terminate()
            finally:
                # fmi2FreeInstance itself: fmpy's freeInstance() also unloads the library
                self.fmu.fmi2FreeInstance(self.fmu.component)
                self.active = False

    def close(self):
        import shutil
        try:
            self.stop()
        finally:
            try:
                self.fmu.freeLibrary()
            except Exception:
                pass
            shutil.rmtree(self.unzip, ignore_errors=True)
