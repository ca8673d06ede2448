//! The plant's Model Exchange interface and its directional derivatives, through the
//! packaged FMU's C ABI, against what a master can compute from outside:
//!
//! - `fmi2GetDirectionalDerivative` (every state and input as Known, every state derivative
//!   and output as Unknown) against central finite differences of `fmi2GetDerivatives` and
//!   `fmi2GetReal`, at random states, inputs and times of three parameter sets (preset A
//!   with Case 1, Case 2, preset B). The tolerance of each entry is computed from the
//!   differences themselves (see [`fd_bound`]);
//! - the same directional derivatives against the declared `ModelStructure` (read from the
//!   archive's `modelDescription.xml`, what a master sees): exactly 0.0 wherever no
//!   dependency is declared, at every point, and non-zero at some point wherever one is;
//! - in Co-Simulation, the directional derivatives of the outputs with respect to the
//!   inputs against finite differences of the outputs at a communication point;
//! - the event machinery of Case 2: an indicator that changes sign, the latch that follows
//!   in `fmi2NewDiscreteStates` only, and the disturbance output that shows it.

use fmu_host::md::ModelDescription;
use fmu_host::paths::plant_fmu;
use fmu_host::raw::{OK, RawFmu, RawInstance, status_name};

/// A small deterministic generator (SplitMix64), so that every run sees the same points.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn ok(what: &str, s: u32, inst: &RawInstance<'_>) {
    assert_eq!(s, OK, "{what}: {}; log: {:#?}", status_name(s), inst.take_log());
}

/// The parameter sets: (name, parameters set before initialization).
fn parameter_sets() -> Vec<(&'static str, Vec<(&'static str, f64)>)> {
    vec![
        ("preset A, Case 1", Vec::new()),
        ("preset A, Case 2", auv_cmg_plant::variables::CASE2.to_vec()),
        ("preset B", auv_cmg_plant::variables::PRESET_B.to_vec()),
    ]
}

struct Plant {
    raw: RawFmu,
    md: ModelDescription,
    /// 1-based indices of the states, of their derivatives, of the inputs, of the outputs.
    states: Vec<usize>,
    derivs: Vec<usize>,
    inputs: Vec<usize>,
    outputs: Vec<usize>,
}

impl Plant {
    fn load() -> Plant {
        let raw = RawFmu::load(&plant_fmu());
        let md = ModelDescription::read(&raw.dir);
        let states = md.states();
        let derivs: Vec<usize> = md.derivatives.iter().map(|u| u.index).collect();
        let inputs: Vec<usize> = (1..=md.vars.len()).filter(|&i| md.at(i).is_input()).collect();
        let outputs: Vec<usize> = md.outputs.iter().map(|u| u.index).collect();
        assert_eq!(states.len(), 17);
        Plant { raw, md, states, derivs, inputs, outputs }
    }
    fn vr(&self, i: usize) -> u32 {
        self.md.at(i).vr
    }
    fn vrs(&self, idx: &[usize]) -> Vec<u32> {
        idx.iter().map(|&i| self.vr(i)).collect()
    }

    /// A Model Exchange instance in Continuous-Time Mode with the given parameters.
    fn me(&self, params: &[(&str, f64)]) -> RawInstance<'_> {
        let inst = self.raw.instantiate_me("me", false);
        ok("setup", inst.setup(None, 0.0, None), &inst);
        for (name, x) in params {
            ok(name, inst.set_real(&[self.md.vr(name)], &[*x]), &inst);
        }
        ok("enter", inst.enter_init(), &inst);
        ok("exit", inst.exit_init(), &inst);
        let (s, e) = inst.new_discrete_states();
        ok("newDiscreteStates", s, &inst);
        assert_eq!(e.newDiscreteStatesNeeded, 0);
        ok("enterContinuousTimeMode", inst.enter_continuous_time_mode(), &inst);
        inst
    }
}

