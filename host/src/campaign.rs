//! The compiled campaign master: one closed-loop run of a campaign (`python -m
//! auvcmg.campaign run --master compiled`) through the packaged FMUs' C ABI, call for call
//! the FMPy master of `python/auvcmg/loop.py` (`_gauss_seidel`), so that its records, and
//! with them the campaign's rows, are bit-identical to that master's
//! (`tests/python/test_campaign.py` proves it on a campaign and on failing runs).
//!
//! The sequence, as FMPy's master makes it (the same values, the same calls, the same
//! order on each instance):
//!
//! 1. `fmi2Instantiate` of both (see below), then per FMU, plant first:
//!    `fmi2SetupExperiment(start 0, stop t_N)`, one `fmi2SetReal` of the Real start values,
//!    then `fmi2SetBoolean`, `fmi2SetInteger` (each only when there are such values),
//!    `fmi2EnterInitializationMode`;
//! 2. [`ClosedLoop::finish_initialization`]: exchange, exit (plant, controller), exchange;
//! 3. record `t_0` (plant Real outputs, controller Real outputs, controller Boolean outputs
//!    as `f64::from` of the `fmi2Boolean`, like Python's `float`), the fine record at `t_0`
//!    (time and the controller's [`Request::record_fine`] variables);
//! 4. for `i` in `0..N`: [`ClosedLoop::step`] from `t_i = i h` (`t_0 + i h`, never
//!    accumulated), the fine record at `t_{i+1}`, and the record every `record_every`
//!    steps and at the end.
//!
//! A call that returns more than fmi2Warning ends the run, as an exception ends FMPy's
//! (FMPy raises above fmi2Warning, [`Accept::OkOrWarning`]): the outcome keeps what was
//! recorded, the function, its status and `t_fail`, the communication point of the step
//! in progress (0 before the first step), and both instances are freed without
//! `fmi2Terminate`; after a complete run both are terminated, then freed.
//! Only the FMUs' instantiation differs: instances are made for both FMUs before either
//! is set up, and a NULL from `fmi2Instantiate` panics (the process exits, the Python side
//! raises) instead of becoming a row.
//!
//! The value references come from the request (the Python side resolves names with FMPy's
//! model description), except the wiring, which is [`crate::wiring`] read from the model
//! descriptions by [`ClosedLoop`].

use std::io::Write;
use std::path::PathBuf;

use crate::closed_loop::{Accept, CallError, ClosedLoop, Side, check};
use crate::raw::{RawFmu, RawInstance};
use crate::sim::time_at;

/// The start values one FMU gets before Initialization Mode, in the order they are set.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Start {
    pub reals: Vec<(u32, f64)>,
    pub booleans: Vec<(u32, bool)>,
    pub integers: Vec<(u32, i32)>,
}

/// One run: where the unzipped FMUs are, the experiment, the start values and what to record.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Request {
    pub plant_dir: PathBuf,
    pub controller_dir: PathBuf,
    /// Communication steps N (the run ends at `t_N = N h`).
    pub steps: usize,
    pub h: f64,
    /// Record every this many steps (and at the end).
    pub record_every: usize,
    pub plant: Start,
    pub controller: Start,
    /// Plant Real outputs of a record.
    pub record_plant: Vec<u32>,
    /// Controller Real outputs of a record.
    pub record_controller: Vec<u32>,
    /// Controller Boolean outputs of a record.
    pub record_controller_boolean: Vec<u32>,
    /// Controller Real variables of the fine record, made at every communication point.
    pub record_fine: Vec<u32>,
}

/// The call that ended a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// The `fmi2` function, as FMPy names it in its exception (`fmi2DoStep`).
    pub function: &'static str,
    pub status: u32,
    /// The communication point of the step in progress (0 before the first step).
    pub t: f64,
    /// The call's context and the FMU's log.
    pub message: String,
}

/// What a run recorded, row-major: `rows` has `cols = 1 + plant + controller + boolean`
/// values per record (time first), `fine` has `fine_cols = 1 + fine` per communication
/// point.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    pub cols: usize,
    pub rows: Vec<f64>,
    pub fine_cols: usize,
    pub fine: Vec<f64>,
    pub failure: Option<Failure>,
}

/// Runs `req` on the two loaded FMUs (module doc).
pub fn run(plant: &Side, controller: &Side, req: &Request) -> Outcome {
    let cols = 1 + req.record_plant.len() + req.record_controller.len() + req.record_controller_boolean.len();
    let fine_cols = 1 + req.record_fine.len();
    let records = req.steps / req.record_every.max(1) + 2;
    let mut out = Outcome {
        cols,
        rows: Vec::with_capacity(records * cols),
        fine_cols,
        fine: Vec::with_capacity((req.steps + 1) * fine_cols),
        failure: None,
    };
    let mut cl = ClosedLoop::instantiate(plant, controller, "campaign", false);
    cl.accept = Accept::OkOrWarning;
    let mut t_fail = 0.0;
    match drive(&mut cl, req, &mut out, &mut t_fail) {
        Ok(()) => {
            if let Err(e) = cl.terminate() {
                out.failure = Some(failure(e, t_fail));
            }
        }
        Err(e) => {
            out.failure = Some(failure(e, t_fail));
            // Dropping the loop frees both instances without fmi2Terminate (FMPy's master
            // does not terminate after a failed call either).
        }
    }
    out
}

