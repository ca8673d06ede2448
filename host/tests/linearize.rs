//! The `linearize` command (`fmu_host::linearize`, docs/LINEARIZATION.md) on the packaged
//! plant:
//!
//! - its A, B (and C, D) from `fmi2GetDirectionalDerivative` against central finite
//!   differences of `fmi2GetDerivatives` (and `fmi2GetReal` of the outputs), taken here
//!   through the C ABI with this test's own Model Exchange instance: a master's
//!   differences, not the FMU's own code;
//! - the roll eigenvalue against the closed form `omega^2 = m g h / (Ix - K_pd)`;
//! - the binary writes what the library computes (JSON, report), and docs/LINEARIZATION.md
//!   and docs/linearization.json are those of the current build.

use fmu_host::closed_loop::Side;
use fmu_host::linearize::{self, INPUTS, Linearization, STATES};
use fmu_host::paths;
use fmu_host::raw::{OK, RawInstance, status_name};

fn ok(what: &str, s: u32, inst: &RawInstance<'_>) {
    assert_eq!(s, OK, "{what}: {}; log: {:#?}", status_name(s), inst.take_log());
}

/// `[der(x); y]` at `(t, x, u)` of a Model Exchange instance in Continuous-Time Mode.
fn evaluate(side: &Side, inst: &RawInstance<'_>, t: f64, x: &[f64], u: &[f64], outputs: &[u32]) -> Vec<f64> {
    let in_vrs: Vec<u32> = INPUTS.iter().map(|n| side.md.vr(n)).collect();
    ok("fmi2SetTime", inst.set_time(t), inst);
    ok("fmi2SetContinuousStates", inst.set_continuous_states(x), inst);
    ok("fmi2SetReal (inputs)", inst.set_real(&in_vrs, u), inst);
    let mut f = vec![f64::NAN; STATES.len()];
    ok("fmi2GetDerivatives", inst.get_derivatives(&mut f), inst);
    let (s, y) = inst.get_real(outputs);
    ok("fmi2GetReal (outputs)", s, inst);
    f.extend(y);
    f
}

/// The relative step of the central differences: about `eps^(1/3)`, where the truncation
/// error `c h^2` and the rounding error `eps |f| / h` of a smooth entry balance.
const REL_STEP: f64 = 1e-5;

/// The bound on `|exact - D(h)|` for the central difference `D(h)` of one entry:
///
/// - truncation: `|D(2h) - D(h)|`. For an entry that is C^3 near the trim,
///   `D(h) - f' = c h^2 + O(h^4)` and `|D(2h) - D(h)| = 3 |c| h^2`, three times the error; where the function's
///   second derivative jumps at the trim (the quadratic drag `X_uu u|u|`, ... at zero
///   velocity), `D(h) - f' = c h` and `|D(2h) - D(h)| = |c| h`, the error itself. So it bounds
///   the truncation error for either order; doubled for the estimate's own uncertainty;
/// - rounding: each of the two evaluations carries a few ulps (8 eps) of the row's magnitude
///   `fmax`, divided by the difference `2h`;
/// - the directional derivative's own rounding, 1e-12 of the entry.
fn fd_bound(d_h: f64, d_2h: f64, fmax: f64, two_h: f64, ad: f64) -> f64 {
    2.0 * (d_2h - d_h).abs() + 2.0 * 8.0 * f64::EPSILON * fmax / two_h + 1e-12 * ad.abs()
}

/// Central differences of `[der(x); y]` with respect to each state and input, at steps `h`
/// and `2h`, and the row magnitudes.
struct Fd {
    d_h: Vec<Vec<f64>>,
    d_2h: Vec<Vec<f64>>,
    two_h: Vec<f64>,
    fmax: Vec<Vec<f64>>,
}