/// A random point: time, state (|q| within 1e-3 of 1, gimbal angles over a full turn) and
/// inputs (gimbal-rate commands inside the rate limit, away from its kink).
fn random_point(rng: &mut Rng, rate_max: f64) -> (f64, Vec<f64>, Vec<f64>) {
    let t = rng.uniform(0.0, 60.0);
    let mut x = vec![0.0; 17];
    for v in &mut x[0..3] {
        *v = rng.uniform(-50.0, 50.0);
    }
    let q: Vec<f64> = (0..4).map(|_| rng.uniform(-1.0, 1.0)).collect();
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    let scale = rng.uniform(1.0 - 1e-3, 1.0 + 1e-3) / n;
    for k in 0..4 {
        x[3 + k] = q[k] * scale;
    }
    x[7] = rng.uniform(0.2, 2.0);
    x[8] = rng.uniform(-0.3, 0.3);
    x[9] = rng.uniform(-0.3, 0.3);
    for v in &mut x[10..13] {
        *v = rng.uniform(-0.4, 0.4);
    }
    for v in &mut x[13..17] {
        *v = rng.uniform(-3.0, 3.0);
    }
    // delta_dot_cmd[1..4], tau_u, d_ext[1..3] (the table order of the inputs).
    let mut u: Vec<f64> = (0..4).map(|_| rng.uniform(-0.8, 0.8) * rate_max).collect();
    u.push(rng.uniform(0.0, 5.0));
    u.extend((0..3).map(|_| rng.uniform(-1.0, 1.0)));
    (t, x, u)
}

/// The state derivatives and outputs at `(t, x, u)`.
fn evaluate(p: &Plant, inst: &RawInstance<'_>, t: f64, x: &[f64], u: &[f64]) -> Vec<f64> {
    ok("setTime", inst.set_time(t), inst);
    ok("setContinuousStates", inst.set_continuous_states(x), inst);
    ok("setReal(inputs)", inst.set_real(&p.vrs(&p.inputs), u), inst);
    let mut dx = vec![0.0; 17];
    ok("getDerivatives", inst.get_derivatives(&mut dx), inst);
    let (s, y) = inst.get_real(&p.vrs(&p.outputs));
    ok("getReal(outputs)", s, inst);
    dx.extend(y);
    dx
}

/// The bound on `|exact - D(h)|` for the central difference `D(h)` of one entry: its
/// truncation error, estimated by Richardson from `D(h)` and `D(2h)` (`D(h) - f' = c h^2 +
/// O(h^4)`, so `|D(2h) - D(h)| / 3` estimates it), plus its rounding error (each of the two
/// evaluations carries a few ulps of the function's magnitude `fmax`, divided by `2h`),
/// times a safety factor of 10 for the estimates' own uncertainty, and a floor of 1e-13 of
/// the column's scale for entries whose difference quotient is dominated by cancellation.
fn fd_bound(d_h: f64, d_2h: f64, fmax: f64, h: f64, column_scale: f64) -> f64 {
    let truncation = (d_2h - d_h).abs() / 3.0;
    let rounding = 8.0 * f64::EPSILON * fmax / (2.0 * h);
    10.0 * (truncation + rounding) + 1e-13 * column_scale
}

/// The Jacobian by `fmi2GetDirectionalDerivative`: one column per Known (unit seed), all
/// Unknowns (the 17 state derivatives, then the outputs).
fn ad_columns(p: &Plant, inst: &RawInstance<'_>, knowns: &[usize]) -> Vec<Vec<f64>> {
    let mut unknowns = p.vrs(&p.derivs);
    unknowns.extend(p.vrs(&p.outputs));
    knowns
        .iter()
        .map(|&k| {
            let mut col = vec![f64::NAN; unknowns.len()];
            ok(
                "getDirectionalDerivative",
                inst.get_directional_derivative(&unknowns, &[p.vr(k)], &[1.0], &mut col),
                inst,
            );
            col
        })
        .collect()
}

