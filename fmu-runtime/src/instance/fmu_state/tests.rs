//! FMU state tests with a toy of several states: a damped oscillator x'' = -w² x - 2ζw x' + u
//! (semi-implicit Euler sub-steps) with a step counter, an Integer output and a Boolean
//! parameter. Variants of the same toy (const parameter `V`) differ in their model
//! description only: another build (another GUID), without the capabilities, and another
//! model identifier.

use std::sync::{Arc, Mutex};

use super::*;
use crate::ffi::{self, fmi2Component, fmi2FMUstate};
use crate::instance::{Func, Instance, Interface, Mode, Standard, Status};
use crate::logging::Logger;
use crate::vars::{Category, DefaultExperiment, ModelInfo, VarType, Variability, Variable, numbered};

#[derive(Clone, Debug)]
struct Osc<const V: u8> {
    /// x, v, number of steps.
    s: [f64; 3],
}

/// The toy under test.
type Toy = Osc<0>;
/// The same model, another build (other description, so another GUID; same length).
type OtherBuild = Osc<1>;
/// Declares neither capability.
type NoState = Osc<2>;
/// Another model identifier (so another length).
type OtherModel = Osc<3>;
/// canGetAndSetFMUstate only.
type NoSerialize = Osc<4>;

const RAW: &[Variable] = &[
    Variable::input("u", 0.0, None, "force"),
    Variable::output("y", None, "x + u").depends_on(&["u"]),
    Variable::output("x", None, "position"),
    Variable::output("v", None, "velocity"),
    Variable::output("n", None, "number of steps taken").discrete(VarType::Integer),
    Variable::parameter("w", Variability::Tunable, 2.0, None, "natural frequency").range(Some(0.0), Some(100.0)),
    Variable::parameter("zeta", Variability::Tunable, 0.1, None, "damping ratio").range(Some(0.0), Some(10.0)),
    Variable::parameter("x0", Variability::Fixed, 1.0, None, "initial position"),
    Variable::bool_parameter("frozen", Variability::Tunable, false, "holds x and v when true"),
];
static VARS: [Variable; 9] = numbered::<9>(RAW);
const U: u32 = 0;
const Y: u32 = 1;
const X: u32 = 2;
const VEL: u32 = 3;
const N: u32 = 4;
const W: u32 = 5;
const ZETA: u32 = 6;
const X0: u32 = 7;
const FROZEN: u32 = 8;

const fn info(v: u8) -> ModelInfo {
    ModelInfo {
        model_identifier: if v == 3 { "OtherModel" } else { "Osc" },
        description: if v == 1 { "oscillator, another build" } else { "oscillator" },
        author: "",
        version: "0",
        copyright: "",
        license: "",
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 10.0, tolerance: 1e-6, step_size: 0.1 },
        can_get_and_set_fmu_state: v != 2,
        can_serialize_fmu_state: v != 2 && v != 4,
        provides_directional_derivative: false,
        model_exchange: None,
    }
}

impl<const V: u8> Model for Osc<V> {
    const INFO: ModelInfo = info(V);
    // The model's own magic numbers, not the runtime's defaults.
    const INSTANCE_MAGIC: [u8; 8] = *b"OSCINSTN";
    const STATE_MAGIC: [u8; 8] = *b"OSCSTATE";
    fn variables() -> &'static [Variable] {
        &VARS
    }
    fn state_names() -> &'static [&'static str] {
        &["x", "v", "n"]
    }
    fn new(values: &[f64], _t: f64) -> Result<Self, String> {
        Ok(Osc { s: [values[X0 as usize], 0.0, 0.0] })
    }
    fn do_step(&mut self, values: &[f64], _t: f64, h: f64) -> Result<(), String> {
        let (w, zeta, u) = (values[W as usize], values[ZETA as usize], values[U as usize]);
        if values[FROZEN as usize] == 0.0 {
            let n = (h / 0.01).ceil().max(1.0) as usize;
            let dt = h / n as f64;
            let [mut x, mut v, _] = self.s;
            for _ in 0..n {
                v += (-w * w * x - 2.0 * zeta * w * v + u) * dt;
                x += v * dt;
            }
            self.s[0] = x;
            self.s[1] = v;
        }
        self.s[2] += 1.0;
        Ok(())
    }
    fn outputs(&self, values: &mut [f64], _t: f64) {
        values[Y as usize] = self.s[0] + values[U as usize];
        values[X as usize] = self.s[0];
        values[VEL as usize] = self.s[1];
        values[N as usize] = self.s[2];
    }
    fn states(&self) -> &[f64] {
        &self.s
    }
    fn set_states(&mut self, s: &[f64]) {
        self.s.copy_from_slice(s);
    }
}

type Log = Arc<Mutex<Vec<(Status, Category, String)>>>;

struct Recorder(Log);
impl Logger for Recorder {
    fn log(&self, status: Status, category: Category, message: &str) {
        self.0.lock().unwrap().push((status, category, message.to_string()));
    }
}

fn fresh<M: Model>() -> (Instance<M>, Log) {
    let log: Log = Arc::default();
    let guid = crate::xml::guid::<M>();
    let inst =
        Instance::<M>::instantiate("osc", Interface::CoSimulation, &guid, None, Box::new(Recorder(log.clone())), true)
            .expect("instantiate");
    (inst, log)
}

fn last_error(log: &Log) -> String {
    log.lock().unwrap().iter().rev().find(|e| e.0 == Status::Error).map(|e| e.2.clone()).unwrap_or_default()
}

/// The communication step: a power of 2, so that the expected times are exact.
const H: f64 = 0.0625;

