//! Driving the packaged plant through the `fmi` crate: value references by name, and a
//! fixed-step co-simulation loop shared by the lifecycle, thread and CSV tests.

use std::fmt::Write as _;
use std::path::Path;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::{Fmi2Error, Fmi2Res};
use fmi::schema::fmi2::{Causality, ScalarVariableElement};
use fmi::traits::FmiImport;

use crate::raw;

/// The FMU status code of an `fmi` crate result.
pub fn code(r: &Result<Fmi2Res, Fmi2Error>) -> u32 {
    match r {
        Ok(Fmi2Res::OK) => raw::OK,
        Ok(Fmi2Res::Warning) => raw::WARNING,
        Ok(Fmi2Res::Pending) => 5,
        Err(Fmi2Error::Discard) => raw::DISCARD,
        Err(Fmi2Error::Error) => raw::ERROR,
        Err(Fmi2Error::Fatal) => raw::FATAL,
        Err(Fmi2Error::TypesPlatformMismatch(_)) => u32::MAX,
    }
}

/// A packaged FMU, unzipped, with its model description.
pub struct Fmu {
    pub import: Fmi2Import,
}

impl Fmu {
    /// The packaged plant (panics with instructions when it is missing).
    pub fn plant() -> Fmu {
        Fmu::from_path(&crate::paths::plant_fmu())
    }

    pub fn from_path(path: &Path) -> Fmu {
        let import = fmi::import::from_path(path).unwrap_or_else(|e| panic!("cannot import {}: {e}", path.display()));
        Fmu { import }
    }

    pub fn model_description(&self) -> &fmi::schema::fmi2::Fmi2ModelDescription {
        self.import.model_description()
    }

    /// The value reference of a variable, by name; panics if there is none.
    pub fn vr(&self, name: &str) -> u32 {
        self.model_description()
            .model_variable_by_name(name)
            .unwrap_or_else(|_| panic!("no variable {name} in the model description"))
            .value_reference
    }

    /// The value references of `base[1]`..`base[n]`.
    pub fn vrs(&self, base: &str, n: usize) -> Vec<u32> {
        (1..=n).map(|k| self.vr(&format!("{base}[{k}]"))).collect()
    }

    /// The outputs (name, vr), in model-description order.
    pub fn outputs(&self) -> Vec<(String, u32)> {
        self.model_description()
            .get_model_variables()
            .filter(|v| v.causality == Causality::Output)
            .map(|v| (v.name.clone(), v.value_reference))
            .collect()
    }

    /// The Real start value of a variable, by name.
    pub fn start(&self, name: &str) -> Option<f64> {
        let v = self.model_description().model_variable_by_name(name).ok()?;
        match &v.elem {
            ScalarVariableElement::Real(r) => r.start,
            _ => None,
        }
    }

    /// `canGetAndSetFMUstate` of the `CoSimulation` element.
    pub fn can_get_and_set_fmu_state(&self) -> bool {
        self.model_description().co_simulation.as_ref().and_then(|cs| cs.can_get_and_set_fmu_state).unwrap_or(false)
    }

    /// `canSerializeFMUstate` of the `CoSimulation` element.
    pub fn can_serialize_fmu_state(&self) -> bool {
        self.model_description().co_simulation.as_ref().and_then(|cs| cs.can_serialize_fmu_state).unwrap_or(false)
    }

    /// One greater than the largest value reference in use (an unknown vr).
    pub fn unknown_vr(&self) -> u32 {
        self.model_description().get_model_variables().map(|v| v.value_reference).max().map_or(0, |m| m + 1)
    }

    /// A Co-Simulation instance, logging off.
    pub fn instantiate(&self, name: &str) -> InstanceCS {
        self.instantiate_logging(name, false)
    }

    pub fn instantiate_logging(&self, name: &str, logging_on: bool) -> InstanceCS {
        self.import.instantiate_cs(name, false, logging_on).unwrap_or_else(|e| panic!("instantiate {name}: {e}"))
    }
}

/// Inputs per communication step: `(step index, t_i) -> [(vr, value)]`, set before
/// `doStep(t_i, h)` (and, for step 0, in Initialization Mode).
pub type InputFn<'a> = &'a (dyn Fn(usize, f64) -> Vec<(u32, f64)> + Sync);

/// A fixed-step run: `steps` steps of `h` from `start`.
#[derive(Clone, Copy)]
pub struct Experiment<'a> {
    pub start: f64,
    pub h: f64,
    pub steps: usize,
    /// Passed to `fmi2SetupExperiment` (`None`: undefined).
    pub stop_time: Option<f64>,
    /// Set before `fmi2EnterInitializationMode`.
    pub params: &'a [(u32, f64)],
    pub inputs: InputFn<'a>,
}

/// Communication point `i` of an experiment: `start + i h`, without accumulated drift.
pub fn time_at(start: f64, h: f64, i: usize) -> f64 {
    start + i as f64 * h
}

