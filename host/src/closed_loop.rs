//! The closed loop of the two packaged FMUs through their C ABI ([`crate::raw`]), the one
//! C-ABI closed loop of this crate: the Gauss-Seidel master of `python/auvcmg/loop.py`. At
//! each communication point `t_i = i h` both FMUs step from `t_i` to `t_i + h`, then the
//! controller reads the plant's `q`, `nu1`, `nu2`, `delta` and the plant reads the
//! controller's `delta_dot_cmd`; initial values are exchanged in Initialization Mode and
//! after it.
//!
//! [`ClosedLoop`] is the loop itself, without allocation per step (the benchmarks time it;
//! a failed call is an `Err` with the FMU's log). [`run_with`] drives it for the tests and
//! tools: parameters, hooks at every communication point, recording, termination. Used by
//! the `closed_loop_c_abi` binary (valgrind), `profile-loop`, the benches, and the
//! concurrency, platform and fault tests.

use crate::md::{ModelDescription, Type};
use crate::raw::{OK, RawFmu, RawInstance, status_name};
use crate::sim::time_at;
use crate::wiring::{CTRL_TO_PLANT, PLANT_TO_CTRL};
pub use crate::wiring::{controller_to_plant, plant_to_controller};

/// One FMU with its model description.
pub struct Side {
    pub fmu: RawFmu,
    pub md: ModelDescription,
}

impl Side {
    /// Loads a packaged FMU; panics with the reason if it cannot.
    pub fn load(path: &std::path::Path) -> Side {
        Self::try_load(path).unwrap_or_else(|e| panic!("{e}"))
    }

    /// [`Side::load`], the reason returned.
    pub fn try_load(path: &std::path::Path) -> Result<Side, String> {
        let (fmu, md) = RawFmu::load_with_description(path)?;
        Ok(Side { fmu, md })
    }

    pub fn plant() -> Side {
        Side::load(&crate::paths::plant_fmu())
    }

    pub fn controller() -> Side {
        Side::load(&crate::paths::controller_fmu())
    }

    /// `<dir>/AuvCmgPlant.fmu` and `<dir>/FtcesoSmcController.fmu` (the real FMUs, or the
    /// benchmarks' do-nothing FMUs of the same interface).
    pub fn pair_in(dir: &std::path::Path) -> Result<(Side, Side), String> {
        Ok((
            Side::try_load(&dir.join(format!("{}.fmu", crate::paths::PLANT_ID)))?,
            Side::try_load(&dir.join(format!("{}.fmu", crate::paths::CONTROLLER_ID)))?,
        ))
    }
}

/// A closed-loop run: `steps` steps of `h` from 0, with parameters set before
/// Initialization Mode.
#[derive(Clone, Debug)]
pub struct LoopSpec {
    pub steps: usize,
    pub h: f64,
    pub plant_params: Vec<(u32, f64)>,
    pub controller_params: Vec<(u32, f64)>,
    /// Record the outputs every this many steps (and at t0 and at the end).
    pub record_every: usize,
}

/// The recorded outputs (plant Real outputs, controller Real outputs, controller Boolean
/// outputs as 0/1) as bits, per recorded communication point.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LoopResult {
    pub times: Vec<u64>,
    pub rows: Vec<Vec<u64>>,
}

impl LoopResult {
    /// A compact fingerprint of all recorded bits (FNV-1a), for printing.
    pub fn fingerprint(&self) -> u64 {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for x in self.times.iter().chain(self.rows.iter().flatten()) {
            for b in x.to_le_bytes() {
                h ^= u64::from(b);
                h = h.wrapping_mul(0x0000_0100_0000_01b3);
            }
        }
        h
    }
}

/// A failed call of a closed loop: the `fmi2` function, its status and a message with the
/// call's context and the FMU's log (what `Display` shows). `?` turns it into that message.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CallError {
    /// The `fmi2` function that failed, as the standard names it (`fmi2DoStep`).
    pub function: &'static str,
    pub status: u32,
    pub message: String,
}

impl std::fmt::Display for CallError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl From<CallError> for String {
    fn from(e: CallError) -> String {
        e.message
    }
}

/// Which statuses a closed loop goes on after.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Accept {
    /// fmi2OK only (the tests and benches: a warning is a finding).
    Ok,
    /// fmi2OK and fmi2Warning, as FMPy's master does (it raises above fmi2Warning).
    OkOrWarning,
}

impl Accept {
    /// Whether the loop goes on after `st`.
    #[inline]
    pub fn passes(self, st: u32) -> bool {
        st == OK || (self == Accept::OkOrWarning && st == crate::raw::WARNING)
    }
}

