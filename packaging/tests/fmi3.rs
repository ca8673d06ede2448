//! The FMI 3.0 editions of the shipped FMUs, checked against their FMI 2.0 editions: the
//! two model descriptions are written by two emitters (`fmu_runtime::xml`, `xml3`), so
//! each is a witness for the other. Every FMI 2.0 scalar is one element of exactly one FMI
//! 3.0 variable with the same value reference, attributes and start value; the FMI 3.0
//! `ModelStructure` is the FMI 2.0 one with each index replaced by its array; the
//! terminals name existing variables and the plant's and the controller's connect member
//! for member. Also the FMI 3.0 archive's entries and documentation.

use packaging::archive::{self, Entry};
use packaging::reference::Extras;
use packaging::{Fmi3Spec, FmuSpec, docs, fmu_specs};
use roxmltree::{Document, Node};
use std::collections::{BTreeMap, BTreeSet};

fn elements<'a, 'i>(n: Node<'a, 'i>) -> Vec<Node<'a, 'i>> {
    n.children().filter(|c| c.is_element()).collect()
}

fn child<'a, 'i>(n: Node<'a, 'i>, name: &str) -> Node<'a, 'i> {
    elements(n).into_iter().find(|c| c.has_tag_name(name)).unwrap_or_else(|| panic!("no <{name}>"))
}

fn fmi3(spec: &FmuSpec) -> Fmi3Spec {
    spec.fmi3.unwrap_or_else(|| panic!("{} has no FMI 3.0 edition", spec.model_identifier))
}

/// One FMI 2.0 scalar as its model description states it.
#[derive(Debug)]
struct Scalar2 {
    name: String,
    vr: u32,
    causality: String,
    variability: String,
    initial: Option<String>,
    ty: String,
    unit: Option<String>,
    start: Option<String>,
    /// `derivative`: the 1-based index of the state.
    derivative: Option<usize>,
}

fn scalars2(doc: &Document) -> Vec<Scalar2> {
    elements(child(doc.root_element(), "ModelVariables"))
        .into_iter()
        .map(|sv| {
            let ty = elements(sv)[0];
            let a = |n: Node, k: &str| n.attribute(k).map(str::to_owned);
            Scalar2 {
                name: a(sv, "name").unwrap(),
                vr: sv.attribute("valueReference").unwrap().parse().unwrap(),
                causality: a(sv, "causality").unwrap_or_else(|| "local".into()),
                variability: a(sv, "variability").unwrap_or_else(|| "continuous".into()),
                initial: a(sv, "initial"),
                ty: ty.tag_name().name().to_owned(),
                unit: a(ty, "unit"),
                start: a(ty, "start"),
                derivative: ty.attribute("derivative").map(|d| d.parse().unwrap()),
            }
        })
        .collect()
}

/// One FMI 3.0 variable as its model description states it.
#[derive(Debug)]
struct Var3 {
    name: String,
    vr: u32,
    ty: String,
    causality: String,
    variability: Option<String>,
    initial: Option<String>,
    unit: Option<String>,
    start: Option<Vec<String>>,
    derivative: Option<u32>,
    /// `None` for a scalar.
    size: Option<usize>,
}

fn vars3(doc: &Document) -> Vec<Var3> {
    elements(child(doc.root_element(), "ModelVariables"))
        .into_iter()
        .map(|e| {
            let a = |k: &str| e.attribute(k).map(str::to_owned);
            let dims: Vec<usize> = elements(e)
                .iter()
                .filter(|d| d.has_tag_name("Dimension"))
                .map(|d| d.attribute("start").unwrap().parse().unwrap())
                .collect();
            assert!(dims.len() <= 1, "{:?}: one dimension at most", a("name"));
            Var3 {
                name: a("name").unwrap(),
                vr: e.attribute("valueReference").unwrap().parse().unwrap(),
                ty: e.tag_name().name().to_owned(),
                causality: a("causality").unwrap_or_else(|| "local".into()),
                variability: a("variability"),
                initial: a("initial"),
                unit: a("unit"),
                start: e.attribute("start").map(|s| s.split(' ').map(str::to_owned).collect()),
                derivative: e.attribute("derivative").map(|d| d.parse().unwrap()),
                size: dims.first().copied(),
            }
        })
        .collect()
}

/// The name of element `k` (1-based) of an FMI 3.0 array, written out by hand from the
/// naming of the FMI 2.0 edition (`q[2]`, `der(q[2])`).
fn element(base: &str, k: usize) -> String {
    match base.strip_prefix("der(").and_then(|b| b.strip_suffix(')')) {
        Some(inner) => format!("der({inner}[{k}])"),
        None => format!("{base}[{k}]"),
    }
}

