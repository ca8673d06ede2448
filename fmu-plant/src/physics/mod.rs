//! The plant's physics: a REMUS-class AUV in 6 DOF with an internal pyramid cluster of
//! four single-gimbal control moment gyros (CMGs), as specified in `docs/MODEL.md` §1
//! (the project's model document, which wins over the printed paper where they differ).
//!
//! This module is pure Rust and knows nothing about FMI. It provides
//!
//! * the right-hand side of the 17-state ODE ([`derivatives`]),
//! * the gimbal actuator model with its fault modes (dead zone, rate limit, loss of
//!   effectiveness, stuck gimbal: [`applied_rates`]),
//! * a classic fourth-order Runge-Kutta step with quaternion re-normalisation
//!   ([`rk4_step`]) and a fixed-substep driver for one communication step ([`advance`]),
//! * the quantities the paper plots ([`outputs()`]),
//! * for Model Exchange (docs/MODEL.md §1.11): the right-hand side with quaternion norm
//!   stabilisation and a latched disturbance sign ([`me_derivatives`], [`outputs_with_sign`],
//!   [`latch_sign`], [`me_event_indicators`]) and its exact directional derivatives
//!   ([`me_jvp`]), by forward-mode AD: the equations are generic over a [`Scalar`], `f64`
//!   (bit for bit the former code) or [`Dual`].
//!
//! Files (every public item is re-exported here, so paths are `physics::X`):
//! - `params.rs`: [`Params`] with its presets, [`Inputs`], the defaults;
//! - `cluster.rs`: the CMG cluster's geometry, `H(delta)`, `C(delta)`, singular measure;
//! - `hydro.rs`: hydrodynamics and restoring loads, time-varying inertia, disturbance;
//! - `rhs.rs`: the right-hand side [`derivatives`], the mass matrix and its block LU;
//! - `integrate.rs`: [`rk4_step`], [`substep_count`], [`advance`];
//! - `faults.rs`: the gimbal actuator model with its faults ([`applied_rates`]);
//! - `outputs.rs`: [`Outputs`] and [`outputs()`];
//! - `algebra.rs`: the rotation `E(q)`, Euler angles, `sign0` and small vector products;
//! - `dual.rs`: [`Scalar`] and [`Dual`], with the bit-identity argument and the derivative
//!   conventions at kinks;
//! - `me.rs`: the Model Exchange right-hand side, its derivatives and event indicators;
//! - `tests.rs`: the tests of all of the above; `me_tests.rs`: those of `dual.rs` and `me.rs`.
//!
//! # Conventions
//!
//! Body axes x forward, y starboard, z down (SNAME); earth frame NED. The quaternion is
//! `q = [xi1, xi2, xi3, eta]` with the scalar LAST, unit norm, Hamilton product, rotating
//! body to earth, so `E(q)` of (7) maps body vectors to earth vectors. SI units.
//!
//! # Determinism
//!
//! Every transcendental function (sin, cos, sincos, asin, acos, atan2) comes from `libm`, never
//! from the `f64` methods of `std`, so results are bit-identical across platforms. Only
//! IEEE-exact operations (`+ - * /`, `sqrt`, `abs`, `round`, `ceil`) use `std`. The linear
//! solve is nalgebra's LU with partial pivoting on statically sized matrices, which only
//! performs exact IEEE arithmetic (no transcendental calls) and never allocates; the hot path
//! performs the same operations on the mass matrix's non-zero blocks only and gives the same
//! bits (see `MassLu`).
//!
//! # Cost
//!
//! An RK4 step evaluates the time-dependent terms once per distinct stage time (3, and the
//! next substep reuses the last when its start time has the same bits), the gimbal-angle trig
//! once per distinct set of gimbal angles (3: stages 2 and 3 share theirs) and `sincos(beta)`
//! once per communication step; the sine and cosine of one argument come from one
//! `libm::sincos`, and `sin(w_d t)` is taken from `sin(w_i t)` when the arguments are equal.
//! All of this is bit for bit the straightforward evaluation of [`derivatives`] at every
//! stage (tests `shared_evaluation_is_bit_identical_to_the_straightforward_one` and
//! `no_fault_trajectory_is_bit_identical_to_before_the_fault_model`).
//!
//! # Robustness
//!
//! No function here panics on any input, finite or not: non-finite values simply propagate
//! as NaN/inf through the arithmetic (a singular mass matrix yields NaN accelerations), and
//! the FMI layer is expected to check the state for finiteness.

mod algebra;
mod cluster;
mod dual;
mod faults;
mod hydro;
mod integrate;
mod me;
mod outputs;
mod params;
mod rhs;

pub use algebra::*;
pub use cluster::*;
pub use dual::*;
pub use faults::*;
pub use hydro::*;
pub use integrate::*;
pub use me::*;
pub use outputs::*;
pub use params::*;
pub use rhs::*;

#[cfg(test)]
mod me_tests;
#[cfg(test)]
mod tests;

/// Number of continuous states.
///
/// Layout: `[x, y, z, xi1, xi2, xi3, eta, u, v, w, p, q, r, d1, d2, d3, d4]`, i.e.
/// position `eta1` (earth, NED), attitude quaternion (scalar last), body linear velocity
/// `nu1`, body angular velocity `nu2`, gimbal angles `delta`.
pub const NX: usize = 17;

/// Index of `x` (first of the three earth-frame position components).
pub const I_POS: usize = 0;
/// Index of `xi1` (first of the four quaternion components; `eta` is at `I_QUAT + 3`).
pub const I_QUAT: usize = 3;
/// Index of `u` (first of the three body linear velocity components).
pub const I_NU1: usize = 7;
/// Index of `p` (first of the three body angular velocity components).
pub const I_NU2: usize = 10;
/// Index of `d1` (first of the four gimbal angles).
pub const I_DELTA: usize = 13;
