//! A fixed-step co-simulation master for the closed loop of the two packaged FMUs, on the
//! `fmi` crate: the Rust master of the cross-tool regression (`docs/CROSS-TOOL.md`).
//!
//! Used by the `cross_master` binary (run by `scripts/cross_check.py`), by
//! `host/tests/cross_master.rs` and by `tests/tests/fmi3_fmi_crate_master.rs`.
//!
//! Three exchange schemes, each the one of another master, so that each pair can be
//! compared bit for bit:
//!
//! - [`Scheme::GaussSeidel`], `python/auvcmg/loop.py`: at `t_i` the controller gets the
//!   plant's outputs at `t_i`, then the plant gets the controller's command, which the
//!   controller computes from those inputs (direct feedthrough); then both step. No delay.
//! - [`Scheme::Jacobi`], libcosim's `fixedStep` and the FMUContainer's parallel mode: both
//!   FMUs step, then all outputs are read and only then written to the inputs; the plant's
//!   command at `t_i` was computed from the plant's outputs at `t_{i-1}` (one-step delay).
//! - [`Scheme::SequentialPlantFirst`], the FMUContainer's sequential mode with the plant
//!   first: the plant steps with the command it has, then the controller gets the plant's
//!   new outputs and steps with them held over the step it has just been given.
//!
//! Initialization is the same for all three: parameters before Initialization Mode, then
//! in Initialization Mode the controller gets the plant's outputs and the plant gets the
//! controller's command, and once more after both left Initialization Mode.
//!
//! Both FMI editions, through one loop ([`run_sides`]) and one adapter per edition
//! ([`Slave`]: [`Side`] on `fmi::fmi2`, [`Side3`] on `fmi::fmi3` via `crate::sim3`),
//! plant and controller each of either edition ([`run_editions`]). Names are the FMI 2.0
//! element names (`q[1]`); an FMI 3.0 array is read with one `fmi3GetFloat64` of all its
//! values and written whole (`tests/tests/fmi3_fmi_crate_master.rs` compares the FMI 3.0
//! loop with the C-ABI FMI 2.0 loop bit for bit).

use std::collections::BTreeMap;

use crate::sim::{Fmu, time_at};
use crate::sim3::{Access, Fmu3};
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::{Fmi2Error, Fmi2Res};
use fmi::fmi3::instance::InstanceCS as InstanceCS3;
use fmi::fmi3::{CoSimulation as _, Common as Common3, Fmi3Error, Fmi3Res, GetSet as _};

/// Plant outputs wired to the controller inputs of the same names (docs/SYSTEMS.md).
pub const PLANT_TO_CONTROLLER: &[(&str, usize)] = &[("q", 4), ("nu1", 3), ("nu2", 3), ("delta", 4)];
/// Controller outputs wired to the plant inputs of the same names.
pub const CONTROLLER_TO_PLANT: &[(&str, usize)] = &[("delta_dot_cmd", 4)];

/// The columns every master of `scripts/cross_check.py` writes (when it can: fmpy's
/// `simulate_ssp` records only the connectors): `plant.<name>` and `controller.<name>`.
pub const DEFAULT_COLUMNS: &[(&str, &str, usize)] = &[
    ("plant", "q", 4),
    ("plant", "nu1", 3),
    ("plant", "nu2", 3),
    ("plant", "delta", 4),
    ("plant", "euler", 3),
    ("plant", "tau_cmg", 3),
    ("controller", "delta_dot_cmd", 4),
    ("controller", "tau_d", 3),
];

/// `base[1]`..`base[n]`.
pub fn expand(groups: &[(&str, usize)]) -> Vec<String> {
    groups.iter().flat_map(|&(g, n)| (1..=n).map(move |i| format!("{g}[{i}]"))).collect()
}

/// [`DEFAULT_COLUMNS`] as `plant.q[1]`, ...
pub fn default_columns() -> Vec<String> {
    DEFAULT_COLUMNS.iter().flat_map(|&(side, g, n)| (1..=n).map(move |i| format!("{side}.{g}[{i}]"))).collect()
}

