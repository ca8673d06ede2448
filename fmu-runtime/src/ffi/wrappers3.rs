//! The body of every exported FMI 3.0 function, generic over the model. The same checks
//! and the same instance as FMI 2.0 ([`super::wrappers`]); a function shared by both
//! standards is the shared wrapper called with [`Standard::Fmi3`]. An
//! instance created by `fmi2Instantiate` is refused by every FMI 3.0 function, and the
//! reverse ([`super::handle::with_instance_of`]).

use std::ffi::c_void;
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::checks::*;
use super::handle::*;
use super::logger::C3Logger;
use super::types3::*;
use super::wrappers::{instance_name_arg, new_handle, resource_arg, token_arg};
use crate::Model;
use crate::instance::{Func, Instance, Interface, OtherType, Standard, Status};
use crate::logging::{Logger, NullLogger};
use crate::vars::{Category, VarType};

const S3: Standard = Standard::Fmi3;

pub fn get_version3() -> fmi3String {
    c"3.0".as_ptr()
}

/// The common part of `fmi3InstantiateModelExchange` and `fmi3InstantiateCoSimulation`.
///
/// # Safety
/// String arguments are NULL or NUL-terminated; `log_message` is NULL or a callable
/// `fmi3LogMessageCallback` for the instance's lifetime.
#[allow(clippy::too_many_arguments)]
unsafe fn instantiate3<M: Model>(
    interface: Interface,
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    logging_on: bool,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    co_simulation_flags: Option<(bool, usize)>,
) -> fmi3Instance {
    let result = catch_unwind(AssertUnwindSafe(|| {
        let f = match interface {
            Interface::ModelExchange => "fmi3InstantiateModelExchange",
            Interface::CoSimulation => "fmi3InstantiateCoSimulation",
        };
        let logger: Box<dyn Logger> = match log_message {
            Some(l) => Box::new(C3Logger { logger: l, env }),
            None => Box::new(NullLogger),
        };
        let refuse = |logger: &dyn Logger, why: String| {
            logger.log(Status::Error, Category::Error, &format!("{f}: {why}"));
            std::ptr::null_mut()
        };
        // SAFETY: NULL or NUL-terminated, by the caller's contract.
        let name = match unsafe { instance_name_arg(instance_name) } {
            Ok(n) => n,
            Err(why) => return refuse(logger.as_ref(), why),
        };
        // SAFETY: NULL or NUL-terminated, by the caller's contract.
        let token = match unsafe { token_arg(token, "instantiationToken") } {
            Ok(t) => t,
            Err(why) => return refuse(logger.as_ref(), why),
        };
        if let Some((event_mode_used, n_required)) = co_simulation_flags {
            if event_mode_used {
                return refuse(
                    logger.as_ref(),
                    "argument eventModeUsed = true, but hasEventMode = false: this FMU handles its events inside fmi3DoStep".into(),
                );
            }
            if n_required > 0 {
                logger.log(
                    Status::Warning,
                    Category::Warning,
                    &format!(
                        "{f}: nRequiredIntermediateVariables = {n_required} ignored: providesIntermediateUpdate = false, the intermediate update callback is never called"
                    ),
                );
            }
        }
        // SAFETY: NULL or NUL-terminated, by the caller's contract.
        let resource = unsafe { resource_arg(resource_path, "resourcePath", f, logger.as_ref()) };
        new_handle(Instance::<M>::instantiate_as(S3, name, interface, token, resource, logger, logging_on))
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi3InstantiateModelExchange`.
///
/// # Safety
/// As `instantiate3`.
pub unsafe fn instantiate_model_exchange3<M: Model>(
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    // SAFETY: the caller's contract.
    unsafe {
        instantiate3::<M>(
            Interface::ModelExchange,
            instance_name,
            token,
            resource_path,
            logging_on,
            env,
            log_message,
            None,
        )
    }
}

/// `fmi3InstantiateCoSimulation`. `intermediateUpdate` is never called
/// (`providesIntermediateUpdate = false`) and may be NULL, as FMPy and rust-fmi pass it.
///
/// # Safety
/// As `instantiate3`; `required` is not read.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation3<M: Model>(
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required: *const fmi3ValueReference,
    n_required: usize,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    // SAFETY: the caller's contract.
    unsafe {
        instantiate3::<M>(
            Interface::CoSimulation,
            instance_name,
            token,
            resource_path,
            logging_on,
            env,
            log_message,
            Some((event_mode_used, n_required)),
        )
    }
}

/// `fmi3InstantiateScheduledExecution`: this FMU declares no `<ScheduledExecution>`, so it
/// returns NULL (logged).
pub fn instantiate_scheduled_execution3<M: Model>(
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        if let Some(l) = log_message {
            let logger = C3Logger { logger: l, env };
            logger.log(
                Status::Error,
                Category::Error,
                &format!(
                    "fmi3InstantiateScheduledExecution: {} declares no ScheduledExecution interface (use fmi3InstantiateCoSimulation{})",
                    M::INFO.model_identifier,
                    if M::INFO.model_exchange.is_some() { " or fmi3InstantiateModelExchange" } else { "" }
                ),
            );
        }
    }));
    std::ptr::null_mut()
}

/// `fmi3EnterInitializationMode`.
///
/// # Safety
/// `c` as in [`with_instance_of`].
pub unsafe fn enter_initialization_mode3<M: Model>(
    c: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    // SAFETY: the caller's contract.
    unsafe {
        with_instance_of::<M>(S3, c, Func::EnterInitializationMode, |inst| {
            inst.enter_initialization_mode3(
                tolerance_defined.then_some(tolerance),
                start_time,
                stop_time_defined.then_some(stop_time),
            )
        })
    }
}

// ---- values ------------------------------------------------------------------------------

macro_rules! getter3 {
    ($fname:ident, $func:expr, $ty:expr, $t:ty, $conv:expr) => {
        /// # Safety
        /// `c` as in [`with_instance_of`]; `vr` NULL or `nvr` readable value references,
        /// `values` NULL or `n_values` writable elements.
        pub unsafe fn $fname<M: Model>(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            nvr: usize,
            values: *mut $t,
            n_values: usize,
        ) -> fmi3Status {
            const F: Func = $func;
            // SAFETY: see the function's contract.
            unsafe {
                with_instance_of::<M>(S3, c, F, |inst| {
                    let vrs = array_arg!(inst, F, slice(vr, nvr), "valueReferences", "fmi3ValueReference");
                    let out = array_arg!(inst, F, slice_mut(values, n_values), "values", stringify!($t));
                    let conv: fn(f64) -> $t = $conv;
                    inst.get3(F, $ty, vrs, n_values, |i, v| out[i] = conv(v))
                })
            }
        }
    };
}

macro_rules! setter3 {
    ($fname:ident, $func:expr, $ty:expr, $t:ty, $conv:expr) => {
        setter3!($fname, $func, $ty, $t, stringify!($t), $conv);
    };
    ($fname:ident, $func:expr, $ty:expr, $t:ty, $cname:expr, $conv:expr) => {
        /// # Safety
        /// `c` as in [`with_instance_of`]; `vr` NULL or `nvr` readable value references,
        /// `values` NULL or `n_values` readable elements.
        pub unsafe fn $fname<M: Model>(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            nvr: usize,
            values: *const $t,
            n_values: usize,
        ) -> fmi3Status {
            const F: Func = $func;
            // SAFETY: see the function's contract.
            unsafe {
                with_instance_of::<M>(S3, c, F, |inst| {
                    let vrs = array_arg!(inst, F, slice(vr, nvr), "valueReferences", "fmi3ValueReference");
                    let vals = array_arg!(inst, F, slice(values, n_values), "values", $cname);
                    let conv: fn($t) -> f64 = $conv;
                    inst.set3(F, $ty, vrs, n_values, |i| conv(vals[i]))
                })
            }
        }
    };
}

getter3!(get_float64_3, Func::GetFloat64, VarType::Real, fmi3Float64, |v| v);
getter3!(get_int32_3, Func::GetInt32, VarType::Integer, fmi3Int32, |v| v as i32);
getter3!(get_boolean3, Func::GetBoolean, VarType::Boolean, fmi3Boolean, |v| v != 0.0);
setter3!(set_float64_3, Func::SetFloat64, VarType::Real, fmi3Float64, |v| v);
setter3!(set_int32_3, Func::SetInt32, VarType::Integer, fmi3Int32, f64::from);
// The C type in messages is fmi3Boolean: the bytes are read as fmi3BooleanByte only so
// that any non-zero byte a C host passes is a true value.
setter3!(set_boolean3, Func::SetBoolean, VarType::Boolean, fmi3BooleanByte, "fmi3Boolean", |b| if b != 0 {
    1.0
} else {
    0.0
});

/// The getters and setters of the types without variables here (`fmi3GetFloat32`,
/// `fmi3SetInt8`, ..., `fmi3GetString`, `fmi3GetBinary`, `fmi3GetClock` and their
/// setters): every pointer is checked like any array, nothing is read or written, an
/// empty request (no value reference, `nValues` = 0) succeeds and any other is refused.
///
/// # Safety
/// `c` as in [`with_instance_of`]; `vr` NULL or `nvr` readable value references; `values`
/// NULL or `n_values` elements of `elem_size` bytes, aligned to `align`.
#[allow(clippy::too_many_arguments)]
pub unsafe fn other_type3<M: Model>(
    c: fmi3Instance,
    f: Func,
    ty: OtherType,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const c_void,
    n_values: usize,
    elem: (usize, usize),
) -> fmi3Status {
    // SAFETY: see the function's contract.
    unsafe {
        with_instance_of::<M>(S3, c, f, |inst| {
            let vrs = array_arg!(inst, f, slice(vr, nvr), "valueReferences", "fmi3ValueReference");
            if n_values > 0 {
                let (size, align) = elem;
                if values.is_null() {
                    return null_arg(inst, f, "values", n_values);
                }
                if (values as usize) % align != 0 || n_values > isize::MAX as usize / size.max(1) {
                    return inst.refuse(
                        f,
                        &format!(
                            "argument values = {values:p} with nValues = {n_values} is not an array of {}",
                            ty.name()
                        ),
                    );
                }
            }
            inst.other_type3(f, ty, vrs, n_values)
        })
    }
}

// ---- dependencies ---------------------------------------------------------------------------

/// `fmi3GetNumberOfVariableDependencies`.
///
/// # Safety
/// `c` as in [`with_instance_of`]; `n` NULL or writable.
pub unsafe fn get_number_of_variable_dependencies3<M: Model>(
    c: fmi3Instance,
    dependent: fmi3ValueReference,
    n: *mut usize,
) -> fmi3Status {
    const F: Func = Func::GetNumberOfVariableDependencies;
    // SAFETY: see the function's contract.
    unsafe {
        with_instance_of::<M>(S3, c, F, |inst| {
            let out = array_arg!(inst, F, slice_mut(n, 1), "nDependencies", "size_t");
            match inst.variable_dependencies3(F, dependent) {
                Ok(rows) => {
                    out[0] = rows.len();
                    Status::Ok
                }
                Err(s) => s,
            }
        })
    }
}

/// `fmi3GetVariableDependencies`: every Known the dependent depends on, element by
/// element (1-based element indices; 0 for a scalar), all of kind `fmi3Dependent`.
///
/// # Safety
/// `c` as in [`with_instance_of`]; each array NULL or `n` writable elements.
pub unsafe fn get_variable_dependencies3<M: Model>(
    c: fmi3Instance,
    dependent: fmi3ValueReference,
    element_of_dependent: *mut usize,
    independents: *mut fmi3ValueReference,
    element_of_independents: *mut usize,
    kinds: *mut fmi3DependencyKind,
    n: usize,
) -> fmi3Status {
    const F: Func = Func::GetVariableDependencies;
    // SAFETY: see the function's contract.
    unsafe {
        with_instance_of::<M>(S3, c, F, |inst| {
            let e_dep = array_arg!(inst, F, slice_mut(element_of_dependent, n), "elementIndicesOfDependent", "size_t");
            let ind = array_arg!(inst, F, slice_mut(independents, n), "independents", "fmi3ValueReference");
            let e_ind =
                array_arg!(inst, F, slice_mut(element_of_independents, n), "elementIndicesOfIndependents", "size_t");
            let kind = array_arg!(inst, F, slice_mut(kinds, n), "dependencyKinds", "fmi3DependencyKind");
            match inst.variable_dependencies3(F, dependent) {
                Ok(rows) if rows.len() == n => {
                    for (i, r) in rows.iter().enumerate() {
                        e_dep[i] = r.element_of_dependent;
                        ind[i] = r.independent;
                        e_ind[i] = r.element_of_independent;
                        kind[i] = FMI3_DEPENDENT;
                    }
                    Status::Ok
                }
                Ok(rows) => inst.refuse(
                    F,
                    &format!(
                        "argument nDependencies = {n} is not the number of dependencies of {dependent} ({}, as fmi3GetNumberOfVariableDependencies returns)",
                        rows.len()
                    ),
                ),
                Err(s) => s,
            }
        })
    }
}

// ---- derivatives ----------------------------------------------------------------------------

/// `fmi3GetDirectionalDerivative`: Unknowns and Knowns by FMI 3.0 value reference (arrays
/// whole), `seed` and `sensitivity` element by element.
///
/// # Safety
/// `c` as in [`with_instance_of`]; each array NULL or of its length.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_directional_derivative3<M: Model>(
    c: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const fmi3ValueReference,
    n_knowns: usize,
    seed: *const fmi3Float64,
    n_seed: usize,
    sensitivity: *mut fmi3Float64,
    n_sensitivity: usize,
) -> fmi3Status {
    const F: Func = Func::GetDirectionalDerivative;
    // SAFETY: see the function's contract.
    unsafe {
        with_instance_of::<M>(S3, c, F, |inst| {
            if let Err(s) = inst.call_guard(F) {
                return s;
            }
            let u = array_arg!(inst, F, slice(unknowns, n_unknowns), "unknowns", "fmi3ValueReference");
            let k = array_arg!(inst, F, slice(knowns, n_knowns), "knowns", "fmi3ValueReference");
            let seed = array_arg!(inst, F, slice(seed, n_seed), "seed", "fmi3Float64");
            let out = array_arg!(inst, F, slice_mut(sensitivity, n_sensitivity), "sensitivity", "fmi3Float64");
            inst.get_directional_derivative3(u, k, seed, out)
        })
    }
}

// ---- stepping and events --------------------------------------------------------------------

/// `fmi3DoStep`: every out argument is written, also when the step is refused.
///
/// # Safety
/// `c` as in [`with_instance_of`]; each out pointer NULL or writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step3<M: Model>(
    c: fmi3Instance,
    t: fmi3Float64,
    h: fmi3Float64,
    _no_set_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    const F: Func = Func::DoStep;
    // SAFETY: see the function's contract.
    unsafe {
        with_instance_of::<M>(S3, c, F, |inst| {
            let ev = array_arg!(inst, F, slice_mut(event_handling_needed, 1), "eventHandlingNeeded", "fmi3Boolean");
            let term = array_arg!(inst, F, slice_mut(terminate_simulation, 1), "terminateSimulation", "fmi3Boolean");
            let early = array_arg!(inst, F, slice_mut(early_return, 1), "earlyReturn", "fmi3Boolean");
            let last = array_arg!(inst, F, slice_mut(last_successful_time, 1), "lastSuccessfulTime", "fmi3Float64");
            let (s, r) = inst.do_step3(t, h);
            ev[0] = r.event_handling_needed;
            term[0] = r.terminate_simulation;
            early[0] = r.early_return;
            last[0] = r.last_successful_time;
            s
        })
    }
}

/// `fmi3UpdateDiscreteStates`: every out argument is written on success.
///
/// # Safety
/// `c` as in [`with_instance_of`]; each out pointer NULL or writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn update_discrete_states3<M: Model>(
    c: fmi3Instance,
    discrete_states_need_update: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    nominals_changed: *mut fmi3Boolean,
    values_changed: *mut fmi3Boolean,
    next_event_time_defined: *mut fmi3Boolean,
    next_event_time: *mut fmi3Float64,
) -> fmi3Status {
    const F: Func = Func::UpdateDiscreteStates;
    // SAFETY: see the function's contract.
    unsafe {
        with_instance_of::<M>(S3, c, F, |inst| {
            if let Err(s) = inst.call_guard(F) {
                return s;
            }
            let need = array_arg!(
                inst,
                F,
                slice_mut(discrete_states_need_update, 1),
                "discreteStatesNeedUpdate",
                "fmi3Boolean"
            );
            let term = array_arg!(inst, F, slice_mut(terminate_simulation, 1), "terminateSimulation", "fmi3Boolean");
            let nom =
                array_arg!(inst, F, slice_mut(nominals_changed, 1), "nominalsOfContinuousStatesChanged", "fmi3Boolean");
            let val =
                array_arg!(inst, F, slice_mut(values_changed, 1), "valuesOfContinuousStatesChanged", "fmi3Boolean");
            let def = array_arg!(inst, F, slice_mut(next_event_time_defined, 1), "nextEventTimeDefined", "fmi3Boolean");
            let next = array_arg!(inst, F, slice_mut(next_event_time, 1), "nextEventTime", "fmi3Float64");
            match inst.update_discrete_states() {
                Ok(e) => {
                    need[0] = e.new_discrete_states_needed;
                    term[0] = e.terminate_simulation;
                    nom[0] = e.nominals_of_continuous_states_changed;
                    val[0] = e.values_of_continuous_states_changed;
                    def[0] = e.next_event_time_defined;
                    next[0] = e.next_event_time;
                    Status::Ok
                }
                Err(s) => s,
            }
        })
    }
}

/// `fmi3GetNumberOfContinuousStates` and `fmi3GetNumberOfEventIndicators`.
///
/// # Safety
/// `c` as in [`with_instance_of`]; `n` NULL or writable.
pub unsafe fn get_number_of3<M: Model>(c: fmi3Instance, f: Func, n: *mut usize) -> fmi3Status {
    // SAFETY: see the function's contract.
    unsafe {
        with_instance_of::<M>(S3, c, f, |inst| {
            if let Err(s) = inst.call_guard(f) {
                return s;
            }
            let arg = if f == Func::GetNumberOfEventIndicators { "nEventIndicators" } else { "nContinuousStates" };
            let out = array_arg!(inst, f, slice_mut(n, 1), arg, "size_t");
            out[0] = match f {
                Func::GetNumberOfEventIndicators => inst.number_of_event_indicators(),
                _ => inst.number_of_states(),
            };
            Status::Ok
        })
    }
}
