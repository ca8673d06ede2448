//! The FMI 3.0 `modelDescription.xml` and `terminalsAndIcons.xml` emitters, and the
//! instantiation token derived from the model description.
//!
//! The FMI 3.0 edition of an FMU is generated from the same variable table as its FMI 2.0
//! edition: its variables are the arrays and scalars of [`variables3`] (consecutive table
//! entries `base[1]`..`base[n]` make the array `base`, whose value reference is the table
//! index of its first element), plus two variables the table does not have:
//!
//! - `time`, the `independent` variable FMI 3.0 requires (value reference
//!   [`time_vr`] = the length of the table, unit `s`);
//! - for a model with Model Exchange and event indicators, the array `z` of the event
//!   indicators (value reference [`event_indicator_vr`] = length + 1), listed under
//!   `ModelStructure/EventIndicator`: FMI 3.0 names event indicators by variables.
//!
//! Rules applied (FMI 3.0, §2.4 and the `fmi3*.xsd` schemas), besides those of
//! [`crate::xml`] that both versions share (units, log categories, default experiment,
//! number formatting, escaping, `initial`/`start` rules, the dependency lists):
//! - typed elements (`Float64`, `Int32`, `Boolean`) with every attribute on the element,
//!   arrays with one `<Dimension start="n"/>` and `start` as a space-separated list; an
//!   array's `description` is its elements' common one, or theirs joined as
//!   `[1] ...; [2] ...`; `unit`, `displayUnit`, `min`, `max`, `nominal` once (the table's
//!   elements agree in them, [`crate::vars::check_arrays`]);
//! - `derivative` (on a `der(..)` variable) and every `ModelStructure` list hold FMI 3.0
//!   value references, not indices;
//! - `ModelStructure` in schema order: `Output` (every output), `ContinuousStateDerivative`
//!   (Model Exchange only), `InitialUnknown`, `EventIndicator`. The dependencies of an
//!   array are the union over its elements of the FMI 2.0 lists, each Known replaced by
//!   the FMI 3.0 variable it belongs to, sorted (`providesPerElementDependencies="false"`);
//!   `dependencies=""` is written for an unknown that depends on no Known, and the
//!   attribute is left out (all Knowns) only where the table gives no list; `dependenciesKind`
//!   (all `dependent`) as in FMI 2.0, on `Output` and `ContinuousStateDerivative` with a
//!   non-empty list. The event indicators declare no dependencies (all Knowns).

use crate::Model;
use crate::vars::{
    Causality, Initial, MemberKind, ModelInfo, Terminal, UnitDef, VarType, Variable, Variable3, check_arrays, owners3,
    variables3,
};
use crate::xml::{
    GUID_PLACEHOLDER, Tag, effective_initial, end, format_value, header_attrs, initial_unknown_dependencies,
    output_dependencies, token_of, type_attrs, write_default_experiment, write_log_categories, write_unit_definitions,
    write_unknown_as, writes_start,
};

/// The name of the independent variable of every FMI 3.0 edition.
pub const TIME_NAME: &str = "time";
/// The unit of [`TIME_NAME`] (declared in `UnitDefinitions` like the table's units).
pub const TIME_UNIT: &str = "s";
/// The name of the event-indicator array of a model with Model Exchange.
pub const EVENT_INDICATORS_NAME: &str = "z";
/// The description of the event-indicator array.
pub const EVENT_INDICATORS_DESCRIPTION: &str = "Event indicators (Model Exchange): a state event is a change of sign \
     of an element; the same values as fmi3GetEventIndicators";
/// `fmiVersion` of the FMI 3.0 model description and of `terminalsAndIcons.xml`.
pub const FMI_VERSION: &str = "3.0";

/// The FMI 3.0 `modelDescription.xml` of a model, with its instantiation token.
pub fn model_description3<M: Model>() -> String {
    model_description3_with(&M::INFO, M::variables(), M::UNITS)
}

/// The instantiation token of a model's FMI 3.0 edition:
/// `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` from the first 16 bytes of the SHA-256 of its
/// FMI 3.0 model description rendered with a fixed placeholder token (as
/// [`crate::xml::guid`] for FMI 2.0). A pure function of the model's static data; the
/// runtime compares it with the token the master passes to `fmi3Instantiate*`.
pub fn instantiation_token<M: Model>() -> String {
    instantiation_token_with(&M::INFO, M::variables(), M::UNITS)
}

