// A third FMU, unknown to the runtime: a first-order thermal system with its own units,
// magic numbers and variable table. It goes through the runtime's public API only (its
// model description is generated and checked, and the functions of `export_fmi2!`, with
// mangled names, instantiate, step, read and save/restore it), which shows that nothing of
// the plant or the controller is built into the runtime.
//
// The model sits in a module that denies `unsafe_code`, as a model crate's root does: the
// module `export_fmi2!` generates allows it for itself, so this compiles.

use std::ffi::CString;

use fmu_runtime::ffi::*;
use fmu_runtime::vars::{UnitDef, Variability, check_table_with};
use fmu_runtime::{Model, xml};

mod thermal {
    #![deny(unsafe_code)]

    use fmu_runtime::Model;
    use fmu_runtime::vars::{DefaultExperiment, ModelInfo, UnitDef, Variability, Variable, numbered};

    /// `T' = (T_amb + R P - T) / tau`: a body of temperature `T` heated with power `P`.
    #[derive(Clone, Debug)]
    pub struct Thermal {
        pub t: [f64; 1],
    }

    pub const UNITS: &[UnitDef] = &[
        UnitDef { name: "K", base: [0, 0, 0, 0, 1, 0, 0, 0], factor: 1.0, display: &[("mK", 1000.0)] },
        UnitDef { name: "W", base: [1, 2, -3, 0, 0, 0, 0, 0], factor: 1.0, display: &[] },
        UnitDef { name: "K/W", base: [-1, -2, 3, 0, 1, 0, 0, 0], factor: 1.0, display: &[] },
        UnitDef { name: "s", base: [0, 0, 1, 0, 0, 0, 0, 0], factor: 1.0, display: &[] },
    ];

    const RAW: &[Variable] = &[
        Variable::input("P", 0.0, Some("W"), "heating power"),
        Variable::output("T", Some("K"), "temperature").display("mK"),
        Variable::parameter("tau", Variability::Fixed, 2.0, Some("s"), "time constant"),
        Variable::parameter("R", Variability::Tunable, 0.5, Some("K/W"), "thermal resistance"),
        Variable::parameter("T_amb", Variability::Fixed, 293.0, Some("K"), "ambient temperature"),
    ];
    pub static VARS: [Variable; 5] = numbered::<5>(RAW);
    pub const P: u32 = 0;
    pub const T: u32 = 1;
    pub const TAU: usize = 2;
    pub const R: usize = 3;
    pub const T_AMB: usize = 4;

    impl Model for Thermal {
        const INFO: ModelInfo = ModelInfo {
            model_identifier: "Thermal",
            description: "first-order thermal system (test only)",
            author: "",
            version: "0",
            copyright: "",
            license: "",
            default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 10.0, tolerance: 1e-6, step_size: 0.1 },
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: false,
            model_exchange: None,
        };
        const UNITS: &'static [UnitDef] = UNITS;
        const INSTANCE_MAGIC: [u8; 8] = *b"THERMINS";
        const STATE_MAGIC: [u8; 8] = *b"THERMSTA";
        fn variables() -> &'static [Variable] {
            &VARS
        }
        fn state_names() -> &'static [&'static str] {
            &["T"]
        }
        fn new(values: &[f64], _t: f64) -> Result<Self, String> {
            Ok(Thermal { t: [values[T_AMB]] })
        }
        fn do_step(&mut self, values: &[f64], _t: f64, h: f64) -> Result<(), String> {
            let target = values[T_AMB] + values[R] * values[P as usize];
            self.t[0] = target + (self.t[0] - target) * libm::exp(-h / values[TAU]);
            Ok(())
        }
        fn outputs(&self, values: &mut [f64], _t: f64) {
            values[T as usize] = self.t[0];
        }
        fn states(&self) -> &[f64] {
            &self.t
        }
        fn set_states(&mut self, s: &[f64]) {
            self.t.copy_from_slice(s);
        }
    }

    fmu_runtime::export_fmi2!(Thermal, unmangled_if = any());
}

use thermal::fmi2_exports as e;
use thermal::{P, T, Thermal};

const OK: fmi2Status = 0;

