//! The FMI 2.0 `modelDescription.xml` emitter and the GUID derived from it.
//!
//! Everything in the model description comes from the model's [`ModelInfo`] and its
//! variable table ([`Variable`]); nothing is written by hand. The output is deterministic:
//! the same table always gives the same bytes, so the checked-in copies under
//! `modelDescription/` can be compared byte for byte, and the GUID (a hash of the
//! description) changes exactly when the description changes.
//!
//! The pieces both versions write the same way (units, log categories, default experiment,
//! number formatting, escaping, the element writer, the dependency lists, the token hash)
//! are shared with the FMI 3.0 emitter [`crate::xml3`].
//!
//! Rules applied (FMI 2.0.4, §2.2 and the `fmi2ModelDescription.xsd` annotations):
//! - child elements in schema order: `ModelExchange` (for a model that declares it),
//!   `CoSimulation`, `UnitDefinitions`, `LogCategories`, `DefaultExperiment`,
//!   `ModelVariables`, `ModelStructure`; one `modelIdentifier` (one library) for both
//!   interfaces, `numberOfEventIndicators` from [`ModelInfo::model_exchange`];
//! - a state derivative carries `derivative` (the 1-based index of its state) and is listed,
//!   in table order, under `ModelStructure/Derivatives` with its dependencies on inputs and
//!   continuous states; a state's `nominal` is written when the table gives one;
//! - `UnitDefinitions` declares exactly the units the variables use, with all their
//!   display units (FMPy refuses undeclared units);
//! - `start` is written unless the (effective) `initial` is `calculated`;
//! - `ModelStructure/Outputs` lists every output in index order, with
//!   `dependencies=""` for outputs that depend on no Known and the sorted 1-based indices
//!   of the inputs and continuous states otherwise (XSD, `fmi2VariableDependency`: the
//!   Knowns of an output are the inputs, the continuous states and the independent
//!   variable; an output that is itself a state lists nothing). A model without
//!   `<Derivatives>` has no states to name, so only inputs appear. `dependenciesKind` is
//!   written (all `dependent`) only when the list is not empty;
//! - `ModelStructure/InitialUnknowns` lists the outputs and state derivatives whose
//!   `initial` is `approx` or `calculated` (there are no calculated parameters; this
//!   project's states are outputs), each with a
//!   `dependencies` list ([`initial_unknown_dependencies`]). The Knowns of an initial unknown
//!   are the inputs, the variables with `initial="exact"` and the independent variable (XSD
//!   annotation of `InitialUnknowns/Unknown`). The inputs listed are those of the output at
//!   communication points, or [`Variable::initial_inputs`] where the table says they differ
//!   (an output of a state the model initialises from inputs); the parameters listed are
//!   *all* of them, conservatively: the table does not say which parameters each initial
//!   value is computed from, parameters are never connected, so a superfluous parameter can
//!   make no algebraic loop, while a missing one would be wrong. `dependenciesKind` is not
//!   written there (absent = `dependent`; `fixed`, `tunable` and `discrete` describe factors
//!   at communication points, not at initialization). Without the lists a master must assume that every initial output
//!   depends on every input, which closes the plant/controller loop at initialization;
//! - empty `<Outputs>`, `<Derivatives>` and `<InitialUnknowns>` elements are never written.

use crate::Model;
use crate::vars::{
    Causality, Dependencies, Initial, LOG_CATEGORIES, ModelInfo, UNITS, UnitDef, VarType, Variability, Variable,
};
use sha2::{Digest, Sha256};
use std::fmt::Write as _;

/// `generationDateAndTime` of every model description (an `xs:dateTime`).
///
/// Fixed, not the build time, so that builds are reproducible: the same sources give the
/// same `modelDescription.xml`, hence the same GUID, and the checked-in copy under
/// `modelDescription/` matches the generated one byte for byte. Change it together with a
/// release if a date closer to the build is wanted.
pub const GENERATION_DATE: &str = "2026-12-13T00:00:00Z";

/// `generationTool` of every model description.
pub const GENERATION_TOOL: &str = concat!("auv-cmg-fmu ", env!("CARGO_PKG_VERSION"), " (fmu-runtime)");

