//! The `ModelStructure` of both packaged FMUs against what their binaries do.
//!
//! The declared lists are read from the `modelDescription.xml` in each archive (what a
//! master sees), never from the Rust tables. Every input and every tunable parameter is
//! perturbed through the C ABI at several operating points, with several sizes and both
//! signs:
//!
//! - at a communication point (after a few steps), the outputs are read again *without*
//!   stepping: an output that changes must list the input in `Outputs/Unknown/@dependencies`
//!   (a missing direct dependency hides an algebraic loop from the master), and every listed
//!   input must change the output at one operating point at least (no superfluous entry);
//! - after one further step: every input and every tunable parameter must change some
//!   output, either at once or after the step, so that "no change at the same point" is not
//!   an artefact of a perturbation that never reached the model, and a tunable parameter
//!   really takes effect when set between steps;
//! - in Initialization Mode every input and every parameter is perturbed and the initial
//!   unknowns read: a change must be declared in `InitialUnknowns/Unknown/@dependencies`,
//!   and every input declared there must be observed.
//!
//! Then the graph of the closed loop (the wiring of the README) built from the declared
//! lists must be acyclic, at communication points and at initialization.

use std::collections::{BTreeMap, BTreeSet};

use fmu_host::md::{ModelDescription, Type, Unknown, Var};
use fmu_host::paths::{controller_fmu, plant_fmu};
use fmu_host::raw::{OK, RawFmu, RawInstance, status_name};

/// Communication step of the operating points.
const H: f64 = 0.05;

/// An operating point: start time, parameters set before initialization, inputs, steps
/// taken before the communication point where the inputs are perturbed, and parameters
/// tuned onto a threshold there.
struct OpPoint {
    name: &'static str,
    start: f64,
    params: &'static [(&'static str, f64)],
    inputs: &'static [(&'static str, f64)],
    warmup: usize,
    tune: &'static [Tune],
}

/// A parameter set to `factor` times the Euclidean norm of some outputs, so that the
/// operating point sits on a switch of the model (a small perturbation flips it): in
/// Initialization Mode (`init`) or at the communication point after the warm-up.
struct Tune {
    param: &'static str,
    of: &'static [&'static str],
    factor: f64,
    init: bool,
}

fn apply_tunes(fmu: &Fmu, inst: &RawInstance<'_>, op: &OpPoint, init: bool) {
    for t in op.tune.iter().filter(|t| t.init == init) {
        let norm =
            t.of.iter()
                .map(|o| {
                    let x = value_of(fmu, inst, fmu.md.index(o));
                    x * x
                })
                .sum::<f64>()
                .sqrt();
        set(inst, fmu.md.var(t.param), t.factor * norm);
    }
}

struct Fmu {
    raw: RawFmu,
    md: ModelDescription,
}

impl Fmu {
    fn load(path: &std::path::Path) -> Fmu {
        let raw = RawFmu::load(path);
        let md = ModelDescription::read(&raw.dir);
        Fmu { raw, md }
    }

    fn outputs(&self) -> Vec<usize> {
        (1..=self.md.vars.len()).filter(|&i| self.md.at(i).causality == "output").collect()
    }

    fn inputs(&self) -> Vec<usize> {
        (1..=self.md.vars.len()).filter(|&i| self.md.at(i).is_input()).collect()
    }

    fn parameters(&self) -> Vec<usize> {
        (1..=self.md.vars.len()).filter(|&i| self.md.at(i).is_parameter()).collect()
    }

    fn tunables(&self) -> Vec<usize> {
        self.parameters().into_iter().filter(|&i| self.md.at(i).is_tunable()).collect()
    }
}

fn check(what: &str, s: u32, inst: &RawInstance<'_>) {
    assert_eq!(s, OK, "{what} returned {}; log: {:#?}", status_name(s), inst.take_log());
}

fn set(inst: &RawInstance<'_>, v: &Var, x: f64) {
    let s = match v.ty {
        Type::Real => inst.set_real(&[v.vr], &[x]),
        Type::Boolean => inst.set_boolean(&[v.vr], &[i32::from(x != 0.0)]),
        Type::Integer => inst.set_integer(&[v.vr], &[x as i32]),
        other => panic!("{}: cannot perturb a {other:?}", v.name),
    };
    check(&format!("setting {} = {x}", v.name), s, inst);
}