/// How the outputs of one FMU reach the inputs of the other (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scheme {
    GaussSeidel,
    Jacobi,
    SequentialPlantFirst,
}

impl Scheme {
    pub fn parse(s: &str) -> Result<Scheme, String> {
        match s {
            "gauss-seidel" | "gs" => Ok(Scheme::GaussSeidel),
            "jacobi" => Ok(Scheme::Jacobi),
            "sequential-plant-first" => Ok(Scheme::SequentialPlantFirst),
            other => Err(format!("unknown scheme {other:?} (gauss-seidel, jacobi, sequential-plant-first)")),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Scheme::GaussSeidel => "gauss-seidel",
            Scheme::Jacobi => "jacobi",
            Scheme::SequentialPlantFirst => "sequential-plant-first",
        }
    }
}

/// One case as written by packaging into `target/fmu/cases/<Case>.json`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Case {
    pub name: String,
    pub stop_time: f64,
    pub step_size: f64,
    /// Parameter values of the plant (over its start values), in file order.
    pub plant: Vec<(String, f64)>,
    /// Parameter values of the controller.
    pub controller: Vec<(String, f64)>,
}

/// A JSON value, as far as the case files need it.
#[derive(Clone, Debug, PartialEq)]
enum Json {
    Null,
    Bool(bool),
    Num(f64),
    Str(String),
    Arr(Vec<Json>),
    Obj(Vec<(String, Json)>),
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
}

impl Parser<'_> {
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }

    fn err(&self, what: &str) -> String {
        format!("case JSON: {what} at byte {}", self.i)
    }

    fn eat(&mut self, c: u8) -> Result<(), String> {
        self.ws();
        if self.s.get(self.i) == Some(&c) {
            self.i += 1;
            Ok(())
        } else {
            Err(self.err(&format!("expected '{}'", c as char)))
        }
    }

    fn value(&mut self) -> Result<Json, String> {
        self.ws();
        match self.s.get(self.i) {
            Some(b'{') => {
                self.i += 1;
                let mut fields = Vec::new();
                self.ws();
                if self.s.get(self.i) == Some(&b'}') {
                    self.i += 1;
                    return Ok(Json::Obj(fields));
                }
                loop {
                    self.ws();
                    let Json::Str(k) = self.value()? else { return Err(self.err("expected a key")) };
                    self.eat(b':')?;
                    fields.push((k, self.value()?));
                    self.ws();
                    match self.s.get(self.i) {
                        Some(b',') => self.i += 1,
                        Some(b'}') => {
                            self.i += 1;
                            return Ok(Json::Obj(fields));
                        }
                        _ => return Err(self.err("expected ',' or '}'")),
                    }
                }
            }
            Some(b'[') => {
                self.i += 1;
                let mut items = Vec::new();
                self.ws();
                if self.s.get(self.i) == Some(&b']') {
                    self.i += 1;
                    return Ok(Json::Arr(items));
                }
                loop {
                    items.push(self.value()?);
                    self.ws();
                    match self.s.get(self.i) {
                        Some(b',') => self.i += 1,
                        Some(b']') => {
                            self.i += 1;
                            return Ok(Json::Arr(items));
                        }
                        _ => return Err(self.err("expected ',' or ']'")),
                    }
                }
            }
            Some(b'"') => {
                self.i += 1;
                let mut out = String::new();
                loop {
                    let Some(&c) = self.s.get(self.i) else { return Err(self.err("unterminated string")) };
                    self.i += 1;
                    match c {
                        b'"' => return Ok(Json::Str(out)),
                        b'\\' => {
                            let Some(&e) = self.s.get(self.i) else { return Err(self.err("bad escape")) };
                            self.i += 1;
                            match e {
                                b'"' => out.push('"'),
                                b'\\' => out.push('\\'),
                                b'/' => out.push('/'),
                                b'n' => out.push('\n'),
                                b't' => out.push('\t'),
                                b'r' => out.push('\r'),
                                b'b' => out.push('\u{8}'),
                                b'f' => out.push('\u{c}'),
                                b'u' => {
                                    let hex = self.s.get(self.i..self.i + 4).ok_or_else(|| self.err("bad \\u"))?;
                                    let code = u32::from_str_radix(std::str::from_utf8(hex).unwrap_or("?"), 16)
                                        .map_err(|_| self.err("bad \\u"))?;
                                    self.i += 4;
                                    out.push(char::from_u32(code).unwrap_or('\u{fffd}'));
                                }
                                _ => return Err(self.err("bad escape")),
                            }
                        }
                        _ => {
                            // Copy one UTF-8 sequence.
                            let start = self.i - 1;
                            let len = match c {
                                0xF0..=0xFF => 4,
                                0xE0..=0xEF => 3,
                                0xC0..=0xDF => 2,
                                _ => 1,
                            };
                            let bytes = self.s.get(start..start + len).ok_or_else(|| self.err("bad UTF-8"))?;
                            out.push_str(std::str::from_utf8(bytes).map_err(|_| self.err("bad UTF-8"))?);
                            self.i = start + len;
                        }
                    }
                }
            }
            Some(b't') if self.s[self.i..].starts_with(b"true") => {
                self.i += 4;
                Ok(Json::Bool(true))
            }
            Some(b'f') if self.s[self.i..].starts_with(b"false") => {
                self.i += 5;
                Ok(Json::Bool(false))
            }
            Some(b'n') if self.s[self.i..].starts_with(b"null") => {
                self.i += 4;
                Ok(Json::Null)
            }
            Some(_) => {
                let start = self.i;
                while self.i < self.s.len() && matches!(self.s[self.i], b'-' | b'+' | b'.' | b'e' | b'E' | b'0'..=b'9')
                {
                    self.i += 1;
                }
                let text = std::str::from_utf8(&self.s[start..self.i]).unwrap_or("");
                text.parse::<f64>().map(Json::Num).map_err(|_| self.err(&format!("bad number {text:?}")))
            }
            None => Err(self.err("unexpected end")),
        }
    }
}