/// `terminalsAndIcons/terminalsAndIcons.xml` of a model's FMI 3.0 edition; `None` when the
/// model declares no [`Model::TERMINALS`].
pub fn terminals_and_icons<M: Model>() -> Option<String> {
    terminals_and_icons_of(M::TERMINALS)
}

/// The value reference of `time`, the independent variable: the length of the table (one
/// past the last table index, so it is no table variable's).
pub fn time_vr<M: Model>() -> u32 {
    time_vr_of(M::variables())
}

/// The value reference of the event-indicator array `z`: `Some(length + 1)` for a model
/// with Model Exchange and at least one event indicator, `None` otherwise (no `z`).
pub fn event_indicator_vr<M: Model>() -> Option<u32> {
    event_indicator_vr_of(&M::INFO, M::variables())
}

/// [`time_vr`] of a table.
pub fn time_vr_of(vars: &[Variable]) -> u32 {
    vars.len() as u32
}

/// [`event_indicator_vr`] of a model's data.
pub fn event_indicator_vr_of(info: &ModelInfo, vars: &[Variable]) -> Option<u32> {
    number_of_event_indicators(info).map(|_| vars.len() as u32 + 1)
}

/// The number of event indicators when the model has a `z` array.
fn number_of_event_indicators(info: &ModelInfo) -> Option<usize> {
    info.model_exchange.map(|me| me.number_of_event_indicators).filter(|&n| n > 0)
}

/// [`model_description3`] from the model's data and its unit table.
pub fn model_description3_with(info: &ModelInfo, vars: &[Variable], units: &[UnitDef]) -> String {
    render3(info, vars, units, &instantiation_token_with(info, vars, units))
}

/// [`instantiation_token`] from the model's data and its unit table.
pub fn instantiation_token_with(info: &ModelInfo, vars: &[Variable], units: &[UnitDef]) -> String {
    token_of(&render3(info, vars, units, GUID_PLACEHOLDER))
}

/// The `description` of an FMI 3.0 variable: its elements' description if they all have
/// the same, else each element's prefixed by its index, `[1] ...; [2] ...`.
pub fn description3(vars: &[Variable], v: &Variable3) -> String {
    let elements = &vars[v.elements()];
    let first = elements[0].description;
    if elements.iter().all(|e| e.description == first) {
        first.to_owned()
    } else {
        elements
            .iter()
            .enumerate()
            .map(|(k, e)| format!("[{}] {}", k + 1, e.description))
            .collect::<Vec<_>>()
            .join("; ")
    }
}

/// Maps the 1-based table indices of an FMI 2.0 dependency list to the sorted, distinct FMI
/// 3.0 value references of the variables they belong to.
fn to_vrs3(vars3: &[Variable3], owner: &[usize], indices: &[usize]) -> Vec<usize> {
    let mut vrs: Vec<usize> = indices.iter().map(|&i| vars3[owner[i - 1]].vr as usize).collect();
    vrs.sort_unstable();
    vrs.dedup();
    vrs
}

/// The union over the elements of `v` of `deps(element)` as FMI 3.0 value references;
/// `None` (all Knowns) if any element's list is unknown.
fn union3(
    vars: &[Variable],
    vars3: &[Variable3],
    owner: &[usize],
    v: &Variable3,
    deps: impl Fn(&[Variable], &Variable) -> Option<Vec<usize>>,
) -> Option<Vec<usize>> {
    let mut all = Vec::new();
    for e in &vars[v.elements()] {
        all.extend(deps(vars, e)?);
    }
    Some(to_vrs3(vars3, owner, &all))
}

/// The FMI 3.0 value references of the Knowns an output or a state derivative depends on
/// (the union of [`output_dependencies`] over its elements).
pub fn output_dependencies3(vars: &[Variable], v: &Variable3) -> Option<Vec<usize>> {
    let vars3 = variables3(vars);
    union3(vars, &vars3, &owners3(&vars3, vars.len()), v, output_dependencies)
}