/// The values of the given variables (1-based indices), as bit patterns.
fn read(fmu: &Fmu, inst: &RawInstance<'_>, idx: &[usize]) -> Vec<u64> {
    idx.iter()
        .map(|&i| {
            let v = fmu.md.at(i);
            match v.ty {
                Type::Real => {
                    let (s, x) = inst.get_real(&[v.vr]);
                    check(&format!("reading {}", v.name), s, inst);
                    x[0].to_bits()
                }
                Type::Boolean => {
                    let (s, x) = inst.get_boolean(&[v.vr]);
                    check(&format!("reading {}", v.name), s, inst);
                    x[0] as u64
                }
                Type::Integer => {
                    let (s, x) = inst.get_integer(&[v.vr]);
                    check(&format!("reading {}", v.name), s, inst);
                    x[0] as u64
                }
                other => panic!("{}: unexpected type {other:?}", v.name),
            }
        })
        .collect()
}

fn changed(idx: &[usize], base: &[u64], now: &[u64]) -> Vec<usize> {
    idx.iter().zip(base.iter().zip(now)).filter(|(_, (a, b))| a != b).map(|(&i, _)| i).collect()
}

/// The perturbed values of a variable around `base`: a Boolean flipped; a Real moved by
/// 1e-7, 1e-3 and 0.2 of its scale (`max(|base|, 0.1)`) both ways, within `[min, max]`.
fn perturbations(v: &Var, base: f64) -> Vec<f64> {
    match v.ty {
        Type::Boolean => vec![if base != 0.0 { 0.0 } else { 1.0 }],
        _ => {
            let scale = base.abs().max(0.1);
            let mut out = Vec::new();
            for rel in [1e-7, 1e-3, 0.2] {
                for sign in [1.0, -1.0] {
                    let x = base + sign * rel * scale;
                    let inside = v.min.is_none_or(|lo| x >= lo) && v.max.is_none_or(|hi| x <= hi);
                    // A parameter with min 0 (a rate limit, a dead zone) stays >= 0; a
                    // strictly positive one stays > 0.
                    if inside && x != base && !(v.min == Some(0.0) && x <= 0.0 && base > 0.0) {
                        out.push(x);
                    }
                }
            }
            assert!(!out.is_empty(), "{}: no perturbation within [{:?}, {:?}] around {base}", v.name, v.min, v.max);
            out
        }
    }
}

/// Current value of a variable (to restore it after a perturbation).
fn value_of(fmu: &Fmu, inst: &RawInstance<'_>, i: usize) -> f64 {
    let v = fmu.md.at(i);
    let bits = read(fmu, inst, &[i])[0];
    match v.ty {
        Type::Real => f64::from_bits(bits),
        _ => bits as i32 as f64,
    }
}

/// Instantiates, sets the operating point's parameters, enters Initialization Mode and
/// sets its inputs (and its tuned parameter). Returns the instance in Initialization Mode.
fn enter<'a>(fmu: &'a Fmu, op: &OpPoint) -> RawInstance<'a> {
    let inst = fmu.raw.instantiate(op.name, false);
    check("fmi2SetupExperiment", inst.setup(None, op.start, None), &inst);
    for (name, x) in op.params {
        set(&inst, fmu.md.var(name), *x);
    }
    check("fmi2EnterInitializationMode", inst.enter_init(), &inst);
    for (name, x) in op.inputs {
        set(&inst, fmu.md.var(name), *x);
    }
    apply_tunes(fmu, &inst, op, true);
    inst
}

/// [`enter`], then exit Initialization Mode and take the warm-up steps.
fn at_communication_point<'a>(fmu: &'a Fmu, op: &OpPoint) -> RawInstance<'a> {
    let inst = enter(fmu, op);
    check("fmi2ExitInitializationMode", inst.exit_init(), &inst);
    for k in 0..op.warmup {
        check("warm-up fmi2DoStep", inst.do_step(op.start + k as f64 * H, H), &inst);
    }
    apply_tunes(fmu, &inst, op, false);
    inst
}

