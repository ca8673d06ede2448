//! The closed-loop system of the two FMUs, per case ([`super::cases`]), as files for the
//! masters: the case JSON, parameter files, an SSP 1.0 archive and an
//! `OspSystemStructure.xml`. See `docs/SYSTEMS.md` for what each master does with them.
//!
//! Layout under `target/fmu/` (all written by [`write_systems`]):
//!
//! ```text
//! cases/<Case>.json                         {"name", "description", "stop_time", "step_size", "plant", "controller"}
//! parameters/<ModelIdentifier>_<Set>.ssv    ssv:ParameterSet with bare variable names
//! parameters/<ModelIdentifier>_<Set>.json   {name: value}
//! <Case>.ssp                                SystemStructure.ssd + resources/
//! <Case>/OspSystemStructure.xml             simulators' source="../<ModelIdentifier>.fmu",
//!                                           VariableGroupConnections of the OSP groups
//! <modelName>_OspModelDescription.xml       OSP-IS typed variable groups (super::osp)
//! ```
//!
//! The SSP archive holds `resources/<ModelIdentifier>.fmu`, the component parameter sets
//! `resources/<ModelIdentifier>_<Case>.ssv` bound with `ssd:ParameterBinding source=...`
//! (applied by libcosim and OMSimulator), and `resources/<Case>.ssv`, the same values as
//! one system-level set with hierarchical names (`plant.c_sig[1]`), not bound in the SSD,
//! for fmpy, which applies no binding but takes `parameter_set=read_ssv(...)`.

use super::cases::{self, CASES, CaseSpec, Override, PLANT_PRESETS, ParameterSet, START_TIME};
use super::osp;
use super::params::{self, Entry, NS_SSC, NS_SSV, json_num, json_str, json_values};
use crate::Workspace;
use crate::atomic::write_atomically;
use crate::spec::FmuSpec;
use crate::xmlw::XmlWriter;
use crate::zipfile::{self, Entry as ZipEntry};
use fmu_runtime::xml::{GENERATION_DATE, GENERATION_TOOL, format_real};
use fmu_runtime::{Causality, Model, VarType, Variable};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Component (SSP) and simulator (OSP) name of the plant.
pub const PLANT: &str = "plant";
/// Component (SSP) and simulator (OSP) name of the controller.
pub const CONTROLLER: &str = "controller";

/// Plant outputs wired to the controller inputs of the same names (docs/MODEL.md §3.1):
/// `(group, n)` stands for `group[1]..group[n]`.
pub const PLANT_TO_CONTROLLER: &[(&str, usize)] = &[("q", 4), ("nu1", 3), ("nu2", 3), ("delta", 4)];
/// Controller outputs wired to the plant inputs of the same names (docs/MODEL.md §3.1).
pub const CONTROLLER_TO_PLANT: &[(&str, usize)] = &[("delta_dot_cmd", 4)];

/// Namespace of `ssd:` (SSP 1.0 SystemStructureDescription).
pub const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
/// Namespace of the OSP annotations read by libcosim.
pub const NS_OSP_SSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";
/// Namespace of OMSimulator's annotations.
pub const NS_OMS: &str = "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd";
/// Namespace of `OspSystemStructure.xml`.
pub const NS_OSP_SYSTEM: &str = "http://opensimulationplatform.com/MSMI/OSPSystemStructure";

/// One connection: output `start_connector` of `start_element` to input `end_connector`
/// of `end_element`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Connection {
    pub start_element: &'static str,
    pub start_connector: String,
    pub end_element: &'static str,
    pub end_connector: String,
}

/// The connections of docs/MODEL.md §3.1, plant to controller first.
pub fn connections() -> Vec<Connection> {
    let wire = |from: &'static str, to: &'static str, groups: &[(&str, usize)]| {
        groups
            .iter()
            .flat_map(|&(g, n)| (1..=n).map(move |i| format!("{g}[{i}]")))
            .map(|name| Connection {
                start_element: from,
                start_connector: name.clone(),
                end_element: to,
                end_connector: name,
            })
            .collect::<Vec<_>>()
    };
    let mut all = wire(PLANT, CONTROLLER, PLANT_TO_CONTROLLER);
    all.extend(wire(CONTROLLER, PLANT, CONTROLLER_TO_PLANT));
    all
}

