//! The metrics of one native closed-loop run (definitions: `docs/GAINS.md`), the one Rust
//! metrics module: [`Metrics`], accumulated sample by sample by a [`Collector`] over the
//! [`native::Sample`]s of [`native::run_recorded`], or all at once by [`run_metrics`]. The
//! `study` tool (`src/bin/study.rs`) prints them (`--metrics`, `--oneline`) and scans them
//! (`j0scan`, `chatter`); the Python side's metrics are `auvcmg.metrics`.
//!
//! Chattering metrics ([`Metrics::tv_tau`], [`Metrics::tv_dd`]): the total variation per
//! second of `tau_d`, `sum_k sum_axes |tau_d(t_k) - tau_d(t_{k-1})| / duration` (N m/s),
//! and of the gimbal-rate command, the same over the four `delta_dot_cmd` (rad/s^2),
//! sampled at every communication step (1 ms). Reported over `[t_settle, T]` (`t_settle`
//! the settling time of `||xi_e|| < 0.01`; a step counts when it ends after `t_settle`) and
//! as the worst 4 s window `[t_i, t_i + 4]` with `t_i >= t_settle` on the sample grid.
//!
//! The workspace fill ([`Metrics::max_fill`]) needs the extent of the constrained workspace
//! along a direction, [`ray_extent`]; it and its helpers (and [`norm3`], [`cross`]) are
//! public for the study's other computations (workspace, budget, the workspace axes that
//! `--metrics` prints).

use auv_cmg_plant::physics::{self as plant, I_NU2, I_POS};
use ftceso_smc_controller::law::{self, Params, THETA};
use nalgebra::Vector3;

use crate::native::{self, Sample};

