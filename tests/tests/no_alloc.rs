//! No heap allocation in `fmi2DoStep`, `fmi2GetReal`/`fmi2SetReal` or `fmi2GetBoolean`
//! of either FMU (logging off), proven with a counting global allocator.
//!
//! Both FMUs are linked into this test binary (so this binary's allocator is theirs) and
//! called through the C ABI functions of `fmu_runtime::ffi`, monomorphised for each model:
//! every function of a crate's `fmi2_exports` is a one-line `extern "C"` wrapper of exactly
//! these (`fmi2DoStep` is `ffi::do_step::<M>`, ...). In this binary the wrappers have
//! mangled names (the `fmi2*` names are unmangled only in the packaged cdylibs, built with
//! the feature `export-symbols`; `tests/tests/rlib_symbols.rs`), so the per-model functions
//! are the direct way to reach both models. Instantiation and
//! initialization may allocate; then the counter is armed on this thread only (the test
//! harness's other threads allocate freely) and the closed loop of `python/auvcmg/loop.py`
//! runs for 2 000 communication steps of 1 ms: per step, get the plant's 14 measured
//! outputs, set them into the controller, get its 4 commands, set them into the plant,
//! step both, and read every output of both as a recording master would. The count must
//! be 0.

#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::CString;
use std::sync::atomic::{AtomicUsize, Ordering};

use auv_cmg_plant::Plant;
use fmu_runtime::Model;
use fmu_runtime::ffi::{self, fmi2CallbackFunctions, fmi2Component};
use fmu_runtime::instance::{Func, Standard};
use fmu_runtime::vars::{Causality, VarType};
use ftceso_smc_controller::Controller;

/// The per-model C ABI functions behind `fmi2_exports` (see the module documentation).
macro_rules! abi {
    ($m:ident, $ty:ty) => {
        mod $m {
            #![allow(non_snake_case, dead_code, clippy::missing_safety_doc)]
            use super::*;
            type M = $ty;
            pub unsafe fn fmi2SetupExperiment(c: fmi2Component, a: i32, b: f64, t0: f64, d: i32, t1: f64) -> u32 {
                unsafe { ffi::setup_experiment::<M>(c, a, b, t0, d, t1) }
            }
            pub unsafe fn fmi2EnterInitializationMode(c: fmi2Component) -> u32 {
                unsafe { ffi::simple::<M>(Standard::Fmi2, c, Func::EnterInitializationMode) }
            }
            pub unsafe fn fmi2ExitInitializationMode(c: fmi2Component) -> u32 {
                unsafe { ffi::simple::<M>(Standard::Fmi2, c, Func::ExitInitializationMode) }
            }
            pub unsafe fn fmi2GetReal(c: fmi2Component, vr: *const u32, n: usize, v: *mut f64) -> u32 {
                unsafe { ffi::get_real::<M>(c, vr, n, v) }
            }
            pub unsafe fn fmi2SetReal(c: fmi2Component, vr: *const u32, n: usize, v: *const f64) -> u32 {
                unsafe { ffi::set_real::<M>(c, vr, n, v) }
            }
            pub unsafe fn fmi2GetBoolean(c: fmi2Component, vr: *const u32, n: usize, v: *mut i32) -> u32 {
                unsafe { ffi::get_boolean::<M>(c, vr, n, v) }
            }
            pub unsafe fn fmi2DoStep(c: fmi2Component, t: f64, h: f64, no_set_prior: i32) -> u32 {
                unsafe { ffi::do_step::<M>(c, t, h, no_set_prior) }
            }
            pub unsafe fn fmi2GetRealStatus(c: fmi2Component, kind: u32, v: *mut f64) -> u32 {
                unsafe { ffi::get_real_status::<M>(c, kind, v) }
            }
            pub unsafe fn fmi2FreeInstance(c: fmi2Component) {
                unsafe { ffi::free_instance::<M>(c) }
            }
            pub unsafe fn fmi2Instantiate(
                name: *const std::ffi::c_char,
                ty: u32,
                guid: *const std::ffi::c_char,
                res: *const std::ffi::c_char,
                f: *const fmi2CallbackFunctions,
                visible: i32,
                logging_on: i32,
            ) -> fmi2Component {
                unsafe { ffi::instantiate::<M>(name, ty, guid, res, f, visible, logging_on) }
            }
        }
    };
}
abi!(p, Plant);
abi!(c, Controller);

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    static ARMED: Cell<bool> = const { Cell::new(false) };
}

fn note() {
    // `try_with`: the thread-local may already be gone while a thread shuts down.
    if ARMED.try_with(Cell::get).unwrap_or(false) {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    }
}

// SAFETY: every call is forwarded unchanged to the system allocator.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        // SAFETY: forwarded with the caller's layout.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note();
        // SAFETY: forwarded with the caller's layout.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        // SAFETY: forwarded; `ptr` was allocated by `System` with `layout`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded; `ptr` was allocated by `System` with `layout`.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made on this thread while `f` runs.
fn count_allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    ARMED.with(|a| a.set(true));
    f();
    ARMED.with(|a| a.set(false));
    ALLOCATIONS.load(Ordering::Relaxed) - before
}

const OK: u32 = 0;
const CO_SIMULATION: u32 = 1;

fn vrs_of<M: Model>(names: &[&str]) -> Vec<u32> {
    names
        .iter()
        .map(|n| M::variables().iter().find(|v| v.name == *n).unwrap_or_else(|| panic!("no variable {n}")).vr)
        .collect()
}

fn outputs_of<M: Model>(ty: VarType) -> Vec<u32> {
    M::variables().iter().filter(|v| v.causality == Causality::Output && v.ty == ty).map(|v| v.vr).collect()
}