#[test]
fn its_table_and_model_description_use_its_own_units() {
    assert_eq!(check_table_with(Thermal::variables(), Thermal::UNITS), Vec::<String>::new());
    let text = xml::model_description::<Thermal>();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let root = doc.root_element();
    assert_eq!(root.attribute("modelName"), Some("Thermal"));
    assert_eq!(root.attribute("guid"), Some(xml::guid::<Thermal>().as_str()));
    let units: Vec<_> = root
        .descendants()
        .filter(|n| n.has_tag_name("UnitDefinitions"))
        .flat_map(|n| n.children().filter(|c| c.has_tag_name("Unit")))
        .collect();
    let names: Vec<&str> = units.iter().map(|u| u.attribute("name").unwrap()).collect();
    assert_eq!(names, ["K", "W", "K/W", "s"], "the model's units, in its order, all used");
    let kelvin = units[0];
    let base = kelvin.children().find(|c| c.has_tag_name("BaseUnit")).unwrap();
    assert_eq!(base.attribute("K"), Some("1"));
    let display = kelvin.children().find(|c| c.has_tag_name("DisplayUnit")).unwrap();
    assert_eq!(display.attribute("name"), Some("mK"));
    let cats: Vec<&str> =
        root.descendants().filter(|n| n.has_tag_name("Category")).map(|n| n.attribute("name").unwrap()).collect();
    assert_eq!(cats, ["logStatusError", "logStatusWarning", "logEvents", "logCalls"], "the runtime's categories");
    // The unit table is part of what the GUID hashes.
    let other: Vec<UnitDef> = thermal::UNITS.iter().map(|u| UnitDef { factor: 2.0, ..*u }).collect();
    assert_ne!(xml::guid_with(&Thermal::INFO, Thermal::variables(), &other), xml::guid::<Thermal>());
    assert!(Thermal::variables().iter().any(|v| v.variability == Variability::Tunable));
}

/// An instance of `Thermal` through its exported functions, freed on drop.
struct Fmu(fmi2Component);

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: a live component, freed once.
        unsafe { e::fmi2FreeInstance(self.0) }
    }
}

fn instantiate() -> Fmu {
    let functions = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let name = CString::new("third").unwrap();
    let guid = CString::new(xml::guid::<Thermal>()).unwrap();
    // SAFETY: valid strings and callbacks for the duration of the call.
    let c = unsafe { e::fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &functions, 0, 0) };
    assert!(!c.is_null(), "instantiated");
    Fmu(c)
}

fn get_t(f: &Fmu) -> f64 {
    let mut v = [f64::NAN];
    // SAFETY: one value reference and one slot.
    assert_eq!(unsafe { e::fmi2GetReal(f.0, &T, 1, v.as_mut_ptr()) }, OK);
    v[0]
}

#[test]
fn it_steps_and_its_state_round_trips_through_the_runtime() {
    let f = instantiate();
    let h = 0.1;
    // SAFETY: a live component; the arrays have the lengths given.
    unsafe {
        assert_eq!(e::fmi2SetupExperiment(f.0, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(e::fmi2EnterInitializationMode(f.0), OK);
        assert_eq!(e::fmi2ExitInitializationMode(f.0), OK);
        assert_eq!(e::fmi2SetReal(f.0, &P, 1, &10.0), OK);
    }
    assert_eq!(get_t(&f), 293.0, "starts at the ambient temperature");
    let mut t_exact = 293.0;
    for k in 0..5 {
        // SAFETY: a live component.
        assert_eq!(unsafe { e::fmi2DoStep(f.0, k as f64 * h, h, 1) }, OK);
        let target = 293.0 + 0.5 * 10.0;
        t_exact = target + (t_exact - target) * libm::exp(-h / 2.0);
        assert_eq!(get_t(&f), t_exact, "the model's own step, bit for bit");
    }

    // Save, serialize, step on, then restore from the deserialized bytes.
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    let mut size = 0usize;
    // SAFETY: a live component and pointers to live locals.
    unsafe {
        assert_eq!(e::fmi2GetFMUstate(f.0, &mut s), OK);
        assert_eq!(e::fmi2SerializedFMUstateSize(f.0, s, &mut size), OK);
    }
    let mut bytes = vec![0 as fmi2Byte; size];
    // SAFETY: `bytes` has `size` bytes.
    assert_eq!(unsafe { e::fmi2SerializeFMUstate(f.0, s, bytes.as_mut_ptr(), size) }, OK);
    let raw: Vec<u8> = bytes.iter().map(|&b| b as u8).collect();
    assert_eq!(&raw[..8], b"THERMSTA", "the serialized state starts with the model's magic");
    let saved = get_t(&f);
    // SAFETY: a live component.
    assert_eq!(unsafe { e::fmi2DoStep(f.0, 5.0 * h, h, 1) }, OK);
    assert_ne!(get_t(&f), saved);
    let mut restored: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: `bytes` has `size` bytes; the states are live and freed once.
    unsafe {
        assert_eq!(e::fmi2DeSerializeFMUstate(f.0, bytes.as_ptr(), size, &mut restored), OK);
        assert_eq!(e::fmi2SetFMUstate(f.0, restored), OK);
        assert_eq!(get_t(&f), saved, "restored from the serialized bytes");
        // The in-memory state is marked with the model's magic too.
        assert_eq!(*(s as *const u64), u64::from_be_bytes(*b"THERMSTA"));
        assert_eq!(e::fmi2FreeFMUstate(f.0, &mut s), OK);
        assert_eq!(e::fmi2FreeFMUstate(f.0, &mut restored), OK);
    }
    // SAFETY: a live component.
    assert_eq!(unsafe { e::fmi2DoStep(f.0, 5.0 * h, h, 1) }, OK, "steps on from the restored time");
}