/// One FMU of the system with the parameter values the case sets on it.
#[derive(Clone, Debug)]
pub struct Component {
    /// `plant` or `controller`.
    pub name: &'static str,
    pub fmu: FmuSpec,
    /// The case's values that differ from the FMU's start values.
    pub overrides: Vec<Override>,
}

impl Component {
    /// `resources/<ModelIdentifier>.fmu` in the SSP.
    pub fn ssp_source(&self) -> String {
        format!("resources/{}.fmu", self.fmu.model_identifier)
    }

    fn variable(&self, name: &str) -> Option<&'static Variable> {
        (self.fmu.variables)().iter().find(|v| v.name == name)
    }
}

/// The name of the parameter set (and file stem) of `model_identifier` for `set`:
/// `AuvCmgPlant_Case2`, `AuvCmgPlant_PresetB`.
pub fn parameter_set_name(model_identifier: &str, set: &str) -> String {
    format!("{model_identifier}_{set}")
}

/// The closed loop of one case.
#[derive(Clone, Debug)]
pub struct System {
    pub case: &'static CaseSpec,
    /// `[plant, controller]`.
    pub components: [Component; 2],
}

fn find_spec(specs: &[FmuSpec], model_identifier: &str) -> Result<FmuSpec, String> {
    specs
        .iter()
        .find(|s| s.model_identifier == model_identifier)
        .copied()
        .ok_or_else(|| format!("no FmuSpec for {model_identifier} in fmu_specs()"))
}

fn component(name: &'static str, fmu: FmuSpec, set: ParameterSet, case: &str) -> Result<Component, String> {
    let overrides = cases::overrides(set, (fmu.variables)()).map_err(|e| format!("{case}, {name}: {e}"))?;
    Ok(Component { name, fmu, overrides })
}

impl System {
    /// The system of `case` from the FMUs in `specs` (checks the parameter sets and the
    /// connections against the variable tables).
    pub fn of(case: &'static CaseSpec, specs: &[FmuSpec]) -> Result<Self, String> {
        case.steps()?;
        let plant = find_spec(specs, auv_cmg_plant::Plant::INFO.model_identifier)?;
        let controller = find_spec(specs, ftceso_smc_controller::Controller::INFO.model_identifier)?;
        let system = System {
            case,
            components: [
                component(PLANT, plant, case.plant, case.name)?,
                component(CONTROLLER, controller, case.controller, case.name)?,
            ],
        };
        system.check_connections()?;
        Ok(system)
    }

    /// The component called `name`.
    pub fn component(&self, name: &str) -> Option<&Component> {
        self.components.iter().find(|c| c.name == name)
    }

    /// Every connection joins a Real output to a Real input of the same unit (the masters
    /// convert no units).
    fn check_connections(&self) -> Result<(), String> {
        for c in connections() {
            let end = |element: &str, connector: &str, causality: Causality| {
                let comp = self.component(element).ok_or_else(|| format!("no component {element}"))?;
                let v = comp
                    .variable(connector)
                    .ok_or_else(|| format!("{} has no variable {connector}", comp.fmu.model_identifier))?;
                if v.causality != causality || v.ty != VarType::Real {
                    return Err(format!(
                        "{}.{connector} is a {} {}, not a Real {}",
                        element,
                        v.causality.as_str(),
                        v.ty.element(),
                        causality.as_str()
                    ));
                }
                Ok(v)
            };
            let a = end(c.start_element, &c.start_connector, Causality::Output)?;
            let b = end(c.end_element, &c.end_connector, Causality::Input)?;
            if a.unit != b.unit {
                return Err(format!(
                    "{}.{} ({:?}) -> {}.{} ({:?}): units differ",
                    c.start_element, c.start_connector, a.unit, c.end_element, c.end_connector, b.unit
                ));
            }
        }
        Ok(())
    }

    /// The connectors of `comp` that the connections use, in the order of its variable
    /// table: `(variable, kind)`.
    pub fn connectors(&self, comp: &Component) -> Vec<(&'static Variable, &'static str)> {
        let conns = connections();
        (comp.fmu.variables)()
            .iter()
            .filter_map(|v| {
                let out = conns.iter().any(|c| c.start_element == comp.name && c.start_connector == v.name);
                let inp = conns.iter().any(|c| c.end_element == comp.name && c.end_connector == v.name);
                match (out, inp) {
                    (true, _) => Some((v, "output")),
                    (false, true) => Some((v, "input")),
                    _ => None,
                }
            })
            .collect()
    }

