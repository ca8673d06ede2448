//! Tests of the packaging: archives, documentation, checked-in model descriptions and the
//! exported symbols of the real libraries.

use fmu_runtime::{
    Causality, DefaultExperiment, Dependencies, Initial, Model, ModelInfo, VarType, Variability, Variable, xml,
};
use packaging::archive::{self, Entry};
use packaging::{CheckedIn, FmuSpec, UPDATE_COMMAND, Workspace, docs, fmu_specs, symbols};
use std::io::{Cursor, Read};
use std::path::PathBuf;

// ---------------------------------------------------------------------------------------
// A tiny private model, only for these tests.

const fn var(
    name: &'static str,
    vr: u32,
    ty: VarType,
    causality: Causality,
    variability: Variability,
    initial: Option<Initial>,
    start: f64,
) -> Variable {
    Variable {
        name,
        vr,
        ty,
        causality,
        variability,
        initial,
        start,
        unit: None,
        display_unit: None,
        min: None,
        max: None,
        nominal: None,
        description: "a test variable",
        dependencies: Dependencies::NotApplicable,
        initial_inputs: None,
        derivative_of: None,
    }
}

static VARS: &[Variable] = &[
    Variable {
        unit: Some("kg"),
        min: Some(1.0),
        max: Some(100.0),
        description: "Mass <m> & \"friends\"",
        ..var("body.mass", 0, VarType::Real, Causality::Parameter, Variability::Fixed, Some(Initial::Exact), 30.5)
    },
    var("gain", 1, VarType::Real, Causality::Parameter, Variability::Tunable, Some(Initial::Exact), 0.5),
    Variable {
        unit: Some("rad"),
        display_unit: Some("deg"),
        ..var("u.angle", 2, VarType::Real, Causality::Input, Variability::Continuous, None, 0.0)
    },
    Variable {
        unit: Some("m"),
        dependencies: Dependencies::NoKnowns,
        ..var(
            "y.position",
            3,
            VarType::Real,
            Causality::Output,
            Variability::Continuous,
            Some(Initial::Calculated),
            0.0,
        )
    },
    Variable {
        dependencies: Dependencies::Knowns(&["u.angle"]),
        ..var("y.command", 4, VarType::Real, Causality::Output, Variability::Continuous, Some(Initial::Calculated), 0.0)
    },
    Variable {
        dependencies: Dependencies::NoKnowns,
        ..var("y.saturated", 5, VarType::Boolean, Causality::Output, Variability::Discrete, Some(Initial::Exact), 0.0)
    },
    var("internal.count", 6, VarType::Integer, Causality::Local, Variability::Discrete, Some(Initial::Calculated), 0.0),
];

#[derive(Clone)]
struct TestFmu;

impl Model for TestFmu {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "TestFmu",
        description: "A model for the packaging tests",
        author: "Tests",
        version: "0.0.1",
        copyright: "(c) nobody",
        license: "MIT OR Apache-2.0",
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 2.0, tolerance: 1e-6, step_size: 0.05 },
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        provides_directional_derivative: false,
        model_exchange: None,
    };
    fn variables() -> &'static [Variable] {
        VARS
    }
    fn state_names() -> &'static [&'static str] {
        &[]
    }
    fn new(_: &[f64], _: f64) -> Result<Self, String> {
        Ok(TestFmu)
    }
    fn do_step(&mut self, _: &[f64], _: f64, _: f64) -> Result<(), String> {
        Ok(())
    }
    fn outputs(&self, _: &mut [f64], _: f64) {}
    fn states(&self) -> &[f64] {
        &[]
    }
    fn set_states(&mut self, _: &[f64]) {}
}

const FRAGMENT: &str = "<h2>Equations</h2>\n<p>x&#775; = v</p>";

fn spec(doc_html: &'static str) -> FmuSpec {
    FmuSpec::of::<TestFmu>("no-such-package", "test_fmu", doc_html)
}

const FAKE_LIB: &[u8] = b"\x7fELF not really a library";