/// The `guid` attribute written while the GUID itself is computed.
pub(crate) const GUID_PLACEHOLDER: &str = "{00000000-0000-0000-0000-000000000000}";

/// The `modelDescription.xml` of a model, with its GUID.
pub fn model_description<M: Model>() -> String {
    model_description_with(&M::INFO, M::variables(), M::UNITS)
}

/// The GUID of a model: `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` from the first 16 bytes
/// of the SHA-256 of its model description rendered with a fixed placeholder GUID.
///
/// A pure function of the model's static data (no cache); cheap enough to call in
/// `fmi2Instantiate`.
pub fn guid<M: Model>() -> String {
    guid_with(&M::INFO, M::variables(), M::UNITS)
}

/// [`model_description`] from the model's data instead of its type, with the units of
/// [`UNITS`] (the default of [`Model::UNITS`]).
pub fn model_description_of(info: &ModelInfo, vars: &[Variable]) -> String {
    model_description_with(info, vars, UNITS)
}

/// [`guid`] from the model's data instead of its type, with the units of [`UNITS`].
pub fn guid_of(info: &ModelInfo, vars: &[Variable]) -> String {
    guid_with(info, vars, UNITS)
}

/// [`model_description`] from the model's data and its unit table.
pub fn model_description_with(info: &ModelInfo, vars: &[Variable], units: &[UnitDef]) -> String {
    render(info, vars, units, &guid_with(info, vars, units))
}

/// [`guid`] from the model's data and its unit table.
pub fn guid_with(info: &ModelInfo, vars: &[Variable], units: &[UnitDef]) -> String {
    token_of(&render(info, vars, units, GUID_PLACEHOLDER))
}

/// `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` from the first 16 bytes of the SHA-256 of
/// `text`: the GUID (FMI 2.0) and the instantiation token (FMI 3.0) of a description
/// rendered with a placeholder.
pub(crate) fn token_of(text: &str) -> String {
    let digest = Sha256::digest(text.as_bytes());
    let mut s = String::with_capacity(38);
    s.push('{');
    for (i, b) in digest[..16].iter().enumerate() {
        if matches!(i, 4 | 6 | 8 | 10) {
            s.push('-');
        }
        let _ = write!(s, "{b:02x}");
    }
    s.push('}');
    s
}

/// The `initial` a variable has in the sense of the standard: the attribute if given,
/// otherwise the default of FMI 2.0 §2.2.7 for its causality and variability (`None` for
/// inputs, which have no `initial`).
pub fn effective_initial(v: &Variable) -> Option<Initial> {
    v.initial.or(match (v.causality, v.variability) {
        (Causality::Input, _) => None,
        (Causality::Parameter, _) => Some(Initial::Exact),
        (_, Variability::Constant) => Some(Initial::Exact),
        _ => Some(Initial::Calculated),
    })
}

/// Whether the model description gives the variable a `start` attribute: always, unless
/// its effective `initial` is `calculated`.
pub fn writes_start(v: &Variable) -> bool {
    effective_initial(v) != Some(Initial::Calculated)
}

/// The 1-based index (in `ModelVariables`) of the variable named `name` if it is a Known of
/// an output or a derivative: an input, or a continuous state (a variable some derivative
/// names).
fn known_index(vars: &[Variable], name: &str) -> Option<usize> {
    let i = vars.iter().position(|w| w.name == name)?;
    let w = &vars[i];
    (w.causality == Causality::Input || vars.iter().any(|x| x.derivative_of == Some(w.name))).then_some(i + 1)
}

/// The 1-based indices (in `ModelVariables`) of the Knowns an output or a state derivative
/// depends on at communication points and in Continuous-Time Mode: `Some(vec![])` for
/// [`Dependencies::NoKnowns`], the sorted indices of the named inputs and states for
/// [`Dependencies::Knowns`], `None` ("depends on all Knowns", no attribute) when the
/// variable declares nothing or names a variable that is neither (which `check_table`
/// reports).
pub fn output_dependencies(vars: &[Variable], v: &Variable) -> Option<Vec<usize>> {
    match v.dependencies {
        Dependencies::NotApplicable => None,
        Dependencies::NoKnowns => Some(Vec::new()),
        Dependencies::Knowns(names) => {
            let mut idx = Vec::with_capacity(names.len());
            for name in names {
                idx.push(known_index(vars, name)?);
            }
            idx.sort_unstable();
            idx.dedup();
            Some(idx)
        }
    }
}

