"""The paper's figures for the P1-optimal and P2-optimal motions.

    python -m jdt.figures DIR [--policy-p1 FILE] [--policy-p2 FILE]

reads DIR/policy-P1.jdtp and DIR/policy-P2.jdtp (as written by
./tools/paper), traces both from the problem's start and writes PNG files
into DIR; prints the list of files written.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path as FsPath
from typing import Dict, List

import numpy as np

from .errors import JdtError
from .policy import Policy, Trajectory

_JOINTS = ("joint 1", "joint 2", "joint 3")
_COLORS = ("tab:blue", "tab:orange", "tab:green")
_NAMES = {"P1": "P1-optimal (min |tau_d|^2)", "P2": "P2-optimal (min |tau|^2)"}


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _grid_text(tr: Trajectory) -> str:
    g = tr.problem.grid
    return (f"grid {g.theta3.n} x {g.dtheta3.n} nodes x {g.stages} stages, "
            f"{g.tau3.n} controls, {tr.problem.interp} lookup, {tr.problem.path.profile} profile")


def fig_tip(tr: Trajectory, out: FsPath) -> FsPath:
    """Fig. 2: the tip's position, velocity and acceleration along the line."""
    plt = _plt()
    p = tr.problem.path
    x, xd, xdd = p.eval(tr.t)
    u = np.subtract(p.end, p.start)
    L = float(np.hypot(*u))
    u = u / L
    fig, ax = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    ax[0].plot(tr.t, (x - p.start) @ u, label="commanded")
    ax[0].plot(tr.t, (tr.tip - p.start) @ u, "--", label="traced motion (FK)")
    ax[0].set_ylabel("distance along the line (m)")
    ax[0].legend()
    ax[1].plot(tr.t, xd @ u)
    ax[1].set_ylabel("tip speed (m/s)")
    ax[2].plot(tr.t, xdd @ u)
    ax[2].set_ylabel("tip acceleration (m/s^2)")
    ax[2].set_xlabel("time (s)")
    fig.suptitle(f"Fig. 2: tip along the straight line ({L:.4f} m in {p.duration} s, "
                 f"{p.profile} profile)")
    for a in ax:
        a.grid(alpha=0.3)
    return _save(fig, out / "fig2_tip_profile.png")


def fig_torques(tr: Trajectory, crit: str, number: str, out: FsPath) -> FsPath:
    """Figs 3ab / 5ab: joint torques and joint disturbance torques."""
    plt = _plt()
    fig, ax = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    for j in range(3):
        ax[0].plot(tr.t, tr.tau[:, j], color=_COLORS[j], label=f"tau{j + 1}")
        ax[1].plot(tr.t, tr.tau_d[:, j], color=_COLORS[j], label=f"tau_d{j + 1}")
    ax[0].set_ylabel("joint torque (N m)")
    ax[0].set_title("(a) joint torques")
    ax[1].set_ylabel("joint disturbance torque (N m)")
    ax[1].set_title("(b) joint disturbance torques")
    ax[1].set_xlabel("time (s)")
    for a in ax:
        a.legend(loc="best")
        a.grid(alpha=0.3)
    fig.suptitle(f"Fig. {number}ab: {_NAMES[crit]}\n{_grid_text(tr)}", fontsize=10)
    return _save(fig, out / f"fig{number}ab_torques_{crit}.png")