#[test]
fn directional_derivatives_match_finite_differences_and_the_declared_structure() {
    let p = Plant::load();
    let rate_max = p.md.var("rate_max").start.expect("rate_max start");
    let mut knowns = p.states.clone();
    knowns.extend(&p.inputs);
    let mut unknown_idx = p.derivs.clone();
    unknown_idx.extend(&p.outputs);
    // Declared (unknown index, known index) pairs.
    let mut declared = std::collections::BTreeSet::new();
    for u in p.md.derivatives.iter().chain(&p.md.outputs) {
        let deps = u.dependencies.as_ref().expect("every Unknown declares its dependencies");
        declared.extend(deps.iter().map(|&k| (u.index, k)));
    }
    // An output that is itself a state depends on itself (dependencies="").
    let state_outputs: std::collections::BTreeSet<usize> = p.states.iter().copied().collect();
    let mut seen_nonzero = std::collections::BTreeSet::new();
    let (mut entries, mut worst) = (0usize, 0.0f64);
    let mut rng = Rng(0x5EED_0014);
    for (set_name, params) in parameter_sets() {
        let inst = p.me(&params);
        for _ in 0..40 {
            let (t, x, u) = random_point(&mut rng, rate_max);
            let f0 = evaluate(&p, &inst, t, &x, &u);
            let ad = ad_columns(&p, &inst, &knowns);
            for (j, &k) in knowns.iter().enumerate() {
                let is_state = j < 17;
                let base = if is_state { x[j] } else { u[j - 17] };
                let h = 1e-6 * base.abs().max(if is_state && (10..13).contains(&j) { 0.1 } else { 1.0 });
                let at = |d: f64| {
                    let (mut xs, mut us) = (x.clone(), u.clone());
                    if is_state {
                        xs[j] += d
                    } else {
                        us[j - 17] += d
                    }
                    evaluate(&p, &inst, t, &xs, &us)
                };
                let (fp, fm, fp2, fm2) = (at(h), at(-h), at(2.0 * h), at(-2.0 * h));
                let scale = ad[j].iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
                for (r, &ui) in unknown_idx.iter().enumerate() {
                    let d_h = (fp[r] - fm[r]) / (2.0 * h);
                    let d_2h = (fp2[r] - fm2[r]) / (4.0 * h);
                    let fmax = [f0[r], fp[r], fm[r], fp2[r], fm2[r]].iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    let bound = fd_bound(d_h, d_2h, fmax, h, scale);
                    let err = (ad[j][r] - d_h).abs();
                    assert!(
                        err <= bound,
                        "{set_name}: d {} / d {} at t = {t}: AD {} vs FD {d_h} (|diff| {err:e} > bound {bound:e}; D(2h) = {d_2h})",
                        p.md.at(ui).name,
                        p.md.at(k).name,
                        ad[j][r]
                    );
                    if err > 0.0 {
                        worst = worst.max(err / bound);
                    }
                    entries += 1;
                    let listed = declared.contains(&(ui, k)) || (ui == k && state_outputs.contains(&ui));
                    if ad[j][r] != 0.0 {
                        assert!(
                            listed,
                            "{set_name}: d {} / d {} = {} but the model description declares no such dependency",
                            p.md.at(ui).name,
                            p.md.at(k).name,
                            ad[j][r]
                        );
                        seen_nonzero.insert((ui, k));
                    }
                }
            }
        }
    }
    let never: Vec<String> = declared
        .iter()
        .filter(|pair| !seen_nonzero.contains(pair))
        .map(|&(u, k)| format!("{} on {}", p.md.at(u).name, p.md.at(k).name))
        .collect();
    assert!(never.is_empty(), "declared but zero at all 120 points: {never:#?}");
    eprintln!(
        "{entries} Jacobian entries at 120 points: all within their finite-difference bounds (worst |AD - FD| / bound = {worst:.3}); {} declared dependencies, each non-zero somewhere, none outside them",
        declared.len()
    );
}

