//! The model crates as rlibs carry no unmangled `fmi2*` or `fmi3*` symbols, so a binary may
//! link both.
//!
//! Both crates define their C ABI with `fmu_runtime::export_fmi2!(Model, unmangled_if =
//! feature = "export-symbols")`; only the packaged cdylib is built with that feature
//! (`packaging::cargo::build_libraries`). Were it on here (a dependency enabling it, which
//! Cargo's feature unification would spread to every build of the workspace), this test
//! binary, which links both rlibs, would get one definition of each `fmi2*` symbol chosen
//! by the linker, and calls through one crate's path would run the other model (finding 2
//! of docs/RELIABILITY.md). The packaged libraries' exports are checked in `abi.rs`.

#![allow(non_snake_case)]

use std::ffi::CString;

use auv_cmg_plant::fmi2_exports as plant;
use fmu_runtime::ffi::{
    fmi2CallbackFunctions, fmi2DoStepTYPE as DoStep, fmi2FreeInstanceTYPE as Free, fmi2GetRealTYPE as GetReal,
    fmi2InstantiateTYPE as Instantiate,
};
use ftceso_smc_controller::fmi2_exports as controller;
use object::{Object, ObjectSymbol};

/// Addresses of a few functions of each crate, used at run time so that they are linked.
fn addresses() -> [(&'static str, usize, usize); 4] {
    let (pi, ci): (Instantiate, Instantiate) = (plant::fmi2Instantiate, controller::fmi2Instantiate);
    let (pg, cg): (GetReal, GetReal) = (plant::fmi2GetReal, controller::fmi2GetReal);
    let (pd, cd): (DoStep, DoStep) = (plant::fmi2DoStep, controller::fmi2DoStep);
    type GetFloat64 = unsafe extern "C" fn(*mut std::ffi::c_void, *const u32, usize, *mut f64, usize) -> u32;
    let (p3, c3): (GetFloat64, GetFloat64) =
        (auv_cmg_plant::fmi3_exports::fmi3GetFloat64, ftceso_smc_controller::fmi3_exports::fmi3GetFloat64);
    [
        ("fmi2Instantiate", pi as usize, ci as usize),
        ("fmi2GetReal", pg as usize, cg as usize),
        ("fmi2DoStep", pd as usize, cd as usize),
        ("fmi3GetFloat64", p3 as usize, c3 as usize),
    ]
}

#[test]
fn each_crate_keeps_its_own_functions() {
    for (name, p, c) in addresses() {
        assert_ne!(p, c, "{name}: the plant's and the controller's are the same function");
    }
}

#[test]
fn each_crates_instantiate_runs_its_own_model() {
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let name = c"rlib";
    let plant_guid = CString::new(fmu_runtime::xml::guid::<auv_cmg_plant::Plant>()).unwrap();
    let ctrl_guid = CString::new(fmu_runtime::xml::guid::<ftceso_smc_controller::Controller>()).unwrap();
    // SAFETY: valid NUL-terminated strings and callbacks for the duration of each call; a
    // returned component is freed by the same crate's fmi2FreeInstance.
    unsafe {
        let sides: [(&str, Instantiate, Free, &CString, &CString); 2] = [
            ("plant", plant::fmi2Instantiate, plant::fmi2FreeInstance, &plant_guid, &ctrl_guid),
            ("controller", controller::fmi2Instantiate, controller::fmi2FreeInstance, &ctrl_guid, &plant_guid),
        ];
        for (what, instantiate, free, guid, other) in sides {
            let c = instantiate(name.as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &callbacks, 0, 0);
            assert!(!c.is_null(), "{what}: refused its own GUID (the other model's code ran)");
            free(c);
            let c = instantiate(name.as_ptr(), 1, other.as_ptr(), std::ptr::null(), &callbacks, 0, 0);
            assert!(c.is_null(), "{what}: accepted the other model's GUID");
        }
    }
}

#[test]
fn this_binary_defines_no_unmangled_fmi2_or_fmi3_symbol() {
    let exe = std::env::current_exe().expect("current_exe");
    let bytes = std::fs::read(&exe).unwrap_or_else(|e| panic!("read {}: {e}", exe.display()));
    let file = object::File::parse(&*bytes).expect("parse the test binary");
    let names: Vec<&str> = file
        .symbols()
        .chain(file.dynamic_symbols())
        .filter(|s| s.is_definition())
        .filter_map(|s| s.name().ok())
        .collect();
    let unmangled: Vec<&str> = names
        .iter()
        .copied()
        .filter(|n| {
            let n = n.strip_prefix('_').unwrap_or(n);
            n.starts_with("fmi2") || n.starts_with("fmi3")
        })
        .collect();
    assert!(unmangled.is_empty(), "unmangled fmi2* or fmi3* symbols from the model rlibs: {unmangled:?}");
    // Not vacuous: the symbol table is there and holds the crates' (mangled) functions.
    for krate in ["auv_cmg_plant", "ftceso_smc_controller"] {
        let found = names.iter().any(|n| n.contains(krate) && n.contains("fmi2_exports") && n.contains("fmi2GetReal"));
        assert!(found, "no mangled {krate}::fmi2_exports::fmi2GetReal in the symbol table of {}", exe.display());
        let found3 =
            names.iter().any(|n| n.contains(krate) && n.contains("fmi3_exports") && n.contains("fmi3GetFloat64"));
        assert!(found3, "no mangled {krate}::fmi3_exports::fmi3GetFloat64 in the symbol table of {}", exe.display());
    }
    assert_eq!(addresses().len(), 4);
}
