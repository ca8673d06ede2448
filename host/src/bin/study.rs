//! Native closed-loop study harness: the plant of `fmu-plant` and the law of `fmu-controller`
//! wired exactly as the FMI master `python/auvcmg/loop.py` wires the packaged FMUs
//! (`fmu_host::native::run_recorded`), the run metrics of `fmu_host::metrics`, plus the
//! momentum-budget and workspace computations of `docs/MOMENTUM.md`.
//!
//! The master it reproduces (Gauss-Seidel, no delay, zero-order hold): at each
//! communication point `t_i = i h` the controller's outputs are computed from the plant's
//! states at `t_i` (direct feedthrough), the plant is advanced over `[t_i, t_i + h]` with
//! the held command (`physics::advance`, `n = substep_count(h, h_max)` RK4 sub-steps) and
//! the controller over the same interval with the held measurement (`law::advance`). The
//! FMUs report their outputs after a step at `t_i + h` (not `(i + 1) h`), and so does this
//! harness, so its numbers equal the fmpy run to the last bit (checked: 60 s of both
//! cases, 15 signals, every 10 ms, no difference; `docs/GAINS.md`).
//!
//! Both parameter sets start from the crates' presets (`Params::case1()/case2()` of the
//! law, `preset_a()/preset_b()` (+ `case2()`) of the plant) with the plant's `J0` set to
//! the law's, as the two FMUs must be configured; the plant input `tau_u` is 2 N.
//!
//! ```text
//! cargo run --release -p fmu-host --bin study -- [MODE] [OPTIONS]
//!
//! MODES
//!   run        (default) one closed-loop run; --metrics prints the metrics, --csv FILE
//!              writes a trace
//!   budget     the momentum the cluster must absorb along the desired trajectory
//!              (controller-free), and the least J0 per run length
//!   workspace  extent of the constrained workspace (det(C Theta) above a threshold)
//!   j0scan     closed-loop runs over a J0 grid: min |det| and saturation per run length
//!   chatter    closed-loop runs of both cases over a grid of the chattering remedies
//!              (boundary layer phi x switch hysteresis G_M_hyst): tracking, saturation
//!              and the chattering metrics (docs/GAINS.md)
//!
//! OPTIONS
//!   --case 1|2           the paper's case (default 1)
//!   --preset a|b         plant coefficient preset (default a); the controller's nominal
//!                        model stays 0.8 x preset A unless --nominal b
//!   --nominal a|b        preset the controller's nominal model is 0.8 x of
//!   --j0 X               per-gyro momentum, N m s, plant and controller (default: law default)
//!   --rate-max X         plant gimbal rate limit, rad/s (default: plant default)
//!   --stop T             run length, s (default 60)
//!   --step H             communication step, s (default 1e-3)
//!   --h-max X            plant internal RK4 step bound, s (default 1e-3)
//!   --set NAME=V         controller parameter override; NAME one of K1 (V = a,b,c or one
//!                        value for all three), k1..k4, g1..g4, a1, l1, l2, c, c1, c2,
//!                        w_bar, sigma, rho, G_M, phi, G_M_hyst, lambda, tau_max, sing_eps, sing_mu0,
//!                        h_int, obs_sat (0/1), exact (0/1); repeatable
//!   --metrics            print the metrics of a run (definitions: docs/GAINS.md)
//!   --oneline            print the metrics of a run as one line (for sweeps)
//!   --csv FILE --every N write a trace every N communication steps
//!   --margin X           singularity margin on |det(C Theta)| (default: sing_eps)
//!   --stops a,b,..       run lengths for budget/j0scan, and the windows of the
//!                        `upto_T` lines of --metrics (default 20,40,60)
//!   --j0s a,b,..         J0 grid for j0scan
//!   --phis a,b,..        boundary-layer grid for chatter (rad/s)
//!   --hysts a,b,..       hysteresis grid for chatter (rad/s^2)
//! ```
//!
//! The metrics of `--metrics`, `--oneline`, `j0scan` and `chatter` are computed by
//! `fmu_host::metrics` (`host/src/metrics.rs`; definitions: docs/GAINS.md, the chattering
//! metrics also in that module's doc); this tool parses the options, prints the metrics
//! and runs the scans.

use std::fmt::Write as _;
use std::process::ExitCode;

use auv_cmg_plant::physics::{self as plant, I_NU2, I_POS};
use fmu_host::metrics::{self, Metrics, cross, det_ct, newton_theta, norm3, ray_extent, theta_to_delta};
use fmu_host::native;
use ftceso_smc_controller::law::{self, Params};
use nalgebra::{Matrix3, Vector3, Vector6};

// ------------------------------------------------------------------------------------
// options

#[derive(Clone, Debug)]
struct Opts {
    mode: String,
    case: u8,
    preset_b: bool,
    nominal_b: bool,
    j0: Option<f64>,
    rate_max: Option<f64>,
    stop: f64,
    step: f64,
    h_max: f64,
    sets: Vec<(String, String)>,
    metrics: bool,
    oneline: bool,
    csv: Option<String>,
    every: usize,
    margin: Option<f64>,
    stops: Vec<f64>,
    j0s: Vec<f64>,
    phis: Vec<f64>,
    hysts: Vec<f64>,
}