/// Parses `cases/<Case>.json` (`{"name", "description", "stop_time", "step_size",
/// "plant": {name: value}, "controller": {name: value}}`).
pub fn parse_case(text: &str) -> Result<Case, String> {
    let mut p = Parser { s: text.as_bytes(), i: 0 };
    let Json::Obj(fields) = p.value()? else { return Err("case JSON: not an object".into()) };
    let mut case = Case::default();
    let values = |v: &Json, what: &str| -> Result<Vec<(String, f64)>, String> {
        let Json::Obj(f) = v else { return Err(format!("case JSON: {what} is not an object")) };
        f.iter()
            .map(|(k, v)| match v {
                Json::Num(x) => Ok((k.clone(), *x)),
                _ => Err(format!("case JSON: {what}.{k} is not a number")),
            })
            .collect()
    };
    for (k, v) in &fields {
        match (k.as_str(), v) {
            ("name", Json::Str(s)) => case.name = s.clone(),
            ("stop_time", Json::Num(x)) => case.stop_time = *x,
            ("step_size", Json::Num(x)) => case.step_size = *x,
            ("plant", v) => case.plant = values(v, "plant")?,
            ("controller", v) => case.controller = values(v, "controller")?,
            _ => {}
        }
    }
    if !(case.stop_time > 0.0 && case.step_size > 0.0) {
        return Err(format!("case JSON: stop_time {} / step_size {} must be > 0", case.stop_time, case.step_size));
    }
    Ok(case)
}

/// How the master computes the communication points `t_i` it passes to `fmi2DoStep`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimeGrid {
    /// `t_i = i as f64 * h` (`python/auvcmg/loop.py`, the FMUContainer, this master's default).
    Float,
    /// libcosim's: time is an integer number of nanoseconds, `t_i = (i * h_ns) as f64 / 1e9`,
    /// the correctly rounded `i h`, which differs from `i as f64 * h` in the last bit at some
    /// steps (`9 * 0.001 = 0.009000000000000001`, `9e6 / 1e9 = 0.009`), and the step size
    /// passed to `fmi2DoStep` is `t_{i+1} - t_i` in floating point (libcosim's
    /// `to_double_duration(d, start)`), e.g. `0.009 - 0.008 = 0.0009999999999999992`.
    Nanoseconds,
}

