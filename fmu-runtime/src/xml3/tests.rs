//! The tests of [`super`] (`xml3.rs`).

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
        .map(|e| (e.attribute("valueReference").unwrap().to_owned(), e.attribute("dependencies").map(str::to_owned)))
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
    let kinds: Vec<Option<&str>> =
        elements(child(doc.root_element(), "ModelStructure")).iter().map(|e| e.attribute("dependenciesKind")).collect();
    assert_eq!(
        kinds,
        [None, Some("dependent dependent dependent"), None, Some("dependent dependent"), None, None, None, None, None]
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