fn parse_list(s: &str) -> Result<Vec<f64>, String> {
    s.split(',').map(|v| v.trim().parse::<f64>().map_err(|e| format!("bad number {v:?}: {e}"))).collect()
}

fn parse_args() -> Result<Opts, String> {
    let mut o = Opts {
        mode: "run".into(),
        case: 1,
        preset_b: false,
        nominal_b: false,
        j0: None,
        rate_max: None,
        stop: 60.0,
        step: 1e-3,
        h_max: 1e-3,
        sets: Vec::new(),
        metrics: false,
        oneline: false,
        csv: None,
        every: 10,
        margin: None,
        stops: vec![20.0, 40.0, 60.0],
        j0s: Vec::new(),
        phis: vec![0.0, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2],
        hysts: vec![0.0, 0.05, 0.1, 0.2],
    };
    let mut args = std::env::args().skip(1).peekable();
    if let Some(m) = args.peek()
        && !m.starts_with("--")
    {
        o.mode = args.next().unwrap_or_default();
    }
    let num = |v: Option<String>, name: &str| -> Result<f64, String> {
        let v = v.ok_or(format!("{name} needs a value"))?;
        v.parse::<f64>().map_err(|e| format!("{name} {v:?}: {e}"))
    };
    while let Some(a) = args.next() {
        match a.as_str() {
            "--case" => o.case = num(args.next(), "--case")? as u8,
            "--preset" => o.preset_b = args.next().as_deref() == Some("b"),
            "--nominal" => o.nominal_b = args.next().as_deref() == Some("b"),
            "--j0" => o.j0 = Some(num(args.next(), "--j0")?),
            "--rate-max" => o.rate_max = Some(num(args.next(), "--rate-max")?),
            "--stop" => o.stop = num(args.next(), "--stop")?,
            "--step" => o.step = num(args.next(), "--step")?,
            "--h-max" => o.h_max = num(args.next(), "--h-max")?,
            "--set" => {
                let kv = args.next().ok_or("--set needs NAME=V")?;
                let (k, v) = kv.split_once('=').ok_or(format!("--set {kv:?}: expected NAME=V"))?;
                o.sets.push((k.to_string(), v.to_string()));
            }
            "--metrics" => o.metrics = true,
            "--oneline" => o.oneline = true,
            "--csv" => o.csv = Some(args.next().ok_or("--csv needs a file")?),
            "--every" => o.every = num(args.next(), "--every")?.max(1.0) as usize,
            "--margin" => o.margin = Some(num(args.next(), "--margin")?),
            "--stops" => o.stops = parse_list(&args.next().ok_or("--stops needs a list")?)?,
            "--j0s" => o.j0s = parse_list(&args.next().ok_or("--j0s needs a list")?)?,
            "--phis" => o.phis = parse_list(&args.next().ok_or("--phis needs a list")?)?,
            "--hysts" => o.hysts = parse_list(&args.next().ok_or("--hysts needs a list")?)?,
            "-h" | "--help" => return Err(String::new()),
            other => return Err(format!("unknown option {other:?}")),
        }
    }
    if o.case != 1 && o.case != 2 {
        return Err("--case must be 1 or 2".into());
    }
    Ok(o)
}

/// The plant and controller parameter sets of a run.
fn build(o: &Opts) -> Result<(plant::Params, Params), String> {
    let mut pp = if o.preset_b { plant::Params::preset_b() } else { plant::Params::preset_a() };
    if o.case == 2 {
        pp = pp.case2();
    }
    let mut pc = if o.case == 2 { Params::case2() } else { Params::case1() };
    if o.nominal_b {
        let b = plant::Params::preset_b();
        let s = law::defaults::NOMINAL_SCALE;
        pc.k_pd = s * b.k_pd;
        pc.k_pp = s * b.k_pp;
        pc.m_qq = s * b.m_qq;
        pc.n_rr = s * b.n_rr;
    }
    // The FMUs are two parameter tables; J0 must be set in both.
    pp.j0 = pc.j0;
    if let Some(j0) = o.j0 {
        pp.j0 = j0;
        pc.j0 = j0;
    }
    if let Some(r) = o.rate_max {
        pp.rate_max = r;
    }
    for (k, v) in &o.sets {
        let x = || v.parse::<f64>().map_err(|e| format!("--set {k}={v}: {e}"));
        match k.as_str() {
            "K1" => {
                let l = parse_list(v)?;
                pc.k1_mat = match l.len() {
                    1 => [l[0]; 3],
                    3 => [l[0], l[1], l[2]],
                    _ => return Err("K1 takes 1 or 3 values".into()),
                }
            }
            "k1" => pc.k1 = x()?,
            "k2" => pc.k2 = x()?,
            "k3" => pc.k3 = x()?,
            "k4" => pc.k4 = x()?,
            "g1" => pc.g1 = x()?,
            "g2" => pc.g2 = x()?,
            "g3" => pc.g3 = x()?,
            "g4" => pc.g4 = x()?,
            "a1" => pc.a1 = x()?,
            "l1" => pc.l1 = x()?,
            "l2" => pc.l2 = x()?,
            "c" => pc.c = x()?,
            "c1" => pc.c1 = x()?,
            "c2" => pc.c2 = x()?,
            "w_bar" => pc.w_bar = x()?,
            "sigma" => pc.sigma = x()?,
            "rho" => pc.rho = x()?,
            "G_M" => pc.g_m = x()?,
            "phi" => pc.phi = x()?,
            "G_M_hyst" => pc.g_m_hyst = x()?,
            "lambda" => pc.lambda = x()?,
            "tau_max" => pc.tau_max = x()?,
            "sing_eps" => pc.sing_eps = x()?,
            "sing_mu0" => pc.sing_mu0 = x()?,
            "h_int" => pc.h_int = x()?,
            "obs_sat" => pc.observer_uses_tau_sat = x()? != 0.0,
            "exact" => pc.exact_error_kinematics = x()? != 0.0,
            other => return Err(format!("--set: unknown parameter {other:?}")),
        }
    }
    pc.validate().map_err(|e| format!("controller parameters: {e}"))?;
    Ok((pp, pc))
}

