//! The FMU-state suite of a model: save/restore and serialization through its `fmi2*`
//! functions (the model crate's `fmi2_exports::FUNCTIONS`, called in the same process
//! through [`RawFmu::linked`] and [`RawInstance`]), with no logger callback (the
//! `NullLogger` path: the messages themselves are checked by fmu-runtime's tests with a
//! recording logger). Run by `fmu-plant/tests/fmu_state.rs` and
//! `fmu-controller/tests/fmu_state.rs`: [`fmu_state_suite`] for a model type `M` and its
//! [`StateSuite`].

use std::marker::PhantomData;
use std::ptr::null_mut;

use fmu_runtime::Model;
use fmu_runtime::ffi::{Functions, fmi2FMUstate};

use crate::raw::{ERROR, OK, RawFmu, RawInstance};

/// The communication step of the suite.
pub const H: f64 = 0.05;

/// What the suite needs to know of a model `M`.
pub struct StateSuite<M> {
    pub functions: Functions,
    pub instance_name: &'static str,
    pub model_identifier: &'static str,
    /// The number of variables of the model description.
    pub n_variables: usize,
    /// The number of continuous and discrete states of the model.
    pub n_states: usize,
    /// The outputs compared after every step.
    pub output_vrs: Vec<u32>,
    /// The inputs set before every step.
    pub input_vrs: Vec<u32>,
    /// The values of `input_vrs` at step `k` (given as `k as f64`).
    pub input_at: fn(f64) -> Vec<f64>,
    pub model: PhantomData<M>,
}

impl<M: Model> StateSuite<M> {
    /// The model as an FMU linked into this process.
    pub fn fmu(&self) -> RawFmu {
        RawFmu::linked(self.functions, fmu_runtime::xml::guid::<M>(), self.model_identifier)
    }

    /// An instance set up (tolerance 1e-6, start 0, stop 60 s) and initialized.
    pub fn initialized<'a>(&self, fmu: &'a RawFmu) -> RawInstance<'a> {
        let inst = fmu.instantiate_quiet(self.instance_name);
        assert_eq!(inst.setup(Some(1e-6), 0.0, Some(60.0)), OK);
        assert_eq!(inst.enter_init(), OK);
        assert_eq!(inst.exit_init(), OK);
        inst
    }

    /// Steps `k0..k0 + n` (time k H) with the inputs `input_at(k)` set before each step;
    /// returns the bits of every output `output_vrs` after every step.
    fn run(&self, inst: &RawInstance<'_>, k0: usize, n: usize) -> Vec<u64> {
        let mut out = Vec::new();
        let mut y = vec![0.0; self.output_vrs.len()];
        for k in k0..k0 + n {
            let s = k as f64;
            let u = (self.input_at)(s);
            assert_eq!(u.len(), self.input_vrs.len());
            assert_eq!(inst.set_real(&self.input_vrs, &u), OK);
            assert_eq!(inst.do_step(s * H, H), OK, "step {k}");
            assert_eq!(inst.get_real_into(&self.output_vrs, &mut y), OK);
            out.extend(y.iter().map(|x| x.to_bits()));
        }
        out
    }

    fn serialize(&self, inst: &RawInstance<'_>, s: fmi2FMUstate) -> Vec<u8> {
        let mut size = 0usize;
        assert_eq!(inst.serialized_fmu_state_size(s, Some(&mut size)), OK);
        let mut buf = vec![0u8; size];
        assert_eq!(inst.serialize_fmu_state(s, Some(&mut buf), size), OK);
        buf
    }
}

/// Every check of the suite on `M`, in this order:
/// 1. the model declares `canGetAndSetFMUstate` and `canSerializeFMUstate`;
/// 2. run, save, run, restore, rerun is bit-identical, also with a reused FMUstate
///    argument (overwritten in place);
/// 3. a serialized state continues identically in a fresh, only instantiated instance
///    (FMPy#304 / #811), and serializes to the same bytes again;
/// 4. wrong arguments are refused with fmi2Error, and `fmi2SetFMUstate` recovers from the
///    Error state, also after `fmi2Reset`.
pub fn fmu_state_suite<M: Model>(suite: &StateSuite<M>) {
    the_model_declares_both_capabilities::<M>();
    run_save_run_restore_rerun_is_bit_identical(suite);
    a_serialized_state_continues_identically_in_a_fresh_instance(suite);
    errors_are_refused_and_set_fmu_state_recovers(suite);
}

fn the_model_declares_both_capabilities<M: Model>() {
    let md = fmu_runtime::xml::model_description::<M>();
    assert!(md.contains("canGetAndSetFMUstate=\"true\""));
    assert!(md.contains("canSerializeFMUstate=\"true\""));
}

