//! The FMI 3.0 function table ([`Functions3`]): all 75 functions of `fmi3Functions.h`,
//! the counterpart of FMI 2.0's [`Functions`](super::Functions).

use super::types3::*;

type I = fmi3Instance;
type S = fmi3Status;
type Vr = *const fmi3ValueReference;

/// `fmi3Get<T>` with `nValues` (every type but Binary and Clock).
type Getter3<T> = unsafe extern "C" fn(I, Vr, usize, *mut T, usize) -> S;
/// `fmi3Set<T>` with `nValues`.
type Setter3<T> = unsafe extern "C" fn(I, Vr, usize, *const T, usize) -> S;
/// `fmi3InstantiateCoSimulation`.
type InstantiateCoSimulation3 = unsafe extern "C" fn(
    fmi3String,
    fmi3String,
    fmi3String,
    fmi3Boolean,
    fmi3Boolean,
    fmi3Boolean,
    fmi3Boolean,
    Vr,
    usize,
    fmi3InstanceEnvironment,
    fmi3LogMessageCallback,
    fmi3IntermediateUpdateCallback,
) -> I;
/// `fmi3InstantiateModelExchange`.
type InstantiateModelExchange3 = unsafe extern "C" fn(
    fmi3String,
    fmi3String,
    fmi3String,
    fmi3Boolean,
    fmi3Boolean,
    fmi3InstanceEnvironment,
    fmi3LogMessageCallback,
) -> I;
/// `fmi3InstantiateScheduledExecution`.
type InstantiateScheduledExecution3 = unsafe extern "C" fn(
    fmi3String,
    fmi3String,
    fmi3String,
    fmi3Boolean,
    fmi3Boolean,
    fmi3InstanceEnvironment,
    fmi3LogMessageCallback,
    fmi3ClockUpdateCallback,
    fmi3LockPreemptionCallback,
    fmi3UnlockPreemptionCallback,
) -> I;
/// The directional and the adjoint derivative.
type Derivative3 = unsafe extern "C" fn(I, Vr, usize, Vr, usize, *const f64, usize, *mut f64, usize) -> S;
/// A function of one instance and nothing else.
type Simple3 = unsafe extern "C" fn(I) -> S;
/// The Model Exchange vector getters (`fmi3GetContinuousStates` and the rest).
type Vector3 = unsafe extern "C" fn(I, *mut f64, usize) -> S;

