//! The FMI 3.0 editions (`target/fmu/fmi3/`) run by the `fmi` crate's FMI 3.0 import
//! (`fmi::fmi3`, through `fmu_host::sim3`) in `cross_master`'s loop, against the FMI 2.0
//! editions run by `fmu_host::closed_loop` (the C-ABI Gauss-Seidel loop of
//! `python/auvcmg/loop.py`): two masters that share no code, two editions of the same model
//! code, so every value must be equal to the bit.
//!
//! - Case 1 and Case 2 (start values of single array elements, `a_d[2]`, `q_d0[1]`), their
//!   full 60 s at 1 ms, every communication point recorded: all Real outputs of both FMUs
//!   (37 of the plant, 45 of the controller; `singular`, the one Boolean, is not a `Float64`
//!   column of the `fmi`-crate master) equal to the bit to the C-ABI loop's;
//! - the other two exchange schemes (Jacobi, sequential plant first) and an FMI 3.0 plant
//!   with the FMI 2.0 controller, 5 s: the FMI 3.0 run equal to the bit to the same
//!   master's FMI 2.0 run;
//! - fmi 0.8 refuses the archives' model descriptions as they are (fmi-schema 0.8.0 has no
//!   `unit`, `displayUnit`, `nominal` on a `Float64` variable, `fmu_host::sim3`), and what
//!   `sim3` gives it instead differs from the archive's by exactly those attributes. When
//!   this test fails because the import succeeds, `sim3`'s workaround is to go.

use fmu_host::cross_master as master;

use std::io::Read;

use fmi::fmi3::import::Fmi3Import;
use fmu_host::closed_loop::{self, LoopSpec, Side};
use fmu_host::md::Type;
use fmu_host::paths;
use fmu_host::sim::Fmu;
use fmu_host::sim3::{Fmu3, REFUSED_FLOAT64_ATTRIBUTES, without_float64_attributes};
use master::{Case, Edition, Recording, Run, Scheme, TimeGrid};

fn case(name: &str) -> Case {
    let path = paths::fmu_dir().join("cases").join(format!("{name}.json"));
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e}; package first: cargo run --release -p packaging", path.display()));
    master::parse_case(&text).unwrap()
}

fn editions3() -> (Edition, Edition) {
    let load = |id: &str| Edition::Fmi3(Fmu3::from_path(&paths::require_fmu3(id)).unwrap_or_else(|e| panic!("{e}")));
    (load(paths::PLANT_ID), load(paths::CONTROLLER_ID))
}

fn editions2() -> (Edition, Edition) {
    (Edition::Fmi2(Fmu::plant()), Edition::Fmi2(Fmu::from_path(&paths::controller_fmu())))
}

/// `plant.<name>` and `controller.<name>` of every Real output, in model-description order
/// (the order of `closed_loop::run`'s rows).
fn real_output_columns(p: &Side, c: &Side) -> Vec<String> {
    let cols = |side: &Side, prefix: &str| -> Vec<String> {
        side.md
            .vars
            .iter()
            .filter(|v| v.causality == "output" && v.ty == Type::Real)
            .map(|v| format!("{prefix}.{}", v.name))
            .collect()
    };
    let mut out = cols(p, "plant");
    out.extend(cols(c, "controller"));
    out
}

fn run3(
    p: &Edition,
    c: &Edition,
    cs: &Case,
    scheme: Scheme,
    steps: usize,
    every: usize,
    columns: &[String],
) -> Recording {
    let run =
        Run { case: cs, scheme, grid: TimeGrid::Float, h: cs.step_size, steps, every, columns, instance_suffix: "" };
    master::run_editions(p, c, &run).unwrap_or_else(|e| panic!("{} {scheme:?}: {e}", cs.name))
}

#[test]
fn fmi_crate_fmi3_loop_equals_the_fmi2_c_abi_loop_over_the_full_cases() {
    let (p2, c2) = (Side::plant(), Side::controller());
    let (p3, c3) = editions3();
    let columns = real_output_columns(&p2, &c2);
    let n_real = columns.len();
    for name in ["Case1", "Case2"] {
        let cs = case(name);
        let steps = fmu_host::sim::steps(cs.stop_time, cs.step_size).unwrap();
        let params = |side: &Side, ps: &[(String, f64)]| ps.iter().map(|(k, v)| (side.md.vr(k), *v)).collect();
        let spec = LoopSpec {
            steps,
            h: cs.step_size,
            plant_params: params(&p2, &cs.plant),
            controller_params: params(&c2, &cs.controller),
            record_every: 1,
        };
        let reference = closed_loop::run(&p2, &c2, &spec, &format!("fmi2-{name}")).unwrap_or_else(|e| panic!("{e}"));
        let rec = run3(&p3, &c3, &cs, Scheme::GaussSeidel, steps, 1, &columns);
        assert_eq!(rec.rows.len(), steps + 1, "{name}: rows");
        assert_eq!(reference.rows.len(), steps + 1, "{name}: rows of the C-ABI loop");
        for (i, (row, want)) in rec.rows.iter().zip(&reference.rows).enumerate() {
            assert_eq!(rec.times[i].to_bits(), reference.times[i], "{name}: time of row {i}");
            for (k, (x, w)) in row.iter().zip(&want[..n_real]).enumerate() {
                assert_eq!(
                    x.to_bits(),
                    *w,
                    "{name}: {} at t = {}: {x:e} (fmi crate, FMI 3.0) vs {:e} (C ABI, FMI 2.0)",
                    columns[k],
                    rec.times[i],
                    f64::from_bits(*w)
                );
            }
        }
        eprintln!(
            "{name}: {} s at {} s, {} rows x {n_real} Real outputs equal to the bit (FMI 3.0 fmi crate vs FMI 2.0 C ABI)",
            cs.stop_time,
            cs.step_size,
            rec.rows.len()
        );
    }
}

