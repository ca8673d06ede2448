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
mod tests {
    use super::*;
    use crate::vars::{
        DefaultExperiment, Dependencies, MemberKind, ModelExchangeInfo, TerminalMember, Variability, array_element,
        check_table,
    };
    use crate::xml;

    type C = Causality;
    type V = Variability;

    const fn v(name: &'static str, ty: VarType, causality: C, variability: V, description: &'static str) -> Variable {
        Variable::new(name, ty, causality, variability, description)
    }

    /// A small model with everything the emitter treats: scalar and array parameters
    /// (Real, Integer, Boolean), inputs, outputs that are states, a feedthrough output, a
    /// derivative array and an output that reads a state whose initial value comes from an
    /// input.
    static RAW: &[Variable] = &[
        Variable::input("u[1]", 0.0, Some("rad/s"), "Command 1").display("deg/s"),
        Variable::input("u[2]", 0.0, Some("rad/s"), "Command 2").display("deg/s"),
        Variable { start: -1.5e-7, ..v("w", VarType::Real, C::Input, V::Continuous, "A scalar input") },
        Variable::output("x[1]", Some("rad"), "Angle").display("deg").nominal(0.5),
        Variable::output("x[2]", Some("rad"), "Angle").display("deg").nominal(0.5),
        Variable::output("y[1]", None, "Feedthrough 1").depends_on(&["u[1]", "x[2]"]),
        Variable::output("y[2]", None, "Feedthrough 2").depends_on(&["w"]),
        Variable::output("s", None, "Observer from w").initially_depends_on(&["w"]),
        Variable::parameter("k[1]", V::Tunable, 2.0, Some("1/s"), "Gain").range(Some(0.0), None),
        Variable::parameter("k[2]", V::Tunable, 0.25, Some("1/s"), "Gain").range(Some(0.0), None),
        Variable {
            start: 4.0,
            min: Some(1.0),
            max: Some(10.0),
            ..v("n", VarType::Integer, C::Parameter, V::Fixed, "Substeps")
        },
        Variable::bool_parameter("on[1]", V::Fixed, true, "Switch 1"),
        Variable::bool_parameter("on[2]", V::Fixed, false, "Switch 2"),
        Variable::derivative("der(x[1])", "x[1]", Some("rad/s"), "d/dt of x[1]").depends_on(&["u[1]"]),
        Variable::derivative("der(x[2])", "x[2]", Some("rad/s"), "d/dt of x[2]").depends_on(&["x[1]", "u[2]"]),
    ];
    const N: usize = RAW.len();
    static VARS: [Variable; N] = crate::vars::numbered::<N>(RAW);

