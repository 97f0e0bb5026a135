"""Plot jdt-control's tracking errors over time (tools/control-report).

Usage: control_plot.py OUT.png P1.csv P2.csv
Each CSV is `jdt-control --csv` output: t, e1, e2, e3, tip_error.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main() -> int:
    out, p1, p2 = sys.argv[1:4]
    data = {name: np.loadtxt(path, delimiter=",", skiprows=1) for name, path in
            (("P1-optimal", p1), ("P2-optimal", p2))}
    fig, axes = plt.subplots(4, 1, figsize=(7, 9), sharex=True)
    for name, d in data.items():
        for i in range(3):
            axes[i].plot(d[:, 0], 1e3 * d[:, i + 1], label=name)
        axes[3].plot(d[:, 0], 1e3 * d[:, 4], label=name)
    for i in range(3):
        axes[i].set_ylabel(f"e{i + 1} (mrad)")
    axes[3].set_ylabel("tip error (mm)")
    axes[3].set_xlabel("t (s)")
    axes[0].legend()
    axes[0].set_title("Independent-joint PD + decoupled feedforward (wn = 30 rad/s, 1 kHz)")
    for a in axes:
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
