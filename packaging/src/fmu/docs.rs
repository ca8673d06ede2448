//! `documentation/index.html`: a self-contained page generated from the same data as the
//! model description.

use super::reference::{self, Extras};
use crate::spec::{Fmi3Spec, FmuSpec};
pub use crate::xmlw::escape;
use fmu_runtime::xml::{self, GENERATION_DATE, GENERATION_TOOL};
use fmu_runtime::{Causality, Dependencies, LOG_CATEGORIES, VarType, Variable, variables3, xml3};
use std::fmt::Write as _;

/// Marks the start of the model's own documentation fragment ([`FmuSpec::doc_html`]).
pub const FRAGMENT_BEGIN: &str = "<!-- BEGIN model documentation fragment (FmuSpec::doc_html) -->";
/// Marks the end of the model's own documentation fragment.
pub const FRAGMENT_END: &str = "<!-- END model documentation fragment -->";

const STYLE: &str = "\
body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,sans-serif;margin:2em auto;max-width:78em;padding:0 1em;color:#1b1b1b;line-height:1.45}
h1{margin-bottom:.2em}h2{margin-top:1.8em;border-bottom:1px solid #ccc;padding-bottom:.2em}
p.lead{font-size:1.1em;color:#444;margin-top:0}
table{border-collapse:collapse;margin:.6em 0 1.2em;font-size:.92em}
th,td{border:1px solid #d0d0d0;padding:.3em .6em;text-align:left;vertical-align:top}
th{background:#f2f2f2}tbody tr:nth-child(even){background:#fafafa}
td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
code,td.name{font-family:ui-monospace,SFMono-Regular,Menlo,Consolas,monospace;font-size:.95em}
td.name{white-space:nowrap}
table.facts th{width:18em;font-weight:normal;background:#f7f7f7}
footer{margin-top:3em;color:#666;font-size:.85em}
";

fn yes_no(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

/// A value of the variable's type as written in the model description.
fn value(v: &Variable, x: f64) -> String {
    match v.ty {
        VarType::Real => xml::format_real(x),
        VarType::Integer => format!("{}", x as i64),
        VarType::Boolean => (if x != 0.0 { "true" } else { "false" }).to_owned(),
    }
}

fn unit(v: &Variable) -> String {
    match (v.unit, v.display_unit) {
        (Some(u), Some(d)) => format!("{} (display {})", escape(u), escape(d)),
        (Some(u), None) => escape(u),
        _ => String::new(),
    }
}

fn start(v: &Variable) -> String {
    if xml::writes_start(v) {
        escape(&value(v, v.start))
    } else {
        "<i title=\"initial=calculated: computed by the FMU\">calculated</i>".to_owned()
    }
}

fn depends_on(vars: &[Variable], v: &Variable) -> String {
    match (v.causality, xml::output_dependencies(vars, v)) {
        (Causality::Output, Some(d)) if d.is_empty() => "no input (states only)".to_owned(),
        (Causality::Output, Some(_)) => match v.dependencies {
            Dependencies::Knowns(names) => {
                names.iter().map(|n| format!("<code>{}</code>", escape(n))).collect::<Vec<_>>().join(", ")
            }
            _ => String::new(),
        },
        (Causality::Output, None) => "all inputs".to_owned(),
        _ => String::new(),
    }
}

/// A table of variables; `with_dependencies` adds the direct-feedthrough column.
fn variable_table(out: &mut String, vars: &[Variable], rows: &[&Variable], with_dependencies: bool) {
    out.push_str("<table>\n<thead><tr><th>Name</th><th>Causality</th><th>Variability</th>");
    out.push_str("<th>Unit</th><th>Start</th><th>Min</th><th>Max</th><th>Description</th>");
    if with_dependencies {
        out.push_str("<th>Output depends on</th>");
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    for v in rows {
        let opt = |x: Option<f64>| x.map(|x| escape(&value(v, x))).unwrap_or_default();
        let _ = write!(
            out,
            "<tr><td class=\"name\">{}</td><td>{}</td><td>{}</td><td>{}</td>\
             <td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td>",
            escape(v.name),
            v.causality.as_str(),
            v.variability.as_str(),
            unit(v),
            start(v),
            opt(v.min),
            opt(v.max),
            escape(v.description),
        );
        if with_dependencies {
            let _ = write!(out, "<td>{}</td>", depends_on(vars, v));
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</tbody>\n</table>\n");
}

fn fact(out: &mut String, name: &str, value_html: &str) {
    let _ = writeln!(out, "<tr><th>{name}</th><td>{value_html}</td></tr>");
}

/// Inputs held over a step, and what that means for Jacobi-style masters (both editions).
const LIMIT_HELD_INPUTS: &str = "Inputs are held constant over a communication step. The controller's command has direct \
     feedthrough from its measurements, so masters that exchange Jacobi-style (libcosim, FMPy \
     <code>simulate_ssp</code>, an FMUContainer in parallel mode) add one communication step of \
     delay in the loop: their results differ from a Gauss-Seidel master by O(h).";

/// Where the reference result comes from (both editions).
const LIMIT_REFERENCE: &str = "The reference result (FMI-LS-REF, <code>extra/org.fmi-standard.fmi-ls-ref/</code>) is the \
     FMU alone driven by a recorded input, produced on linux64 with the masters below; the \
     results are bit-identical on every platform only as far as the same binary code runs \
     (pure-Rust <code>libm</code>, no fused multiply-add contraction).";

/// Known limits, shown on every page of the FMI 2.0 edition (docs/CROSS-TOOL.md has the
/// measurements).
/// The first entry is for a Co-Simulation-only model; a model with Model Exchange shows
/// [`LIMIT_FIXED_STEPS_ME`] instead.
pub const KNOWN_LIMITS: &[&str] = &[
    "Co-Simulation only (no Model Exchange), fixed internal steps: the tolerance of the \
     default experiment is not used.",
    LIMIT_HELD_INPUTS,
    "FMPy <code>simulate_ssp</code> starts every connector at 0 and applies no \
     <code>ssd:ParameterBinding</code>: pass <code>parameter_set=read_ssv(...)</code>.",
    "libcosim counts time in integer nanoseconds: its communication points are the correctly \
     rounded <code>i h</code> and its steps their differences, which differ from <code>i*h</code> \
     in the last bit; results then differ from a master with floating-point time in the last \
     bits, and the closed loop can amplify that over long runs.",
    "The OSP-IS description (<code>&lt;modelName&gt;_OspModelDescription.xml</code>) is shipped \
     beside the FMU, where libcosim looks for it, not inside it.",
    LIMIT_REFERENCE,
];

/// The first known limit of the FMI 2.0 edition of a model that also declares Model Exchange.
pub const LIMIT_FIXED_STEPS_ME: &str = "Co-Simulation with fixed internal steps: the tolerance of the default experiment \
     is not used there (in Model Exchange the master's integrator sets the steps).";

/// Known limits of the FMI 3.0 edition.
pub const KNOWN_LIMITS_FMI3: &[&str] = &[
    "Co-Simulation without Event Mode, intermediate update or early return \
     (<code>hasEventMode=\"false\"</code>): events stay inside <code>fmi3DoStep</code>; fixed \
     internal steps, so the tolerance of the default experiment is not used there.",
    "Arrays of fixed size (<code>&lt;Dimension start=\"n\"/&gt;</code>), no structural parameters; \
     the dependencies are per array (<code>providesPerElementDependencies=\"false\"</code>).",
    LIMIT_HELD_INPUTS,
    "The system files (SSP, OSP) and the fmi-cross-check layout use the FMI 2.0 edition; \
     libcosim does not load FMI 3.0 FMUs.",
    "<code>terminalsAndIcons.xml</code> declares terminals (matching rule <code>bus</code>) \
     and no icons.",
    LIMIT_REFERENCE,
];

/// Which edition a page describes.
#[derive(Clone, Copy)]
enum Edition<'a> {
    Fmi2,
    Fmi3(&'a Fmi3Spec),
}

/// The page for `spec`, whose archive holds binaries for `platforms`.
pub fn index_html(spec: &FmuSpec, platforms: &[&str]) -> String {
    index_html_with(spec, platforms, &Extras::default())
}

/// The page for `spec` with what packaging found in `reference/` (a plot of the reference
/// result, the masters it was checked with).
pub fn index_html_with(spec: &FmuSpec, platforms: &[&str], extras: &Extras) -> String {
    page(spec, platforms, extras, Edition::Fmi2)
}

/// The page of the FMI 3.0 edition of `spec` (`fmi3`), whose archive holds binaries for
/// the FMI 3.0 platform folders `platforms`: the same page with the FMI 3.0 facts, the
/// arrays and the terminals.
pub fn index_html3_with(spec: &FmuSpec, fmi3: &Fmi3Spec, platforms: &[&str], extras: &Extras) -> String {
    page(spec, platforms, extras, Edition::Fmi3(fmi3))
}

/// "Co-Simulation" or "Co-Simulation and Model Exchange".
fn interfaces(spec: &FmuSpec) -> &'static str {
    if spec.info.model_exchange.is_some() { "Co-Simulation and Model Exchange" } else { "Co-Simulation" }
}

fn page(spec: &FmuSpec, platforms: &[&str], extras: &Extras, edition: Edition) -> String {
    let info = &spec.info;
    let vars = (spec.variables)();
    let id = escape(spec.model_identifier);
    let of = |c: Causality| vars.iter().filter(|v| v.causality == c).collect::<Vec<_>>();
    let (inputs, outputs, parameters, locals) =
        (of(Causality::Input), of(Causality::Output), of(Causality::Parameter), of(Causality::Local));

    let mut out = String::with_capacity(16 * 1024 + 512 * vars.len());
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{id}: {}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n\
         <header>\n<h1>{id}</h1>\n<p class=\"lead\">{}</p>\n",
        match edition {
            Edition::Fmi2 => "FMI 2.0 Co-Simulation FMU".to_owned(),
            Edition::Fmi3(_) => format!("FMI 3.0 FMU ({})", interfaces(spec)),
        },
        escape(info.description)
    );
    if let Edition::Fmi3(_) = edition {
        let _ = writeln!(
            out,
            "<p>The FMI 3.0 edition: the same library and the same variables as the FMI 2.0 edition \
             (<code>{id}.fmu</code> beside the folder <code>fmi3/</code>), generated from the same table; \
             the vectors <code>q[1]</code>..<code>q[4]</code> are the array <code>q</code> here (see \
             <a href=\"#arrays\">Arrays</a>).</p>"
        );
    }
    out.push_str("</header>\n");

    out.push_str("<nav><p>Contents: <a href=\"#summary\">Summary</a> · ");
    out.push_str("<a href=\"#model-description\">Model description</a> · ");
    if !spec.doc_html.is_empty() {
        out.push_str("<a href=\"#model\">Equations and conventions</a> · ");
    }
    out.push_str("<a href=\"#interface\">Interface</a> · <a href=\"#parameters\">Parameters</a> · ");
    if !locals.is_empty() {
        out.push_str("<a href=\"#locals\">Other variables</a> · ");
    }
    if let Edition::Fmi3(f) = edition {
        out.push_str("<a href=\"#arrays\">Arrays</a> · ");
        if !f.terminals.is_empty() {
            out.push_str("<a href=\"#terminals\">Terminals</a> · ");
        }
    }
    out.push_str("<a href=\"#logging\">Log categories</a> · ");
    if extras.reference.is_some() {
        out.push_str("<a href=\"#reference\">Reference result</a> · ");
    }
    if !extras.masters.is_empty() {
        out.push_str("<a href=\"#tested-with\">Tested with</a> · ");
    }
    out.push_str("<a href=\"#limits\">Known limits</a></p></nav>\n");

    let de = &info.default_experiment;
    let mut counts = vec![
        format!("{} inputs", inputs.len()),
        format!("{} outputs", outputs.len()),
        format!("{} parameters", parameters.len()),
    ];
    if !locals.is_empty() {
        counts.push(format!("{} other variables", locals.len()));
    }
    let last = counts.pop().unwrap_or_default();
    let counts = format!("{} and {last}", counts.join(", "));
    let what = match edition {
        Edition::Fmi2 => "An FMI 2.0 Co-Simulation FMU".to_owned(),
        Edition::Fmi3(_) => format!("An FMI 3.0 {} FMU", interfaces(spec)),
    };
    let counts = match edition {
        Edition::Fmi2 => counts,
        Edition::Fmi3(_) => {
            format!("{counts} (scalars; {} FMI 3.0 variables with the arrays and time)", variables3(vars).len() + 1)
        }
    };
    let _ = write!(
        out,
        "<section id=\"summary\">\n<h2>Summary</h2>\n<p>{what} with {counts}. \
         Default experiment: from {} s to {} s with communication step {} s (tolerance {}).</p>\n\
         </section>\n",
        xml::format_real(de.start_time),
        xml::format_real(de.stop_time),
        xml::format_real(de.step_size),
        xml::format_real(de.tolerance),
    );

    out.push_str("<section id=\"model-description\">\n<h2>Model description</h2>\n<table class=\"facts\">\n<tbody>\n");
    let code = |s: &str| format!("<code>{}</code>", escape(s));
    match edition {
        Edition::Fmi2 => {
            fact(&mut out, "FMI version", "2.0, Co-Simulation");
            fact(&mut out, "modelIdentifier", &code(spec.model_identifier));
            fact(&mut out, "GUID", &code(&(spec.guid)()));
        }
        Edition::Fmi3(f) => {
            fact(&mut out, "FMI version", &format!("3.0, {}", interfaces(spec)));
            fact(&mut out, "modelIdentifier", &code(spec.model_identifier));
            fact(&mut out, "Instantiation token", &code(&(f.instantiation_token)()));
        }
    }
    fact(&mut out, "Version", &escape(info.version));
    fact(&mut out, "Author", &escape(info.author));
    fact(&mut out, "Copyright", &escape(info.copyright));
    fact(&mut out, "License", &escape(info.license));
    fact(&mut out, "Generation tool", &escape(GENERATION_TOOL));
    fact(&mut out, "Generation date", &escape(GENERATION_DATE));
    fact(&mut out, "Variable naming convention", "structured");
    let platforms: Vec<String> = platforms.iter().map(|p| code(p)).collect();
    fact(&mut out, "Platforms", &platforms.join(", "));
    fact(&mut out, "Variable communication step size", "yes");
    fact(&mut out, "Interpolates inputs", "no (inputs are held over a step)");
    fact(&mut out, "Get/set FMU state", yes_no(info.can_get_and_set_fmu_state));
    fact(&mut out, "Serialize FMU state", yes_no(info.can_serialize_fmu_state));
    fact(&mut out, "Needs execution tool", "no");
    fact(&mut out, "Only one instance per process", "no");
    fact(&mut out, "Directional derivatives", yes_no(info.provides_directional_derivative));
    if let Edition::Fmi3(_) = edition {
        fact(&mut out, "Event Mode in Co-Simulation", "no");
    }
    out.push_str("</tbody>\n</table>\n</section>\n");

    out.push_str(FRAGMENT_BEGIN);
    out.push('\n');
    if !spec.doc_html.is_empty() {
        out.push_str("<section id=\"model\">\n");
        out.push_str(spec.doc_html);
        if !spec.doc_html.ends_with('\n') {
            out.push('\n');
        }
        out.push_str("</section>\n");
    }
    out.push_str(FRAGMENT_END);
    out.push('\n');

    out.push_str("<section id=\"interface\">\n<h2>Interface</h2>\n");
    let interface: Vec<&Variable> = inputs.iter().chain(&outputs).copied().collect();
    if interface.is_empty() {
        out.push_str("<p>No inputs or outputs.</p>\n");
    } else {
        out.push_str(
            "<p>Inputs are held constant over a communication step. \"Output depends on\" \
             lists the inputs with direct feedthrough (the <code>ModelStructure</code> \
             dependencies).</p>\n",
        );
        variable_table(&mut out, vars, &interface, true);
    }
    out.push_str("</section>\n");

    out.push_str("<section id=\"parameters\">\n<h2>Parameters</h2>\n");
    if parameters.is_empty() {
        out.push_str("<p>No parameters.</p>\n");
    } else {
        out.push_str(
            "<p>Fixed parameters can be set before initialization only; tunable ones also \
             between communication steps.</p>\n",
        );
        variable_table(&mut out, vars, &parameters, false);
    }
    out.push_str("</section>\n");

    if !locals.is_empty() {
        out.push_str("<section id=\"locals\">\n<h2>Other variables</h2>\n");
        variable_table(&mut out, vars, &locals, false);
        out.push_str("</section>\n");
    }

    if let Edition::Fmi3(f) = edition {
        arrays_section(&mut out, spec);
        terminals_section(&mut out, f);
    }

    out.push_str("<section id=\"logging\">\n<h2>Log categories</h2>\n<table>\n<thead><tr><th>Category</th><th>Description</th></tr></thead>\n<tbody>\n");
    for c in LOG_CATEGORIES {
        let _ = writeln!(out, "<tr><td class=\"name\">{}</td><td>{}</td></tr>", escape(c.name), escape(c.description));
    }
    out.push_str("</tbody>\n</table>\n</section>\n");

    reference_sections(&mut out, spec, extras, edition);

    let _ = write!(
        out,
        "<footer>Generated by {} from the variable table that also produces \
         <code>modelDescription.xml</code>.</footer>\n</body>\n</html>\n",
        escape(GENERATION_TOOL)
    );
    out
}

/// The FMI 3.0 variables: each array with its value reference, size and elements (the
/// scalars of the tables above), then `time` and the event indicators.
fn arrays_section(out: &mut String, spec: &FmuSpec) {
    let vars = (spec.variables)();
    let vars3 = variables3(vars);
    out.push_str(
        "<section id=\"arrays\">\n<h2>Arrays</h2>\n<p>The FMI 3.0 variables: consecutive scalars \
         <code>x[1]</code>..<code>x[n]</code> of the tables above are the array <code>x</code> of size n, \
         whose value reference is that of <code>x[1]</code> in the FMI 2.0 edition (a scalar keeps its \
         value reference); <code>time</code> is the independent variable.</p>\n<table>\n\
         <thead><tr><th>Name</th><th>Value reference</th><th>Size</th><th>Causality</th><th>Elements</th></tr></thead>\n<tbody>\n",
    );
    let row = |out: &mut String, name: &str, vr: u32, size: &str, causality: &str, elements: &str| {
        let _ = writeln!(
            out,
            "<tr><td class=\"name\">{}</td><td class=\"num\">{vr}</td><td class=\"num\">{size}</td><td>{causality}</td><td>{elements}</td></tr>",
            escape(name)
        );
    };
    row(out, xml3::TIME_NAME, xml3::time_vr_of(vars), "", "independent", "");
    for v in vars3.iter().filter(|v| v.is_array) {
        let e = &vars[v.elements()];
        let elements = format!("<code>{}</code> .. <code>{}</code>", escape(e[0].name), escape(e[e.len() - 1].name));
        row(out, &v.name, v.vr, &v.len.to_string(), e[0].causality.as_str(), &elements);
    }
    if let Some(vr) = xml3::event_indicator_vr_of(&spec.info, vars) {
        let n = spec.info.model_exchange.map_or(0, |me| me.number_of_event_indicators);
        row(out, xml3::EVENT_INDICATORS_NAME, vr, &n.to_string(), "local", "the event indicators (Model Exchange)");
    }
    out.push_str("</tbody>\n</table>\n</section>\n");
}

/// The terminals of `terminalsAndIcons/terminalsAndIcons.xml`.
fn terminals_section(out: &mut String, f: &Fmi3Spec) {
    if f.terminals.is_empty() {
        return;
    }
    out.push_str(
        "<section id=\"terminals\">\n<h2>Terminals</h2>\n<p>From <code>terminalsAndIcons/terminalsAndIcons.xml</code> \
         (matching rule <code>bus</code>: a terminal connects to the terminal of the same kind of another FMU, \
         member to member of the same name).</p>\n<table>\n\
         <thead><tr><th>Terminal</th><th>Kind</th><th>Members</th><th>Description</th></tr></thead>\n<tbody>\n",
    );
    for t in f.terminals {
        let members: Vec<String> = t.members.iter().map(|m| format!("<code>{}</code>", escape(m.variable))).collect();
        let _ = writeln!(
            out,
            "<tr><td class=\"name\">{}</td><td><code>{}</code></td><td>{}</td><td>{}</td></tr>",
            escape(t.name),
            escape(t.kind),
            members.join(", "),
            escape(t.description)
        );
    }
    out.push_str("</tbody>\n</table>\n</section>\n");
}

fn reference_sections(out: &mut String, spec: &FmuSpec, extras: &Extras, edition: Edition) {
    let id = escape(spec.model_identifier);
    if let Some(r) = &extras.reference {
        let _ = write!(
            out,
            "<section id=\"reference\">\n<h2>Reference result</h2>\n\
             <p>The FMU alone, {}run in FMPy <code>simulate_fmu</code> with the options below; the same \
             files are in <code>{dir}/</code> (FMI-LS-REF manifest <code>fmi-ls-manifest.xml</code>) and, in the \
             fmi-cross-check layout, in the repository's <code>{rel}/</code>. Regenerate them with \
             <code>python scripts/cross_check.py --rebaseline</code>.</p>\n\
             <p><img src=\"result.svg\" alt=\"{id}: reference result\" style=\"max-width:100%\"></p>\n",
            if r.in_csv.is_some() {
                format!("driven by <code>{id}_in.csv</code> (recorded in the Gauss-Seidel closed loop of Case 1), ")
            } else {
                String::new()
            },
            dir = reference::LS_REF_DIR,
            rel = escape(&r.rel_dir),
        );
        if let Edition::Fmi3(_) = edition {
            out.push_str(
                "<p>Computed with the FMI 2.0 edition, whose library this archive holds; the columns name the \
                 array elements (<code>q[1]</code>, ...).</p>\n",
            );
        }
        if let Some(opt) = &r.opt {
            out.push_str("<table class=\"facts\">\n<tbody>\n");
            for line in opt.lines() {
                if let Some((k, v)) = line.split_once(',') {
                    fact(out, &escape(k.trim()), &format!("<code>{}</code>", escape(v.trim())));
                }
            }
            out.push_str("</tbody>\n</table>\n");
        }
        out.push_str("</section>\n");
    }
    if !extras.masters.is_empty() {
        out.push_str(
            "<section id=\"tested-with\">\n<h2>Tested with</h2>\n<p>The closed loop of both cases was run in \
             every one of these masters (<code>scripts/cross_check.py</code>, <code>reference/masters.json</code>); \
             the agreement between them is in <code>docs/CROSS-TOOL.md</code>.</p>\n<table>\n\
             <thead><tr><th>Master</th><th>How</th><th>Exchange</th><th>Package</th><th>Version</th></tr></thead>\n<tbody>\n",
        );
        for m in &extras.masters {
            let _ = writeln!(
                out,
                "<tr><td class=\"name\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                escape(&m.id),
                escape(&m.master),
                escape(&m.scheme),
                escape(&m.package),
                escape(&m.version)
            );
        }
        out.push_str("</tbody>\n</table>\n</section>\n");
    }
    out.push_str("<section id=\"limits\">\n<h2>Known limits</h2>\n<ul>\n");
    let limits = match edition {
        Edition::Fmi2 => KNOWN_LIMITS,
        Edition::Fmi3(_) => KNOWN_LIMITS_FMI3,
    };
    for (i, l) in limits.iter().enumerate() {
        let l = match edition {
            Edition::Fmi2 if i == 0 && spec.info.model_exchange.is_some() => LIMIT_FIXED_STEPS_ME,
            _ => l,
        };
        let _ = writeln!(out, "<li>{l}</li>");
    }
    out.push_str("</ul>\n</section>\n");
}