fn failure(e: CallError, t: f64) -> Failure {
    Failure { function: e.function, status: e.status, t, message: e.message }
}

/// Steps 1-4 of the module doc; `t_fail` follows the step in progress.
fn drive(cl: &mut ClosedLoop<'_>, req: &Request, out: &mut Outcome, t_fail: &mut f64) -> Result<(), CallError> {
    let stop = time_at(0.0, req.h, req.steps);
    for (inst, start) in [(&cl.plant, &req.plant), (&cl.controller, &req.controller)] {
        set_up(cl.accept, inst, start, stop)?;
    }
    cl.finish_initialization()?;
    record(cl, req, 0.0, out)?;
    record_fine(cl, req, 0.0, out)?;
    let every = req.record_every.max(1);
    for i in 0..req.steps {
        *t_fail = time_at(0.0, req.h, i);
        cl.step(i, req.h)?;
        let t = time_at(0.0, req.h, i + 1);
        record_fine(cl, req, t, out)?;
        if (i + 1) % every == 0 || i + 1 == req.steps {
            record(cl, req, t, out)?;
        }
    }
    Ok(())
}

/// `Err` unless `accept` passes `st`; `function` names the call.
fn call(st: u32, accept: Accept, function: &'static str, inst: &RawInstance<'_>) -> Result<(), CallError> {
    check(st, accept, function, || format!("{} {function}", inst.fmu.model_identifier), inst)
}

/// `fmi2SetupExperiment`, the start values, `fmi2EnterInitializationMode` of one FMU.
fn set_up(accept: Accept, inst: &RawInstance<'_>, start: &Start, stop: f64) -> Result<(), CallError> {
    call(inst.setup(None, 0.0, Some(stop)), accept, "fmi2SetupExperiment", inst)?;
    if !start.reals.is_empty() {
        let (vrs, values): (Vec<u32>, Vec<f64>) = start.reals.iter().copied().unzip();
        call(inst.set_real(&vrs, &values), accept, "fmi2SetReal", inst)?;
    }
    if !start.booleans.is_empty() {
        let (vrs, values): (Vec<u32>, Vec<i32>) = start.booleans.iter().map(|&(r, b)| (r, i32::from(b))).unzip();
        call(inst.set_boolean(&vrs, &values), accept, "fmi2SetBoolean", inst)?;
    }
    if !start.integers.is_empty() {
        let (vrs, values): (Vec<u32>, Vec<i32>) = start.integers.iter().copied().unzip();
        call(inst.set_integer(&vrs, &values), accept, "fmi2SetInteger", inst)?;
    }
    call(inst.enter_init(), accept, "fmi2EnterInitializationMode", inst)
}

/// One `fmi2GetReal` of `vrs` appended to `buf` in place (no allocation per call); on a
/// failure `buf` is left as it was.
fn append_reals(inst: &RawInstance<'_>, vrs: &[u32], acc: Accept, buf: &mut Vec<f64>) -> Result<(), CallError> {
    let n = buf.len();
    buf.resize(n + vrs.len(), 0.0);
    let st = inst.get_real_into(vrs, &mut buf[n..]);
    call(st, acc, "fmi2GetReal", inst).inspect_err(|_| buf.truncate(n))
}

/// One record at `t`: both FMUs' Real outputs and the controller's Boolean outputs; nothing
/// is kept of a record whose read fails (FMPy's master appends no row then).
fn record(cl: &ClosedLoop<'_>, req: &Request, t: f64, out: &mut Outcome) -> Result<(), CallError> {
    let (p, c, acc) = (&cl.plant, &cl.controller, cl.accept);
    let n = out.rows.len();
    out.rows.push(t);
    let read = append_reals(p, &req.record_plant, acc, &mut out.rows)
        .and_then(|()| append_reals(c, &req.record_controller, acc, &mut out.rows))
        .and_then(|()| {
            if req.record_controller_boolean.is_empty() {
                return Ok(());
            }
            let (st, v) = c.get_boolean(&req.record_controller_boolean);
            call(st, acc, "fmi2GetBoolean", c)?;
            out.rows.extend(v.into_iter().map(f64::from));
            Ok(())
        });
    read.inspect_err(|_| out.rows.truncate(n))
}