/// The outputs at every communication point, `t_0` included.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    pub times: Vec<f64>,
    /// `rows[i][k]`: output `k` (in the order asked for) at `times[i]`.
    pub rows: Vec<Vec<f64>>,
    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)` after each step (one fewer than rows).
    pub last_successful_time: Vec<f64>,
}

impl Trajectory {
    /// Whether two trajectories are equal to the bit (times and values).
    pub fn bit_identical(&self, other: &Trajectory) -> bool {
        let bits = |t: &Trajectory| -> Vec<u64> {
            t.times.iter().chain(t.rows.iter().flatten()).chain(&t.last_successful_time).map(|x| x.to_bits()).collect()
        };
        self.rows.len() == other.rows.len() && bits(self) == bits(other)
    }

    /// The first difference with another trajectory, for assertion messages.
    pub fn first_difference(&self, other: &Trajectory) -> Option<String> {
        if self.rows.len() != other.rows.len() {
            return Some(format!("{} rows vs {}", self.rows.len(), other.rows.len()));
        }
        for (i, (a, b)) in self.rows.iter().zip(&other.rows).enumerate() {
            for (k, (x, y)) in a.iter().zip(b).enumerate() {
                if x.to_bits() != y.to_bits() {
                    return Some(format!("row {i} (t = {}), column {k}: {x:e} vs {y:e}", self.times[i]));
                }
            }
        }
        None
    }
}

/// Runs an experiment on a freshly instantiated or reset instance: setupExperiment,
/// parameters, enterInitializationMode, inputs of step 0, exitInitializationMode, then
/// for each step `i`: inputs at `t_i`, `doStep(t_i, h)`, outputs and LastSuccessfulTime.
pub fn run(inst: &mut InstanceCS, exp: &Experiment<'_>, out_vrs: &[u32]) -> Result<Trajectory, String> {
    let check = |what: &str, r: Result<Fmi2Res, Fmi2Error>| match r {
        Ok(Fmi2Res::OK) => Ok(()),
        other => Err(format!("{what} returned {other:?}")),
    };
    check("fmi2SetupExperiment", Common::setup_experiment(inst, None, exp.start, exp.stop_time))?;
    for &(vr, v) in exp.params {
        check(&format!("fmi2SetReal(vr {vr} = {v}) before initialization"), inst.set_real(&[vr], &[v]))?;
    }
    check("fmi2EnterInitializationMode", Common::enter_initialization_mode(inst))?;
    set_inputs(inst, &(exp.inputs)(0, exp.start), "in Initialization Mode")?;
    check("fmi2ExitInitializationMode", Common::exit_initialization_mode(inst))?;
    let mut traj = Trajectory {
        times: Vec::with_capacity(exp.steps + 1),
        rows: Vec::with_capacity(exp.steps + 1),
        last_successful_time: Vec::with_capacity(exp.steps),
    };
    let mut row = vec![0.0; out_vrs.len()];
    check("fmi2GetReal at t0", inst.get_real(out_vrs, &mut row))?;
    traj.times.push(exp.start);
    traj.rows.push(row.clone());
    for i in 0..exp.steps {
        let t = time_at(exp.start, exp.h, i);
        if i > 0 {
            set_inputs(inst, &(exp.inputs)(i, t), &format!("at t = {t}"))?;
        }
        check(&format!("fmi2DoStep({t}, {})", exp.h), inst.do_step(t, exp.h, true))?;
        check(&format!("fmi2GetReal after the step from {t}"), inst.get_real(out_vrs, &mut row))?;
        let lst =
            inst.last_successful_time().map_err(|e| format!("fmi2GetRealStatus after the step from {t}: {e:?}"))?;
        traj.times.push(time_at(exp.start, exp.h, i + 1));
        traj.rows.push(row.clone());
        traj.last_successful_time.push(lst);
    }
    Ok(traj)
}

fn set_inputs(inst: &mut InstanceCS, inputs: &[(u32, f64)], when: &str) -> Result<(), String> {
    if inputs.is_empty() {
        return Ok(());
    }
    let (vrs, values): (Vec<u32>, Vec<f64>) = inputs.iter().copied().unzip();
    match inst.set_real(&vrs, &values) {
        Ok(Fmi2Res::OK) => Ok(()),
        other => Err(format!("fmi2SetReal of inputs {inputs:?} {when} returned {other:?}")),
    }
}

/// `fmi2Terminate`, checked.
pub fn terminate(inst: &mut InstanceCS) -> Result<(), String> {
    match Common::terminate(inst) {
        Ok(Fmi2Res::OK) => Ok(()),
        other => Err(format!("fmi2Terminate returned {other:?}")),
    }
}

/// `fmi2Reset`, checked.
pub fn reset(inst: &mut InstanceCS) -> Result<(), String> {
    match Common::reset(inst) {
        Ok(Fmi2Res::OK) => Ok(()),
        other => Err(format!("fmi2Reset returned {other:?}")),
    }
}

/// No inputs at any step (the start values stay).
pub fn no_inputs(_i: usize, _t: f64) -> Vec<(u32, f64)> {
    Vec::new()
}

/// Formats like C's `printf("%.17g", x)`: 17 significant digits, the shorter of fixed and
/// exponent notation by C's rule (exponent when `e < -4 || e >= 17`), trailing zeros
/// removed. Every finite `f64` round-trips.
pub fn fmt_g17(x: f64) -> String {
    if x.is_nan() {
        return if x.is_sign_negative() { "-nan".into() } else { "nan".into() };
    }
    if x.is_infinite() {
        return if x < 0.0 { "-inf".into() } else { "inf".into() };
    }
    if x == 0.0 {
        return if x.is_sign_negative() { "-0".into() } else { "0".into() };
    }
    const P: i32 = 17;
    let sci = format!("{:.*e}", (P - 1) as usize, x);
    let (mantissa, exp) = sci.split_once('e').expect("exponent");
    let exp: i32 = exp.parse().expect("exponent digits");
    fn strip(s: &str) -> &str {
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.') } else { s }
    }
    if !(-4..P).contains(&exp) {
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{}e{sign}{:02}", strip(mantissa), exp.abs())
    } else {
        let fixed = format!("{:.*}", (P - 1 - exp) as usize, x);
        strip(&fixed).to_string()
    }
}

/// The rows the `fmi`-crate masters record (`cross_master`, `me_master`): `times[k]` and
/// `rows[k][c]` for column `c`.
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    pub columns: Vec<String>,
    pub times: Vec<f64>,
    pub rows: Vec<Vec<f64>>,
}

impl Recording {
    /// Whether the two recordings are equal to the bit.
    pub fn bit_identical(&self, other: &Recording) -> bool {
        let bits =
            |r: &Recording| r.times.iter().chain(r.rows.iter().flatten()).map(|x| x.to_bits()).collect::<Vec<_>>();
        self.columns == other.columns && self.rows.len() == other.rows.len() && bits(self) == bits(other)
    }

    /// The recording as CSV: `"time","plant.q[1]",...`, values like C's `%.17g`.
    pub fn to_csv(&self) -> String {
        let mut out = String::with_capacity(32 * (self.columns.len() + 1) * (self.rows.len() + 1));
        out.push_str("\"time\"");
        for c in &self.columns {
            let _ = write!(out, ",\"{c}\"");
        }
        out.push('\n');
        for (t, row) in self.times.iter().zip(&self.rows) {
            out.push_str(&fmt_g17(*t));
            for x in row {
                out.push(',');
                out.push_str(&fmt_g17(*x));
            }
            out.push('\n');
        }
        out
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }
}

/// Reads a CSV written like [`Recording::to_csv`] (a quoted header whose first column is
/// `time`, then numbers).
pub fn read_csv(path: &std::path::Path) -> Result<Recording, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<String> =
        lines.next().unwrap_or_default().split(',').map(|c| c.trim().trim_matches('"').to_owned()).collect();
    if header.first().map(String::as_str) != Some("time") {
        return Err(format!("{}: the first column is not time", path.display()));
    }
    let (mut times, mut rows) = (Vec::new(), Vec::new());
    for (k, line) in lines.filter(|l| !l.is_empty()).enumerate() {
        let v: Vec<f64> = line
            .split(',')
            .map(|c| c.trim().parse().map_err(|e| format!("{}: row {}: {c:?}: {e}", path.display(), k + 1)))
            .collect::<Result<_, _>>()?;
        times.push(v[0]);
        rows.push(v[1..].to_vec());
    }
    Ok(Recording { columns: header[1..].to_vec(), times, rows })
}

/// The number of steps (of the `fmi`-crate masters) of `h` in `[0, stop]` (which must be a whole number, to 1e-9).
pub fn steps(stop: f64, h: f64) -> Result<usize, String> {
    let n = stop / h;
    let r = n.round();
    if !(h > 0.0 && r >= 1.0 && (n - r).abs() <= 1e-9 * r) {
        return Err(format!("{stop} s is not a whole number of {h} s steps"));
    }
    Ok(r as usize)
}

#[cfg(test)]
mod tests {
    use super::fmt_g17;

    #[test]
    fn g17_matches_c() {
        let cases: &[(f64, &str)] = &[
            (0.1, "0.10000000000000001"),
            (1.0, "1"),
            (-2.5, "-2.5"),
            (100.0, "100"),
            (1e-5, "1.0000000000000001e-05"),
            (0.0001, "0.0001"),
            (1e17, "1e+17"),
            (12345678901234567.0, "12345678901234568"),
            (123456789012345678.0, "1.2345678901234568e+17"),
            (f64::MIN_POSITIVE, "2.2250738585072014e-308"),
            (f64::MAX, "1.7976931348623157e+308"),
            (0.0, "0"),
            (-0.0, "-0"),
            (1.0 / 3.0, "0.33333333333333331"),
            (9.999_999_999_999_999e16, "99999999999999984"),
        ];
        for &(x, want) in cases {
            assert_eq!(fmt_g17(x), want, "{x:e}");
            assert_eq!(fmt_g17(x).parse::<f64>().unwrap().to_bits(), x.to_bits());
        }
    }
}