/// The 1-based indices of the Knowns an initial unknown depends on in Initialization Mode:
/// the inputs of [`Variable::initial_inputs`] if the table gives them, else the inputs
/// among those of [`output_dependencies`] (continuous states are not Knowns there: they are
/// initial unknowns themselves, computed from parameters), and every parameter (all of
/// them: see the module documentation); sorted. `None` ("depends on all Knowns", no
/// attribute) where the inputs are unknown or name a variable that is not an input.
pub fn initial_unknown_dependencies(vars: &[Variable], v: &Variable) -> Option<Vec<usize>> {
    let mut idx = match v.initial_inputs {
        Some(names) => {
            let mut idx = Vec::with_capacity(names.len());
            for name in names {
                idx.push(vars.iter().position(|w| w.name == *name && w.causality == Causality::Input)? + 1);
            }
            idx
        }
        None => {
            let mut idx = output_dependencies(vars, v)?;
            idx.retain(|&i| vars[i - 1].causality == Causality::Input);
            idx
        }
    };
    idx.extend(
        vars.iter()
            .enumerate()
            .filter(|(_, w)| w.causality == Causality::Parameter && effective_initial(w) == Some(Initial::Exact))
            .map(|(i, _)| i + 1),
    );
    idx.sort_unstable();
    idx.dedup();
    Some(idx)
}

/// The 1-based indices of the state derivatives (`ModelStructure/Derivatives`), in table
/// order (= the order of the continuous-state vector).
pub fn derivatives(vars: &[Variable]) -> Vec<usize> {
    vars.iter().enumerate().filter(|(_, v)| v.derivative_of.is_some()).map(|(i, _)| i + 1).collect()
}

/// The 1-based indices of the `InitialUnknowns`: outputs and state derivatives with
/// `initial` approx or calculated, in index order (a continuous state of this project is an
/// output, so the states are among the outputs).
pub fn initial_unknowns(vars: &[Variable]) -> Vec<usize> {
    vars.iter()
        .enumerate()
        .filter(|(_, v)| {
            (v.causality == Causality::Output || v.derivative_of.is_some())
                && matches!(effective_initial(v), Some(Initial::Approx | Initial::Calculated))
        })
        .map(|(i, _)| i + 1)
        .collect()
}

/// Formats a Real so that it parses back to the identical `f64`, as a valid `xs:double`.
///
/// Uses Rust's shortest round-trip digits: plain decimal notation with at least one
/// fractional digit (`2.0`, `0.25`, `-1500.0`) for magnitudes in `[1e-5, 1e16)` and zero,
/// exponent notation otherwise (`1e-7`, `1.5e20`); `INF`, `-INF`, `NaN` for the
/// non-finite values.
pub fn format_real(x: f64) -> String {
    if x.is_nan() {
        return "NaN".to_owned();
    }
    if x.is_infinite() {
        return if x > 0.0 { "INF" } else { "-INF" }.to_owned();
    }
    let a = x.abs();
    if a == 0.0 || (1e-5..1e16).contains(&a) {
        let mut s = format!("{x}");
        if !s.contains('.') {
            s.push_str(".0");
        }
        s
    } else {
        format!("{x:e}")
    }
}

/// Escapes a string for a double-quoted XML attribute value. Tabs and line breaks become
/// character references (so attribute-value normalisation keeps them); characters that
/// XML 1.0 does not allow become U+FFFD.
pub fn escape_attr(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\t' => out.push_str("&#9;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => out.push('\u{FFFD}'),
            c => out.push(c),
        }
    }
    out
}

/// An element being written: `<name a="v" ...` and then `/>` or `>`.
pub(crate) struct Tag<'a> {
    out: &'a mut String,
}

impl<'a> Tag<'a> {
    pub(crate) fn open(out: &'a mut String, indent: usize, name: &str) -> Self {
        for _ in 0..indent {
            out.push_str("  ");
        }
        out.push('<');
        out.push_str(name);
        Tag { out }
    }

