//! [`export_fmi3!`](crate::export_fmi3): the macro that defines, in a model crate, every
//! function of FMI 3.0's `fmi3Functions.h` as a thin `extern "C"` wrapper around
//! [`super::wrappers3`] (and the shared wrappers, called with
//! [`Standard::Fmi3`](crate::instance::Standard::Fmi3), where both standards have the
//! function). FMPy refuses an FMU that lacks any of them; the functions of a
//! capability this FMU does not declare (clocks, Configuration Mode, Scheduled Execution,
//! adjoint derivatives) are refused with the reason.

/// Defines every FMI 3.0 function for the model type `$model` in a module `fmi3_exports`,
/// beside the FMI 2.0 ones of [`export_fmi2!`](crate::export_fmi2) (the same library
/// serves both standards: the symbols do not overlap). Same forms and the same
/// `unmangled_if` rule as `export_fmi2!`.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        $crate::export_fmi3!($model, unmangled_if = all());
    };
    ($model:ty, unmangled_if = $unmangled:meta) => {
        pub mod fmi3_exports {
            // The only `unsafe` a model crate contains besides `fmi2_exports`: `extern "C"`
            // signatures, the `unsafe(no_mangle)` attribute and one `unsafe { .. }` call per
            // function into `fmu_runtime::ffi`, whose bodies check the host's pointers.
            #![allow(unsafe_code)]
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::*;
            use $crate::ffi::*;
            use $crate::instance::{Func, OtherType, Standard};
            type M = $model;

            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub extern "C" fn fmi3GetVersion() -> fmi3String {
                get_version3()
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3SetDebugLogging(c: fmi3Instance, on: fmi3Boolean, n: usize, cats: *const fmi3String) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { set_debug_logging::<M>(Standard::Fmi3, c, on, n, cats) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(name: fmi3String, token: fmi3String, res: fmi3String, visible: fmi3Boolean, logging_on: fmi3Boolean, env: fmi3InstanceEnvironment, log: fmi3LogMessageCallback) -> fmi3Instance {
                #[cfg($unmangled)]
                quiet_panics();
                // SAFETY: the host's pointers, checked inside.
                unsafe { instantiate_model_exchange3::<M>(name, token, res, visible, logging_on, env, log) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(name: fmi3String, token: fmi3String, res: fmi3String, visible: fmi3Boolean, logging_on: fmi3Boolean, event_mode_used: fmi3Boolean, early_return_allowed: fmi3Boolean, required: *const fmi3ValueReference, n_required: usize, env: fmi3InstanceEnvironment, log: fmi3LogMessageCallback, intermediate: fmi3IntermediateUpdateCallback) -> fmi3Instance {
                #[cfg($unmangled)]
                quiet_panics();
                // SAFETY: the host's pointers, checked inside.
                unsafe { instantiate_co_simulation3::<M>(name, token, res, visible, logging_on, event_mode_used, early_return_allowed, required, n_required, env, log, intermediate) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub extern "C" fn fmi3InstantiateScheduledExecution(_name: fmi3String, _token: fmi3String, _res: fmi3String, _visible: fmi3Boolean, _logging_on: fmi3Boolean, env: fmi3InstanceEnvironment, log: fmi3LogMessageCallback, _clock_update: fmi3ClockUpdateCallback, _lock: fmi3LockPreemptionCallback, _unlock: fmi3UnlockPreemptionCallback) -> fmi3Instance {
                instantiate_scheduled_execution3::<M>(env, log)
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3FreeInstance(c: fmi3Instance) {
                // SAFETY: the host's pointers, checked inside.
                unsafe { free_instance::<M>(c) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(c: fmi3Instance, tol_defined: fmi3Boolean, tol: fmi3Float64, start: fmi3Float64, stop_defined: fmi3Boolean, stop: fmi3Float64) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { enter_initialization_mode3::<M>(c, tol_defined, tol, start, stop_defined, stop) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(c: fmi3Instance) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { simple::<M>(Standard::Fmi3, c, Func::ExitInitializationMode) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3EnterEventMode(c: fmi3Instance) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { simple::<M>(Standard::Fmi3, c, Func::EnterEventMode) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3Terminate(c: fmi3Instance) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { simple::<M>(Standard::Fmi3, c, Func::Terminate) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3Reset(c: fmi3Instance) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { simple::<M>(Standard::Fmi3, c, Func::Reset) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(c: fmi3Instance) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { simple::<M>(Standard::Fmi3, c, Func::EnterContinuousTimeMode) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3GetFloat64(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, values: *mut fmi3Float64, n: usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_float64_3::<M>(c, vr, nvr, values, n) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3SetFloat64(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, values: *const fmi3Float64, n: usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { set_float64_3::<M>(c, vr, nvr, values, n) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3GetInt32(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, values: *mut fmi3Int32, n: usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_int32_3::<M>(c, vr, nvr, values, n) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3SetInt32(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, values: *const fmi3Int32, n: usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { set_int32_3::<M>(c, vr, nvr, values, n) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3GetBoolean(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, values: *mut fmi3Boolean, n: usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_boolean3::<M>(c, vr, nvr, values, n) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3SetBoolean(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, values: *const fmi3Boolean, n: usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { set_boolean3::<M>(c, vr, nvr, values.cast::<fmi3BooleanByte>(), n) }
            }
            // The nine other types of one shape: values of `fmi3<T>`, one per element.
            $crate::fmi3_other_type_shims!($unmangled;
                Float32 fmi3GetFloat32 fmi3SetFloat32 fmi3Float32,
                Int8 fmi3GetInt8 fmi3SetInt8 fmi3Int8,
                UInt8 fmi3GetUInt8 fmi3SetUInt8 fmi3UInt8,
                Int16 fmi3GetInt16 fmi3SetInt16 fmi3Int16,
                UInt16 fmi3GetUInt16 fmi3SetUInt16 fmi3UInt16,
                UInt32 fmi3GetUInt32 fmi3SetUInt32 fmi3UInt32,
                Int64 fmi3GetInt64 fmi3SetInt64 fmi3Int64,
                UInt64 fmi3GetUInt64 fmi3SetUInt64 fmi3UInt64,
                String fmi3GetString fmi3SetString fmi3String,
            );
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3GetBinary(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _sizes: *mut usize, values: *mut fmi3Binary, n: usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { other_type3::<M>(c, Func::GetOther(OtherType::Binary), OtherType::Binary, vr, nvr, values.cast_const().cast(), n, (size_of::<fmi3Binary>(), align_of::<fmi3Binary>())) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3SetBinary(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _sizes: *const usize, values: *const fmi3Binary, n: usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { other_type3::<M>(c, Func::SetOther(OtherType::Binary), OtherType::Binary, vr, nvr, values.cast(), n, (size_of::<fmi3Binary>(), align_of::<fmi3Binary>())) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3GetClock(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, values: *mut fmi3Clock) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { other_type3::<M>(c, Func::GetOther(OtherType::Clock), OtherType::Clock, vr, nvr, values.cast_const().cast(), nvr, (size_of::<fmi3Clock>(), align_of::<fmi3Clock>())) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3SetClock(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, values: *const fmi3Clock) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { other_type3::<M>(c, Func::SetOther(OtherType::Clock), OtherType::Clock, vr, nvr, values.cast(), nvr, (size_of::<fmi3Clock>(), align_of::<fmi3Clock>())) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(c: fmi3Instance, vr: fmi3ValueReference, n: *mut usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_number_of_variable_dependencies3::<M>(c, vr, n) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(c: fmi3Instance, dependent: fmi3ValueReference, e_dep: *mut usize, independents: *mut fmi3ValueReference, e_ind: *mut usize, kinds: *mut fmi3DependencyKind, n: usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_variable_dependencies3::<M>(c, dependent, e_dep, independents, e_ind, kinds, n) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3GetFMUState(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_fmu_state::<M>(Standard::Fmi3, c, s) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3SetFMUState(c: fmi3Instance, s: fmi3FMUState) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { set_fmu_state::<M>(Standard::Fmi3, c, s) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3FreeFMUState(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { free_fmu_state::<M>(Standard::Fmi3, c, s) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(c: fmi3Instance, s: fmi3FMUState, size: *mut usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { serialized_fmu_state_size::<M>(Standard::Fmi3, c, s, size) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3SerializeFMUState(c: fmi3Instance, s: fmi3FMUState, bytes: *mut fmi3Byte, size: usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { serialize_fmu_state::<M>(Standard::Fmi3, c, s, bytes.cast(), size) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(c: fmi3Instance, bytes: *const fmi3Byte, size: usize, s: *mut fmi3FMUState) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { deserialize_fmu_state::<M>(Standard::Fmi3, c, bytes.cast(), size, s) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(c: fmi3Instance, unknowns: *const fmi3ValueReference, n_unknowns: usize, knowns: *const fmi3ValueReference, n_knowns: usize, seed: *const fmi3Float64, n_seed: usize, sensitivity: *mut fmi3Float64, n_sensitivity: usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_directional_derivative3::<M>(c, unknowns, n_unknowns, knowns, n_knowns, seed, n_seed, sensitivity, n_sensitivity) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(c: fmi3Instance, _unknowns: *const fmi3ValueReference, _n_unknowns: usize, _knowns: *const fmi3ValueReference, _n_knowns: usize, _seed: *const fmi3Float64, _n_seed: usize, _sensitivity: *mut fmi3Float64, _n_sensitivity: usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { unsupported::<M>(Standard::Fmi3, c, Func::GetAdjointDerivative, "providesAdjointDerivatives is false (the derivatives of this FMU are forward-mode: use fmi3GetDirectionalDerivative)") }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(c: fmi3Instance) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { unsupported::<M>(Standard::Fmi3, c, Func::EnterConfigurationMode, "this FMU has no structural parameters, so no Configuration Mode") }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(c: fmi3Instance) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { unsupported::<M>(Standard::Fmi3, c, Func::ExitConfigurationMode, "this FMU has no structural parameters, so no Configuration Mode") }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _intervals: *mut fmi3Float64, _qualifiers: *mut u32) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { unsupported::<M>(Standard::Fmi3, c, Func::Clocks("fmi3GetIntervalDecimal"), "this FMU has no clocks") }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3GetIntervalFraction(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _counters: *mut fmi3UInt64, _resolutions: *mut fmi3UInt64, _qualifiers: *mut u32) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { unsupported::<M>(Standard::Fmi3, c, Func::Clocks("fmi3GetIntervalFraction"), "this FMU has no clocks") }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _shifts: *mut fmi3Float64) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { unsupported::<M>(Standard::Fmi3, c, Func::Clocks("fmi3GetShiftDecimal"), "this FMU has no clocks") }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3GetShiftFraction(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _counters: *mut fmi3UInt64, _resolutions: *mut fmi3UInt64) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { unsupported::<M>(Standard::Fmi3, c, Func::Clocks("fmi3GetShiftFraction"), "this FMU has no clocks") }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3SetIntervalDecimal(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _intervals: *const fmi3Float64) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { unsupported::<M>(Standard::Fmi3, c, Func::Clocks("fmi3SetIntervalDecimal"), "this FMU has no clocks") }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3SetIntervalFraction(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _counters: *const fmi3UInt64, _resolutions: *const fmi3UInt64) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { unsupported::<M>(Standard::Fmi3, c, Func::Clocks("fmi3SetIntervalFraction"), "this FMU has no clocks") }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3SetShiftDecimal(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _shifts: *const fmi3Float64) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { unsupported::<M>(Standard::Fmi3, c, Func::Clocks("fmi3SetShiftDecimal"), "this FMU has no clocks") }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3SetShiftFraction(c: fmi3Instance, _vr: *const fmi3ValueReference, _n: usize, _counters: *const fmi3UInt64, _resolutions: *const fmi3UInt64) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { unsupported::<M>(Standard::Fmi3, c, Func::Clocks("fmi3SetShiftFraction"), "this FMU has no clocks") }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(c: fmi3Instance) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { unsupported::<M>(Standard::Fmi3, c, Func::EvaluateDiscreteStates, "providesEvaluateDiscreteStates is false (this FMU has no clocks)") }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(c: fmi3Instance, need: *mut fmi3Boolean, term: *mut fmi3Boolean, nominals: *mut fmi3Boolean, values: *mut fmi3Boolean, defined: *mut fmi3Boolean, next: *mut fmi3Float64) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { update_discrete_states3::<M>(c, need, term, nominals, values, defined, next) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(c: fmi3Instance, _no_set_prior: fmi3Boolean, enter: *mut fmi3Boolean, term: *mut fmi3Boolean) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { completed_integrator_step::<M, fmi3Boolean>(Standard::Fmi3, c, enter, term) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3SetTime(c: fmi3Instance, t: fmi3Float64) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { set_time::<M>(Standard::Fmi3, c, t) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3SetContinuousStates(c: fmi3Instance, x: *const fmi3Float64, n: usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { set_continuous_states::<M>(Standard::Fmi3, c, x, n) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(c: fmi3Instance, out: *mut fmi3Float64, n: usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_real_vector::<M>(Standard::Fmi3, c, Func::GetDerivatives, out, n) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3GetEventIndicators(c: fmi3Instance, out: *mut fmi3Float64, n: usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_real_vector::<M>(Standard::Fmi3, c, Func::GetEventIndicators, out, n) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3GetContinuousStates(c: fmi3Instance, out: *mut fmi3Float64, n: usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_real_vector::<M>(Standard::Fmi3, c, Func::GetContinuousStates, out, n) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(c: fmi3Instance, out: *mut fmi3Float64, n: usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_real_vector::<M>(Standard::Fmi3, c, Func::GetNominalsOfContinuousStates, out, n) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(c: fmi3Instance, n: *mut usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_number_of3::<M>(c, Func::GetNumberOfEventIndicators, n) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(c: fmi3Instance, n: *mut usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { get_number_of3::<M>(c, Func::GetNumberOfContinuousStates, n) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3EnterStepMode(c: fmi3Instance) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { unsupported::<M>(Standard::Fmi3, c, Func::EnterStepMode, "hasEventMode is false: a Co-Simulation instance of this FMU is never in Event Mode, and fmi3ExitInitializationMode enters Step Mode") }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(c: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize, _orders: *const fmi3Int32, _values: *mut fmi3Float64, _n: usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { unsupported::<M>(Standard::Fmi3, c, Func::GetOutputDerivatives, "maxOutputDerivativeOrder is 0") }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn fmi3DoStep(c: fmi3Instance, t: fmi3Float64, h: fmi3Float64, no_set_prior: fmi3Boolean, event: *mut fmi3Boolean, term: *mut fmi3Boolean, early: *mut fmi3Boolean, last: *mut fmi3Float64) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { do_step3::<M>(c, t, h, no_set_prior, event, term, early, last) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(c: fmi3Instance, _clock: fmi3ValueReference, _t: fmi3Float64) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { unsupported::<M>(Standard::Fmi3, c, Func::ActivateModelPartition, "this FMU declares no ScheduledExecution interface") }
            }

            /// This model's functions as the FMI 3.0 function table, for masters in the
            /// same process (tests, fuzz targets). Building it makes the compiler check
            /// every export against the table's signature.
            pub const FUNCTIONS: Functions3 = Functions3 {
                get_version: fmi3GetVersion,
                set_debug_logging: fmi3SetDebugLogging,
                instantiate_model_exchange: fmi3InstantiateModelExchange,
                instantiate_co_simulation: fmi3InstantiateCoSimulation,
                instantiate_scheduled_execution: fmi3InstantiateScheduledExecution,
                free_instance: fmi3FreeInstance,
                enter_initialization_mode: fmi3EnterInitializationMode,
                exit_initialization_mode: fmi3ExitInitializationMode,
                enter_event_mode: fmi3EnterEventMode,
                terminate: fmi3Terminate,
                reset: fmi3Reset,
                get_float32: fmi3GetFloat32,
                get_float64: fmi3GetFloat64,
                get_int8: fmi3GetInt8,
                get_uint8: fmi3GetUInt8,
                get_int16: fmi3GetInt16,
                get_uint16: fmi3GetUInt16,
                get_int32: fmi3GetInt32,
                get_uint32: fmi3GetUInt32,
                get_int64: fmi3GetInt64,
                get_uint64: fmi3GetUInt64,
                get_boolean: fmi3GetBoolean,
                get_string: fmi3GetString,
                get_binary: fmi3GetBinary,
                get_clock: fmi3GetClock,
                set_float32: fmi3SetFloat32,
                set_float64: fmi3SetFloat64,
                set_int8: fmi3SetInt8,
                set_uint8: fmi3SetUInt8,
                set_int16: fmi3SetInt16,
                set_uint16: fmi3SetUInt16,
                set_int32: fmi3SetInt32,
                set_uint32: fmi3SetUInt32,
                set_int64: fmi3SetInt64,
                set_uint64: fmi3SetUInt64,
                set_boolean: fmi3SetBoolean,
                set_string: fmi3SetString,
                set_binary: fmi3SetBinary,
                set_clock: fmi3SetClock,
                get_number_of_variable_dependencies: fmi3GetNumberOfVariableDependencies,
                get_variable_dependencies: fmi3GetVariableDependencies,
                get_fmu_state: fmi3GetFMUState,
                set_fmu_state: fmi3SetFMUState,
                free_fmu_state: fmi3FreeFMUState,
                serialized_fmu_state_size: fmi3SerializedFMUStateSize,
                serialize_fmu_state: fmi3SerializeFMUState,
                deserialize_fmu_state: fmi3DeserializeFMUState,
                get_directional_derivative: fmi3GetDirectionalDerivative,
                get_adjoint_derivative: fmi3GetAdjointDerivative,
                enter_configuration_mode: fmi3EnterConfigurationMode,
                exit_configuration_mode: fmi3ExitConfigurationMode,
                get_interval_decimal: fmi3GetIntervalDecimal,
                get_interval_fraction: fmi3GetIntervalFraction,
                get_shift_decimal: fmi3GetShiftDecimal,
                get_shift_fraction: fmi3GetShiftFraction,
                set_interval_decimal: fmi3SetIntervalDecimal,
                set_interval_fraction: fmi3SetIntervalFraction,
                set_shift_decimal: fmi3SetShiftDecimal,
                set_shift_fraction: fmi3SetShiftFraction,
                evaluate_discrete_states: fmi3EvaluateDiscreteStates,
                update_discrete_states: fmi3UpdateDiscreteStates,
                enter_continuous_time_mode: fmi3EnterContinuousTimeMode,
                completed_integrator_step: fmi3CompletedIntegratorStep,
                set_time: fmi3SetTime,
                set_continuous_states: fmi3SetContinuousStates,
                get_continuous_state_derivatives: fmi3GetContinuousStateDerivatives,
                get_event_indicators: fmi3GetEventIndicators,
                get_continuous_states: fmi3GetContinuousStates,
                get_nominals_of_continuous_states: fmi3GetNominalsOfContinuousStates,
                get_number_of_event_indicators: fmi3GetNumberOfEventIndicators,
                get_number_of_continuous_states: fmi3GetNumberOfContinuousStates,
                enter_step_mode: fmi3EnterStepMode,
                get_output_derivatives: fmi3GetOutputDerivatives,
                do_step: fmi3DoStep,
                activate_model_partition: fmi3ActivateModelPartition,
            };
        }
    };
}

/// The getter and setter of each FMI 3.0 type this FMU has no variable of, for the types
/// whose functions share one signature (`values` of `n` elements of `$ty`): both refuse
/// through [`other_type3`](crate::ffi::other_type3) with the reason. Used by
/// [`export_fmi3!`](crate::export_fmi3) only, inside its `fmi3_exports` module.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_other_type_shims {
    ($unmangled:meta; $($kind:ident $get:ident $set:ident $ty:ty,)*) => {
        $(
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn $get(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, values: *mut $ty, n: usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { other_type3::<M>(c, Func::GetOther(OtherType::$kind), OtherType::$kind, vr, nvr, values.cast_const().cast(), n, (size_of::<$ty>(), align_of::<$ty>())) }
            }
            #[cfg_attr($unmangled, unsafe(no_mangle))]
            pub unsafe extern "C" fn $set(c: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, values: *const $ty, n: usize) -> fmi3Status {
                // SAFETY: the host's pointers, checked inside.
                unsafe { other_type3::<M>(c, Func::SetOther(OtherType::$kind), OtherType::$kind, vr, nvr, values.cast(), n, (size_of::<$ty>(), align_of::<$ty>())) }
            }
        )*
    };
}