/// Set up, initialized with non-default parameters, in StepComplete at t = 0.
fn initialized<M: Model>() -> (Instance<M>, Log) {
    let (mut i, log) = fresh::<M>();
    assert_eq!(i.setup_experiment(Some(1e-6), 0.0, Some(10.0)), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.set_real(&[W, ZETA, X0], &[3.0, 0.2, 0.5]), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    (i, log)
}

fn input(k: usize) -> f64 {
    libm::sin(0.37 * k as f64) + 0.25 * libm::cos(1.3 * k as f64)
}

/// Steps `k0..k0 + n` with the input sequence; returns the bits of every output after each
/// step, and the time.
fn run<M: Model>(i: &mut Instance<M>, k0: usize, n: usize) -> Vec<u64> {
    let mut out = Vec::new();
    for k in k0..k0 + n {
        assert_eq!(i.set_real(&[U], &[input(k)]), Status::Ok);
        if k == k0 + n / 2 {
            // A tunable parameter change mid-run is part of what is replayed.
            assert_eq!(i.set_boolean(&[FROZEN], &[i32::from(k % 2 == 0)]), Status::Ok);
            assert_eq!(i.set_real(&[ZETA], &[0.3]), Status::Ok);
        }
        let t = i.time();
        assert_eq!(i.do_step(t, H), Status::Ok, "step {k}");
        let mut r = [0.0; 3];
        let mut n = [0];
        assert_eq!(i.get_real(&[Y, X, VEL], &mut r), Status::Ok);
        assert_eq!(i.get_integer(&[N], &mut n), Status::Ok);
        out.extend(r.iter().map(|x| x.to_bits()));
        out.push(n[0] as u64);
        out.push(i.time().to_bits());
    }
    out
}

fn serialized<M: Model>(i: &mut Instance<M>, s: &FmuState<M>) -> Vec<u8> {
    let n = i.serialized_fmu_state_size(s).expect("size");
    let mut buf = vec![0u8; n];
    assert_eq!(i.serialize_fmu_state(s, &mut buf), Status::Ok);
    buf
}

fn assert_same_state<M: Model>(a: &FmuState<M>, b: &FmuState<M>) {
    assert_eq!(a.mode, b.mode);
    assert_eq!(a.start_time.to_bits(), b.start_time.to_bits());
    assert_eq!(a.stop_time.map(f64::to_bits), b.stop_time.map(f64::to_bits));
    assert_eq!(a.time.to_bits(), b.time.to_bits());
    assert_eq!(a.last_successful_time.to_bits(), b.last_successful_time.to_bits());
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.values), bits(&b.values));
    assert_eq!(a.states().map(bits), b.states().map(bits));
    assert_eq!(a.outputs_stale, b.outputs_stale);
}

// ---- save and restore ---------------------------------------------------------------------

#[test]
fn run_save_run_restore_rerun_is_bit_identical() {
    let (mut i, _) = initialized::<Toy>();
    run(&mut i, 0, 20);
    let s = i.get_fmu_state().unwrap();
    assert_eq!((s.mode(), s.time()), (Mode::StepComplete, 20.0 * H));
    let reference = run(&mut i, 20, 30);
    assert_eq!(i.set_fmu_state(&s), Status::Ok);
    assert_eq!(i.mode(), Mode::StepComplete);
    assert_eq!(i.time(), 20.0 * H);
    assert_eq!(run(&mut i, 20, 30), reference);
    // The saved state is not consumed: a second restore replays again.
    assert_eq!(i.set_fmu_state(&s), Status::Ok);
    assert_eq!(run(&mut i, 20, 30), reference);
    assert_eq!(i.get_real_status(crate::instance::StatusKind::LastSuccessfulTime), Ok(i.time()));
}

#[test]
fn a_state_saved_in_initialization_mode_restores_after_a_run() {
    let (mut i, _) = fresh::<Toy>();
    assert_eq!(i.setup_experiment(None, 1.0, Some(5.0)), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.set_real(&[X0, W], &[0.75, 4.0]), Status::Ok);
    let mut y = [0.0];
    assert_eq!(i.get_real(&[Y], &mut y), Status::Ok, "builds the model in Initialization Mode");
    assert_eq!(i.set_real(&[U], &[0.5]), Status::Ok, "and makes it stale again");
    let s = i.get_fmu_state().unwrap();
    assert_eq!(s.mode(), Mode::InitializationMode);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    let reference = run(&mut i, 0, 25);
    assert_eq!(i.terminate(), Status::Ok);

    assert_eq!(i.set_fmu_state(&s), Status::Ok);
    assert_eq!(i.mode(), Mode::InitializationMode);
    assert_eq!(i.time(), 1.0);
    assert_eq!(i.values()[X0 as usize], 0.75);
    assert_eq!(i.get_real(&[Y], &mut y), Status::Ok);
    assert_eq!(y[0], 0.75 + 0.5, "outputs recomputed from the restored values");
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(run(&mut i, 0, 25), reference);
}

#[test]
fn a_reused_state_is_overwritten_in_place() {
    let (mut i, _) = initialized::<Toy>();
    run(&mut i, 0, 5);
    let mut s = i.get_fmu_state().unwrap();
    let buffer = s.values().as_ptr();
    run(&mut i, 5, 5);
    assert_eq!(i.get_fmu_state_into(&mut s), Status::Ok);
    assert_eq!(s.values().as_ptr(), buffer, "no reallocation");
    assert_eq!(s.time(), 10.0 * H);
    let reference = run(&mut i, 10, 10);
    assert_eq!(i.set_fmu_state(&s), Status::Ok);
    assert_eq!(run(&mut i, 10, 10), reference);
}

