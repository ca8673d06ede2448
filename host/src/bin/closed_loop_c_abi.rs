//! The memory workload of `scripts/valgrind.sh`: both packaged FMUs loaded with
//! `libloading` and driven through their C ABI only, in one process, first through FMI 2.0,
//! then through FMI 3.0 (the unmangled `fmi3*` symbols of the same library,
//! `fmu_host::raw3`):
//!
//! 1. the closed loop of Case 1 (start values of both FMUs), `--seconds` at `--step`; in
//!    FMI 3.0 on arrays (`fmu_host::raw3::ClosedLoop3`), beside an FMI 2.0 loop whose
//!    measurement it must equal bit for bit after every step;
//! 2. `--cycles` instantiate/free cycles of each FMU, in every state (free straight after
//!    instantiate, after initialization, after steps, after terminate, in the Error
//!    state), a third of them without a logger; in FMI 3.0 Co-Simulation for both FMUs and
//!    Model Exchange for the plant (Event Mode, Continuous-Time Mode with a few explicit
//!    Euler steps, an event iteration), and every sixth cycle a refused instantiation;
//! 3. `--state-cycles` FMU state cycles of each FMU: get a new state, size, serialize,
//!    deserialize, restore, step, overwrite in place, free both (in FMI 3.0 also a
//!    corrupted copy and the other standard's state, both refused).
//!
//! Every status is checked; the program exits with 1 on the first unexpected one.
//!
//! ```text
//! cargo run --release -p fmu-host --bin closed_loop_c_abi -- [--seconds 5] [--step 0.001] [--cycles 1000] [--cycles3 1000] [--state-cycles 1000]
//! ```

use std::ffi::CString;
use std::process::ExitCode;

use fmu_host::closed_loop::{self, ClosedLoop, LoopSpec, Side};
use fmu_host::raw::{ERROR, InstantiateArgs, OK, RawInstance, fmi2FMUstate, status_name};
use fmu_host::raw3::{self, ClosedLoop3, CsArgs, Fmu3, Instance3, Sink3, UNWRITTEN, fmi3FMUState, status_name3};
use fmu_host::recording::{self, LogSink};
use fmu_host::sim::time_at;

struct Args {
    seconds: f64,
    step: f64,
    cycles: usize,
    /// Instantiate/free cycles through FMI 3.0 (each renders the FMI 3.0 model description
    /// for its instantiation token: about 1 ms natively, far more under valgrind).
    cycles3: usize,
    state_cycles: usize,
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args { seconds: 5.0, step: 0.001, cycles: 1000, cycles3: 1000, state_cycles: 1000 };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let value = it.next().ok_or_else(|| format!("{flag} needs a value"))?;
        let bad = |e: &dyn std::fmt::Display| format!("{flag} {value}: {e}");
        match flag.as_str() {
            "--seconds" => a.seconds = value.parse().map_err(|e| bad(&e))?,
            "--step" => a.step = value.parse().map_err(|e| bad(&e))?,
            "--cycles" => a.cycles = value.parse().map_err(|e| bad(&e))?,
            "--cycles3" => a.cycles3 = value.parse().map_err(|e| bad(&e))?,
            "--state-cycles" => a.state_cycles = value.parse().map_err(|e| bad(&e))?,
            other => return Err(format!("unknown argument {other}")),
        }
    }
    Ok(a)
}

fn check(st: u32, want: u32, what: &str) -> Result<(), String> {
    if st == want { Ok(()) } else { Err(format!("{what}: {} (expected {})", status_name(st), status_name(want))) }
}

/// Cycle `i` of instantiate/free: how far the instance gets before it is freed.
fn instantiate_cycle(side: &Side, i: usize) -> Result<(), String> {
    let fmu = &side.fmu;
    let h = 0.001;
    let sink = LogSink::new();
    let mut callbacks = recording::callbacks(&sink);
    if i % 3 == 2 {
        callbacks.logger = None;
    }
    let name = CString::new(format!("cycle{i}")).unwrap();
    let guid = CString::new(fmu.guid.clone()).unwrap();
    let uri = CString::new(fmu.resource_uri.clone()).unwrap();
    let args = InstantiateArgs {
        name: Some(&name),
        guid: Some(&guid),
        resource_location: Some(&uri),
        logging_on: i32::from(i % 4 == 0),
        ..InstantiateArgs::new(callbacks)
    };
    let c = fmu.instantiate_with(&args);
    if c.is_null() {
        return Err(format!("cycle {i}: fmi2Instantiate returned NULL: {:#?}", sink.take()));
    }
    let inst = RawInstance::adopt(fmu, c, sink);
    match i % 6 {
        0 => {} // free straight after instantiate
        1 => check(inst.terminate(), OK, "terminate after instantiate")?,
        stage => {
            check(inst.setup(None, 0.0, None), OK, "setup")?;
            check(inst.enter_init(), OK, "enter")?;
            if stage >= 3 {
                check(inst.exit_init(), OK, "exit")?;
                for k in 0..3 {
                    check(inst.do_step(time_at(0.0, h, k), h), OK, "step")?;
                }
            }
            if stage == 4 {
                check(inst.terminate(), OK, "terminate")?;
            }
            if stage == 5 {
                check(inst.do_step(0.0, -1.0), ERROR, "a refused step")?;
                check(inst.get_real(&side.md.real_outputs()).0, OK, "outputs in Error")?;
            }
        }
    }
    let _ = inst.free();
    Ok(())
}