/// The fine record at `t` (at every communication point: no allocation).
fn record_fine(cl: &ClosedLoop<'_>, req: &Request, t: f64, out: &mut Outcome) -> Result<(), CallError> {
    let n = out.fine.len();
    out.fine.push(t);
    append_reals(&cl.controller, &req.record_fine, cl.accept, &mut out.fine).inspect_err(|_| out.fine.truncate(n))
}

/// Loads both unzipped FMUs of a request.
pub fn load(req: &Request) -> Result<(Side, Side), String> {
    let side = |dir: &std::path::Path| RawFmu::load_unzipped(dir).map(|(fmu, md)| Side { fmu, md });
    Ok((side(&req.plant_dir)?, side(&req.controller_dir)?))
}

// ---------------------------------------------------------------------------------------
// The request and the outcome as bytes (the `campaign-master` binary's stdin and stdout)
// ---------------------------------------------------------------------------------------

impl Request {
    /// Parses the text form: one `key values...` line each, floats as the 16 hex digits of
    /// their bits, so nothing is rounded on the way:
    ///
    /// ```text
    /// plant_dir <path to the end of the line>
    /// controller_dir <path>
    /// steps <N>
    /// h <bits>
    /// record_every <k>
    /// plant.real <vr>:<bits> ...        (and controller.real)
    /// plant.boolean <vr>:<0|1> ...      (and controller.boolean)
    /// plant.integer <vr>:<i32> ...      (and controller.integer)
    /// record.plant <vr> ...
    /// record.controller <vr> ...
    /// record.controller_boolean <vr> ...
    /// record.fine <vr> ...
    /// ```
    pub fn parse(text: &str) -> Result<Request, String> {
        let mut r = Request { record_every: 1, ..Request::default() };
        let (mut have_steps, mut have_h) = (false, false);
        for (n, line) in text.lines().enumerate() {
            let line = line.trim_end_matches('\r');
            if line.trim().is_empty() {
                continue;
            }
            let (key, rest) = line.split_once(' ').unwrap_or((line, ""));
            let err = |what: &str| format!("request line {}: {key}: {what}", n + 1);
            let words = || rest.split_whitespace();
            match key {
                "plant_dir" => r.plant_dir = PathBuf::from(rest),
                "controller_dir" => r.controller_dir = PathBuf::from(rest),
                "steps" => {
                    r.steps = rest.trim().parse().map_err(|e| err(&format!("{e}")))?;
                    have_steps = true;
                }
                "h" => {
                    r.h = bits(rest.trim()).map_err(|e| err(&e))?;
                    have_h = true;
                }
                "record_every" => r.record_every = rest.trim().parse().map_err(|e| err(&format!("{e}")))?,
                "plant.real" | "controller.real" => {
                    let s = if key.starts_with("plant") { &mut r.plant } else { &mut r.controller };
                    for w in words() {
                        let (vr, v) = pair(w).map_err(|e| err(&e))?;
                        s.reals.push((vr, bits(v).map_err(|e| err(&e))?));
                    }
                }
                "plant.boolean" | "controller.boolean" => {
                    let s = if key.starts_with("plant") { &mut r.plant } else { &mut r.controller };
                    for w in words() {
                        let (vr, v) = pair(w).map_err(|e| err(&e))?;
                        let b = match v {
                            "0" => false,
                            "1" => true,
                            _ => return Err(err(&format!("{v} is not 0 or 1"))),
                        };
                        s.booleans.push((vr, b));
                    }
                }
                "plant.integer" | "controller.integer" => {
                    let s = if key.starts_with("plant") { &mut r.plant } else { &mut r.controller };
                    for w in words() {
                        let (vr, v) = pair(w).map_err(|e| err(&e))?;
                        s.integers.push((vr, v.parse().map_err(|e| err(&format!("{v}: {e}")))?));
                    }
                }
                "record.plant" | "record.controller" | "record.controller_boolean" | "record.fine" => {
                    let list = match key {
                        "record.plant" => &mut r.record_plant,
                        "record.controller" => &mut r.record_controller,
                        "record.controller_boolean" => &mut r.record_controller_boolean,
                        _ => &mut r.record_fine,
                    };
                    for w in words() {
                        list.push(w.parse().map_err(|e| err(&format!("{w}: {e}")))?);
                    }
                }
                _ => return Err(err("unknown key")),
            }
        }
        if r.plant_dir.as_os_str().is_empty() || r.controller_dir.as_os_str().is_empty() {
            return Err("request: plant_dir and controller_dir are required".into());
        }
        if !(have_steps && have_h && r.h > 0.0 && r.h.is_finite()) {
            return Err("request: steps and a positive finite h are required".into());
        }
        if r.record_every == 0 {
            return Err("request: record_every must be at least 1".into());
        }
        Ok(r)
    }
}