/// What the perturbations showed, over all operating points: (unknown, known) pairs.
#[derive(Default)]
struct Observed {
    /// Outputs changed at the same communication point.
    now: BTreeSet<(usize, usize)>,
    /// Variables perturbed at a communication point that changed any output, at once or
    /// after one step.
    effective: BTreeSet<usize>,
    /// Initial unknowns changed in Initialization Mode.
    init: BTreeSet<(usize, usize)>,
    /// Number of (perturbation, output) comparisons made.
    comparisons: usize,
}

fn explore(fmu: &Fmu, ops: &[OpPoint]) -> Observed {
    let outputs = fmu.outputs();
    let initial: Vec<usize> = fmu.md.initial_unknowns.iter().map(|u| u.index).collect();
    let mut perturbed_now = fmu.inputs();
    perturbed_now.extend(fmu.tunables());
    let mut perturbed_init = fmu.inputs();
    perturbed_init.extend(fmu.parameters());
    let mut obs = Observed::default();
    for op in ops {
        // Initialization Mode: perturb, read the initial unknowns, restore.
        let inst = enter(fmu, op);
        let base = read(fmu, &inst, &initial);
        for &k in &perturbed_init {
            let x0 = value_of(fmu, &inst, k);
            for x in perturbations(fmu.md.at(k), x0) {
                set(&inst, fmu.md.at(k), x);
                let now = read(fmu, &inst, &initial);
                obs.comparisons += initial.len();
                obs.init.extend(changed(&initial, &base, &now).into_iter().map(|u| (u, k)));
                set(&inst, fmu.md.at(k), x0);
            }
            let again = read(fmu, &inst, &initial);
            assert_eq!(again, base, "{}: initial unknowns not restored after {}", op.name, fmu.md.at(k).name);
        }
        drop(inst);

        // A communication point: perturb, read without stepping, restore.
        let inst = at_communication_point(fmu, op);
        let base = read(fmu, &inst, &outputs);
        let t = op.start + op.warmup as f64 * H;
        let reference = at_communication_point(fmu, op);
        check("reference fmi2DoStep", reference.do_step(t, H), &reference);
        let after_reference = read(fmu, &reference, &outputs);
        for &k in &perturbed_now {
            let v = fmu.md.at(k);
            let x0 = value_of(fmu, &inst, k);
            for x in perturbations(v, x0) {
                set(&inst, v, x);
                let now = read(fmu, &inst, &outputs);
                obs.comparisons += outputs.len();
                let moved = changed(&outputs, &base, &now);
                if !moved.is_empty() {
                    obs.effective.insert(k);
                }
                if v.is_input() {
                    obs.now.extend(moved.into_iter().map(|u| (u, k)));
                }
                set(&inst, v, x0);

                // One step with the perturbation, on a fresh instance at the same point.
                let stepped = at_communication_point(fmu, op);
                set(&stepped, v, x);
                check("fmi2DoStep", stepped.do_step(t, H), &stepped);
                let after = read(fmu, &stepped, &outputs);
                obs.comparisons += outputs.len();
                if after != after_reference {
                    obs.effective.insert(k);
                }
            }
            assert_eq!(read(fmu, &inst, &outputs), base, "{}: outputs not restored after {}", op.name, v.name);
        }
    }
    obs
}

fn name(fmu: &Fmu, i: usize) -> &str {
    &fmu.md.at(i).name
}

/// The declared (unknown, known) pairs of a list, and the unknowns without a
/// `dependencies` attribute.
fn declared(list: &[Unknown]) -> (BTreeSet<(usize, usize)>, Vec<usize>) {
    let mut pairs = BTreeSet::new();
    let mut all = Vec::new();
    for u in list {
        match &u.dependencies {
            Some(d) => pairs.extend(d.iter().map(|&k| (u.index, k))),
            None => all.push(u.index),
        }
    }
    (pairs, all)
}