impl TimeGrid {
    /// Communication point `i` with step `h`.
    pub fn at(self, h: f64, i: usize) -> f64 {
        match self {
            TimeGrid::Float => time_at(0.0, h, i),
            TimeGrid::Nanoseconds => {
                let h_ns = (h * 1e9).round() as i64;
                (i as i64 * h_ns) as f64 / 1e9
            }
        }
    }

    /// The communication step size from `t_i` as the master passes it to `fmi2DoStep`.
    pub fn step(self, h: f64, i: usize) -> f64 {
        match self {
            TimeGrid::Float => h,
            TimeGrid::Nanoseconds => self.at(h, i + 1) - self.at(h, i),
        }
    }
}

/// One run: `steps` steps of `h` from 0, a row every `every` steps (and at the end).
#[derive(Clone, Debug)]
pub struct Run<'a> {
    pub case: &'a Case,
    pub scheme: Scheme,
    pub grid: TimeGrid,
    pub h: f64,
    pub steps: usize,
    pub every: usize,
    /// `plant.<name>` / `controller.<name>` (Real variables).
    pub columns: &'a [String],
    /// Suffix of the instance names (`plant<suffix>`), so that concurrent runs differ.
    pub instance_suffix: &'a str,
}

/// The recorded rows (the one table type of both `fmi`-crate masters).
pub use crate::sim::Recording;

fn ok(what: &str, r: Result<Fmi2Res, Fmi2Error>) -> Result<(), String> {
    match r {
        Ok(Fmi2Res::OK) => Ok(()),
        other => Err(format!("{what} returned {other:?}")),
    }
}

fn ok3(what: &str, r: Result<Fmi3Res, Fmi3Error>) -> Result<(), String> {
    match r {
        Ok(Fmi3Res::OK) => Ok(()),
        other => Err(format!("{what} returned {other:?}")),
    }
}

/// One FMU instance of either FMI edition, as [`run`] drives it, by the FMI 2.0 names
/// (`q[1]`): FMI 2.0 through `fmi::fmi2` ([`Side`]), FMI 3.0 through `fmi::fmi3`
/// ([`Side3`], an array read or written whole in one call). The exchange schemes, the
/// records and the order of the calls are [`run`]'s, the same for both.
pub trait Slave {
    /// The calls that read or write `names`.
    fn access(&self, names: &[String]) -> Result<Access, String>;
    /// Set-up of the experiment from 0 to `stop`, the parameters `(name, value)`, and
    /// Initialization Mode (FMI 2.0: `fmi2SetupExperiment`, `fmi2SetReal`,
    /// `fmi2EnterInitializationMode`; FMI 3.0: `fmi3SetFloat64` of the whole arrays,
    /// `fmi3EnterInitializationMode(0, stop)`).
    fn enter_initialization(&mut self, stop: f64, params: &[(String, f64)]) -> Result<(), String>;
    fn exit_initialization(&mut self, who: &str) -> Result<(), String>;
    fn get(&mut self, a: &Access, out: &mut [f64]) -> Result<(), String>;
    fn set(&mut self, a: &Access, values: &[f64]) -> Result<(), String>;
    fn do_step(&mut self, who: &str, t: f64, h: f64) -> Result<(), String>;
    fn terminate(&mut self, who: &str) -> Result<(), String>;
}

/// An FMI 2.0 instance.
pub struct Side {
    inst: InstanceCS,
    vr: BTreeMap<String, u32>,
}

impl Side {
    pub fn new(fmu: &Fmu, name: &str) -> Side {
        let vr = fmu.model_description().get_model_variables().map(|v| (v.name.clone(), v.value_reference)).collect();
        Side { inst: fmu.instantiate(name), vr }
    }

