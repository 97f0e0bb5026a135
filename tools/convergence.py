"""Convergence study driver for ./tools/convergence (standard library only).

Refines the theta3 and dtheta3 axes together (cells halve from one level to
the next; controls and stages stay the paper's) and, at each level and for
both lookup modes, records the DP's cost-to-go at the start and the cost of
the traced motion.
"""
import argparse
import json
import subprocess
import sys
from pathlib import Path

# (theta3 nodes, dtheta3 nodes): cells halve per level; the last is the paper's.
LEVELS = [(1852, 13), (3703, 26), (7406, 51), (14811, 101), (29621, 201)]


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--criterion", default="P1", choices=["P1", "P2"])
    ap.add_argument("--levels", type=int, default=4)
    ap.add_argument("--render-only", action="store_true",
                    help="rewrite the table from the JSON of an earlier run")
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    results = []
    if a.render_only:
        results = json.loads((out / f"convergence-{a.criterion}.json").read_text())
    for nth, nw in ([] if a.render_only else LEVELS[: a.levels]):
        for mode in ("nearest", "bilinear"):
            pol = out / f"policy-{a.criterion}-{mode}-{nth}x{nw}.jdtp"
            solve = json.loads(run([f"{a.bin}/jdt-solve", "--preset", "paper", "--criterion",
                                    a.criterion, "--interp", mode, "--theta3-n", str(nth),
                                    "--dtheta3-n", str(nw), "-q", "-o", str(pol)]))
            tr = subprocess.run([f"{a.bin}/jdt-trace", "--summary", str(pol)],
                                capture_output=True, text=True)
            pol.unlink()
            row = {"theta3_n": nth, "dtheta3_n": nw, "interp": mode,
                   "dp_cost": solve["cost0"], "seconds": solve["seconds"]}
            if tr.returncode == 0:
                summ = json.loads(tr.stdout)
                row.update(traced_cost=summ["traced_cost"], peak_P1=summ["peak_P1"])
            else:  # the continuous motion left what the policy covers
                row.update(traced_cost=None, trace_error=tr.stderr.strip())
            results.append(row)
            print(json.dumps(row), file=sys.stderr)
    lines = [f"Criterion {a.criterion}; 101 controls, 301 stages; cost = sum of dt * P over the stages.",
             "", "| theta3 x dtheta3 nodes | lookup | DP cost-to-go | traced cost | traced / DP |",
             "|---|---|---:|---:|---:|"]
    notes = []
    for r in results:
        if r["traced_cost"] is None:
            notes.append(f"- {r['theta3_n']} x {r['dtheta3_n']} {r['interp']}: {r['trace_error']}")
            traced, ratio = f"fails [{len(notes)}]", "-"
        else:
            traced = f"{r['traced_cost']:.2f}"
            ratio = f"{r['traced_cost'] / r['dp_cost']:.3f}"
        lines.append(f"| {r['theta3_n']} x {r['dtheta3_n']} | {r['interp']} | {r['dp_cost']:.2f} | "
                     f"{traced} | {ratio} |")
    if notes:
        lines += ["", "Traces that failed:"] + [f"{i + 1}. {n[2:]}" for i, n in enumerate(notes)]
    text = "\n".join(lines)
    print(text)
    (out / f"convergence-{a.criterion}.md").write_text(text + "\n")
    (out / f"convergence-{a.criterion}.json").write_text(json.dumps(results, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