fn run_save_run_restore_rerun_is_bit_identical<M: Model>(suite: &StateSuite<M>) {
    let fmu = suite.fmu();
    let inst = suite.initialized(&fmu);
    suite.run(&inst, 0, 40);
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(inst.get_fmu_state(Some(&mut s)), OK);
    let reference = suite.run(&inst, 40, 60);
    assert_eq!(inst.set_fmu_state(s), OK);
    assert_eq!(suite.run(&inst, 40, 60), reference);
    // A reused FMUstate argument: overwritten in place, at t = 100 H.
    let first = s;
    assert_eq!(inst.get_fmu_state(Some(&mut s)), OK);
    assert_eq!(s, first);
    let reference = suite.run(&inst, 100, 20);
    assert_eq!(inst.set_fmu_state(s), OK);
    assert_eq!(suite.run(&inst, 100, 20), reference);
    assert_eq!(inst.free_fmu_state(Some(&mut s)), OK);
    assert!(s.is_null());
    assert_eq!(inst.free_fmu_state(Some(&mut s)), OK, "freeing NULL is a no-op");
}

fn a_serialized_state_continues_identically_in_a_fresh_instance<M: Model>(suite: &StateSuite<M>) {
    let fmu = suite.fmu();
    let a = suite.initialized(&fmu);
    suite.run(&a, 0, 30);
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(a.get_fmu_state(Some(&mut s)), OK);
    let bytes = suite.serialize(&a, s);
    let n = suite.n_variables;
    let expected = 94 + 38 + suite.model_identifier.len() + 8 * n + 8 * suite.n_states;
    assert_eq!(bytes.len(), expected);
    assert_eq!(bytes.len(), fmu_runtime::instance::state::serialized_size::<M>(&fmu_runtime::xml::guid::<M>()));
    eprintln!(
        "{}: {n} variables, {} states, serialized FMU state = {} bytes",
        suite.model_identifier,
        suite.n_states,
        bytes.len()
    );
    let reference = suite.run(&a, 30, 50);

    // FMPy#304 / #811: into an instance that is only instantiated.
    let b = fmu.instantiate_quiet("fresh");
    let mut d: fmi2FMUstate = null_mut();
    assert_eq!(b.deserialize_fmu_state(&bytes, Some(&mut d)), OK);
    assert_eq!(b.set_fmu_state(d), OK);
    assert_eq!(suite.run(&b, 30, 50), reference);
    assert_eq!(suite.serialize(&b, d), bytes, "the deserialized state serializes to the same bytes");
    assert_eq!(b.free_fmu_state(Some(&mut d)), OK);
    assert_eq!(a.free_fmu_state(Some(&mut s)), OK);
}

fn errors_are_refused_and_set_fmu_state_recovers<M: Model>(suite: &StateSuite<M>) {
    let fmu = suite.fmu();
    let inst = suite.initialized(&fmu);
    suite.run(&inst, 0, 10);
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(inst.get_fmu_state(Some(&mut s)), OK);
    let reference = suite.run(&inst, 10, 20);
    assert_eq!(inst.set_fmu_state(s), OK);

    assert_eq!(inst.get_fmu_state(None), ERROR);
    assert_eq!(inst.set_fmu_state(null_mut()), ERROR);
    assert_eq!(inst.free_fmu_state(None), ERROR);
    assert_eq!(inst.serialized_fmu_state_size(s, None), ERROR);
    let mut size = 0usize;
    assert_eq!(inst.serialized_fmu_state_size(s, Some(&mut size)), OK, "allowed in Error");
    assert_eq!(inst.serialize_fmu_state(s, None, size), ERROR);
    let mut buf = vec![0u8; size];
    assert_eq!(inst.serialize_fmu_state(s, Some(&mut buf), size - 1), ERROR, "buffer too small");
    assert_eq!(inst.serialize_fmu_state(s, Some(&mut buf), size), OK);
    let mut d: fmi2FMUstate = null_mut();
    assert_eq!(inst.deserialize_fmu_state(&buf[..size - 1], Some(&mut d)), ERROR, "truncated");
    buf[size / 3] ^= 0x10;
    assert_eq!(inst.deserialize_fmu_state(&buf, Some(&mut d)), ERROR, "corrupt");
    assert!(d.is_null());
    // A step in the Error state is refused; fmi2SetFMUstate is the way back.
    assert_eq!(inst.do_step(10.0 * H, H), ERROR);
    assert_eq!(inst.set_fmu_state(s), OK);
    assert_eq!(suite.run(&inst, 10, 20), reference);
    // And the state survives fmi2Reset.
    assert_eq!(inst.reset(), OK);
    assert_eq!(inst.set_fmu_state(s), OK);
    assert_eq!(suite.run(&inst, 10, 20), reference);
    assert_eq!(inst.free_fmu_state(Some(&mut s)), OK);
}