/// The FMI 3.0 value references of the Knowns an initial unknown depends on (the union of
/// [`initial_unknown_dependencies`] over its elements).
pub fn initial_unknown_dependencies3(vars: &[Variable], v: &Variable3) -> Option<Vec<usize>> {
    let vars3 = variables3(vars);
    union3(vars, &vars3, &owners3(&vars3, vars.len()), v, initial_unknown_dependencies)
}

/// Whether an FMI 3.0 variable (by its first element) is an `InitialUnknown`: an output or a
/// state derivative whose `initial` is approx or calculated (as in FMI 2.0; this project's
/// states are outputs).
fn is_initial_unknown(first: &Variable) -> bool {
    (first.causality == Causality::Output || first.derivative_of.is_some())
        && matches!(effective_initial(first), Some(Initial::Approx | Initial::Calculated))
}

/// The problems of a table for its FMI 3.0 edition (empty when there are none): those of
/// [`check_arrays`], a table name taken by [`TIME_NAME`] or [`EVENT_INDICATORS_NAME`], and a
/// `der(..)` variable whose elements are not the derivatives of the same elements of one
/// state variable of the same length.
pub fn check_table3(vars: &[Variable]) -> Vec<String> {
    let mut problems = check_arrays(vars);
    let vars3 = variables3(vars);
    let owner = owners3(&vars3, vars.len());
    for name in [TIME_NAME, EVENT_INDICATORS_NAME] {
        if vars3.iter().any(|v| v.name == name) {
            problems.push(format!("{name}: the FMI 3.0 edition declares this variable itself"));
        }
    }
    for v in &vars3 {
        let Some(state0) = vars[v.vr as usize].derivative_of else { continue };
        let Some(s0) = vars.iter().position(|w| w.name == state0) else { continue };
        let state = &vars3[owner[s0]];
        let aligned = state.len == v.len
            && state.vr as usize == s0
            && vars[v.elements()].iter().zip(state.elements()).all(|(e, s)| e.derivative_of == Some(vars[s].name));
        if !aligned {
            problems
                .push(format!("{}: its elements are not the derivatives of the elements of {}", v.name, state.name));
        }
    }
    problems
}

/// One FMI 3.0 variable of the table.
fn write_variable3(out: &mut String, vars: &[Variable], vars3: &[Variable3], owner: &[usize], v: &Variable3) {
    let elements = &vars[v.elements()];
    let first = &elements[0];
    let start =
        writes_start(first).then(|| elements.iter().map(|e| format_value(e.ty, e.start)).collect::<Vec<_>>().join(" "));
    let element = match first.ty {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
    };
    let tag = Tag::open(out, 2, element)
        .attr("name", &v.name)
        .attr("valueReference", &v.vr.to_string())
        .attr_nonempty("description", &description3(vars, v))
        .attr("causality", first.causality.as_str())
        .attr("variability", first.variability.as_str())
        .attr_opt("initial", first.initial.map(|i| i.as_str().to_owned()));
    // FMI 3.0 names the state by its value reference (that of its array).
    let derivative =
        first.derivative_of.and_then(|s| vars.iter().position(|w| w.name == s)).map(|i| vars3[owner[i]].vr.to_string());
    let tag = type_attrs(tag, first, start, derivative);
    if v.is_array {
        tag.children();
        Tag::open(out, 3, "Dimension").attr("start", &v.len.to_string()).close();
        end(out, 2, element);
    } else {
        tag.close();
    }
}