// ------------------------------------------------------------------------------------
// printing the metrics

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or("-".into(), |t| format!("{t:.3}"))
}

fn print_metrics(m: &Metrics, pp: &plant::Params, ws: [f64; 3]) {
    let j0 = pp.j0;
    println!("run_length_s            {:.3} (finite: {})", m.run_length, m.finite);
    let st = if m.settle.is_finite() { format!("{:.3}", m.settle) } else { "never".into() };
    println!("settle_xi<0.01_s        {st}");
    println!("max_xi_e_last20         {:.3e}", m.max_xi_last20);
    println!("final_xi_e              {:.3e}", m.final_xi);
    println!("max_|tau_d|_Nm          {:.2} {:.2} {:.2}", m.max_tau_d[0], m.max_tau_d[1], m.max_tau_d[2]);
    println!(
        "first_saturation_s      {} {} {}",
        fmt_opt(m.first_sat[0]),
        fmt_opt(m.first_sat[1]),
        fmt_opt(m.first_sat[2])
    );
    println!(
        "saturated_fraction      {:.4} {:.4} {:.4} (any {:.4})",
        m.sat_frac[0], m.sat_frac[1], m.sat_frac[2], m.sat_any_frac
    );
    println!(
        "tracking: first<0.01 {} s, lost again {} s; first saturation after 5 s {}",
        fmt_opt(m.first_settle),
        fmt_opt(m.loss),
        fmt_opt(m.late_sat)
    );
    println!("max_|d1-d2+d3-d4|_rad    {:.3e}", m.max_constraint_err);
    println!("min_|det(C Theta)|      {:.4} at t = {:.3} s (delta = 0: 4.3546)", m.min_det, m.t_min_det);
    println!("first_below_margin_s    {}", fmt_opt(m.first_below_margin));
    println!("singular_flagged_frac   {:.4}", m.sing_frac);
    println!(
        "max_|H|_Nms             {:.2} {:.2} {:.2} (|H|max {:.2})",
        m.max_h[0], m.max_h[1], m.max_h[2], m.max_h_norm
    );
    println!(
        "max_|H|/workspace       {:.3} {:.3} {:.3} (workspace {:.3} {:.3} {:.3} J0, J0 = {j0})",
        m.max_h[0] / (ws[0] * j0),
        m.max_h[1] / (ws[1] * j0),
        m.max_h[2] / (ws[2] * j0),
        ws[0],
        ws[1],
        ws[2]
    );
    println!("workspace_fill_max      {:.3} (||H|| / extent along its direction, every 0.25 s)", m.max_fill);
    println!("max_|nu2 x H|_Nm        {:.2} (after 10 s: {:.2})", m.max_gyro, m.max_gyro_after10);
    println!("torque_err_final_Nm     {:.3e}", m.final_terr);
    println!("torque_err_max_last20   {:.3e} (max over run {:.3e})", m.max_terr_last20, m.max_terr);
    println!("displacement_m          {:.3}", m.displacement);
    println!("path_turns, dz_m        {:.2} {:.2}", m.turns, m.dz);
    println!(
        "peak_gimbal_rate_rad/s  {:.3} (rate-limited fraction {:.4}, rate_max {})",
        m.peak_rate, m.rate_lim_frac, pp.rate_max
    );
    println!("max_||G^||, sf_frac     {:.3} {:.4} ({} changes of sf)", m.max_g_hat, m.sf_frac, m.sf_toggles);
    println!(
        "chatter_tau_d_Nm/s      {:.1} after settling, worst 4 s {:.1} (from {:.2} s); every step",
        m.tv_tau[0], m.tv_tau[1], m.t_worst_tau
    );
    println!("chatter_dd_cmd_rad/s2   {:.3} after settling, worst 4 s {:.3}", m.tv_dd[0], m.tv_dd[1]);
    println!("max_|S~|_last20         {:.3e}", m.max_s_tilde_last20);
    println!("max_||varpi||           {:.3e}", m.max_varpi);
    println!(
        "observer_resid_last20   max {:.3} {:.3} {:.3}  rms {:.3} {:.3} {:.3} (rad/s^2, |G - G^|)",
        m.resid_max20[0], m.resid_max20[1], m.resid_max20[2], m.resid_rms20[0], m.resid_rms20[1], m.resid_rms20[2]
    );
    for ((t, d), (_, tau)) in m.min_det_upto.iter().zip(&m.max_tau_upto) {
        println!("upto_{t:>5.1}s  min|det| {d:.4}  max|tau_d| {:.1} {:.1} {:.1}", tau[0], tau[1], tau[2]);
    }
}

