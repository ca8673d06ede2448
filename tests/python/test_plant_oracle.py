"""AuvCmgPlant FMU, open loop, against the independent numpy oracle (oracle/plant.py).

Tolerance. FMU and oracle implement the same equations with the same scheme (classic
RK4, same substep count and substep start times, q normalised after every substep,
inputs held over the step), so their results differ only by floating-point evaluation
order (operation order, libm sin/cos, the 6x6 solve) amplified by the dynamics. In the
oracle, two differently written right-hand sides give ~1e-14 over 20 s for these
profiles (test_oracle_selfcheck.test_fp_evaluation_order_sensitivity_is_tiny), so a
tolerance of 1e-6 * max(1, max|value|) per variable leaves eight orders of margin for
that, while any modelling difference (a sign, a coefficient, a missing term, a different
substep count, see test_substep_rule) shows up far above it. Changing the substep count
from 10 to 11 at h = 0.01 moves results only ~1e-8, so the substep rule is checked
separately at coarse steps where it matters (>1e-5).

Run with -s to see the max abs difference per variable group.
"""

import numpy as np
import pytest

import fmu_helpers as fh
from oracle import plant as op
from profiles import PROFILES

TOL = 1e-6
H = 0.01
STOP = 20.0
H_MAX = 0.001


def _compare(fmu_res, oracle_Y, names, title, tol=TOL):
    report = fh.max_abs_diff_by_group(fmu_res.values, oracle_Y, names)
    print("\n" + fh.format_report(title, report))
    bad = []
    for n in names:
        a, b = fmu_res[n], oracle_Y[n]
        scale = max(1.0, float(np.max(np.abs(b))))
        d = np.abs(a - b)
        if not np.all(d <= tol * scale):
            i = int(np.argmax(d))
            bad.append(f"{n}: max |diff| {d[i]:.3e} at t = {fmu_res.time[i]:.3f} "
                       f"(fmu {a[i]:.9g}, oracle {b[i]:.9g}, allowed {tol * scale:.1e})")
    assert not bad, "FMU and oracle disagree:\n  " + "\n  ".join(bad)
    return report


@pytest.mark.parametrize("profile", PROFILES, ids=[p.name for p in PROFILES])
def test_open_loop_against_oracle(plant_fmu, profile):
    n = int(round(STOP / H))
    U = profile.table(H, n)
    params = profile.full_params()
    params["h_max"] = H_MAX
    start_values = dict(profile.params, h_max=H_MAX)

    t, Y, _ = op.simulate(params, U, H, n)
    names = op.output_names()
    res = fh.run_slave_loop(plant_fmu, H, n, op.INPUT_NAMES, U, start_values, names)
    np.testing.assert_array_equal(res.time, t)
    for n_ in names:
        assert np.all(np.isfinite(res[n_])), n_

    if profile.name == "clamp":  # the profile must really exercise the rate limit
        rm = params["rate_max"]
        sat = np.abs(np.stack([Y[f"delta_dot[{k}]"] for k in range(1, 5)])) == rm
        assert sat.mean() > 0.1
        cmd = np.stack([U[:, k] for k in range(4)])
        assert np.max(np.abs(cmd)) > rm * 1.4
    _compare(res, Y, names, f"[{profile.name}] {profile.description}: FMU - oracle, "
                             f"{STOP:g} s, h = {H}, h_max = {H_MAX}")


# (H, h_max, n): round when H/h_max is within 1e-9 of an integer, else ceil
SUBSTEP_CASES = [
    (0.27, 0.09, 3),        # 0.27/0.09 = 3.0000000000000004 -> 3, not 4
    (0.56, 0.08, 7),        # 0.56/0.08 = 7.000000000000001 -> 7, not 8
    (0.1, 0.03, 4),         # 3.33 -> 4
    (0.1, 0.1, 1),
]


@pytest.mark.parametrize("H_, h_max, n_sub", SUBSTEP_CASES, ids=[f"H{c[0]}_hmax{c[1]}" for c in SUBSTEP_CASES])
def test_substep_rule(plant_fmu, H_, h_max, n_sub):
    """Coarse communication steps, where the number of RK4 substeps changes the result by
    ~1e-5: the FMU must match the oracle with n substeps, and must NOT match n-1 or n+1."""
    assert op.n_substeps(H_, h_max) == n_sub
    profile = next(p for p in PROFILES if p.name == "steps_tau_dext")
    n = int(round(STOP / H_))
    U = profile.table(H_, n)
    params = profile.full_params()
    params["h_max"] = h_max
    start_values = dict(profile.params, h_max=h_max)
    names = op.output_names()
    _, Y, X = op.simulate(params, U, H_, n)
    res = fh.run_slave_loop(plant_fmu, H_, n, op.INPUT_NAMES, U, start_values, names)
    _compare(res, Y, names, f"[substeps H={H_}, h_max={h_max}, n={n_sub}] FMU - oracle")
    state_names = [f"nu2[{k}]" for k in (1, 2, 3)] + [f"q[{k}]" for k in (1, 2, 3, 4)]
    for alt in (n_sub - 1, n_sub + 1):
        if alt < 1:
            continue
        _, Y_alt, _ = op.simulate(params, U, H_, n, substeps=alt)
        worst = max(float(np.max(np.abs(res[s] - Y_alt[s]))) for s in state_names)
        print(f"  oracle with {alt} substeps differs from the FMU by {worst:.2e}")
        assert worst > 10 * TOL, f"test cannot tell {n_sub} from {alt} substeps"
