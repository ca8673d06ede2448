//! The Rust master of the cross-tool regression (`docs/CROSS-TOOL.md`): runs the closed
//! loop of the packaged plant and controller through the `fmi` crate and writes a CSV.
//!
//! ```text
//! cross_master --case target/fmu/cases/Case1.json --scheme gauss-seidel|jacobi|sequential-plant-first
//!              --out OUT.csv [--stop T] [--h H] [--every K] [--columns plant.q[1],controller.tau_d[1],...]
//!              [--time-grid float|ns] [--fmi3] [--plant PATH.fmu] [--controller PATH.fmu]
//! ```
//!
//! `--stop`/`--h` default to the case's `stop_time`/`step_size`; a row is written at `t = 0`,
//! every `K` steps (default 1) and at the end. Columns are `"time"` and `plant.<name>` /
//! `controller.<name>` (default: `master::DEFAULT_COLUMNS`), values printed like `%.17g`.
//! `--time-grid ns` computes the communication points as libcosim does (integer nanoseconds,
//! see `master::TimeGrid`); the default is `t_i = i * h` in floating point.
//!
//! Either FMI edition: each archive is imported with the `fmi` crate's import of the
//! edition its `fmiVersion` names (`fmi::fmi2`, or `fmi::fmi3` through `fmu_host::sim3`,
//! which says how fmi 0.8 is given the FMI 3.0 model descriptions); `--fmi3` makes the
//! default archives the FMI 3.0 editions of `target/fmu/fmi3/`. The loop, the schemes and
//! the columns are the same for both (`master::run_sides`): names are the FMI 2.0 element
//! names (`plant.q[1]`), an FMI 3.0 array is read and written whole.
//!
//! An independent witness on purpose: its loops are written against the `fmi` crate (rust-fmi)
//! and share no code with the closed loops of this crate ([`fmu_host::closed_loop::ClosedLoop`],
//! [`fmu_host::native::ClosedLoop`]), so that a mistake in those
//! cannot hide in both sides of the cross-tool comparison. Keep it separate.

use fmu_host::cross_master as master;

use std::path::PathBuf;
use std::process::ExitCode;

use fmu_host::paths;

const USAGE: &str = "usage: cross_master --case CASE.json --scheme gauss-seidel|jacobi|sequential-plant-first \
                     --out OUT.csv [--stop T] [--h H] [--every K] [--columns A,B,...] [--time-grid float|ns] [--fmi3] [--plant P.fmu] [--controller C.fmu]";

fn number(flag: &str, v: Option<String>) -> Result<f64, String> {
    let v = v.ok_or_else(|| format!("{flag} needs a value"))?;
    v.trim().parse::<f64>().map_err(|e| format!("{flag} {v}: {e}"))
}

fn main_inner() -> Result<(), String> {
    let mut it = std::env::args().skip(1);
    let (mut case, mut scheme, mut out, mut stop, mut h, mut every, mut columns, mut plant, mut controller) =
        (None, None, None, None, None, 1usize, None, None, None);
    let mut grid = master::TimeGrid::Float;
    let mut fmi3 = false;
    while let Some(a) = it.next() {
        match a.as_str() {
            "--case" => case = it.next().map(PathBuf::from),
            "--scheme" => scheme = Some(master::Scheme::parse(&it.next().unwrap_or_default())?),
            "--out" => out = it.next().map(PathBuf::from),
            "--stop" => stop = Some(number("--stop", it.next())?),
            "--h" => h = Some(number("--h", it.next())?),
            "--every" => {
                let v = it.next().unwrap_or_default();
                every = v.parse().map_err(|e| format!("--every {v}: {e}"))?;
            }
            "--columns" => {
                columns = Some(it.next().unwrap_or_default().split(',').map(str::to_owned).collect::<Vec<_>>())
            }
            "--time-grid" => {
                grid = match it.next().as_deref() {
                    Some("float") => master::TimeGrid::Float,
                    Some("ns") => master::TimeGrid::Nanoseconds,
                    other => return Err(format!("--time-grid {other:?}: expected float or ns")),
                }
            }
            "--fmi3" => fmi3 = true,
            "--plant" => plant = it.next().map(PathBuf::from),
            "--controller" => controller = it.next().map(PathBuf::from),
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(());
            }
            other => return Err(format!("unknown argument {other:?}\n{USAGE}")),
        }
    }
    let case_path = case.ok_or_else(|| format!("--case is required\n{USAGE}"))?;
    let scheme = scheme.ok_or_else(|| format!("--scheme is required\n{USAGE}"))?;
    let out = out.ok_or_else(|| format!("--out is required\n{USAGE}"))?;
    let text = std::fs::read_to_string(&case_path).map_err(|e| format!("read {}: {e}", case_path.display()))?;
    let case = master::parse_case(&text)?;
    let h = h.unwrap_or(case.step_size);
    let steps = fmu_host::sim::steps(stop.unwrap_or(case.stop_time), h)?;
    let columns = columns.unwrap_or_else(master::default_columns);
    let packaged = |id: &str| {
        if fmi3 { paths::fmu3_path(id) } else { paths::require_fmu(id) }
    };
    let load = |p: Option<PathBuf>, id: &str| -> Result<master::Edition, String> {
        let loaded = master::Edition::load(&p.unwrap_or_else(|| packaged(id)))?;
        if let master::Edition::Fmi3(f) = &loaded
            && let Some(e) = &f.refused
        {
            eprintln!(
                "cross_master: {id}: fmi-schema refused the FMI 3.0 model description ({e}); given it without {:?} on Float64 variables (fmu_host::sim3)",
                fmu_host::sim3::REFUSED_FLOAT64_ATTRIBUTES
            );
        }
        Ok(loaded)
    };
    let plant = load(plant, "AuvCmgPlant")?;
    let controller = load(controller, "FtcesoSmcController")?;
    let run = master::Run { case: &case, scheme, grid, h, steps, every, columns: &columns, instance_suffix: "" };
    let rec = master::run_editions(&plant, &controller, &run)?;
    std::fs::write(&out, rec.to_csv()).map_err(|e| format!("write {}: {e}", out.display()))?;
    Ok(())
}

fn main() -> ExitCode {
    match main_inner() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("cross_master: {e}");
            ExitCode::FAILURE
        }
    }
}
