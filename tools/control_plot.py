"""Plot jdt-control's tracking errors or references over time (tools/control-report).

Usage: control_plot.py errors OUT.png TITLE LABEL=FILE.csv...
       control_plot.py feedback OUT.png TITLE LABEL=FILE.csv...
       control_plot.py reference OUT.png TITLE LABEL=FILE.csv...
errors/feedback: `jdt-control --csv` files (t, e1, e2, e3, tip_error,
dtheta1..3); feedback adds the measured dtheta3.  reference:
`jdt-control --reference-csv` files (theta3, dtheta3 and P1 over time).
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(args):
    out = []
    for a in args:
        label, path = a.split("=", 1)
        out.append((label, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)))
    return out


def errors(data, extra):
    n = 5 if extra else 4
    fig, axes = plt.subplots(n, 1, figsize=(7, 2.2 * n + 0.4), sharex=True)
    for name, d in data:
        for i in range(3):
            axes[i].plot(d[:, 0], 1e3 * d[:, i + 1], label=name, lw=1)
        axes[3].plot(d[:, 0], 1e3 * d[:, 4], label=name, lw=1)
        if extra:
            axes[4].plot(d[:, 0], d[:, 7], label=name, lw=1)
    for i in range(3):
        axes[i].set_ylabel(f"e{i + 1} (mrad)")
    axes[3].set_ylabel("tip error (mm)")
    if extra:
        axes[4].set_ylabel("measured dtheta3 (rad/s)")
    return fig, axes


def reference(data):
    fig, axes = plt.subplots(3, 1, figsize=(8, 7.5), sharex=True)
    for name, d in data:
        axes[0].plot(d[:, 0], d[:, 3], label=name, lw=1)
        axes[1].plot(d[:, 0], d[:, 6], label=name, lw=1)
        axes[2].semilogy(d[:, 0], np.maximum(d[:, 13], 1e-3), label=name, lw=1)
    axes[0].set_ylabel("theta3 (rad)")
    axes[1].set_ylabel("dtheta3 (rad/s)")
    axes[2].set_ylabel("P1 = |tau_d|^2 (N^2 m^2)")
    for y in (-np.pi, np.pi):
        axes[1].axhline(y, color="k", ls=":", lw=0.8)
    for y in (-np.pi / 2, np.pi / 2):
        axes[0].axhline(y, color="k", ls=":", lw=0.8)
    return fig, axes


def main() -> int:
    kind, out, title = sys.argv[1:4]
    data = load(sys.argv[4:])
    if kind == "reference":
        fig, axes = reference(data)
    elif kind in ("errors", "feedback"):
        fig, axes = errors(data, kind == "feedback")
    else:
        sys.exit(f"unknown plot kind {kind!r}")
    axes[-1].set_xlabel("t (s)")
    axes[0].legend(fontsize=8)
    axes[0].set_title(title, fontsize=10)
    for a in axes:
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