    pub(crate) fn attr(self, name: &str, value: &str) -> Self {
        self.out.push(' ');
        self.out.push_str(name);
        self.out.push_str("=\"");
        self.out.push_str(&escape_attr(value));
        self.out.push('"');
        self
    }

    /// The attribute only when `value` is not empty.
    pub(crate) fn attr_nonempty(self, name: &str, value: &str) -> Self {
        if value.is_empty() { self } else { self.attr(name, value) }
    }

    pub(crate) fn attr_opt(self, name: &str, value: Option<String>) -> Self {
        match value {
            Some(v) => self.attr(name, &v),
            None => self,
        }
    }

    pub(crate) fn attr_bool(self, name: &str, value: bool) -> Self {
        self.attr(name, if value { "true" } else { "false" })
    }

    /// `/>` and a newline.
    pub(crate) fn close(self) {
        self.out.push_str("/>\n");
    }

    /// `>` and a newline: children follow, then [`end`].
    pub(crate) fn children(self) {
        self.out.push_str(">\n");
    }
}

pub(crate) fn end(out: &mut String, indent: usize, name: &str) {
    for _ in 0..indent {
        out.push_str("  ");
    }
    out.push_str("</");
    out.push_str(name);
    out.push_str(">\n");
}

/// An Integer value (the table stores it as an exact `f64`).
/// The attributes of `v`'s type, the same in both standards (FMI 2.0 writes them on the
/// type element inside `ScalarVariable`, FMI 3.0 on the variable's element), in the
/// schemas' order: `start` and `derivative` as each standard writes them.
pub(crate) fn type_attrs<'a>(tag: Tag<'a>, v: &Variable, start: Option<String>, derivative: Option<String>) -> Tag<'a> {
    match v.ty {
        VarType::Real => tag
            .attr_opt("unit", v.unit.map(str::to_owned))
            .attr_opt("displayUnit", v.unit.and(v.display_unit).map(str::to_owned))
            .attr_opt("min", v.min.map(format_real))
            .attr_opt("max", v.max.map(format_real))
            .attr_opt("nominal", v.nominal.map(format_real))
            .attr_opt("start", start)
            .attr_opt("derivative", derivative),
        VarType::Integer => tag
            .attr_opt("min", v.min.map(format_integer))
            .attr_opt("max", v.max.map(format_integer))
            .attr_opt("start", start),
        VarType::Boolean => tag.attr_opt("start", start),
    }
}

pub(crate) fn format_integer(x: f64) -> String {
    format!("{}", x as i64)
}

/// A value of type `ty` as the model description writes it (`start`, `min`, `max`).
pub(crate) fn format_value(ty: VarType, x: f64) -> String {
    match ty {
        VarType::Real => format_real(x),
        VarType::Integer => format_integer(x),
        VarType::Boolean => if x != 0.0 { "true" } else { "false" }.to_owned(),
    }
}

/// Base-unit attribute names in the order of [`UnitDef::base`].
const BASE_UNITS: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

fn write_unit(out: &mut String, u: &UnitDef) {
    Tag::open(out, 2, "Unit").attr("name", u.name).children();
    let mut base = Tag::open(out, 3, "BaseUnit");
    for (name, exp) in BASE_UNITS.iter().zip(u.base) {
        if exp != 0 {
            base = base.attr(name, &exp.to_string());
        }
    }
    if u.factor != 1.0 {
        base = base.attr("factor", &format_real(u.factor));
    }
    base.close();
    for (name, factor) in u.display {
        Tag::open(out, 3, "DisplayUnit").attr("name", name).attr("factor", &format_real(*factor)).close();
    }
    end(out, 2, "Unit");
}

/// One element of `ModelStructure` (FMI 2.0 `<Unknown index=..>`, FMI 3.0
/// `<Output valueReference=..>`, ...) named by `key` in attribute `key_attr`:
/// `dependencies` when known (`None`: no attribute, "depends on all Knowns"), and, with
/// `with_kind`, `dependenciesKind` (all `dependent`) when that list is not empty.
pub(crate) fn write_unknown_as(
    out: &mut String,
    indent: usize,
    element: &str,
    key_attr: &str,
    key: usize,
    deps: Option<&[usize]>,
    with_kind: bool,
) {
    let mut tag = Tag::open(out, indent, element).attr(key_attr, &key.to_string());
    if let Some(deps) = deps {
        let list: Vec<String> = deps.iter().map(usize::to_string).collect();
        tag = tag.attr("dependencies", &list.join(" "));
        if with_kind && !deps.is_empty() {
            tag = tag.attr("dependenciesKind", &vec!["dependent"; deps.len()].join(" "));
        }
    }
    tag.close();
}

