//! The FMI 3.0 C ABI of both models, called through their `fmi3_exports` (the functions the
//! packaged libraries export unmangled), against their FMI 2.0 ABI in the same process:
//!
//! - the Case 1 closed loop through FMI 3.0 (arrays: one `fmi3GetFloat64` of `q`, `nu1`,
//!   `nu2`, `delta`, one `fmi3SetFloat64` of `delta_dot_cmd`) is bit-identical to the same
//!   loop through FMI 2.0 (scalars), at every communication point;
//! - misuse is refused with `fmi3Error` and a log record naming the function and the
//!   reason: a wrong token, `eventModeUsed`, an element's value reference, a wrong
//!   `nValues`, a type mismatch, a non-finite value, an FMI 2.0 function on an FMI 3.0
//!   instance, NULL arrays, the functions of undeclared capabilities;
//! - FMU states round-trip through serialization and restore the run bit for bit;
//! - `fmi3GetDirectionalDerivative` of arrays equals `fmi2GetDirectionalDerivative` of their
//!   elements, and the variable dependencies agree with the FMI 2.0 table.

#![allow(unsafe_code)]

use std::ffi::{CStr, CString, c_char, c_void};
use std::sync::Mutex;

use auv_cmg_plant::{Plant, fmi2_exports as p2, fmi3_exports as p3};
use fmu_runtime::ffi::*;
use fmu_runtime::vars::variables3;
use fmu_runtime::{Model, xml, xml3};
use ftceso_smc_controller::{Controller, fmi2_exports as c2, fmi3_exports as c3};

const H: f64 = 0.001;
const OK: u32 = 0;
const ERROR: u32 = 3;

/// One misuse call on a live instance, returning its status.
type Call = Box<dyn Fn(*mut c_void) -> u32>;

/// Log records of one instance: (status, category, message).
type Log = Mutex<Vec<(u32, String, String)>>;

unsafe extern "C" fn log3(env: *mut c_void, status: u32, category: *const c_char, message: *const c_char) {
    // SAFETY: `env` is the `Log` this test passed; both strings are the FMU's valid C strings.
    unsafe {
        let log = &*env.cast::<Log>();
        let cat = CStr::from_ptr(category).to_string_lossy().into_owned();
        let msg = CStr::from_ptr(message).to_string_lossy().into_owned();
        log.lock().unwrap().push((status, cat, msg));
    }
}

fn vr3<M: Model>(name: &str) -> u32 {
    variables3(M::variables()).iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no FMI 3 variable {name}")).vr
}

fn vr2<M: Model>(name: &str) -> u32 {
    M::variables().iter().position(|v| v.name == name).unwrap_or_else(|| panic!("no variable {name}")) as u32
}

struct Inst3 {
    c: *mut c_void,
    log: Box<Log>,
}

impl Inst3 {
    fn last(&self) -> String {
        self.log.lock().unwrap().last().map(|r| r.2.clone()).unwrap_or_default()
    }
}

fn cs3(
    inst: unsafe extern "C" fn(
        fmi3String,
        fmi3String,
        fmi3String,
        bool,
        bool,
        bool,
        bool,
        *const u32,
        usize,
        *mut c_void,
        fmi3LogMessageCallback,
        fmi3IntermediateUpdateCallback,
    ) -> *mut c_void,
    name: &str,
    token: &str,
    event_mode_used: bool,
) -> Inst3 {
    let log: Box<Log> = Box::default();
    let name = CString::new(name).unwrap();
    let token = CString::new(token).unwrap();
    let env = (&*log as *const Log).cast_mut().cast::<c_void>();
    // SAFETY: valid C strings, a logger that outlives the instance (the Box is kept beside it).
    let c = unsafe {
        inst(
            name.as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            false,
            false,
            event_mode_used,
            false,
            std::ptr::null(),
            0,
            env,
            Some(log3),
            None,
        )
    };
    Inst3 { c, log }
}

fn plant3() -> Inst3 {
    cs3(p3::fmi3InstantiateCoSimulation, "plant3", &xml3::instantiation_token::<Plant>(), false)
}

fn controller3() -> Inst3 {
    cs3(c3::fmi3InstantiateCoSimulation, "controller3", &xml3::instantiation_token::<Controller>(), false)
}