fn read_zip(bytes: &[u8]) -> Vec<(String, Vec<u8>, zip::DateTime, zip::CompressionMethod, bool)> {
    let mut zip = zip::ZipArchive::new(Cursor::new(bytes)).expect("a zip archive");
    (0..zip.len())
        .map(|i| {
            let mut f = zip.by_index(i).unwrap();
            let mut data = Vec::new();
            f.read_to_end(&mut data).unwrap();
            (f.name().unwrap().to_string(), data, f.last_modified().expect("a timestamp"), f.compression(), f.is_dir())
        })
        .collect()
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("packaging-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

// ---------------------------------------------------------------------------------------
// Archives.

#[test]
fn fmu_archive_is_deterministic_sorted_and_timestamped() {
    let s = spec(FRAGMENT);
    let a = archive::fmu_archive(&s, "linux64", "so", FAKE_LIB.to_vec()).unwrap();
    let b = archive::fmu_archive(&s, "linux64", "so", FAKE_LIB.to_vec()).unwrap();
    assert_eq!(a, b, "two runs give byte-identical archives");

    let entries = read_zip(&a);
    let names: Vec<&str> = entries.iter().map(|e| e.0.as_str()).collect();
    assert_eq!(names, ["binaries/linux64/TestFmu.so", "documentation/index.html", "modelDescription.xml"]);
    let mut sorted = names.clone();
    sorted.sort();
    assert_eq!(names, sorted);
    let ts = archive::timestamp();
    for (name, _, modified, method, is_dir) in &entries {
        assert!(!is_dir, "{name}: no directory entries");
        assert!(!name.contains('\\') && !name.starts_with('/') && !name.starts_with("./"));
        assert_eq!(*modified, ts, "{name}: fixed timestamp");
        assert_eq!(*method, zip::CompressionMethod::Deflated, "{name}");
    }
    assert_eq!(entries[0].1, FAKE_LIB);
    assert_eq!(entries[2].1, xml::model_description::<TestFmu>().into_bytes());
    assert_eq!(entries[1].1, docs::index_html(&s, &["linux64"]).into_bytes());
}

#[test]
fn timestamp_is_the_generation_date() {
    let ts = archive::timestamp();
    let date = format!(
        "{:04}-{:02}-{:02}T{:02}:{:02}:{:02}Z",
        ts.year(),
        ts.month(),
        ts.day(),
        ts.hour(),
        ts.minute(),
        ts.second()
    );
    assert_eq!(date, xml::GENERATION_DATE);
}

#[test]
fn zip_is_independent_of_entry_order() {
    let entries =
        vec![Entry::file("b.txt", "b"), Entry::executable("a/lib.so", vec![1u8, 2, 3]), Entry::file("a.txt", "a")];
    let mut reversed = entries.clone();
    reversed.reverse();
    let a = archive::zip_deterministic(entries).unwrap();
    assert_eq!(a, archive::zip_deterministic(reversed).unwrap());
    let names: Vec<String> = read_zip(&a).into_iter().map(|e| e.0).collect();
    assert_eq!(names, ["a.txt", "a/lib.so", "b.txt"]);
}

#[test]
fn zip_rejects_bad_names() {
    for bad in ["", "a\\b", "/abs", "./x", "a/../b", "a//b", "dir/"] {
        assert!(archive::zip_deterministic(vec![Entry::file(bad, "x")]).is_err(), "{bad:?}");
    }
    let dup = vec![Entry::file("x", "1"), Entry::file("x", "2")];
    assert!(archive::zip_deterministic(dup).is_err());
}

// ---------------------------------------------------------------------------------------
// Documentation.

fn section<'a>(html: &'a str, id: &str) -> &'a str {
    let start = html.find(&format!("<section id=\"{id}\">")).unwrap_or_else(|| panic!("no {id}"));
    let end = html[start..].find("</section>").unwrap() + start;
    &html[start..end]
}