/// One `Unknown` of `Outputs` or `Derivatives`: `dependencies` when known, and
/// `dependenciesKind` (all `dependent`) when that list is not empty.
fn write_unknown(out: &mut String, index: usize, deps: Option<Vec<usize>>) {
    write_unknown_as(out, 3, "Unknown", "index", index, deps.as_deref(), true);
}

/// The attributes of `fmiModelDescription` after the GUID or instantiation token, the
/// same in both versions: `description` to `variableNamingConvention`.
pub(crate) fn header_attrs<'a>(tag: Tag<'a>, info: &ModelInfo) -> Tag<'a> {
    tag.attr_nonempty("description", info.description)
        .attr_nonempty("author", info.author)
        .attr_nonempty("version", info.version)
        .attr_nonempty("copyright", info.copyright)
        .attr_nonempty("license", info.license)
        .attr("generationTool", GENERATION_TOOL)
        .attr("generationDateAndTime", GENERATION_DATE)
        .attr("variableNamingConvention", "structured")
}

/// `UnitDefinitions` (the same syntax in FMI 2.0 and 3.0): the units of `units` that a Real
/// variable of `vars` or a name of `extra` uses, in the order of `units`, then any unknown
/// unit name (reported by `check_table`) declared bare so that it is at least declared.
/// Nothing when no unit is used.
pub(crate) fn write_unit_definitions(out: &mut String, vars: &[Variable], units: &[UnitDef], extra: &[&str]) {
    let used: Vec<&str> =
        vars.iter().filter(|v| v.ty == VarType::Real).filter_map(|v| v.unit).chain(extra.iter().copied()).collect();
    let mut unknown_units: Vec<&str> = Vec::new();
    for u in &used {
        if !units.iter().any(|d| d.name == *u) && !unknown_units.contains(u) {
            unknown_units.push(u);
        }
    }
    if !used.is_empty() {
        Tag::open(out, 1, "UnitDefinitions").children();
        for u in units.iter().filter(|d| used.contains(&d.name)) {
            write_unit(out, u);
        }
        for u in unknown_units {
            Tag::open(out, 2, "Unit").attr("name", u).close();
        }
        end(out, 1, "UnitDefinitions");
    }
}

/// `LogCategories` ([`LOG_CATEGORIES`], the same in both versions).
pub(crate) fn write_log_categories(out: &mut String) {
    if !LOG_CATEGORIES.is_empty() {
        Tag::open(out, 1, "LogCategories").children();
        for c in LOG_CATEGORIES {
            Tag::open(out, 2, "Category").attr("name", c.name).attr_nonempty("description", c.description).close();
        }
        end(out, 1, "LogCategories");
    }
}

/// `DefaultExperiment` (the same in both versions).
pub(crate) fn write_default_experiment(out: &mut String, info: &ModelInfo) {
    let de = &info.default_experiment;
    Tag::open(out, 1, "DefaultExperiment")
        .attr("startTime", &format_real(de.start_time))
        .attr("stopTime", &format_real(de.stop_time))
        .attr("tolerance", &format_real(de.tolerance))
        .attr("stepSize", &format_real(de.step_size))
        .close();
}