/// Co-Simulation: the Knowns are the inputs; the outputs' derivatives match finite
/// differences taken by setting inputs at a communication point and reading the outputs.
#[test]
fn co_simulation_directional_derivatives_are_those_of_the_outputs() {
    let p = Plant::load();
    let inst = p.raw.instantiate("cs", false);
    inst.initialize(None);
    let cmd = p.vrs(&p.inputs);
    ok("set", inst.set_real(&cmd[..4], &[0.3, -0.2, 0.1, 0.05]), &inst);
    for k in 0..10 {
        ok("doStep", inst.do_step(k as f64 * 0.01, 0.01), &inst);
    }
    let outputs = p.vrs(&p.outputs);
    let (s, base_u) = inst.get_real(&cmd);
    ok("get", s, &inst);
    for (j, &vr) in cmd.iter().enumerate() {
        let mut col = vec![0.0; outputs.len()];
        ok("dd", inst.get_directional_derivative(&outputs, &[vr], &[1.0], &mut col), &inst);
        let h = 1e-6 * base_u[j].abs().max(1.0);
        let at = |d: f64| {
            ok("set", inst.set_real(&[vr], &[base_u[j] + d]), &inst);
            let (s, y) = inst.get_real(&outputs);
            ok("get", s, &inst);
            y
        };
        let (fp, fm, fp2, fm2) = (at(h), at(-h), at(2.0 * h), at(-2.0 * h));
        ok("restore", inst.set_real(&[vr], &[base_u[j]]), &inst);
        for r in 0..outputs.len() {
            let d_h = (fp[r] - fm[r]) / (2.0 * h);
            let d_2h = (fp2[r] - fm2[r]) / (4.0 * h);
            let fmax = [fp[r], fm[r], fp2[r], fm2[r]].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let bound = fd_bound(d_h, d_2h, fmax, h, 1.0);
            assert!((col[r] - d_h).abs() <= bound, "{}: {} vs {d_h}", p.md.vars[outputs[r] as usize].name, col[r]);
        }
    }
    let mut one = [0.0];
    let state = p.vr(p.states[0]);
    assert_ne!(
        inst.get_directional_derivative(&outputs[..1], &[state], &[1.0], &mut one),
        OK,
        "a state is no Known in CS"
    );
}

/// Case 2 from rest: the indicators start at `-1e-12` (latched sign 0), cross when the
/// rates leave rest; the latch, and with it the disturbance output, changes only in
/// `fmi2NewDiscreteStates`. An explicit Euler integration with the master's own sign test.
#[test]
fn case_2_sign_switches_reach_the_master_as_state_events() {
    let p = Plant::load();
    let inst = p.me(auv_cmg_plant::variables::CASE2);
    let d = p.md.vrs("d", 3);
    let mut z = vec![0.0; p.md.number_of_event_indicators];
    assert_eq!(z.len(), 3);
    ok("z", inst.get_event_indicators(&mut z), &inst);
    let (s, d0) = inst.get_real(&d);
    ok("d", s, &inst);
    let mut x = vec![0.0; 17];
    ok("x", inst.get_continuous_states(&mut x), &inst);
    // A roll-rate command through the gimbals drives nu2 away from rest.
    let cmd = p.md.vrs("delta_dot_cmd", 4);
    ok("cmd", inst.set_real(&cmd, &[0.2, 0.0, -0.2, 0.0]), &inst);
    let (h, mut t, mut events) = (1e-3, 0.0, 0usize);
    let mut dx = vec![0.0; 17];
    let mut latched_changes = 0;
    for _ in 0..2000 {
        ok("der", inst.get_derivatives(&mut dx), &inst);
        for i in 0..17 {
            x[i] += h * dx[i];
        }
        t += h;
        ok("t", inst.set_time(t), &inst);
        ok("x", inst.set_continuous_states(&x), &inst);
        let mut z_new = vec![0.0; 3];
        ok("z", inst.get_event_indicators(&mut z_new), &inst);
        if z.iter().zip(&z_new).any(|(a, b)| (*a > 0.0) != (*b > 0.0)) {
            events += 1;
            let (_, before) = inst.get_real(&d);
            ok("event mode", inst.enter_event_mode(), &inst);
            let (s, e) = inst.new_discrete_states();
            ok("newDiscreteStates", s, &inst);
            assert_eq!(
                (e.newDiscreteStatesNeeded, e.valuesOfContinuousStatesChanged, e.nextEventTimeDefined),
                (0, 0, 0)
            );
            let (_, after) = inst.get_real(&d);
            if before != after {
                latched_changes += 1;
            }
            ok("ct", inst.enter_continuous_time_mode(), &inst);
            ok("z", inst.get_event_indicators(&mut z_new), &inst);
        }
        z = z_new;
    }
    assert!(events >= 1 && latched_changes >= 1, "{events} events, {latched_changes} latch changes");
    assert_ne!(d0, inst.get_real(&d).1, "the disturbance followed the latch");
    eprintln!("Case 2 from rest, 2 s of Euler: {events} state events, {latched_changes} changed the latched signs");
}

