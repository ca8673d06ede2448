"""The FMI 3.0 editions (target/fmu/fmi3/) run by fmpy 0.3.32, against the FMI 2.0 editions
(target/fmu/) run the same way: the same model code behind two C interfaces, so every value
must be equal to the bit.

- `simulate_fmu` in Co-Simulation, the plant on the gimbal-rate profile (inputs.py) and the
  controller on the measurement the FMI 2.0 plant produced on that profile, each with its
  start values and with Case 2's (single array elements: `a_d[2]`, `q_d0[1]`), 20 s at
  h = 10 ms (output_interval = h: the same doStep calls): every output, every row. fmpy
  0.3.32 cannot take FMI 3 input arrays of different sizes and one type in one run (its
  `Input` stacks the columns of a type, fmpy/simulation.py lines 292 and 304: "all input
  arrays must have the same shape"), so the controller gets the measured `q` and `delta`
  (4 values each) in one run, `nu1` and `nu2` (3 each) in another, the rest at start values;
- `simulate_fmu` of the plant in Model Exchange with fmpy's CVode (rtol 1e-8, the settings of
  test_model_exchange.py), 5 s of the profile as a staircase: every sample, the events'
  samples included. fmpy makes the same calls on both editions but for the FMI 3 names
  (fmi3GetContinuousStateDerivatives, fmi3UpdateDiscreteStates, arrays of the input set in
  one call) and the order of the input and the Initialization-Mode start values (none
  here), so CVode sees the same right-hand side and the results are equal to the bit;
- the closed loop of `auvcmg.loop` (Gauss-Seidel, plant first, exchange in Initialization
  Mode and after it) on the FMI 3.0 editions, through `fmi3GetFloat64`/`fmi3SetFloat64` of
  the arrays, against the same function on the FMI 2.0 editions: Case 1 for its full 60 s
  at 1 ms with every step recorded (60001 rows of 84 fields: time, the 37 Real outputs of
  the plant, the 45 Real and 1 Boolean of the controller; about 40 s for both runs), and
  Case 2 for 2 s through `simulate` (start values of array elements, the fine record);
- the FMI 3 adapter of `auvcmg.loop` makes one call per exchange direction: one
  fmi3GetFloat64 of the 14 measured values, one fmi3SetFloat64 of the 4 commands.

fmpy's validation of the FMI 3.0 archives is test_fmpy_validate_fmi3.py.
"""

import json
import time

import numpy as np
import pytest

import fmu_helpers as fh
from inputs import gimbal_profile
from auvcmg import editions, loop
from auvcmg.model_exchange import run_me

H = 0.01
STOP = 20.0
ME_STOP = 5.0
ME_RTOL = 1e-8
PLANT, CONTROLLER = "AuvCmgPlant.fmu", "FtcesoSmcController.fmu"


def _pair(name):
    """(FMI 2.0 path, FMI 3.0 path) of one FMU."""
    return fh.require_fmu(fh.FMU_DIR / name), fh.require_fmu(fh.FMU3_DIR / name)


def _case(n):
    path = fh.FMU_DIR / "cases" / f"Case{n}.json"
    if not path.is_file():
        fh.require_fmu(path)  # the same rule as a missing FMU
    with open(path) as f:
        return json.load(f)


def _bits(a):
    return np.ascontiguousarray(np.asarray(a, dtype=np.float64)).view(np.uint64)


def assert_bit_identical(a: np.ndarray, b: np.ndarray, what):
    """Two structured results with the same fields, equal to the bit in every value."""
    assert a.dtype.names == b.dtype.names, f"{what}: fields differ"
    assert len(a) == len(b), f"{what}: {len(a)} rows vs {len(b)}"
    bad = []
    for n in a.dtype.names:
        x, y = _bits(a[n]), _bits(b[n])
        if not np.array_equal(x, y):
            i = int(np.flatnonzero(x != y)[0])
            bad.append(f"{n}: first at row {i} (t = {a['time'][i]}): {a[n][i]!r} vs {b[n][i]!r}")
    assert not bad, f"{what}: {len(bad)} of {len(a.dtype.names)} fields differ:\n" + "\n".join(bad[:10])
    return len(a) * len(a.dtype.names)