fn oneline(m: &Metrics) -> String {
    let mut s = String::new();
    let st = if m.settle.is_finite() { format!("{:.2}", m.settle) } else { "never".into() };
    let _ = write!(
        s,
        "settle {st} xi20 {:.2e} tau {:.0}/{:.0}/{:.0} sat1st {} {} {} mindet {:.3}@{:.1} sing {:.3} H {:.0}/{:.0}/{:.0} terrF {:.2e} terr20 {:.2e} rate {:.2} Ghat {:.1} sf {:.2} s~20 {:.1e} res20 {:.2}/{:.2}/{:.2} fin {}",
        m.max_xi_last20,
        m.max_tau_d[0],
        m.max_tau_d[1],
        m.max_tau_d[2],
        fmt_opt(m.first_sat[0]),
        fmt_opt(m.first_sat[1]),
        fmt_opt(m.first_sat[2]),
        m.min_det,
        m.t_min_det,
        m.sing_frac,
        m.max_h[0],
        m.max_h[1],
        m.max_h[2],
        m.final_terr,
        m.max_terr_last20,
        m.peak_rate,
        m.max_g_hat,
        m.sf_frac,
        m.max_s_tilde_last20,
        m.resid_max20[0],
        m.resid_max20[1],
        m.resid_max20[2],
        m.finite,
    );
    s
}

fn write_csv(o: &Opts, pp: &plant::Params, pc: &Params, path: &str) -> Result<(), String> {
    let mut out = String::from(
        "time,xi_e_norm,eta_e,tau_d1,tau_d2,tau_d3,tau_sat1,tau_sat2,tau_sat3,tau_cmg1,tau_cmg2,tau_cmg3,h1,h2,h3,det_c_theta,singular,eta1_1,eta1_2,eta1_3,p,q,r,dd1,dd2,dd3,dd4,ghat1,ghat2,ghat3,sf,s1,s2,s3,stil1,stil2,stil3\n",
    );
    let mut i = 0usize;
    let n = (o.stop / o.step).round() as usize;
    native::run_recorded(pp, pc, o.stop, o.step, o.h_max, |s| {
        if i % o.every == 0 || i == n {
            let xi = norm3(&[s.o.q_e[0], s.o.q_e[1], s.o.q_e[2]]);
            let mut row = vec![s.t, xi, s.o.q_e[3]];
            row.extend_from_slice(&s.o.tau_d);
            row.extend_from_slice(&s.o.tau_sat);
            row.extend_from_slice(&s.po.tau_cmg);
            row.extend_from_slice(&s.po.h_cmg);
            row.push(s.o.sing_measure);
            row.push(if s.o.singular { 1.0 } else { 0.0 });
            row.extend_from_slice(&s.x[I_POS..I_POS + 3]);
            row.extend_from_slice(&s.x[I_NU2..I_NU2 + 3]);
            row.extend_from_slice(&s.po.delta_dot);
            row.extend_from_slice(&s.o.g_hat);
            row.push(s.o.sf);
            row.extend_from_slice(&s.o.s);
            row.extend_from_slice(&s.o.s_tilde);
            let line: Vec<String> = row.iter().map(|v| format!("{v:e}")).collect();
            out.push_str(&line.join(","));
            out.push('\n');
        }
        i += 1;
    });
    std::fs::write(path, out).map_err(|e| format!("{path}: {e}"))
}

// ------------------------------------------------------------------------------------
// the constrained workspace

/// Extent of the constrained workspace: the set of `H(Theta theta) / J0` over the
/// connected component of `{ |det(C Theta)| > thr }` that contains `theta = 0`, sampled
/// on an `n^3` grid over `[-pi, pi]^3`. Returns `([max |h_x|, max |h_y|, max |h_z|],
/// inscribed radius = min ||h|| over the component's boundary cells)`.
fn workspace_extent(beta: f64, thr: f64, n: usize) -> ([f64; 3], f64) {
    let pi = std::f64::consts::PI;
    let g = |i: usize| -pi + 2.0 * pi * i as f64 / (n - 1) as f64;
    let idx = |i: usize, j: usize, k: usize| (i * n + j) * n + k;
    let mut ok = vec![false; n * n * n];
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                ok[idx(i, j, k)] = det_ct(beta, &[g(i), g(j), g(k)]).abs() > thr;
            }
        }
    }
    let mut seen = vec![false; n * n * n];
    let c = (n - 1) / 2;
    let mut stack = vec![(c, c, c)];
    seen[idx(c, c, c)] = true;
    let mut ext = [0.0f64; 3];
    let mut r_in = f64::INFINITY;
    while let Some((i, j, k)) = stack.pop() {
        let th = [g(i), g(j), g(k)];
        let h = law::cmg_momentum(beta, 1.0, &theta_to_delta(&th));
        for a in 0..3 {
            ext[a] = ext[a].max(h[a].abs());
        }
        let mut boundary = false;
        let nb = [(1i64, 0i64, 0i64), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)];
        for (di, dj, dk) in nb {
            let (a, b, cc) = (i as i64 + di, j as i64 + dj, k as i64 + dk);
            if a < 0 || b < 0 || cc < 0 || a >= n as i64 || b >= n as i64 || cc >= n as i64 {
                continue;
            }
            let (a, b, cc) = (a as usize, b as usize, cc as usize);
            let id = idx(a, b, cc);
            if !ok[id] {
                boundary = true;
            } else if !seen[id] {
                seen[id] = true;
                stack.push((a, b, cc));
            }
        }
        if boundary {
            r_in = r_in.min(norm3(&h));
        }
    }
    (ext, r_in)
}