// ---- the Model Exchange state machine through the C ABI -----------------------------------

/// The states of a Model Exchange instance a master can reach through the C ABI (Fatal only
/// by a panic inside the FMU: `tests/tests/panic_path.rs`), by letter.
const ME_STATES: [(char, &str); 6] = [
    ('I', "Instantiated"),
    ('N', "InitializationMode"),
    ('V', "EventMode"),
    ('C', "ContinuousTimeMode"),
    ('T', "Terminated"),
    ('E', "Error"),
];

/// Where each function is allowed in a Model Exchange instance, written from FMI 2.0.4
/// §3.2.3 independently of the runtime's table, with this project's documented deviations
/// (`fmi2Terminate` also in Instantiated, InitializationMode and Terminated; the FMU state
/// functions also in Instantiated). `None`: a Co-Simulation function, refused in every state.
fn me_allowed(function: &str) -> Option<&'static str> {
    Some(match function {
        "fmi2SetDebugLogging" | "fmi2Reset" => "INVCTE",
        "fmi2SetupExperiment" | "fmi2EnterInitializationMode" => "I",
        "fmi2ExitInitializationMode" => "N",
        "fmi2Terminate" => "INVCT",
        "fmi2GetReal" | "fmi2GetInteger" | "fmi2GetBoolean" | "fmi2GetString" => "NVCTE",
        "fmi2SetReal" | "fmi2SetInteger" | "fmi2SetBoolean" | "fmi2SetString" => "INVC",
        "fmi2GetFMUstate"
        | "fmi2SetFMUstate"
        | "fmi2FreeFMUstate"
        | "fmi2SerializedFMUstateSize"
        | "fmi2SerializeFMUstate"
        | "fmi2DeSerializeFMUstate" => "INVCTE",
        "fmi2GetDirectionalDerivative" => "NVCTE",
        "fmi2EnterEventMode" | "fmi2SetTime" => "VC",
        "fmi2NewDiscreteStates" | "fmi2EnterContinuousTimeMode" => "V",
        "fmi2CompletedIntegratorStep" | "fmi2SetContinuousStates" => "C",
        "fmi2GetEventIndicators" | "fmi2GetContinuousStates" => "NVCTE",
        "fmi2GetDerivatives" => "VCTE",
        "fmi2GetNominalsOfContinuousStates" => "IVCTE",
        _ => return None,
    })
}

fn reach<'a>(p: &'a Plant, name: &str, state: char) -> RawInstance<'a> {
    let inst = p.raw.instantiate_me(name, false);
    if state == 'I' {
        return inst;
    }
    ok("setup", inst.setup(None, 0.0, None), &inst);
    ok("enter", inst.enter_init(), &inst);
    if state == 'N' {
        return inst;
    }
    ok("exit", inst.exit_init(), &inst);
    if state == 'V' {
        return inst;
    }
    let (s, _) = inst.new_discrete_states();
    ok("newDiscreteStates", s, &inst);
    ok("enterContinuousTimeMode", inst.enter_continuous_time_mode(), &inst);
    // Leave the initial point, so that what follows is checked at a moving state.
    ok("setReal", inst.set_real(&[p.md.vr("delta_dot_cmd[1]")], &[0.1]), &inst);
    ok("setTime", inst.set_time(0.125), &inst);
    match state {
        'C' => {}
        'T' => ok("terminate", inst.terminate(), &inst),
        'E' => assert_eq!(inst.set_time(f64::NAN), fmu_host::raw::ERROR),
        other => unreachable!("{other}"),
    }
    inst.take_log();
    inst
}

