"""The ten figures of a closed-loop run (`auvcmg.run_case`; the paper's Figs. 3-12 for
Case 1, 13-22 for Case 2; README.md lists the file names).

Wherever a figure shows a tracked quantity it draws the reference beside it, in the same
colour per axis: the actual as a wide pale line, the reference dashed on top (so both stay
visible where they coincide). Tracked here:

- the attitude (fig. 3 / 13): the plant's Euler angles `euler` against those of the
  controller's `q_d` (same convention, `auvcmg.attitude.euler_zyx`), both unwrapped
  (`auvcmg.attitude.unwrap_tracked`);
- the body rates (fig. 5 / 15, beside the rate error): `nu2` against `nu_d`;
- the sliding variable (fig. 6 / 16): `S` against the observer's estimate `S_hat`;
- the torque (fig. 7 / 17): the cluster's `tau_cmg` against the saturated `tau_sat` it tracks,
  and the law's unsaturated `tau_d` dotted;
- the gimbal rates (fig. 9 / 19): the applied `delta_dot` against the command `delta_dot_cmd`.
"""

import os

import numpy as np

from .attitude import euler_zyx, unwrap_tracked

# The controller's torque bound per axis (parameter tau_max, default of both cases, N m).
TAU_MAX = 100.0
AXIS_COLOURS = ("C0", "C1", "C2", "C3")
ACTUAL = dict(lw=2.6, alpha=0.45)
REFERENCE = dict(lw=1.2, ls="--")


def vec(res, prefix, n):
    """Columns `prefix[1]` ... `prefix[n]` of the results as an (samples, n) array."""
    return np.stack([res[f"{prefix}[{i + 1}]"] for i in range(n)], axis=1)


def tracked_attitude(res):
    """Unwrapped actual and desired Euler angles (rad), each (samples, 3): the plant's
    `euler` and `euler_zyx` of the controller's `q_d`, through `unwrap_tracked`."""
    return unwrap_tracked(vec(res, "plant.euler", 3), euler_zyx(vec(res, "ctrl.q_d", 4)))