    /// The name of the component parameter set of `comp` in this case (`AuvCmgPlant_Case2`),
    /// `None` when the case sets nothing on it.
    pub fn component_set_name(&self, comp: &Component) -> Option<String> {
        (!comp.overrides.is_empty()).then(|| parameter_set_name(comp.fmu.model_identifier, self.case.name))
    }

    /// `resources/<ModelIdentifier>_<Case>.ssv` of `comp`, if the case sets anything on it.
    pub fn component_ssv_resource(&self, comp: &Component) -> Option<String> {
        self.component_set_name(comp).map(|n| format!("resources/{n}.ssv"))
    }

    /// `resources/<Case>.ssv`: all values of the case as one system-level parameter set
    /// with hierarchical names, the `parameter_set` for fmpy's `simulate_ssp`.
    pub fn system_ssv_resource(&self) -> String {
        format!("resources/{}.ssv", self.case.name)
    }

    /// The component parameter set of `comp` as an `.ssv` (bare names).
    pub fn component_ssv(&self, comp: &Component) -> Result<Option<String>, String> {
        let Some(name) = self.component_set_name(comp) else { return Ok(None) };
        let description = format!("{} parameters of {} ({})", self.case.name, comp.fmu.model_identifier, comp.name);
        params::ssv(&name, &description, &Entry::bare(&comp.overrides), &[comp.fmu.units]).map(Some)
    }

    /// [`System::system_ssv_resource`]'s content.
    pub fn system_ssv(&self) -> Result<String, String> {
        let entries: Vec<Entry> = self.components.iter().flat_map(|c| Entry::prefixed(c.name, &c.overrides)).collect();
        let description = format!(
            "{}: the values of all components under hierarchical names, for fmpy: \
             simulate_ssp(ssp, parameter_set=read_ssv(ssp, resource='{}'))",
            self.case.name,
            self.system_ssv_resource()
        );
        params::ssv(self.case.name, &description, &entries, &self.unit_tables())
    }

    /// `cases/<Case>.json`: name, description, run length, step and the values per
    /// component (only those that differ from the start values).
    pub fn case_json(&self) -> Result<String, String> {
        let comp = |name| self.component(name).map(|c| Entry::bare(&c.overrides)).unwrap_or_default();
        Ok(format!(
            "{{\n  \"name\": {},\n  \"description\": {},\n  \"stop_time\": {},\n  \"step_size\": {},\n  \
             \"plant\": {},\n  \"controller\": {}\n}}\n",
            json_str(self.case.name),
            json_str(self.case.description),
            json_num(self.case.stop_time)?,
            json_num(self.case.step_size)?,
            json_values(&comp(PLANT), 1)?,
            json_values(&comp(CONTROLLER), 1)?,
        ))
    }

    /// The units of all connectors, each once, in order of first use.
    /// The unit tables of the components' FMUs, plant first.
    fn unit_tables(&self) -> [&'static [fmu_runtime::UnitDef]; 2] {
        [self.components[0].fmu.units, self.components[1].fmu.units]
    }

