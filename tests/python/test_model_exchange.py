"""AuvCmgPlant as FMI 2.0 Model Exchange (fmpy's CVode and forward Euler) against the same
FMU's Co-Simulation interface, its events, its quaternion norm and its directional
derivatives (the runs: auvcmg.model_exchange).

Input: the open-loop gimbal-rate profile of inputs.gimbal_rates (the CSV of
test_simulate_fmu_inputs), sampled at t_i = i*H and held over [t_i, t_i+H]; the Co-Simulation
plant gets the samples, Model Exchange their staircase (auvcmg.model_exchange.held), so that
both integrate the same piecewise-constant input. STOP = 5 s (it reaches the 4 s step of
gimbal 1; the vehicle spins up to |p| ~ 3.4 rad/s, a demanding but smooth case).

Tolerances: never picked after the fact. Each comparison A - B is bounded by estimates of the
errors of A and of B, measured in the same test by running each integrator a second time with
a finer setting, times a safety factor fixed here:

- Co-Simulation (RK4, h = h_max): e_CS(h) ~ |CS(h) - CS(h/2)| * 2. RK4 is fourth order on a
  smooth right-hand side (e(h) ~ 16/15 of the difference), the factor 2 is what Richardson gives
  for any order >= 1, so the estimate holds even where the smooth theory does not (test c).
- CVode (BDF, rtol, atol = rtol * nominal): e_CV(rtol) ~ |CV(rtol) - CV(rtol/10)| * 10/9, from
  tolerance proportionality (the global error of an adaptive solver scales roughly like its
  tolerance; the runs below show a factor ~10 per decade).
- forward Euler (step h): e_E(h) ~ |E(h) - E(h/2)| * 2, the first-order Richardson estimate,
  asymptotically exact; the observed order (error ratio h : h/2 near 2) is checked as well.

SAFETY = 10 where an adaptive solver's estimate enters (tolerance proportionality is only
approximate), 3 for the Euler-only estimate. A rounding floor of 1e-12 * max(1, |value|) (far
below every estimate) keeps a tolerance from being 0 where both integrators are exact (delta:
a held rate integrates exactly in RK4, Euler and BDF, up to CVode's Newton convergence).

Run with -s to see the measured numbers.
"""

import functools
import math

import numpy as np
import pytest

from auvcmg import model_exchange as me
from inputs import gimbal_profile

H = 0.01          # communication step of the Co-Simulation plant = the input sample time
STOP = 5.0
H_MAX = 1e-3      # the plant's default internal RK4 step
RTOL = 1e-8
EULER_H = 1e-3
SAFETY = 10.0
SAFETY_EULER = 3.0
FLOOR = 1e-12
GROUPS = ("eta1", "q", "nu1", "nu2", "delta")
D_OUT = [f"d[{k}]" for k in range(1, 4)]
OUTPUTS = me.STATES + D_OUT


@functools.lru_cache(maxsize=None)
def _start_values(fmu):
    from fmpy import read_model_description
    return {v.name: float(v.start) for v in read_model_description(str(fmu)).modelVariables
            if v.type == "Real" and v.start is not None}


def _sets(name):
    return me.parameter_set(name)


@functools.lru_cache(maxsize=None)
def _signals():
    return gimbal_profile(H, STOP)


@functools.lru_cache(maxsize=None)
def cs_run(fmu, params, h_max):
    return me.run_cs(_signals(), STOP, H, dict(_sets(params), h_max=h_max), OUTPUTS, fmu=fmu)


@functools.lru_cache(maxsize=None)
def cv_run(fmu, params, rtol):
    return me.run_me(_signals(), STOP, H, "CVode", rtol, _sets(params), OUTPUTS, fmu=fmu)


@functools.lru_cache(maxsize=None)
def euler_run(fmu, params, h):
    """Euler at step h, on the grid of H (every H/h-th sample)."""
    r = me.run_me(_signals(), STOP, h, "Euler", start_values=_sets(params), outputs=OUTPUTS, fmu=fmu)
    k = int(round(H / h))
    return me.Run(r.time[::k], {n: v[::k] for n, v in r.values.items()}, r.raw, r.events, r.state_events, r.wall_s)


def group_diff(a, b):
    """group -> max over its components and the grid of |a - b|."""
    out = {}
    for g in GROUPS:
        names = [n for n in me.STATES if n.startswith(g + "[")]
        out[g] = max(float(np.max(np.abs(a[n] - b[n]))) for n in names)
    return out