/// The FMI 3.0 Case 1 loop: the measurement the controller read after every exchange.
fn loop3(steps: usize) -> Vec<[f64; 14]> {
    let (p, c) = (plant3(), controller3());
    assert!(!p.c.is_null() && !c.c.is_null(), "{} / {}", p.last(), c.last());
    let meas_p = ["q", "nu1", "nu2", "delta"].map(vr3::<Plant>);
    let meas_c = ["q", "nu1", "nu2", "delta"].map(vr3::<Controller>);
    let (cmd_c, cmd_p) = ([vr3::<Controller>("delta_dot_cmd")], [vr3::<Plant>("delta_dot_cmd")]);
    let mut out = Vec::with_capacity(steps + 2);
    let mut meas = [0.0; 14];
    let mut cmd = [0.0; 4];
    // SAFETY: live instances of the right models; arrays of the stated lengths.
    unsafe {
        let exchange = |meas: &mut [f64; 14], cmd: &mut [f64; 4]| {
            assert_eq!(p3::fmi3GetFloat64(p.c, meas_p.as_ptr(), 4, meas.as_mut_ptr(), 14), OK, "{}", p.last());
            assert_eq!(c3::fmi3SetFloat64(c.c, meas_c.as_ptr(), 4, meas.as_ptr(), 14), OK, "{}", c.last());
            assert_eq!(c3::fmi3GetFloat64(c.c, cmd_c.as_ptr(), 1, cmd.as_mut_ptr(), 4), OK, "{}", c.last());
            assert_eq!(p3::fmi3SetFloat64(p.c, cmd_p.as_ptr(), 1, cmd.as_ptr(), 4), OK, "{}", p.last());
        };
        let stop = H * steps as f64;
        assert_eq!(p3::fmi3EnterInitializationMode(p.c, false, 0.0, 0.0, true, stop), OK);
        assert_eq!(c3::fmi3EnterInitializationMode(c.c, false, 0.0, 0.0, true, stop), OK);
        exchange(&mut meas, &mut cmd);
        assert_eq!(p3::fmi3ExitInitializationMode(p.c), OK, "{}", p.last());
        assert_eq!(c3::fmi3ExitInitializationMode(c.c), OK, "{}", c.last());
        exchange(&mut meas, &mut cmd);
        out.push(meas);
        let (mut ev, mut term, mut early, mut last) = (true, true, true, -1.0);
        for i in 0..steps {
            let t = i as f64 * H;
            for (inst, step) in
                [(&p, p3::fmi3DoStep as unsafe extern "C" fn(_, _, _, _, _, _, _, _) -> _), (&c, c3::fmi3DoStep)]
            {
                assert_eq!(step(inst.c, t, H, true, &mut ev, &mut term, &mut early, &mut last), OK, "{}", inst.last());
                assert!(!ev && !term && !early, "out arguments of fmi3DoStep");
                assert_eq!(last.to_bits(), (t + H).to_bits(), "lastSuccessfulTime");
            }
            exchange(&mut meas, &mut cmd);
            out.push(meas);
        }
        assert_eq!(p3::fmi3Terminate(p.c), OK);
        assert_eq!(c3::fmi3Terminate(c.c), OK);
        p3::fmi3FreeInstance(p.c);
        c3::fmi3FreeInstance(c.c);
    }
    out
}