/// For every FMI 2.0 value reference, the FMI 3.0 variable (by position) holding it, from
/// the FMI 3.0 document alone (value reference + offset inside the array).
fn owner_of_vr(v3: &[Var3]) -> BTreeMap<u32, usize> {
    let mut m = BTreeMap::new();
    for (j, v) in v3.iter().enumerate() {
        for k in 0..v.size.unwrap_or(1) as u32 {
            assert!(m.insert(v.vr + k, j).is_none(), "value reference {} twice", v.vr + k);
        }
    }
    m
}

type Structure = BTreeMap<u32, Option<BTreeSet<u32>>>;

fn structure(doc: &Document, element: &str, key: &str) -> Structure {
    elements(child(doc.root_element(), "ModelStructure"))
        .into_iter()
        .filter(|e| e.has_tag_name(element))
        .map(|e| {
            let deps = e.attribute("dependencies").map(|d| d.split_whitespace().map(|x| x.parse().unwrap()).collect());
            (e.attribute(key).unwrap().parse().unwrap(), deps)
        })
        .collect()
}

#[test]
fn every_fmi2_scalar_is_one_element_of_one_fmi3_variable() {
    for spec in fmu_specs() {
        let id = spec.model_identifier;
        let (text2, text3) = ((spec.model_description)(), (fmi3(&spec).model_description)());
        let (d2, d3) = (Document::parse(&text2).unwrap(), Document::parse(&text3).unwrap());
        let s2 = scalars2(&d2);
        let v3 = vars3(&d3);
        let by_name: BTreeMap<&str, &Scalar2> = s2.iter().map(|s| (s.name.as_str(), s)).collect();
        let mut seen: BTreeMap<String, usize> = BTreeMap::new();
        let mut total = 0;
        for v in &v3 {
            if v.causality == "independent" || v.name == "z" {
                continue;
            }
            let n = v.size.unwrap_or(1);
            total += n;
            for k in 1..=n {
                let name = if v.size.is_some() { element(&v.name, k) } else { v.name.clone() };
                *seen.entry(name.clone()).or_default() += 1;
                let s = by_name.get(name.as_str()).unwrap_or_else(|| panic!("{id}: {name} is no FMI 2.0 variable"));
                assert_eq!(s.vr, v.vr + k as u32 - 1, "{id}: {name}: value reference");
                assert_eq!(s.causality, v.causality, "{id}: {name}");
                assert_eq!(Some(&s.variability), v.variability.as_ref(), "{id}: {name}");
                assert_eq!(s.initial, v.initial, "{id}: {name}");
                assert_eq!(s.unit, v.unit, "{id}: {name}");
                let ty = match s.ty.as_str() {
                    "Real" => "Float64",
                    "Integer" => "Int32",
                    other => other,
                };
                assert_eq!(ty, v.ty, "{id}: {name}");
                let start3 = v.start.as_ref().map(|s| s[k - 1].clone());
                assert_eq!(s.start, start3, "{id}: {name}: start");
            }
            if let Some(list) = &v.start {
                assert_eq!(list.len(), n, "{id}: {}: one start per element", v.name);
            }
        }
        assert_eq!(total, s2.len(), "{id}: the dimensions add up to the FMI 2.0 scalars");
        let once: Vec<&String> = seen.iter().filter(|(_, c)| **c != 1).map(|(n, _)| n).collect();
        assert!(once.is_empty(), "{id}: in more than one FMI 3.0 variable: {once:?}");
        assert_eq!(seen.len(), s2.len(), "{id}: every FMI 2.0 scalar is covered");
    }
}