/// Workspace extents along +-x, +-y, +-z (the smaller of each pair), units of J0, at det = 0.
fn workspace_axes(beta: f64) -> [f64; 3] {
    core::array::from_fn(|k| {
        let mut u = Vector3::zeros();
        u[k] = 1.0;
        ray_extent(beta, &u, 1e-9).min(ray_extent(beta, &(-u), 1e-9))
    })
}

/// `n` nearly uniform unit vectors (Fibonacci sphere).
fn sphere_dirs(n: usize) -> Vec<Vector3<f64>> {
    let ga = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let a = ga * i as f64;
            Vector3::new(r * libm::cos(a), r * libm::sin(a), z)
        })
        .collect()
}

// ------------------------------------------------------------------------------------
// the momentum budget along the desired trajectory (no controller)

/// One sample of the controller-free momentum budget.
#[derive(Clone, Copy, Debug)]
struct BudgetSample {
    t: f64,
    /// cluster momentum the trajectory requires, body frame, N m s
    h_body: [f64; 3],
    /// the same in the earth frame
    h_earth: [f64; 3],
    /// |nu_d x H|, N m
    gyro: f64,
    /// |tau_req| = |H'| (body), N m
    tau_req: f64,
    /// earth-frame impulse of the restoring moment, of the velocity-dependent
    /// hydrodynamic moments and of the disturbance d(t) since t = 0, N m s
    imp_rest: [f64; 3],
    imp_hydro: [f64; 3],
    imp_dist: [f64; 3],
}

