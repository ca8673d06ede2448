//! The FTCESO (22) ([`observer_rates`]).

use super::*;

/// FTCESO (22) right-hand side. `drive = I0^-1 tau_obs + F` is the known part of
/// `S'`. Returns `(S^', G^')`.
pub fn observer_rates(
    p: &Params,
    s: &[f64; 3],
    s_hat: &[f64; 3],
    g_hat: &[f64; 3],
    drive: &[f64; 3],
) -> ([f64; 3], [f64; 3]) {
    let [a1, _, b1, _] = p.observer_exponents();
    let mut ds = [0.0; 3];
    let mut dg = [0.0; 3];
    for i in 0..3 {
        let e = s[i] - s_hat[i];
        let sg = sgmf(e, p.l1, p.l2);
        let [[sa1, sa2], [sb1, sb2]] = sig_and_double(e, [a1, b1]);
        ds[i] = drive[i] + g_hat[i] + p.g1 * (sa1 + sb1) + p.g2 * sg;
        dg[i] = p.g3 * (sa2 + sb2) + p.g4 * sg;
    }
    (ds, dg)
}
