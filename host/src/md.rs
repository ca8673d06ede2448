//! The variables of a packaged FMU, read from the `modelDescription.xml` in its archive
//! (with every attribute the `fmi` crate's schema drops, such as `min` and `max`), so that
//! tests can loop over the model description instead of naming variables.

use std::path::Path;

/// The type element of a scalar variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Type {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

/// One `<ScalarVariable>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Var {
    pub name: String,
    pub vr: u32,
    pub ty: Type,
    /// `parameter`, `calculatedParameter`, `input`, `output`, `local`, `independent`.
    pub causality: String,
    /// `constant`, `fixed`, `tunable`, `discrete`, `continuous`.
    pub variability: String,
    /// The `initial` attribute as written (`None` when absent).
    pub initial: Option<String>,
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub nominal: Option<f64>,
    /// `derivative`: the 1-based index of the state this variable is the derivative of.
    pub derivative: Option<usize>,
}

impl Var {
    pub fn is_input(&self) -> bool {
        self.causality == "input"
    }
    pub fn is_parameter(&self) -> bool {
        self.causality == "parameter"
    }
    pub fn is_fixed(&self) -> bool {
        self.variability == "fixed"
    }
    pub fn is_tunable(&self) -> bool {
        self.variability == "tunable"
    }
    pub fn is_constant(&self) -> bool {
        self.variability == "constant"
    }
    /// Outputs, locals and calculated parameters: what the FMU computes.
    pub fn is_computed(&self) -> bool {
        matches!(self.causality.as_str(), "output" | "local" | "calculatedParameter")
    }
}

/// One `<Unknown>` of `ModelStructure/Outputs` or `ModelStructure/InitialUnknowns`, as
/// written: `index` and `dependencies` are 1-based indices into [`ModelDescription::vars`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unknown {
    pub index: usize,
    /// `None`: no `dependencies` attribute ("depends on all Knowns").
    pub dependencies: Option<Vec<usize>>,
    /// `None`: no `dependenciesKind` attribute ("no particular structure").
    pub dependencies_kind: Option<Vec<String>>,
}

/// The variables of a model description, in document order, its GUID and its
/// `ModelStructure` (without `Derivatives`, which these Co-Simulation FMUs do not write).
#[derive(Clone, Debug)]
pub struct ModelDescription {
    pub guid: String,
    pub model_identifier: String,
    pub vars: Vec<Var>,
    pub outputs: Vec<Unknown>,
    /// `ModelStructure/Derivatives` (Model Exchange), in state-vector order.
    pub derivatives: Vec<Unknown>,
    pub initial_unknowns: Vec<Unknown>,
    /// `numberOfEventIndicators` (0 when absent).
    pub number_of_event_indicators: usize,
}

impl ModelDescription {
    /// Parses `modelDescription.xml` of an unzipped FMU.
    pub fn read(unzipped: &Path) -> ModelDescription {
        let path = unzipped.join("modelDescription.xml");
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        Self::parse(&text)
    }