def group_scale(a):
    out = {}
    for g in GROUPS:
        names = [n for n in me.STATES if n.startswith(g + "[")]
        out[g] = max(1.0, max(float(np.max(np.abs(a[n]))) for n in names))
    return out


def report(title, columns):
    """Print a table group x columns (dict name -> dict group -> value)."""
    names = list(columns)
    lines = [title, "  " + f"{'group':<7}" + "".join(f"{n:>14}" for n in names)]
    for g in GROUPS:
        lines.append("  " + f"{g:<7}" + "".join(f"{columns[n][g]:14.3e}" for n in names))
    print("\n" + "\n".join(lines))


def check(measured, tol, what):
    bad = {g: f"{measured[g]:.3e} > {tol[g]:.3e}" for g in GROUPS if not measured[g] <= tol[g]}
    assert not bad, f"{what}: {bad}"


# ---------------------------------------------------------------------------------------------

def test_model_description_declares_model_exchange(plant_fmu):
    """What the runs below rely on: ME with exact directional derivatives, no
    completedIntegratorStep, 17 states in the documented order with their der() variables in
    ModelStructure/Derivatives, 3 event indicators, the nominals; getReal of a state's output
    variable is the state."""
    from fmpy import read_model_description
    md = read_model_description(str(plant_fmu))
    mex = md.modelExchange
    assert mex is not None and md.coSimulation is not None
    assert mex.providesDirectionalDerivative
    assert not mex.needsCompletedIntegratorStep  # fmpy's reading of completedIntegratorStepNotNeeded="true"
    assert md.numberOfContinuousStates == 17 and md.numberOfEventIndicators == 3
    assert [u.variable.name for u in md.derivatives] == me.DERIVATIVES
    assert [u.variable.derivative.name for u in md.derivatives] == me.STATES
    p = me.MePoint(plant_fmu)
    try:
        p.start()
        nominal = {"eta1": 10.0, "nu2": 0.1}
        expect = [nominal.get(s.split("[")[0], 1.0) for s in me.STATES]
        np.testing.assert_array_equal(p.nominals(), expect)
        x = p.states()
        np.testing.assert_array_equal(x, p.get(me.STATES))
        assert p.event_indicators().tolist() == [1.0, 1.0, 1.0]  # c_sig = 0 on every axis
    finally:
        p.close()


@pytest.mark.parametrize("params", ["A", "Case2"])
def test_right_hand_side_is_the_co_simulation_one(plant_fmu, params):
    """Before any integrator: at the Co-Simulation plant's states (every 10th communication
    point of its run), the ME right-hand side (setTime, setContinuousStates, the held input,
    getDerivatives) equals the der() variables the CS plant reports there. Same equations, so
    the only difference allowed comes from |q| = 1 up to a few ulps in the CS state (q/|q| and
    K_Q (1 - |q|^2) q in ME): 1e-14 * max(1, |der|). The sign of Case 2 is latched from nu2_0 =
    the state's nu2 (CS uses sign0(nu2))."""
    cs = me.run_cs(_signals(), STOP, H, dict(_sets(params), h_max=H_MAX), me.STATES + me.DERIVATIVES,
                   fmu=plant_fmu)
    sig = _signals()
    p = me.MePoint(plant_fmu)
    worst = 0.0
    try:
        for i in range(1, len(cs.time), 10):
            x = np.array([cs[n][i] for n in me.STATES])
            p.start(dict(_sets(params), **{f"nu2_0[{k}]": x[9 + k] for k in range(1, 4)}))
            held_input = {n: sig[n][i - 1] for n in me.INPUTS if n in sig.dtype.names}  # row i-1 drove step i-1
            p.set(cs.time[i], x, held_input)
            d_me = p.derivatives()
            d_cs = np.array([cs[n][i] for n in me.DERIVATIVES])
            err = np.abs(d_me - d_cs) / np.maximum(1.0, np.abs(d_cs))
            worst = max(worst, float(np.max(err)))
            assert np.all(err <= 1e-14), (f"t = {cs.time[i]}: ME derivatives differ from CS der(): "
                                          f"{dict(zip(me.DERIVATIVES, d_me - d_cs))}")
    finally:
        p.close()
    print(f"\n[{params}] ME getDerivatives vs CS der() at {len(range(1, len(cs.time), 10))} CS states: "
          f"max relative diff {worst:.1e}")