#[test]
fn documentation_page() {
    let s = spec(FRAGMENT);
    let html = docs::index_html(&s, &["linux64"]);
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.contains("<meta charset=\"utf-8\">"));
    assert!(!html.contains("http://") && !html.contains("https://"), "self-contained");
    assert!(html.contains(&xml::guid::<TestFmu>()));
    assert!(html.contains(xml::GENERATION_TOOL));

    // The fragment is included verbatim between the markers.
    let begin = html.find(docs::FRAGMENT_BEGIN).unwrap();
    let end = html.find(docs::FRAGMENT_END).unwrap();
    assert!(html[begin..end].contains(FRAGMENT));

    let interface = section(&html, "interface");
    let parameters = section(&html, "parameters");
    for name in ["u.angle", "y.position", "y.command", "y.saturated"] {
        assert!(interface.contains(name), "{name} in the interface table");
        assert!(!parameters.contains(name));
    }
    for name in ["body.mass", "gain"] {
        assert!(parameters.contains(name), "{name} in the parameter table");
        assert!(!interface.contains(name));
    }
    assert!(section(&html, "locals").contains("internal.count"));
    // Escaped description, start/min/max, unit with display unit, dependencies.
    assert!(parameters.contains("Mass &lt;m&gt; &amp; &quot;friends&quot;"));
    assert!(parameters.contains(">30.5<") && parameters.contains(">1.0<") && parameters.contains(">100.0<"));
    assert!(interface.contains("rad (display deg)"));
    assert!(interface.contains("no input (states only)"));
    assert!(interface.contains("<code>u.angle</code>"));
    assert!(interface.contains("calculated"), "no start for initial=calculated");
}

#[test]
fn documentation_without_fragment_has_no_placeholder() {
    let html = docs::index_html(&spec(""), &["linux64"]);
    let marked = format!("{}\n{}", docs::FRAGMENT_BEGIN, docs::FRAGMENT_END);
    assert!(html.contains(&marked), "the marked spot is still there, empty");
    assert!(!html.contains("<section id=\"model\">"));
    assert!(!html.to_lowercase().contains("todo") && !html.to_lowercase().contains("placeholder"));
}

// ---------------------------------------------------------------------------------------
// The checked-in model descriptions.

#[test]
fn checked_in_model_descriptions_match_the_generated_ones() {
    let ws = Workspace::locate().unwrap();
    assert!(ws.root.join("packaging").is_dir(), "{}", ws.root.display());
    let specs = fmu_specs();
    let mut problems = Vec::new();
    for s in &specs {
        assert!(s.fmi3.is_some(), "{}: every shipped FMU has an FMI 3.0 edition", s.model_identifier);
        // FMI 2.0 (modelDescription/<id>.xml), then FMI 3.0 (modelDescription/fmi3/<id>.xml).
        for c in packaging::compare_all_checked_in(&ws, s) {
            match c {
                CheckedIn::Matches => {}
                CheckedIn::Missing(p) => problems.push(format!("{} is missing", p.display())),
                CheckedIn::Differs(p) => problems.push(format!(
                    "{} differs from the model description generated from the variable table of {}",
                    p.display(),
                    s.model_identifier
                )),
            }
        }
    }
    // No stale copy of a model that is no longer packaged.
    for (dir, shown) in [
        (ws.model_description_dir(), "modelDescription".to_owned()),
        (ws.model_description_dir().join(packaging::FMI3_DIR), format!("modelDescription/{}", packaging::FMI3_DIR)),
    ] {
        let Ok(dir) = std::fs::read_dir(dir) else { continue };
        for f in dir.flatten() {
            let name = f.file_name().to_string_lossy().into_owned();
            if let Some(id) = name.strip_suffix(".xml")
                && !specs.iter().any(|s| s.model_identifier == id)
            {
                problems.push(format!("{shown}/{name} belongs to no FMU in fmu_specs()"));
            }
        }
    }
    assert!(
        problems.is_empty(),
        "{}\nIf the change of the model description is intended, refresh the checked-in copies \
         with\n    {UPDATE_COMMAND}\nand review the diff.",
        problems.join("\n")
    );
}

