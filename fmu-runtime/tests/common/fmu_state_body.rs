// FMU state save/restore and serialization of a model through its exported C functions,
// called as Rust functions, with no logger callback (the `NullLogger` path: the messages
// themselves are checked by fmu-runtime's tests with a recording logger).
//
// Included (`include!`) by `fmu-plant/tests/fmu_state.rs` and
// `fmu-controller/tests/fmu_state.rs`, which bring into scope: the model's `fmi2_exports`
// functions used here, the model type `M`, `INSTANCE_NAME`, `MODEL_IDENTIFIER`, `N_STATES`,
// `VARIABLES`, and `output_vrs()`, `input_vrs()`, `input_at(step)` (the inputs set before
// each step of `run`), plus the imports below.

const OK: u32 = 0;
const ERROR: u32 = 3;
const H: f64 = 0.05;

/// An instance, freed on drop.
struct Fmu(fmi2Component);

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: a live component, freed once.
        unsafe { fmi2FreeInstance(self.0) }
    }
}

fn instantiate(name: &str) -> Fmu {
    let functions = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    };
    let name = CString::new(name).unwrap();
    let guid = CString::new(fmu_runtime::xml::guid::<M>()).unwrap();
    // SAFETY: valid strings and callbacks for the duration of the call.
    let c = unsafe { fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), null(), &functions, fmi2False, fmi2False) };
    assert!(!c.is_null());
    Fmu(c)
}

fn initialized() -> Fmu {
    let fmu = instantiate(INSTANCE_NAME);
    // SAFETY: a live component.
    unsafe {
        assert_eq!(fmi2SetupExperiment(fmu.0, fmi2True, 1e-6, 0.0, fmi2True, 60.0), OK);
        assert_eq!(fmi2EnterInitializationMode(fmu.0), OK);
        assert_eq!(fmi2ExitInitializationMode(fmu.0), OK);
    }
    fmu
}

/// Steps `k0..k0 + n` (time k H) with the inputs `input_at(k)` set before each step;
/// returns the bits of every output `output_vrs()` after every step.
fn run(c: fmi2Component, k0: usize, n: usize) -> Vec<u64> {
    let vrs = output_vrs();
    let inputs = input_vrs();
    let mut out = Vec::new();
    let mut y = vec![0.0; vrs.len()];
    for k in k0..k0 + n {
        let s = k as f64;
        let u = input_at(s);
        assert_eq!(u.len(), inputs.len());
        // SAFETY: a live component; arrays of the lengths passed.
        unsafe {
            assert_eq!(fmi2SetReal(c, inputs.as_ptr(), inputs.len(), u.as_ptr()), OK);
            assert_eq!(fmi2DoStep(c, s * H, H, fmi2True), OK, "step {k}");
            assert_eq!(fmi2GetReal(c, vrs.as_ptr(), vrs.len(), y.as_mut_ptr()), OK);
        }
        out.extend(y.iter().map(|x| x.to_bits()));
    }
    out
}

fn serialize(c: fmi2Component, s: fmi2FMUstate) -> Vec<u8> {
    let mut size = 0usize;
    // SAFETY: a live component and state; the buffer has `size` bytes.
    unsafe {
        assert_eq!(fmi2SerializedFMUstateSize(c, s, &mut size), OK);
        let mut buf = vec![0u8; size];
        assert_eq!(fmi2SerializeFMUstate(c, s, buf.as_mut_ptr().cast(), size), OK);
        buf
    }
}

#[test]
fn the_model_declares_both_capabilities() {
    let md = fmu_runtime::xml::model_description::<M>();
    assert!(md.contains("canGetAndSetFMUstate=\"true\""));
    assert!(md.contains("canSerializeFMUstate=\"true\""));
}

#[test]
fn run_save_run_restore_rerun_is_bit_identical() {
    let fmu = initialized();
    run(fmu.0, 0, 40);
    let mut s: fmi2FMUstate = null_mut();
    // SAFETY: a live component and a state it returned.
    unsafe {
        assert_eq!(fmi2GetFMUstate(fmu.0, &mut s), OK);
        let reference = run(fmu.0, 40, 60);
        assert_eq!(fmi2SetFMUstate(fmu.0, s), OK);
        assert_eq!(run(fmu.0, 40, 60), reference);
        // A reused FMUstate argument: overwritten in place, at t = 100 H.
        let first = s;
        assert_eq!(fmi2GetFMUstate(fmu.0, &mut s), OK);
        assert_eq!(s, first);
        let reference = run(fmu.0, 100, 20);
        assert_eq!(fmi2SetFMUstate(fmu.0, s), OK);
        assert_eq!(run(fmu.0, 100, 20), reference);
        assert_eq!(fmi2FreeFMUstate(fmu.0, &mut s), OK);
        assert!(s.is_null());
        assert_eq!(fmi2FreeFMUstate(fmu.0, &mut s), OK, "freeing NULL is a no-op");
    }
}