#[test]
fn every_scheme_and_a_mixed_pair_equal_the_fmi2_run_of_the_same_master() {
    const STOP: f64 = 5.0;
    let (p3, c3) = editions3();
    let (p2, c2) = editions2();
    let columns = master::default_columns();
    for name in ["Case1", "Case2"] {
        let cs = case(name);
        let steps = fmu_host::sim::steps(STOP, cs.step_size).unwrap();
        for scheme in [Scheme::GaussSeidel, Scheme::Jacobi, Scheme::SequentialPlantFirst] {
            let two = run3(&p2, &c2, &cs, scheme, steps, 10, &columns);
            let three = run3(&p3, &c3, &cs, scheme, steps, 10, &columns);
            assert!(three.bit_identical(&two), "{name} {scheme:?}: the FMI 3.0 run differs from the FMI 2.0 run");
        }
        let two = run3(&p2, &c2, &cs, Scheme::GaussSeidel, steps, 10, &columns);
        let mixed = run3(&p3, &c2, &cs, Scheme::GaussSeidel, steps, 10, &columns);
        assert!(mixed.bit_identical(&two), "{name}: FMI 3.0 plant with the FMI 2.0 controller differs");
    }
}

fn description_in(path: &std::path::Path) -> String {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    let mut xml = String::new();
    zip.by_name("modelDescription.xml").unwrap().read_to_string(&mut xml).unwrap();
    xml
}

#[test]
fn fmi_0_8_refuses_the_packaged_fmi3_descriptions_and_sim3_drops_exactly_three_attributes() {
    for id in [paths::PLANT_ID, paths::CONTROLLER_ID] {
        let path = paths::require_fmu3(id);
        let err = fmi::import::from_path::<Fmi3Import>(&path).err().map(|e| format!("{e:?}"));
        assert!(
            err.as_deref().is_some_and(|e| e.contains(r#"UnknownField { name: "FmiFloat64", field: "unit" }"#)),
            "{id}: fmi::import::from_path no longer fails on the unit of a Float64 ({err:?}): drop the workaround of \
             fmu_host::sim3 and this test"
        );
        let fmu = Fmu3::from_path(&path).unwrap();
        assert!(fmu.refused.as_deref().is_some_and(|e| e.contains("unit")), "{id}: {:?}", fmu.refused);
        // The description given to the crate: the archive's, element for element, attribute for
        // attribute, but for the three on Float64 variables.
        let xml = description_in(&path);
        let stripped = without_float64_attributes(&xml, &REFUSED_FLOAT64_ATTRIBUTES);
        let (a, b) = (roxmltree::Document::parse(&xml).unwrap(), roxmltree::Document::parse(&stripped).unwrap());
        let (ea, eb): (Vec<_>, Vec<_>) = (
            a.descendants().filter(|n| n.is_element()).collect(),
            b.descendants().filter(|n| n.is_element()).collect(),
        );
        assert_eq!(ea.len(), eb.len(), "{id}: elements");
        let mut dropped = 0;
        for (x, y) in ea.iter().zip(&eb) {
            assert_eq!(x.tag_name(), y.tag_name());
            let keep: Vec<(&str, &str)> = x
                .attributes()
                .filter(|at| !(x.has_tag_name("Float64") && REFUSED_FLOAT64_ATTRIBUTES.contains(&at.name())))
                .map(|at| (at.name(), at.value()))
                .collect();
            dropped += x.attributes().len() - keep.len();
            let got: Vec<(&str, &str)> = y.attributes().map(|at| (at.name(), at.value())).collect();
            assert_eq!(keep, got, "{id}: attributes of {:?}", x.attribute("name"));
        }
        assert!(dropped > 0, "{id}: nothing dropped");
        eprintln!(
            "{id}: fmi 0.8 refuses the packaged description; sim3 drops {dropped} attributes (unit, displayUnit, nominal)"
        );
    }
}
