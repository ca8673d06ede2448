//! The linearization of the packaged plant through its Model Exchange interface
//! (`fmu_host::linearize`): A, B, C, D by `fmi2GetDirectionalDerivative` at the two trim
//! points of docs/LINEARIZATION.md (at rest; cruising at the surge speed of 2 N thrust), the
//! eigenvalues of A with natural frequency, damping ratio, period and the mode read from the
//! eigenvector, and the closed forms they are checked against.
//!
//! ```text
//! cargo run --release -p fmu-host --bin linearize -- [--doc docs/LINEARIZATION.md]
//!     [--json docs/linearization.json] [--report REPORT.md] [--no-doc] [--plant PATH.fmu]
//! ```
//!
//! - `--doc PATH`: rewrite the generated block of that document (default
//!   `docs/LINEARIZATION.md` of the workspace); `--no-doc`: leave every document alone;
//! - `--json PATH`: the matrices, eigenvalues, modes and checks (default
//!   `docs/linearization.json`, written unless `--no-doc`);
//! - `--report PATH`: the Markdown report (the block's content) as a file of its own;
//! - the report is printed to stdout in any case.

use std::path::PathBuf;
use std::process::ExitCode;

use fmu_host::closed_loop::Side;
use fmu_host::linearize;
use fmu_host::paths;

const USAGE: &str = "usage: linearize [--doc docs/LINEARIZATION.md] [--json docs/linearization.json] \
                     [--report REPORT.md] [--no-doc] [--plant PATH.fmu]";

fn main_inner() -> Result<(), String> {
    let mut it = std::env::args().skip(1);
    let docs = paths::workspace_root().join("docs");
    let (mut doc, mut json, mut report, mut plant, mut no_doc) = (None, None, None::<PathBuf>, None, false);
    while let Some(a) = it.next() {
        match a.as_str() {
            "--doc" => doc = it.next().map(PathBuf::from),
            "--json" => json = it.next().map(PathBuf::from),
            "--report" => report = it.next().map(PathBuf::from),
            "--plant" => plant = it.next().map(PathBuf::from),
            "--no-doc" => no_doc = true,
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(());
            }
            other => return Err(format!("unknown argument {other:?}\n{USAGE}")),
        }
    }
    let side = Side::try_load(&plant.unwrap_or_else(paths::plant_fmu))?;
    let (_, lins) = linearize::run(&side)?;
    let body = linearize::markdown(&lins, &side.fmu.guid);
    println!("{body}");
    let doc = if no_doc { doc } else { Some(doc.unwrap_or_else(|| docs.join("LINEARIZATION.md"))) };
    let json = if no_doc { json } else { Some(json.unwrap_or_else(|| docs.join("linearization.json"))) };
    if let Some(path) = doc {
        let text = std::fs::read_to_string(&path).map_err(|e| format!("read {}: {e}", path.display()))?;
        let new = linearize::replace_block(&text, linearize::DOC_BLOCK, &body)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        if new != text {
            std::fs::write(&path, &new).map_err(|e| format!("write {}: {e}", path.display()))?;
        }
        eprintln!("linearize: {} {}", path.display(), if new != text { "rewritten" } else { "unchanged" });
    }
    if let Some(path) = json {
        std::fs::write(&path, linearize::json(&lins, &side.fmu.guid))
            .map_err(|e| format!("write {}: {e}", path.display()))?;
        eprintln!("linearize: wrote {}", path.display());
    }
    if let Some(path) = report {
        let text = format!("# Linearization of AuvCmgPlant (Model Exchange)\n\n{body}");
        std::fs::write(&path, text).map_err(|e| format!("write {}: {e}", path.display()))?;
        eprintln!("linearize: wrote {}", path.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    match main_inner() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("linearize: {e}");
            ExitCode::FAILURE
        }
    }
}