/// `n` FMU state cycles on one instance in StepComplete.
fn state_cycles(side: &Side, n: usize) -> Result<(), String> {
    let h = 0.001;
    let inst = side.fmu.instantiate("states", false);
    inst.initialize(None);
    check(inst.do_step(0.0, h), OK, "first step")?;
    let outputs = side.md.real_outputs();
    for i in 0..n {
        let t = time_at(0.0, h, i + 1);
        let mut saved: fmi2FMUstate = std::ptr::null_mut();
        let mut copy: fmi2FMUstate = std::ptr::null_mut();
        let mut size = 0usize;
        check(inst.get_fmu_state(Some(&mut saved)), OK, "fmi2GetFMUstate")?;
        check(inst.serialized_fmu_state_size(saved, Some(&mut size)), OK, "fmi2SerializedFMUstateSize")?;
        let mut bytes = vec![0u8; size];
        check(inst.serialize_fmu_state(saved, Some(&mut bytes), size), OK, "fmi2SerializeFMUstate")?;
        check(inst.deserialize_fmu_state(&bytes, Some(&mut copy)), OK, "fmi2DeSerializeFMUstate")?;
        let before = inst.get_real(&outputs).1;
        check(inst.do_step(t, h), OK, "step")?;
        check(inst.set_fmu_state(copy), OK, "fmi2SetFMUstate")?;
        let restored = inst.get_real(&outputs).1;
        if before.iter().zip(&restored).any(|(a, b)| a.to_bits() != b.to_bits()) {
            return Err(format!("cycle {i}: the restored outputs differ"));
        }
        check(inst.do_step(t, h), OK, "step after restore")?;
        check(inst.get_fmu_state(Some(&mut saved)), OK, "fmi2GetFMUstate into a state")?;
        if i % 10 == 0 {
            // Also a corrupted copy: refused, nothing allocated.
            let mut bad: fmi2FMUstate = std::ptr::null_mut();
            bytes[size / 2] ^= 1;
            check(inst.deserialize_fmu_state(&bytes, Some(&mut bad)), ERROR, "corrupt copy")?;
            let _ = inst.take_log();
            check(inst.set_fmu_state(saved), OK, "fmi2SetFMUstate after an error")?;
        }
        check(inst.free_fmu_state(Some(&mut saved)), OK, "fmi2FreeFMUstate")?;
        check(inst.free_fmu_state(Some(&mut copy)), OK, "fmi2FreeFMUstate")?;
    }
    let _ = inst.free();
    Ok(())
}

fn check3(st: u32, want: u32, inst: &Instance3<'_>, what: &str) -> Result<(), String> {
    if st == want {
        Ok(())
    } else {
        Err(format!("{what}: {} (expected {}): {:#?}", status_name3(st), status_name3(want), inst.take_log()))
    }
}

/// The Case 1 loop through FMI 3.0 (arrays) beside the same loop through FMI 2.0: the
/// measurement the controller read must agree bit for bit after every step.
fn closed_loop3(plant: &Side, controller: &Side, p3: &Fmu3, c3: &Fmu3, steps: usize, h: f64) -> Result<(), String> {
    let stop = time_at(0.0, h, steps);
    let mut two = ClosedLoop::instantiate(plant, controller, "fmi2", false);
    two.setup(stop, &[], &[]).and_then(|()| two.initialize())?;
    let mut three = ClosedLoop3::case1(p3, c3, "fmi3", stop)?;
    let same = |a: [f64; 14], b: [f64; 14]| a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits());
    if !same(two.measurement(), three.measurement()) {
        return Err("FMI 3 and FMI 2 differ after initialization".into());
    }
    for i in 0..steps {
        two.step(i, h)?;
        three.step(i, h)?;
        if !same(two.measurement(), three.measurement()) {
            return Err(format!(
                "step {i}: FMI 3 measurement {:?} != FMI 2 {:?}",
                three.measurement(),
                two.measurement()
            ));
        }
    }
    let q = &three.measurement()[..4];
    println!(
        "closed loop Case 1 through FMI 3.0 (arrays): {steps} steps, bit-identical to FMI 2.0 at every step, final q = {q:?}"
    );
    two.terminate()?;
    three.terminate()
}