/// Checks one FMU; returns the problems found and a summary line.
fn check_fmu(fmu: &Fmu, ops: &[OpPoint]) -> (Vec<String>, String) {
    let obs = explore(fmu, ops);
    let mut problems = Vec::new();
    let id = &fmu.md.model_identifier;

    // Outputs: every output listed once, with a list of inputs only.
    let listed: Vec<usize> = fmu.md.outputs.iter().map(|u| u.index).collect();
    if listed != fmu.outputs() {
        problems.push(format!("{id}: Outputs lists {listed:?}, the outputs are {:?}", fmu.outputs()));
    }
    let (all_pairs, out_all) = declared(&fmu.md.outputs);
    for u in out_all {
        problems.push(format!("{id}: output {} has no dependencies attribute", name(fmu, u)));
    }
    // The Knowns of an output are inputs and continuous states. The pairs with an input are
    // checked here by perturbation; those with a state (a plant with Model Exchange) by
    // the exact directional derivatives in tests/tests/model_exchange.rs.
    let states = fmu.md.states();
    let out_pairs: BTreeSet<(usize, usize)> =
        all_pairs.iter().copied().filter(|&(_, k)| fmu.md.at(k).is_input()).collect();
    for &(u, k) in &all_pairs {
        if !fmu.md.at(k).is_input() && !states.contains(&k) {
            problems.push(format!(
                "{id}: output {} lists {}, which is neither an input nor a continuous state",
                name(fmu, u),
                name(fmu, k)
            ));
        }
    }
    // Missing direct dependencies (the dangerous error), then superfluous ones.
    for &(u, k) in obs.now.difference(&out_pairs) {
        problems.push(format!(
            "{id}: output {} changes with input {} at the same communication point but does not list it",
            name(fmu, u),
            name(fmu, k)
        ));
    }
    for &(u, k) in out_pairs.difference(&obs.now) {
        problems.push(format!(
            "{id}: output {} lists input {}, which changed it at no operating point",
            name(fmu, u),
            name(fmu, k)
        ));
    }
    // Every input and tunable parameter takes effect (at once or after a step).
    for k in fmu.inputs().into_iter().chain(fmu.tunables()) {
        if !obs.effective.contains(&k) {
            problems.push(format!(
                "{id}: {} {} changed no output, neither at once nor after one step",
                fmu.md.at(k).causality,
                name(fmu, k)
            ));
        }
    }
    problems.extend(check_kinds(fmu));

    // InitialUnknowns: exactly the outputs and state derivatives with initial
    // approx/calculated (the states are outputs; there are no calculated parameters), each
    // with a list of Knowns.
    let derivatives: Vec<usize> = fmu.md.derivatives.iter().map(|u| u.index).collect();
    let expected: Vec<usize> = (1..=fmu.md.vars.len())
        .filter(|&i| {
            let v = fmu.md.at(i);
            let unknown = v.causality == "output" || derivatives.contains(&i);
            (unknown && matches!(v.initial.as_deref(), Some("approx" | "calculated")))
                || v.causality == "calculatedParameter"
        })
        .collect();
    let initial: Vec<usize> = fmu.md.initial_unknowns.iter().map(|u| u.index).collect();
    if initial != expected {
        problems.push(format!("{id}: InitialUnknowns lists {initial:?}, the standard's set is {expected:?}"));
    }
    let (init_pairs, init_all) = declared(&fmu.md.initial_unknowns);
    for u in init_all {
        problems.push(format!("{id}: initial unknown {} has no dependencies attribute", name(fmu, u)));
    }
    for &(u, k) in &init_pairs {
        let v = fmu.md.at(k);
        // Knowns in Initialization Mode: inputs and variables with initial="exact"
        // (parameters are always exact); no independent variable is declared.
        let known = v.is_input() || (v.is_parameter() && v.initial.as_deref().is_none_or(|i| i == "exact"));
        if !known {
            problems.push(format!("{id}: initial unknown {} lists {}, which is not a Known", name(fmu, u), v.name));
        }
    }
    for &(u, k) in obs.init.difference(&init_pairs) {
        problems.push(format!(
            "{id}: initial unknown {} changes with {} in Initialization Mode but does not list it",
            name(fmu, u),
            name(fmu, k)
        ));
    }
    for &(u, k) in init_pairs.difference(&obs.init) {
        // Parameters are listed conservatively (docs/DEVIATIONS.md); inputs must be exact.
        if fmu.md.at(k).is_input() {
            problems.push(format!(
                "{id}: initial unknown {} lists input {}, which changed it at no operating point",
                name(fmu, u),
                name(fmu, k)
            ));
        }
    }
    let count = |pairs: &BTreeSet<(usize, usize)>, input: bool| {
        pairs.iter().filter(|&&(_, k)| fmu.md.at(k).is_input() == input).count()
    };
    let summary = format!(
        "{id}: {} inputs, {} tunable / {} parameters, {} outputs, {} initial unknowns, {} operating points; \
         {} comparisons; communication points: {} input->output pairs declared, {} observed; \
         initialization: {} input pairs declared, {} observed, {} parameter pairs declared, {} observed",
        fmu.inputs().len(),
        fmu.tunables().len(),
        fmu.parameters().len(),
        fmu.outputs().len(),
        initial.len(),
        ops.len(),
        obs.comparisons,
        out_pairs.len(),
        obs.now.len(),
        count(&init_pairs, true),
        count(&obs.init, true),
        count(&init_pairs, false),
        count(&obs.init, false),
    );
    (problems, summary)
}