/// Every function of FMI 3.0's `fmi3Functions.h`, under the signatures this project's
/// libraries export them with: the one FMI 3.0 table, resolved from a library by the host
/// (`fmu_host::table::resolve3`) or taken from a linked model's `fmi3_exports::FUNCTIONS`
/// (tests, fuzz targets).
#[derive(Clone, Copy)]
pub struct Functions3 {
    pub get_version: unsafe extern "C" fn() -> fmi3String,
    pub set_debug_logging: unsafe extern "C" fn(I, fmi3Boolean, usize, *const fmi3String) -> S,
    pub instantiate_model_exchange: InstantiateModelExchange3,
    pub instantiate_co_simulation: InstantiateCoSimulation3,
    pub instantiate_scheduled_execution: InstantiateScheduledExecution3,
    pub free_instance: unsafe extern "C" fn(I),
    pub enter_initialization_mode: unsafe extern "C" fn(I, fmi3Boolean, f64, f64, fmi3Boolean, f64) -> S,
    pub exit_initialization_mode: Simple3,
    pub enter_event_mode: Simple3,
    pub terminate: Simple3,
    pub reset: Simple3,
    pub get_float32: Getter3<fmi3Float32>,
    pub get_float64: Getter3<fmi3Float64>,
    pub get_int8: Getter3<fmi3Int8>,
    pub get_uint8: Getter3<fmi3UInt8>,
    pub get_int16: Getter3<fmi3Int16>,
    pub get_uint16: Getter3<fmi3UInt16>,
    pub get_int32: Getter3<fmi3Int32>,
    pub get_uint32: Getter3<fmi3UInt32>,
    pub get_int64: Getter3<fmi3Int64>,
    pub get_uint64: Getter3<fmi3UInt64>,
    pub get_boolean: Getter3<fmi3Boolean>,
    pub get_string: Getter3<fmi3String>,
    pub get_binary: unsafe extern "C" fn(I, Vr, usize, *mut usize, *mut fmi3Binary, usize) -> S,
    pub get_clock: unsafe extern "C" fn(I, Vr, usize, *mut fmi3Clock) -> S,
    pub set_float32: Setter3<fmi3Float32>,
    pub set_float64: Setter3<fmi3Float64>,
    pub set_int8: Setter3<fmi3Int8>,
    pub set_uint8: Setter3<fmi3UInt8>,
    pub set_int16: Setter3<fmi3Int16>,
    pub set_uint16: Setter3<fmi3UInt16>,
    pub set_int32: Setter3<fmi3Int32>,
    pub set_uint32: Setter3<fmi3UInt32>,
    pub set_int64: Setter3<fmi3Int64>,
    pub set_uint64: Setter3<fmi3UInt64>,
    pub set_boolean: Setter3<fmi3Boolean>,
    pub set_string: Setter3<fmi3String>,
    pub set_binary: unsafe extern "C" fn(I, Vr, usize, *const usize, *const fmi3Binary, usize) -> S,
    pub set_clock: unsafe extern "C" fn(I, Vr, usize, *const fmi3Clock) -> S,
    pub get_number_of_variable_dependencies: unsafe extern "C" fn(I, fmi3ValueReference, *mut usize) -> S,
    pub get_variable_dependencies: unsafe extern "C" fn(
        I,
        fmi3ValueReference,
        *mut usize,
        *mut fmi3ValueReference,
        *mut usize,
        *mut fmi3DependencyKind,
        usize,
    ) -> S,
    pub get_fmu_state: unsafe extern "C" fn(I, *mut fmi3FMUState) -> S,
    pub set_fmu_state: unsafe extern "C" fn(I, fmi3FMUState) -> S,
    pub free_fmu_state: unsafe extern "C" fn(I, *mut fmi3FMUState) -> S,
    pub serialized_fmu_state_size: unsafe extern "C" fn(I, fmi3FMUState, *mut usize) -> S,
    pub serialize_fmu_state: unsafe extern "C" fn(I, fmi3FMUState, *mut fmi3Byte, usize) -> S,
    pub deserialize_fmu_state: unsafe extern "C" fn(I, *const fmi3Byte, usize, *mut fmi3FMUState) -> S,
    pub get_directional_derivative: Derivative3,
    pub get_adjoint_derivative: Derivative3,
    pub enter_configuration_mode: Simple3,
    pub exit_configuration_mode: Simple3,
    pub get_interval_decimal: unsafe extern "C" fn(I, Vr, usize, *mut f64, *mut u32) -> S,
    pub get_interval_fraction: unsafe extern "C" fn(I, Vr, usize, *mut u64, *mut u64, *mut u32) -> S,
    pub get_shift_decimal: unsafe extern "C" fn(I, Vr, usize, *mut f64) -> S,
    pub get_shift_fraction: unsafe extern "C" fn(I, Vr, usize, *mut u64, *mut u64) -> S,
    pub set_interval_decimal: unsafe extern "C" fn(I, Vr, usize, *const f64) -> S,
    pub set_interval_fraction: unsafe extern "C" fn(I, Vr, usize, *const u64, *const u64) -> S,
    pub set_shift_decimal: unsafe extern "C" fn(I, Vr, usize, *const f64) -> S,
    pub set_shift_fraction: unsafe extern "C" fn(I, Vr, usize, *const u64, *const u64) -> S,
    pub evaluate_discrete_states: Simple3,
    pub update_discrete_states: unsafe extern "C" fn(
        I,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut f64,
    ) -> S,
    pub enter_continuous_time_mode: Simple3,
    pub completed_integrator_step: unsafe extern "C" fn(I, fmi3Boolean, *mut fmi3Boolean, *mut fmi3Boolean) -> S,
    pub set_time: unsafe extern "C" fn(I, f64) -> S,
    pub set_continuous_states: unsafe extern "C" fn(I, *const f64, usize) -> S,
    pub get_continuous_state_derivatives: Vector3,
    pub get_event_indicators: Vector3,
    pub get_continuous_states: Vector3,
    pub get_nominals_of_continuous_states: Vector3,
    pub get_number_of_event_indicators: unsafe extern "C" fn(I, *mut usize) -> S,
    pub get_number_of_continuous_states: unsafe extern "C" fn(I, *mut usize) -> S,
    pub enter_step_mode: Simple3,
    pub get_output_derivatives: unsafe extern "C" fn(I, Vr, usize, *const fmi3Int32, *mut f64, usize) -> S,
    pub do_step: unsafe extern "C" fn(
        I,
        f64,
        f64,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut f64,
    ) -> S,
    pub activate_model_partition: unsafe extern "C" fn(I, fmi3ValueReference, f64) -> S,
}

/// The number of functions in [`Functions3`]: every function of `fmi3Functions.h`.
pub const FUNCTION_COUNT3: usize = 75;