/// The FMI 3.0 value references of the Float64 outputs.
fn float64_outputs(fmu: &Fmu3) -> Vec<u32> {
    use fmu_runtime::vars::{Causality, VarType};
    let is = |vr: u32| fmu.first(vr).causality == Causality::Output && fmu.first(vr).ty == VarType::Real;
    fmu.vars.iter().filter(|v| is(v.vr)).map(|v| v.vr).collect()
}

/// Cycle `i` of FMI 3.0 instantiate/free: Co-Simulation (`me = false`) or Model Exchange,
/// freed in the state the cycle reaches.
fn instantiate_cycle3(fmu: &Fmu3, i: usize, me: bool) -> Result<(), String> {
    let h = 0.001;
    let sink = Sink3::new();
    let name = CString::new(format!("cycle3.{i}")).unwrap();
    let token = CString::new(fmu.token.clone()).unwrap();
    let res = CString::new(fmu.resource_path.clone()).unwrap();
    let args = CsArgs {
        name: Some(&name),
        token: Some(&token),
        resource_path: Some(&res),
        logging_on: i % 4 == 0,
        env: sink.env(),
        logger: if i % 3 == 2 { None } else { Some(raw3::log_message) },
        ..CsArgs::default()
    };
    if i % 6 == 5 {
        // A refused instantiation (a wrong token; for Co-Simulation eventModeUsed) leaves
        // nothing behind.
        let bad = CString::new(fmu.token.replace(|c: char| c.is_ascii_hexdigit(), "0")).unwrap();
        let refused = CsArgs { token: Some(&bad), ..args };
        let c = if me { fmu.instantiate_me_with(&refused) } else { fmu.instantiate_cs_with(&refused) };
        if !c.is_null() {
            return Err(format!("cycle {i}: a wrong instantiationToken was accepted"));
        }
        if !me && !fmu.instantiate_cs_with(&CsArgs { event_mode_used: true, ..args }).is_null() {
            return Err(format!("cycle {i}: eventModeUsed = true was accepted"));
        }
        let _ = sink.take();
    }
    let c = if me { fmu.instantiate_me_with(&args) } else { fmu.instantiate_cs_with(&args) };
    if c.is_null() {
        return Err(format!("cycle {i}: fmi3Instantiate returned NULL: {:#?}", sink.take()));
    }
    let inst = Instance3::adopt(fmu, c, sink, me);
    match i % 6 {
        0 => {} // free straight after instantiate
        1 => check3(inst.terminate(), OK, &inst, "terminate after instantiate")?,
        stage => {
            check3(inst.enter_init(None, 0.0, None), OK, &inst, "enter")?;
            if stage >= 3 {
                check3(inst.exit_init(), OK, &inst, "exit")?;
                if me {
                    let (st, d) = inst.update_discrete_states();
                    check3(st, OK, &inst, "fmi3UpdateDiscreteStates")?;
                    if d.discrete_states_need_update != 0 || d.terminate_simulation != 0 {
                        return Err(format!("cycle {i}: event iteration {d:?}"));
                    }
                    check3(inst.enter_continuous_time_mode(), OK, &inst, "fmi3EnterContinuousTimeMode")?;
                    let mut x = vec![0.0; fmu.n_states];
                    let mut dx = vec![0.0; fmu.n_states];
                    let mut z = vec![0.0; fmu.n_event_indicators];
                    check3(inst.get_continuous_states(&mut x), OK, &inst, "fmi3GetContinuousStates")?;
                    for k in 1..=3 {
                        check3(inst.get_derivatives(&mut dx), OK, &inst, "fmi3GetContinuousStateDerivatives")?;
                        for (x, d) in x.iter_mut().zip(&dx) {
                            *x += h * d;
                        }
                        check3(inst.set_time(time_at(0.0, h, k)), OK, &inst, "fmi3SetTime")?;
                        check3(inst.set_continuous_states(&x), OK, &inst, "fmi3SetContinuousStates")?;
                        check3(inst.get_event_indicators(&mut z), OK, &inst, "fmi3GetEventIndicators")?;
                        let (st, enter, term) = inst.completed_integrator_step();
                        check3(st, OK, &inst, "fmi3CompletedIntegratorStep")?;
                        if enter > 1 || term != 0 {
                            return Err(format!("cycle {i}: fmi3CompletedIntegratorStep wrote {enter}, {term}"));
                        }
                    }
                    check3(inst.enter_event_mode(), OK, &inst, "fmi3EnterEventMode")?;
                    check3(inst.update_discrete_states().0, OK, &inst, "fmi3UpdateDiscreteStates")?;
                } else {
                    for k in 0..3 {
                        check3(inst.do_step(time_at(0.0, h, k), h).0, OK, &inst, "step")?;
                    }
                }
            }
            if stage == 4 {
                check3(inst.terminate(), OK, &inst, "terminate")?;
            }
            if stage == 5 {
                let (st, out) = if me {
                    (inst.set_time(f64::NAN), None)
                } else {
                    let (s, o) = inst.do_step(0.0, -1.0);
                    (s, Some(o))
                };
                check3(st, ERROR, &inst, "a refused call")?;
                if out.is_some_and(|o| o.event_handling_needed == UNWRITTEN || o.last_successful_time.is_nan()) {
                    return Err(format!("cycle {i}: a refused fmi3DoStep left its out arguments unwritten: {out:?}"));
                }
                check3(inst.get_f64(&float64_outputs(fmu)).0, OK, &inst, "outputs in Error")?;
            }
        }
    }
    let _ = inst.free();
    Ok(())
}