    fn vrs(&self, names: &[String]) -> Result<Vec<u32>, String> {
        names.iter().map(|n| self.vr.get(n).copied().ok_or_else(|| format!("no variable {n}"))).collect()
    }
}

impl Slave for Side {
    fn access(&self, names: &[String]) -> Result<Access, String> {
        let vrs = self.vrs(names)?;
        Ok(Access { n_values: vrs.len(), vrs, picks: None })
    }

    fn enter_initialization(&mut self, stop: f64, params: &[(String, f64)]) -> Result<(), String> {
        ok("fmi2SetupExperiment", Common::setup_experiment(&mut self.inst, None, 0.0, Some(stop)))?;
        let names: Vec<String> = params.iter().map(|(k, _)| k.clone()).collect();
        let values: Vec<f64> = params.iter().map(|(_, v)| *v).collect();
        if !names.is_empty() {
            let vrs = self.vrs(&names)?;
            ok("fmi2SetReal", self.inst.set_real(&vrs, &values))?;
        }
        ok("fmi2EnterInitializationMode", Common::enter_initialization_mode(&mut self.inst))
    }

    fn exit_initialization(&mut self, who: &str) -> Result<(), String> {
        ok(&format!("{who} fmi2ExitInitializationMode"), Common::exit_initialization_mode(&mut self.inst))
    }

    fn get(&mut self, a: &Access, out: &mut [f64]) -> Result<(), String> {
        ok("fmi2GetReal", self.inst.get_real(&a.vrs, out))
    }

    fn set(&mut self, a: &Access, values: &[f64]) -> Result<(), String> {
        ok("fmi2SetReal", self.inst.set_real(&a.vrs, values))
    }

    fn do_step(&mut self, who: &str, t: f64, h: f64) -> Result<(), String> {
        ok(&format!("{who} fmi2DoStep"), self.inst.do_step(t, h, true))
    }

    fn terminate(&mut self, who: &str) -> Result<(), String> {
        ok(&format!("{who} fmi2Terminate"), Common::terminate(&mut self.inst))
    }
}

/// An FMI 3.0 instance (Co-Simulation, no event mode, no early return).
pub struct Side3<'a> {
    inst: InstanceCS3,
    fmu: &'a Fmu3,
    /// The whole arrays of a read that picks some of their elements.
    buf: Vec<f64>,
}

impl Side3<'_> {
    pub fn new<'a>(fmu: &'a Fmu3, name: &str) -> Result<Side3<'a>, String> {
        Ok(Side3 { inst: fmu.instantiate(name)?, fmu, buf: Vec::new() })
    }
}

impl Slave for Side3<'_> {
    fn access(&self, names: &[String]) -> Result<Access, String> {
        self.fmu.access(names)
    }

    fn enter_initialization(&mut self, stop: f64, params: &[(String, f64)]) -> Result<(), String> {
        if !params.is_empty() {
            let (vrs, values) = self.fmu.full_arrays(params)?;
            ok3("fmi3SetFloat64", self.inst.set_float64(&vrs, &values))?;
        }
        ok3("fmi3EnterInitializationMode", Common3::enter_initialization_mode(&mut self.inst, None, 0.0, Some(stop)))
    }

    fn exit_initialization(&mut self, who: &str) -> Result<(), String> {
        ok3(&format!("{who} fmi3ExitInitializationMode"), Common3::exit_initialization_mode(&mut self.inst))
    }

    fn get(&mut self, a: &Access, out: &mut [f64]) -> Result<(), String> {
        match &a.picks {
            None => ok3("fmi3GetFloat64", self.inst.get_float64(&a.vrs, out)),
            Some(picks) => {
                self.buf.resize(a.n_values, 0.0);
                ok3("fmi3GetFloat64", self.inst.get_float64(&a.vrs, &mut self.buf))?;
                for (o, &p) in out.iter_mut().zip(picks) {
                    *o = self.buf[p];
                }
                Ok(())
            }
        }
    }

    fn set(&mut self, a: &Access, values: &[f64]) -> Result<(), String> {
        if a.picks.is_some() {
            return Err("fmi3SetFloat64 of part of an array (FMI 3.0 sets arrays whole)".into());
        }
        ok3("fmi3SetFloat64", self.inst.set_float64(&a.vrs, values))
    }

    fn do_step(&mut self, who: &str, t: f64, h: f64) -> Result<(), String> {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, f64::NAN);
        ok3(
            &format!("{who} fmi3DoStep"),
            self.inst.do_step(t, h, true, &mut event, &mut terminate, &mut early, &mut last),
        )?;
        if event || terminate || early {
            return Err(format!(
                "{who} fmi3DoStep({t}, {h}): eventHandlingNeeded {event}, terminateSimulation {terminate}, earlyReturn {early}"
            ));
        }
        Ok(())
    }

    fn terminate(&mut self, who: &str) -> Result<(), String> {
        ok3(&format!("{who} fmi3Terminate"), Common3::terminate(&mut self.inst))
    }
}