def _outputs(path):
    _, ex = editions.description(path)
    return ex.real_outputs + ex.bool_outputs


def _cs(path, signals, start_values):
    return editions.simulate_fmu(str(path), fmi_type="CoSimulation", start_time=0.0, stop_time=STOP,
                                 output_interval=H, input=signals, start_values=start_values,
                                 output=_outputs(path))


def _plant_profile():
    return gimbal_profile(H, STOP)


@pytest.mark.parametrize("case", [1, 2])
def test_simulate_fmu_plant_cs_equals_fmi2(case):
    p2, p3 = _pair(PLANT)
    sv = _case(case)["plant"]
    a, b = _cs(p2, _plant_profile(), sv), _cs(p3, _plant_profile(), sv)
    assert len(a) == int(round(STOP / H)) + 1
    n = assert_bit_identical(a, b, f"plant CS, Case {case} parameters")
    print(f"\nplant CS (Case {case} parameters): {n} values equal to the bit over {STOP} s")
    if case == 2:
        ref = _cs(p2, _plant_profile(), {})
        assert not np.array_equal(ref["d[1]"], a["d[1]"]), "Case 2's disturbance parameters change nothing"


def _measurement_signals(p2, arrays):
    """Controller inputs (of `arrays`: q, nu1, nu2, delta): the FMI 2.0 plant's outputs on
    the profile, one row per communication point (held over the step by simulate_fmu)."""
    names = [n for n in loop.PLANT_TO_CTRL if n.split("[")[0] in arrays]
    res = editions.simulate_fmu(str(p2), fmi_type="CoSimulation", start_time=0.0, stop_time=STOP,
                                output_interval=H, input=_plant_profile(), output=names)
    sig = np.zeros(len(res), dtype=[("time", np.float64)] + [(n, np.float64) for n in names])
    for n in sig.dtype.names:
        sig[n] = res[n]
    return sig


@pytest.mark.parametrize("arrays", [("q", "delta"), ("nu1", "nu2")], ids=["q,delta", "nu1,nu2"])
@pytest.mark.parametrize("case", [1, 2])
def test_simulate_fmu_controller_cs_equals_fmi2(case, arrays):
    c2, c3 = _pair(CONTROLLER)
    sig = _measurement_signals(_pair(PLANT)[0], arrays)
    sv = _case(case)["controller"]
    a, b = _cs(c2, sig, sv), _cs(c3, sig, sv)
    assert len(a) == int(round(STOP / H)) + 1
    n = assert_bit_identical(a, b, f"controller CS, Case {case} parameters, inputs {arrays}")
    print(f"\ncontroller CS (Case {case} parameters, inputs {arrays}): {n} values equal to the bit over {STOP} s")
    assert np.ptp(a["tau_d[1]"]) > 0, "the controller's torque never moved: the input reached nothing"


def test_simulate_fmu_plant_me_cvode_equals_fmi2():
    p2, p3 = _pair(PLANT)
    sig = gimbal_profile(H, ME_STOP)
    outs = _outputs(p2)
    a = run_me(sig, ME_STOP, H, solver="CVode", rtol=ME_RTOL, outputs=outs, fmu=p2)
    b = run_me(sig, ME_STOP, H, solver="CVode", rtol=ME_RTOL, outputs=outs, fmu=p3)
    assert a.events == b.events and a.state_events == b.state_events
    n = assert_bit_identical(a.raw, b.raw, "plant ME (CVode), every sample")
    print(f"\nplant ME CVode rtol {ME_RTOL}: {n} values of {len(a.raw)} samples equal to the bit over {ME_STOP} s")


def _loop_pair():
    """(FMI 2.0 folder, FMI 3.0 folder), both FMUs present in each."""
    (p2, p3), _ = _pair(PLANT), _pair(CONTROLLER)
    return p2.parent, p3.parent