/// `n` FMI 3.0 FMU state cycles on one Co-Simulation instance in Step Mode; `foreign` is a
/// serialized FMI 2.0 state of the same model, which must be refused every time.
fn state_cycles3(fmu: &Fmu3, n: usize, foreign: &[u8]) -> Result<(), String> {
    let h = 0.001;
    let inst = fmu.try_instantiate("states3", false)?;
    check3(inst.enter_init(None, 0.0, None), OK, &inst, "enter")?;
    check3(inst.exit_init(), OK, &inst, "exit")?;
    check3(inst.do_step(0.0, h).0, OK, &inst, "first step")?;
    let outputs = float64_outputs(fmu);
    for i in 0..n {
        let t = time_at(0.0, h, i + 1);
        let mut saved: fmi3FMUState = std::ptr::null_mut();
        let mut copy: fmi3FMUState = std::ptr::null_mut();
        let mut size = 0usize;
        check3(inst.get_fmu_state(Some(&mut saved)), OK, &inst, "fmi3GetFMUState")?;
        check3(inst.serialized_fmu_state_size(saved, Some(&mut size)), OK, &inst, "fmi3SerializedFMUStateSize")?;
        let mut bytes = vec![0u8; size];
        check3(inst.serialize_fmu_state(saved, &mut bytes), OK, &inst, "fmi3SerializeFMUState")?;
        check3(inst.deserialize_fmu_state(&bytes, Some(&mut copy)), OK, &inst, "fmi3DeserializeFMUState")?;
        let before = inst.get_f64(&outputs).1;
        check3(inst.do_step(t, h).0, OK, &inst, "step")?;
        check3(inst.set_fmu_state(copy), OK, &inst, "fmi3SetFMUState")?;
        let restored = inst.get_f64(&outputs).1;
        if before.iter().zip(&restored).any(|(a, b)| a.to_bits() != b.to_bits()) {
            return Err(format!("cycle {i}: the restored outputs differ"));
        }
        check3(inst.do_step(t, h).0, OK, &inst, "step after restore")?;
        check3(inst.get_fmu_state(Some(&mut saved)), OK, &inst, "fmi3GetFMUState into a state")?;
        if i % 10 == 0 {
            // A corrupted copy and the FMI 2.0 state: refused, nothing allocated.
            let mut bad: fmi3FMUState = std::ptr::null_mut();
            bytes[size / 2] ^= 1;
            check3(inst.deserialize_fmu_state(&bytes, Some(&mut bad)), ERROR, &inst, "corrupt copy")?;
            check3(inst.deserialize_fmu_state(foreign, Some(&mut bad)), ERROR, &inst, "an FMI 2.0 state")?;
            if !bad.is_null() {
                return Err(format!("cycle {i}: a refused deserialization returned a state"));
            }
            let _ = inst.take_log();
            check3(inst.set_fmu_state(saved), OK, &inst, "fmi3SetFMUState after an error")?;
        }
        check3(inst.free_fmu_state(Some(&mut saved)), OK, &inst, "fmi3FreeFMUState")?;
        check3(inst.free_fmu_state(Some(&mut copy)), OK, &inst, "fmi3FreeFMUState")?;
        if !saved.is_null() || !copy.is_null() {
            return Err(format!("cycle {i}: fmi3FreeFMUState left the pointer"));
        }
    }
    let _ = inst.free();
    Ok(())
}