def test_cvode_against_co_simulation(plant_fmu):
    """(a) CVode at rtol 1e-8 against the Co-Simulation plant (RK4, h_max = 1 ms), preset A."""
    cs, cs2 = cs_run(plant_fmu, "A", H_MAX), cs_run(plant_fmu, "A", H_MAX / 2)
    cv, cv10 = cv_run(plant_fmu, "A", RTOL), cv_run(plant_fmu, "A", RTOL / 10)
    assert cv.state_events == [] and len(cv.events) == len(_signals()) - 1  # one input event per step
    e_cs = {g: 2 * v for g, v in group_diff(cs, cs2).items()}
    e_cv = {g: 10 / 9 * v for g, v in group_diff(cv, cv10).items()}
    scale = group_scale(cs)
    tol = {g: SAFETY * (e_cs[g] + e_cv[g]) + FLOOR * scale[g] for g in GROUPS}
    measured = group_diff(cv, cs)
    print(f"\nCVode (rtol {RTOL:g}, {len(cv.events)} input events, {cv.wall_s:.1f} s; rtol/10: "
          f"{cv10.wall_s:.1f} s) vs CS (h_max {H_MAX:g}), {STOP:g} s")
    report("  max |diff| over the run", {"CV-CS": measured, "e_CS est": e_cs, "e_CV est": e_cv,
                                          "CV/10-CS": group_diff(cv10, cs), "tolerance": tol})
    check(measured, tol, "CVode vs Co-Simulation")


def test_euler_against_co_simulation(plant_fmu):
    """(b) fmpy's fixed-step forward Euler (h = 1 ms, one step per output interval) against the
    Co-Simulation plant: within the first-order error estimate, and first order indeed."""
    cs, cs2 = cs_run(plant_fmu, "A", H_MAX), cs_run(plant_fmu, "A", H_MAX / 2)
    eu, eu2 = euler_run(plant_fmu, "A", EULER_H), euler_run(plant_fmu, "A", EULER_H / 2)
    e_cs = {g: 2 * v for g, v in group_diff(cs, cs2).items()}
    e_eu = {g: 2 * v for g, v in group_diff(eu, eu2).items()}
    scale = group_scale(cs)
    tol = {g: SAFETY_EULER * (e_eu[g] + e_cs[g]) + FLOOR * scale[g] for g in GROUPS}
    measured, measured2 = group_diff(eu, cs), group_diff(eu2, cs)
    print(f"\nEuler h = {EULER_H:g} ({eu.wall_s:.1f} s) and h/2 ({eu2.wall_s:.1f} s) vs CS (h_max {H_MAX:g})")
    ratio = {g: measured[g] / measured2[g] if measured2[g] > 0 else float("nan") for g in GROUPS}
    report("  max |diff| over the run", {"E(h)-CS": measured, "E(h/2)-CS": measured2, "e_E est": e_eu,
                                          "ratio": ratio, "tolerance": tol})
    check(measured, tol, "Euler vs Co-Simulation")
    # first order: halving h halves the error, wherever the error is above rounding
    for g in GROUPS:
        if measured2[g] > 1e6 * FLOOR * scale[g]:
            assert 1.6 <= ratio[g] <= 2.4, f"{g}: error ratio {ratio[g]:.3f} for h : h/2, first order expected"


def _sign_changes(run, k):
    x = run[f"nu2[{k}]"]
    i = np.flatnonzero(np.sign(x[1:]) * np.sign(x[:-1]) < 0)
    return [(float(run.time[j]), float(run.time[j + 1])) for j in i]