fn central_differences(side: &Side, lin: &Linearization, outputs: &[u32]) -> Fd {
    let inst = side.fmu.instantiate_me(&format!("fd-{}", lin.trim.name), false);
    inst.initialize_me(None);
    let (t, x0, u0) = (lin.trim.t, lin.trim.x.to_vec(), lin.trim.u.to_vec());
    let n = STATES.len() + INPUTS.len();
    let mut fd = Fd { d_h: Vec::new(), d_2h: Vec::new(), two_h: Vec::new(), fmax: Vec::new() };
    for j in 0..n {
        let base = if j < STATES.len() { x0[j] } else { u0[j - STATES.len()] };
        let h = REL_STEP * base.abs().max(1.0);
        let at = |dv: f64| {
            let (mut x, mut u) = (x0.clone(), u0.clone());
            if j < STATES.len() {
                x[j] = base + dv;
            } else {
                u[j - STATES.len()] = base + dv;
            }
            // The step actually taken (the perturbed value is rounded).
            let taken = if j < STATES.len() { x[j] - base } else { u[j - STATES.len()] - base };
            (evaluate(side, &inst, t, &x, &u, outputs), taken)
        };
        let ((fp, hp), (fm, hm)) = (at(h), at(-h));
        let ((fp2, hp2), (fm2, hm2)) = (at(2.0 * h), at(-2.0 * h));
        fd.d_h.push(fp.iter().zip(&fm).map(|(a, b)| (a - b) / (hp - hm)).collect());
        fd.d_2h.push(fp2.iter().zip(&fm2).map(|(a, b)| (a - b) / (hp2 - hm2)).collect());
        fd.two_h.push(hp - hm);
        fd.fmax.push((0..fp.len()).map(|i| fp[i].abs().max(fm[i].abs()).max(fp2[i].abs()).max(fm2[i].abs())).collect());
    }
    fd
}

