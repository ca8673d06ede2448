//! The memory workload of `scripts/valgrind.sh`: both packaged FMUs loaded with
//! `libloading` and driven through their C ABI only, in one process:
//!
//! 1. the closed loop of Case 1 (start values of both FMUs), `--seconds` at `--step`;
//! 2. `--cycles` instantiate/free cycles of each FMU, in every state (free straight after
//!    instantiate, after initialization, after steps, after terminate, in the Error
//!    state), a third of them without a logger;
//! 3. `--state-cycles` FMU state cycles of each FMU: get a new state, size, serialize,
//!    deserialize, restore, step, overwrite in place, free both.
//!
//! Every status is checked; the program exits with 1 on the first unexpected one.
//!
//! ```text
//! cargo run --release -p fmu-host --bin closed_loop_c_abi -- [--seconds 5] [--step 0.001] [--cycles 1000] [--state-cycles 1000]
//! ```

use std::ffi::CString;
use std::process::ExitCode;

use fmu_host::closed_loop::{self, LoopSpec, Side};
use fmu_host::raw::{ERROR, InstantiateArgs, OK, RawInstance, fmi2FMUstate, status_name};
use fmu_host::recording::{self, LogSink};
use fmu_host::sim::time_at;

struct Args {
    seconds: f64,
    step: f64,
    cycles: usize,
    state_cycles: usize,
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args { seconds: 5.0, step: 0.001, cycles: 1000, state_cycles: 1000 };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let value = it.next().ok_or_else(|| format!("{flag} needs a value"))?;
        let bad = |e: &dyn std::fmt::Display| format!("{flag} {value}: {e}");
        match flag.as_str() {
            "--seconds" => a.seconds = value.parse().map_err(|e| bad(&e))?,
            "--step" => a.step = value.parse().map_err(|e| bad(&e))?,
            "--cycles" => a.cycles = value.parse().map_err(|e| bad(&e))?,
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
    let stray = recording::stray_records();
    if !stray.is_empty() {
        return Err(format!("log records with an unknown componentEnvironment: {stray:#?}"));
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