/// Every one of the 40 functions that take a live instance, in every state of a Model
/// Exchange instance of the plant: fmi2OK exactly where [`me_allowed`] says, elsewhere
/// fmi2Error with a record that names the function and the state (or the interface, for the
/// Co-Simulation functions); after each call fmi2Reset and a new initialization give the
/// first derivatives of a fresh instance, to the bit. Then FMU states across modes.
#[test]
fn every_function_in_every_model_exchange_state() {
    use fmu_runtime::ffi as sys;
    let p = Plant::load();
    let nx = 17;
    let fresh = p.raw.instantiate_me("reference", false);
    fresh.initialize_me(None);
    let derivatives = |inst: &RawInstance<'_>| {
        let mut dx = vec![f64::NAN; nx];
        ok("getDerivatives", inst.get_derivatives(&mut dx), inst);
        dx.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    };
    let reference = derivatives(&fresh);
    // A state saved in Continuous-Time Mode and its bytes, for the FMU state functions.
    let keeper = reach(&p, "keeper", 'C');
    let mut saved: sys::fmi2FMUstate = std::ptr::null_mut();
    ok("getFMUstate", keeper.get_fmu_state(Some(&mut saved)), &keeper);
    let mut size = 0usize;
    ok("size", keeper.serialized_fmu_state_size(saved, Some(&mut size)), &keeper);
    let mut bytes = vec![0u8; size];
    ok("serialize", keeper.serialize_fmu_state(saved, Some(&mut bytes), size), &keeper);
    let (input, output) = (p.md.vr("delta_dot_cmd[2]"), p.md.vr("tau_cmg[1]"));
    type Call<'k> = (&'static str, Box<dyn Fn(&RawInstance<'_>) -> u32 + 'k>);
    let api = &p.raw.api;
    // SAFETY (every raw call below): `i.c` is a live component of this library and every
    // pointer passed is valid for the element count passed with it.
    let calls: Vec<Call<'_>> = vec![
        ("fmi2SetDebugLogging", Box::new(|i| i.set_debug_logging(true, &["logEvents"]))),
        ("fmi2SetupExperiment", Box::new(|i| i.setup(None, 0.0, None))),
        ("fmi2EnterInitializationMode", Box::new(|i| i.enter_init())),
        ("fmi2ExitInitializationMode", Box::new(|i| i.exit_init())),
        ("fmi2Terminate", Box::new(|i| i.terminate())),
        ("fmi2Reset", Box::new(|i| i.reset())),
        ("fmi2GetReal", Box::new(move |i| i.get_real(&[output]).0)),
        ("fmi2GetInteger", Box::new(|i| i.get_integer(&[]).0)),
        ("fmi2GetBoolean", Box::new(|i| i.get_boolean(&[]).0)),
        ("fmi2GetString", Box::new(|i| i.get_string(&[]))),
        ("fmi2SetReal", Box::new(move |i| i.set_real(&[input], &[0.05]))),
        ("fmi2SetInteger", Box::new(|i| i.set_integer(&[], &[]))),
        ("fmi2SetBoolean", Box::new(|i| i.set_boolean(&[], &[]))),
        ("fmi2SetString", Box::new(|i| i.set_string(&[], &[]))),
        (
            "fmi2GetFMUstate",
            Box::new(|i| {
                let mut s: sys::fmi2FMUstate = std::ptr::null_mut();
                let st = i.get_fmu_state(Some(&mut s));
                if !s.is_null() {
                    assert_eq!(i.free_fmu_state(Some(&mut s)), OK);
                }
                st
            }),
        ),
        ("fmi2SetFMUstate", Box::new(move |i| i.set_fmu_state(saved))),
        (
            "fmi2FreeFMUstate",
            Box::new(|i| {
                let mut s: sys::fmi2FMUstate = std::ptr::null_mut();
                ok("getFMUstate (keeper)", keeper.get_fmu_state(Some(&mut s)), &keeper);
                let st = i.free_fmu_state(Some(&mut s));
                if !s.is_null() {
                    assert_eq!(keeper.free_fmu_state(Some(&mut s)), OK);
                }
                st
            }),
        ),
        (
            "fmi2SerializedFMUstateSize",
            Box::new(move |i| {
                let mut n = 0usize;
                let st = i.serialized_fmu_state_size(saved, Some(&mut n));
                assert!(st != OK || n == size);
                st
            }),
        ),
        (
            "fmi2SerializeFMUstate",
            Box::new(|i| {
                let mut b = vec![0u8; size];
                let st = i.serialize_fmu_state(saved, Some(&mut b), size);
                assert!(st != OK || b == bytes, "the bytes differ");
                st
            }),
        ),
        (
            "fmi2DeSerializeFMUstate",
            Box::new(|i| {
                let mut s: sys::fmi2FMUstate = std::ptr::null_mut();
                let st = i.deserialize_fmu_state(&bytes, Some(&mut s));
                if !s.is_null() {
                    assert_eq!(i.free_fmu_state(Some(&mut s)), OK);
                }
                st
            }),
        ),
        (
            "fmi2GetDirectionalDerivative",
            Box::new(move |i| i.get_directional_derivative(&[output], &[input], &[1.0], &mut [0.0])),
        ),
        (
            "fmi2SetRealInputDerivatives",
            Box::new(move |i| unsafe {
                (api.set_real_input_derivatives)(i.c, [input].as_ptr(), 1, [1].as_ptr(), [0.0].as_ptr())
            }),
        ),
        (
            "fmi2GetRealOutputDerivatives",
            Box::new(move |i| unsafe {
                (api.get_real_output_derivatives)(i.c, [output].as_ptr(), 1, [1].as_ptr(), [0.0].as_mut_ptr())
            }),
        ),
        ("fmi2DoStep", Box::new(|i| i.do_step(0.0, 0.01))),
        ("fmi2CancelStep", Box::new(move |i| unsafe { (api.cancel_step)(i.c) })),
        ("fmi2GetStatus", Box::new(move |i| unsafe { (api.get_status)(i.c, 0, &mut 0) })),
        ("fmi2GetRealStatus", Box::new(|i| i.last_successful_time().0)),
        ("fmi2GetIntegerStatus", Box::new(move |i| unsafe { (api.get_integer_status)(i.c, 1, &mut 0) })),
        ("fmi2GetBooleanStatus", Box::new(move |i| unsafe { (api.get_boolean_status)(i.c, 3, &mut 0) })),
        ("fmi2GetStringStatus", Box::new(move |i| unsafe { (api.get_string_status)(i.c, 1, &mut std::ptr::null()) })),
        ("fmi2EnterEventMode", Box::new(|i| i.enter_event_mode())),
        ("fmi2NewDiscreteStates", Box::new(|i| i.new_discrete_states().0)),
        ("fmi2EnterContinuousTimeMode", Box::new(|i| i.enter_continuous_time_mode())),
        ("fmi2CompletedIntegratorStep", Box::new(|i| i.completed_integrator_step().0)),
        ("fmi2SetTime", Box::new(|i| i.set_time(0.5))),
        (
            "fmi2SetContinuousStates",
            Box::new(|i| {
                let mut x = vec![0.0; nx];
                ok("getContinuousStates (keeper)", keeper.get_continuous_states(&mut x), &keeper);
                i.set_continuous_states(&x)
            }),
        ),
        ("fmi2GetDerivatives", Box::new(|i| i.get_derivatives(&mut [0.0; 17]))),
        ("fmi2GetEventIndicators", Box::new(|i| i.get_event_indicators(&mut [0.0; 3]))),
        ("fmi2GetContinuousStates", Box::new(|i| i.get_continuous_states(&mut [0.0; 17]))),
        ("fmi2GetNominalsOfContinuousStates", Box::new(|i| i.get_nominals_of_continuous_states(&mut [0.0; 17]))),
    ];
    assert_eq!(
        calls.len(),
        40,
        "the 44 functions but fmi2GetTypesPlatform, fmi2GetVersion, fmi2Instantiate, fmi2FreeInstance"
    );
    let (mut cells, mut refused) = (0, 0);
    for (function, call) in &calls {
        for (letter, state) in ME_STATES {
            let inst = reach(&p, &format!("{function}-{letter}"), letter);
            let st = call(&inst);
            let log = inst.take_log();
            assert!(log.iter().all(|r| r.status != fmu_host::raw::FATAL), "{function} in {state}: {log:#?}");
            let allowed = me_allowed(function).is_some_and(|a| a.contains(letter));
            if allowed {
                assert_eq!(st, OK, "{function} in {state}: {}: {log:#?}", status_name(st));
            } else {
                refused += 1;
                assert_eq!(st, fmu_host::raw::ERROR, "{function} in {state}: {}: {log:#?}", status_name(st));
                let why = if me_allowed(function).is_none() {
                    format!(
                        "{function}: a function of fmi2CoSimulation only; this instance of AuvCmgPlant was instantiated as fmi2ModelExchange"
                    )
                } else {
                    format!("{function}: not allowed in state {state}")
                };
                assert!(
                    log.iter().any(|r| r.status == fmu_host::raw::ERROR && r.text().contains(&why)),
                    "{function} in {state}: no record {why:?}: {log:#?}"
                );
            }
            cells += 1;
            ok(&format!("fmi2Reset after {function} in {state}"), inst.reset(), &inst);
            inst.initialize_me(None);
            assert_eq!(derivatives(&inst), reference, "{function} in {state}: not recovered");
        }
    }
    drop(calls);
    assert_eq!(keeper.free_fmu_state(Some(&mut saved)), OK);
    eprintln!("Model Exchange matrix: {cells} cells ({refused} refused), each recovered by fmi2Reset to the bit");
}