#[test]
fn time_event_indicators_and_token() {
    for spec in fmu_specs() {
        let id = spec.model_identifier;
        let f = fmi3(&spec);
        let (text2, text3) = ((spec.model_description)(), (f.model_description)());
        let (d2, d3) = (Document::parse(&text2).unwrap(), Document::parse(&text3).unwrap());
        let n2 = scalars2(&d2).len() as u32;
        let v3 = vars3(&d3);
        let _ = owner_of_vr(&v3); // every value reference once
        let time: Vec<&Var3> = v3.iter().filter(|v| v.causality == "independent").collect();
        assert_eq!(time.len(), 1, "{id}: exactly one independent variable");
        assert_eq!((time[0].name.as_str(), time[0].vr, time[0].unit.as_deref()), ("time", n2, Some("s")), "{id}");
        let indicators = d2.root_element().attribute("numberOfEventIndicators").unwrap().parse::<usize>().unwrap();
        let z: Vec<&Var3> = v3.iter().filter(|v| v.name == "z").collect();
        let listed = structure(&d3, "EventIndicator", "valueReference");
        if indicators > 0 {
            assert_eq!(z.len(), 1, "{id}");
            assert_eq!((z[0].vr, z[0].size), (n2 + 1, Some(indicators)), "{id}: z after time, one per indicator");
            assert_eq!(listed.keys().copied().collect::<Vec<_>>(), [n2 + 1], "{id}");
        } else {
            assert!(z.is_empty() && listed.is_empty(), "{id}");
        }
        let root = d3.root_element();
        assert_eq!(root.attribute("fmiVersion"), Some("3.0"));
        assert_eq!(root.attribute("instantiationToken"), Some((f.instantiation_token)().as_str()), "{id}");
        assert_ne!((f.instantiation_token)(), (spec.guid)(), "{id}: another text, another token");
        let me2 = elements(d2.root_element()).iter().any(|e| e.has_tag_name("ModelExchange"));
        let me3 = elements(root).iter().any(|e| e.has_tag_name("ModelExchange"));
        assert_eq!(me2, me3, "{id}: the same interfaces");
    }
}

/// The FMI 3.0 `ModelStructure` from the FMI 2.0 one: each unknown becomes its array, each
/// dependency index the value reference of its array, unions over the elements.
#[test]
fn model_structure_is_the_fmi2_one_by_array() {
    for spec in fmu_specs() {
        let id = spec.model_identifier;
        let (text2, text3) = ((spec.model_description)(), (fmi3(&spec).model_description)());
        let (d2, d3) = (Document::parse(&text2).unwrap(), Document::parse(&text3).unwrap());
        let s2 = scalars2(&d2);
        let v3 = vars3(&d3);
        let owner = owner_of_vr(&v3);
        // FMI 2.0 index (1-based) -> FMI 3.0 value reference of its variable.
        let vr3_of_index = |i: u32| v3[owner[&s2[i as usize - 1].vr]].vr;
        for (e2, e3) in
            [("Outputs", "Output"), ("Derivatives", "ContinuousStateDerivative"), ("InitialUnknowns", "InitialUnknown")]
        {
            let ms2 = child(d2.root_element(), "ModelStructure");
            let mut expected: Structure = BTreeMap::new();
            if let Some(list) = elements(ms2).into_iter().find(|e| e.has_tag_name(e2)) {
                for u in elements(list) {
                    let index: u32 = u.attribute("index").unwrap().parse().unwrap();
                    let deps: Option<BTreeSet<u32>> = u
                        .attribute("dependencies")
                        .map(|d| d.split_whitespace().map(|x| vr3_of_index(x.parse().unwrap())).collect());
                    let entry = expected.entry(vr3_of_index(index)).or_insert_with(|| Some(BTreeSet::new()));
                    match (entry.as_mut(), deps) {
                        (Some(set), Some(deps)) => set.extend(deps),
                        _ => *entry = None,
                    }
                }
            }
            assert_eq!(structure(&d3, e3, "valueReference"), expected, "{id}: {e3}");
        }
        // Every FMI 3.0 output is listed (and nothing else).
        let outputs: BTreeSet<u32> = v3.iter().filter(|v| v.causality == "output").map(|v| v.vr).collect();
        assert_eq!(structure(&d3, "Output", "valueReference").keys().copied().collect::<BTreeSet<_>>(), outputs);
        // derivative: the value reference of the state array whose elements the FMI 2.0
        // edition names one by one.
        for v in v3.iter().filter(|v| v.derivative.is_some()) {
            let state = &v3[owner[&v.derivative.unwrap()]];
            assert_eq!(state.vr, v.derivative.unwrap(), "{id}: {} names the start of its state", v.name);
            assert_eq!(state.size, v.size, "{id}: {}", v.name);
            for k in 0..v.size.unwrap_or(1) as u32 {
                let d2 = s2.iter().find(|s| s.vr == v.vr + k).unwrap();
                let st2 = &s2[d2.derivative.unwrap() - 1];
                assert_eq!(st2.vr, state.vr + k, "{id}: element {k} of {}", v.name);
            }
        }
    }
}

/// A terminal as `terminalsAndIcons.xml` states it: kind and members (member name ->
/// variable name).
type Terminals = BTreeMap<String, (String, String, BTreeMap<String, String>)>;

