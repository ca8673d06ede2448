//! The gimbal actuator model with its fault modes (docs/MODEL.md §1.8): rate limit, dead
//! zone, loss of effectiveness, stuck gimbal ([`applied_rates`]).

use super::*;

/// Clamp the commanded gimbal rates to `[-rate_max, rate_max]` per gimbal.
///
/// The command is the input held over the whole communication step (zero-order hold), so
/// the clamped rate, and with it `delta'`, is constant inside a step and the same at all
/// four RK4 stages. `|rate_max|` is used, so a negative limit acts as its magnitude; a NaN
/// limit or command yields NaN rates.
///
/// Generic over the scalar (the limit is a parameter): at `|cmd| = rate_max` exactly the
/// command passes through, so a [`Dual`] tangent there has slope 1 (see `clamp_nopanic`);
/// beyond the limit the slope is 0.
pub fn clamp_rates<S: Scalar>(rate_max: f64, cmd: &[S; 4]) -> [S; 4] {
    let lim = rate_max.abs();
    let mut out = [S::c(0.0); 4];
    for (o, &c) in out.iter_mut().zip(cmd) {
        *o = if lim.is_nan() { S::c(f64::NAN) } else { clamp_nopanic(c, -lim, lim) };
    }
    out
}

/// The dead-zone nonlinearity in its standard continuous form, per gimbal:
///
/// ```text
/// dz(c) = 0                    for |c| <= d
///       = c - sign(c) d        for |c| >  d,      d = |dead_zone|
/// ```
///
/// so the characteristic is continuous (no jump of `d` at the edge of the band) and has
/// slope 1 outside it. Inside the band the result is a zero with the sign of `c`, so
/// `d = 0` returns every command bit for bit (including `-0.0`). A NaN command or a NaN
/// `dead_zone` yields NaN; an infinite command stays infinite (the clamp then limits it).
///
/// Generic over the scalar (the dead zone is a parameter; the branches compare the real
/// part): at the edge `|cmd| = d > 0` the command is inside the band, so a [`Dual`] tangent
/// there is 0; outside the band the slope is 1; with `d = 0` the slope is 1 everywhere.
pub fn apply_dead_zone<S: Scalar>(dead_zone: f64, cmd: &[S; 4]) -> [S; 4] {
    let d = dead_zone.abs();
    cmd.map(|c| {
        // No dead zone: the identity, slope 1 also at a zero command (the band below is then
        // the single point 0, and its slope 0 would be wrong there). The values are bit for
        // bit those of the branches below with d = 0 (a zero keeps its sign, c - 0 = c).
        if d == 0.0 {
            c
        } else if c.re().abs() <= d {
            S::c(0.0_f64.copysign(c.re()))
        } else if c.re() > 0.0 {
            c - S::c(d)
        } else {
            c + S::c(d) // c < 0, or NaN (c or d), which propagates
        }
    })
}

/// The gimbal rates the actuators actually apply for the command `cmd`, in this order:
///
/// 1. dead zone ([`apply_dead_zone`] with `p.dead_zone`): `r1 = dz(cmd)`;
/// 2. rate limit ([`clamp_rates`] with `p.rate_max`): `r2 = clamp(r1, -rate_max, rate_max)`;
/// 3. loss of effectiveness: `r3 = effectiveness .* r2` (elementwise, as given);
/// 4. stuck gimbals: `r4[i] = 0` where `stuck[i]`, whatever the command (even NaN).
///
/// The dead zone acts on the command before the limit (the servo does not react to
/// small commands; a large command still drives the gimbal at `rate_max`), and the
/// effectiveness scales the achieved rate, so a gimbal with effectiveness `e` never
/// exceeds `e rate_max`. With the no-fault values (`dead_zone = 0`, `effectiveness = 1`,
/// no gimbal stuck) the result equals [`clamp_rates`] bit for bit: `dz` is then the
/// identity, `1.0 * r` is exact, and no entry is replaced.
///
/// The command is held over the communication step, so the applied rates are constant
/// inside a step, and the same at all four RK4 stages; changing a fault parameter
/// between steps (fault injection) takes effect from the next step on.
///
/// Generic over the scalar (the fault parameters are constants); see [`apply_dead_zone`] and
/// [`clamp_rates`] for the slopes at their edges.
pub fn applied_rates<S: Scalar>(p: &Params, cmd: &[S; 4]) -> [S; 4] {
    let r = clamp_rates(p.rate_max, &apply_dead_zone(p.dead_zone, cmd));
    core::array::from_fn(|i| if p.stuck[i] { S::c(0.0) } else { S::c(p.effectiveness[i]) * r[i] })
}