/// The FMI 2.0 Case 1 loop with the same exchanges (element by element).
fn loop2(steps: usize) -> Vec<[f64; 14]> {
    let names = fmu_host::wiring::PLANT_TO_CTRL;
    let meas_p = names.map(vr2::<Plant>);
    let meas_c = names.map(vr2::<Controller>);
    let cmd_names = fmu_host::wiring::CTRL_TO_PLANT;
    let (cmd_c, cmd_p) = (cmd_names.map(vr2::<Controller>), cmd_names.map(vr2::<Plant>));
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let (pg, cg) = (CString::new(xml::guid::<Plant>()).unwrap(), CString::new(xml::guid::<Controller>()).unwrap());
    let mut out = Vec::with_capacity(steps + 2);
    let mut meas = [0.0; 14];
    let mut cmd = [0.0; 4];
    // SAFETY: valid strings and callbacks; live instances; arrays of the stated lengths.
    unsafe {
        let p = p2::fmi2Instantiate(c"plant2".as_ptr(), 1, pg.as_ptr(), std::ptr::null(), &callbacks, 0, 0);
        let c = c2::fmi2Instantiate(c"controller2".as_ptr(), 1, cg.as_ptr(), std::ptr::null(), &callbacks, 0, 0);
        assert!(!p.is_null() && !c.is_null());
        let exchange = |meas: &mut [f64; 14], cmd: &mut [f64; 4]| {
            assert_eq!(p2::fmi2GetReal(p, meas_p.as_ptr(), 14, meas.as_mut_ptr()), OK);
            assert_eq!(c2::fmi2SetReal(c, meas_c.as_ptr(), 14, meas.as_ptr()), OK);
            assert_eq!(c2::fmi2GetReal(c, cmd_c.as_ptr(), 4, cmd.as_mut_ptr()), OK);
            assert_eq!(p2::fmi2SetReal(p, cmd_p.as_ptr(), 4, cmd.as_ptr()), OK);
        };
        let stop = H * steps as f64;
        assert_eq!(p2::fmi2SetupExperiment(p, 0, 0.0, 0.0, 1, stop), OK);
        assert_eq!(c2::fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, stop), OK);
        assert_eq!(p2::fmi2EnterInitializationMode(p), OK);
        assert_eq!(c2::fmi2EnterInitializationMode(c), OK);
        exchange(&mut meas, &mut cmd);
        assert_eq!(p2::fmi2ExitInitializationMode(p), OK);
        assert_eq!(c2::fmi2ExitInitializationMode(c), OK);
        exchange(&mut meas, &mut cmd);
        out.push(meas);
        for i in 0..steps {
            let t = i as f64 * H;
            assert_eq!(p2::fmi2DoStep(p, t, H, 1), OK);
            assert_eq!(c2::fmi2DoStep(c, t, H, 1), OK);
            exchange(&mut meas, &mut cmd);
            out.push(meas);
        }
        p2::fmi2FreeInstance(p);
        c2::fmi2FreeInstance(c);
    }
    out
}

#[test]
fn fmi3_closed_loop_is_bit_identical_to_fmi2() {
    // 10 s of Case 1: the attitude manoeuvre, the disturbance and the steering law's
    // singularity handling are all active by then.
    let steps = 10_000;
    let (a, b) = (loop3(steps), loop2(steps));
    assert_eq!(a.len(), b.len());
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        let same = x.iter().zip(y).all(|(u, v)| u.to_bits() == v.to_bits());
        assert!(same, "communication point {k}: FMI 3 {x:?} != FMI 2 {y:?}");
    }
    // Not a loop that stands still: the measurement moved.
    assert_ne!(a[0], a[steps]);
}