/// [`run`] on FMI 3.0 editions (or one of each: `plant` and `controller` may be of either
/// edition, [`Edition`]).
pub fn run_editions(plant: &Edition, controller: &Edition, run: &Run<'_>) -> Result<Recording, String> {
    let (pn, cn) = (format!("plant{}", run.instance_suffix), format!("controller{}", run.instance_suffix));
    match (plant, controller) {
        (Edition::Fmi2(p), Edition::Fmi2(c)) => run_sides(Side::new(p, &pn), Side::new(c, &cn), run),
        (Edition::Fmi2(p), Edition::Fmi3(c)) => run_sides(Side::new(p, &pn), Side3::new(c, &cn)?, run),
        (Edition::Fmi3(p), Edition::Fmi2(c)) => run_sides(Side3::new(p, &pn)?, Side::new(c, &cn), run),
        (Edition::Fmi3(p), Edition::Fmi3(c)) => run_sides(Side3::new(p, &pn)?, Side3::new(c, &cn)?, run),
    }
}

/// A packaged FMU of either edition, as its `fmiVersion` says.
pub enum Edition {
    Fmi2(Fmu),
    Fmi3(Fmu3),
}

impl Edition {
    /// Imports `path` with the `fmi` crate's import of its edition.
    pub fn load(path: &std::path::Path) -> Result<Edition, String> {
        let md = fmi::import::peek_descr_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
        if md.fmi_version.starts_with("3.") {
            Ok(Edition::Fmi3(Fmu3::from_path(path)?))
        } else {
            Ok(Edition::Fmi2(Fmu::from_path(path)))
        }
    }
}

/// Runs the closed loop of `plant` and `controller` (the packaged FMI 2.0 FMUs) as `run` says.
pub fn run(plant: &Fmu, controller: &Fmu, run: &Run<'_>) -> Result<Recording, String> {
    let p = Side::new(plant, &format!("plant{}", run.instance_suffix));
    let c = Side::new(controller, &format!("controller{}", run.instance_suffix));
    run_sides(p, c, run)
}

