"""Print and save the results table of ./tools/paper (standard library only).

Reads DIR/solve-{P1,P2}.json, DIR/summary-{P1,P2}.json, DIR/trace-*.csv and
writes DIR/results.md and DIR/results.json; states whether the paper's
claims hold.
"""
import json
import sys
from pathlib import Path


def load(d: Path, crit: str) -> dict:
    s = json.loads((d / f"summary-{crit}.json").read_text())
    s["solve"] = json.loads((d / f"solve-{crit}.json").read_text())
    return s


def main() -> int:
    d = Path(sys.argv[1])
    r = {c: load(d, c) for c in ("P1", "P2")}
    g = r["P1"]["grid"]
    grid = (f'{g["theta3"]["n"]} x {g["dtheta3"]["n"]} nodes x {g["stages"]} stages, '
            f'{g["tau3"]["n"]} controls, {r["P1"]["interp"]} lookup, {r["P1"]["profile"]} profile')
    rows = [
        ("integral of P1 (N^2 m^2 s)", "int_P1", "{:.1f}"),
        ("integral of P2 (N^2 m^2 s)", "int_P2", "{:.1f}"),
        ("peak P1 (N^2 m^2)", "peak_P1", "{:.1f}"),
        ("peak P2 (N^2 m^2)", "peak_P2", "{:.1f}"),
        ("DP cost-to-go at the start", "dp_cost", "{:.1f}"),
        ("traced cost (own criterion)", "traced_cost", "{:.1f}"),
    ]
    lines = [f"Grid: {grid}", "",
             "| | P1-optimal (min JDT) | P2-optimal (min torque) |",
             "|---|---:|---:|"]
    for label, key, fmt in rows:
        lines.append(f"| {label} | {fmt.format(r['P1'][key])} | {fmt.format(r['P2'][key])} |")
    for i in range(3):
        lines.append(f"| max abs dtheta{i + 1} (rad/s) | {r['P1']['max_abs_dtheta'][i]:.3f} | "
                     f"{r['P2']['max_abs_dtheta'][i]:.3f} |")
    lines.append(f"| solve time (s) | {r['P1']['solve']['seconds']:.1f} | {r['P2']['solve']['seconds']:.1f} |")
    lines.append(f"| policy file (MB) | {r['P1']['solve']['bytes'] / 1e6:.1f} | {r['P2']['solve']['bytes'] / 1e6:.1f} |")

    ratio = r["P2"]["peak_P1"] / r["P1"]["peak_P1"]
    claim1 = ratio >= 10.0
    vp1 = max(r["P1"]["max_abs_dtheta"])
    vp2 = max(r["P2"]["max_abs_dtheta"])
    per_joint = [a <= b for a, b in zip(r["P1"]["max_abs_dtheta"], r["P2"]["max_abs_dtheta"])]
    claim2 = vp1 < vp2
    lines += ["",
              "Paper's claims:",
              f"- peak P1 along the P2-optimal motion / along the P1-optimal motion = {ratio:.2f} "
              f"(the paper: an order of magnitude, >= 10): {'HOLDS' if claim1 else 'DOES NOT HOLD'}",
              f"- largest joint speed: P1-optimal {vp1:.3f} rad/s, P2-optimal {vp2:.3f} rad/s "
              f"(the paper: P1-optimal is smaller): {'HOLDS' if claim2 else 'DOES NOT HOLD'}; "
              f"joint by joint P1 <= P2: {per_joint}"]
    text = "\n".join(lines)
    print(text)
    (d / "results.md").write_text(text + "\n")
    (d / "results.json").write_text(json.dumps({
        "grid": grid, "P1": r["P1"], "P2": r["P2"], "peak_P1_ratio": ratio,
        "claim_peak_order_of_magnitude": claim1, "claim_smaller_joint_speeds": claim2,
        "per_joint_smaller": per_joint}, indent=2) + "\n")
    print(f"\nwrote {d}/results.md, results.json, policy-*.jdtp, trace-*.csv, summary-*.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
