"""The main command of the README, `bash scripts/run-case.sh`, on a short horizon.

Runs the real command line (`bash scripts/run-case.sh --case N --stop 2 --out DIR`) with
FMUS_PACKAGED=1, so that it uses the FMUs the suite packaged instead of calling cargo again
(scripts/test.sh packages with RUSTFLAGS="-D warnings"; another cargo call without them
would recompile the workspace), and PYTHON set to this interpreter. Checks the CSV against
the FMUs' model descriptions (the columns, in order), the row count for the horizon and
the recording interval, the time grid, finite values, and that every figure the README
lists is written as a non-empty PNG and that no other file is.

The attitude the figures draw (auvcmg.plots.tracked_attitude): the package's Euler angles of
a quaternion (auvcmg.attitude.euler_zyx, used for the desired q_d) equal the plant FMU's own
`euler` output for its recorded `q` at every sample, and known rotations give their angles;
the unwrapped actual and desired angles move between 10 ms samples by no more than their
body rates allow (Euler kinematics), so no wrap is left (Case 1's raw roll wraps at ~1.1 s).
"""

import csv
import math
import os
import subprocess
import sys

import numpy as np
import pytest
from fmpy import read_model_description

import fmu_helpers
from auvcmg.attitude import euler_zyx, unwrap_tracked
from auvcmg.plots import tracked_attitude, vec

ROOT = fmu_helpers.REPO_ROOT
STOP = 2.0
STEP = 0.001  # the cases' communication step (target/fmu/cases/CaseN.json, checked below)
RECORD_DT = 0.01  # scripts/run_case.py records every 10 ms and at the end

# The figures of README.md ("The two commands"), the paper's Figs. 3-12 (Case 1) and
# 13-22 (Case 2).
FIGURE_NAMES = ["attitude_position", "quaternion_error", "rate_error", "sliding_and_estimation_error",
                "desired_torque", "torque_error", "gimbal_rates", "singular_measure", "momentum_path", "path_3d"]
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
# euler_zyx against the plant's euler: the same operations in numpy and in Rust, apart from
# the last-bit differences of the two libms' atan2/asin (4.4e-16 rad measured).
EULER_ATOL = 1e-14
# An Euler angle moves between samples at most dt * max(bound at the two ends) (the
# kinematics of step_bounds); the steps reach 0.997 of it where the rate peaks (measured on
# 60 s of both cases), a margin of 1.5 covers the rate's change within 10 ms. A wrap left in
# is a step of ~360 deg, a jump between the two ZYX branches ~180 deg: far above the bound
# (at most ~3.3 deg here).
KINEMATIC_MARGIN = 1.5
MIN_PNG_BYTES = 5000  # a blank 110-dpi figure with axes and a title is well above 10 kB


def figures(case):
    first = 3 if case == 1 else 13
    return [f"fig{first + i:02d}_{name}.png" for i, name in enumerate(FIGURE_NAMES)]


def quat_mul(a, b):
    """Hamilton product, scalar last."""
    av, aw, bv, bw = np.asarray(a[:3]), a[3], np.asarray(b[:3]), b[3]
    return np.concatenate([aw * bv + bw * av + np.cross(av, bv), [aw * bw - av @ bv]])


def axis_quat(axis, angle):
    q = np.zeros(4)
    q[axis] = math.sin(angle / 2)
    q[3] = math.cos(angle / 2)
    return q


def step_bounds(angles, rates, t):
    """Per 10 ms step and axis, the largest change of [phi, theta, psi] that body rates
    [p, q, r] allow: phi' = p + (q sin phi + r cos phi) tan theta, theta' = q cos phi -
    r sin phi, psi' = (q sin phi + r cos phi) / cos theta, each bounded with |q| + |r|."""
    p, q, r = np.abs(rates).T
    theta = angles[:, 1]
    b = np.stack([p + (q + r) * np.abs(np.tan(theta)), q + r, (q + r) / np.cos(theta)], axis=1)
    return np.maximum(b[:-1], b[1:]) * np.diff(t)[:, None]


def test_euler_zyx_of_known_rotations():
    """euler_zyx is ZYX: q = q_z(psi) (x) q_y(theta) (x) q_x(phi) gives [phi, theta, psi],
    and -q the same; each pure rotation gives its own angle (the signs)."""
    for phi, theta, psi in [(0.3, -0.4, 1.2), (-2.9, 1.1, -3.0), (3.0, -1.4, 0.1)]:
        q = quat_mul(axis_quat(2, psi), quat_mul(axis_quat(1, theta), axis_quat(0, phi)))
        np.testing.assert_allclose(euler_zyx(q), [phi, theta, psi], rtol=0, atol=1e-12)
        np.testing.assert_allclose(euler_zyx(-q), [phi, theta, psi], rtol=0, atol=1e-12)
    for axis in range(3):
        expected = np.zeros(3)
        expected[axis] = 0.7
        np.testing.assert_allclose(euler_zyx(axis_quat(axis, 0.7)), expected, rtol=0, atol=1e-15)
    # A batch keeps its shape.
    assert euler_zyx(np.tile([0.0, 0.0, 0.0, 1.0], (5, 1))).shape == (5, 3)


