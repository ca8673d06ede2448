//! The packaged FMI 3.0 editions (`target/fmu/fmi3/<ModelIdentifier>.fmu`) imported through
//! the `fmi` crate's FMI 3.0 import (`fmi::fmi3`), as [`crate::sim`] imports the FMI 2.0
//! editions: variables by name, their elements under the FMI 2.0 names (`q[1]` is element 1
//! of the array `q`), start values, Co-Simulation instances.
//!
//! fmi 0.8 cannot read these model descriptions as they are: its schema crate (fmi-schema
//! 0.8.0, the newest) parses `<Float64>` variables strictly and its `FmiFloat64` has no
//! `unit`, `displayUnit` and `nominal` fields (its `Float64Type` has them), attributes FMI 3.0
//! allows on a variable (`fmi3RealVariableAttributes`, `fmi3Float64Attributes`), so
//! `fmi::import::from_path` fails with `UnknownField { name: "FmiFloat64", field: "unit" }`.
//! [`Fmu3::from_path`] then gives the crate the description without those three attributes
//! on `<Float64>` elements (nothing of them reaches a Co-Simulation master: they are display
//! and scaling hints) through its own entry point, `FmiImport::new` on the extracted archive,
//! and records the refusal in [`Fmu3::refused`], so that a test can pin it and the workaround
//! goes once the crate or the archives change. Everything after the description (loading
//! the library, instantiation, every call) is the crate's.

use std::io::Read;
use std::path::Path;

use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::instance::InstanceCS;
use fmi::fmi3::{Fmi3Model, schema};
use fmi::schema::fmi3::{AbstractVariableTrait, ArrayableVariableTrait, InitializableVariableTrait, Variable};
use fmi::schema::traits::FmiModelDescription;
use fmi::traits::FmiImport;

/// The attributes of a `<Float64>` variable fmi-schema 0.8.0 refuses (module doc).
pub const REFUSED_FLOAT64_ATTRIBUTES: [&str; 3] = ["unit", "displayUnit", "nominal"];

/// One variable of an FMI 3.0 model description, as the masters need it.
#[derive(Clone, Debug, PartialEq)]
pub struct Var3 {
    pub name: String,
    pub vr: u32,
    /// `Float64` or `Boolean` (the only types of these FMUs), or another type's tag.
    pub kind: &'static str,
    pub causality: schema::Causality,
    /// Number of values: 1 for a scalar, the product of the dimensions for an array.
    pub len: usize,
    /// Whether it is an array (`<Dimension>` given), whose elements are `name[k]`.
    pub array: bool,
    /// Start values of a `Float64` (one per element), empty for other types or none given.
    pub start: Vec<f64>,
}

impl Var3 {
    /// The names of its values: its own for a scalar, `name[1]`..`name[len]` for an array.
    pub fn element_names(&self) -> Vec<String> {
        if self.array {
            (1..=self.len).map(|k| format!("{}[{k}]", self.name)).collect()
        } else {
            vec![self.name.clone()]
        }
    }
}

/// How to read or write a list of element names with one call: the variables' value
/// references (each once, in the order of first mention), their number of values, and the
/// position of each name's value among them (`None` when the names are all of those values
/// in order).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Access {
    pub vrs: Vec<u32>,
    pub n_values: usize,
    pub picks: Option<Vec<usize>>,
}

/// A packaged FMI 3.0 FMU, extracted, with its model description.
pub struct Fmu3 {
    pub import: Fmi3Import,
    pub vars: Vec<Var3>,
    /// The error of fmi-schema on the model description as it is in the archive, when it
    /// refused it and was given it without [`REFUSED_FLOAT64_ATTRIBUTES`] (module doc).
    pub refused: Option<String>,
}

impl Fmu3 {
    /// The FMI 3.0 edition of `model_identifier` in `target/fmu/fmi3/` (panics with how to
    /// make it when it is missing).
    pub fn packaged(model_identifier: &str) -> Fmu3 {
        Fmu3::from_path(&crate::paths::require_fmu3(model_identifier)).unwrap_or_else(|e| panic!("{e}"))
    }