#[test]
fn fmi3_refusals_name_the_function_and_the_reason() {
    // A wrong token and eventModeUsed are refused at instantiation.
    let bad = cs3(p3::fmi3InstantiateCoSimulation, "bad", "{00000000-0000-0000-0000-000000000000}", false);
    assert!(bad.c.is_null());
    assert!(bad.last().contains("fmi3InstantiateCoSimulation: instantiationToken"), "{}", bad.last());
    let ev = cs3(p3::fmi3InstantiateCoSimulation, "ev", &xml3::instantiation_token::<Plant>(), true);
    assert!(ev.c.is_null());
    assert!(ev.last().contains("eventModeUsed"), "{}", ev.last());
    // The FMI 2 GUID is not the FMI 3 token.
    let g2 = cs3(p3::fmi3InstantiateCoSimulation, "g2", &xml::guid::<Plant>(), false);
    assert!(g2.c.is_null());

    let q = vr3::<Plant>("q");
    let cmd = vr3::<Plant>("delta_dot_cmd");
    let stuck = vr3::<Plant>("stuck");
    let cases: Vec<(&str, Call, &str)> = vec![
        (
            "element value reference",
            // SAFETY (all closures): a live plant instance, arrays of the stated lengths.
            Box::new(move |c| unsafe { p3::fmi3SetFloat64(c, [cmd + 1].as_ptr(), 1, [0.0].as_ptr(), 1) }),
            "fmi3SetFloat64: valueReferences[0] = ",
        ),
        (
            "nValues too small",
            Box::new(move |c| unsafe { p3::fmi3SetFloat64(c, [cmd].as_ptr(), 1, [0.0; 4].as_ptr(), 3) }),
            "fmi3SetFloat64: nValues = 3, but the 1 value references name 4 values",
        ),
        (
            "type mismatch",
            Box::new(move |c| unsafe { p3::fmi3SetFloat64(c, [stuck].as_ptr(), 1, [0.0; 4].as_ptr(), 4) }),
            "is the Boolean variable stuck, not of type Float64",
        ),
        (
            "non-finite input",
            Box::new(move |c| unsafe {
                p3::fmi3SetFloat64(c, [cmd].as_ptr(), 1, [0.0, f64::NAN, 0.0, 0.0].as_ptr(), 4)
            }),
            "is not finite",
        ),
        (
            "NULL values",
            Box::new(move |c| unsafe { p3::fmi3GetFloat64(c, [q].as_ptr(), 1, std::ptr::null_mut(), 4) }),
            "fmi3GetFloat64: argument values is NULL",
        ),
        (
            "an FMI 2 function on an FMI 3 instance",
            Box::new(move |c| unsafe { p2::fmi2DoStep(c, 0.0, H, 1) }),
            "fmi2DoStep: this instance was created by an fmi3Instantiate function",
        ),
        (
            "a type without variables",
            Box::new(move |c| unsafe { p3::fmi3SetInt16(c, [q].as_ptr(), 1, [0i16; 4].as_ptr(), 4) }),
            "this FMU has no Int16 variables",
        ),
        (
            "Configuration Mode",
            Box::new(move |c| unsafe { p3::fmi3EnterConfigurationMode(c) }),
            "fmi3EnterConfigurationMode: this FMU has no structural parameters",
        ),
        (
            "adjoint derivatives",
            Box::new(move |c| unsafe {
                p3::fmi3GetAdjointDerivative(
                    c,
                    std::ptr::null(),
                    0,
                    std::ptr::null(),
                    0,
                    std::ptr::null(),
                    0,
                    std::ptr::null_mut(),
                    0,
                )
            }),
            "providesAdjointDerivatives is false",
        ),
        (
            "a step before initialization",
            Box::new(move |c| unsafe {
                let (mut a, mut b, mut e, mut l) = (false, false, false, 0.0);
                p3::fmi3DoStep(c, 0.0, H, true, &mut a, &mut b, &mut e, &mut l)
            }),
            "fmi3DoStep: not allowed in state Instantiated",
        ),
    ];
    for (what, call, expected) in cases {
        let p = plant3();
        assert!(!p.c.is_null());
        let st = call(p.c);
        assert_eq!(st, ERROR, "{what}: status {st}, log {:?}", p.log.lock().unwrap());
        assert!(p.last().contains(expected), "{what}: {:?} does not contain {expected:?}", p.last());
        // SAFETY: a live instance, freed once.
        unsafe { p3::fmi3FreeInstance(p.c) };
    }
}