def test_unwrap_tracked_puts_the_desired_on_the_final_turn():
    """An actual roll from 0 up through +180 (wrapped to -180) to +335 deg, a desired one at
    -25 deg: the actual unwraps to the ramp, the desired is drawn at +335 deg."""
    ramp = np.radians(np.linspace(0.0, 335.0, 200))
    wrapped = np.angle(np.exp(1j * ramp))
    assert np.max(np.abs(np.diff(wrapped))) > np.pi  # the input wraps
    actual, desired = unwrap_tracked(wrapped[:, None], np.full((200, 1), np.radians(-25.0)))
    np.testing.assert_allclose(actual[:, 0], ramp, rtol=0, atol=1e-12)
    np.testing.assert_allclose(desired[:, 0], np.radians(335.0), rtol=0, atol=1e-12)


def expected_columns(plant_fmu, controller_fmu):
    """time, then the plant's Real outputs, the controller's Real outputs and its Boolean
    outputs, each in model-description order."""
    def outputs(path, kind):
        md = read_model_description(str(path))
        return [v.name for v in md.modelVariables if v.causality == "output" and v.type == kind]

    return (["time"] + ["plant." + n for n in outputs(plant_fmu, "Real")]
            + ["ctrl." + n for n in outputs(controller_fmu, "Real")]
            + ["ctrl." + n for n in outputs(controller_fmu, "Boolean")])


def test_readme_documents_the_command_and_the_figures():
    readme = (ROOT / "README.md").read_text()
    assert "bash scripts/run-case.sh" in readme
    assert "--stop" in readme and "--out" in readme
    for f in figures(1) + [figures(2)[0], figures(2)[-1]]:  # Case 2: "the same ten numbered 13-22"
        assert f in readme, f"README.md does not list {f}"


@pytest.mark.parametrize("case", [1, 2])
def test_run_case_command(case, tmp_path, plant_fmu, controller_fmu):
    import json

    spec = json.loads((plant_fmu.parent / "cases" / f"Case{case}.json").read_text())
    assert spec["step_size"] == STEP
    out = tmp_path / f"case{case}"
    env = dict(os.environ, FMUS_PACKAGED="1", PYTHON=sys.executable)
    cmd = ["bash", "scripts/run-case.sh", "--case", str(case), "--stop", str(STOP), "--out", str(out)]
    p = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stdout}\n{p.stderr}"
    assert "== building both FMUs" not in p.stdout and "FMUs already packaged (FMUS_PACKAGED=1)" in p.stdout, \
        "run-case.sh packaged again"
    assert "all values finite: True" in p.stdout

    csv_path = out / f"case{case}.csv"
    assert sorted(x.name for x in out.iterdir()) == sorted([csv_path.name] + figures(case))

    with open(csv_path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    assert header == expected_columns(plant_fmu, controller_fmu)
    n_rows = int(round(STOP / RECORD_DT)) + 1  # t = 0, every 10 ms, and the end (a multiple here)
    assert len(body) == n_rows, f"{len(body)} rows, expected {n_rows} for {STOP} s every {RECORD_DT} s"
    assert all(len(r) == len(header) for r in body)
    data = np.array([[float(x) for x in r] for r in body])
    assert np.all(np.isfinite(data)), "non-finite values in the CSV"
    t = data[:, 0]
    np.testing.assert_allclose(t, np.arange(n_rows) * RECORD_DT, rtol=0, atol=1e-12)
    assert math.isclose(t[-1], STOP, abs_tol=1e-12)
    # The run moved: the attitude error and the command are not their start values.
    col = {n: i for i, n in enumerate(header)}
    assert np.ptp(data[:, col["ctrl.q_e[4]"]]) > 1e-3
    assert np.max(np.abs(data[:, col["ctrl.delta_dot_cmd[1]"]])) > 0
    # Booleans are written as 0/1.
    for n in header:
        if n == "ctrl.singular":
            assert set(np.unique(data[:, col[n]])) <= {0.0, 1.0}

    # The attitude of fig. 3 / 13. The conversion applied to q_d is the plant's own: equal to
    # the FMU's euler output for the recorded q.
    res = {n: data[:, i] for i, n in enumerate(header)}
    np.testing.assert_allclose(euler_zyx(vec(res, "plant.q", 4)), vec(res, "plant.euler", 3), rtol=0, atol=EULER_ATOL)
    actual, desired = tracked_attitude(res)
    if case == 1:  # the window holds the roll wrap of the issue (+180 -> -180 deg at ~1.1 s)
        assert np.max(np.abs(np.diff(res["plant.euler[1]"]))) > math.radians(300)
    for what, angles, rates in [("actual", actual, vec(res, "plant.nu2", 3)),
                                ("desired", desired, vec(res, "ctrl.nu_d", 3))]:
        steps = np.abs(np.diff(angles, axis=0))
        bound = KINEMATIC_MARGIN * step_bounds(angles, rates, t)
        worst = np.unravel_index(np.argmax(steps - bound), steps.shape)
        assert np.all(steps <= bound), \
            (f"{what} Euler angle {worst[1] + 1} steps by {math.degrees(steps[worst]):.3f} deg at "
             f"t = {t[worst[0]]:.2f} s, its rates allow {math.degrees(bound[worst]):.3f} deg")

    for name in figures(case):
        png = out / name
        blob = png.read_bytes()
        assert blob[:8] == PNG_SIGNATURE, f"{name} is not a PNG"
        assert len(blob) >= MIN_PNG_BYTES, f"{name} has {len(blob)} bytes"
        # IHDR: width and height (big-endian) of a real figure, not an empty image.
        w, h = int.from_bytes(blob[16:20], "big"), int.from_bytes(blob[20:24], "big")
        assert w >= 400 and h >= 300, f"{name} is {w}x{h}"