/// Euclidean norm of a 3-vector, `sqrt(a0^2 + a1^2 + a2^2)` in that order.
pub fn norm3(a: &[f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// Cross product `a x b`.
pub fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// Metrics of one run (see `docs/GAINS.md` for the definitions).
#[derive(Clone, Debug, Default)]
pub struct Metrics {
    /// time of the last sample, s
    pub run_length: f64,
    /// false if a state went non-finite (the run stopped there)
    pub finite: bool,
    /// settling time of `||xi_e|| < 0.01`: the first sample below after the last one at or
    /// above it (0 if never above, infinite if the run ends above)
    pub settle: f64,
    /// max `||xi_e||` over the last 20 s
    pub max_xi_last20: f64,
    /// `||xi_e||` at the last sample
    pub final_xi: f64,
    /// max `|tau_d|` per axis, N m
    pub max_tau_d: [f64; 3],
    /// first time `|tau_d| >= tau_max`, per axis
    pub first_sat: [Option<f64>; 3],
    /// fraction of the samples with `|tau_d| >= tau_max`, per axis
    pub sat_frac: [f64; 3],
    /// fraction of the samples with some axis saturated
    pub sat_any_frac: f64,
    /// min `|det(C Theta)|` (the controller's `sing_measure`)
    pub min_det: f64,
    /// time of [`Metrics::min_det`]
    pub t_min_det: f64,
    /// fraction of the samples the controller flags singular
    pub sing_frac: f64,
    /// first time `|det(C Theta)|` < the margin
    pub first_below_margin: Option<f64>,
    /// max `|H|` per axis (the plant's `h_cmg`), N m s
    pub max_h: [f64; 3],
    /// max `||H||`, N m s
    pub max_h_norm: f64,
    /// max over samples (every 0.25 s) of ||H|| / (J0 r(H/||H||)), r the workspace
    /// extent along the current direction (1 = on the singular boundary)
    pub max_fill: f64,
    /// max `|nu2 x H|`, N m
    pub max_gyro: f64,
    /// max |nu2 x H| after the first 10 s (past the transient)
    pub max_gyro_after10: f64,
    /// torque error `||tau_sat - tau_cmg||` at the last sample, N m
    pub final_terr: f64,
    /// max torque error over the last 20 s, N m
    pub max_terr_last20: f64,
    /// max torque error over the run, N m
    pub max_terr: f64,
    /// `||eta1(T) - eta1(0)||`, m
    pub displacement: f64,
    /// max `|delta_dot|` (the plant's gimbal rates), rad/s
    pub peak_rate: f64,
    /// fraction of the samples with some `|delta_dot_cmd|` above the plant's rate limit
    pub rate_lim_frac: f64,
    /// max `||G^||`
    pub max_g_hat: f64,
    /// mean of the switch `sf` over the samples
    pub sf_frac: f64,
    /// max `|S~|` over the last 20 s
    pub max_s_tilde_last20: f64,
    /// max `||varpi||`
    pub max_varpi: f64,
    /// observer residual |G - G^| per axis over the last 20 s: max and RMS, G from the
    /// one-step difference of S (`(S_{k+1} - S_k)/h - F_k - I0^-1 tau_obs_k`)
    pub resid_max20: [f64; 3],
    /// RMS of the observer residual per axis over the last 20 s
    pub resid_rms20: [f64; 3],
    /// first time ||xi_e|| < 0.01, and the first time after it that ||xi_e|| >= 0.01 again
    pub first_settle: Option<f64>,
    /// first time after [`Metrics::first_settle`] that `||xi_e|| >= 0.01` again
    pub loss: Option<f64>,
    /// first time after 5 s that some |tau_d| >= tau_max
    pub late_sat: Option<f64>,
    /// max `|d1 - d2 + d3 - d4|` (the controller's `constraint_err`), rad
    pub max_constraint_err: f64,
    /// turns of the horizontal path's heading (unwrapped), revolutions
    pub turns: f64,
    /// `eta1_z(T) - eta1_z(0)`, m
    pub dz: f64,
    /// min |det| over [0, T] for each requested T
    pub min_det_upto: Vec<(f64, f64)>,
    /// max `|tau_d|` per axis over `[0, T]` for each requested T
    pub max_tau_upto: Vec<(f64, [f64; 3])>,
    /// chattering (module doc): total variation per second of tau_d (N m/s) and of
    /// delta_dot_cmd (rad/s^2), `[over [t_settle, T], worst 4 s window after t_settle]`
    pub tv_tau: [f64; 2],
    /// the same for `delta_dot_cmd`, rad/s^2
    pub tv_dd: [f64; 2],
    /// start of the worst 4 s window of tau_d
    pub t_worst_tau: f64,
    /// number of changes of sf
    pub sf_toggles: usize,
}

/// Window length of the worst-window chattering metric, s.
pub const TV_WINDOW: f64 = 4.0;

/// Total variation per second over `[t_a, T]` and over the worst window `[t_i, t_i + w]`,
/// `t_i >= t_a`, from the cumulative variation `cum` at the sample times `t` (`cum[0] = 0`);
/// returns `[mean, worst, worst window start]` (NaN when `t_a` is not finite).
pub fn tv_rates(t: &[f64], cum: &[f64], t_a: f64, w: f64) -> [f64; 3] {
    let nan = f64::NAN;
    let Some(a) = t.iter().position(|&ti| ti >= t_a - 1e-9) else { return [nan; 3] };
    let last = t.len() - 1;
    if !t_a.is_finite() || a >= last {
        return [nan; 3];
    }
    let mean = (cum[last] - cum[a]) / (t[last] - t[a]);
    let (mut worst, mut at, mut j) = (f64::NAN, t[a], a);
    for i in a..=last {
        while j < last && t[j + 1] <= t[i] + w + 1e-9 {
            j += 1;
        }
        if t[j] - t[i] < w - 1e-9 {
            break; // no full window from here on
        }
        let r = (cum[j] - cum[i]) / (t[j] - t[i]);
        if worst.is_nan() || r > worst {
            worst = r;
            at = t[i];
        }
    }
    if worst.is_nan() {
        worst = mean; // the settled part is shorter than one window
    }
    [mean, worst, at]
}

/// The previous sample's `(t, S, F, tau_obs, G^)`.
type Prev = (f64, [f64; 3], [f64; 3], [f64; 3], [f64; 3]);

/// Accumulates the [`Metrics`] of a run from its samples: [`Collector::add`] at every
/// communication point, [`Collector::finish`] at the end.
pub struct Collector {
    m: Metrics,
    stop: f64,
    margin: f64,
    tau_max: f64,
    rate_max: f64,
    n: usize,
    above_pending: bool,
    ever_above: bool,
    eta0: [f64; 3],
    eta_last: [f64; 3],
    heading: Option<f64>,
    turn_acc: f64,
    prev_xy: Option<[f64; 2]>,
    stops: Vec<f64>,
    prev_t: f64,
    fill: Option<(f64, f64)>,
    i0: [f64; 3],
    obs_sat: bool,
    /// previous sample, for the observer residual
    prev: Option<Prev>,
    resid_n: f64,
    /// sample times and cumulative variation of tau_d and delta_dot_cmd, for the
    /// chattering metrics
    tv_t: Vec<f64>,
    tv_cum: [Vec<f64>; 2],
    prev_cmd: Option<([f64; 3], [f64; 4], f64)>,
}

impl Collector {
    /// A collector for a run of length `stop`: `margin` the threshold of
    /// [`Metrics::first_below_margin`], `pc` the controller's parameters (`tau_max`, `J0`,
    /// `beta`, `I0`), `rate_max` the plant's gimbal-rate limit, `stops` the windows of
    /// [`Metrics::min_det_upto`] (those up to `stop`), `fill` whether to compute
    /// [`Metrics::max_fill`] (costly).
    pub fn new(stop: f64, margin: f64, pc: &Params, rate_max: f64, stops: &[f64], fill: bool) -> Self {
        let tau_max = pc.tau_max;
        let m = Metrics { min_det: f64::INFINITY, settle: 0.0, ..Metrics::default() };
        Collector {
            m,
            stop,
            margin,
            tau_max,
            rate_max,
            n: 0,
            above_pending: false,
            ever_above: false,
            eta0: [0.0; 3],
            eta_last: [0.0; 3],
            heading: None,
            turn_acc: 0.0,
            prev_xy: None,
            stops: stops.iter().copied().filter(|&s| s <= stop + 1e-9).collect(),
            prev_t: 0.0,
            fill: if fill { Some((pc.beta, pc.j0)) } else { None },
            i0: pc.i0(),
            obs_sat: pc.observer_uses_tau_sat,
            prev: None,
            resid_n: 0.0,
            tv_t: Vec::new(),
            tv_cum: [Vec::new(), Vec::new()],
            prev_cmd: None,
        }
    }

    /// Adds the sample of the next communication point.
    pub fn add(&mut self, s: &Sample) {
        let m = &mut self.m;
        let t = s.t;
        // close the run-length windows that ended before this sample
        while let Some(&ts) = self.stops.first() {
            if t > ts + 1e-9 {
                m.min_det_upto.push((ts, m.min_det));
                m.max_tau_upto.push((ts, m.max_tau_d));
                self.stops.remove(0);
            } else {
                break;
            }
        }
        let last20 = t >= self.stop - 20.0 - 1e-9;
        let xi = norm3(&[s.o.q_e[0], s.o.q_e[1], s.o.q_e[2]]);
        if xi < 0.01 && m.first_settle.is_none() {
            m.first_settle = Some(t);
        }
        if xi >= 0.01 && m.first_settle.is_some() && m.loss.is_none() {
            m.loss = Some(t);
        }
        m.max_constraint_err = m.max_constraint_err.max(s.o.constraint_err.abs());
        if xi >= 0.01 {
            self.above_pending = true;
            self.ever_above = true;
        } else if self.above_pending {
            // the first sample below the threshold after the last one above it
            m.settle = t;
            self.above_pending = false;
        }
        if last20 {
            m.max_xi_last20 = m.max_xi_last20.max(xi);
            let st = s.o.s_tilde.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            m.max_s_tilde_last20 = m.max_s_tilde_last20.max(st);
        }
        m.final_xi = xi;
        let mut any_sat = false;
        for k in 0..3 {
            let a = s.o.tau_d[k].abs();
            m.max_tau_d[k] = m.max_tau_d[k].max(a);
            if a >= self.tau_max {
                any_sat = true;
                m.sat_frac[k] += 1.0;
                if m.first_sat[k].is_none() {
                    m.first_sat[k] = Some(t);
                }
            }
            m.max_h[k] = m.max_h[k].max(s.po.h_cmg[k].abs());
        }
        if any_sat {
            m.sat_any_frac += 1.0;
            if t > 5.0 && m.late_sat.is_none() {
                m.late_sat = Some(t);
            }
        }
        let d = s.o.sing_measure.abs();
        if d < m.min_det {
            m.min_det = d;
            m.t_min_det = t;
        }
        if d < self.margin && m.first_below_margin.is_none() {
            m.first_below_margin = Some(t);
        }
        if s.o.singular {
            m.sing_frac += 1.0;
        }
        m.max_h_norm = m.max_h_norm.max(norm3(&s.po.h_cmg));
        let nu2 = [s.x[I_NU2], s.x[I_NU2 + 1], s.x[I_NU2 + 2]];
        let gyro = norm3(&cross(&nu2, &s.po.h_cmg));
        m.max_gyro = m.max_gyro.max(gyro);
        if t > 10.0 {
            m.max_gyro_after10 = m.max_gyro_after10.max(gyro);
        }
        if let Some((beta, j0)) = self.fill
            && self.n % 250 == 0
        {
            let hn = norm3(&s.po.h_cmg);
            if hn > 1e-9 {
                let u = Vector3::from(s.po.h_cmg) / hn;
                m.max_fill = m.max_fill.max(hn / (j0 * ray_extent(beta, &u, 1e-9)));
            }
        }
        let terr = norm3(&core::array::from_fn(|k| s.o.tau_sat[k] - s.po.tau_cmg[k]));
        m.final_terr = terr;
        m.max_terr = m.max_terr.max(terr);
        if last20 {
            m.max_terr_last20 = m.max_terr_last20.max(terr);
        }
        let pr = s.po.delta_dot.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        m.peak_rate = m.peak_rate.max(pr);
        if s.o.delta_dot_cmd.iter().any(|v| v.abs() > self.rate_max) {
            m.rate_lim_frac += 1.0;
        }
        m.max_g_hat = m.max_g_hat.max(norm3(&s.o.g_hat));
        m.sf_frac += s.o.sf;
        let (dv_tau, dv_dd) = match self.prev_cmd {
            Some((pt, pd, psf)) => {
                if psf != s.o.sf {
                    m.sf_toggles += 1;
                }
                let a: f64 = (0..3).map(|k| (s.o.tau_d[k] - pt[k]).abs()).sum();
                let b: f64 = (0..4).map(|k| (s.o.delta_dot_cmd[k] - pd[k]).abs()).sum();
                (a, b)
            }
            None => (0.0, 0.0),
        };
        let c0 = self.tv_cum[0].last().copied().unwrap_or(0.0);
        let c1 = self.tv_cum[1].last().copied().unwrap_or(0.0);
        self.tv_t.push(t);
        self.tv_cum[0].push(c0 + dv_tau);
        self.tv_cum[1].push(c1 + dv_dd);
        self.prev_cmd = Some((s.o.tau_d, s.o.delta_dot_cmd, s.o.sf));
        m.max_varpi = m.max_varpi.max(norm3(&s.o.varpi));
        if let Some((tp, sp, fp, op, gp)) = self.prev
            && last20
        {
            let h = t - tp;
            for k in 0..3 {
                let g = (s.o.s[k] - sp[k]) / h - fp[k] - op[k] / self.i0[k];
                let r = (g - gp[k]).abs();
                m.resid_max20[k] = m.resid_max20[k].max(r);
                m.resid_rms20[k] += r * r;
            }
            self.resid_n += 1.0;
        }
        let tau_obs = if self.obs_sat { s.o.tau_sat } else { s.o.tau_d };
        self.prev = Some((t, s.o.s, s.o.f, tau_obs, s.o.g_hat));
        let eta = [s.x[I_POS], s.x[I_POS + 1], s.x[I_POS + 2]];
        if self.n == 0 {
            self.eta0 = eta;
        }
        // heading of the horizontal path, unwrapped (Case 2's spiral)
        if let Some(p) = self.prev_xy {
            let (dx, dy) = (eta[0] - p[0], eta[1] - p[1]);
            if (dx * dx + dy * dy).sqrt() > 1e-6 {
                let a = libm::atan2(dy, dx);
                if let Some(h) = self.heading {
                    let mut da = a - h;
                    while da > std::f64::consts::PI {
                        da -= 2.0 * std::f64::consts::PI;
                    }
                    while da < -std::f64::consts::PI {
                        da += 2.0 * std::f64::consts::PI;
                    }
                    self.turn_acc += da;
                }
                self.heading = Some(a);
                self.prev_xy = Some([eta[0], eta[1]]);
            }
        } else {
            self.prev_xy = Some([eta[0], eta[1]]);
        }
        self.eta_last = eta;
        self.prev_t = t;
        self.n += 1;
    }

    /// The metrics of the samples added; `finite` false if the run stopped on a
    /// non-finite state.
    pub fn finish(mut self, finite: bool) -> Metrics {
        let n = self.n.max(1) as f64;
        let m = &mut self.m;
        for &ts in &self.stops {
            m.min_det_upto.push((ts, m.min_det));
            m.max_tau_upto.push((ts, m.max_tau_d));
        }
        m.run_length = self.prev_t;
        m.finite = finite;
        if self.above_pending {
            m.settle = f64::INFINITY;
        } else if !self.ever_above {
            m.settle = 0.0;
        }
        for k in 0..3 {
            m.sat_frac[k] /= n;
        }
        m.sat_any_frac /= n;
        m.sing_frac /= n;
        m.rate_lim_frac /= n;
        m.sf_frac /= n;
        for k in 0..3 {
            m.resid_rms20[k] = (m.resid_rms20[k] / self.resid_n.max(1.0)).sqrt();
        }
        let d: [f64; 3] = core::array::from_fn(|k| self.eta_last[k] - self.eta0[k]);
        m.displacement = norm3(&d);
        m.turns = self.turn_acc / (2.0 * std::f64::consts::PI);
        m.dz = d[2];
        let [a, b, at] = tv_rates(&self.tv_t, &self.tv_cum[0], m.settle, TV_WINDOW);
        m.tv_tau = [a, b];
        m.t_worst_tau = at;
        let [a, b, _] = tv_rates(&self.tv_t, &self.tv_cum[1], m.settle, TV_WINDOW);
        m.tv_dd = [a, b];
        self.m
    }
}

/// What [`run_metrics`] measures besides the fixed metrics.
#[derive(Clone, Copy, Debug, Default)]
pub struct Options<'a> {
    /// threshold of [`Metrics::first_below_margin`] on `|det(C Theta)|` (`None`: the
    /// controller's `sing_eps`)
    pub margin: Option<f64>,
    /// run lengths of the windows of [`Metrics::min_det_upto`] and [`Metrics::max_tau_upto`]
    pub stops: &'a [f64],
    /// compute [`Metrics::max_fill`] (a workspace extent every 0.25 s: costly)
    pub fill: bool,
}

/// The metrics of the closed loop of `pp` and `pc` over `[0, stop]` with communication
/// step `step` and plant step bound `h_max` ([`native::run_recorded`]).
pub fn run_metrics(pp: &plant::Params, pc: &Params, stop: f64, step: f64, h_max: f64, opts: &Options) -> Metrics {
    let margin = opts.margin.unwrap_or(pc.sing_eps);
    let mut c = Collector::new(stop, margin, pc, pp.rate_max.abs(), opts.stops, opts.fill);
    let ok = native::run_recorded(pp, pc, stop, step, h_max, |s| c.add(s));
    c.finish(ok)
}

// ------------------------------------------------------------------------------------
// the constrained workspace (for `max_fill`)

/// `delta = Theta theta`.
pub fn theta_to_delta(th: &[f64; 3]) -> [f64; 4] {
    core::array::from_fn(|i| (0..3).map(|k| THETA[i][k] * th[k]).sum())
}

/// `det(C Theta)` at `delta = Theta theta`.
pub fn det_ct(beta: f64, th: &[f64; 3]) -> f64 {
    let c = law::cmg_jacobian(beta, &theta_to_delta(th));
    law::reduced_jacobian(&c).determinant()
}

/// Newton solve of `H(Theta theta) / J0 = target` from `th` (in place). Returns false if
/// it does not converge to 1e-12 in 30 iterations (or the Jacobian is singular).
pub fn newton_theta(beta: f64, th: &mut [f64; 3], target: &Vector3<f64>) -> bool {
    for _ in 0..30 {
        let d = theta_to_delta(th);
        let r = target - Vector3::from(law::cmg_momentum(beta, 1.0, &d));
        if r.norm() < 1e-12 {
            return true;
        }
        let a = law::reduced_jacobian(&law::cmg_jacobian(beta, &d));
        let Some(inv) = a.try_inverse() else { return false };
        let dt = inv * r;
        // damp large steps: paths are sampled finely, so a large step means a fold
        let s = if dt.norm() > 0.2 { 0.2 / dt.norm() } else { 1.0 };
        for k in 0..3 {
            th[k] += s * dt[k];
        }
    }
    false
}

/// Extent of the constrained workspace along the unit direction `u` (units of J0): the
/// largest `s` such that the straight momentum path `h = r u`, `0 <= r <= s`, followed
/// continuously from theta = 0 by the constrained parametrisation (an exact steering
/// law), keeps `|det(C Theta)| >= thr`. Resolution 1e-4 J0.
pub fn ray_extent(beta: f64, u: &Vector3<f64>, thr: f64) -> f64 {
    let mut th = [0.0f64; 3];
    let sign0 = det_ct(beta, &th).signum();
    let mut s = 0.0;
    let ds = 2e-3;
    let ok_at = |th: &mut [f64; 3], r: f64| -> bool {
        newton_theta(beta, th, &(u * r)) && {
            let d = det_ct(beta, th);
            d.signum() == sign0 && d.abs() >= thr
        }
    };
    loop {
        let mut t2 = th;
        if s > 5.0 || !ok_at(&mut t2, s + ds) {
            break;
        }
        th = t2;
        s += ds;
    }
    // refine inside [s, s + ds]
    let (mut lo, mut hi) = (s, s + ds);
    while hi - lo > 1e-4 {
        let mid = 0.5 * (lo + hi);
        let mut t2 = th;
        if ok_at(&mut t2, mid) { lo = mid } else { hi = mid }
    }
    lo
}