    fn connector_units(&self) -> Vec<&'static str> {
        let mut units: Vec<&'static str> = Vec::new();
        for comp in &self.components {
            for (v, _) in self.connectors(comp) {
                if let Some(u) = v.unit
                    && !units.contains(&u)
                {
                    units.push(u);
                }
            }
        }
        units
    }

    /// `SystemStructure.ssd` (SSP 1.0), element order per `SystemStructureDescription.xsd`:
    /// System (Elements, Connections, Annotations), Units, DefaultExperiment.
    pub fn ssd(&self) -> Result<String, String> {
        let case = self.case;
        let start = format_real(START_TIME);
        let stop = format_real(case.stop_time);
        let step = format_real(case.step_size);
        let mut w = XmlWriter::new();
        w.open(
            "ssd:SystemStructureDescription",
            &[
                ("xmlns:ssd", NS_SSD),
                ("xmlns:ssc", NS_SSC),
                ("xmlns:ssv", NS_SSV),
                ("xmlns:osp", NS_OSP_SSP),
                ("xmlns:oms", NS_OMS),
                ("version", "1.0"),
                ("name", case.name),
                ("description", case.description),
                ("generationTool", GENERATION_TOOL),
                ("generationDateAndTime", GENERATION_DATE),
            ],
        );
        w.comment(&format!(
            "Generated by the packaging crate from packaging/src/systems/cases.rs; see docs/SYSTEMS.md.\n\
             libcosim and OMSimulator apply the ParameterBindings below. fmpy applies none; pass the\n\
             same values as one system-level set:\n  \
             simulate_ssp('{name}.ssp', stop_time={stop}, step_size={step},\n               \
             parameter_set=read_ssv('{name}.ssp', resource='{res}'))",
            name = case.name,
            res = self.system_ssv_resource(),
        ));
        w.open(
            "ssd:System",
            &[("name", "root"), ("description", "AuvCmgPlant in closed loop with FtcesoSmcController")],
        );
        w.open("ssd:Elements", &[]);
        for comp in &self.components {
            let source = comp.ssp_source();
            w.open(
                "ssd:Component",
                &[
                    ("name", comp.name),
                    ("type", "application/x-fmu-sharedlibrary"),
                    ("source", &source),
                    ("implementation", "CoSimulation"),
                ],
            );
            w.open("ssd:Connectors", &[]);
            for (v, kind) in self.connectors(comp) {
                w.open("ssd:Connector", &[("name", v.name), ("kind", kind)]);
                match v.unit {
                    Some(u) => w.empty("ssc:Real", &[("unit", u)]),
                    None => w.empty("ssc:Real", &[]),
                };
                w.close("ssd:Connector");
            }
            w.close("ssd:Connectors");
            if let Some(res) = self.component_ssv_resource(comp) {
                w.open("ssd:ParameterBindings", &[]);
                w.empty("ssd:ParameterBinding", &[("source", &res)]);
                w.close("ssd:ParameterBindings");
            }
            w.close("ssd:Component");
        }
        w.close("ssd:Elements");
        w.open("ssd:Connections", &[]);
        for c in connections() {
            w.empty(
                "ssd:Connection",
                &[
                    ("startElement", c.start_element),
                    ("startConnector", &c.start_connector),
                    ("endElement", c.end_element),
                    ("endConnector", &c.end_connector),
                ],
            );
        }
        w.close("ssd:Connections");
        w.open("ssd:Annotations", &[]);
        w.open("ssc:Annotation", &[("type", "org.openmodelica")]);
        w.open("oms:Annotations", &[]);
        w.open("oms:SimulationInformation", &[]);
        w.empty("oms:FixedStepMaster", &[("description", "oms-ma"), ("stepSize", &step)]);
        w.close("oms:SimulationInformation");
        w.close("oms:Annotations");
        w.close("ssc:Annotation");
        w.close("ssd:Annotations");
        w.close("ssd:System");
        let units = self.connector_units();
        if !units.is_empty() {
            w.open("ssd:Units", &[]);
            params::write_units(&mut w, &self.unit_tables(), &units)?;
            w.close("ssd:Units");
        }
        w.open("ssd:DefaultExperiment", &[("startTime", &start), ("stopTime", &stop)]);
        w.open("ssd:Annotations", &[]);
        w.open("ssc:Annotation", &[("type", "com.opensimulationplatform")]);
        // No attributes on osp:Algorithm: libcosim takes each of its children for an algorithm.
        w.open("osp:Algorithm", &[]);
        w.empty("osp:FixedStepAlgorithm", &[("baseStepSize", &step)]);
        w.close("osp:Algorithm");
        w.close("ssc:Annotation");
        w.close("ssd:Annotations");
        w.close("ssd:DefaultExperiment");
        w.close("ssd:SystemStructureDescription");
        Ok(w.finish())
    }

    /// The files of `<Case>.ssp`; `fmus` maps model identifiers to `.fmu` bytes.
    pub fn ssp_entries(&self, fmus: &BTreeMap<String, Vec<u8>>) -> Result<Vec<ZipEntry>, String> {
        let mut entries = vec![
            ZipEntry::file("SystemStructure.ssd", self.ssd()?),
            ZipEntry::file(self.system_ssv_resource(), self.system_ssv()?),
        ];
        for comp in &self.components {
            let id = comp.fmu.model_identifier;
            let fmu = fmus.get(id).ok_or_else(|| format!("{}: no {id}.fmu to put into the SSP", self.case.name))?;
            entries.push(ZipEntry::file(comp.ssp_source(), fmu.clone()));
            if let (Some(res), Some(ssv)) = (self.component_ssv_resource(comp), self.component_ssv(comp)?) {
                entries.push(ZipEntry::file(res, ssv));
            }
        }
        Ok(entries)
    }

    /// The bytes of `<Case>.ssp` (deterministic, see [`zipfile::zip_deterministic`]).
    pub fn ssp(&self, fmus: &BTreeMap<String, Vec<u8>>) -> Result<Vec<u8>, String> {
        zipfile::zip_deterministic(self.ssp_entries(fmus)?)
    }

    /// `<Case>/OspSystemStructure.xml`; `source` gives each FMU's `source` attribute,
    /// relative to the XML file (here `../<ModelIdentifier>.fmu`).
    pub fn osp_system_structure(&self, source: impl Fn(&FmuSpec) -> String) -> String {
        let case = self.case;
        let mut w = XmlWriter::new();
        w.comment(&format!(
            "{}: generated by the packaging crate from packaging/src/systems/cases.rs; see docs/SYSTEMS.md.\n\
             cosim run reads neither StartTime nor EndTime: pass -b and -e (cosim run . -e {}).",
            case.name,
            format_real(case.stop_time)
        ));
        w.open("OspSystemStructure", &[("xmlns", NS_OSP_SYSTEM), ("version", "0.1")]);
        w.text("StartTime", &format_real(START_TIME));
        w.text("EndTime", &format_real(case.stop_time));
        w.text("BaseStepSize", &format_real(case.step_size));
        w.text("Algorithm", "fixedStep");
        w.open("Simulators", &[]);
        for comp in &self.components {
            let src = source(&comp.fmu);
            if comp.overrides.is_empty() {
                w.empty("Simulator", &[("name", comp.name), ("source", &src)]);
                continue;
            }
            w.open("Simulator", &[("name", comp.name), ("source", &src)]);
            w.open("InitialValues", &[]);
            for o in &comp.overrides {
                w.open("InitialValue", &[("variable", o.name)]);
                w.empty("Real", &[("value", &format_real(o.value))]);
                w.close("InitialValue");
            }
            w.close("InitialValues");
            w.close("Simulator");
        }
        w.close("Simulators");
        w.open("Connections", &[]);
        // The typed groups of the OSP model descriptions beside the FMUs (super::osp), element
        // by element; any connection no group pair covers stays a VariableConnection.
        let (grouped, rest) = self.group_connections();
        for ((from, fg), (to, tg)) in grouped {
            w.open("VariableGroupConnection", &[]);
            w.empty("VariableGroup", &[("simulator", from), ("name", fg)]);
            w.empty("VariableGroup", &[("simulator", to), ("name", tg)]);
            w.close("VariableGroupConnection");
        }
        for c in rest {
            w.open("VariableConnection", &[]);
            w.empty("Variable", &[("simulator", c.start_element), ("name", &c.start_connector)]);
            w.empty("Variable", &[("simulator", c.end_element), ("name", &c.end_connector)]);
            w.close("VariableConnection");
        }
        w.close("Connections");
        w.close("OspSystemStructure");
        w.finish()
    }
}