/// The closed loop on two instances of either edition (the one loop of [`run`] and
/// [`run_editions`]).
pub fn run_sides<P: Slave, C: Slave>(mut p: P, mut c: C, run: &Run<'_>) -> Result<Recording, String> {
    let (h, n) = (run.h, run.steps);
    let stop = time_at(0.0, h, n);
    p.enter_initialization(stop, &run.case.plant)?;
    c.enter_initialization(stop, &run.case.controller)?;
    let p2c = expand(PLANT_TO_CONTROLLER);
    let c2p = expand(CONTROLLER_TO_PLANT);
    let (p_out, c_in) = (p.access(&p2c)?, c.access(&p2c)?);
    let (c_out, p_in) = (c.access(&c2p)?, p.access(&c2p)?);
    let mut y = vec![0.0; p2c.len()];
    let mut u = vec![0.0; c2p.len()];

    // Gauss-Seidel: the controller's inputs first, then its command (computed from them).
    let exchange_gs = |p: &mut P, c: &mut C, y: &mut [f64], u: &mut [f64]| -> Result<(), String> {
        p.get(&p_out, y)?;
        c.set(&c_in, y)?;
        c.get(&c_out, u)?;
        p.set(&p_in, u)
    };

    exchange_gs(&mut p, &mut c, &mut y, &mut u)?;
    p.exit_initialization("plant")?;
    c.exit_initialization("controller")?;
    exchange_gs(&mut p, &mut c, &mut y, &mut u)?;

    let mut rec_p = Vec::new();
    let mut rec_c = Vec::new();
    for (k, col) in run.columns.iter().enumerate() {
        match col.split_once('.') {
            Some(("plant", name)) => rec_p.push((k, name.to_owned())),
            Some(("controller", name)) => rec_c.push((k, name.to_owned())),
            _ => return Err(format!("column {col:?}: expected plant.<name> or controller.<name>")),
        }
    }
    let names = |r: &[(usize, String)]| r.iter().map(|x| x.1.clone()).collect::<Vec<_>>();
    let (pv, cv) = (p.access(&names(&rec_p))?, c.access(&names(&rec_c))?);
    let mut rec = Recording { columns: run.columns.to_vec(), times: Vec::new(), rows: Vec::new() };
    let (mut pb, mut cb) = (vec![0.0; rec_p.len()], vec![0.0; rec_c.len()]);
    // A row holds what the master itself sees at t_{i+1}: for Gauss-Seidel the values after the
    // exchange (as closed_loop.py records them), for Jacobi the outputs as read right after the
    // steps, before any input is set (as libcosim's observers and the FMUContainer show them),
    // for the sequential scheme each FMU's outputs right after its own step (the FMUContainer).
    let row_of = |pb: &[f64], cb: &[f64]| {
        let mut row = vec![0.0; run.columns.len()];
        for (j, (k, _)) in rec_p.iter().enumerate() {
            row[*k] = pb[j];
        }
        for (j, (k, _)) in rec_c.iter().enumerate() {
            row[*k] = cb[j];
        }
        row
    };
    p.get(&pv, &mut pb)?;
    c.get(&cv, &mut cb)?;
    rec.times.push(0.0);
    rec.rows.push(row_of(&pb, &cb));
    let every = run.every.max(1);
    for i in 0..n {
        let (t, hh) = (run.grid.at(h, i), run.grid.step(h, i));
        let due = (i + 1) % every == 0 || i + 1 == n;
        match run.scheme {
            Scheme::GaussSeidel => {
                p.do_step("plant", t, hh)?;
                c.do_step("controller", t, hh)?;
                exchange_gs(&mut p, &mut c, &mut y, &mut u)?;
                if due {
                    p.get(&pv, &mut pb)?;
                    c.get(&cv, &mut cb)?;
                }
            }
            Scheme::Jacobi => {
                p.do_step("plant", t, hh)?;
                c.do_step("controller", t, hh)?;
                p.get(&p_out, &mut y)?;
                c.get(&c_out, &mut u)?;
                if due {
                    p.get(&pv, &mut pb)?;
                    c.get(&cv, &mut cb)?;
                }
                c.set(&c_in, &y)?;
                p.set(&p_in, &u)?;
            }
            Scheme::SequentialPlantFirst => {
                p.do_step("plant", t, hh)?;
                p.get(&p_out, &mut y)?;
                if due {
                    p.get(&pv, &mut pb)?;
                }
                c.set(&c_in, &y)?;
                c.do_step("controller", t, hh)?;
                c.get(&c_out, &mut u)?;
                if due {
                    c.get(&cv, &mut cb)?;
                }
                p.set(&p_in, &u)?;
            }
        }
        if due {
            rec.times.push(run.grid.at(h, i + 1));
            rec.rows.push(row_of(&pb, &cb));
        }
    }
    p.terminate("plant")?;
    c.terminate("controller")?;
    Ok(rec)
}