    /// Imports an FMI 3.0 archive through the `fmi` crate (module doc).
    pub fn from_path(path: &Path) -> Result<Fmu3, String> {
        let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut archive = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut xml = String::new();
        archive
            .by_name("modelDescription.xml")
            .map_err(|e| format!("{}: {e}", path.display()))?
            .read_to_string(&mut xml)
            .map_err(|e| format!("{}: modelDescription.xml: {e}", path.display()))?;
        let (xml, refused) = match schema::Fmi3ModelDescription::deserialize(&xml) {
            Ok(_) => (xml, None),
            Err(e) => {
                let stripped = without_float64_attributes(&xml, &REFUSED_FLOAT64_ATTRIBUTES);
                schema::Fmi3ModelDescription::deserialize(&stripped)
                    .map_err(|e2| format!("{}: fmi-schema refuses the model description: {e:?}; without {REFUSED_FLOAT64_ATTRIBUTES:?} on Float64 still: {e2:?}", path.display()))?;
                (stripped, Some(format!("{e:?}")))
            }
        };
        let dir = tempfile::Builder::new().prefix("fmi3-").tempdir().map_err(|e| format!("temporary folder: {e}"))?;
        archive.extract(dir.path()).map_err(|e| format!("{}: extract: {e}", path.display()))?;
        let import = Fmi3Import::new(dir, &xml).map_err(|e| format!("{}: {e}", path.display()))?;
        let vars = import.model_description().model_variables.variables.iter().map(var3).collect();
        Ok(Fmu3 { import, vars, refused })
    }

    /// The variable called `name`.
    pub fn var(&self, name: &str) -> Result<&Var3, String> {
        self.vars.iter().find(|v| v.name == name).ok_or_else(|| format!("no FMI 3.0 variable {name}"))
    }

    /// The variable that holds the element `name` (`q[2]` or `J0`) and the element's
    /// position in its values.
    pub fn element(&self, name: &str) -> Result<(&Var3, usize), String> {
        if let Ok(v) = self.var(name)
            && !v.array
        {
            return Ok((v, 0));
        }
        let (base, k) = name
            .strip_suffix(']')
            .and_then(|s| s.rsplit_once('['))
            .and_then(|(b, k)| k.parse::<usize>().ok().map(|k| (b, k)))
            .ok_or_else(|| format!("no FMI 3.0 variable or element {name}"))?;
        let v = self.var(base)?;
        if !v.array || k == 0 || k > v.len {
            return Err(format!("{name}: {base} has no element {k}"));
        }
        Ok((v, k - 1))
    }

    /// The one call that reads the elements `names` ([`Access`]).
    pub fn access(&self, names: &[String]) -> Result<Access, String> {
        let mut order: Vec<&Var3> = Vec::new();
        let mut at = Vec::with_capacity(names.len());
        for n in names {
            let (v, k) = self.element(n)?;
            if !order.iter().any(|o| o.vr == v.vr) {
                order.push(v);
            }
            at.push((v.vr, k));
        }
        let mut offsets = Vec::with_capacity(order.len());
        let mut n_values = 0;
        for v in &order {
            offsets.push((v.vr, n_values));
            n_values += v.len;
        }
        let picks: Vec<usize> =
            at.iter().map(|(vr, k)| offsets.iter().find(|(o, _)| o == vr).map_or(0, |(_, off)| off + k)).collect();
        let whole = picks.iter().copied().eq(0..n_values);
        Ok(Access { vrs: order.iter().map(|v| v.vr).collect(), n_values, picks: (!whole).then_some(picks) })
    }

    /// Start values by element name as whole `Float64` variables, for one `fmi3SetFloat64`:
    /// every variable named by an element once, in the order of first mention, all its
    /// values, the given elements over its start values (FMI 3.0 sets an array whole).
    pub fn full_arrays(&self, values: &[(String, f64)]) -> Result<(Vec<u32>, Vec<f64>), String> {
        let mut order: Vec<(u32, Vec<f64>)> = Vec::new();
        for (name, x) in values {
            let (v, k) = self.element(name)?;
            if v.kind != "Float64" {
                return Err(format!("{name}: a {}, not a Float64", v.kind));
            }
            if !order.iter().any(|(vr, _)| *vr == v.vr) {
                if v.start.len() != v.len {
                    return Err(format!("{}: {} start values for {} elements", v.name, v.start.len(), v.len));
                }
                order.push((v.vr, v.start.clone()));
            }
            if let Some((_, vals)) = order.iter_mut().find(|(vr, _)| *vr == v.vr) {
                vals[k] = *x;
            }
        }
        Ok((order.iter().map(|(vr, _)| *vr).collect(), order.into_iter().flat_map(|(_, v)| v).collect()))
    }