#[test]
fn restoring_after_an_error_returns_to_the_saved_mode_and_the_reference_results() {
    let (mut i, log) = initialized::<Toy>();
    run(&mut i, 0, 10);
    let s = i.get_fmu_state().unwrap();
    let reference = run(&mut i, 10, 20);
    assert_eq!(i.set_fmu_state(&s), Status::Ok);
    assert_eq!(i.do_step(123.0, H), Status::Error);
    assert_eq!(i.mode(), Mode::Error);
    assert_eq!(i.do_step(i.time(), H), Status::Error, "the Error state refuses steps");
    assert_eq!(i.set_fmu_state(&s), Status::Ok, "fmi2SetFMUstate is the way back from Error");
    assert_eq!(i.mode(), Mode::StepComplete);
    assert_eq!(run(&mut i, 10, 20), reference);
    assert!(
        log.lock().unwrap().iter().any(|e| e.1 == Category::Events && e.2.starts_with("fmi2SetFMUstate: restored"))
    );
}

#[test]
fn a_state_saved_in_error_restores_to_error_and_cannot_be_serialized() {
    let (mut i, log) = initialized::<Toy>();
    let good = i.get_fmu_state().unwrap();
    assert_eq!(i.do_step(0.0, -1.0), Status::Error);
    let bad = i.get_fmu_state().expect("saving is allowed in Error");
    assert_eq!(bad.mode(), Mode::Error);
    assert_eq!(i.set_fmu_state(&good), Status::Ok);
    assert_eq!(i.set_fmu_state(&bad), Status::Warning);
    assert_eq!(i.mode(), Mode::Error);
    let warning = log.lock().unwrap().iter().rev().find(|e| e.0 == Status::Warning).unwrap().2.clone();
    assert!(warning.contains("saved in the Error state") && warning.contains("Error state again"), "{warning}");
    assert_eq!(i.serialized_fmu_state_size(&bad), Err(Status::Error));
    assert!(last_error(&log).contains("only a state saved in a non-erroneous state can be serialized"));
    assert_eq!(i.serialize_fmu_state(&bad, &mut [0; 4096]), Status::Error);
    assert_eq!(i.set_fmu_state(&good), Status::Ok);
    assert_eq!(i.mode(), Mode::StepComplete);
}

#[test]
fn reset_keeps_saved_states_usable() {
    let (mut i, _) = initialized::<Toy>();
    run(&mut i, 0, 3);
    let s = i.get_fmu_state().unwrap();
    let reference = run(&mut i, 3, 5);
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.set_fmu_state(&s), Status::Ok);
    assert_eq!(run(&mut i, 3, 5), reference);
}

#[test]
fn capabilities_declared_false_are_refused() {
    let (mut i, log) = initialized::<NoState>();
    assert!(i.get_fmu_state().is_err());
    assert!(
        last_error(&log).contains("fmi2GetFMUstate: canGetAndSetFMUstate is false in the model description of Osc")
    );
    let (mut i, log) = initialized::<NoSerialize>();
    let s = i.get_fmu_state().expect("get/set is declared");
    assert_eq!(i.set_fmu_state(&s), Status::Ok);
    assert_eq!(i.serialized_fmu_state_size(&s), Err(Status::Error));
    assert!(last_error(&log).contains("canSerializeFMUstate is false"), "{}", last_error(&log));
}

#[test]
fn instance_and_state_are_send() {
    fn assert_send<T: Send>() {}
    assert_send::<Instance<Toy>>();
    assert_send::<FmuState<Toy>>();
}

// ---- serialization ------------------------------------------------------------------------

#[test]
fn a_deserialized_state_continues_identically_in_a_fresh_instance() {
    // FMPy#304 / #811: a state serialized after initialization, read into an instance that
    // was only instantiated (no set-up, no initialization), in what could be another process.
    let (mut a, _) = initialized::<Toy>();
    run(&mut a, 0, 15);
    let s = a.get_fmu_state().unwrap();
    let bytes = serialized(&mut a, &s);
    let reference = run(&mut a, 15, 20);

    let (mut b, _) = fresh::<Toy>();
    assert_eq!(b.mode(), Mode::Instantiated);
    let restored = b.deserialize_fmu_state(&bytes).expect("deserialize");
    assert_same_state(&restored, &s);
    assert_eq!(b.mode(), Mode::Instantiated, "deserializing alone changes nothing");
    assert_eq!(b.set_fmu_state(&restored), Status::Ok);
    assert_eq!((b.mode(), b.time()), (Mode::StepComplete, 15.0 * H));
    assert_eq!(run(&mut b, 15, 20), reference);
    // The stop time came along.
    let t = b.time();
    assert_eq!(b.do_step(t, 100.0), Status::Error);
}

