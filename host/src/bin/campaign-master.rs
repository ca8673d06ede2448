//! One run of a campaign through the packaged FMUs' C ABI (`fmu_host::campaign`, the
//! compiled master of `python -m auvcmg.campaign run --master compiled`): reads the request
//! from stdin, writes the outcome to stdout, exits 0 when the run was made (a failed FMI
//! call is part of the outcome) and 2, with the reason on stderr, when the request cannot be
//! read or an FMU cannot be loaded.

use std::io::{Read, Write};

use fmu_host::campaign::{Request, load, run};

fn main() {
    let mut text = String::new();
    if let Err(e) = std::io::stdin().read_to_string(&mut text) {
        fail(&format!("stdin: {e}"));
    }
    let req = Request::parse(&text).unwrap_or_else(|e| fail(&e));
    let (plant, controller) = load(&req).unwrap_or_else(|e| fail(&e));
    let outcome = run(&plant, &controller, &req);
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    if let Err(e) = outcome.write_to(&mut out).and_then(|()| out.flush()) {
        fail(&format!("stdout: {e}"));
    }
}

fn fail(why: &str) -> ! {
    eprintln!("campaign-master: {why}");
    std::process::exit(2)
}