    const INFO: ModelInfo = ModelInfo {
        model_identifier: "Small3",
        description: "A test model for FMI 3.0",
        author: "Someone",
        version: "0.1.0",
        copyright: "(c) 2026",
        license: "MIT OR Apache-2.0",
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 10.0, tolerance: 1e-6, step_size: 0.01 },
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: false,
        provides_directional_derivative: true,
        model_exchange: Some(ModelExchangeInfo { number_of_event_indicators: 2 }),
    };

    const MEMBERS: &[TerminalMember] = &[
        TerminalMember { variable: "x", member: "angle", kind: MemberKind::Signal },
        TerminalMember { variable: "y", member: "feedthrough", kind: MemberKind::Signal },
    ];
    const TERMINALS: &[Terminal] =
        &[Terminal { name: "out", kind: "org.example.out", description: "The <outputs> & more", members: MEMBERS }];

    #[derive(Clone)]
    struct Small;

    impl Model for Small {
        const INFO: ModelInfo = INFO;
        const TERMINALS: &'static [Terminal] = TERMINALS;
        fn variables() -> &'static [Variable] {
            &VARS
        }
        fn state_names() -> &'static [&'static str] {
            &[]
        }
        fn new(_: &[f64], _: f64) -> Result<Self, String> {
            Ok(Small)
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

    fn elements<'a, 'i>(n: roxmltree::Node<'a, 'i>) -> Vec<roxmltree::Node<'a, 'i>> {
        n.children().filter(|c| c.is_element()).collect()
    }

    fn child<'a, 'i>(n: roxmltree::Node<'a, 'i>, name: &str) -> roxmltree::Node<'a, 'i> {
        elements(n).into_iter().find(|c| c.has_tag_name(name)).unwrap_or_else(|| panic!("no <{name}>"))
    }

    /// The variable of the document named `name`.
    fn var<'a, 'i>(doc: &'a roxmltree::Document<'i>, name: &str) -> roxmltree::Node<'a, 'i> {
        let mv = child(doc.root_element(), "ModelVariables");
        elements(mv).into_iter().find(|e| e.attribute("name") == Some(name)).unwrap_or_else(|| panic!("no {name}"))
    }

    fn structure(doc: &roxmltree::Document, element: &str) -> Vec<(String, Option<String>)> {
        elements(child(doc.root_element(), "ModelStructure"))
            .into_iter()
            .filter(|e| e.has_tag_name(element))
            .map(|e| {
                (e.attribute("valueReference").unwrap().to_owned(), e.attribute("dependencies").map(str::to_owned))
            })
            .collect()
    }

    fn pairs(list: &[(&str, Option<&str>)]) -> Vec<(String, Option<String>)> {
        list.iter().map(|(a, b)| (a.to_string(), b.map(str::to_owned))).collect()
    }

    #[test]
    fn the_test_table_is_sound() {
        assert_eq!(check_table(&VARS), Vec::<String>::new());
        assert_eq!(check_table3(&VARS), Vec::<String>::new());
        assert_eq!(check_terminals(&VARS, TERMINALS), Vec::<String>::new());
    }

    #[test]
    fn header_interfaces_and_schema_order() {
        let xml = model_description3::<Small>();
        let doc = roxmltree::Document::parse(&xml).expect("well-formed");
        let root = doc.root_element();
        assert!(root.has_tag_name("fmiModelDescription"));
        let names: Vec<&str> = elements(root).iter().map(|e| e.tag_name().name()).collect();
        assert_eq!(
            names,
            [
                "ModelExchange",
                "CoSimulation",
                "UnitDefinitions",
                "LogCategories",
                "DefaultExperiment",
                "ModelVariables",
                "ModelStructure"
            ]
        );
        assert_eq!(root.attribute("fmiVersion"), Some("3.0"));
        assert_eq!(root.attribute("modelName"), Some("Small3"));
        assert_eq!(root.attribute("instantiationToken"), Some(instantiation_token::<Small>().as_str()));
        assert_eq!(root.attribute("guid"), None);
        assert_eq!(root.attribute("numberOfEventIndicators"), None, "not an FMI 3.0 attribute");
        assert_eq!(root.attribute("variableNamingConvention"), Some("structured"));
        assert_eq!(root.attribute("generationDateAndTime"), Some(xml::GENERATION_DATE));
        let me = child(root, "ModelExchange");
        assert_eq!(me.attribute("modelIdentifier"), Some("Small3"));
        assert_eq!(me.attribute("canGetAndSetFMUState"), Some("true"));
        assert_eq!(me.attribute("canSerializeFMUState"), Some("false"));
        assert_eq!(me.attribute("providesDirectionalDerivatives"), Some("true"));
        assert_eq!(me.attribute("needsCompletedIntegratorStep"), Some("false"));
        let cs = child(root, "CoSimulation");
        assert_eq!(cs.attribute("hasEventMode"), Some("false"));
        assert_eq!(cs.attribute("canHandleVariableCommunicationStepSize"), Some("true"));
        assert_eq!(cs.attribute("providesIntermediateUpdate"), Some("false"));
        assert_eq!(cs.attribute("mightReturnEarlyFromDoStep"), Some("false"));
        // The FMI 2.0 spellings are gone.
        assert!(!xml.contains("FMUstate") && !xml.contains("DirectionalDerivative\""));
        // Units: the table's in catalogue order, and s for time.
        let units: Vec<&str> =
            elements(child(root, "UnitDefinitions")).iter().map(|u| u.attribute("name").unwrap()).collect();
        assert_eq!(units, ["s", "rad", "rad/s", "1/s"]);
    }

    #[test]
    fn arrays_scalars_time_and_event_indicators() {
        let xml = model_description3::<Small>();
        let doc = roxmltree::Document::parse(&xml).unwrap();
        let mv = elements(child(doc.root_element(), "ModelVariables"));
        let listed: Vec<(&str, &str, &str)> = mv
            .iter()
            .map(|e| (e.tag_name().name(), e.attribute("name").unwrap(), e.attribute("valueReference").unwrap()))
            .collect();
        // By hand from RAW: an array's value reference is the table index of its first element.
        assert_eq!(
            listed,
            [
                ("Float64", "time", "15"),
                ("Float64", "u", "0"),
                ("Float64", "w", "2"),
                ("Float64", "x", "3"),
                ("Float64", "y", "5"),
                ("Float64", "s", "7"),
                ("Float64", "k", "8"),
                ("Int32", "n", "10"),
                ("Boolean", "on", "11"),
                ("Float64", "der(x)", "13"),
                ("Float64", "z", "16"),
            ]
        );
        let dim = |name: &str| {
            let d: Vec<_> = elements(var(&doc, name)).into_iter().filter(|c| c.has_tag_name("Dimension")).collect();
            d.iter().map(|c| c.attribute("start").unwrap().to_owned()).collect::<Vec<_>>()
        };
        assert_eq!(dim("u"), ["2"]);
        assert_eq!(dim("w"), Vec::<String>::new());
        assert_eq!(dim("z"), ["2"]);
        let time = var(&doc, "time");
        assert_eq!(time.attribute("causality"), Some("independent"));
        assert_eq!(time.attribute("variability"), Some("continuous"));
        assert_eq!(time.attribute("unit"), Some("s"));
        assert_eq!(time.attribute("start"), None);
        assert_eq!(time.attribute("initial"), None);
        assert_eq!(time_vr::<Small>(), 15);
        assert_eq!(event_indicator_vr::<Small>(), Some(16));
        let z = var(&doc, "z");
        assert_eq!((z.attribute("causality"), z.attribute("initial")), (Some("local"), Some("calculated")));

        // Start lists, typed values, attributes once.
        assert_eq!(var(&doc, "u").attribute("start"), Some("0.0 0.0"));
        assert_eq!(var(&doc, "u").attribute("displayUnit"), Some("deg/s"), "table unit rad/s, display deg/s");
        assert_eq!(var(&doc, "w").attribute("start").unwrap().parse::<f64>(), Ok(-1.5e-7));
        assert_eq!(var(&doc, "k").attribute("start"), Some("2.0 0.25"));
        assert_eq!(var(&doc, "k").attribute("min"), Some("0.0"));
        assert_eq!(var(&doc, "n").attribute("start"), Some("4"));
        assert_eq!(var(&doc, "n").attribute("min"), Some("1"));
        assert_eq!(var(&doc, "n").attribute("max"), Some("10"));
        assert_eq!(var(&doc, "on").attribute("start"), Some("true false"));
        assert_eq!(var(&doc, "x").attribute("start"), None, "initial=calculated");
        assert_eq!(var(&doc, "x").attribute("nominal"), Some("0.5"));
        assert_eq!(var(&doc, "u").attribute("initial"), None, "inputs carry no initial");
        // derivative holds the value reference of the state array, not an index.
        assert_eq!(var(&doc, "der(x)").attribute("derivative"), Some("3"));
        // Descriptions: common, or joined per element.
        assert_eq!(var(&doc, "x").attribute("description"), Some("Angle"));
        assert_eq!(var(&doc, "u").attribute("description"), Some("[1] Command 1; [2] Command 2"));
        assert_eq!(var(&doc, "der(x)").attribute("description"), Some("[1] d/dt of x[1]; [2] d/dt of x[2]"));
    }

    #[test]
    fn model_structure_by_value_reference() {
        let xml = model_description3::<Small>();
        let doc = roxmltree::Document::parse(&xml).unwrap();
        let order: Vec<String> = elements(child(doc.root_element(), "ModelStructure"))
            .iter()
            .map(|e| e.tag_name().name().to_owned())
            .collect::<Vec<_>>()
            .chunk_by(|a, b| a == b)
            .map(|c| c[0].clone())
            .collect();
        assert_eq!(order, ["Output", "ContinuousStateDerivative", "InitialUnknown", "EventIndicator"]);
        // By hand: u = 0, w = 2, x = 3; the parameters k = 8, n = 10, on = 11.
        assert_eq!(structure(&doc, "Output"), pairs(&[("3", Some("")), ("5", Some("0 2 3")), ("7", Some(""))]));
        assert_eq!(structure(&doc, "ContinuousStateDerivative"), pairs(&[("13", Some("0 3"))]));
        assert_eq!(
            structure(&doc, "InitialUnknown"),
            pairs(&[
                ("3", Some("8 10 11")),
                ("5", Some("0 2 8 10 11")),
                ("7", Some("2 8 10 11")),
                ("13", Some("0 8 10 11")),
            ])
        );
        assert_eq!(structure(&doc, "EventIndicator"), pairs(&[("16", None)]));
        let kinds: Vec<Option<&str>> = elements(child(doc.root_element(), "ModelStructure"))
            .iter()
            .map(|e| e.attribute("dependenciesKind"))
            .collect();
        assert_eq!(
            kinds,
            [
                None,
                Some("dependent dependent dependent"),
                None,
                Some("dependent dependent"),
                None,
                None,
                None,
                None,
                None
            ]
        );
    }

    /// Every table entry belongs to exactly one FMI 3.0 variable, as the element of its
    /// index, and the dimensions add up to the table's length.
    #[test]
    fn every_scalar_is_one_element_of_one_variable() {
        let xml = model_description3::<Small>();
        let doc = roxmltree::Document::parse(&xml).unwrap();
        let mut names: Vec<String> = Vec::new();
        let mut total = 0;
        for e in elements(child(doc.root_element(), "ModelVariables")) {
            let name = e.attribute("name").unwrap();
            if name == TIME_NAME || name == EVENT_INDICATORS_NAME {
                continue;
            }
            let vr: usize = e.attribute("valueReference").unwrap().parse().unwrap();
            match elements(e).iter().find(|d| d.has_tag_name("Dimension")) {
                Some(d) => {
                    let n: usize = d.attribute("start").unwrap().parse().unwrap();
                    for k in 1..=n {
                        let element = element_name(name, k);
                        assert_eq!(VARS[vr + k - 1].name, element, "element {k} of {name} at vr {vr}");
                        names.push(element);
                    }
                    total += n;
                }
                None => {
                    assert_eq!(VARS[vr].name, name);
                    assert!(array_element(name).is_none());
                    names.push(name.to_owned());
                    total += 1;
                }
            }
        }
        assert_eq!(total, VARS.len());
        let mut table: Vec<String> = VARS.iter().map(|v| v.name.to_owned()).collect();
        table.sort();
        names.sort();
        assert_eq!(names, table);
    }

    #[test]
    fn token_is_stable_and_tracks_the_text() {
        let t = instantiation_token::<Small>();
        assert_eq!(t, instantiation_token::<Small>());
        assert_eq!(model_description3::<Small>(), model_description3::<Small>());
        assert_eq!(t.split('-').map(str::len).collect::<Vec<_>>(), [9, 4, 4, 4, 13], "{t}");
        assert!(t.starts_with('{') && t.ends_with('}'));
        assert_ne!(t, xml::guid::<Small>(), "the FMI 3.0 text is another text");
        // The token is the hash of the description with the placeholder in its place.
        let text = model_description3::<Small>().replace(&t, GUID_PLACEHOLDER);
        assert_eq!(token_of(&text), t);
        let token = |vars: &[Variable]| instantiation_token_with(&INFO, vars, crate::vars::UNITS);
        let mut vars = VARS.to_vec();
        vars[8].start = 3.0;
        assert_ne!(token(&vars), t, "start value change");
        let mut vars = VARS.to_vec();
        vars[5].dependencies = Dependencies::Knowns(&["u[2]"]);
        assert_ne!(token(&vars), t, "dependency change");
        let mut vars = VARS.to_vec();
        vars[3].description = "Other";
        assert_ne!(token(&vars), t, "description change");
        let info = ModelInfo { model_exchange: None, ..INFO };
        assert_ne!(instantiation_token_with(&info, &VARS, crate::vars::UNITS), t, "interface change");
    }

    #[test]
    fn co_simulation_only_has_no_derivatives_nor_event_indicators() {
        let info = ModelInfo { model_exchange: None, ..INFO };
        let xml = model_description3_with(&info, &VARS, crate::vars::UNITS);
        let doc = roxmltree::Document::parse(&xml).unwrap();
        assert!(!xml.contains("<ModelExchange") && !xml.contains("ContinuousStateDerivative"));
        assert!(!xml.contains("EventIndicator") && !xml.contains("name=\"z\""));
        assert_eq!(event_indicator_vr_of(&info, &VARS), None);
        assert_eq!(structure(&doc, "Output").len(), 3);
        let info = ModelInfo { model_exchange: Some(ModelExchangeInfo { number_of_event_indicators: 0 }), ..INFO };
        assert_eq!(event_indicator_vr_of(&info, &VARS), None, "no z without event indicators");
        let xml = model_description3_with(&info, &VARS, crate::vars::UNITS);
        assert!(xml.contains("<ModelExchange") && !xml.contains("EventIndicator"));
    }

    #[test]
    fn terminals_xml() {
        assert_eq!(terminals_and_icons_of(&[]), None);
        let xml = terminals_and_icons::<Small>().unwrap();
        let doc = roxmltree::Document::parse(&xml).unwrap();
        let root = doc.root_element();
        assert!(root.has_tag_name("fmiTerminalsAndIcons"));
        assert_eq!(root.attribute("fmiVersion"), Some("3.0"));
        let terminals = elements(child(root, "Terminals"));
        assert_eq!(terminals.len(), 1);
        let t = terminals[0];
        assert!(t.has_tag_name("Terminal"));
        assert_eq!(t.attribute("name"), Some("out"));
        assert_eq!(t.attribute("matchingRule"), Some("bus"));
        assert_eq!(t.attribute("terminalKind"), Some("org.example.out"));
        assert_eq!(t.attribute("description"), Some("The <outputs> & more"));
        let members: Vec<(&str, &str, &str)> = elements(t)
            .iter()
            .map(|m| {
                assert!(m.has_tag_name("TerminalMemberVariable"));
                (
                    m.attribute("variableName").unwrap(),
                    m.attribute("memberName").unwrap(),
                    m.attribute("variableKind").unwrap(),
                )
            })
            .collect();
        assert_eq!(members, [("x", "angle", "signal"), ("y", "feedthrough", "signal")]);
    }

    #[test]
    fn terminal_and_table_problems_are_found() {
        let bad: &[TerminalMember] = &[
            TerminalMember { variable: "x[1]", member: "a", kind: MemberKind::Signal },
            TerminalMember { variable: "k", member: "a", kind: MemberKind::Signal },
            TerminalMember { variable: "u", member: "b", kind: MemberKind::Signal },
        ];
        let terminals = [
            Terminal { name: "t", kind: "k", description: "", members: bad },
            Terminal { name: "t", kind: "k", description: "", members: &[] },
        ];
        assert_eq!(
            check_terminals(&VARS, &terminals),
            [
                "terminal t: x[1] is no FMI 3.0 variable",
                "terminal t: member name a used twice",
                "terminal t: k is neither an input nor an output",
                "terminal t: members of different causalities",
                "terminal t: a second terminal of this name",
                "terminal t: no members",
            ]
        );
        let mut vars = VARS.to_vec();
        vars[2].name = "time";
        vars[14].derivative_of = Some("x[1]");
        let problems = check_table3(&vars);
        assert!(problems.iter().any(|p| p.starts_with("time: ")), "{problems:?}");
        assert!(problems.iter().any(|p| p.starts_with("der(x): ")), "{problems:?}");
    }
}
