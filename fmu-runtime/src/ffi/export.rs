//! [`export_fmi2!`](crate::export_fmi2): the macro that defines, in a model crate, every
//! FMI 2.0 function as a thin `extern "C"` wrapper around [`super::wrappers`].

/// Defines every FMI 2.0 function for the model type `$model` in a module `fmi2_exports`.
/// Use once, at the root of a model crate.
///
/// The generated module carries `#![allow(unsafe_code)]`, so a model crate can
/// `#![deny(unsafe_code)]` at its root (not `forbid`, which no inner `allow` can lift): the
/// module's `extern "C"` functions, each one `unsafe` call into [`crate::ffi`], are then the
/// crate's only `unsafe`.
///
/// - `export_fmi2!(Model)`: the functions are `#[no_mangle]`, i.e. the `fmi2*` symbols of
///   whatever links the crate. Only for a crate that is nothing but a `cdylib` (the
///   benchmarks' do-nothing FMUs).
/// - `export_fmi2!(Model, unmangled_if = <cfg predicate>)`, e.g.
///   `unmangled_if = feature = "export-symbols"`: `#[no_mangle]` only where the predicate
///   holds in the invoking crate; elsewhere the same `extern "C"` functions have mangled
///   names (callable as `crate::fmi2_exports::fmi2DoStep`, as the tests and fuzz targets
///   do). A model crate that is also linked as an rlib must use this form: two rlibs that
///   both define unmangled `fmi2GetReal` and the rest give any binary that links both one
///   definition per symbol, picked by the linker, so calls through one crate's path would
///   run the other model. `packaging` enables the feature only in the build of the
///   `cdylib` it packages (see `packaging::cargo::build_libraries`).
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        $crate::export_fmi2!($model, unmangled_if = all());
    };
    ($model:ty, unmangled_if = $unmangled:meta) => {
        pub mod fmi2_exports {
            // The only `unsafe` a model crate contains: `extern "C"` signatures, the
            // `unsafe(no_mangle)` attribute and one `unsafe { .. }` call per function into
            // `fmu_runtime::ffi`, whose bodies check the host's pointers. A model crate
            // denies `unsafe_code` at its root; this module allows it for itself only.
            #![allow(unsafe_code)]
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::*;
            use $crate::ffi::*;
            use $crate::instance::{Func, Standard};
            type M = $model;

            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub extern "C" fn fmi2GetTypesPlatform() -> fmi2String {
                get_types_platform()
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub extern "C" fn fmi2GetVersion() -> fmi2String {
                get_version()
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                cats: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { set_debug_logging::<M>(Standard::Fmi2, c, on != fmi2False, n, cats) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                ty: fmi2Type,
                guid: fmi2String,
                res: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging_on: fmi2Boolean,
            ) -> fmi2Component {
                #[cfg($unmangled)]
                quiet_panics();
                // SAFETY: the host's pointers, checked inside.
                unsafe { instantiate::<M>(name, ty, guid, res, functions, visible, logging_on) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                // SAFETY: the host's pointer, checked inside.
                unsafe { free_instance::<M>(c) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tol_defined: fmi2Boolean,
                tol: fmi2Real,
                start: fmi2Real,
                stop_defined: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the host's pointer, checked inside.
                unsafe { setup_experiment::<M>(c, tol_defined, tol, start, stop_defined, stop) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the host's pointer, checked inside.
                unsafe { simple::<M>(Standard::Fmi2, c, Func::EnterInitializationMode) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the host's pointer, checked inside.
                unsafe { simple::<M>(Standard::Fmi2, c, Func::ExitInitializationMode) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                // SAFETY: the host's pointer, checked inside.
                unsafe { simple::<M>(Standard::Fmi2, c, Func::Terminate) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                // SAFETY: the host's pointer, checked inside.
                unsafe { simple::<M>(Standard::Fmi2, c, Func::Reset) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_real::<M>(c, vr, n, v) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_integer::<M>(c, vr, n, v) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_boolean::<M>(c, vr, n, v) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_string::<M>(c, vr, n, v) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { set_real::<M>(c, vr, n, v) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { set_integer::<M>(c, vr, n, v) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { set_boolean::<M>(c, vr, n, v) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { set_string::<M>(c, vr, n, v) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_fmu_state::<M>(Standard::Fmi2, c, s) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { set_fmu_state::<M>(Standard::Fmi2, c, s) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { free_fmu_state::<M>(Standard::Fmi2, c, s) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                s: fmi2FMUstate,
                n: *mut usize,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { serialized_fmu_state_size::<M>(Standard::Fmi2, c, s, n) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                b: *mut fmi2Byte,
                n: usize,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { serialize_fmu_state::<M>(Standard::Fmi2, c, s, b, n) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                b: *const fmi2Byte,
                n: usize,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { deserialize_fmu_state::<M>(Standard::Fmi2, c, b, n, s) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                unknowns: *const fmi2ValueReference,
                n_unknown: usize,
                knowns: *const fmi2ValueReference,
                n_known: usize,
                dv_known: *const fmi2Real,
                dv_unknown: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe {
                    get_directional_derivative::<M>(c, unknowns, n_unknown, knowns, n_known, dv_known, dv_unknown)
                }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _v: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the host's pointer, checked inside.
                unsafe {
                    unsupported::<M>(
                        Standard::Fmi2,
                        c,
                        Func::SetRealInputDerivatives,
                        "canInterpolateInputs is false: inputs are held over a step",
                    )
                }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the host's pointer, checked inside.
                unsafe {
                    unsupported::<M>(Standard::Fmi2, c, Func::GetOutputDerivatives, "maxOutputDerivativeOrder is 0")
                }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                no_set_prior: fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the host's pointer, checked inside.
                unsafe { do_step::<M>(c, t, h, no_set_prior) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                // SAFETY: the host's pointer, checked inside.
                unsafe { simple::<M>(Standard::Fmi2, c, Func::CancelStep) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Status,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_other_status::<M, fmi2Status>(c, Func::GetStatus, k, v, "fmi2Status") }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_real_status::<M>(c, k, v) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_other_status::<M, fmi2Integer>(c, Func::GetIntegerStatus, k, v, "fmi2Integer") }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_boolean_status::<M>(c, k, v) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_other_status::<M, fmi2String>(c, Func::GetStringStatus, k, v, "fmi2String") }
            }

            // Model Exchange: a Co-Simulation-only model refuses each of these in its
            // instances (the state machine's interface check), with a log line; they are
            // exported anyway so that loaders which resolve every FMI 2 symbol accept the
            // library (FMPy#735, PyFMI#240).
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the host's pointer, checked inside.
                unsafe { simple::<M>(Standard::Fmi2, c, Func::EnterEventMode) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(c: fmi2Component, e: *mut fmi2EventInfo) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { new_discrete_states::<M>(c, e) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the host's pointer, checked inside.
                unsafe { simple::<M>(Standard::Fmi2, c, Func::EnterContinuousTimeMode) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: fmi2Component,
                _no_set_prior: fmi2Boolean,
                enter_event: *mut fmi2Boolean,
                terminate: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { completed_integrator_step::<M, fmi2Boolean>(Standard::Fmi2, c, enter_event, terminate) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, t: fmi2Real) -> fmi2Status {
                // SAFETY: the host's pointer, checked inside.
                unsafe { set_time::<M>(Standard::Fmi2, c, t) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2SetContinuousStates(
                c: fmi2Component,
                x: *const fmi2Real,
                n: usize,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { set_continuous_states::<M>(Standard::Fmi2, c, x, n) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2GetDerivatives(c: fmi2Component, dx: *mut fmi2Real, n: usize) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_real_vector::<M>(Standard::Fmi2, c, Func::GetDerivatives, dx, n) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2GetEventIndicators(
                c: fmi2Component,
                z: *mut fmi2Real,
                n: usize,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_real_vector::<M>(Standard::Fmi2, c, Func::GetEventIndicators, z, n) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2GetContinuousStates(
                c: fmi2Component,
                x: *mut fmi2Real,
                n: usize,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_real_vector::<M>(Standard::Fmi2, c, Func::GetContinuousStates, x, n) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: fmi2Component,
                x: *mut fmi2Real,
                n: usize,
            ) -> fmi2Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_real_vector::<M>(Standard::Fmi2, c, Func::GetNominalsOfContinuousStates, x, n) }
            }

            /// This model's functions as the standard's function table, for masters in the
            /// same process (tests, fuzz targets). Building it makes the compiler check
            /// every export against its `fmi2…TYPE`.
            pub const FUNCTIONS: Functions = Functions {
                get_types_platform: fmi2GetTypesPlatform,
                get_version: fmi2GetVersion,
                set_debug_logging: fmi2SetDebugLogging,
                instantiate: fmi2Instantiate,
                free_instance: fmi2FreeInstance,
                setup_experiment: fmi2SetupExperiment,
                enter_initialization_mode: fmi2EnterInitializationMode,
                exit_initialization_mode: fmi2ExitInitializationMode,
                terminate: fmi2Terminate,
                reset: fmi2Reset,
                get_real: fmi2GetReal,
                get_integer: fmi2GetInteger,
                get_boolean: fmi2GetBoolean,
                get_string: fmi2GetString,
                set_real: fmi2SetReal,
                set_integer: fmi2SetInteger,
                set_boolean: fmi2SetBoolean,
                set_string: fmi2SetString,
                get_fmu_state: fmi2GetFMUstate,
                set_fmu_state: fmi2SetFMUstate,
                free_fmu_state: fmi2FreeFMUstate,
                serialized_fmu_state_size: fmi2SerializedFMUstateSize,
                serialize_fmu_state: fmi2SerializeFMUstate,
                deserialize_fmu_state: fmi2DeSerializeFMUstate,
                get_directional_derivative: fmi2GetDirectionalDerivative,
                enter_event_mode: fmi2EnterEventMode,
                new_discrete_states: fmi2NewDiscreteStates,
                enter_continuous_time_mode: fmi2EnterContinuousTimeMode,
                completed_integrator_step: fmi2CompletedIntegratorStep,
                set_time: fmi2SetTime,
                set_continuous_states: fmi2SetContinuousStates,
                get_derivatives: fmi2GetDerivatives,
                get_event_indicators: fmi2GetEventIndicators,
                get_continuous_states: fmi2GetContinuousStates,
                get_nominals_of_continuous_states: fmi2GetNominalsOfContinuousStates,
                set_real_input_derivatives: fmi2SetRealInputDerivatives,
                get_real_output_derivatives: fmi2GetRealOutputDerivatives,
                do_step: fmi2DoStep,
                cancel_step: fmi2CancelStep,
                get_status: fmi2GetStatus,
                get_real_status: fmi2GetRealStatus,
                get_integer_status: fmi2GetIntegerStatus,
                get_boolean_status: fmi2GetBooleanStatus,
                get_string_status: fmi2GetStringStatus,
            };
        }
    };
}