/// Renders the whole FMI 3.0 model description with the given instantiation token.
fn render3(info: &ModelInfo, vars: &[Variable], units: &[UnitDef], token: &str) -> String {
    let vars3 = variables3(vars);
    let owner = owners3(&vars3, vars.len());
    let mut out = String::with_capacity(2048 + 400 * vars3.len());
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let tag = Tag::open(&mut out, 0, "fmiModelDescription")
        .attr("fmiVersion", FMI_VERSION)
        .attr("modelName", info.model_identifier)
        .attr("instantiationToken", token);
    header_attrs(tag, info).children();

    if info.model_exchange.is_some() {
        // needsCompletedIntegratorStep="false": the runtime has no step events (as
        // completedIntegratorStepNotNeeded in FMI 2.0).
        Tag::open(&mut out, 1, "ModelExchange")
            .attr("modelIdentifier", info.model_identifier)
            .attr_bool("needsExecutionTool", false)
            .attr_bool("canBeInstantiatedOnlyOncePerProcess", false)
            .attr_bool("canGetAndSetFMUState", info.can_get_and_set_fmu_state)
            .attr_bool("canSerializeFMUState", info.can_serialize_fmu_state)
            .attr_bool("providesDirectionalDerivatives", info.provides_directional_derivative)
            .attr_bool("providesAdjointDerivatives", false)
            .attr_bool("providesPerElementDependencies", false)
            .attr_bool("needsCompletedIntegratorStep", false)
            .attr_bool("providesEvaluateDiscreteStates", false)
            .close();
    }

    // No Event Mode, no intermediate update, no early return: events (the plant's sign
    // switches) stay inside fmi3DoStep.
    Tag::open(&mut out, 1, "CoSimulation")
        .attr("modelIdentifier", info.model_identifier)
        .attr_bool("needsExecutionTool", false)
        .attr_bool("canBeInstantiatedOnlyOncePerProcess", false)
        .attr_bool("canGetAndSetFMUState", info.can_get_and_set_fmu_state)
        .attr_bool("canSerializeFMUState", info.can_serialize_fmu_state)
        .attr_bool("providesDirectionalDerivatives", info.provides_directional_derivative)
        .attr_bool("providesAdjointDerivatives", false)
        .attr_bool("providesPerElementDependencies", false)
        .attr_bool("canHandleVariableCommunicationStepSize", true)
        .attr("maxOutputDerivativeOrder", "0")
        .attr_bool("providesIntermediateUpdate", false)
        .attr_bool("mightReturnEarlyFromDoStep", false)
        .attr_bool("canReturnEarlyAfterIntermediateUpdate", false)
        .attr_bool("hasEventMode", false)
        .close();

    write_unit_definitions(&mut out, vars, units, &[TIME_UNIT]);
    write_log_categories(&mut out);
    write_default_experiment(&mut out, info);

    Tag::open(&mut out, 1, "ModelVariables").children();
    Tag::open(&mut out, 2, "Float64")
        .attr("name", TIME_NAME)
        .attr("valueReference", &time_vr_of(vars).to_string())
        .attr("description", "Simulation time, the independent variable")
        .attr("causality", "independent")
        .attr("variability", "continuous")
        .attr("unit", TIME_UNIT)
        .close();
    for v in &vars3 {
        write_variable3(&mut out, vars, &vars3, &owner, v);
    }
    let z = event_indicator_vr_of(info, vars).zip(number_of_event_indicators(info));
    if let Some((vr, n)) = z {
        Tag::open(&mut out, 2, "Float64")
            .attr("name", EVENT_INDICATORS_NAME)
            .attr("valueReference", &vr.to_string())
            .attr("description", EVENT_INDICATORS_DESCRIPTION)
            .attr("causality", "local")
            .attr("variability", "continuous")
            .attr("initial", "calculated")
            .children();
        Tag::open(&mut out, 3, "Dimension").attr("start", &n.to_string()).close();
        end(&mut out, 2, "Float64");
    }
    end(&mut out, 1, "ModelVariables");

    let first = |v: &Variable3| &vars[v.vr as usize];
    let outputs: Vec<&Variable3> = vars3.iter().filter(|v| first(v).causality == Causality::Output).collect();
    let derivatives: Vec<&Variable3> = if info.model_exchange.is_some() {
        vars3.iter().filter(|v| first(v).derivative_of.is_some()).collect()
    } else {
        Vec::new()
    };
    let initial: Vec<&Variable3> = vars3.iter().filter(|v| is_initial_unknown(first(v))).collect();
    if outputs.is_empty() && derivatives.is_empty() && initial.is_empty() && z.is_none() {
        Tag::open(&mut out, 1, "ModelStructure").close();
    } else {
        Tag::open(&mut out, 1, "ModelStructure").children();
        for v in outputs {
            let deps = union3(vars, &vars3, &owner, v, output_dependencies);
            write_unknown_as(&mut out, 2, "Output", "valueReference", v.vr as usize, deps.as_deref(), true);
        }
        for v in derivatives {
            let deps = union3(vars, &vars3, &owner, v, output_dependencies);
            write_unknown_as(
                &mut out,
                2,
                "ContinuousStateDerivative",
                "valueReference",
                v.vr as usize,
                deps.as_deref(),
                true,
            );
        }
        for v in initial {
            let deps = union3(vars, &vars3, &owner, v, initial_unknown_dependencies);
            write_unknown_as(&mut out, 2, "InitialUnknown", "valueReference", v.vr as usize, deps.as_deref(), false);
        }
        if let Some((vr, _)) = z {
            write_unknown_as(&mut out, 2, "EventIndicator", "valueReference", vr as usize, None, false);
        }
        end(&mut out, 1, "ModelStructure");
    }

    end(&mut out, 0, "fmiModelDescription");
    out
}