/// The desired trajectory and the momentum the cluster must hold to follow it exactly,
/// sampled every `every` steps of `h`.
///
/// The vehicle is assumed to sit on the desired trajectory from t = 0 (q = q_d(0),
/// nu2 = nu_d(t), so nu2(0) = 0 as in the paper's runs); nu1 and eta1 follow from the
/// translational rows of M(t) [nu1'; nu2'] = [f1; f2] with nu2' = nu_d' prescribed, and
/// the cluster momentum from the rotational rows solved for the cluster's term:
///
/// `H' = K,M,N + d - nu2 x (I(t) nu2 + H) - I'(t) nu2 - M_rot(t) [nu1'; nu2']`
///
/// (body frame; `J0 C delta' = H'`), so `tau_req = -H'` is the torque the cluster must
/// exert on the vehicle. In the earth frame,
/// `d(E H)/dt = E (K,M,N + d) - d(E I nu2)/dt - E (added-mass terms)`:
/// the cluster stores the impulse of the external moments.
/// The only plant input is tau_u = 2 N.
fn ideal_budget(pp: &plant::Params, pc: &Params, stop: f64, h: f64, every: usize) -> Vec<BudgetSample> {
    // y = [eta1 (3), q (4), nu1 (3), H (3)]
    type Y = [f64; 13];
    struct Rhs {
        dy: Y,
        gyro: f64,
        tau_req: f64,
        rest: [f64; 3],
        hydro: [f64; 3],
        dist: [f64; 3],
    }
    let rhs = |t: f64, y: &Y| -> Rhs {
        let (nu_d, nu_dd) = law::reference_rate(pc, t);
        let q = [y[3], y[4], y[5], y[6]];
        let nu1 = [y[7], y[8], y[9]];
        let hb = [y[10], y[11], y[12]];
        let e = plant::rotation(&q);
        let (fx, fk) = plant::hydrodynamics(pp, &e, &nu1, &nu_d, 2.0);
        let mm = plant::mass_matrix(pp, t);
        let nu2xnu1 = cross(&nu_d, &nu1);
        // translational rows: M[0..3, 0..3] nu1' = f1 - M[0..3, 3..6] nu2'
        let mt = Matrix3::from_fn(|r, c| mm[(r, c)]);
        let mx = Matrix3::from_fn(|r, c| mm[(r, c + 3)]);
        let f1 = Vector3::new(fx[0] - pp.m * nu2xnu1[0], fx[1] - pp.m * nu2xnu1[1], fx[2] - pp.m * nu2xnu1[2]);
        let nudd = Vector3::from(nu_dd);
        let nu1d = mt.try_inverse().map(|mi| mi * (f1 - mx * nudd)).unwrap_or_else(Vector3::zeros);
        let acc = Vector6::new(nu1d[0], nu1d[1], nu1d[2], nu_dd[0], nu_dd[1], nu_dd[2]);
        let i_t = plant::inertia(pp, t);
        let di = plant::inertia_rate(pp, t);
        let d = plant::disturbance(pp, t, &nu_d);
        let l: [f64; 3] = core::array::from_fn(|k| i_t[k] * nu_d[k] + hb[k]);
        let gyro = cross(&nu_d, &l);
        let mut hd = [0.0; 3];
        for k in 0..3 {
            let inertial: f64 = (0..6).map(|c| mm[(3 + k, c)] * acc[c]).sum();
            hd[k] = fk[k] + d[k] - gyro[k] - di[k] * nu_d[k] - inertial;
        }
        let to_earth = |v: &[f64; 3]| -> [f64; 3] { core::array::from_fn(|r| (0..3).map(|c| e[r][c] * v[c]).sum()) };
        let mgh = pp.m * pp.g * pp.h_meta;
        let rest_b = [-mgh * e[2][1], mgh * e[2][0], 0.0];
        let hydro_b: [f64; 3] = core::array::from_fn(|k| fk[k] - rest_b[k]);
        let deta = to_earth(&nu1);
        let dq = law::quat_rate(&q, &nu_d);
        let mut dy = [0.0; 13];
        dy[0..3].copy_from_slice(&deta);
        dy[3..7].copy_from_slice(&dq);
        dy[7..10].copy_from_slice(&[nu1d[0], nu1d[1], nu1d[2]]);
        dy[10..13].copy_from_slice(&hd);
        Rhs {
            dy,
            gyro: norm3(&cross(&nu_d, &hb)),
            tau_req: norm3(&hd),
            rest: to_earth(&rest_b),
            hydro: to_earth(&hydro_b),
            dist: to_earth(&d),
        }
    };
    let mut y: Y = [0.0; 13];
    let q0 = law::quat_normalize_or(&pc.q_d0, [0.0, 0.0, 0.0, 1.0]);
    y[3..7].copy_from_slice(&q0);
    let n = (stop / h).round() as usize;
    let mut out = Vec::with_capacity(n / every + 2);
    let (mut ir, mut ih, mut id) = ([0.0f64; 3], [0.0f64; 3], [0.0f64; 3]);
    let mut prev: Option<Rhs> = None;
    for i in 0..=n {
        let t = i as f64 * h;
        let r0 = rhs(t, &y);
        // trapezoidal impulses
        if let Some(p) = &prev {
            for k in 0..3 {
                ir[k] += 0.5 * h * (p.rest[k] + r0.rest[k]);
                ih[k] += 0.5 * h * (p.hydro[k] + r0.hydro[k]);
                id[k] += 0.5 * h * (p.dist[k] + r0.dist[k]);
            }
        }
        if i % every == 0 || i == n {
            let hb = [y[10], y[11], y[12]];
            let e = plant::rotation(&[y[3], y[4], y[5], y[6]]);
            let he: [f64; 3] = core::array::from_fn(|r| (0..3).map(|c| e[r][c] * hb[c]).sum());
            out.push(BudgetSample {
                t,
                h_body: hb,
                h_earth: he,
                gyro: r0.gyro,
                tau_req: r0.tau_req,
                imp_rest: ir,
                imp_hydro: ih,
                imp_dist: id,
            });
        }
        if i == n {
            break;
        }
        let st = |y: &Y, k: &Y, a: f64| -> Y { core::array::from_fn(|j| y[j] + a * k[j]) };
        let k1 = r0.dy;
        let k2 = rhs(t + 0.5 * h, &st(&y, &k1, 0.5 * h)).dy;
        let k3 = rhs(t + 0.5 * h, &st(&y, &k2, 0.5 * h)).dy;
        let k4 = rhs(t + h, &st(&y, &k3, h)).dy;
        for j in 0..13 {
            y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        let qn = law::quat_normalize_or(&[y[3], y[4], y[5], y[6]], [0.0, 0.0, 0.0, 1.0]);
        y[3..7].copy_from_slice(&qn);
        prev = Some(r0);
    }
    out
}

/// Follows a momentum path `h_k = H_k / J0` with the constrained parametrisation
/// `H(Theta theta)` by Newton continuation from theta = 0 (what an exact constrained
/// steering law does). Returns the min |det(C Theta)| over the samples up to each time
/// in `stops`, or 0 from the first failure on (path leaves the component containing 0).
fn path_min_det(beta: f64, path: &[(f64, [f64; 3])], j0: f64, stops: &[f64]) -> Vec<f64> {
    let mut th = [0.0f64; 3];
    let mut min_det = det_ct(beta, &th).abs();
    let mut out = Vec::new();
    let mut si = 0;
    let mut failed = false;
    let sign0 = det_ct(beta, &th).signum();
    for &(t, hb) in path {
        while si < stops.len() && t > stops[si] + 1e-9 {
            out.push(if failed { 0.0 } else { min_det });
            si += 1;
        }
        if si >= stops.len() {
            break;
        }
        if failed {
            continue;
        }
        let target = Vector3::new(hb[0] / j0, hb[1] / j0, hb[2] / j0);
        let conv = newton_theta(beta, &mut th, &target);
        let det = det_ct(beta, &th);
        if !conv || det.signum() != sign0 {
            failed = true;
            continue;
        }
        min_det = min_det.min(det.abs());
    }
    while si < stops.len() {
        out.push(if failed { 0.0 } else { min_det });
        si += 1;
    }
    out
}

/// Least J0 (to 0.5 N m s) such that the path's min |det| over [0, T] is >= margin.
fn least_j0_path(beta: f64, path: &[(f64, [f64; 3])], margin: f64, t: f64) -> f64 {
    let ok = |j0: f64| path_min_det(beta, path, j0, &[t])[0] >= margin;
    let (mut lo, mut hi) = (1.0, 2.0);
    while !ok(hi) {
        lo = hi;
        hi *= 2.0;
        if hi > 1e5 {
            return f64::INFINITY;
        }
    }
    while hi - lo > 0.5 {
        let mid = 0.5 * (lo + hi);
        if ok(mid) { hi = mid } else { lo = mid }
    }
    hi
}

fn budget(o: &Opts) -> Result<(), String> {
    let (pp, pc) = build(o)?;
    let margin = o.margin.unwrap_or(pc.sing_eps);
    let mut stops = o.stops.clone();
    stops.sort_by(f64::total_cmp);
    let tmax = stops.iter().copied().fold(o.stop, f64::max);
    let samples = ideal_budget(&pp, &pc, tmax, o.step, 10);
    println!(
        "# Case {} (preset {}), ideal trajectory from q = q_d(0), nu = 0, H(0) = 0; margin |det(C Theta)| >= {margin:.4}",
        o.case,
        if o.preset_b { "B" } else { "A" }
    );
    println!(
        "T_s | max|H_x| | max|H_y| | max|H_z| | max||H|| | H_earth(T) | max|nu_d x H| | max|tau_req| | |imp rest| | |imp hydro| | |imp dist| | least J0"
    );
    let path: Vec<(f64, [f64; 3])> = samples.iter().map(|s| (s.t, s.h_body)).collect();
    for &t in &stops {
        let upto: Vec<_> = samples.iter().filter(|s| s.t <= t + 1e-9).collect();
        let mut mh = [0.0f64; 3];
        let (mut mn, mut mg, mut mt) = (0.0f64, 0.0f64, 0.0f64);
        for s in &upto {
            for (m, h) in mh.iter_mut().zip(&s.h_body) {
                *m = m.max(h.abs());
            }
            mn = mn.max(norm3(&s.h_body));
            mg = mg.max(s.gyro);
            mt = mt.max(s.tau_req);
        }
        let Some(last) = upto.last() else { continue };
        let he = last.h_earth;
        let j0 = least_j0_path(pp.beta, &path, margin, t);
        println!(
            "{t:.0} | {:.1} | {:.1} | {:.1} | {mn:.1} | [{:.1}, {:.1}, {:.1}] | {mg:.1} | {mt:.1} | {:.1} | {:.1} | {:.1} | {j0:.1}",
            mh[0],
            mh[1],
            mh[2],
            he[0],
            he[1],
            he[2],
            norm3(&last.imp_rest),
            norm3(&last.imp_hydro),
            norm3(&last.imp_dist)
        );
    }
    if o.j0.is_some() || !o.j0s.is_empty() {
        let list = if o.j0s.is_empty() { vec![pp.j0] } else { o.j0s.clone() };
        println!("# min |det(C Theta)| along the ideal path (0 = leaves the workspace)");
        println!("J0 | {}", stops.iter().map(|t| format!("T={t:.0}")).collect::<Vec<_>>().join(" | "));
        for j0 in list {
            let v = path_min_det(pp.beta, &path, j0, &stops);
            println!("{j0:.0} | {}", v.iter().map(|d| format!("{d:.3}")).collect::<Vec<_>>().join(" | "));
        }
    }
    Ok(())
}

fn workspace(o: &Opts) -> Result<(), String> {
    let (pp, pc) = build(o)?;
    let beta = pp.beta;
    println!("# constrained workspace, units of J0: extent of straight momentum paths from H = 0");
    println!("# followed continuously by the constrained parametrisation until |det(C Theta)| < thr");
    println!("thr | +x | -x | +y | -y | +z | -z | min over 2000 dirs (inscribed) | max over dirs");
    let dirs = sphere_dirs(2000);
    for thr in [1e-9, 0.05 * law::DET_AT_ZERO, pc.sing_eps, 0.2 * law::DET_AT_ZERO, 0.5 * law::DET_AT_ZERO] {
        let ax: Vec<f64> = (0..6)
            .map(|i| {
                let mut u = Vector3::zeros();
                u[i / 2] = if i % 2 == 0 { 1.0 } else { -1.0 };
                ray_extent(beta, &u, thr)
            })
            .collect();
        let (mut mn, mut mx) = (f64::INFINITY, 0.0f64);
        for u in &dirs {
            let r = ray_extent(beta, u, thr);
            mn = mn.min(r);
            mx = mx.max(r);
        }
        println!(
            "{thr:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {mn:.4} | {mx:.4}",
            ax[0], ax[1], ax[2], ax[3], ax[4], ax[5]
        );
    }
    println!(
        "# closed forms: along x, y: 2 cos(beta) = {:.4}; along z: 4 sin(beta) = {:.4}",
        2.0 * libm::cos(beta),
        4.0 * libm::sin(beta)
    );
    println!(
        "# grid (flood fill of |det| > thr over theta in [-pi, pi]^3): max |h_x|, |h_y|, |h_z| over the component"
    );
    for thr in [1e-6, pc.sing_eps] {
        let (e, _) = workspace_extent(beta, thr, 121);
        println!("{thr:.4} | {:.4} | {:.4} | {:.4}", e[0], e[1], e[2]);
    }
    Ok(())
}

fn j0scan(o: &Opts) -> Result<(), String> {
    let (pp0, pc0) = build(o)?;
    let margin = o.margin.unwrap_or(pc0.sing_eps);
    let mut stops = o.stops.clone();
    stops.sort_by(f64::total_cmp);
    let tmax = stops.last().copied().unwrap_or(o.stop);
    let list = if o.j0s.is_empty() { (1..=20).map(|k| 20.0 * k as f64).collect() } else { o.j0s.clone() };
    println!(
        "# Case {}: closed loop, min |det(C Theta)| over [0, T] (margin {margin:.3}), max|tau_d| per axis",
        o.case
    );
    println!(
        "J0 | {} | first<margin | settle | maxH x/y/z",
        stops.iter().map(|t| format!("T={t:.0}")).collect::<Vec<_>>().join(" | ")
    );
    for j0 in list {
        let (mut pp, mut pc) = (pp0, pc0);
        pp.j0 = j0;
        pc.j0 = j0;
        let opts = metrics::Options { margin: o.margin, stops: &stops, fill: false };
        let m = metrics::run_metrics(&pp, &pc, tmax, o.step, o.h_max, &opts);
        let cols: Vec<String> = m
            .min_det_upto
            .iter()
            .zip(&m.max_tau_upto)
            .map(|((_, d), (_, t))| format!("{d:.3} ({:.0}/{:.0}/{:.0})", t[0], t[1], t[2]))
            .collect();
        let st = if m.settle.is_finite() { format!("{:.2}", m.settle) } else { "never".into() };
        println!(
            "{j0:.0} | {} | {} | {st} | {} | {} | {:.0}/{:.0}/{:.0}{}",
            cols.join(" | "),
            fmt_opt(m.first_below_margin),
            fmt_opt(m.loss),
            fmt_opt(m.late_sat),
            m.max_h[0],
            m.max_h[1],
            m.max_h[2],
            if m.finite { "" } else { " NON-FINITE" }
        );
    }
    Ok(())
}

/// The chattering study: both cases over `phis x hysts` (docs/GAINS.md).
fn chatter(o: &Opts) -> Result<(), String> {
    println!(
        "case | phi rad/s | G_M_hyst | settle s | max xi_e last 20 s | sat frac | max|tau_d| x/y/z | TV tau_d N m/s settled / worst 4 s | TV dd_cmd rad/s2 settled / worst 4 s | sf changes | sf frac | min det"
    );
    for case in [1u8, 2] {
        for &phi in &o.phis {
            for &hy in &o.hysts {
                let mut oc = o.clone();
                oc.case = case;
                oc.sets.push(("phi".into(), phi.to_string()));
                oc.sets.push(("G_M_hyst".into(), hy.to_string()));
                let (pp, pc) = build(&oc)?;
                let opts = metrics::Options { margin: oc.margin, stops: &[], fill: false };
                let m = metrics::run_metrics(&pp, &pc, o.stop, oc.step, oc.h_max, &opts);
                let st = if m.settle.is_finite() { format!("{:.2}", m.settle) } else { "never".into() };
                println!(
                    "{case} | {phi} | {hy} | {st} | {:.2e} | {:.4} | {:.0}/{:.0}/{:.0} | {:.1} / {:.1} | {:.3} / {:.3} | {} | {:.3} | {:.3}{}",
                    m.max_xi_last20,
                    m.sat_any_frac,
                    m.max_tau_d[0],
                    m.max_tau_d[1],
                    m.max_tau_d[2],
                    m.tv_tau[0],
                    m.tv_tau[1],
                    m.tv_dd[0],
                    m.tv_dd[1],
                    m.sf_toggles,
                    m.sf_frac,
                    m.min_det,
                    if m.finite { "" } else { " NON-FINITE" }
                );
            }
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let o = match parse_args() {
        Ok(o) => o,
        Err(e) => {
            if !e.is_empty() {
                eprintln!("study: {e}");
            }
            eprintln!("usage: see the doc comment of host/src/bin/study.rs");
            return ExitCode::from(2);
        }
    };
    let r = match o.mode.as_str() {
        "run" => (|| {
            let (pp, pc) = build(&o)?;
            if let Some(path) = &o.csv {
                write_csv(&o, &pp, &pc, path)?;
            }
            if o.metrics || o.oneline || o.csv.is_none() {
                let opts = metrics::Options { margin: o.margin, stops: &o.stops, fill: o.metrics && !o.oneline };
                let m = metrics::run_metrics(&pp, &pc, o.stop, o.step, o.h_max, &opts);
                if o.oneline {
                    println!("{}", oneline(&m));
                } else {
                    print_metrics(&m, &pp, workspace_axes(pp.beta));
                }
            }
            Ok(())
        })(),
        "budget" => budget(&o),
        "workspace" => workspace(&o),
        "j0scan" => j0scan(&o),
        "chatter" => chatter(&o),
        other => Err(format!("unknown mode {other:?}")),
    };
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("study: {e}");
            ExitCode::FAILURE
        }
    }
}