impl System {
    /// The group connections of [`osp::GROUP_CONNECTIONS`] whose element pairs are all
    /// connections of [`connections`], and the connections they do not cover.
    pub fn group_connections(&self) -> (Vec<(osp::GroupEnd, osp::GroupEnd)>, Vec<Connection>) {
        let mut rest = connections();
        let mut grouped = Vec::new();
        let id = |sim: &str| self.component(sim).map(|c| c.fmu.model_identifier);
        for &((from, fg), (to, tg)) in osp::GROUP_CONNECTIONS {
            let (Some(a), Some(b)) = (id(from).and_then(|m| osp::group(m, fg)), id(to).and_then(|m| osp::group(m, tg)))
            else {
                continue;
            };
            let (va, vb) = (a.variables(), b.variables());
            let pairs: Vec<usize> = va
                .iter()
                .zip(&vb)
                .filter_map(|(x, y)| {
                    rest.iter().position(|c| {
                        c.start_element == from
                            && c.start_connector == *x
                            && c.end_element == to
                            && c.end_connector == *y
                    })
                })
                .collect();
            if va.len() != vb.len() || pairs.len() != va.len() {
                continue;
            }
            let mut idx = pairs;
            idx.sort_unstable();
            for i in idx.into_iter().rev() {
                rest.remove(i);
            }
            grouped.push(((from, fg), (to, tg)));
        }
        (grouped, rest)
    }
}