/// `dependenciesKind`: as long as `dependencies`, legal values only, non-`dependent` kinds
/// only between Real variables (XSD), never `fixed`/`tunable`/`discrete` for initial
/// unknowns, and a declared linear factor (`constant`, `fixed`, `tunable`, `discrete`) really
/// linear: the same difference quotient for two perturbation sizes.
fn check_kinds(fmu: &Fmu) -> Vec<String> {
    let id = &fmu.md.model_identifier;
    let mut problems = Vec::new();
    for (list, initial) in [(&fmu.md.outputs, false), (&fmu.md.initial_unknowns, true)] {
        for u in list.iter() {
            let Some(kinds) = &u.dependencies_kind else { continue };
            let deps = u.dependencies.clone().unwrap_or_default();
            if kinds.len() != deps.len() {
                problems.push(format!(
                    "{id}: {}: {} kinds for {} dependencies",
                    name(fmu, u.index),
                    kinds.len(),
                    deps.len()
                ));
                continue;
            }
            for (kind, &k) in kinds.iter().zip(&deps) {
                let legal = if initial {
                    matches!(kind.as_str(), "dependent" | "constant")
                } else {
                    matches!(kind.as_str(), "dependent" | "constant" | "fixed" | "tunable" | "discrete")
                };
                if !legal {
                    problems.push(format!(
                        "{id}: {} on {}: kind {kind} not allowed here",
                        name(fmu, u.index),
                        name(fmu, k)
                    ));
                }
                if kind != "dependent" {
                    if fmu.md.at(u.index).ty != Type::Real || fmu.md.at(k).ty != Type::Real {
                        problems.push(format!(
                            "{id}: {} on {}: kind {kind} needs Real variables",
                            name(fmu, u.index),
                            name(fmu, k)
                        ));
                    }
                    problems.extend(check_linear(fmu, u.index, k, kind));
                }
            }
        }
    }
    problems
}

/// A declared linear dependency `y = p * u + ...`: the difference quotient of two
/// perturbation sizes must agree, at every operating point of the FMU.
fn check_linear(fmu: &Fmu, y: usize, u: usize, kind: &str) -> Vec<String> {
    let mut problems = Vec::new();
    for op in operating_points(fmu) {
        let inst = at_communication_point(fmu, op);
        let y0 = value_of(fmu, &inst, y);
        let u0 = value_of(fmu, &inst, u);
        let quotient = |d: f64| {
            set(&inst, fmu.md.at(u), u0 + d);
            let q = (value_of(fmu, &inst, y) - y0) / d;
            set(&inst, fmu.md.at(u), u0);
            q
        };
        let (a, b) = (quotient(1e-3), quotient(0.3));
        if (a - b).abs() > 1e-9 * a.abs().max(b.abs()).max(1e-300) {
            problems.push(format!(
                "{}: {} on {} declared {kind} but not linear at {}: {a} vs {b}",
                fmu.md.model_identifier,
                name(fmu, y),
                name(fmu, u),
                op.name
            ));
        }
    }
    problems
}