fn bits(s: &str) -> Result<f64, String> {
    if s.len() != 16 {
        return Err(format!("{s} is not 16 hex digits"));
    }
    u64::from_str_radix(s, 16).map(f64::from_bits).map_err(|e| format!("{s}: {e}"))
}

fn pair(w: &str) -> Result<(u32, &str), String> {
    let (vr, v) = w.split_once(':').ok_or_else(|| format!("{w} is not <vr>:<value>"))?;
    Ok((vr.parse().map_err(|e| format!("{vr}: {e}"))?, v))
}

impl Outcome {
    /// Writes the outcome: one header line
    ///
    /// ```text
    /// outcome rows <n> cols <c> fine_rows <m> fine_cols <f> failure <function|-> status <s|-> t_fail <bits|->
    /// ```
    ///
    /// then the `n c` values of the records and the `m f` values of the fine record, each
    /// as 8 little-endian bytes, row by row.
    pub fn write_to(&self, w: &mut impl Write) -> std::io::Result<()> {
        let (f, s, t) = match &self.failure {
            Some(x) => (x.function.to_string(), x.status.to_string(), format!("{:016x}", x.t.to_bits())),
            None => ("-".into(), "-".into(), "-".into()),
        };
        writeln!(
            w,
            "outcome rows {} cols {} fine_rows {} fine_cols {} failure {f} status {s} t_fail {t}",
            self.rows.len() / self.cols,
            self.cols,
            self.fine.len() / self.fine_cols,
            self.fine_cols
        )?;
        let mut buf = Vec::with_capacity(8 * (self.rows.len() + self.fine.len()));
        for x in self.rows.iter().chain(&self.fine) {
            buf.extend_from_slice(&x.to_le_bytes());
        }
        w.write_all(&buf)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_request_round_trips_its_bits() {
        let h = 0.001_f64;
        let text = format!(
            "plant_dir /a b/p\ncontroller_dir c\nsteps 10\nh {:016x}\nrecord_every 3\nplant.real 5:{:016x} 7:{:016x}\n\
             controller.boolean 9:1 10:0\ncontroller.integer 4:-3\nrecord.plant 1 2\nrecord.fine 8\n",
            h.to_bits(),
            (-0.0_f64).to_bits(),
            f64::MIN_POSITIVE.to_bits() - 1,
        );
        let r = Request::parse(&text).unwrap();
        assert_eq!(r.plant_dir, PathBuf::from("/a b/p"));
        assert_eq!((r.steps, r.h.to_bits(), r.record_every), (10, h.to_bits(), 3));
        assert_eq!(r.plant.reals[0].1.to_bits(), (-0.0_f64).to_bits());
        assert_eq!(r.plant.reals[1].1.to_bits(), f64::MIN_POSITIVE.to_bits() - 1);
        assert_eq!(r.controller.booleans, vec![(9, true), (10, false)]);
        assert_eq!(r.controller.integers, vec![(4, -3)]);
        assert_eq!((r.record_plant.clone(), r.record_fine.clone()), (vec![1, 2], vec![8]));
    }

    #[test]
    fn a_bad_request_names_its_line() {
        for (text, says) in [
            ("plant_dir p\ncontroller_dir c\nsteps 1\nh 3f50624dd2f1a9fc\nbogus 1\n", "line 5: bogus"),
            ("plant_dir p\ncontroller_dir c\nsteps 1\nh 0.001\n", "line 4: h"),
            ("plant_dir p\ncontroller_dir c\nsteps 1\n", "positive finite h"),
            ("plant_dir p\ncontroller_dir c\nsteps 1\nh 3f50624dd2f1a9fc\ncontroller.boolean 1:2\n", "not 0 or 1"),
            ("controller_dir c\nsteps 1\nh 3f50624dd2f1a9fc\n", "plant_dir"),
        ] {
            let e = Request::parse(text).unwrap_err();
            assert!(e.contains(says), "{e}");
        }
    }

    #[test]
    fn the_outcome_header_counts_rows() {
        let o = Outcome {
            cols: 2,
            rows: vec![0.0, 1.0, 0.5, 2.0],
            fine_cols: 1,
            fine: vec![0.0, 0.5, 1.0],
            failure: Some(Failure { function: "fmi2DoStep", status: 3, t: 0.5, message: String::new() }),
        };
        let mut w = Vec::new();
        o.write_to(&mut w).unwrap();
        let nl = w.iter().position(|&b| b == b'\n').unwrap();
        assert_eq!(
            std::str::from_utf8(&w[..nl]).unwrap(),
            "outcome rows 2 cols 2 fine_rows 3 fine_cols 1 failure fmi2DoStep status 3 t_fail 3fe0000000000000"
        );
        assert_eq!(w.len() - nl - 1, 8 * 7);
        assert_eq!(&w[w.len() - 8..], &1.0_f64.to_le_bytes());
    }
}