#[test]
fn a_serialized_state_continues_identically_in_a_fresh_instance() {
    let a = initialized();
    run(a.0, 0, 30);
    let mut s: fmi2FMUstate = null_mut();
    // SAFETY: live components and states they returned; buffers of the sizes passed.
    unsafe {
        assert_eq!(fmi2GetFMUstate(a.0, &mut s), OK);
        let bytes = serialize(a.0, s);
        let n = VARIABLES.len();
        let expected = 94 + 38 + MODEL_IDENTIFIER.len() + 8 * n + 8 * N_STATES;
        assert_eq!(bytes.len(), expected);
        assert_eq!(bytes.len(), fmu_runtime::instance::state::serialized_size::<M>(&fmu_runtime::xml::guid::<M>()));
        eprintln!("{MODEL_IDENTIFIER}: {n} variables, {N_STATES} states, serialized FMU state = {} bytes", bytes.len());
        let reference = run(a.0, 30, 50);

        // FMPy#304 / #811: into an instance that is only instantiated.
        let b = instantiate("fresh");
        let mut d: fmi2FMUstate = null_mut();
        assert_eq!(fmi2DeSerializeFMUstate(b.0, bytes.as_ptr().cast(), bytes.len(), &mut d), OK);
        assert_eq!(fmi2SetFMUstate(b.0, d), OK);
        assert_eq!(run(b.0, 30, 50), reference);
        assert_eq!(serialize(b.0, d), bytes, "the deserialized state serializes to the same bytes");
        assert_eq!(fmi2FreeFMUstate(b.0, &mut d), OK);
        assert_eq!(fmi2FreeFMUstate(a.0, &mut s), OK);
    }
}

#[test]
fn errors_are_refused_and_set_fmu_state_recovers() {
    let fmu = initialized();
    run(fmu.0, 0, 10);
    let mut s: fmi2FMUstate = null_mut();
    // SAFETY: a live component, a state it returned, locals; refused pointers are NULL.
    unsafe {
        assert_eq!(fmi2GetFMUstate(fmu.0, &mut s), OK);
        let reference = run(fmu.0, 10, 20);
        assert_eq!(fmi2SetFMUstate(fmu.0, s), OK);

        assert_eq!(fmi2GetFMUstate(fmu.0, null_mut()), ERROR);
        assert_eq!(fmi2SetFMUstate(fmu.0, null_mut()), ERROR);
        assert_eq!(fmi2FreeFMUstate(fmu.0, null_mut()), ERROR);
        assert_eq!(fmi2SerializedFMUstateSize(fmu.0, s, null_mut()), ERROR);
        let mut size = 0usize;
        assert_eq!(fmi2SerializedFMUstateSize(fmu.0, s, &mut size), OK, "allowed in Error");
        assert_eq!(fmi2SerializeFMUstate(fmu.0, s, null_mut(), size), ERROR);
        let mut buf = vec![0u8; size];
        assert_eq!(fmi2SerializeFMUstate(fmu.0, s, buf.as_mut_ptr().cast(), size - 1), ERROR, "buffer too small");
        assert_eq!(fmi2SerializeFMUstate(fmu.0, s, buf.as_mut_ptr().cast(), size), OK);
        let mut d: fmi2FMUstate = null_mut();
        assert_eq!(fmi2DeSerializeFMUstate(fmu.0, buf.as_ptr().cast(), size - 1, &mut d), ERROR, "truncated");
        buf[size / 3] ^= 0x10;
        assert_eq!(fmi2DeSerializeFMUstate(fmu.0, buf.as_ptr().cast(), size, &mut d), ERROR, "corrupt");
        assert!(d.is_null());
        // A step in the Error state is refused; fmi2SetFMUstate is the way back.
        assert_eq!(fmi2DoStep(fmu.0, 10.0 * H, H, fmi2True), ERROR);
        assert_eq!(fmi2SetFMUstate(fmu.0, s), OK);
        assert_eq!(run(fmu.0, 10, 20), reference);
        // And the state survives fmi2Reset.
        assert_eq!(fmi2Reset(fmu.0), OK);
        assert_eq!(fmi2SetFMUstate(fmu.0, s), OK);
        assert_eq!(run(fmu.0, 10, 20), reference);
        assert_eq!(fmi2FreeFMUstate(fmu.0, &mut s), OK);
    }
}