static PLANT_OPS: [OpPoint; 3] = [
    // Generic: gimbals away from symmetric angles, commands inside the rate limit, the
    // vehicle moving and turning, Case 2 disturbances and inertia variation, t0 != 0.
    OpPoint {
        name: "plant-generic",
        start: 3.7,
        params: &[
            ("delta_0[1]", 0.3),
            ("delta_0[2]", -0.5),
            ("delta_0[3]", 0.8),
            ("delta_0[4]", 0.2),
            ("q_0[1]", 0.1),
            ("q_0[2]", 0.2),
            ("q_0[3]", 0.3),
            ("q_0[4]", 0.9),
            ("nu1_0[1]", 1.0),
            ("nu1_0[2]", 0.1),
            ("nu1_0[3]", -0.05),
            ("nu2_0[1]", 0.05),
            ("nu2_0[2]", -0.03),
            ("nu2_0[3]", 0.02),
            ("eta1_0[1]", 1.0),
            ("eta1_0[2]", -2.0),
            ("eta1_0[3]", 3.0),
            ("c_sig[1]", 0.1),
            ("c_sig[2]", 0.1),
            ("c_sig[3]", 0.1),
            ("a_I[1]", 0.1),
            ("a_I[2]", 0.2),
            ("a_I[3]", 0.3),
        ],
        inputs: &[
            ("delta_dot_cmd[1]", 0.1),
            ("delta_dot_cmd[2]", -0.2),
            ("delta_dot_cmd[3]", 0.3),
            ("delta_dot_cmd[4]", -0.15),
            ("d_ext[1]", 0.1),
            ("d_ext[2]", 0.2),
            ("d_ext[3]", -0.3),
        ],
        warmup: 4,
        tune: &[],
    },
    // Faults: commands beyond the rate limit on two gimbals, a dead zone, reduced
    // effectiveness.
    OpPoint {
        name: "plant-faults",
        start: 0.0,
        params: &[
            ("delta_0[1]", -0.4),
            ("delta_0[2]", 0.7),
            ("delta_0[3]", -0.2),
            ("delta_0[4]", 1.1),
            ("dead_zone", 0.05),
            ("effectiveness[2]", 0.7),
            ("rate_max", 1.0),
        ],
        inputs: &[
            ("delta_dot_cmd[1]", 1.5),
            ("delta_dot_cmd[2]", -0.1),
            ("delta_dot_cmd[3]", 0.4),
            ("delta_dot_cmd[4]", -3.0),
            ("tau_u", 5.0),
        ],
        warmup: 2,
        tune: &[],
    },
    // The start values, as a master that sets nothing gets them, with small commands.
    OpPoint {
        name: "plant-defaults",
        start: 0.0,
        params: &[],
        inputs: &[
            ("delta_dot_cmd[1]", 0.01),
            ("delta_dot_cmd[2]", 0.02),
            ("delta_dot_cmd[3]", -0.03),
            ("delta_dot_cmd[4]", 0.04),
        ],
        warmup: 1,
        tune: &[],
    },
];

/// A measurement as the plant gives it (not normalised, to exercise the normalisation).
const MEASURED: &[(&str, f64)] = &[
    ("q[1]", 0.1),
    ("q[2]", 0.2),
    ("q[3]", 0.3),
    ("q[4]", 0.9),
    ("nu1[1]", 1.0),
    ("nu1[2]", 0.1),
    ("nu1[3]", -0.05),
    ("nu2[1]", 0.05),
    ("nu2[2]", -0.03),
    ("nu2[3]", 0.02),
    ("delta[1]", 0.3),
    ("delta[2]", -0.5),
    ("delta[3]", 0.8),
    ("delta[4]", 0.2),
];

