"""Attitude helpers for the figures: the plant's Euler angles of a quaternion, and unwrapped
actual and desired angles drawn on the same turn.

`euler_zyx` is the plant's output `euler[1..3]` (docs/MODEL.md §1.4, eq. (11);
fmu-plant/src/physics/algebra.rs `rotation` and `euler_from_rotation`) written with numpy,
operation for operation: for `q = [xi1, xi2, xi3, eta]` (scalar last, Hamilton, body to
earth), with `E` the rotation matrix of (7),

    phi   = atan2(E32, E33)
    theta = -asin(clamp(E31, -1, 1))   (the clamp guards against rounding)
    psi   = atan2(E21, E11)

ZYX (yaw, then pitch, then roll), angles in radians: phi and psi in (-pi, pi], theta in
[-pi/2, pi/2]. `q` is used as given, not normalised, as the plant does (its state and the
controller's `q_d` are unit quaternions). Near theta = +-90 deg (E31 = -+1) phi and psi are
those of atan2 of two small numbers, as the plant's; neither case comes near it.
"""

import numpy as np

TWO_PI = 2.0 * np.pi


def rotation(q):
    """E(q) of (7) for quaternions `q` of shape (..., 4), scalar last: shape (..., 3, 3)."""
    q = np.asarray(q, dtype=float)
    x1, x2, x3, eta = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack([
        np.stack([1.0 - 2.0 * (x2 * x2 + x3 * x3), 2.0 * (x1 * x2 - x3 * eta), 2.0 * (x1 * x3 + x2 * eta)], -1),
        np.stack([2.0 * (x1 * x2 + x3 * eta), 1.0 - 2.0 * (x1 * x1 + x3 * x3), 2.0 * (x2 * x3 - x1 * eta)], -1),
        np.stack([2.0 * (x1 * x3 - x2 * eta), 2.0 * (x2 * x3 + x1 * eta), 1.0 - 2.0 * (x1 * x1 + x2 * x2)], -1),
    ], -2)


def euler_zyx(q):
    """The plant's `euler[1..3]` = [phi, theta, psi] (rad) of quaternions `q` (..., 4),
    scalar last: shape (..., 3). See the module doc."""
    e = rotation(q)
    return np.stack([np.arctan2(e[..., 2, 1], e[..., 2, 2]),
                     -np.arcsin(np.clip(e[..., 2, 0], -1.0, 1.0)),
                     np.arctan2(e[..., 1, 0], e[..., 0, 0])], -1)


def unwrap_tracked(actual, desired):
    """Unwrapped angles (rad, shape (n, k), one column per axis) of a tracked attitude.

    Both series are unwrapped along time (np.unwrap: no step above pi between samples, so a
    +180 -> -180 deg wrap becomes the motion it is). Each is continuous from its first
    sample, but an Euler angle is only defined modulo 2 pi, and the two series need not end
    on the same turn: the law drives eta_e to +1, which can take the long way round (Case 1
    rolls from 0 to +335 deg to meet a desired roll of -25 deg). The desired column is
    therefore shifted by the whole number of turns that puts it within pi of the actual at
    the last sample: converged tracking reads as converged, and the gap at the start is the
    rotation the vehicle really made. Returns (actual, desired)."""
    a = np.unwrap(np.asarray(actual, dtype=float), axis=0)
    d = np.unwrap(np.asarray(desired, dtype=float), axis=0)
    if len(a):
        d = d + TWO_PI * np.round((a[-1] - d[-1]) / TWO_PI)
    return a, d