def test_closed_loop_case1_full_run_equals_fmi2():
    d2, d3 = _loop_pair()
    case = _case(1)
    stop, h = case["stop_time"], case["step_size"]
    started = time.perf_counter()
    a = loop.run_closed_loop(case, stop, h, record_every=1, fmu_dir=str(d2))
    mid = time.perf_counter()
    b = loop.run_closed_loop(case, stop, h, record_every=1, fmu_dir=str(d3))
    end = time.perf_counter()
    assert len(a) == loop.steps_of(stop, h) + 1
    n = assert_bit_identical(a, b, "Case 1 closed loop")
    print(f"\nCase 1 closed loop, {stop} s at {h} s: {n} recorded values equal to the bit "
          f"(FMI 2.0 {mid - started:.1f} s, FMI 3.0 {end - mid:.1f} s)")


def test_closed_loop_case2_simulate_equals_fmi2():
    d2, d3 = _loop_pair()
    case = _case(2)
    runs = []
    for d in (d2, d3):
        blobs = [loop.FmuBlob.read(d / f"{m}.fmu", m) for m in (loop.PLANT, loop.CONTROLLER)]
        runs.append(loop.simulate(*blobs, case["plant"], case["controller"], 2.0, case["step_size"], 10))
    a, b = runs
    assert a.error == b.error == ""
    assert_bit_identical(a.res, b.res, "Case 2 closed loop records")
    assert_bit_identical(a.fine, b.fine, "Case 2 closed loop fine records")
    ref = loop.run_closed_loop(_case(1), 2.0, case["step_size"], record_every=10, fmu_dir=str(d3))
    assert not np.array_equal(ref["plant.q[1]"], b.res["plant.q[1]"]), "Case 2's start values changed nothing"


class _Recorder:
    """A stand-in for fmpy's FMU3Slave that records the get/set calls it gets."""

    def __init__(self):
        self.calls = []

    def getFloat64(self, vrs, n):
        self.calls.append(("getFloat64", list(vrs), n))
        return [float(k) for k in range(n)]

    def setFloat64(self, vrs, values):
        self.calls.append(("setFloat64", list(vrs), len(values)))


def test_fmi3_adapter_exchanges_whole_arrays_in_one_call():
    _, p3 = _pair(PLANT)
    _, c3 = _pair(CONTROLLER)
    inst = {}
    for path in (p3, c3):
        _, ex = editions.description(path)
        i = loop.Instance3.__new__(loop.Instance3)  # no library loaded: only the call plans
        i.ex, i.fmu = ex, _Recorder()
        inst[ex.md.modelName] = i
    p, c = inst["AuvCmgPlant"], inst["FtcesoSmcController"]
    c.set_reals(loop.PLANT_TO_CTRL)(p.get_reals(loop.PLANT_TO_CTRL)())
    p.set_reals(loop.CTRL_TO_PLANT)(c.get_reals(loop.CTRL_TO_PLANT)())
    vr = lambda i, n: i.ex.vr[n]  # noqa: E731
    meas = ["q", "nu1", "nu2", "delta"]
    assert p.fmu.calls == [("getFloat64", [vr(p, n) for n in meas], 14),
                           ("setFloat64", [vr(p, "delta_dot_cmd")], 4)]
    assert c.fmu.calls == [("setFloat64", [vr(c, n) for n in meas], 14),
                           ("getFloat64", [vr(c, "delta_dot_cmd")], 4)]
    # a part of an array (FINE's q_e[1..3] of the 4 of q_e) is read whole and picked
    got = c.get_reals(["q_e[2]", "q_e[3]"])()
    assert c.fmu.calls[-1] == ("getFloat64", [vr(c, "q_e")], 4) and got == [1.0, 2.0]
    with pytest.raises(ValueError, match="whole arrays"):
        p.set_reals(["delta_dot_cmd[1]"])
