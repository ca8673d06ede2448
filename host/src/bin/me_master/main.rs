//! A Model Exchange master for the packaged plant: integrates `AuvCmgPlant` through its
//! FMI 2.0 Model Exchange interface with its own classic RK4 at a fixed step, in the Case 1
//! closed loop with the packaged controller (Co-Simulation, Gauss-Seidel as
//! `fmu_host::wiring` defines it) or open loop with a gimbal-rate profile, and writes a CSV.
//!
//! ```text
//! me_master --out OUT.csv [--open-loop] [--case target/fmu/cases/Case1.json] [--stop T] [--h H]
//!           [--substeps M] [--every K] [--columns plant.q[1],controller.tau_d[1],...]
//!           [--plant PATH.fmu] [--controller PATH.fmu]
//! ```
//!
//! - closed loop (default): the case's parameters, `--stop`/`--h` default to its
//!   `stop_time`/`step_size` (Case 1: 60 s, 1 ms); columns `plant.q`, `nu1`, `nu2`, `delta`,
//!   `euler`, `tau_cmg`, `controller.delta_dot_cmd`, `tau_d`;
//! - `--open-loop`: no controller; `delta_dot_cmd` is `master::gimbal_profile(t_i)`, held over
//!   each step; `--stop` defaults to 5 s; columns: the 17 states and the Euler angles;
//! - `--substeps M`: M plant RK4 steps per communication step (default 1), the inputs held;
//! - a row at t = 0, every K steps (default 20) and at the end, values like `%.17g`; the
//!   counts (events, event iterations, derivative evaluations) and the quaternion's norm
//!   drift go to stderr.
//!
//! An independent master on purpose: it calls both FMUs through the `fmi` crate only and
//! shares no code with `fmu_host::raw`, `fmu_host::closed_loop` or `cross_master`'s loop
//! (it reads the case file with `cross_master`'s parser), so that the agreement tests of
//! `host/tests/me_agreement.rs` compare masters that cannot share a mistake.

use fmu_host::cross_master as cross;
use fmu_host::me_master as master;

use std::path::PathBuf;
use std::process::ExitCode;

use fmu_host::paths;
use fmu_host::sim::Fmu;

const USAGE: &str = "usage: me_master --out OUT.csv [--open-loop] [--case CASE.json] [--stop T] [--h H] \
                     [--substeps M] [--every K] [--columns A,B,...] [--plant P.fmu] [--controller C.fmu]";

fn number(flag: &str, v: Option<String>) -> Result<f64, String> {
    let v = v.ok_or_else(|| format!("{flag} needs a value"))?;
    v.trim().parse::<f64>().map_err(|e| format!("{flag} {v}: {e}"))
}

fn count(flag: &str, v: Option<String>) -> Result<usize, String> {
    let v = v.ok_or_else(|| format!("{flag} needs a value"))?;
    v.trim().parse::<usize>().map_err(|e| format!("{flag} {v}: {e}"))
}

fn main_inner() -> Result<(), String> {
    let mut it = std::env::args().skip(1);
    let (mut case, mut out, mut stop, mut h, mut substeps, mut every, mut columns, mut plant, mut controller) =
        (None, None, None, None, 1usize, 20usize, None, None, None);
    let mut open_loop = false;
    while let Some(a) = it.next() {
        match a.as_str() {
            "--case" => case = it.next().map(PathBuf::from),
            "--out" => out = it.next().map(PathBuf::from),
            "--open-loop" => open_loop = true,
            "--stop" => stop = Some(number("--stop", it.next())?),
            "--h" => h = Some(number("--h", it.next())?),
            "--substeps" => substeps = count("--substeps", it.next())?,
            "--every" => every = count("--every", it.next())?,
            "--columns" => {
                columns = Some(it.next().unwrap_or_default().split(',').map(str::to_owned).collect::<Vec<_>>())
            }
            "--plant" => plant = it.next().map(PathBuf::from),
            "--controller" => controller = it.next().map(PathBuf::from),
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(());
            }
            other => return Err(format!("unknown argument {other:?}\n{USAGE}")),
        }
    }
    let out = out.ok_or_else(|| format!("--out is required\n{USAGE}"))?;
    let case_path = case.unwrap_or_else(|| paths::fmu_dir().join("cases").join("Case1.json"));
    let text = std::fs::read_to_string(&case_path)
        .map_err(|e| format!("read {}: {e} (package first: cargo run --release -p packaging)", case_path.display()))?;
    let case = cross::parse_case(&text)?;
    let h = h.unwrap_or(case.step_size);
    let stop = stop.unwrap_or(if open_loop { 5.0 } else { case.stop_time });
    let plant = Fmu::from_path(&plant.unwrap_or_else(|| paths::require_fmu(paths::PLANT_ID)));
    let opts = master::Options {
        h,
        substeps,
        steps: fmu_host::sim::steps(stop, h)?,
        every,
        plant_params: case.plant.clone(),
        controller_params: if open_loop { Vec::new() } else { case.controller.clone() },
        columns: columns
            .unwrap_or_else(|| if open_loop { master::open_loop_columns() } else { master::closed_loop_columns() }),
        instance_suffix: String::new(),
    };
    let t0 = std::time::Instant::now();
    let rec = if open_loop {
        master::run(&plant, master::Drive::OpenLoop(&master::gimbal_profile), &opts)?
    } else {
        let ctrl = Fmu::from_path(&controller.unwrap_or_else(|| paths::require_fmu(paths::CONTROLLER_ID)));
        master::run(&plant, master::Drive::ClosedLoop(&ctrl), &opts)?
    };
    eprintln!(
        "me_master: {} {} s, h = {h} s, {substeps} RK4 step(s) per step: {} derivative evaluations, \
         {} event iteration(s) at initialization, {} event(s) after it, {} fmi2NewDiscreteStates, \
         max | |q| - 1 | = {:.3e}; {:.2} s",
        if open_loop { "open loop" } else { case.name.as_str() },
        stop,
        rec.derivative_calls,
        rec.initial_event_iterations,
        rec.events,
        rec.new_discrete_states_calls,
        rec.max_norm_drift,
        t0.elapsed().as_secs_f64()
    );
    std::fs::write(&out, rec.to_csv()).map_err(|e| format!("write {}: {e}", out.display()))?;
    Ok(())
}

fn main() -> ExitCode {
    match main_inner() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("me_master: {e}");
            ExitCode::FAILURE
        }
    }
}