#[test]
fn states_of_every_mode_round_trip() {
    let (mut i, _) = fresh::<Toy>();
    let mut states = vec![i.get_fmu_state().unwrap()];
    assert_eq!(i.setup_experiment(None, 0.5, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    states.push(i.get_fmu_state().unwrap());
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    run(&mut i, 0, 3);
    states.push(i.get_fmu_state().unwrap());
    assert_eq!(i.terminate(), Status::Ok);
    states.push(i.get_fmu_state().unwrap());
    let modes: Vec<Mode> = states.iter().map(FmuState::mode).collect();
    assert_eq!(modes, [Mode::Instantiated, Mode::InitializationMode, Mode::StepComplete, Mode::Terminated]);
    let size = serialized_size::<Toy>(i.guid());
    for s in &states {
        let bytes = serialized(&mut i, s);
        assert_eq!(bytes.len(), size, "the size is the same for every state");
        let back = i.deserialize_fmu_state(&bytes).unwrap();
        assert_same_state(&back, s);
        assert_eq!(serialized(&mut i, &back), bytes, "serialization is deterministic");
    }
    assert_eq!(i.mode(), Mode::Terminated, "none of this changed the instance");
}

/// Offsets of the fields of the format (module documentation).
struct Layout {
    guid: usize,
    mode: usize,
    flags: usize,
    time: usize,
    value_count: usize,
    values: usize,
    state_count: usize,
    states: usize,
    checksum: usize,
}

fn layout<M: Model>(guid: &str) -> Layout {
    let a = 20 + guid.len() + M::INFO.model_identifier.len();
    let b = a + 38 + 8 * M::variables().len();
    Layout {
        guid: 16,
        mode: a,
        flags: a + 1,
        time: a + 18,
        value_count: a + 34,
        values: a + 38,
        state_count: b,
        states: b + 4,
        checksum: b + 4 + 8 * M::state_names().len(),
    }
}

#[test]
fn the_layout_is_the_documented_one() {
    let (mut i, _) = initialized::<Toy>();
    run(&mut i, 0, 4);
    let s = i.get_fmu_state().unwrap();
    let bytes = serialized(&mut i, &s);
    let guid = i.guid().to_string();
    let l = layout::<Toy>(&guid);
    assert_eq!(guid.len(), 38);
    assert_eq!(bytes.len(), 94 + 38 + 3 + 8 * 9 + 8 * 3);
    assert_eq!(l.checksum + CHECKSUM_LEN, bytes.len());
    assert_eq!(&bytes[0..8], b"OSCSTATE", "the model's STATE_MAGIC");
    assert_eq!(bytes[8..12], 1u32.to_le_bytes());
    assert_eq!(bytes[12..16], 38u32.to_le_bytes());
    assert_eq!(&bytes[l.guid..l.guid + 38], guid.as_bytes());
    assert_eq!(bytes[54..58], 3u32.to_le_bytes());
    assert_eq!(&bytes[58..61], b"Osc");
    assert_eq!(bytes[l.mode], 2, "StepComplete");
    assert_eq!(bytes[l.flags], 0b011, "stop time defined, model exists, outputs fresh");
    assert_eq!(bytes[l.time..l.time + 8], (4.0 * H).to_le_bytes());
    assert_eq!(bytes[l.value_count..l.value_count + 4], 9u32.to_le_bytes());
    let w = l.values + 8 * W as usize;
    assert_eq!(bytes[w..w + 8], 3.0f64.to_le_bytes());
    assert_eq!(bytes[l.state_count..l.state_count + 4], 3u32.to_le_bytes());
    let n = l.states + 16;
    assert_eq!(bytes[n..n + 8], 4.0f64.to_le_bytes(), "step counter");
    let digest = Sha256::digest(&bytes[..l.checksum]);
    assert_eq!(&bytes[l.checksum..], digest.as_slice());
}

/// Bytes of a state after 7 steps, with the instance and its log.
fn sample() -> (Instance<Toy>, Log, Vec<u8>) {
    let (mut i, log) = initialized::<Toy>();
    run(&mut i, 0, 7);
    let s = i.get_fmu_state().unwrap();
    let bytes = serialized(&mut i, &s);
    (i, log, bytes)
}

/// Deserializes into a fresh instance; the error message on refusal.
fn refusal(bytes: &[u8]) -> String {
    let (mut i, log) = fresh::<Toy>();
    assert!(i.deserialize_fmu_state(bytes).is_err(), "accepted");
    assert_eq!(i.mode(), Mode::Error);
    let msg = last_error(&log);
    assert!(msg.starts_with("fmi2DeSerializeFMUstate: argument serializedState (size = "), "{msg}");
    msg
}

/// Recomputes the checksum after a deliberate change (a crafted, not a corrupted, input).
fn rechecksum(bytes: &mut [u8]) {
    let n = bytes.len() - CHECKSUM_LEN;
    let digest = Sha256::digest(&bytes[..n]);
    bytes[n..].copy_from_slice(&digest);
}

#[test]
fn any_changed_byte_is_a_checksum_error() {
    let (_, _, bytes) = sample();
    for pos in 0..bytes.len() {
        for mask in [0x01u8, 0x80, 0xff] {
            let mut b = bytes.clone();
            b[pos] ^= mask;
            let msg = refusal(&b);
            assert!(msg.contains("checksum mismatch"), "byte {pos} ^ {mask:#x}: {msg}");
        }
    }
}

#[test]
fn truncated_or_extended_bytes_are_refused_with_the_lengths() {
    let (_, _, bytes) = sample();
    let n = bytes.len();
    for len in 0..n {
        let msg = refusal(&bytes[..len]);
        assert!(msg.contains(&format!("truncated: {len} bytes")), "{msg}");
        assert!(msg.contains(&format!("has exactly {n} bytes")), "{msg}");
    }
    let mut longer = bytes.clone();
    longer.push(0);
    assert!(refusal(&longer).contains(&format!("too long: {} bytes", n + 1)));
    assert!(refusal(&[]).contains("truncated: 0 bytes"));
}

#[test]
fn a_state_of_another_build_or_model_is_refused_naming_both() {
    let (mut other, _) = initialized::<OtherBuild>();
    let s = other.get_fmu_state().unwrap();
    let bytes = serialized(&mut other, &s);
    let msg = refusal(&bytes);
    let ours = crate::xml::guid::<Toy>();
    assert!(msg.contains(&format!("wrong GUID {}, expected {ours}", other.guid())), "{msg}");
    assert!(msg.contains("another build of Osc"), "{msg}");

    let (mut other, _) = initialized::<OtherModel>();
    let s = other.get_fmu_state().unwrap();
    let bytes = serialized(&mut other, &s);
    let msg = refusal(&bytes);
    assert!(msg.contains("too long"), "{msg}");
    assert!(msg.contains(&format!("they hold a state of OtherModel with GUID {}", other.guid())), "{msg}");
}

#[test]
fn crafted_bytes_are_refused_field_by_field() {
    let (i, _, bytes) = sample();
    let l = layout::<Toy>(i.guid());
    let craft = |edit: &dyn Fn(&mut Vec<u8>)| {
        let mut b = bytes.clone();
        edit(&mut b);
        rechecksum(&mut b);
        refusal(&b)
    };
    let put_f64 = |b: &mut Vec<u8>, at: usize, x: f64| b[at..at + 8].copy_from_slice(&x.to_le_bytes());
    let cases: Vec<(String, &str)> = vec![
        (craft(&|b| b[0..8].copy_from_slice(b"OTHERFMU")), "wrong magic \"OTHERFMU\""),
        (craft(&|b| b[8..12].copy_from_slice(&2u32.to_le_bytes())), "wrong format version 2"),
        (craft(&|b| b[l.guid + 1] = if b[l.guid + 1] == b'0' { b'1' } else { b'0' }), "wrong GUID {"),
        (craft(&|b| b[58..61].copy_from_slice(b"Tic")), "wrong model: the bytes hold a state of Tic"),
        (craft(&|b| b[l.mode] = 4), "mode 4 (EventMode) in a state of Osc, which supports Co-Simulation only"),
        (craft(&|b| b[l.mode] = 6), "invalid mode 6, expected 0 (Instantiated)"),
        (craft(&|b| b[l.flags] |= 0x10), "invalid flags 0x13"),
        (craft(&|b| put_f64(b, l.time, f64::NAN)), "time = NaN is not finite"),
        (
            craft(&|b| b[l.value_count..l.value_count + 4].copy_from_slice(&8u32.to_le_bytes())),
            "value count 8 does not match the 9 variables of Osc",
        ),
        (craft(&|b| put_f64(b, l.values + 8 * X as usize, f64::INFINITY)), "value of x (vr 2) = inf is not finite"),
        (craft(&|b| put_f64(b, l.values + 8 * W as usize, -1.0)), "value of w (vr 5) = -1 is below its min = 0"),
        (craft(&|b| put_f64(b, l.values + 8 * FROZEN as usize, 0.5)), "value of frozen (vr 8) = 0.5 is not a Boolean"),
        (
            craft(&|b| b[l.state_count..l.state_count + 4].copy_from_slice(&2u32.to_le_bytes())),
            "state count 2 does not match the 3 states of Osc",
        ),
        (craft(&|b| put_f64(b, l.states + 8, f64::NEG_INFINITY)), "state v = -inf is not finite"),
    ];
    for (msg, expected) in &cases {
        assert!(msg.contains(expected), "expected \"{expected}\" in: {msg}");
    }
    // A length field inside that points past the end is a refusal, not a panic.
    let msg = craft(&|b| b[12..16].copy_from_slice(&u32::MAX.to_le_bytes()));
    assert!(msg.contains("runs past the end"), "{msg}");
}

#[test]
fn serialize_checks_the_buffer_size() {
    let (mut i, log, bytes) = sample();
    let s = i.get_fmu_state().unwrap();
    let n = bytes.len();
    assert_eq!(i.serialized_fmu_state_size(&s), Ok(n));
    let mut small = vec![0u8; n - 1];
    assert_eq!(i.serialize_fmu_state(&s, &mut small), Status::Error);
    assert_eq!(
        last_error(&log),
        format!(
            "fmi2SerializeFMUstate: argument size = {} is too small: the serialized state needs {n} bytes (as returned by fmi2SerializedFMUstateSize)",
            n - 1
        )
    );
    assert!(small.iter().all(|&b| b == 0), "nothing written");
    assert_eq!(i.set_fmu_state(&s), Status::Ok);
    let mut large = vec![0xaau8; n + 10];
    assert_eq!(i.serialize_fmu_state(&s, &mut large), Status::Ok);
    assert_eq!(&large[..n], &bytes[..]);
    assert!(large[n..].iter().all(|&b| b == 0xaa), "only the state's bytes are written");
    assert_eq!(i.serialize_fmu_state(&s, &mut []), Status::Error);
}

// ---- through the C layer ------------------------------------------------------------------

/// Through the generic C-layer functions that `export_fmi2!` wraps (the only unsafe code of
/// these tests), with a recording logger.
#[allow(unsafe_code)]
mod c_layer {
    use super::*;

    /// A component around an initialized toy, with the toy's log.
    fn component<M: Model>() -> (fmi2Component, Log) {
        let (i, log) = initialized::<M>();
        (ffi::component_of(i), log)
    }

    const OK: u32 = Status::Ok as u32;
    const ERROR: u32 = Status::Error as u32;

    fn step(c: fmi2Component, n: usize) {
        for _ in 0..n {
            let mut t = 0.0;
            // SAFETY: a live component; the arguments point to valid locals.
            unsafe {
                assert_eq!(ffi::get_real_status::<Toy>(c, 2, &mut t), OK);
                assert_eq!(ffi::do_step::<Toy>(c, t, H, 1), OK);
            }
        }
    }

    fn outputs(c: fmi2Component) -> [u64; 3] {
        let mut r = [0.0; 3];
        // SAFETY: a live component; 3 value references and 3 values.
        assert_eq!(unsafe { ffi::get_real::<Toy>(c, [Y, X, VEL].as_ptr(), 3, r.as_mut_ptr()) }, OK);
        r.map(f64::to_bits)
    }

    #[test]
    fn c_layer_saves_restores_reuses_and_frees() {
        let (c, log) = component::<Toy>();
        step(c, 5);
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: every pointer below is a live component, a state it returned, or a local.
        unsafe {
            assert_eq!(ffi::get_fmu_state::<Toy>(Standard::Fmi2, c, &mut s), OK);
            assert!(!s.is_null());
            step(c, 5);
            let at_10 = outputs(c);
            let first = s;
            assert_eq!(ffi::get_fmu_state::<Toy>(Standard::Fmi2, c, &mut s), OK, "a reused FMUstate argument");
            assert_eq!(s, first, "overwritten in place");
            step(c, 5);
            assert_eq!(ffi::set_fmu_state::<Toy>(Standard::Fmi2, c, s), OK);
            assert_eq!(outputs(c), at_10);

            let mut size = 0usize;
            assert_eq!(ffi::serialized_fmu_state_size::<Toy>(Standard::Fmi2, c, s, &mut size), OK);
            let mut buf = vec![0u8; size];
            assert_eq!(ffi::serialize_fmu_state::<Toy>(Standard::Fmi2, c, s, buf.as_mut_ptr().cast(), size), OK);
            let mut d: fmi2FMUstate = std::ptr::null_mut();
            let (fresh_c, _) = {
                let (i, log) = fresh::<Toy>();
                (ffi::component_of(i), log)
            };
            assert_eq!(
                ffi::deserialize_fmu_state::<Toy>(Standard::Fmi2, fresh_c, buf.as_ptr().cast(), size, &mut d),
                OK
            );
            let before = d;
            assert_eq!(
                ffi::deserialize_fmu_state::<Toy>(Standard::Fmi2, fresh_c, buf.as_ptr().cast(), size, &mut d),
                OK
            );
            assert_eq!(d, before, "a non-NULL *FMUstate is overwritten in place");
            assert_eq!(ffi::set_fmu_state::<Toy>(Standard::Fmi2, fresh_c, d), OK);
            assert_eq!(outputs(fresh_c), at_10);
            step(c, 3);
            step(fresh_c, 3);
            assert_eq!(outputs(fresh_c), outputs(c));

            assert_eq!(ffi::free_fmu_state::<Toy>(Standard::Fmi2, fresh_c, &mut d), OK);
            assert!(d.is_null(), "freed and set to NULL");
            assert_eq!(ffi::free_fmu_state::<Toy>(Standard::Fmi2, fresh_c, &mut d), OK, "freeing NULL is a no-op");
            ffi::free_instance::<Toy>(fresh_c);
            // States outlive fmi2Reset.
            assert_eq!(ffi::simple::<Toy>(Standard::Fmi2, c, Func::Reset), OK);
            assert_eq!(ffi::set_fmu_state::<Toy>(Standard::Fmi2, c, s), OK);
            assert_eq!(outputs(c), at_10);
            assert_eq!(ffi::free_fmu_state::<Toy>(Standard::Fmi2, c, &mut s), OK);
            assert!(s.is_null());
            ffi::free_instance::<Toy>(c);
        }
        assert_eq!(last_error(&log), "", "no error on the way");
    }

    #[test]
    fn c_layer_refuses_bad_pointers_with_messages() {
        let (c, log) = component::<Toy>();
        let (other_c, _) = component::<OtherBuild>();
        let expect = |status: u32, text: &str| {
            assert_eq!(status, ERROR, "{text}");
            let msg = last_error(&log);
            assert!(msg.contains(text), "expected \"{text}\" in: {msg}");
        };
        // SAFETY: every pointer passed is NULL, a local, a live component or a state it
        // returned, or deliberately misaligned (refused before any read).
        unsafe {
            let mut good: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(ffi::get_fmu_state::<Toy>(Standard::Fmi2, c, &mut good), OK);
            expect(
                ffi::get_fmu_state::<Toy>(Standard::Fmi2, c, std::ptr::null_mut()),
                "fmi2GetFMUstate: argument FMUstate (an fmi2FMUstate*) is NULL",
            );
            expect(
                ffi::set_fmu_state::<Toy>(Standard::Fmi2, c, std::ptr::null_mut()),
                "fmi2SetFMUstate: argument FMUstate is NULL",
            );
            expect(
                ffi::free_fmu_state::<Toy>(Standard::Fmi2, c, std::ptr::null_mut()),
                "fmi2FreeFMUstate: argument FMUstate (an fmi2FMUstate*) is NULL",
            );
            expect(ffi::set_fmu_state::<Toy>(Standard::Fmi2, c, c), "is an fmi2Component, not an fmi2FMUstate");
            let mut zeros = [0u64; 16];
            let foreign: fmi2FMUstate = zeros.as_mut_ptr().cast();
            expect(
                ffi::set_fmu_state::<Toy>(Standard::Fmi2, c, foreign),
                "is not an FMU state of this FMU (magic 0x0000000000000000, expected 0x4f53435354415445)",
            );
            let mut reuse = foreign;
            expect(ffi::get_fmu_state::<Toy>(Standard::Fmi2, c, &mut reuse), "fmi2GetFMUstate: argument *FMUstate");
            assert_eq!(reuse, foreign, "a refused reuse leaves the argument alone");
            let misaligned: fmi2FMUstate = zeros.as_mut_ptr().cast::<u8>().add(1).cast();
            expect(ffi::set_fmu_state::<Toy>(Standard::Fmi2, c, misaligned), "is not aligned like an FMU state");

            let mut theirs: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(ffi::get_fmu_state::<OtherBuild>(Standard::Fmi2, other_c, &mut theirs), OK);
            expect(ffi::set_fmu_state::<Toy>(Standard::Fmi2, c, theirs), "is a state of another FMU (GUID {");
            expect(ffi::free_fmu_state::<Toy>(Standard::Fmi2, c, &mut theirs), "is a state of another FMU");
            assert!(!theirs.is_null(), "not freed by the wrong FMU");
            assert_eq!(ffi::free_fmu_state::<OtherBuild>(Standard::Fmi2, other_c, &mut theirs), OK);

            let mut in_error: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(ffi::get_fmu_state::<Toy>(Standard::Fmi2, c, &mut in_error), OK, "allowed in Error");
            assert_eq!(ffi::set_fmu_state::<Toy>(Standard::Fmi2, c, good), OK);
            expect(
                ffi::serialized_fmu_state_size::<Toy>(Standard::Fmi2, c, in_error, &mut 0),
                "saved in the Error state",
            );
            assert_eq!(ffi::free_fmu_state::<Toy>(Standard::Fmi2, c, &mut in_error), OK);
            let s = good;
            assert_eq!(ffi::set_fmu_state::<Toy>(Standard::Fmi2, c, s), OK);
            let mut size = 0usize;
            expect(
                ffi::serialized_fmu_state_size::<Toy>(Standard::Fmi2, c, s, std::ptr::null_mut()),
                "fmi2SerializedFMUstateSize: argument size is NULL",
            );
            assert_eq!(ffi::set_fmu_state::<Toy>(Standard::Fmi2, c, s), OK);
            assert_eq!(ffi::serialized_fmu_state_size::<Toy>(Standard::Fmi2, c, s, &mut size), OK);
            expect(
                ffi::serialize_fmu_state::<Toy>(Standard::Fmi2, c, s, std::ptr::null_mut(), size),
                &format!("fmi2SerializeFMUstate: argument serializedState is NULL although its length is {size}"),
            );
            let mut buf = vec![0u8; size];
            expect(
                ffi::serialize_fmu_state::<Toy>(Standard::Fmi2, c, s, buf.as_mut_ptr().cast(), size - 1),
                "is too small",
            );
            assert_eq!(ffi::set_fmu_state::<Toy>(Standard::Fmi2, c, s), OK);
            assert_eq!(ffi::serialize_fmu_state::<Toy>(Standard::Fmi2, c, s, buf.as_mut_ptr().cast(), size), OK);
            let mut d: fmi2FMUstate = std::ptr::null_mut();
            expect(
                ffi::deserialize_fmu_state::<Toy>(Standard::Fmi2, c, std::ptr::null(), size, &mut d),
                &format!("fmi2DeSerializeFMUstate: argument serializedState is NULL although its length is {size}"),
            );
            expect(
                ffi::deserialize_fmu_state::<Toy>(Standard::Fmi2, c, buf.as_ptr().cast(), size, std::ptr::null_mut()),
                "argument FMUstate (an fmi2FMUstate*) is NULL",
            );
            buf[size / 2] ^= 1;
            expect(
                ffi::deserialize_fmu_state::<Toy>(Standard::Fmi2, c, buf.as_ptr().cast(), size, &mut d),
                "checksum mismatch",
            );
            assert!(d.is_null(), "nothing allocated for refused bytes");

            // A poisoned instance can still release its states.
            ffi::instance_of::<Toy>(c).poison(Func::DoStep, "test");
            assert_eq!(ffi::set_fmu_state::<Toy>(Standard::Fmi2, c, good), ERROR);
            assert_eq!(ffi::free_fmu_state::<Toy>(Standard::Fmi2, c, &mut good), OK);
            assert!(good.is_null());
            ffi::free_instance::<Toy>(c);
            ffi::free_instance::<OtherBuild>(other_c);
        }
    }

    /// Counts whose arrays cannot exist (`n * size_of::<T>() > isize::MAX`) are refused
    /// before a slice is built; byte buffers are never sliced beyond one state's length.
    #[test]
    fn c_layer_refuses_impossible_counts_and_slices_no_more_than_a_state() {
        let (c, log) = component::<Toy>();
        let expect = |status: u32, text: &str| {
            assert_eq!(status, ERROR, "{text}");
            let msg = last_error(&log);
            assert!(msg.contains(text), "expected \"{text}\" in: {msg}");
        };
        let huge = usize::MAX / 2;
        // SAFETY: every pointer is a live component, a state it returned or a local; the
        // counts beyond a local's length are refused before anything is read or written.
        unsafe {
            let vr = [Y];
            let mut v = [7.5];
            expect(
                ffi::get_real::<Toy>(c, vr.as_ptr(), huge, v.as_mut_ptr()),
                &format!(
                    "fmi2GetReal: argument vr has length {huge}, but {huge} elements of fmi2ValueReference (4 bytes each) would span more than isize::MAX"
                ),
            );
            assert_eq!(v[0], 7.5, "nothing written");
            // The smallest count refused for 4-byte elements (vr is checked first).
            let n = isize::MAX as usize / 4 + 1;
            expect(
                ffi::set_real::<Toy>(c, vr.as_ptr(), n, v.as_ptr()),
                &format!("at most {} elements", isize::MAX as usize / 4),
            );
            let cats = [c"logEvents".as_ptr()];
            expect(
                ffi::set_debug_logging::<Toy>(Standard::Fmi2, c, true, isize::MAX as usize / 8 + 1, cats.as_ptr()),
                "argument categories has length 1152921504606846976, but 1152921504606846976 elements of fmi2String (8 bytes each)",
            );
            let mut misaligned = [0.0f64; 2];
            let p = misaligned.as_mut_ptr().cast::<u8>().add(1).cast::<f64>();
            expect(ffi::get_real::<Toy>(c, vr.as_ptr(), 1, p), "is not aligned for fmi2Real (alignment 8 bytes)");
            assert_eq!(misaligned, [0.0; 2], "nothing written");

            let mut s: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(ffi::simple::<Toy>(Standard::Fmi2, c, Func::Reset), OK);
            assert_eq!(ffi::get_fmu_state::<Toy>(Standard::Fmi2, c, &mut s), OK);
            let mut size = 0usize;
            assert_eq!(ffi::serialized_fmu_state_size::<Toy>(Standard::Fmi2, c, s, &mut size), OK);
            let mut buf = vec![0u8; size];
            // A declared size far beyond the buffer: only the state's bytes are sliced.
            assert_eq!(ffi::serialize_fmu_state::<Toy>(Standard::Fmi2, c, s, buf.as_mut_ptr().cast(), huge), OK);
            let mut exact = vec![0u8; size];
            assert_eq!(ffi::serialize_fmu_state::<Toy>(Standard::Fmi2, c, s, exact.as_mut_ptr().cast(), size), OK);
            assert_eq!(buf, exact);
            expect(
                ffi::serialize_fmu_state::<Toy>(Standard::Fmi2, c, s, buf.as_mut_ptr().cast(), usize::MAX),
                "argument serializedState has length 18446744073709551615, but 18446744073709551615 elements of fmi2Byte (1 byte each)",
            );
            assert_eq!(buf, exact, "nothing written");
            let mut d: fmi2FMUstate = std::ptr::null_mut();
            expect(
                ffi::deserialize_fmu_state::<Toy>(Standard::Fmi2, c, buf.as_ptr().cast(), huge, &mut d),
                &format!(
                    "fmi2DeSerializeFMUstate: argument serializedState (size = {huge}) refused: too long: {huge} bytes, but a serialized state of Osc"
                ),
            );
            expect(
                ffi::deserialize_fmu_state::<Toy>(Standard::Fmi2, c, buf.as_ptr().cast(), huge + 1, &mut d),
                "elements of fmi2Byte (1 byte each) would span more than isize::MAX",
            );
            assert!(d.is_null(), "nothing allocated for refused sizes");
            // The refusal of a longer buffer still says whose state it holds.
            let (mut other, _) = initialized::<OtherModel>();
            let theirs = other.get_fmu_state().unwrap();
            let bytes = serialized(&mut other, &theirs);
            assert!(bytes.len() > size);
            expect(
                ffi::deserialize_fmu_state::<Toy>(Standard::Fmi2, c, bytes.as_ptr().cast(), bytes.len(), &mut d),
                &format!("they hold a state of OtherModel with GUID {}", other.guid()),
            );
            assert_eq!(ffi::simple::<Toy>(Standard::Fmi2, c, Func::Reset), OK);
            assert_eq!(ffi::deserialize_fmu_state::<Toy>(Standard::Fmi2, c, buf.as_ptr().cast(), size, &mut d), OK);
            assert_eq!(ffi::free_fmu_state::<Toy>(Standard::Fmi2, c, &mut d), OK);
            assert_eq!(ffi::free_fmu_state::<Toy>(Standard::Fmi2, c, &mut s), OK);
            ffi::free_instance::<Toy>(c);
        }
    }

    #[test]
    fn c_layer_refuses_state_functions_without_the_capability() {
        let (c, log) = component::<NoState>();
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: a live component and a local.
        unsafe {
            assert_eq!(ffi::get_fmu_state::<NoState>(Standard::Fmi2, c, &mut s), ERROR);
            assert!(s.is_null());
            assert!(last_error(&log).contains("canGetAndSetFMUstate is false"));
            ffi::free_instance::<NoState>(c);
        }
    }
}

/// Bug found by fuzzing (`fuzz/`, target `deserialize_plant`, then `deserialize_controller`):
/// `fmi2DeSerializeFMUstate` accepted bytes that `fmi2SerializeFMUstate` never writes, so
/// `serialize(deserialize(b)) != b`: a non-zero stop time while the flags say none is
/// defined, non-zero model states while the flags say there is no model, and a mode that
/// contradicts the model flag (StepComplete without a model then failed at the next
/// fmi2DoStep with "internal: no model in StepComplete").
#[test]
fn deserialize_refuses_non_canonical_bytes_found_by_fuzzing() {
    let guid = crate::xml::guid::<Toy>();
    let l = layout::<Toy>(&guid);
    let put_f64 = |b: &mut Vec<u8>, at: usize, x: f64| b[at..at + 8].copy_from_slice(&x.to_le_bytes());
    let crafted = |bytes: &[u8], edit: &dyn Fn(&mut Vec<u8>)| {
        let mut b = bytes.to_vec();
        edit(&mut b);
        rechecksum(&mut b);
        refusal(&b)
    };
    // A state without a stop time and without a model: straight after instantiate.
    let (mut i, _) = fresh::<Toy>();
    let s = i.get_fmu_state().unwrap();
    let bare = serialized(&mut i, &s);
    assert_eq!(bare[l.flags], 0b100, "no stop time, no model, outputs stale");
    let stop_at = l.time - 8;
    for x in [1.0, -0.0, 5e-324] {
        let msg = crafted(&bare, &|b| put_f64(b, stop_at, x));
        assert!(msg.contains("but the flags say no stop time is defined"), "{x}: {msg}");
    }
    for k in 0..3 {
        let msg = crafted(&bare, &|b| put_f64(b, l.states + 8 * k, -0.0));
        assert!(msg.contains("but the flags say there is no model"), "state {k}: {msg}");
    }
    let msg = crafted(&bare, &|b| b[l.mode] = 2);
    assert!(msg.contains("mode StepComplete without a model"), "{msg}");
    // Instantiated with a model: flag set on a state that has none.
    let msg = crafted(&bare, &|b| b[l.flags] |= 0b010);
    assert!(msg.contains("mode Instantiated with a model"), "{msg}");

    // What the writer produces is still accepted, in every mode and flag combination it
    // writes (Terminated without a model included), and round-trips exactly.
    let (mut t, _) = fresh::<Toy>();
    assert_eq!(t.terminate(), Status::Ok);
    for mut inst in [i, t, initialized::<Toy>().0] {
        let s = inst.get_fmu_state().unwrap();
        let bytes = serialized(&mut inst, &s);
        let back = inst.deserialize_fmu_state(&bytes).expect("canonical bytes");
        assert_eq!(serialized(&mut inst, &back), bytes, "round trip");
    }
}
