//! Do-nothing FMU models for the benchmarks: the same variables (names, value references,
//! types, causalities, variabilities, start values, min/max) and the same number of states
//! as a real FMU of this workspace, run by the same runtime (`fmu-runtime`), but `do_step`
//! does nothing and the outputs keep their constant start values.
//!
//! An fmpy loop over two such FMUs costs what the master and the runtime cost; the
//! difference to the same loop over the real FMUs is the models' own share
//! (`scripts/bench.sh`, `docs/PERFORMANCE.md`).
//!
//! The variables come from the checked-in model descriptions (`modelDescription/*.xml`,
//! which a packaging test keeps equal to the generated ones), not from the model crates, so
//! a do-nothing FMU carries no model code at all.
//! Units, display units and dependencies are dropped (they cost nothing at run time).

use std::marker::PhantomData;
use std::sync::OnceLock;

use fmu_runtime::Model;
use fmu_runtime::vars::{
    Causality, DefaultExperiment, Dependencies, Initial, ModelInfo, VarType, Variability, Variable,
};

/// The checked-in model description of the plant.
pub const PLANT_XML: &str = include_str!("../../../../modelDescription/AuvCmgPlant.xml");
/// The checked-in model description of the controller.
pub const CONTROLLER_XML: &str = include_str!("../../../../modelDescription/FtcesoSmcController.xml");

/// Number of model states of `AuvCmgPlant`: 17 continuous, 3 latched signs (checked against the
/// model crate by `fmu-bench`'s tests).
pub const PLANT_STATES: usize = 20;
/// Number of states of `FtcesoSmcController` (checked likewise).
pub const CONTROLLER_STATES: usize = 14;

/// The most states a null model can mirror.
pub const MAX_STATES: usize = 32;

const fn info(model_identifier: &'static str, description: &'static str) -> ModelInfo {
    ModelInfo {
        model_identifier,
        description,
        author: "auv-cmg-fmu developers",
        version: "0.1.0",
        copyright: "auv-cmg-fmu developers",
        license: "MIT OR Apache-2.0",
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 60.0, tolerance: 1e-6, step_size: 0.001 },
        can_get_and_set_fmu_state: false,
        can_serialize_fmu_state: false,
        provides_directional_derivative: false,
        model_exchange: None,
    }
}

/// Model description facts of the null plant.
pub const PLANT_INFO: ModelInfo =
    info("NullAuvCmgPlant", "Do-nothing model with the variables of AuvCmgPlant (benchmarks only)");
/// Model description facts of the null controller.
pub const CONTROLLER_INFO: ModelInfo =
    info("NullFtcesoSmcController", "Do-nothing model with the variables of FtcesoSmcController (benchmarks only)");

fn leak(s: &str) -> &'static str {
    Box::leak(s.to_string().into_boxed_str())
}

/// The variable table of a model description (value references must be 0, 1, 2, ... in
/// document order, as this workspace's emitter writes them).
pub fn table_from_xml(xml: &str) -> Result<Vec<Variable>, String> {
    let doc = roxmltree::Document::parse(xml).map_err(|e| format!("model description: {e}"))?;
    let mut out = Vec::new();
    for sv in doc.descendants().filter(|n| n.has_tag_name("ScalarVariable")) {
        let name = sv.attribute("name").ok_or("ScalarVariable without name")?;
        let vr: u32 = sv.attribute("valueReference").and_then(|s| s.parse().ok()).ok_or("bad valueReference")?;
        if vr as usize != out.len() {
            return Err(format!("{name}: valueReference {vr} is not its position {}", out.len()));
        }
        let ty_node = sv.children().find(|n| n.is_element()).ok_or("ScalarVariable without type")?;
        let ty = match ty_node.tag_name().name() {
            "Real" => VarType::Real,
            "Integer" => VarType::Integer,
            "Boolean" => VarType::Boolean,
            other => return Err(format!("{name}: type {other} is not supported")),
        };
        let causality = match sv.attribute("causality").unwrap_or("local") {
            "parameter" => Causality::Parameter,
            "input" => Causality::Input,
            "output" => Causality::Output,
            "local" => Causality::Local,
            other => return Err(format!("{name}: causality {other} is not supported")),
        };
        let variability = match sv.attribute("variability").unwrap_or("continuous") {
            "constant" => Variability::Constant,
            "fixed" => Variability::Fixed,
            "tunable" => Variability::Tunable,
            "discrete" => Variability::Discrete,
            _ => Variability::Continuous,
        };
        let initial = match sv.attribute("initial") {
            None => None,
            Some("exact") => Some(Initial::Exact),
            Some("approx") => Some(Initial::Approx),
            Some(_) => Some(Initial::Calculated),
        };
        let num = |attr: &str| -> Result<Option<f64>, String> {
            match ty_node.attribute(attr) {
                None => Ok(None),
                Some("true") => Ok(Some(1.0)),
                Some("false") => Ok(Some(0.0)),
                Some(s) => s.parse().map(Some).map_err(|_| format!("{name}: {attr} = {s:?}")),
            }
        };
        let description = leak(sv.attribute("description").unwrap_or(name));
        let mut v = Variable::new(leak(name), ty, causality, variability, description);
        v.vr = vr;
        v.initial = initial;
        v.start = num("start")?.unwrap_or(0.0);
        v.min = num("min")?;
        v.max = num("max")?;
        v.dependencies =
            if causality == Causality::Output { Dependencies::NoKnowns } else { Dependencies::NotApplicable };
        out.push(v);
    }
    Ok(out)
}