/// `Ok` when `accept` passes the status, else the call (`function`, with the context
/// `what`, formatted only then), the status and the log.
#[inline]
pub(crate) fn check(
    st: u32,
    accept: Accept,
    function: &'static str,
    what: impl FnOnce() -> String,
    inst: &RawInstance<'_>,
) -> Result<(), CallError> {
    if accept.passes(st) {
        Ok(())
    } else {
        let message = format!("{} returned {}; log: {:#?}", what(), status_name(st), inst.take_log());
        Err(CallError { function, status: st, message })
    }
}

/// [`check`] for fmi2OK only, the message as a `String`.
#[inline]
fn ok(st: u32, function: &'static str, what: impl FnOnce() -> String, inst: &RawInstance<'_>) -> Result<(), String> {
    check(st, Accept::Ok, function, what, inst).map_err(String::from)
}

/// Where a [`run_with`] hook is called.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum At {
    /// Both instances set up (`fmi2SetupExperiment`, the spec's parameters), before
    /// `fmi2EnterInitializationMode`.
    Setup,
    /// Communication point `i` (`t_i = i h`, `0..=steps`): after the exchange at `t_i`,
    /// before both step from `t_i` (at `i = steps`, after the last exchange).
    Point(usize),
}

/// What a [`run_with`] hook gets: the two live instances and their sides.
pub struct Hook<'a, 'b> {
    pub at: At,
    pub plant: &'a RawInstance<'b>,
    pub controller: &'a RawInstance<'b>,
    pub plant_side: &'a Side,
    pub controller_side: &'a Side,
}

impl Hook<'_, '_> {
    /// Sets the plant variable `name` (looked up in the packaged model description) to
    /// `value`: `fmi2SetReal`, or `fmi2SetBoolean` (`value != 0`) for a Boolean.
    pub fn set_plant(&self, name: &str, value: f64) -> Result<(), String> {
        set_by_name(self.plant_side, self.plant, name, value)
    }

    /// Reads the plant's Real variables `names` with one `fmi2GetReal`.
    pub fn get_plant(&self, names: &[String]) -> Result<Vec<f64>, String> {
        get_by_name(self.plant_side, self.plant, names)
    }

    /// Reads the controller's Real variables `names` with one `fmi2GetReal`.
    pub fn get_controller(&self, names: &[String]) -> Result<Vec<f64>, String> {
        get_by_name(self.controller_side, self.controller, names)
    }
}

/// `fmi2SetReal` or `fmi2SetBoolean` of the variable `name` of `side` on `inst`.
pub fn set_by_name(side: &Side, inst: &RawInstance<'_>, name: &str, value: f64) -> Result<(), String> {
    let var = side.md.var(name);
    let st = match var.ty {
        Type::Real => inst.set_real(&[var.vr], &[value]),
        Type::Boolean => inst.set_boolean(&[var.vr], &[i32::from(value != 0.0)]),
        other => return Err(format!("{name} is a {other:?}, not a Real or Boolean")),
    };
    let function = if var.ty == Type::Real { "fmi2SetReal" } else { "fmi2SetBoolean" };
    ok(st, function, || format!("{function}({name} = {value})"), inst)
}

fn get_by_name(side: &Side, inst: &RawInstance<'_>, names: &[String]) -> Result<Vec<f64>, String> {
    let vrs: Vec<u32> = names.iter().map(|n| side.md.vr(n)).collect();
    let (st, v) = inst.get_real(&vrs);
    ok(st, "fmi2GetReal", || "fmi2GetReal".into(), inst)?;
    Ok(v)
}

/// The two live instances of a closed loop, the value references of the wiring and the
/// last exchanged values.
pub struct ClosedLoop<'a> {
    pub plant: RawInstance<'a>,
    pub controller: RawInstance<'a>,
    pub plant_side: &'a Side,
    pub controller_side: &'a Side,
    /// The statuses the loop goes on after (fmi2OK only unless changed).
    pub accept: Accept,
    p_out: [u32; 14],
    c_in: [u32; 14],
    c_out: [u32; 4],
    p_in: [u32; 4],
    meas: [f64; 14],
    cmd: [f64; 4],
}