#[test]
fn fmi3_states_and_derivatives_agree_with_fmi2() {
    let p = plant3();
    // SAFETY: a live plant instance; arrays of the stated lengths; states freed once.
    unsafe {
        assert_eq!(p3::fmi3EnterInitializationMode(p.c, false, 0.0, 0.0, false, 0.0), OK);
        let cmd = vr3::<Plant>("delta_dot_cmd");
        assert_eq!(p3::fmi3SetFloat64(p.c, [cmd].as_ptr(), 1, [0.1, -0.2, 0.3, -0.4].as_ptr(), 4), OK);
        assert_eq!(p3::fmi3ExitInitializationMode(p.c), OK);
        let (mut a, mut b, mut e, mut l) = (false, false, false, 0.0);
        let step = |t: f64| {
            let (mut a, mut b, mut e, mut l) = (false, false, false, 0.0);
            assert_eq!(p3::fmi3DoStep(p.c, t, H, false, &mut a, &mut b, &mut e, &mut l), OK, "{}", p.last());
        };
        step(0.0);
        let mut s: *mut c_void = std::ptr::null_mut();
        assert_eq!(p3::fmi3GetFMUState(p.c, &mut s), OK);
        let mut size = 0usize;
        assert_eq!(p3::fmi3SerializedFMUStateSize(p.c, s, &mut size), OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(p3::fmi3SerializeFMUState(p.c, s, bytes.as_mut_ptr(), size), OK);
        let q = [vr3::<Plant>("q"), vr3::<Plant>("nu2")];
        let read = || {
            let mut v = [0.0; 7];
            assert_eq!(p3::fmi3GetFloat64(p.c, q.as_ptr(), 2, v.as_mut_ptr(), 7), OK);
            v
        };
        for i in 1..100 {
            step(i as f64 * H);
        }
        let after = read();
        let mut s2: *mut c_void = std::ptr::null_mut();
        assert_eq!(p3::fmi3DeserializeFMUState(p.c, bytes.as_ptr(), size, &mut s2), OK);
        assert_eq!(p3::fmi3SetFMUState(p.c, s2), OK, "{}", p.last());
        for i in 1..100 {
            step(i as f64 * H);
        }
        assert_eq!(read().map(f64::to_bits), after.map(f64::to_bits), "restored run differs");
        assert_eq!(p3::fmi3FreeFMUState(p.c, &mut s), OK);
        assert_eq!(p3::fmi3FreeFMUState(p.c, &mut s2), OK);
        assert!(s.is_null() && s2.is_null());
        let _ = p3::fmi3DoStep(p.c, 0.0, H, false, &mut a, &mut b, &mut e, &mut l);

        // Directional derivative of the array tau_cmg w.r.t. the array delta_dot_cmd
        // (Co-Simulation: inputs are the Knowns), against FMI 2 element by element on an
        // FMI 2 instance in the same state.
        let p = plant3();
        assert_eq!(p3::fmi3EnterInitializationMode(p.c, false, 0.0, 0.0, false, 0.0), OK);
        assert_eq!(p3::fmi3ExitInitializationMode(p.c), OK);
        let tau = vr3::<Plant>("tau_cmg");
        let seed = [1.0, 2.0, -1.0, 0.5];
        let mut sens = [0.0; 3];
        assert_eq!(
            p3::fmi3GetDirectionalDerivative(
                p.c,
                [tau].as_ptr(),
                1,
                [cmd].as_ptr(),
                1,
                seed.as_ptr(),
                4,
                sens.as_mut_ptr(),
                3
            ),
            OK,
            "{}",
            p.last()
        );
        let cb = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        let g = CString::new(xml::guid::<Plant>()).unwrap();
        let c = p2::fmi2Instantiate(c"p2".as_ptr(), 1, g.as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert_eq!(p2::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(p2::fmi2EnterInitializationMode(c), OK);
        assert_eq!(p2::fmi2ExitInitializationMode(c), OK);
        let u2: Vec<u32> = (0..3).map(|k| tau + k).collect();
        let k2: Vec<u32> = (0..4).map(|k| cmd + k).collect();
        let mut sens2 = [0.0; 3];
        assert_eq!(
            p2::fmi2GetDirectionalDerivative(c, u2.as_ptr(), 3, k2.as_ptr(), 4, seed.as_ptr(), sens2.as_mut_ptr()),
            OK
        );
        assert_eq!(sens.map(f64::to_bits), sens2.map(f64::to_bits));
        assert!(sens.iter().any(|x| *x != 0.0), "a derivative that is all zero tests nothing");

        // Variable dependencies: tau_cmg depends on delta_dot_cmd (all four elements) in
        // Co-Simulation (states are no Knowns there), element by element.
        let mut n = 0usize;
        assert_eq!(p3::fmi3GetNumberOfVariableDependencies(p.c, tau, &mut n), OK, "{}", p.last());
        let (mut ed, mut ind, mut ei, mut kind) = (vec![0usize; n], vec![0u32; n], vec![0usize; n], vec![0u32; n]);
        assert_eq!(
            p3::fmi3GetVariableDependencies(
                p.c,
                tau,
                ed.as_mut_ptr(),
                ind.as_mut_ptr(),
                ei.as_mut_ptr(),
                kind.as_mut_ptr(),
                n
            ),
            OK
        );
        assert_eq!(n, 3 * 4, "each of the 3 elements of tau_cmg on each of the 4 commands");
        assert!(ind.iter().all(|&v| v == cmd));
        for e in 1..=3 {
            let mut of: Vec<usize> = (0..n).filter(|&i| ed[i] == e).map(|i| ei[i]).collect();
            of.sort();
            assert_eq!(of, vec![1, 2, 3, 4]);
        }
        p3::fmi3FreeInstance(p.c);
        p2::fmi2FreeInstance(c);
    }
}

#[test]
fn fmi3_closed_loops_on_threads_agree_bit_for_bit() {
    // Instances are independent: four FMI 3 loops at once give the serial loop's numbers.
    let serial = loop3(2_000);
    let runs: Vec<_> = (0..4).map(|_| std::thread::spawn(|| loop3(2_000))).collect();
    for r in runs {
        let got = r.join().expect("a loop thread panicked");
        assert!(got.iter().flatten().zip(serial.iter().flatten()).all(|(a, b)| a.to_bits() == b.to_bits()));
    }
}

/// A Model Exchange instance of the plant through FMI 3.0, initialized with `cmd` applied.
fn me3(cmd: [f64; 4]) -> Inst3 {
    let log: Box<Log> = Box::default();
    let token = CString::new(xml3::instantiation_token::<Plant>()).unwrap();
    let env = (&*log as *const Log).cast_mut().cast::<c_void>();
    // SAFETY: valid C strings and a logger that outlives the instance; arrays of their lengths.
    let c = unsafe {
        let c = p3::fmi3InstantiateModelExchange(
            c"me3".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            false,
            false,
            env,
            Some(log3),
        );
        assert!(!c.is_null());
        assert_eq!(p3::fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0), OK);
        assert_eq!(p3::fmi3SetFloat64(c, [vr3::<Plant>("delta_dot_cmd")].as_ptr(), 1, cmd.as_ptr(), 4), OK);
        assert_eq!(p3::fmi3ExitInitializationMode(c), OK);
        c
    };
    Inst3 { c, log }
}

#[test]
fn fmi3_model_exchange_matches_fmi2_model_exchange() {
    let cmd = [0.1, -0.2, 0.3, -0.4];
    let p = me3(cmd);
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let g = CString::new(xml::guid::<Plant>()).unwrap();
    // SAFETY: live instances of the plant; arrays of the stated lengths.
    unsafe {
        let c = p2::fmi2Instantiate(c"me2".as_ptr(), 0, g.as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert!(!c.is_null());
        assert_eq!(p2::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(p2::fmi2EnterInitializationMode(c), OK);
        let k2: Vec<u32> = (0..4).map(|k| vr3::<Plant>("delta_dot_cmd") + k).collect();
        assert_eq!(p2::fmi2SetReal(c, k2.as_ptr(), 4, cmd.as_ptr()), OK);
        assert_eq!(p2::fmi2ExitInitializationMode(c), OK);

        let (mut nx, mut nz) = (0usize, 0usize);
        assert_eq!(p3::fmi3GetNumberOfContinuousStates(p.c, &mut nx), OK);
        assert_eq!(p3::fmi3GetNumberOfEventIndicators(p.c, &mut nz), OK);
        assert_eq!((nx, nz), (17, 3));
        // The event iteration of FMI 3 (every out argument written) and of FMI 2.
        let (mut need, mut term, mut nom, mut val, mut def, mut next) = (true, true, true, true, true, 1.0);
        assert_eq!(
            p3::fmi3UpdateDiscreteStates(p.c, &mut need, &mut term, &mut nom, &mut val, &mut def, &mut next),
            OK
        );
        assert!(!term && !nom && !val && !def, "{}", p.last());
        let mut info = std::mem::zeroed::<fmi2EventInfo>();
        assert_eq!(p2::fmi2NewDiscreteStates(c, &mut info), OK);
        assert_eq!(p3::fmi3EnterContinuousTimeMode(p.c), OK);
        assert_eq!(p2::fmi2EnterContinuousTimeMode(c), OK);

        // A perturbed state at a later time: the derivatives, the event indicators (also as
        // the variable z) and the nominals agree bit for bit.
        let mut x = [0.0; 17];
        assert_eq!(p3::fmi3GetContinuousStates(p.c, x.as_mut_ptr(), 17), OK);
        for (i, v) in x.iter_mut().enumerate() {
            *v += 1e-3 * (i as f64 + 1.0);
        }
        assert_eq!(p3::fmi3SetTime(p.c, 0.25), OK);
        assert_eq!(p3::fmi3SetContinuousStates(p.c, x.as_ptr(), 17), OK);
        assert_eq!(p2::fmi2SetTime(c, 0.25), OK);
        assert_eq!(p2::fmi2SetContinuousStates(c, x.as_ptr(), 17), OK);
        let (mut d3, mut d2) = ([0.0; 17], [0.0; 17]);
        assert_eq!(p3::fmi3GetContinuousStateDerivatives(p.c, d3.as_mut_ptr(), 17), OK);
        assert_eq!(p2::fmi2GetDerivatives(c, d2.as_mut_ptr(), 17), OK);
        assert_eq!(d3.map(f64::to_bits), d2.map(f64::to_bits));
        let (mut z3, mut z2, mut zv) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        assert_eq!(p3::fmi3GetEventIndicators(p.c, z3.as_mut_ptr(), 3), OK);
        assert_eq!(p2::fmi2GetEventIndicators(c, z2.as_mut_ptr(), 3), OK);
        let zvr = xml3::event_indicator_vr::<Plant>().expect("the plant has event indicators");
        assert_eq!(p3::fmi3GetFloat64(p.c, [zvr].as_ptr(), 1, zv.as_mut_ptr(), 3), OK, "{}", p.last());
        assert_eq!(z3.map(f64::to_bits), z2.map(f64::to_bits));
        assert_eq!(zv.map(f64::to_bits), z2.map(f64::to_bits));
        // time, read as a variable, is the time set.
        let mut t = [0.0];
        assert_eq!(p3::fmi3GetFloat64(p.c, [xml3::time_vr::<Plant>()].as_ptr(), 1, t.as_mut_ptr(), 1), OK);
        assert_eq!(t[0], 0.25);
        let (mut n3, mut n2) = ([0.0; 17], [0.0; 17]);
        assert_eq!(p3::fmi3GetNominalsOfContinuousStates(p.c, n3.as_mut_ptr(), 17), OK);
        assert_eq!(p2::fmi2GetNominalsOfContinuousStates(c, n2.as_mut_ptr(), 17), OK);
        assert_eq!(n3, n2);
        let (mut enter, mut stop) = (true, true);
        assert_eq!(p3::fmi3CompletedIntegratorStep(p.c, true, &mut enter, &mut stop), OK);
        assert!(!enter && !stop);
        // ME directional derivative w.r.t. the state array q (a Known in Continuous-Time
        // Mode) of der(nu2), against FMI 2 element by element.
        let (dq, dnu2) = (vr3::<Plant>("q"), vr3::<Plant>("der(nu2)"));
        let seed = [0.3, -0.1, 0.2, 0.05];
        let (mut s3, mut s2) = ([0.0; 3], [0.0; 3]);
        assert_eq!(
            p3::fmi3GetDirectionalDerivative(
                p.c,
                [dnu2].as_ptr(),
                1,
                [dq].as_ptr(),
                1,
                seed.as_ptr(),
                4,
                s3.as_mut_ptr(),
                3
            ),
            OK,
            "{}",
            p.last()
        );
        let u2: Vec<u32> = (0..3).map(|k| dnu2 + k).collect();
        let k2: Vec<u32> = (0..4).map(|k| dq + k).collect();
        assert_eq!(
            p2::fmi2GetDirectionalDerivative(c, u2.as_ptr(), 3, k2.as_ptr(), 4, seed.as_ptr(), s2.as_mut_ptr()),
            OK
        );
        assert_eq!(s3.map(f64::to_bits), s2.map(f64::to_bits));
        assert!(s3.iter().any(|v| *v != 0.0));
        p3::fmi3FreeInstance(p.c);
        p2::fmi2FreeInstance(c);
    }
    // The controller has no Model Exchange: fmi3InstantiateModelExchange refuses it.
    let log: Box<Log> = Box::default();
    let token = CString::new(xml3::instantiation_token::<Controller>()).unwrap();
    let env = (&*log as *const Log).cast_mut().cast::<c_void>();
    // SAFETY: valid C strings and a logger that outlives the call.
    let c = unsafe {
        c3::fmi3InstantiateModelExchange(
            c"me".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            false,
            false,
            env,
            Some(log3),
        )
    };
    assert!(c.is_null());
    assert!(log.lock().unwrap().last().is_some_and(|r| r.2.contains("declares no ModelExchange")));
}