const MEASURED: [&str; 14] = [
    "q[1]", "q[2]", "q[3]", "q[4]", "nu1[1]", "nu1[2]", "nu1[3]", "nu2[1]", "nu2[2]", "nu2[3]", "delta[1]", "delta[2]",
    "delta[3]", "delta[4]",
];
const COMMAND: [&str; 4] = ["delta_dot_cmd[1]", "delta_dot_cmd[2]", "delta_dot_cmd[3]", "delta_dot_cmd[4]"];

type InstantiateFn = unsafe fn(
    *const std::ffi::c_char,
    u32,
    *const std::ffi::c_char,
    *const std::ffi::c_char,
    *const fmi2CallbackFunctions,
    i32,
    i32,
) -> fmi2Component;

/// `fmi2Instantiate` with no logger, logging off.
fn instantiate(f: InstantiateFn, name: &str, guid: &str) -> fmi2Component {
    let callbacks = fmu_host::table::no_callbacks();
    let name = CString::new(name).unwrap();
    let guid = CString::new(guid).unwrap();
    // SAFETY: valid strings and callbacks for the duration of the call.
    let comp = unsafe { f(name.as_ptr(), CO_SIMULATION, guid.as_ptr(), std::ptr::null(), &callbacks, 0, 0) };
    assert!(!comp.is_null(), "fmi2Instantiate returned NULL");
    comp
}

#[test]
fn closed_loop_steps_and_value_access_do_not_allocate() {
    let plant = instantiate(p::fmi2Instantiate, "plant", &fmu_runtime::xml::guid::<Plant>());
    let ctrl = instantiate(c::fmi2Instantiate, "controller", &fmu_runtime::xml::guid::<Controller>());
    let (p_meas, c_meas) = (vrs_of::<Plant>(&MEASURED), vrs_of::<Controller>(&MEASURED));
    let (c_cmd, p_cmd) = (vrs_of::<Controller>(&COMMAND), vrs_of::<Plant>(&COMMAND));
    let p_all = outputs_of::<Plant>(VarType::Real);
    let c_all = outputs_of::<Controller>(VarType::Real);
    let c_bool = outputs_of::<Controller>(VarType::Boolean);
    assert!(!c_bool.is_empty(), "the controller has a Boolean output (singular)");
    let mut meas = [0.0; 14];
    let mut cmd = [0.0; 4];
    let mut p_rec = vec![0.0; p_all.len()];
    let mut c_rec = vec![0.0; c_all.len()];
    let mut c_brec = vec![0i32; c_bool.len()];
    let h = 0.001;
    let n = 2000;

    // SAFETY: both components are live for the whole block; every array passed has the
    // length passed with it.
    unsafe {
        let exchange = |meas: &mut [f64; 14], cmd: &mut [f64; 4]| {
            let mut s = p::fmi2GetReal(plant, p_meas.as_ptr(), 14, meas.as_mut_ptr());
            s |= c::fmi2SetReal(ctrl, c_meas.as_ptr(), 14, meas.as_ptr());
            s |= c::fmi2GetReal(ctrl, c_cmd.as_ptr(), 4, cmd.as_mut_ptr());
            s |= p::fmi2SetReal(plant, p_cmd.as_ptr(), 4, cmd.as_ptr());
            s
        };
        let stop = n as f64 * h;
        assert_eq!(p::fmi2SetupExperiment(plant, 0, 0.0, 0.0, 1, stop), OK);
        assert_eq!(c::fmi2SetupExperiment(ctrl, 0, 0.0, 0.0, 1, stop), OK);
        assert_eq!(p::fmi2EnterInitializationMode(plant), OK);
        assert_eq!(c::fmi2EnterInitializationMode(ctrl), OK);
        assert_eq!(exchange(&mut meas, &mut cmd), OK);
        assert_eq!(p::fmi2ExitInitializationMode(plant), OK);
        assert_eq!(c::fmi2ExitInitializationMode(ctrl), OK);
        assert_eq!(exchange(&mut meas, &mut cmd), OK);

        let mut status = OK;
        let count = count_allocations(|| {
            for i in 0..n {
                let t = i as f64 * h;
                status |= p::fmi2DoStep(plant, t, h, 1);
                status |= c::fmi2DoStep(ctrl, t, h, 1);
                status |= exchange(&mut meas, &mut cmd);
                status |= p::fmi2GetReal(plant, p_all.as_ptr(), p_all.len(), p_rec.as_mut_ptr());
                status |= c::fmi2GetReal(ctrl, c_all.as_ptr(), c_all.len(), c_rec.as_mut_ptr());
                status |= c::fmi2GetBoolean(ctrl, c_bool.as_ptr(), c_bool.len(), c_brec.as_mut_ptr());
            }
        });
        assert_eq!(status, OK, "a call failed during the counted loop");
        assert_eq!(count, 0, "{count} heap allocations in {n} closed-loop steps with get/set");

        // The loop really ran: time advanced and the vehicle turned (Case 1 start values).
        let mut t_last = f64::NAN;
        assert_eq!(p::fmi2GetRealStatus(plant, 2, &mut t_last), OK);
        assert!((t_last - stop).abs() < 1e-9, "last successful time {t_last}");
        assert!(meas[..4] != [0.0, 0.0, 0.0, 1.0] && meas.iter().all(|v| v.is_finite()), "{meas:?}");

        // The counter itself works: a refused call formats and logs its message.
        let refused = count_allocations(|| status = p::fmi2DoStep(plant, 123.0, h, 1));
        assert_ne!(status, OK);
        assert!(refused > 0, "the counting allocator saw no allocation for a refused call");

        p::fmi2FreeInstance(plant);
        c::fmi2FreeInstance(ctrl);
    }
}