def test_case2_sign_disturbance_events(plant_fmu):
    """(c) Case 2 (c_sig = 0.1 on every axis): CVode sees the sign switches as state events
    (the FMU latches the sign in fmi2NewDiscreteStates: the disturbance output d[k] jumps by
    c_sig or 2 c_sig across the event), one per sign change of nu2 in the Co-Simulation result,
    and agrees with the Co-Simulation plant.

    The CS plant evaluates sign0(nu2) at every RK4 stage, so over the one internal step that
    contains a switch it integrates a discontinuous right-hand side with stage weights that do
    not match where the switch falls: a local error up to (1/3) * 2 c_sig / M_kk * h in nu2[k]
    (M_kk the diagonal of the mass matrix), first order in h and not smooth in h (it depends on
    where the switch falls in the step), so the difference of two neighbouring steps can cancel
    by chance. The CS error is therefore estimated against a run 16 times finer,
    e_CS(h) ~ |CS(h) - CS(h/16)| * 16/15 (first order; CS(h/16)'s own switch errors are 16 times
    smaller whatever the phases). CVode locates each switch by root finding and restarts there,
    so its error stays at its tolerance level (estimated as in (a))."""
    pc = _sets("Case2")
    c_sig = [pc[f"c_sig[{k}]"] for k in range(1, 4)]
    assert c_sig == [0.1, 0.1, 0.1]
    cs, cs16 = cs_run(plant_fmu, "Case2", H_MAX), cs_run(plant_fmu, "Case2", H_MAX / 16)
    cv, cv10 = cv_run(plant_fmu, "Case2", RTOL), cv_run(plant_fmu, "Case2", RTOL / 10)

    # the events: which axis switched (the d jump), its size, nu2 of that axis at the event
    jumps = np.array([me.event_jumps(cv, d) for d in D_OUT]).T   # (events, 3)
    t_raw = np.asarray(cv.raw["time"])
    lines = []
    axes = []
    for te, jump in zip(cv.state_events, jumps):
        i = int(np.flatnonzero(t_raw == te)[0])
        nu2 = [float(cv.raw[f"nu2[{k}]"][i]) for k in range(1, 4)]
        moved = [k for k in range(3) if jump[k] != 0.0]
        assert moved, f"state event at t = {te!r} without a change of the latched sign"
        for k in moved:
            rel = abs(jump[k]) / c_sig[k]
            assert min(abs(rel - 1), abs(rel - 2)) < 1e-9, f"t = {te}: d[{k + 1}] jumps {jump[k]}"
            assert abs(nu2[k]) <= 1e-10, f"t = {te}: latched sign {k + 1} changed at nu2 = {nu2[k]}"
        axes.append(moved)
        lines.append(f"    t = {te:.12g}  d jumps {np.round(jump, 12).tolist()}  nu2 {['%.1e' % v for v in nu2]}")
    print(f"\nCase 2, CVode rtol {RTOL:g}: {len(cv.state_events)} state events "
          f"(+ {len(cv.events) - len(cv.state_events)} input events), {cv.wall_s:.1f} s\n" + "\n".join(lines))

    # every sign change of nu2 in the CS result (on the 10 ms grid) has its state event
    n_changes = 0
    for k in range(1, 4):
        for t0, t1 in _sign_changes(cs, k):
            n_changes += 1
            hit = [te for te, ax in zip(cv.state_events, axes) if k - 1 in ax and t0 - H <= te <= t1 + H]
            assert hit, f"nu2[{k}] changes sign in ({t0}, {t1}) in CS, no state event of CVode there"
            print(f"    CS: nu2[{k}] changes sign in ({t0:.2f}, {t1:.2f}); CVode event at {hit[0]:.9f}")
    assert n_changes >= 1, "the Case 2 run must cross nu2 = 0 at least once"
    assert len(cv.state_events) >= n_changes

    e_cs = {g: 16 / 15 * v for g, v in group_diff(cs, cs16).items()}
    e_cv = {g: 10 / 9 * v for g, v in group_diff(cv, cv10).items()}
    scale = group_scale(cs)
    tol = {g: SAFETY * (e_cs[g] + e_cv[g]) + FLOOR * scale[g] for g in GROUPS}
    measured = group_diff(cv, cs)
    # the a-priori size of one switch's error in nu2 (printed for comparison with e_CS)
    sv = dict(_start_values(plant_fmu), **pc)
    m_kk = [sv["Ix"] - sv["K_pd"], sv["Iy"] - sv["M_qd"], sv["Iz"] - sv["N_rd"]]
    per_switch = [2 * c / m * H_MAX / 3 for c, m in zip(c_sig, m_kk)]
    print(f"  one switch's RK4 error in nu2 at most ~ {['%.1e' % v for v in per_switch]} (x, y, z); "
          f"CS(h) - CS(h/2) = {group_diff(cs, cs_run(plant_fmu, 'Case2', H_MAX / 2))['nu2']:.2e} in nu2")
    report("  max |diff| over the run", {"CV-CS": measured, "CV-CS(h/16)": group_diff(cv, cs16),
                                          "e_CS est": e_cs, "e_CV est": e_cv, "tolerance": tol})
    check(measured, tol, "Case 2: CVode vs Co-Simulation")