fn terminals(xml: &str) -> Terminals {
    let doc = Document::parse(xml).unwrap();
    let root = doc.root_element();
    assert!(root.has_tag_name("fmiTerminalsAndIcons"));
    assert_eq!(root.attribute("fmiVersion"), Some("3.0"));
    let mut out = Terminals::new();
    for t in elements(child(root, "Terminals")) {
        assert!(t.has_tag_name("Terminal"));
        let mut members = BTreeMap::new();
        for m in elements(t) {
            assert!(m.has_tag_name("TerminalMemberVariable"));
            assert_eq!(m.attribute("variableKind"), Some("signal"));
            let old = members
                .insert(m.attribute("memberName").unwrap().to_owned(), m.attribute("variableName").unwrap().to_owned());
            assert!(old.is_none(), "member names are unique in a bus terminal");
        }
        let name = t.attribute("name").unwrap().to_owned();
        let v =
            (t.attribute("terminalKind").unwrap().to_owned(), t.attribute("matchingRule").unwrap().to_owned(), members);
        assert!(out.insert(name, v).is_none(), "terminal names are unique");
    }
    out
}

#[test]
fn terminals_name_fmi3_variables_and_connect_plant_and_controller() {
    let specs = fmu_specs();
    let of = |id: &str| specs.iter().find(|s| s.model_identifier == id).unwrap();
    let (plant, controller) = (of("AuvCmgPlant"), of("FtcesoSmcController"));
    let load = |s: &FmuSpec| {
        let f = fmi3(s);
        let t = terminals(&(f.terminals_and_icons)().expect("terminals"));
        let text = (f.model_description)();
        let v3: BTreeMap<String, Var3> =
            vars3(&Document::parse(&text).unwrap()).into_iter().map(|v| (v.name.clone(), v)).collect();
        for (name, (_, rule, members)) in &t {
            assert_eq!(rule, "bus", "{name}");
            for var in members.values() {
                assert!(v3.contains_key(var), "{}: terminal {name}: {var} is no FMI 3.0 variable", s.model_identifier);
            }
        }
        (t, v3)
    };
    let (tp, vp) = load(plant);
    let (tc, vc) = load(controller);
    // The wiring of the closed loop (ARCHITECTURE.md): the plant's measured states to the
    // controller, its command back.
    assert_eq!(tp.keys().collect::<Vec<_>>(), ["command", "measurement"]);
    assert_eq!(tp.keys().collect::<Vec<_>>(), tc.keys().collect::<Vec<_>>());
    let mut connected = 0;
    for (name, (kind, _, members)) in &tp {
        let (kind_c, _, members_c) = &tc[name];
        assert_eq!(kind, kind_c, "terminal {name}: the same kind on both ends");
        assert_eq!(members.keys().collect::<Vec<_>>(), members_c.keys().collect::<Vec<_>>(), "terminal {name}");
        for (member, var) in members {
            let (p, c) = (&vp[var], &vc[&members_c[member]]);
            let pair = (p.causality.as_str(), c.causality.as_str());
            assert!(matches!(pair, ("output", "input") | ("input", "output")), "{name}.{member}: {pair:?}");
            assert_eq!((p.size, &p.unit, &p.ty), (c.size, &c.unit, &c.ty), "{name}.{member}: connectable");
            connected += p.size.unwrap_or(1);
        }
    }
    // q, nu1, nu2, delta one way, delta_dot_cmd the other: the 18 scalars of one exchange.
    assert_eq!(connected, 4 + 3 + 3 + 4 + 4);
    assert_eq!(
        tp["measurement"].2.values().map(|v| vp[v].causality.as_str()).collect::<BTreeSet<_>>(),
        ["output"].into()
    );
    assert_eq!(tp["command"].2.values().map(|v| vp[v].causality.as_str()).collect::<BTreeSet<_>>(), ["input"].into());
}

const FAKE_LIB: &[u8] = b"\x7fELF not really a library";

