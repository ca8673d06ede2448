//! The tests of [`super`] (`xml.rs`).

use super::*;
use crate::vars::{DefaultExperiment, check_table};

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
        description: "a variable",
        dependencies: Dependencies::NotApplicable,
        initial_inputs: None,
        derivative_of: None,
    }
}

use Causality as C;
use VarType as T;
use Variability as V;

static VARS: &[Variable] = &[
    // 1
    Variable {
        unit: Some("m"),
        min: Some(0.5),
        max: Some(1e20),
        description: "Length \"L\" <of> the hull & more\nsecond line",
        ..var("geometry.length", 0, T::Real, C::Parameter, V::Fixed, Some(Initial::Exact), 2.0)
    },
    // 2
    Variable { unit: Some("1/s"), ..var("gain.k", 1, T::Real, C::Parameter, V::Tunable, Some(Initial::Exact), 0.1) },
    // 3
    Variable {
        min: Some(1.0),
        max: Some(10.0),
        ..var("solver.substeps", 2, T::Integer, C::Parameter, V::Fixed, Some(Initial::Exact), 4.0)
    },
    // 4
    var("enable", 3, T::Boolean, C::Parameter, V::Fixed, Some(Initial::Exact), 1.0),
    // 5
    Variable {
        unit: Some("rad"),
        display_unit: Some("deg"),
        ..var("u[1]", 4, T::Real, C::Input, V::Continuous, None, 0.0)
    },
    // 6
    var("u[2]", 5, T::Real, C::Input, V::Continuous, None, -1.5e-7),
    // 7
    Variable {
        unit: Some("rad/s"),
        dependencies: Dependencies::NoKnowns,
        ..var("y.state", 6, T::Real, C::Output, V::Continuous, Some(Initial::Calculated), 0.0)
    },
    // 8
    Variable {
        dependencies: Dependencies::Knowns(&["u[2]", "u[1]"]),
        ..var("y.feedthrough", 7, T::Real, C::Output, V::Continuous, Some(Initial::Calculated), 0.0)
    },
    // 9
    Variable {
        dependencies: Dependencies::NoKnowns,
        ..var("y.saturated", 8, T::Boolean, C::Output, V::Discrete, Some(Initial::Exact), 0.0)
    },
    // 10
    Variable {
        dependencies: Dependencies::Knowns(&["u[1]"]),
        ..var("y.mode", 9, T::Integer, C::Output, V::Discrete, Some(Initial::Approx), 2.0)
    },
    // 11
    var("internal.x", 10, T::Real, C::Local, V::Continuous, Some(Initial::Calculated), 0.0),
];

const INFO: ModelInfo = ModelInfo {
    model_identifier: "TestModel",
    description: "A test model",
    author: "Someone <someone@example.invalid>",
    version: "0.1.0",
    copyright: "(c) 2026",
    license: "MIT OR Apache-2.0",
    default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 10.0, tolerance: 1e-6, step_size: 0.01 },
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: false,
    provides_directional_derivative: false,
    model_exchange: None,
};

#[derive(Clone)]
struct TestModel;