/// `source` of an FMU in `<Case>/OspSystemStructure.xml`: the archive one directory up,
/// beside the case folders (libcosim resolves it against the XML file's URI).
pub fn osp_source(fmu: &FmuSpec) -> String {
    format!("../{}.fmu", fmu.model_identifier)
}

/// Every system file, as `(path relative to target/fmu, bytes)`, from the FMUs in `specs`
/// whose archives are `fmus` (model identifier to `.fmu` bytes).
pub fn system_files(specs: &[FmuSpec], fmus: &BTreeMap<String, Vec<u8>>) -> Result<Vec<(String, Vec<u8>)>, String> {
    let plant = find_spec(specs, auv_cmg_plant::Plant::INFO.model_identifier)?;
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    let mut parameter_file = |stem: &str, description: &str, overrides: &[Override]| -> Result<(), String> {
        let entries = Entry::bare(overrides);
        files.push((
            format!("parameters/{stem}.ssv"),
            params::ssv(stem, description, &entries, &[plant.units])?.into_bytes(),
        ));
        files.push((format!("parameters/{stem}.json"), params::json(&entries)?.into_bytes()));
        Ok(())
    };
    for (suffix, set) in PLANT_PRESETS {
        let overrides = cases::overrides(set, (plant.variables)()).map_err(|e| format!("preset {suffix}: {e}"))?;
        let stem = parameter_set_name(plant.model_identifier, suffix);
        parameter_file(&stem, &format!("{suffix} parameters of {}", plant.model_identifier), &overrides)?;
    }
    let mut systems = Vec::with_capacity(CASES.len());
    for case in CASES {
        let system = System::of(case, specs)?;
        for comp in &system.components {
            if let Some(stem) = system.component_set_name(comp) {
                let description = format!("{} parameters of {} ({})", case.name, comp.fmu.model_identifier, comp.name);
                parameter_file(&stem, &description, &comp.overrides)?;
            }
        }
        systems.push(system);
    }
    for spec in specs {
        if let Some(xml) = osp::model_description(spec)? {
            files.push((osp::file_name(spec), xml.into_bytes()));
        }
    }
    for system in &systems {
        let name = system.case.name;
        files.push((format!("cases/{name}.json"), system.case_json()?.into_bytes()));
        files.push((format!("{name}.ssp"), system.ssp(fmus)?));
        files.push((format!("{name}/OspSystemStructure.xml"), system.osp_system_structure(osp_source).into_bytes()));
    }
    Ok(files)
}

/// Reads the packaged `.fmu`s of `specs` from `target/fmu/`, writes every
/// [`system_files`] entry there and returns the paths written.
pub fn write_systems(ws: &Workspace, specs: &[FmuSpec]) -> Result<Vec<PathBuf>, String> {
    write_systems_in(&ws.fmu_dir(), specs)
}

/// [`write_systems`] in the folder `dir` (the host-only archives' `target/fmu-host/`).
pub fn write_systems_in(dir: &Path, specs: &[FmuSpec]) -> Result<Vec<PathBuf>, String> {
    let dir = dir.to_path_buf();
    let mut fmus = BTreeMap::new();
    for s in specs {
        let path = dir.join(format!("{}.fmu", s.model_identifier));
        let bytes = std::fs::read(&path).map_err(|e| format!("read {}: {e}", path.display()))?;
        fmus.insert(s.model_identifier.to_owned(), bytes);
    }
    let mut written = Vec::new();
    for (rel, bytes) in system_files(specs, &fmus)? {
        let path = rel.split('/').fold(dir.clone(), |p, c| p.join(c));
        write_atomically(&path, &bytes)?;
        written.push(path);
    }
    Ok(written)
}