#[test]
fn fmi3_archive_entries_and_page() {
    for spec in fmu_specs() {
        let id = spec.model_identifier;
        let f = fmi3(&spec);
        let binaries = [("x86_64-linux", "so", FAKE_LIB.to_vec()), ("x86_64-windows", "dll", b"MZ".to_vec())];
        let entries =
            archive::fmu3_entries_for(&spec, &f, &binaries, &["x86_64-linux", "x86_64-windows"], &Extras::default())
                .unwrap();
        let zip = archive::zip_deterministic(entries.clone()).unwrap();
        assert_eq!(zip, archive::zip_deterministic(entries.clone()).unwrap(), "deterministic");
        let by_name: BTreeMap<&str, &Entry> = entries.iter().map(|e| (e.name.as_str(), e)).collect();
        let lib = format!("binaries/x86_64-linux/{id}.so");
        let dll = format!("binaries/x86_64-windows/{id}.dll");
        assert_eq!(
            by_name.keys().copied().collect::<Vec<_>>(),
            [
                lib.as_str(),
                dll.as_str(),
                "documentation/index.html",
                "modelDescription.xml",
                "terminalsAndIcons/terminalsAndIcons.xml"
            ]
        );
        assert_eq!(by_name[lib.as_str()].data, FAKE_LIB);
        assert!(by_name[lib.as_str()].executable);
        assert_eq!(by_name["modelDescription.xml"].data, (f.model_description)().into_bytes());
        let html = String::from_utf8(by_name["documentation/index.html"].data.clone()).unwrap();
        assert!(html.contains("FMI 3.0"), "{id}");
        assert!(!html.contains("FMI 2.0 Co-Simulation FMU"), "{id}");
        assert!(html.contains(&(f.instantiation_token)()), "{id}: the token");
        assert!(!html.contains(&(spec.guid)()), "{id}: not the FMI 2.0 GUID");
        assert!(html.contains("<code>x86_64-linux</code>"), "{id}: the FMI 3.0 folders");
        assert!(html.contains("<section id=\"arrays\">") && html.contains("<section id=\"terminals\">"), "{id}");
        assert!(html.contains("<td class=\"name\">delta_dot_cmd</td>"), "{id}: an array row");
        assert!(html.contains("<td class=\"name\">time</td>"), "{id}");
        assert!(!html.contains("http://") && !html.contains("https://"), "self-contained");
        assert_eq!(html, docs::index_html3_with(&spec, &f, &["x86_64-linux", "x86_64-windows"], &Extras::default()));
    }
}

/// The packaged archives, when `cargo run -p packaging` has written them: the FMI 3.0
/// archive holds the same library bytes as the FMI 2.0 one, under the FMI 3.0 folder.
#[test]
fn packaged_fmi3_archives_hold_the_fmi2_libraries() {
    use std::io::Read;
    let ws = packaging::Workspace::locate().unwrap();
    for spec in fmu_specs() {
        let id = spec.model_identifier;
        let (p2, p3) = (ws.fmu_dir().join(format!("{id}.fmu")), packaging::fmu3_path(&ws, id));
        let (Ok(a2), Ok(a3)) = (std::fs::read(&p2), std::fs::read(&p3)) else {
            eprintln!("{id}: no packaged archives; run cargo run --release -p packaging");
            continue;
        };
        let files = |bytes: &[u8]| {
            let mut z = zip::ZipArchive::new(std::io::Cursor::new(bytes.to_vec())).unwrap();
            (0..z.len())
                .map(|i| {
                    let mut f = z.by_index(i).unwrap();
                    let mut data = Vec::new();
                    f.read_to_end(&mut data).unwrap();
                    (f.name().unwrap().to_string(), data)
                })
                .collect::<BTreeMap<String, Vec<u8>>>()
        };
        let (f2, f3) = (files(&a2), files(&a3));
        let libs2: BTreeMap<&str, &Vec<u8>> = f2
            .iter()
            .filter_map(|(n, d)| n.strip_prefix("binaries/").and_then(|r| r.split_once('/')).map(|(p, _)| (p, d)))
            .collect();
        let mut checked = 0;
        for (name, data) in &f3 {
            let Some((folder, file)) = name.strip_prefix("binaries/").and_then(|r| r.split_once('/')) else { continue };
            let folder2 = packaging::platforms::ALL.iter().find(|p| p.fmi3_folders.contains(&folder)).map(|p| p.name);
            let folder2 = folder2.unwrap_or_else(|| panic!("{id}: {folder} is no FMI 3.0 folder of platforms::ALL"));
            assert_eq!(Some(data), libs2.get(folder2).copied(), "{id}: {name} is the library of {folder2}");
            assert!(file.starts_with(&format!("{id}.")), "{name}");
            checked += 1;
        }
        assert!(checked > 0, "{id}: the FMI 3.0 archive holds a library");
        let md = String::from_utf8(f3["modelDescription.xml"].clone()).unwrap();
        if md != (fmi3(&spec).model_description)() {
            eprintln!("{id}: {} is older than the sources; repackage", p3.display());
        }
        for (name, data) in f2.iter().filter(|(n, _)| n.starts_with(packaging::reference::LS_REF_DIR)) {
            assert_eq!(f3.get(name), Some(data), "{id}: {name}: the same reference files");
        }
    }
}