static CONTROLLER_OPS: [OpPoint; 6] = [
    // The paper's reading, t0 != 0.
    OpPoint { name: "controller-paper", start: 2.3, params: &[], inputs: MEASURED, warmup: 4, tune: &[] },
    // The alternative readings MODEL.md offers, Case 2 reference.
    OpPoint {
        name: "controller-alternatives",
        start: 1.5,
        params: &[
            ("exact_error_kinematics", 1.0),
            ("observer_uses_tau_sat", 1.0),
            ("q_d0[1]", 0.1),
            ("q_d0[2]", 0.5),
            ("q_d0[3]", 0.7),
            ("q_d0[4]", 0.5),
        ],
        inputs: &[
            ("q[1]", -0.3),
            ("q[2]", 0.1),
            ("q[3]", 0.2),
            ("q[4]", 0.85),
            ("nu1[1]", 0.5),
            ("nu1[2]", -0.2),
            ("nu1[3]", 0.1),
            ("nu2[1]", -0.1),
            ("nu2[2]", 0.04),
            ("nu2[3]", 0.07),
            ("delta[1]", -0.6),
            ("delta[2]", 0.4),
            ("delta[3]", 0.1),
            ("delta[4]", -0.9),
        ],
        warmup: 3,
        tune: &[],
    },
    // On the singularity threshold: sing_eps just above |det(C Theta)| of the measured
    // gimbal angles, so that a perturbation of a gimbal angle flips `singular`.
    OpPoint {
        name: "controller-threshold",
        start: 1.0,
        params: &[],
        inputs: MEASURED,
        warmup: 1,
        tune: &[Tune { param: "sing_eps", of: &["sing_measure"], factor: 1.000_001, init: true }],
    },
    // Every axis saturated: tau_sat = +-tau_max, so delta_tau = tau_sat - tau_d moves.
    OpPoint {
        name: "controller-saturated",
        start: 0.7,
        params: &[("tau_max", 1e-3)],
        inputs: MEASURED,
        warmup: 2,
        tune: &[],
    },
    // On the switch of (28), sf = [||G_hat|| >= G_M], with G_M just above ||G_hat|| and no
    // hysteresis (so sf drops to 0 and k2 acts), inside the boundary layer of the switching
    // term (phi = 2 |S[1]|, so phi acts), and on the edge of the sgmf band of (23), lambda2
    // just above |S_tilde|.
    OpPoint {
        name: "controller-switches",
        start: 0.3,
        params: &[("G_M_hyst", 0.0)],
        inputs: MEASURED,
        warmup: 6,
        tune: &[
            Tune { param: "G_M", of: &["g_hat[1]", "g_hat[2]", "g_hat[3]"], factor: 1.000_001, init: false },
            Tune { param: "l2", of: &["s_tilde[1]"], factor: 1.000_001, init: false },
            Tune { param: "phi", of: &["s[1]"], factor: 2.0, init: false },
        ],
    },
    // On the edge of the switch's hysteresis band: sf is latched at 1 by the warm-up (the
    // default G_M is below ||G_hat||), then G_M is put just above ||G_hat|| and G_M_hyst at
    // G_M - ||G_hat||, so that a perturbation of G_M_hyst decides whether sf stays latched.
    OpPoint {
        name: "controller-hysteresis",
        start: 0.3,
        params: &[],
        inputs: MEASURED,
        warmup: 6,
        tune: &[
            Tune { param: "G_M", of: &["g_hat[1]", "g_hat[2]", "g_hat[3]"], factor: 1.000_001, init: false },
            Tune { param: "G_M_hyst", of: &["g_hat[1]", "g_hat[2]", "g_hat[3]"], factor: 1e-6, init: false },
        ],
    },
];

fn operating_points(fmu: &Fmu) -> &'static [OpPoint] {
    if fmu.md.model_identifier == fmu_host::paths::PLANT_ID { &PLANT_OPS } else { &CONTROLLER_OPS }
}

fn run(fmu: &Fmu) {
    let (problems, summary) = check_fmu(fmu, operating_points(fmu));
    eprintln!("{summary}");
    assert!(problems.is_empty(), "{} problems:\n{}", problems.len(), problems.join("\n"));
}

#[test]
fn plant_declared_dependencies_match_perturbations() {
    run(&Fmu::load(&plant_fmu()));
}

#[test]
fn controller_declared_dependencies_match_perturbations() {
    run(&Fmu::load(&controller_fmu()));
}