impl<'a> ClosedLoop<'a> {
    /// Instantiates both FMUs as `<tag>.plant` and `<tag>.controller`: with the recording
    /// logger (logging off), or with no callbacks at all when `quiet` (what the benchmarks
    /// measure).
    pub fn instantiate(plant: &'a Side, controller: &'a Side, tag: &str, quiet: bool) -> Self {
        let inst = |side: &'a Side, what: &str| {
            let name = format!("{tag}.{what}");
            if quiet { side.fmu.instantiate_quiet(&name) } else { side.fmu.instantiate(&name, false) }
        };
        ClosedLoop {
            plant: inst(plant, "plant"),
            controller: inst(controller, "controller"),
            plant_side: plant,
            controller_side: controller,
            accept: Accept::Ok,
            p_out: PLANT_TO_CTRL.map(|n| plant.md.vr(n)),
            c_in: PLANT_TO_CTRL.map(|n| controller.md.vr(n)),
            c_out: CTRL_TO_PLANT.map(|n| controller.md.vr(n)),
            p_in: CTRL_TO_PLANT.map(|n| plant.md.vr(n)),
            meas: [0.0; 14],
            cmd: [0.0; 4],
        }
    }

    /// The Case 1 loop of both FMUs' start values, set up to stop at `stop` and
    /// initialized, without callbacks; panics on any failure (for the benchmarks).
    pub fn case1(plant: &'a Side, controller: &'a Side, stop: f64) -> Self {
        let mut cl = Self::instantiate(plant, controller, "case1", true);
        cl.setup(stop, &[], &[]).and_then(|()| cl.initialize()).unwrap_or_else(|e| panic!("{e}"));
        cl
    }

    /// [`check`] with this loop's [`Accept`].
    #[inline]
    fn check(
        &self,
        st: u32,
        function: &'static str,
        what: impl FnOnce() -> String,
        inst: &RawInstance<'_>,
    ) -> Result<(), CallError> {
        check(st, self.accept, function, what, inst)
    }

    /// `fmi2SetupExperiment` (start 0, `stop`) of both, then the parameters `(vr, value)`.
    pub fn setup(
        &self,
        stop: f64,
        plant_params: &[(u32, f64)],
        controller_params: &[(u32, f64)],
    ) -> Result<(), CallError> {
        for (inst, params, what) in
            [(&self.plant, plant_params, "plant"), (&self.controller, controller_params, "controller")]
        {
            self.check(
                inst.setup(None, 0.0, Some(stop)),
                "fmi2SetupExperiment",
                || format!("{what} fmi2SetupExperiment"),
                inst,
            )?;
            for &(vr, v) in params {
                self.check(
                    inst.set_real(&[vr], &[v]),
                    "fmi2SetReal",
                    || format!("{what} fmi2SetReal(vr {vr} = {v})"),
                    inst,
                )?;
            }
        }
        Ok(())
    }

    /// Enters Initialization Mode (both), then [`ClosedLoop::finish_initialization`].
    pub fn initialize(&mut self) -> Result<(), CallError> {
        for (inst, what) in [(&self.plant, "plant"), (&self.controller, "controller")] {
            self.check(
                inst.enter_init(),
                "fmi2EnterInitializationMode",
                || format!("{what} fmi2EnterInitializationMode"),
                inst,
            )?;
        }
        self.finish_initialization()
    }

    /// With both in Initialization Mode: exchanges, exits it (plant, then controller) and
    /// exchanges again.
    pub fn finish_initialization(&mut self) -> Result<(), CallError> {
        self.exchange_at(When::InInitialization)?;
        let exit = "fmi2ExitInitializationMode";
        self.check(self.plant.exit_init(), exit, || format!("plant {exit}"), &self.plant)?;
        self.check(self.controller.exit_init(), exit, || format!("controller {exit}"), &self.controller)?;
        self.exchange_at(When::AfterInitialization)
    }

    /// The value exchange: 36 values through 4 calls.
    #[inline]
    pub fn exchange(&mut self) -> Result<(), CallError> {
        self.exchange_at(When::Asked)
    }

    /// The exchange; `when` names it in an error.
    #[inline]
    fn exchange_at(&mut self, when: When) -> Result<(), CallError> {
        let at = || match when {
            When::InInitialization => "in Initialization Mode".to_string(),
            When::AfterInitialization => "after initialization".to_string(),
            When::AfterStep(t) => format!("after the step from {t}"),
            When::Asked => "(ClosedLoop::exchange)".to_string(),
        };
        let (p, c, acc) = (&self.plant, &self.controller, self.accept);
        let (get, set) = ("fmi2GetReal", "fmi2SetReal");
        check(p.get_real_into(&self.p_out, &mut self.meas), acc, get, || format!("plant {get} {}", at()), p)?;
        check(c.set_real(&self.c_in, &self.meas), acc, set, || format!("controller {set} {}", at()), c)?;
        check(c.get_real_into(&self.c_out, &mut self.cmd), acc, get, || format!("controller {get} {}", at()), c)?;
        check(p.set_real(&self.p_in, &self.cmd), acc, set, || format!("plant {set} {}", at()), p)
    }

    /// Communication step `i` (from `t_i = i h` to `t_i + h`): step both, plant first, then
    /// exchange.
    #[inline]
    pub fn step(&mut self, i: usize, h: f64) -> Result<(), CallError> {
        let t = time_at(0.0, h, i);
        let f = "fmi2DoStep";
        self.check(self.plant.do_step(t, h), f, || format!("plant {f}({t})"), &self.plant)?;
        self.check(self.controller.do_step(t, h), f, || format!("controller {f}({t})"), &self.controller)?;
        self.exchange_at(When::AfterStep(t))
    }

    /// Runs steps `0..n` and returns the last measurement; panics on a failed call.
    pub fn run(&mut self, n: usize, h: f64) -> [f64; 14] {
        for i in 0..n {
            self.step(i, h).unwrap_or_else(|e| panic!("{e}"));
        }
        self.meas
    }

    /// The plant outputs the controller read last (`q`, `nu1`, `nu2`, `delta`).
    pub fn measurement(&self) -> [f64; 14] {
        self.meas
    }

    /// `fmi2Terminate` and `fmi2FreeInstance` of both.
    pub fn terminate(self) -> Result<(), CallError> {
        let f = "fmi2Terminate";
        self.check(self.plant.terminate(), f, || format!("plant {f}"), &self.plant)?;
        self.check(self.controller.terminate(), f, || format!("controller {f}"), &self.controller)?;
        self.plant.free();
        self.controller.free();
        Ok(())
    }
}