/// `variableKind` of a terminal member.
fn member_kind(kind: MemberKind) -> &'static str {
    match kind {
        MemberKind::Signal => "signal",
    }
}

/// `terminalsAndIcons.xml` with `terminals` (schema `fmi3TerminalsAndIcons.xsd`,
/// `fmi3Terminal.xsd`): one `Terminal` per terminal, matching rule `bus`, one
/// `TerminalMemberVariable` per member; `None` without terminals.
pub fn terminals_and_icons_of(terminals: &[Terminal]) -> Option<String> {
    if terminals.is_empty() {
        return None;
    }
    let mut out = String::with_capacity(256 + 512 * terminals.len());
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    Tag::open(&mut out, 0, "fmiTerminalsAndIcons").attr("fmiVersion", FMI_VERSION).children();
    Tag::open(&mut out, 1, "Terminals").children();
    for t in terminals {
        Tag::open(&mut out, 2, "Terminal")
            .attr("name", t.name)
            .attr("matchingRule", "bus")
            .attr("terminalKind", t.kind)
            .attr_nonempty("description", t.description)
            .children();
        for m in t.members {
            Tag::open(&mut out, 3, "TerminalMemberVariable")
                .attr("variableName", m.variable)
                .attr("memberName", m.member)
                .attr("variableKind", member_kind(m.kind))
                .close();
        }
        end(&mut out, 2, "Terminal");
    }
    end(&mut out, 1, "Terminals");
    end(&mut out, 0, "fmiTerminalsAndIcons");
    Some(out)
}

/// The problems of a model's terminals (empty when there are none): a terminal name used
/// twice, a terminal without members, a member that names no FMI 3.0 variable of the table
/// (or `time`, `z`), a member name used twice in one terminal (matching rule `bus`), a
/// member that is neither an input nor an output, and members of one terminal that are
/// not all inputs or all outputs.
pub fn check_terminals(vars: &[Variable], terminals: &[Terminal]) -> Vec<String> {
    let vars3 = variables3(vars);
    let mut problems = Vec::new();
    for (i, t) in terminals.iter().enumerate() {
        if terminals[..i].iter().any(|u| u.name == t.name) {
            problems.push(format!("terminal {}: a second terminal of this name", t.name));
        }
        if t.members.is_empty() {
            problems.push(format!("terminal {}: no members", t.name));
        }
        let mut causalities = Vec::new();
        for (j, m) in t.members.iter().enumerate() {
            if t.members[..j].iter().any(|n| n.member == m.member) {
                problems.push(format!("terminal {}: member name {} used twice", t.name, m.member));
            }
            match vars3.iter().find(|v| v.name == m.variable) {
                None => problems.push(format!("terminal {}: {} is no FMI 3.0 variable", t.name, m.variable)),
                Some(v) => {
                    let c = vars[v.vr as usize].causality;
                    if !matches!(c, Causality::Input | Causality::Output) {
                        problems.push(format!("terminal {}: {} is neither an input nor an output", t.name, m.variable));
                    }
                    causalities.push(c);
                }
            }
        }
        if causalities.windows(2).any(|w| w[0] != w[1]) {
            problems.push(format!("terminal {}: members of different causalities", t.name));
        }
    }
    problems
}

/// The element name `q[2]` of element `k` (1-based) of the FMI 3.0 variable `base`, as the
/// FMI 2.0 table names it (`der(q[2])` for `der(q)`).
pub fn element_name(base: &str, k: usize) -> String {
    match base.strip_prefix("der(").and_then(|s| s.strip_suffix(')')) {
        Some(inner) => format!("der({inner}[{k}])"),
        None => format!("{base}[{k}]"),
    }
}

#[cfg(test)]
mod tests;