/// The closed loop of the README: the controller's `delta_dot_cmd[1..4]` into the plant,
/// the plant's `q`, `nu1`, `nu2`, `delta` into the controller. Nodes are (FMU, 1-based
/// index); an edge runs from a Known to the Unknown that declares it, and from an output
/// to the input it is connected to. With `all_knowns`, a missing `dependencies`
/// attribute is read as the standard says (every input); `lists` picks Outputs or
/// InitialUnknowns.
fn closed_loop_cycle(
    plant: &ModelDescription,
    controller: &ModelDescription,
    lists: fn(&ModelDescription) -> &[Unknown],
    ignore_lists: bool,
) -> Option<Vec<String>> {
    let mds = [plant, controller];
    let mut edges: BTreeMap<(usize, usize), Vec<(usize, usize)>> = BTreeMap::new();
    for (f, md) in mds.iter().enumerate() {
        let inputs: Vec<usize> = (1..=md.vars.len()).filter(|&i| md.at(i).is_input()).collect();
        for u in lists(md) {
            let knowns = match (&u.dependencies, ignore_lists) {
                (Some(d), false) => d.clone(),
                _ => inputs.clone(),
            };
            for k in knowns.into_iter().filter(|&k| md.at(k).is_input()) {
                edges.entry((f, k)).or_default().push((f, u.index));
            }
        }
    }
    let mut wire = |from: (usize, &str), to: (usize, &str)| {
        let a = (from.0, mds[from.0].index(from.1));
        let b = (to.0, mds[to.0].index(to.1));
        assert_eq!(mds[from.0].at(a.1).causality, "output", "{}", from.1);
        assert!(mds[to.0].at(b.1).is_input(), "{}", to.1);
        edges.entry(a).or_default().push(b);
    };
    for k in 1..=4 {
        let n = format!("delta_dot_cmd[{k}]");
        wire((1, &n), (0, &n));
    }
    for (base, n) in [("q", 4), ("nu1", 3), ("nu2", 3), ("delta", 4)] {
        for k in 1..=n {
            let n = format!("{base}[{k}]");
            wire((0, &n), (1, &n));
        }
    }
    // Depth-first search with colours; a grey successor closes a cycle.
    let label = |(f, i): (usize, usize)| format!("{}.{}", ["plant", "controller"][f], mds[f].at(i).name);
    let nodes: Vec<(usize, usize)> = edges.keys().copied().collect();
    let mut colour: BTreeMap<(usize, usize), u8> = BTreeMap::new();
    let mut path: Vec<(usize, usize)> = Vec::new();
    fn visit(
        n: (usize, usize),
        edges: &BTreeMap<(usize, usize), Vec<(usize, usize)>>,
        colour: &mut BTreeMap<(usize, usize), u8>,
        path: &mut Vec<(usize, usize)>,
    ) -> Option<Vec<(usize, usize)>> {
        colour.insert(n, 1);
        path.push(n);
        for &m in edges.get(&n).map(Vec::as_slice).unwrap_or(&[]) {
            match colour.get(&m).copied().unwrap_or(0) {
                1 => {
                    let start = path.iter().position(|&p| p == m).expect("grey node on the path");
                    let mut cycle = path[start..].to_vec();
                    cycle.push(m);
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(m, edges, colour, path) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        path.pop();
        colour.insert(n, 2);
        None
    }
    for n in nodes {
        if colour.get(&n).copied().unwrap_or(0) == 0
            && let Some(c) = visit(n, &edges, &mut colour, &mut path)
        {
            return Some(c.into_iter().map(label).collect());
        }
    }
    None
}

fn outputs_of(md: &ModelDescription) -> &[Unknown] {
    &md.outputs
}

fn initial_unknowns_of(md: &ModelDescription) -> &[Unknown] {
    &md.initial_unknowns
}

#[test]
fn closed_loop_has_no_algebraic_loop_at_communication_points_or_initialization() {
    let plant = Fmu::load(&plant_fmu()).md;
    let controller = Fmu::load(&controller_fmu()).md;
    for (what, lists) in [
        ("communication points (Outputs)", outputs_of as fn(&ModelDescription) -> &[Unknown]),
        ("initialization (InitialUnknowns)", initial_unknowns_of),
    ] {
        assert_eq!(
            closed_loop_cycle(&plant, &controller, lists, false),
            None,
            "algebraic loop at {what} from the declared dependencies"
        );
        // Read as "depends on all Knowns" (no lists), the same wiring is a loop through
        // the plant's measurement and the controller's command: the lists are what breaks it.
        let cycle = closed_loop_cycle(&plant, &controller, lists, true).expect("a loop without the lists");
        assert!(cycle.iter().any(|n| n.starts_with("plant.delta_dot_cmd")), "{cycle:?}");
        assert!(cycle.iter().any(|n| n.starts_with("controller.delta_dot_cmd")), "{cycle:?}");
    }
}