    /// A Co-Simulation instance (logging off, no event mode, no early return).
    pub fn instantiate(&self, name: &str) -> Result<InstanceCS, String> {
        self.import
            .instantiate_cs(name, false, false, false, false, &[])
            .map_err(|e| format!("instantiate {name}: {e}"))
    }
}

fn var3(v: &Variable) -> Var3 {
    fn base(v: &dyn ArrayableVariableTrait, kind: &'static str, start: Vec<f64>) -> Var3 {
        let dims = v.dimensions();
        let len = dims.iter().map(|d| d.as_fixed().unwrap_or(0) as usize).product::<usize>();
        Var3 {
            name: v.name().to_owned(),
            vr: v.value_reference(),
            kind,
            causality: v.causality(),
            len: if dims.is_empty() { 1 } else { len },
            array: !dims.is_empty(),
            start,
        }
    }
    match v {
        Variable::Float64(f) => base(f, "Float64", f.start().map(<[f64]>::to_vec).unwrap_or_default()),
        Variable::Boolean(b) => base(b, "Boolean", Vec::new()),
        Variable::Float32(x) => base(x, "Float32", Vec::new()),
        Variable::Int8(x) => base(x, "Int8", Vec::new()),
        Variable::UInt8(x) => base(x, "UInt8", Vec::new()),
        Variable::Int16(x) => base(x, "Int16", Vec::new()),
        Variable::UInt16(x) => base(x, "UInt16", Vec::new()),
        Variable::Int32(x) => base(x, "Int32", Vec::new()),
        Variable::UInt32(x) => base(x, "UInt32", Vec::new()),
        Variable::Int64(x) => base(x, "Int64", Vec::new()),
        Variable::UInt64(x) => base(x, "UInt64", Vec::new()),
        Variable::String(x) => base(x, "String", Vec::new()),
        Variable::Binary(x) => base(x, "Binary", Vec::new()),
        Variable::Clock(x) => Var3 {
            name: x.name().to_owned(),
            vr: x.value_reference(),
            kind: "Clock",
            causality: x.causality(),
            len: 1,
            array: false,
            start: Vec::new(),
        },
    }
}

/// `xml` with the attributes `names` removed from every `<Float64 ...>` start tag (quotes
/// respected: a `>` inside a value does not end the tag).
pub fn without_float64_attributes(xml: &str, names: &[&str]) -> String {
    let mut out = String::with_capacity(xml.len());
    let mut rest = xml;
    while let Some(start) = rest.find("<Float64 ") {
        out.push_str(&rest[..start]);
        let tag = &rest[start..];
        let mut in_quote = false;
        let end = tag
            .char_indices()
            .find(|&(_, c)| {
                if c == '"' {
                    in_quote = !in_quote;
                }
                c == '>' && !in_quote
            })
            .map_or(tag.len(), |(i, _)| i + 1);
        out.push_str(&strip_attributes(&tag[..end], names));
        rest = &tag[end..];
    }
    out.push_str(rest);
    out
}

/// One start tag without the attributes `names` (`name="value"`, double quotes as written
/// by every emitter of these files).
fn strip_attributes(tag: &str, names: &[&str]) -> String {
    let mut out = String::with_capacity(tag.len());
    let mut rest = tag;
    while let Some(eq) = rest.find("=\"") {
        let name_start = rest[..eq].rfind(char::is_whitespace).map_or(0, |i| i + 1);
        let Some(close) = rest[eq + 2..].find('"') else { break };
        let end = eq + 2 + close + 1;
        if names.contains(&&rest[name_start..eq]) {
            out.push_str(rest[..name_start].trim_end());
        } else {
            out.push_str(&rest[..end]);
        }
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::without_float64_attributes;

    #[test]
    fn strips_only_the_named_attributes_of_float64_tags() {
        let xml = r#"<a unit="m"><Float64 name="x" valueReference="1" description="a > b" unit="m" displayUnit="cm" nominal="2.0" start="1 2">
      <Dimension start="2"/>
    </Float64><Float64 name="y" unit="s"/><Boolean name="b" unit="keep"/></a>"#;
        let got = without_float64_attributes(xml, &["unit", "displayUnit", "nominal"]);
        assert_eq!(
            got,
            r#"<a unit="m"><Float64 name="x" valueReference="1" description="a > b" start="1 2">
      <Dimension start="2"/>
    </Float64><Float64 name="y"/><Boolean name="b" unit="keep"/></a>"#
        );
    }
}