def test_quaternion_norm_stays_at_tolerance_level(plant_fmu):
    """(d) The ME state q is never renormalised; K_Q (1 - |q|^2) q makes |q| = 1 an attracting
    invariant of the exact flow. So | |q| - 1 | = | |q| - |q_exact| | <= |q - q_exact|_2
    <= 2 max_i |q_i - q_exact,i|: the norm defect is bounded by CVode's global error in q,
    estimated as in (a) from the run at rtol/10; bound = SAFETY * 2 * e_CV(q)."""
    lines = []
    for params in ("A", "Case2"):
        cv, cv10 = cv_run(plant_fmu, params, RTOL), cv_run(plant_fmu, params, RTOL / 10)
        e_q = 10 / 9 * group_diff(cv, cv10)["q"]
        bound = SAFETY * 2 * e_q + FLOOR
        defect = float(np.max(me.quaternion_norm_defect(cv)))
        defect10 = float(np.max(me.quaternion_norm_defect(cv10)))
        cs = cs_run(plant_fmu, params, H_MAX)
        dist = float(np.max(np.sqrt(sum((cv[f"q[{i}]"] - cs[f"q[{i}]"]) ** 2 for i in range(1, 5)))))
        lines.append(f"  {params:<6} max||q|-1| {defect:.2e} (rtol/10: {defect10:.2e}); e_CV(q) {e_q:.2e}; "
                     f"bound {bound:.2e}; max |q_CV - q_CS|_2 {dist:.2e}")
        assert defect <= bound, f"{params}: max | |q| - 1 | = {defect:.3e} > {bound:.3e}"
    print(f"\nquaternion norm defect over the CVode runs (rtol {RTOL:g}, {STOP:g} s)\n" + "\n".join(lines))


# ---------------------------------------------------------------------------------------------
# (e) directional derivatives

N_POINTS = 60
EPS = np.finfo(float).eps


def _random_point(rng, rate_max):
    """A state, inputs and time away from the kinks: velocities and commands bounded away from 0
    (|u|u| etc.), |commands| <= 0.75 rate_max (clamp), pitch below 80 deg (Euler angles), q within
    1e-3 of unit norm."""
    def away(lo, hi, n):
        return rng.choice([-1.0, 1.0], n) * rng.uniform(lo, hi, n)
    while True:
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        e31 = 2 * (q[0] * q[2] - q[1] * q[3])
        if abs(e31) < math.sin(math.radians(80)):
            break
    q *= 1 + rng.uniform(-1e-3, 1e-3)
    x = np.concatenate([rng.uniform(-20, 20, 3), q, [rng.uniform(0.2, 2.5)], away(0.05, 0.5, 2),
                        away(0.02, 0.5, 3), rng.uniform(-math.pi, math.pi, 4)])
    u = np.concatenate([away(0.05, 0.75 * rate_max, 4), [rng.uniform(0, 10)], rng.uniform(-2, 2, 3)])
    return float(rng.uniform(0, 30)), x, u