#[test]
fn update_writes_only_what_differs() {
    let dir = temp_dir("update");
    let ws = Workspace { root: dir.clone(), target_dir: dir.join("target") };
    let s = spec("");
    let written = packaging::update_model_descriptions(&ws, &[s]).unwrap();
    assert_eq!(written, [dir.join("modelDescription/TestFmu.xml"), dir.join("modelDescription/fmi3/TestFmu.xml")]);
    assert_eq!(packaging::compare_checked_in(&ws, &s), CheckedIn::Matches);
    assert_eq!(packaging::compare_checked_in3(&ws, &s), Some(CheckedIn::Matches));
    assert_eq!(std::fs::read_to_string(&written[1]).unwrap(), fmu_runtime::xml3::model_description3::<TestFmu>());
    assert!(packaging::update_model_descriptions(&ws, &[s]).unwrap().is_empty());
    std::fs::write(&written[0], "stale").unwrap();
    assert!(matches!(packaging::compare_checked_in(&ws, &s), CheckedIn::Differs(_)));
    assert_eq!(packaging::compare_checked_in3(&ws, &s), Some(CheckedIn::Matches), "the FMI 3.0 copy is apart");
    std::fs::write(&written[1], "stale").unwrap();
    assert_eq!(packaging::update_model_descriptions(&ws, &[s]).unwrap(), written, "both rewritten");
    let fmi2_only = FmuSpec { fmi3: None, ..s };
    assert_eq!(packaging::compare_checked_in3(&ws, &fmi2_only), None);
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---------------------------------------------------------------------------------------
// Exported symbols.

#[test]
fn export_check_rules() {
    let all: Vec<String> = symbols::REQUIRED_FMI2_CS_FUNCTIONS
        .iter()
        .chain(symbols::REQUIRED_FMI3_FUNCTIONS)
        .map(|s| s.to_string())
        .collect();
    assert_eq!(symbols::check_exports(&all), Ok(()));
    let mut with_me = all.clone();
    with_me.push("fmi2SetTime".into());
    assert_eq!(symbols::check_exports(&with_me), Ok(()), "Model Exchange functions are fine");
    let mut leaked = all.clone();
    leaked.push("rust_eh_personality".into());
    let err = symbols::check_exports(&leaked).unwrap_err();
    assert!(err.contains("rust_eh_personality"), "{err}");
    let err = symbols::check_exports(&all[1..]).unwrap_err();
    assert!(err.contains("fmi2GetTypesPlatform"), "{err}");
}

/// Compiles a small cdylib with one FMI function and one stray export, and checks that
/// the reader sees exactly those two and the check rejects the stray one.
#[test]
fn export_reader_on_a_real_cdylib() {
    let dir = temp_dir("cdylib");
    let src = dir.join("fixture.rs");
    std::fs::write(
        &src,
        "#[unsafe(no_mangle)] pub extern \"C\" fn fmi2GetVersion() -> *const u8 { c\"2.0\".as_ptr().cast() }\n\
         #[unsafe(no_mangle)] pub extern \"C\" fn stray_helper(x: i32) -> i32 { x + 1 }\n\
         pub fn not_exported() -> i32 { 7 }\n",
    )
    .unwrap();
    let (_, ext) = packaging::cargo::host_platform().unwrap();
    let lib = dir.join(format!("libfixture.{ext}"));
    let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
    let status = std::process::Command::new(rustc)
        .args(["--edition", "2024", "--crate-type", "cdylib", "-O", "-o"])
        .arg(&lib)
        .arg(&src)
        .status()
        .expect("rustc runs");
    assert!(status.success());
    let names = symbols::exported_symbols(&std::fs::read(&lib).unwrap()).unwrap();
    assert_eq!(names, ["fmi2GetVersion", "stray_helper"]);
    let err = symbols::check_exports(&names).unwrap_err();
    assert!(err.contains("stray_helper") && err.contains("fmi2DoStep"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Builds the real FMU libraries in release mode (as `cargo run -p packaging` does) and
/// checks their dynamic symbol tables.
#[test]
fn release_libraries_export_only_fmi2_symbols() {
    let specs = fmu_specs();
    if specs.is_empty() {
        eprintln!("fmu_specs() is empty: no library to check");
        return;
    }
    let ws = Workspace::locate().unwrap();
    let libs = packaging::cargo::build_libraries(&ws, &specs).unwrap();
    for s in &specs {
        let bytes = std::fs::read(&libs[s.lib_name]).unwrap();
        if let Err(e) = symbols::check_library(&bytes) {
            panic!("{}: {e}", s.model_identifier);
        }
    }
}