#[test]
fn a_b_c_d_match_central_differences_of_the_derivatives_and_outputs() {
    let side = Side::plant();
    let (_, lins) = linearize::run(&side).expect("linearize");
    let outputs: Vec<u32> = linearize::real_outputs(&side).iter().map(|o| o.1).collect();
    let mut failures = Vec::new();
    for lin in &lins {
        let fd = central_differences(&side, lin, &outputs);
        let nx = STATES.len();
        let rows: Vec<String> = STATES.iter().map(|s| format!("der({s})")).chain(lin.outputs.iter().cloned()).collect();
        let (mut worst, mut checked) = ((0.0f64, String::new()), 0usize);
        for (j, known) in STATES.iter().chain(INPUTS.iter()).enumerate() {
            for (i, row) in rows.iter().enumerate() {
                let ad = match (i < nx, j < nx) {
                    (true, true) => lin.a[(i, j)],
                    (true, false) => lin.b[(i, j - nx)],
                    (false, true) => lin.c[(i - nx, j)],
                    (false, false) => lin.d[(i - nx, j - nx)],
                };
                let bound = fd_bound(fd.d_h[j][i], fd.d_2h[j][i], fd.fmax[j][i], fd.two_h[j], ad);
                let err = (ad - fd.d_h[j][i]).abs();
                checked += 1;
                let what = format!("d {row} / d {known} = {ad:e} (finite differences {:e})", fd.d_h[j][i]);
                if err > bound {
                    failures.push(format!("[{}] {what}: |difference| {err:e} > bound {bound:e}", lin.trim.name));
                } else if err / bound > worst.0 {
                    worst = (err / bound, what);
                }
            }
        }
        eprintln!(
            "{}: {checked} entries of [A B; C D] checked; the largest passing |AD - FD| / bound is {:.3} ({})",
            lin.trim.name, worst.0, worst.1
        );
    }
    assert!(
        failures.is_empty(),
        "{} entries of the linearization disagree with the central differences:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn roll_eigenvalue_matches_the_closed_form() {
    let side = Side::plant();
    let (_, lins) = linearize::run(&side).expect("linearize");
    // The parameters as this test reads them from the FMU.
    let inst = side.fmu.instantiate_me("roll-parameters", false);
    inst.initialize_me(None);
    let names = ["m", "g", "h_meta", "Ix", "K_pd"];
    let (s, v) = inst.get_real(&names.iter().map(|n| side.md.vr(n)).collect::<Vec<_>>());
    ok("fmi2GetReal (parameters)", s, &inst);
    let omega = (v[0] * v[1] * v[2] / (v[3] - v[4])).sqrt();
    for lin in &lins {
        // The eigenvalue pair of A closest to +-i omega, whatever the labels say.
        let l = lin
            .eigenvalues
            .iter()
            .min_by(|a, b| libm::hypot(a.im - omega, a.re).total_cmp(&libm::hypot(b.im - omega, b.re)))
            .expect("17 eigenvalues");
        // At both trims the roll rows of A are exactly the block [[0, 1/2], [-2 m g h /
        // (Ix - K_pd), 0]] (p couples with nothing else to first order: checked entry by entry
        // above), eigenvalues +-i omega. QR's backward error is about eps |A| (|A| ~ 50); the
        // pair is isolated (the nearest other eigenvalue is 2.9 away) and its condition number
        // is that of the 2 x 2 block, (1/2 + 48.3) / (2 omega) ~ 5, so the eigenvalue is exact
        // to ~5e-14 absolute, 1e-14 relative; 1e-11 leaves a factor 1000.
        let rel = libm::hypot(l.im - omega, l.re) / omega;
        eprintln!(
            "{}: roll eigenvalue {:e} + {:.15} i, closed form sqrt(m g h / (Ix - K_pd)) = {omega:.15}, relative {rel:.1e}",
            lin.trim.name, l.re, l.im
        );
        assert!(rel < 1e-11, "{}: roll eigenvalue {l} vs +-i {omega}: relative {rel:e}", lin.trim.name);
        let mode = lin.modes.iter().find(|m| m.label.starts_with("roll restoring")).expect("a roll mode");
        assert_eq!(mode.lambda, *l, "the mode labelled roll is that eigenvalue");
        assert!(mode.participation[linearize::state("nu2[1]")] == 1.0, "the roll rate dominates its eigenvector");
    }
}

fn json_matrix(v: &serde_json::Value) -> Vec<Vec<f64>> {
    v.as_array()
        .expect("matrix")
        .iter()
        .map(|r| r.as_array().expect("row").iter().map(|x| x.as_f64().expect("number")).collect())
        .collect()
}

#[test]
fn the_command_writes_the_computed_matrices_and_the_documents_are_current() {
    let side = Side::plant();
    let (_, lins) = linearize::run(&side).expect("linearize");
    let dir = tempfile::tempdir().expect("tempdir");
    let (json, report) = (dir.path().join("lin.json"), dir.path().join("report.md"));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_linearize"))
        .arg("--no-doc")
        .arg("--json")
        .arg(&json)
        .arg("--report")
        .arg(&report)
        .output()
        .expect("run linearize");
    assert!(out.status.success(), "linearize failed: {}", String::from_utf8_lossy(&out.stderr));
    let body = linearize::markdown(&lins, &side.fmu.guid);
    assert!(std::fs::read_to_string(&report).unwrap().ends_with(&body), "the report is the library's");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).expect("valid JSON");
    let trims = v["trims"].as_array().expect("trims");
    assert_eq!(trims.len(), lins.len());
    for (t, lin) in trims.iter().zip(&lins) {
        for (key, m) in [("A", &lin.a), ("B", &lin.b), ("C", &lin.c), ("D", &lin.d)] {
            let got = json_matrix(&t[key]);
            assert_eq!((got.len(), got[0].len()), (m.nrows(), m.ncols()), "{key} shape");
            for (i, row) in got.iter().enumerate() {
                for (j, x) in row.iter().enumerate() {
                    // `%.17g` round-trips; serde_json's parser may miss the last bit.
                    let y = m[(i, j)];
                    assert!(
                        (x - y).abs() <= 2.0 * f64::EPSILON * y.abs(),
                        "{} {key}[{i}][{j}]: {x:e} vs {y:e}",
                        lin.trim.name
                    );
                }
            }
        }
    }
    // The committed documents are those of this build (the block to the digit, the JSON's
    // matrices and eigenvalues to 1e-9 relative).
    let regen = "regenerate: bash scripts/regen-docs.sh --only linearization \
                 (cargo run --release -p fmu-host --bin linearize)";
    let docs = paths::workspace_root().join("docs");
    let doc = std::fs::read_to_string(docs.join("LINEARIZATION.md")).expect("docs/LINEARIZATION.md");
    let block = linearize::read_block(&doc, linearize::DOC_BLOCK).expect("the generated block");
    assert!(block == body.trim_matches('\n'), "docs/LINEARIZATION.md is not this build's linearization: {regen}");
    let committed: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(docs.join("linearization.json")).unwrap()).expect("JSON");
    let ctrims = committed["trims"].as_array().expect("trims");
    for (t, lin) in ctrims.iter().zip(&lins) {
        for (key, m) in [("A", &lin.a), ("B", &lin.b), ("C", &lin.c), ("D", &lin.d)] {
            for (i, row) in json_matrix(&t[key]).iter().enumerate() {
                for (j, x) in row.iter().enumerate() {
                    let y = m[(i, j)];
                    assert!(
                        (x - y).abs() <= 1e-9 * y.abs().max(1e-300),
                        "docs/linearization.json {} {key}[{i}][{j}] = {x:e}, this build {y:e}: {regen}",
                        lin.trim.name
                    );
                }
            }
        }
        let eig = json_matrix(&t["eigenvalues"]);
        for (e, l) in eig.iter().zip(&lin.eigenvalues) {
            let d = libm::hypot(e[0] - l.re, e[1] - l.im);
            assert!(d <= 1e-9 * l.norm().max(1e-6), "docs/linearization.json eigenvalue {e:?} vs {l}: {regen}");
        }
    }
}