def fig_criteria(tr: Trajectory, crit: str, number: str, out: FsPath) -> FsPath:
    """Figs 3c / 5c: P1 and P2 over time along one motion."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(tr.t, tr.P1, label="P1 = |tau_d|^2")
    ax.plot(tr.t, tr.P2, label="P2 = |tau|^2")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("criterion (N^2 m^2)")
    ax.set_title(f"Fig. {number}c: {_NAMES[crit]}\n{_grid_text(tr)}", fontsize=10)
    ax.text(0.02, 0.95, f"peak P1 = {tr.summary['peak_P1']:.4g}\npeak P2 = "
            f"{tr.summary['peak_P2']:.4g}", transform=ax.transAxes, va="top",
            bbox=dict(boxstyle="round", fc="white", alpha=0.8))
    ax.legend(loc="upper right")
    ax.grid(alpha=0.3)
    return _save(fig, out / f"fig{number}c_criteria_{crit}.png")


def fig_p1_both(trs: Dict[str, Trajectory], out: FsPath) -> FsPath:
    """P1 over time under both criteria, with the peak ratio."""
    plt = _plt()
    fig, ax = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    ratio = trs["P2"].summary["peak_P1"] / trs["P1"].summary["peak_P1"]
    for crit, style in (("P1", "-"), ("P2", "--")):
        for a in ax:
            a.plot(trs[crit].t, trs[crit].P1, style, label=f"along the {_NAMES[crit]} motion")
    ax[1].set_yscale("log")
    # the last row is the arm at rest (P1 ~ 0): keep it from squashing the scale
    body = np.concatenate([trs[c].P1[:-1] for c in trs])
    ax[1].set_ylim(bottom=max(np.percentile(body[body > 0], 1) / 3, 1e-3))
    ax[0].set_ylabel("P1 = |tau_d|^2 (N^2 m^2)")
    ax[1].set_ylabel("P1 (log scale)")
    ax[1].set_xlabel("time (s)")
    ax[0].set_title(f"peak P1: {trs['P1'].summary['peak_P1']:.4g} along the P1-optimal motion, "
                    f"{trs['P2'].summary['peak_P1']:.4g} along the P2-optimal one: "
                    f"ratio {ratio:.1f}", fontsize=9)
    for a in ax:
        a.legend(loc="center right", fontsize=8)
        a.grid(alpha=0.3)
    fig.suptitle("Joint disturbance P1 over time: Figs 3c and 5c compared\n"
                 + _grid_text(trs["P1"]), fontsize=10)
    return _save(fig, out / "fig3c5c_P1_both.png")


def _joints(tr: Trajectory, k: int) -> np.ndarray:
    l = tr.problem.robot.lengths
    phi = np.cumsum(tr.theta[k])
    pts = [np.zeros(2)]
    for i in range(3):
        pts.append(pts[-1] + l[i] * np.array([math.cos(phi[i]), math.sin(phi[i])]))
    return np.array(pts)


def fig_sticks(trs: Dict[str, Trajectory], out: FsPath) -> FsPath:
    """Figs 4 and 6: the arm as stick figures along both motions."""
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(11, 5.5), sharex=True, sharey=True)
    for ax, (crit, number) in zip(axes, (("P1", "4"), ("P2", "6"))):
        tr = trs[crit]
        n = len(tr)
        ks = np.linspace(0, n - 1, 16).round().astype(int)
        cmap = plt.get_cmap("viridis")
        for m, k in enumerate(ks):
            j = _joints(tr, k)
            ax.plot(j[:, 0], j[:, 1], "-o", color=cmap(m / (len(ks) - 1)), ms=3, lw=1.5,
                    label=f"t = {tr.t[k]:.2f} s" if m in (0, len(ks) - 1) else None)
        p = tr.problem.path
        ax.plot([p.start[0], p.end[0]], [p.start[1], p.end[1]], "r-", lw=2.5, alpha=0.5,
                label="tip line")
        ax.plot(0, 0, "ks", ms=8)
        ax.set_aspect("equal")
        ax.set_title(f"Fig. {number}: {_NAMES[crit]}", fontsize=10)
        ax.set_xlabel("x (m)")
        ax.grid(alpha=0.3)
        ax.legend(loc="lower left", fontsize=8)
    axes[0].set_ylabel("y (m)")
    fig.suptitle("Arm along the motion, 16 snapshots from dark (t = 0) to light (t = T)\n"
                 + _grid_text(trs["P1"]), fontsize=10)
    return _save(fig, out / "fig4_6_stick_figures.png")


def fig_velocities(trs: Dict[str, Trajectory], out: FsPath) -> FsPath:
    """Fig. 7: joint velocities of both motions."""
    plt = _plt()
    fig, ax = plt.subplots(2, 1, figsize=(7, 7), sharex=True, sharey=True)
    for a, crit, tag in ((ax[0], "P2", "(a)"), (ax[1], "P1", "(b)")):
        tr = trs[crit]
        for j in range(3):
            a.plot(tr.t, tr.dtheta[:, j], color=_COLORS[j], label=f"dtheta{j + 1}")
        a.set_title(f"{tag} {_NAMES[crit]}: max |dtheta| = "
                    f"{max(tr.summary['max_abs_dtheta']):.3f} rad/s", fontsize=10)
        a.set_ylabel("joint velocity (rad/s)")
        a.legend(loc="best")
        a.grid(alpha=0.3)
    ax[1].set_xlabel("time (s)")
    fig.suptitle("Fig. 7: joint velocities\n" + _grid_text(trs["P1"]), fontsize=10)
    return _save(fig, out / "fig7_joint_velocities.png")


def _save(fig, path: FsPath) -> FsPath:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    _plt().close(fig)
    return path


def draw_all(trs: Dict[str, Trajectory], out: FsPath) -> List[FsPath]:
    """Every figure for the P1- and P2-optimal trajectories; returns the files."""
    out.mkdir(parents=True, exist_ok=True)
    files = [fig_tip(trs["P1"], out)]
    for crit, number in (("P1", "3"), ("P2", "5")):
        files.append(fig_torques(trs[crit], crit, number, out))
        files.append(fig_criteria(trs[crit], crit, number, out))
    files += [fig_p1_both(trs, out), fig_sticks(trs, out), fig_velocities(trs, out)]
    return files


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m jdt.figures", description=__doc__.split("\n")[0])
    ap.add_argument("dir", type=FsPath, help="output directory (and policies, by default)")
    ap.add_argument("--policy-p1", type=FsPath)
    ap.add_argument("--policy-p2", type=FsPath)
    a = ap.parse_args(argv)
    trs = {}
    for crit, given in (("P1", a.policy_p1), ("P2", a.policy_p2)):
        try:
            with Policy.open(given or a.dir / f"policy-{crit}.jdtp") as pol:
                if pol.problem.criterion != crit:
                    print(f"error: {pol.path} was solved for {pol.problem.criterion}, not {crit}",
                          file=sys.stderr)
                    return 1
                trs[crit] = pol.trace()
        except JdtError as e:
            print(f"error: {e}", file=sys.stderr)
            return 1
    for f in draw_all(trs, a.dir):
        print(f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