/// Where an exchange happens, for its error message.
#[derive(Clone, Copy)]
enum When {
    InInitialization,
    AfterInitialization,
    /// After both stepped from this time.
    AfterStep(f64),
    /// A call of [`ClosedLoop::exchange`].
    Asked,
}

/// Runs one closed loop on fresh instances named `<tag>.plant` and `<tag>.controller`.
pub fn run(plant: &Side, controller: &Side, spec: &LoopSpec, tag: &str) -> Result<LoopResult, String> {
    run_with(plant, controller, spec, tag, &mut |_| Ok(()))
}

/// [`run`] with `hook` called at [`At::Setup`] and at every communication point
/// ([`At::Point`]): there a master sets tunable parameters (a fault switched on mid-run)
/// or reads values, through the same C ABI.
pub fn run_with(
    plant: &Side,
    controller: &Side,
    spec: &LoopSpec,
    tag: &str,
    hook: &mut dyn FnMut(&Hook<'_, '_>) -> Result<(), String>,
) -> Result<LoopResult, String> {
    let mut cl = ClosedLoop::instantiate(plant, controller, tag, false);
    let p_rec = plant.md.real_outputs();
    let c_rec = controller.md.real_outputs();
    let c_brec = controller.md.boolean_outputs();
    cl.setup(time_at(0.0, spec.h, spec.steps), &spec.plant_params, &spec.controller_params)?;
    let call = |at: At, cl: &ClosedLoop<'_>, hook: &mut dyn FnMut(&Hook<'_, '_>) -> Result<(), String>| {
        hook(&Hook { at, plant: &cl.plant, controller: &cl.controller, plant_side: plant, controller_side: controller })
    };
    call(At::Setup, &cl, hook)?;
    cl.initialize()?;

    let mut result = LoopResult { times: Vec::new(), rows: Vec::new() };
    let record = |t: f64, cl: &ClosedLoop<'_>, result: &mut LoopResult| -> Result<(), String> {
        let (p, c) = (&cl.plant, &cl.controller);
        let (s1, a) = p.get_real(&p_rec);
        ok(s1, "fmi2GetReal", || "plant fmi2GetReal (record)".into(), p)?;
        let (s2, b) = c.get_real(&c_rec);
        ok(s2, "fmi2GetReal", || "controller fmi2GetReal (record)".into(), c)?;
        let (s3, bools) = c.get_boolean(&c_brec);
        ok(s3, "fmi2GetBoolean", || "controller fmi2GetBoolean (record)".into(), c)?;
        let mut row: Vec<u64> = a.iter().chain(&b).map(|x| x.to_bits()).collect();
        row.extend(bools.iter().map(|&x| u64::from(x != 0)));
        result.times.push(t.to_bits());
        result.rows.push(row);
        Ok(())
    };
    call(At::Point(0), &cl, hook)?;
    record(0.0, &cl, &mut result)?;
    let every = spec.record_every.max(1);
    for i in 0..spec.steps {
        if i > 0 {
            call(At::Point(i), &cl, hook)?;
        }
        cl.step(i, spec.h)?;
        if (i + 1) % every == 0 || i + 1 == spec.steps {
            record(time_at(0.0, spec.h, i + 1), &cl, &mut result)?;
        }
    }
    call(At::Point(spec.steps), &cl, hook)?;
    cl.terminate()?;
    Ok(result)
}