/// FMU states in Model Exchange: saved in Continuous-Time Mode in the middle of an
/// integration, serialized, restored into another instance, which then integrates on to
/// the same bits as the instance that was never interrupted.
#[test]
fn a_model_exchange_run_restored_from_serialized_bytes_continues_to_the_bit() {
    let p = Plant::load();
    let cmd = p.md.vrs("delta_dot_cmd", 4);
    let euler = |inst: &RawInstance<'_>, x: &mut Vec<f64>, t0: f64, n: usize| {
        let mut dx = vec![0.0; 17];
        for k in 0..n {
            let t = t0 + k as f64 * 1e-3;
            ok("cmd", inst.set_real(&cmd, &[0.2 * libm::sin(3.0 * t), -0.1, 0.15, 0.05]), inst);
            ok("der", inst.get_derivatives(&mut dx), inst);
            for i in 0..17 {
                x[i] += 1e-3 * dx[i];
            }
            ok("t", inst.set_time(t + 1e-3), inst);
            ok("x", inst.set_continuous_states(x), inst);
        }
    };
    let a = p.me(&[]);
    let mut xa = vec![0.0; 17];
    ok("x", a.get_continuous_states(&mut xa), &a);
    euler(&a, &mut xa, 0.0, 300);
    let mut s: fmu_runtime::ffi::fmi2FMUstate = std::ptr::null_mut();
    ok("save", a.get_fmu_state(Some(&mut s)), &a);
    let mut n = 0;
    ok("size", a.serialized_fmu_state_size(s, Some(&mut n)), &a);
    let mut bytes = vec![0u8; n];
    ok("serialize", a.serialize_fmu_state(s, Some(&mut bytes), n), &a);
    ok("free", a.free_fmu_state(Some(&mut s)), &a);
    let mut xb = xa.clone();
    euler(&a, &mut xa, 0.3, 300);

    let b = p.raw.instantiate_me("restored", false);
    let mut r: fmu_runtime::ffi::fmi2FMUstate = std::ptr::null_mut();
    ok("deserialize", b.deserialize_fmu_state(&bytes, Some(&mut r)), &b);
    ok("restore", b.set_fmu_state(r), &b);
    ok("free", b.free_fmu_state(Some(&mut r)), &b);
    let mut x = vec![0.0; 17];
    ok("x", b.get_continuous_states(&mut x), &b);
    assert_eq!(x, xb, "the restored state");
    euler(&b, &mut xb, 0.3, 300);
    assert_eq!(xa.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), xb.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
    // A Co-Simulation instance refuses the Model Exchange state.
    let cs = p.raw.instantiate("cs", false);
    let mut r: fmu_runtime::ffi::fmi2FMUstate = std::ptr::null_mut();
    ok("deserialize", cs.deserialize_fmu_state(&bytes, Some(&mut r)), &cs);
    assert_eq!(cs.set_fmu_state(r), fmu_host::raw::ERROR);
    assert!(cs.take_log().iter().any(|l| l.text().contains("by an instance of fmi2ModelExchange")));
}