def plots(res, out, case):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = res["time"]
    first = 3 if case == 1 else 13
    figs = []

    def finish(ax, title, ylabel, ncol=1):
        ax.set_title(title)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8, ncol=ncol)

    def lines(ax, y, labels):
        for i, lab in enumerate(labels):
            ax.plot(t, y[:, i], color=AXIS_COLOURS[i], label=lab, lw=1.2)

    def tracked(ax, actual, reference, labels, ref_labels, extra=None, extra_labels=None):
        """Per axis i, one colour: the actual wide and pale, the reference dashed, and an
        optional third series dotted."""
        for i, (lab, ref_lab) in enumerate(zip(labels, ref_labels)):
            c = AXIS_COLOURS[i]
            ax.plot(t, actual[:, i], color=c, label=lab, **ACTUAL)
            ax.plot(t, reference[:, i], color=c, label=ref_lab, **REFERENCE)
            if extra is not None:
                ax.plot(t, extra[:, i], color=c, label=extra_labels[i], lw=1.0, ls=":")

    def tracked_and_error(actual, reference, labels, ref_labels, title, error, error_labels, error_title, name):
        """Two panels in rad/s: a tracked quantity beside its reference, and the error."""
        fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
        tracked(axes[0], actual, reference, labels, ref_labels)
        finish(axes[0], title, "rad/s", ncol=3)
        lines(axes[1], error, error_labels)
        finish(axes[1], error_title, "rad/s")
        fig.tight_layout()
        figs.append((name, fig))

    def path_3d(p, labels, title, name, invert_z=False):
        fig = plt.figure(figsize=(6.5, 6))
        ax = fig.add_subplot(projection="3d")
        ax.plot(p[:, 0], p[:, 1], p[:, 2])
        ax.set_xlabel(labels[0])
        ax.set_ylabel(labels[1])
        ax.set_zlabel(labels[2])
        if invert_z:
            ax.invert_zaxis()
        ax.set_title(title)
        fig.tight_layout()
        figs.append((name, fig))

    n = first
    euler, euler_d = (np.degrees(a) for a in tracked_attitude(res))
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    tracked(axes[0], euler, euler_d, ["phi", "theta", "psi"], ["phi_d", "theta_d", "psi_d"])
    finish(axes[0], "Attitude, Euler ZYX, unwrapped\n(dashed: desired from q_d, on the turn the vehicle ends on)", "deg",
           ncol=3)
    eta1 = vec(res, "plant.eta1", 3)
    lines(axes[1], eta1, ["x (north)", "y (east)", "z (down)"])
    finish(axes[1], "Position", "m")
    fig.tight_layout()
    figs.append((f"fig{n:02d}_attitude_position", fig))
    n += 1

    fig, ax = plt.subplots(figsize=(8, 4.5))
    lines(ax, vec(res, "ctrl.q_e", 4), ["xi_e1", "xi_e2", "xi_e3", "eta_e"])
    finish(ax, "Quaternion error q_e", "-")
    fig.tight_layout()
    figs.append((f"fig{n:02d}_quaternion_error", fig))
    n += 1

    tracked_and_error(vec(res, "plant.nu2", 3), vec(res, "ctrl.nu_d", 3), ["p", "q", "r"], ["p_d", "q_d", "r_d"],
                      "Body rates nu2 (dashed: desired nu_d)", vec(res, "ctrl.nu_e", 3), ["p_e", "q_e", "r_e"],
                      "Angular-velocity error nu_e", f"fig{n:02d}_rate_error")
    n += 1

    s = vec(res, "ctrl.s", 3)
    sh = vec(res, "ctrl.s_hat", 3)
    tracked_and_error(s, sh, [f"S{i + 1}" for i in range(3)], [f"S^{i + 1}" for i in range(3)],
                      "Sliding variable S (dashed: observer estimate S^)", s - sh,
                      [f"S{i + 1} - S^{i + 1}" for i in range(3)], "Observer estimation error S - S^",
                      f"fig{n:02d}_sliding_and_estimation_error")
    n += 1

    taud = vec(res, "ctrl.tau_d", 3)
    taus = vec(res, "ctrl.tau_sat", 3)
    tcmg = vec(res, "plant.tau_cmg", 3)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    tracked(ax, tcmg, taus, [f"tau_cmg{i + 1}" for i in range(3)], [f"tau_sat{i + 1}" for i in range(3)],
            taud, [f"tau_d{i + 1}" for i in range(3)])
    for b in (-TAU_MAX, TAU_MAX):
        ax.axhline(b, color="k", ls="-.", lw=0.8)
    finish(ax, "Torque tau_cmg, its desired tau_sat (dashed), the law's tau_d (dotted)\n"
               "and the bound tau_max (black dash-dot)", "N m", ncol=3)
    fig.tight_layout()
    figs.append((f"fig{n:02d}_desired_torque", fig))
    n += 1

    fig, ax = plt.subplots(figsize=(8, 4.5))
    lines(ax, taus - tcmg, ["x", "y", "z"])
    finish(ax, "Torque transformation error tau_sat - tau_cmg", "N m")
    fig.tight_layout()
    figs.append((f"fig{n:02d}_torque_error", fig))
    n += 1

    fig, ax = plt.subplots(figsize=(8, 4.5))
    tracked(ax, vec(res, "plant.delta_dot", 4), vec(res, "ctrl.delta_dot_cmd", 4),
            [f"d{i + 1}'" for i in range(4)], [f"d{i + 1}'_cmd" for i in range(4)])
    finish(ax, "Gimbal rates (dashed: command delta_dot_cmd)", "rad/s", ncol=4)
    fig.tight_layout()
    figs.append((f"fig{n:02d}_gimbal_rates", fig))
    n += 1

    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(t, res["ctrl.sing_measure"], color="C0", label="det(C Theta) (steering)", lw=1.2)
    ax.plot(t, res["plant.sing_measure"], color="C1", label="det(C C^T) (cluster)", lw=1.2)
    finish(ax, "Singular measures", "-")
    fig.tight_layout()
    figs.append((f"fig{n:02d}_singular_measure", fig))
    n += 1

    path_3d(vec(res, "plant.h_cmg", 3), ["Hx (N m s)", "Hy (N m s)", "Hz (N m s)"], "CMG momentum path",
            f"fig{n:02d}_momentum_path")
    n += 1
    path_3d(eta1, ["x north (m)", "y east (m)", "z down (m)"], "Path in space", f"fig{n:02d}_path_3d", invert_z=True)
    for name, fig in figs:
        fig.savefig(os.path.join(out, name + ".png"), dpi=110)
        plt.close(fig)
    return [name + ".png" for name, _ in figs]