def test_directional_derivatives_against_finite_differences(plant_fmu):
    """getDirectionalDerivative (forward AD) against central differences of getDerivatives /
    getReal, at N_POINTS random states, inputs and times per parameter set, for every
    (unknown = 17 derivatives + Real outputs, known = 17 states + 8 inputs).

    Step h_j = eps^(1/3) * max(|x_j|, nominal_j). The central difference D(h) has a truncation
    error c h^2 and a rounding error ~ delta F / h; with D(2h) computed too, D(2h) - D(h) = 3 c h^2
    (+ rounding), so T = |D(2h) - D(h)| / 3 estimates the truncation; the rounding of one
    evaluation of F_i is bounded by ~8 eps S_i, with S_i = |F_i| + sum_k |dF_i/dx_k| s_k (the size
    of the contributions that sum to F_i, s_k the scale of known k), giving R = 8 eps S_i / h_j.
    Tolerance: SAFETY * (T + R). A multi-known seed must also give the seeded sum of the columns
    (linearity of forward AD, to 64 eps of the sum of magnitudes)."""
    from fmpy import read_model_description
    md = read_model_description(str(plant_fmu))
    start = {v.name: v.start for v in md.modelVariables}
    rate_max = float(start["rate_max"])
    assert float(start["dead_zone"]) == 0.0
    outputs = [v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    unknowns = me.DERIVATIVES + outputs
    knowns = me.STATES + me.INPUTS
    nx = len(me.STATES)

    p = me.MePoint(plant_fmu)
    summary = []
    try:
        nominal = None
        for n_set, params in enumerate(("A", "PresetB", "Case2")):
            rng = np.random.default_rng(20261217 + n_set)
            pset = _sets(params)
            c_sig = [pset.get(f"c_sig[{k}]", float(start[f"c_sig[{k}]"])) for k in range(1, 4)]
            worst, n_checked, worst_lin = 0.0, 0, 0.0
            for _ in range(N_POINTS):
                t, x, u = _random_point(rng, rate_max)
                sv = dict(pset)
                sv.update({f"nu2_0[{k}]": x[9 + k] for k in range(1, 4)})  # the latched signs = sign(nu2)
                p.start(sv)
                if nominal is None:
                    nominal = p.nominals()
                inputs = dict(zip(me.INPUTS, u))

                def F(xx, uu):
                    p.set(t, xx, dict(zip(me.INPUTS, uu)))
                    return np.concatenate([p.derivatives(), p.get(outputs)])

                F0 = F(x, u)
                p.set(t, x, inputs)
                np.testing.assert_array_equal(p.states(), x)
                np.testing.assert_array_equal(p.get(me.STATES), x)
                z = p.event_indicators()
                z_expect = [x[10 + k] if c_sig[k] != 0 else 1.0 for k in range(3)]
                np.testing.assert_array_equal(z, z_expect)

                scale = np.concatenate([np.maximum(np.abs(x), nominal), np.maximum(np.abs(u), 1.0)])
                hstep = EPS ** (1 / 3) * scale
                AD = np.empty((len(unknowns), len(knowns)))
                D1 = np.empty_like(AD)
                D2 = np.empty_like(AD)
                for j, name in enumerate(knowns):
                    p.set(t, x, inputs)  # back at the point (the differences below move it)
                    AD[:, j] = p.directional(unknowns, [name], [1.0])
                    vals = []
                    for m in (1, -1, 2, -2):
                        xx, uu = x.copy(), u.copy()
                        if j < nx:
                            xx[j] += m * hstep[j]
                        else:
                            uu[j - nx] += m * hstep[j]
                        vals.append(F(xx, uu))
                    D1[:, j] = (vals[0] - vals[1]) / (2 * hstep[j])
                    D2[:, j] = (vals[2] - vals[3]) / (4 * hstep[j])
                S = np.abs(F0) + np.abs(D1) @ scale
                T = np.abs(D2 - D1) / 3
                R = 8 * EPS * S[:, None] / hstep[None, :]
                tol = SAFETY * (T + R)
                err = np.abs(AD - D1)
                if not np.all(err <= tol):
                    i, j = np.unravel_index(int(np.argmax(err - tol)), err.shape)
                    pytest.fail(f"[{params}] d {unknowns[i]} / d {knowns[j]} at t = {t:.3f}: AD {AD[i, j]!r}, "
                                f"FD {D1[i, j]!r} (2h: {D2[i, j]!r}), |diff| {err[i, j]:.3e} > tol {tol[i, j]:.3e}")
                worst = max(worst, float(np.max(err / np.maximum(tol, 1e-300))))
                n_checked += err.size

                # several knowns at once: the seeded sum of the columns
                p.set(t, x, inputs)
                seed = rng.normal(size=len(knowns))
                combined = p.directional(unknowns, knowns, seed)
                lin = np.abs(combined - AD @ seed)
                lin_tol = 64 * EPS * (np.abs(AD) @ np.abs(seed)) + 1e-300
                assert np.all(lin <= lin_tol), f"[{params}] multi-known seed differs from the sum of columns"
                worst_lin = max(worst_lin, float(np.max(lin / lin_tol)))
            summary.append(f"  {params:<8} {N_POINTS} points, {n_checked} partials; max |AD-FD|/tol {worst:.2e}; "
                           f"multi-seed max |diff|/tol {worst_lin:.2e}")
    finally:
        p.close()
    print("\ndirectional derivatives vs central differences\n" + "\n".join(summary))
