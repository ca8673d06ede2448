"""The closed loop of the two packaged FMUs in fmpy, with a hand-written Gauss-Seidel master.

At each communication point t_i = t0 + i*h (computed, never accumulated): the controller
reads the plant's q, nu1, nu2, delta; the plant reads the controller's delta_dot_cmd;
then both step from t_i to t_i + h. Initial values are exchanged in Initialization Mode.
"""

import os

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FMU_DIR = os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "fmu")

PLANT_TO_CTRL = [f"q[{i}]" for i in range(1, 5)] + [f"nu1[{i}]" for i in range(1, 4)] + [f"nu2[{i}]" for i in range(1, 4)] + [f"delta[{i}]" for i in range(1, 5)]
CTRL_TO_PLANT = [f"delta_dot_cmd[{i}]" for i in range(1, 5)]


class Slave:
    """One FMU instance with its value references by name."""

    def __init__(self, path, name):
        self.md = read_model_description(path)
        self.dir = extract(path)
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.outputs = [v.name for v in self.md.modelVariables if v.causality == "output"]
        self.real_outputs = [n for n in self.outputs if self.vars[n].type == "Real"]
        self.bool_outputs = [n for n in self.outputs if self.vars[n].type == "Boolean"]

    def set_start(self, values):
        reals = [(self.vr[k], float(v)) for k, v in values.items() if self.vars[k].type == "Real"]
        bools = [(self.vr[k], bool(v)) for k, v in values.items() if self.vars[k].type == "Boolean"]
        ints = [(self.vr[k], int(v)) for k, v in values.items() if self.vars[k].type == "Integer"]
        if reals:
            self.fmu.setReal([r for r, _ in reals], [v for _, v in reals])
        if bools:
            self.fmu.setBoolean([r for r, _ in bools], [v for _, v in bools])
        if ints:
            self.fmu.setInteger([r for r, _ in ints], [v for _, v in ints])

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def run_closed_loop(case, stop, step, record_every=1, progress=None, fmu_dir=FMU_DIR):
    """Runs the case; returns a numpy structured array with `time`, `plant.<output>` and
    `ctrl.<output>` sampled every `record_every` communication steps (and at the end)."""
    plant = Slave(os.path.join(fmu_dir, "AuvCmgPlant.fmu"), "plant")
    ctrl = Slave(os.path.join(fmu_dir, "FtcesoSmcController.fmu"), "controller")
    t0 = 0.0
    n_steps = int(round((stop - t0) / step))
    for s, params in ((plant, case.get("plant", {})), (ctrl, case.get("controller", {}))):
        s.fmu.instantiate()
        s.fmu.setupExperiment(startTime=t0, stopTime=t0 + n_steps * step)
        s.set_start(params)
        s.fmu.enterInitializationMode()

    p_out = [plant.vr[n] for n in PLANT_TO_CTRL]
    c_in = [ctrl.vr[n] for n in PLANT_TO_CTRL]
    c_out = [ctrl.vr[n] for n in CTRL_TO_PLANT]
    p_in = [plant.vr[n] for n in CTRL_TO_PLANT]

    def exchange():
        ctrl.fmu.setReal(c_in, plant.fmu.getReal(p_out))
        plant.fmu.setReal(p_in, ctrl.fmu.getReal(c_out))

    exchange()
    plant.fmu.exitInitializationMode()
    ctrl.fmu.exitInitializationMode()
    exchange()

    p_rec = [plant.vr[n] for n in plant.real_outputs]
    c_rec = [ctrl.vr[n] for n in ctrl.real_outputs]
    c_brec = [ctrl.vr[n] for n in ctrl.bool_outputs]
    names = ["time"] + ["plant." + n for n in plant.real_outputs] + ["ctrl." + n for n in ctrl.real_outputs] + ["ctrl." + n for n in ctrl.bool_outputs]
    rows = []

    def record(t):
        row = [t] + list(plant.fmu.getReal(p_rec)) + list(ctrl.fmu.getReal(c_rec))
        if c_brec:
            row += [float(b) for b in ctrl.fmu.getBoolean(c_brec)]
        rows.append(row)

    record(t0)
    report = max(1, n_steps // 200)
    for i in range(n_steps):
        t = t0 + i * step
        plant.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        ctrl.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        exchange()
        if (i + 1) % record_every == 0 or i + 1 == n_steps:
            record(t0 + (i + 1) * step)
        if progress and ((i + 1) % report == 0 or i + 1 == n_steps):
            progress(i + 1, n_steps)
    plant.close()
    ctrl.close()
    return np.array([tuple(r) for r in rows], dtype=[(n, "f8") for n in names])