impl Model for TestModel {
    const INFO: ModelInfo = INFO;
    fn variables() -> &'static [Variable] {
        VARS
    }
    fn state_names() -> &'static [&'static str] {
        &[]
    }
    fn new(_: &[f64], _: f64) -> Result<Self, String> {
        Ok(TestModel)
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

fn children<'a, 'i>(n: roxmltree::Node<'a, 'i>) -> Vec<roxmltree::Node<'a, 'i>> {
    n.children().filter(|c| c.is_element()).collect()
}

fn names(nodes: &[roxmltree::Node]) -> Vec<String> {
    nodes.iter().map(|n| n.tag_name().name().to_owned()).collect()
}

fn child<'a, 'i>(n: roxmltree::Node<'a, 'i>, name: &str) -> roxmltree::Node<'a, 'i> {
    children(n)
        .into_iter()
        .find(|c| c.has_tag_name(name))
        .unwrap_or_else(|| panic!("no <{name}> in <{}>", n.tag_name().name()))
}

#[test]
fn test_table_is_sound() {
    assert_eq!(check_table(VARS), Vec::<String>::new());
}

#[test]
fn well_formed_and_in_schema_order() {
    let xml = model_description::<TestModel>();
    let doc = roxmltree::Document::parse(&xml).expect("well-formed XML");
    let root = doc.root_element();
    assert!(root.has_tag_name("fmiModelDescription"));
    assert_eq!(
        names(&children(root)),
        ["CoSimulation", "UnitDefinitions", "LogCategories", "DefaultExperiment", "ModelVariables", "ModelStructure"]
    );
    assert_eq!(root.attribute("fmiVersion"), Some("2.0"));
    assert_eq!(root.attribute("modelName"), Some("TestModel"));
    assert_eq!(root.attribute("guid"), Some(guid::<TestModel>().as_str()));
    assert_eq!(root.attribute("author"), Some("Someone <someone@example.invalid>"));
    assert_eq!(root.attribute("generationDateAndTime"), Some(GENERATION_DATE));
    assert_eq!(root.attribute("variableNamingConvention"), Some("structured"));
    assert_eq!(root.attribute("numberOfEventIndicators"), Some("0"));
    let tool = root.attribute("generationTool").unwrap();
    assert!(tool.starts_with("auv-cmg-fmu ") && tool.ends_with(" (fmu-runtime)"), "{tool}");

    let cs = child(root, "CoSimulation");
    assert_eq!(cs.attribute("modelIdentifier"), Some("TestModel"));
    assert_eq!(cs.attribute("canGetAndSetFMUstate"), Some("true"));
    assert_eq!(cs.attribute("canSerializeFMUstate"), Some("false"));
    assert_eq!(cs.attribute("canBeInstantiatedOnlyOncePerProcess"), Some("false"));
    assert_eq!(cs.attribute("canNotUseMemoryManagementFunctions"), Some("true"));
    assert_eq!(cs.attribute("canHandleVariableCommunicationStepSize"), Some("true"));

    let de = child(root, "DefaultExperiment");
    assert_eq!(de.attribute("stopTime"), Some("10.0"));
    assert_eq!(de.attribute("tolerance").unwrap().parse::<f64>(), Ok(1e-6));
    assert_eq!(de.attribute("stepSize"), Some("0.01"));

    let cats = children(child(root, "LogCategories"));
    assert_eq!(cats.len(), LOG_CATEGORIES.len());
    for (c, l) in cats.iter().zip(LOG_CATEGORIES) {
        assert_eq!(c.attribute("name"), Some(l.name));
        assert_eq!(c.attribute("description"), Some(l.description));
    }
}

#[test]
fn units_declared_are_exactly_those_used() {
    let xml = model_description::<TestModel>();
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let units = children(child(doc.root_element(), "UnitDefinitions"));
    let unit_names: Vec<_> = units.iter().map(|u| u.attribute("name").unwrap()).collect();
    // Table order of UNITS, each once.
    assert_eq!(unit_names, ["m", "rad", "rad/s", "1/s"]);
    let rad = units[1];
    let rad_children = children(rad);
    assert_eq!(names(&rad_children), ["BaseUnit", "DisplayUnit"]);
    let base = rad_children[0];
    assert_eq!(base.attribute("rad"), Some("1"));
    assert_eq!(base.attributes().count(), 1, "zero exponents and factor 1 omitted");
    let deg = rad_children[1];
    assert_eq!(deg.attribute("name"), Some("deg"));
    assert_eq!(deg.attribute("factor").unwrap().parse::<f64>(), Ok(57.295_779_513_082_32));
    let per_s = children(units[3])[0];
    assert_eq!(per_s.attribute("s"), Some("-1"));
}

#[test]
fn variables_and_attributes() {
    let xml = model_description::<TestModel>();
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let svs = children(child(doc.root_element(), "ModelVariables"));
    assert_eq!(svs.len(), VARS.len());
    for (sv, v) in svs.iter().zip(VARS) {
        assert!(sv.has_tag_name("ScalarVariable"));
        assert_eq!(sv.attribute("name"), Some(v.name));
        assert_eq!(sv.attribute("valueReference"), Some(v.vr.to_string().as_str()));
        assert_eq!(sv.attribute("description"), Some(v.description));
        assert_eq!(sv.attribute("causality"), Some(v.causality.as_str()));
        assert_eq!(sv.attribute("variability"), Some(v.variability.as_str()));
        assert_eq!(sv.attribute("initial"), v.initial.map(Initial::as_str));
        let ty = children(*sv);
        assert_eq!(ty.len(), 1);
        let ty = ty[0];
        assert_eq!(ty.tag_name().name(), v.ty.element());
        assert_eq!(ty.attribute("start").is_some(), v.has_start(), "{}", v.name);
    }
    // Escaping survives the round trip, including the line break.
    assert_eq!(svs[0].attribute("description"), Some(VARS[0].description));
    let real = children(svs[0])[0];
    assert_eq!(real.attribute("unit"), Some("m"));
    assert_eq!(real.attribute("min"), Some("0.5"));
    assert_eq!(real.attribute("max"), Some("1e20"));
    assert_eq!(real.attribute("start"), Some("2.0"));
    let int = children(svs[2])[0];
    assert_eq!(int.attribute("start"), Some("4"));
    assert_eq!(int.attribute("min"), Some("1"));
    assert_eq!(int.attribute("max"), Some("10"));
    let boolean = children(svs[3])[0];
    assert_eq!(boolean.attribute("start"), Some("true"));
    assert_eq!(children(svs[8])[0].attribute("start"), Some("false"));
    let input = children(svs[4])[0];
    assert_eq!(input.attribute("displayUnit"), Some("deg"));
    assert_eq!(input.attribute("start"), Some("0.0"));
    assert_eq!(svs[4].attribute("initial"), None, "inputs never get initial");
    let small = children(svs[5])[0];
    assert_eq!(small.attribute("start").unwrap().parse::<f64>(), Ok(-1.5e-7));
    // initial="calculated": no start.
    assert_eq!(children(svs[6])[0].attribute("start"), None);
    assert_eq!(children(svs[10])[0].attribute("start"), None);
}

#[test]
fn model_structure_indices_and_dependencies() {
    let xml = model_description::<TestModel>();
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let ms = child(doc.root_element(), "ModelStructure");
    assert_eq!(names(&children(ms)), ["Outputs", "InitialUnknowns"], "no empty Derivatives");
    let outputs: Vec<_> = children(child(ms, "Outputs"))
        .iter()
        .map(|u| {
            (
                u.attribute("index").unwrap().to_owned(),
                u.attribute("dependencies").map(str::to_owned),
                u.attribute("dependenciesKind").map(str::to_owned),
            )
        })
        .collect();
    let s = |x: &str| Some(x.to_owned());
    assert_eq!(
        outputs,
        [
            ("7".to_owned(), s(""), None),
            ("8".to_owned(), s("5 6"), s("dependent dependent")),
            ("9".to_owned(), s(""), None),
            ("10".to_owned(), s("5"), s("dependent")),
        ]
    );
    // Outputs with initial approx/calculated; the exact one (9) is a Known.
    let iu = children(child(ms, "InitialUnknowns"));
    let initial: Vec<_> =
        iu.iter().map(|u| (u.attribute("index").unwrap(), u.attribute("dependencies").unwrap())).collect();
    // Every parameter (1-4), and the inputs of the output at communication points.
    assert_eq!(initial, [("7", "1 2 3 4"), ("8", "1 2 3 4 5 6"), ("10", "1 2 3 4 5")]);
    assert!(iu.iter().all(|u| u.attribute("dependenciesKind").is_none()), "no dependenciesKind");
    // Indices point at the right variables.
    let svs = children(child(doc.root_element(), "ModelVariables"));
    assert_eq!(svs[7 - 1].attribute("name"), Some("y.state"));
    assert_eq!(svs[5 - 1].attribute("name"), Some("u[1]"));
    assert_eq!(svs[6 - 1].attribute("name"), Some("u[2]"));
}

#[test]
fn initial_inputs_replace_the_inputs_of_communication_points() {
    // A states-only output whose initial state is built from u[2]; a feedthrough output
    // whose dependence vanishes at the start.
    let v = Variable { initial_inputs: Some(&["u[2]"]), ..VARS[6] };
    assert_eq!(output_dependencies(VARS, &v), Some(vec![]));
    assert_eq!(initial_unknown_dependencies(VARS, &v), Some(vec![1, 2, 3, 4, 6]));
    let v = Variable { initial_inputs: Some(&[]), ..VARS[7] };
    assert_eq!(initial_unknown_dependencies(VARS, &v), Some(vec![1, 2, 3, 4]));
    let v = Variable { initial_inputs: Some(&["geometry.length"]), ..VARS[7] };
    assert_eq!(initial_unknown_dependencies(VARS, &v), None, "not an input: all Knowns");
    let v = Variable { dependencies: Dependencies::NotApplicable, ..VARS[7] };
    assert_eq!(initial_unknown_dependencies(VARS, &v), None);
    let mut vars = VARS.to_vec();
    vars[6].initial_inputs = Some(&["u[2]"]);
    assert_eq!(check_table(&vars), Vec::<String>::new());
    assert_ne!(guid_of(&INFO, &vars), guid::<TestModel>(), "initial dependency change");
    vars[6].initial_inputs = Some(&["enable"]);
    vars[1].initial_inputs = Some(&[]);
    assert_eq!(
        check_table(&vars),
        ["gain.k: initial dependencies on a non-output", "y.state: initial dependency enable is not an input"]
    );
}

#[test]
fn unresolvable_dependencies_fall_back_to_all_knowns() {
    let v = Variable { dependencies: Dependencies::Knowns(&["geometry.length"]), ..VARS[7] };
    assert_eq!(output_dependencies(VARS, &v), None);
    let v = Variable { dependencies: Dependencies::NotApplicable, ..VARS[7] };
    assert_eq!(output_dependencies(VARS, &v), None);
}

#[test]
fn no_empty_structure_elements() {
    let vars = [var("p", 0, T::Real, C::Parameter, V::Fixed, Some(Initial::Exact), 1.0)];
    let xml = model_description_of(&INFO, &vars);
    assert!(!xml.contains("<Outputs"));
    assert!(!xml.contains("<InitialUnknowns"));
    assert!(!xml.contains("<Derivatives"));
    assert!(!xml.contains("<UnitDefinitions"));
    assert!(xml.contains("<ModelStructure/>"));
    roxmltree::Document::parse(&xml).unwrap();
}

#[test]
fn guid_is_stable_and_tracks_the_description() {
    let g = guid::<TestModel>();
    assert_eq!(g, guid::<TestModel>());
    assert_eq!(model_description::<TestModel>(), model_description::<TestModel>());
    assert_eq!(g.len(), 38);
    let hex: String = g.chars().filter(|c| c.is_ascii_hexdigit()).collect();
    assert_eq!(hex.len(), 32);
    assert!(g.starts_with('{') && g.ends_with('}'));
    assert_eq!(g.split('-').map(str::len).collect::<Vec<_>>(), [9, 4, 4, 4, 13], "{g}");

    let mut vars = VARS.to_vec();
    vars[1].start = 0.2;
    assert_ne!(guid_of(&INFO, &vars), g, "start value change");
    let mut vars = VARS.to_vec();
    vars[6].dependencies = Dependencies::Knowns(&["u[1]"]);
    assert_ne!(guid_of(&INFO, &vars), g, "dependency change");
    let mut vars = VARS.to_vec();
    vars[4].name = "v[1]";
    assert_ne!(guid_of(&INFO, &vars), g, "name change");
    let info = ModelInfo { model_identifier: "Other", ..INFO };
    assert_ne!(guid_of(&info, VARS), g, "model identifier change");
}

#[test]
fn guid_is_fast() {
    let t = std::time::Instant::now();
    let n = 20;
    for _ in 0..n {
        std::hint::black_box(guid::<TestModel>());
    }
    // Generous bound for unoptimised test builds; well below 1 ms in release.
    assert!(t.elapsed() / n < std::time::Duration::from_millis(5), "{:?}", t.elapsed() / n);
}

#[test]
fn reals_round_trip() {
    let mut cases = vec![
        0.0,
        -0.0,
        1.0,
        2.0,
        -1500.0,
        0.1,
        1.0 / 3.0,
        1e-5,
        9.99e-6,
        1e15,
        1e16,
        123456789012345680.0,
        f64::MIN_POSITIVE,
        5e-324,
        f64::MAX,
        f64::MIN,
        f64::EPSILON,
        57.295_779_513_082_32,
        std::f64::consts::PI,
    ];
    // Deterministic pseudo-random bit patterns (xorshift64*).
    let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
    for _ in 0..20_000 {
        s ^= s >> 12;
        s ^= s << 25;
        s ^= s >> 27;
        let x = f64::from_bits(s.wrapping_mul(0x2545_F491_4F6C_DD1D));
        if x.is_finite() {
            cases.push(x);
        }
    }
    for x in cases {
        let t = format_real(x);
        let y: f64 = t.parse().unwrap_or_else(|e| panic!("{t}: {e}"));
        assert_eq!(y.to_bits(), x.to_bits(), "{x:?} -> {t}");
        assert!(t.contains('.') || t.contains('e'), "{t}");
    }
    assert_eq!(format_real(2.0), "2.0");
    assert_eq!(format_real(0.25), "0.25");
    assert_eq!(format_real(1e-7), "1e-7");
    assert_eq!(format_real(1.5e20), "1.5e20");
    assert_eq!(format_real(f64::INFINITY), "INF");
    assert_eq!(format_real(f64::NEG_INFINITY), "-INF");
    assert_eq!(format_real(f64::NAN), "NaN");
}

#[test]
fn attribute_escaping() {
    assert_eq!(escape_attr("a&b<c>d\"e'f"), "a&amp;b&lt;c&gt;d&quot;e'f");
    assert_eq!(escape_attr("x\ty\nz\r"), "x&#9;y&#10;z&#13;");
    assert_eq!(escape_attr("bell\u{7}"), "bell\u{FFFD}");
    assert_eq!(escape_attr("Ω ≤ 1"), "Ω ≤ 1");
}

#[test]
fn effective_initial_defaults() {
    let local = var("l", 0, T::Real, C::Local, V::Continuous, None, 0.0);
    assert_eq!(effective_initial(&local), Some(Initial::Calculated));
    assert!(!writes_start(&local));
    let constant = var("c", 0, T::Real, C::Local, V::Constant, None, 3.0);
    assert_eq!(effective_initial(&constant), Some(Initial::Exact));
    let input = var("i", 0, T::Real, C::Input, V::Continuous, None, 0.0);
    assert_eq!(effective_initial(&input), None);
    assert!(writes_start(&input));
}