/// A serialized FMI 2.0 state of the FMU of `side` (in StepComplete).
fn fmi2_state_bytes(side: &Side) -> Result<Vec<u8>, String> {
    let inst = side.fmu.instantiate("fmi2-state", false);
    inst.initialize(None);
    check(inst.do_step(0.0, 0.001), OK, "step")?;
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    let mut size = 0;
    check(inst.get_fmu_state(Some(&mut s)), OK, "fmi2GetFMUstate")?;
    check(inst.serialized_fmu_state_size(s, Some(&mut size)), OK, "fmi2SerializedFMUstateSize")?;
    let mut bytes = vec![0u8; size];
    check(inst.serialize_fmu_state(s, Some(&mut bytes), size), OK, "fmi2SerializeFMUstate")?;
    check(inst.free_fmu_state(Some(&mut s)), OK, "fmi2FreeFMUstate")?;
    let _ = inst.free();
    Ok(bytes)
}

fn run(args: &Args) -> Result<(), String> {
    let plant = Side::plant();
    let controller = Side::controller();
    let steps = (args.seconds / args.step).round() as usize;
    let spec = LoopSpec { steps, h: args.step, plant_params: vec![], controller_params: vec![], record_every: 100 };
    let result = closed_loop::run(&plant, &controller, &spec, "case1")?;
    let last = result.rows.last().expect("rows");
    let q: Vec<f64> = ["q[1]", "q[2]", "q[3]", "q[4]"]
        .iter()
        .map(|n| {
            let k = plant.md.real_outputs().iter().position(|&vr| vr == plant.md.vr(n)).unwrap();
            f64::from_bits(last[k])
        })
        .collect();
    println!(
        "closed loop Case 1: {steps} steps of {} s, {} recorded points, fingerprint {:016x}, final q = {q:?}",
        args.step,
        result.rows.len(),
        result.fingerprint()
    );
    for side in [&plant, &controller] {
        for i in 0..args.cycles {
            instantiate_cycle(side, i).map_err(|e| format!("{}: {e}", side.md.model_identifier))?;
        }
        println!("{}: {} instantiate/free cycles", side.md.model_identifier, args.cycles);
        state_cycles(side, args.state_cycles).map_err(|e| format!("{}: {e}", side.md.model_identifier))?;
        println!(
            "{}: {} FMU state get/serialize/deserialize/set/free cycles",
            side.md.model_identifier, args.state_cycles
        );
    }

    // FMI 3.0, through the same libraries.
    let (p3, c3) = (
        Fmu3::open::<auv_cmg_plant::Plant>(&plant.fmu.library_path, &plant.fmu.dir.join("resources"))?,
        Fmu3::open::<ftceso_smc_controller::Controller>(
            &controller.fmu.library_path,
            &controller.fmu.dir.join("resources"),
        )?,
    );
    closed_loop3(&plant, &controller, &p3, &c3, steps, args.step)?;
    for (side, fmu) in [(&plant, &p3), (&controller, &c3)] {
        let id = &fmu.model_identifier;
        for i in 0..args.cycles3 {
            instantiate_cycle3(fmu, i, false).map_err(|e| format!("{id} (FMI 3 Co-Simulation): {e}"))?;
        }
        println!("{id}: {} FMI 3 Co-Simulation instantiate/free cycles", args.cycles3);
        if fmu.model_exchange {
            for i in 0..args.cycles3 {
                instantiate_cycle3(fmu, i, true).map_err(|e| format!("{id} (FMI 3 Model Exchange): {e}"))?;
            }
            println!("{id}: {} FMI 3 Model Exchange instantiate/free cycles", args.cycles3);
        }
        let foreign = fmi2_state_bytes(side)?;
        state_cycles3(fmu, args.state_cycles, &foreign).map_err(|e| format!("{id} (FMI 3): {e}"))?;
        println!("{id}: {} FMI 3 FMU state get/serialize/deserialize/set/free cycles", args.state_cycles);
    }
    let stray = recording::stray_records();
    if !stray.is_empty() {
        return Err(format!("log records with an unknown componentEnvironment: {stray:#?}"));
    }
    let stray3 = raw3::stray_records3();
    if !stray3.is_empty() {
        return Err(format!("FMI 3 log records with an unknown instanceEnvironment: {stray3:#?}"));
    }
    Ok(())
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("closed_loop_c_abi: {e}");
            return ExitCode::from(2);
        }
    };
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("closed_loop_c_abi: {e}");
            ExitCode::FAILURE
        }
    }
}