fn cached(cell: &'static OnceLock<&'static [Variable]>, xml: &str) -> &'static [Variable] {
    cell.get_or_init(|| match table_from_xml(xml) {
        Ok(t) => Box::leak(t.into_boxed_slice()),
        // The XML is compiled in and checked by this crate's tests: unreachable in practice.
        Err(_) => &[],
    })
}

/// The null plant's variables (those of `modelDescription/AuvCmgPlant.xml`).
pub fn plant_table() -> &'static [Variable] {
    static T: OnceLock<&'static [Variable]> = OnceLock::new();
    cached(&T, PLANT_XML)
}

/// The null controller's variables (those of `modelDescription/FtcesoSmcController.xml`).
pub fn controller_table() -> &'static [Variable] {
    static T: OnceLock<&'static [Variable]> = OnceLock::new();
    cached(&T, CONTROLLER_XML)
}

/// What a null model copies from a real one.
pub trait Mirror: Send + Sync + 'static {
    /// The model description facts (with a model identifier of its own).
    const INFO: ModelInfo;
    /// The number of states.
    const N_STATES: usize;
    /// The variable table.
    fn table() -> &'static [Variable];
}

/// Mirrors `AuvCmgPlant`.
pub struct OfPlant;
impl Mirror for OfPlant {
    const INFO: ModelInfo = PLANT_INFO;
    const N_STATES: usize = PLANT_STATES;
    fn table() -> &'static [Variable] {
        plant_table()
    }
}

/// Mirrors `FtcesoSmcController`.
pub struct OfController;
impl Mirror for OfController {
    const INFO: ModelInfo = CONTROLLER_INFO;
    const N_STATES: usize = CONTROLLER_STATES;
    fn table() -> &'static [Variable] {
        controller_table()
    }
}

const STATE_NAMES: [&str; MAX_STATES] = [
    "x[1]", "x[2]", "x[3]", "x[4]", "x[5]", "x[6]", "x[7]", "x[8]", "x[9]", "x[10]", "x[11]", "x[12]", "x[13]",
    "x[14]", "x[15]", "x[16]", "x[17]", "x[18]", "x[19]", "x[20]", "x[21]", "x[22]", "x[23]", "x[24]", "x[25]",
    "x[26]", "x[27]", "x[28]", "x[29]", "x[30]", "x[31]", "x[32]",
];

/// The null model mirroring `T`: `T::N_STATES` states that stay at zero.
pub struct Null<T: Mirror> {
    x: [f64; MAX_STATES],
    _t: PhantomData<T>,
}

impl<T: Mirror> Clone for Null<T> {
    fn clone(&self) -> Self {
        Null { x: self.x, _t: PhantomData }
    }
}

impl<T: Mirror> Model for Null<T> {
    const INFO: ModelInfo = T::INFO;

    fn variables() -> &'static [Variable] {
        T::table()
    }

    fn state_names() -> &'static [&'static str] {
        &STATE_NAMES[..T::N_STATES]
    }

    fn new(_values: &[f64], _start_time: f64) -> Result<Self, String> {
        Ok(Null { x: [0.0; MAX_STATES], _t: PhantomData })
    }

    fn do_step(&mut self, _values: &[f64], _t: f64, _h: f64) -> Result<(), String> {
        Ok(())
    }

    fn outputs(&self, _values: &mut [f64], _t: f64) {}

    fn states(&self) -> &[f64] {
        &self.x[..T::N_STATES]
    }

    fn set_states(&mut self, states: &[f64]) {
        self.x[..T::N_STATES].copy_from_slice(states);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_parse_and_are_sound() {
        for (table, xml) in [(plant_table(), PLANT_XML), (controller_table(), CONTROLLER_XML)] {
            assert!(!table.is_empty());
            assert_eq!(table.len(), xml.matches("<ScalarVariable ").count());
            assert_eq!(fmu_runtime::vars::check_table(table), Vec::<String>::new());
        }
        assert!(STATE_NAMES.len() >= PLANT_STATES.max(CONTROLLER_STATES));
    }
}