    pub fn parse(xml: &str) -> ModelDescription {
        let doc = roxmltree::Document::parse(xml).expect("modelDescription.xml is well-formed");
        let root = doc.root_element();
        let guid = root.attribute("guid").expect("guid").to_string();
        let model_identifier = root
            .children()
            .find(|n| n.has_tag_name("CoSimulation"))
            .and_then(|n| n.attribute("modelIdentifier"))
            .expect("CoSimulation modelIdentifier")
            .to_string();
        let num = |n: roxmltree::Node<'_, '_>, a: &str| -> Option<f64> {
            n.attribute(a).map(|v| match v {
                "true" => 1.0,
                "false" => 0.0,
                _ => v.parse().unwrap_or_else(|_| panic!("attribute {a} = {v:?} is not a number")),
            })
        };
        let mut vars = Vec::new();
        for sv in root.descendants().filter(|n| n.has_tag_name("ScalarVariable")) {
            let elem = sv.children().find(|n| n.is_element()).expect("type element");
            let ty = match elem.tag_name().name() {
                "Real" => Type::Real,
                "Integer" => Type::Integer,
                "Boolean" => Type::Boolean,
                "String" => Type::String,
                "Enumeration" => Type::Enumeration,
                other => panic!("unknown type element {other}"),
            };
            vars.push(Var {
                name: sv.attribute("name").expect("name").to_string(),
                vr: sv.attribute("valueReference").expect("valueReference").parse().expect("vr"),
                ty,
                causality: sv.attribute("causality").unwrap_or("local").to_string(),
                variability: sv.attribute("variability").unwrap_or("continuous").to_string(),
                initial: sv.attribute("initial").map(str::to_owned),
                start: num(elem, "start"),
                min: num(elem, "min"),
                max: num(elem, "max"),
                nominal: num(elem, "nominal"),
                derivative: elem.attribute("derivative").map(|d| d.parse().expect("derivative is an index")),
            });
        }
        let structure = root.children().find(|n| n.has_tag_name("ModelStructure"));
        let unknowns = |list: &str| -> Vec<Unknown> {
            let Some(list) = structure.and_then(|s| s.children().find(|n| n.has_tag_name(list))) else {
                return Vec::new();
            };
            list.children()
                .filter(|n| n.has_tag_name("Unknown"))
                .map(|u| Unknown {
                    index: u.attribute("index").expect("Unknown index").parse().expect("index is a number"),
                    dependencies: u.attribute("dependencies").map(|d| {
                        d.split_whitespace().map(|i| i.parse().expect("dependency index is a number")).collect()
                    }),
                    dependencies_kind: u
                        .attribute("dependenciesKind")
                        .map(|k| k.split_whitespace().map(str::to_owned).collect()),
                })
                .collect()
        };
        let outputs = unknowns("Outputs");
        let derivatives = unknowns("Derivatives");
        let initial_unknowns = unknowns("InitialUnknowns");
        let number_of_event_indicators =
            root.attribute("numberOfEventIndicators").map_or(0, |n| n.parse().expect("numberOfEventIndicators"));
        ModelDescription {
            guid,
            model_identifier,
            vars,
            outputs,
            derivatives,
            initial_unknowns,
            number_of_event_indicators,
        }
    }

    /// The 1-based indices of the continuous states, in state-vector order (the variables
    /// the `Derivatives` name).
    pub fn states(&self) -> Vec<usize> {
        self.derivatives.iter().map(|u| self.at(u.index).derivative.expect("a derivative names its state")).collect()
    }

    /// The variable of a 1-based `ModelVariables` index (as in `ModelStructure`).
    pub fn at(&self, index: usize) -> &Var {
        &self.vars[index - 1]
    }

    /// The 1-based `ModelVariables` index of a variable, by name.
    pub fn index(&self, name: &str) -> usize {
        self.vars.iter().position(|v| v.name == name).unwrap_or_else(|| panic!("no variable {name}")) + 1
    }

    /// The variable of a name; panics if there is none.
    pub fn var(&self, name: &str) -> &Var {
        self.vars.iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no variable {name}"))
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.var(name).vr
    }

    /// The value references of `base[1]`..`base[n]`.
    pub fn vrs(&self, base: &str, n: usize) -> Vec<u32> {
        (1..=n).map(|k| self.vr(&format!("{base}[{k}]"))).collect()
    }

    /// Real outputs, in document order.
    pub fn real_outputs(&self) -> Vec<u32> {
        self.vars.iter().filter(|v| v.causality == "output" && v.ty == Type::Real).map(|v| v.vr).collect()
    }

    /// Boolean outputs, in document order.
    pub fn boolean_outputs(&self) -> Vec<u32> {
        self.vars.iter().filter(|v| v.causality == "output" && v.ty == Type::Boolean).map(|v| v.vr).collect()
    }

    /// One greater than the largest value reference in use.
    pub fn unknown_vr(&self) -> u32 {
        self.vars.iter().map(|v| v.vr).max().map_or(0, |m| m + 1)
    }
}