/// Renders the whole model description with the given `guid`.
fn render(info: &ModelInfo, vars: &[Variable], units: &[UnitDef], guid: &str) -> String {
    let mut out = String::with_capacity(1024 + 400 * vars.len());
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let tag = Tag::open(&mut out, 0, "fmiModelDescription")
        .attr("fmiVersion", "2.0")
        .attr("modelName", info.model_identifier)
        .attr("guid", guid);
    header_attrs(tag, info)
        .attr("numberOfEventIndicators", &info.model_exchange.map_or(0, |me| me.number_of_event_indicators).to_string())
        .children();

    if info.model_exchange.is_some() {
        // completedIntegratorStepNotNeeded: the runtime has no step events, and masters
        // disagree on when they call fmi2CompletedIntegratorStep (FMPy per output
        // interval, OMSimulator before updating time and inputs).
        Tag::open(&mut out, 1, "ModelExchange")
            .attr("modelIdentifier", info.model_identifier)
            .attr_bool("needsExecutionTool", false)
            .attr_bool("completedIntegratorStepNotNeeded", true)
            .attr_bool("canBeInstantiatedOnlyOncePerProcess", false)
            .attr_bool("canNotUseMemoryManagementFunctions", true)
            .attr_bool("canGetAndSetFMUstate", info.can_get_and_set_fmu_state)
            .attr_bool("canSerializeFMUstate", info.can_serialize_fmu_state)
            .attr_bool("providesDirectionalDerivative", info.provides_directional_derivative)
            .close();
    }

    Tag::open(&mut out, 1, "CoSimulation")
        .attr("modelIdentifier", info.model_identifier)
        .attr_bool("needsExecutionTool", false)
        .attr_bool("canHandleVariableCommunicationStepSize", true)
        .attr_bool("canInterpolateInputs", false)
        .attr("maxOutputDerivativeOrder", "0")
        .attr_bool("canRunAsynchronuously", false)
        .attr_bool("canBeInstantiatedOnlyOncePerProcess", false)
        .attr_bool("canNotUseMemoryManagementFunctions", true)
        .attr_bool("canGetAndSetFMUstate", info.can_get_and_set_fmu_state)
        .attr_bool("canSerializeFMUstate", info.can_serialize_fmu_state)
        .attr_bool("providesDirectionalDerivative", info.provides_directional_derivative)
        .close();

    write_unit_definitions(&mut out, vars, units, &[]);
    write_log_categories(&mut out);
    write_default_experiment(&mut out, info);

    Tag::open(&mut out, 1, "ModelVariables").children();
    for v in vars {
        Tag::open(&mut out, 2, "ScalarVariable")
            .attr("name", v.name)
            .attr("valueReference", &v.vr.to_string())
            .attr_nonempty("description", v.description)
            .attr("causality", v.causality.as_str())
            .attr("variability", v.variability.as_str())
            .attr_opt("initial", v.initial.map(|i| i.as_str().to_owned()))
            .children();
        let start = writes_start(v).then(|| format_value(v.ty, v.start));
        // FMI 2.0 names the state by its 1-based index in ModelVariables.
        let derivative =
            v.derivative_of.and_then(|s| vars.iter().position(|w| w.name == s)).map(|i| (i + 1).to_string());
        type_attrs(Tag::open(&mut out, 3, v.ty.element()), v, start, derivative).close();
        end(&mut out, 2, "ScalarVariable");
    }
    end(&mut out, 1, "ModelVariables");

    let outputs: Vec<(usize, &Variable)> =
        vars.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output).map(|(i, v)| (i + 1, v)).collect();
    let initial = initial_unknowns(vars);
    let derivs = derivatives(vars);
    if outputs.is_empty() && initial.is_empty() {
        Tag::open(&mut out, 1, "ModelStructure").close();
    } else {
        Tag::open(&mut out, 1, "ModelStructure").children();
        if !outputs.is_empty() {
            Tag::open(&mut out, 2, "Outputs").children();
            for (index, v) in outputs {
                write_unknown(&mut out, index, output_dependencies(vars, v));
            }
            end(&mut out, 2, "Outputs");
        }
        if !derivs.is_empty() {
            Tag::open(&mut out, 2, "Derivatives").children();
            for index in derivs {
                write_unknown(&mut out, index, output_dependencies(vars, &vars[index - 1]));
            }
            end(&mut out, 2, "Derivatives");
        }
        if !initial.is_empty() {
            Tag::open(&mut out, 2, "InitialUnknowns").children();
            for index in initial {
                let deps = initial_unknown_dependencies(vars, &vars[index - 1]);
                write_unknown_as(&mut out, 3, "Unknown", "index", index, deps.as_deref(), false);
            }
            end(&mut out, 2, "InitialUnknowns");
        }
        end(&mut out, 1, "ModelStructure");
    }

    end(&mut out, 0, "fmiModelDescription");
    out
}

#[cfg(test)]
mod tests;
