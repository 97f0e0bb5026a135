"""Driver of ./tools/bench (standard library only).

Each case runs jdt-solve as a child process.  Wall time is measured around
it, peak RSS comes from wait4's rusage, and RssAnon is sampled from
/proc/PID/status every 20 ms.  Throughput is node-control pairs per second:
n_theta3 * n_dtheta3 * (stages - 1) * n_tau3 / wall.  Ratios are taken
between cases of the same command (same machine, same moment).
"""
import argparse
import json
import math
import os
import sys
import tempfile
import time
from pathlib import Path


def rss_anon_kib(pid: int) -> int:
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("RssAnon:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return 0


def run_case(exe: str, args, out: Path) -> dict:
    t0 = time.perf_counter()
    pid = os.fork()
    if pid == 0:
        fd = os.open(os.devnull, os.O_WRONLY)
        os.dup2(fd, 1)
        os.execv(exe, [exe] + args + ["-q", "-o", str(out)])
    peak_anon = 0
    while True:
        wpid, status, ru = os.wait4(pid, os.WNOHANG)
        if wpid:
            break
        peak_anon = max(peak_anon, rss_anon_kib(pid))
        time.sleep(0.02)
    wall = time.perf_counter() - t0
    if not os.WIFEXITED(status) or os.WEXITSTATUS(status) != 0:
        raise SystemExit(f"jdt-solve {' '.join(args)} failed with status {status}")
    return {"wall_s": wall, "peak_rss_anon_mib": peak_anon / 1024,
            "peak_rss_mib": ru.ru_maxrss / 1024}


def numpy_peer(solve: str, outdir: Path, nth: int, stages: int) -> dict:
    """The same DP in plain numpy against libjdt on a reduced grid."""
    import numpy as np

    sys.path.insert(0, str(Path(__file__).parent))
    from bench_numpy import solve_nearest

    p = {"lengths": (1.0, 0.8, 0.5), "masses": (10.0, 8.0, 5.0),
         "theta3": (-math.pi / 2, math.pi / 2, nth), "dtheta3": (-math.pi, math.pi, 101),
         "tau3": (-10.0, 10.0, 101), "stages": stages, "duration": 1.01,
         "start": (1 + 0.8 * math.cos(math.pi / 6) + 0.5 * math.cos(math.pi / 3),
                   0.8 * math.sin(math.pi / 6) + 0.5 * math.sin(math.pi / 3)),
         "end": (1.36, 1.32), "elbow": 1, "sing_min": 1e-2, "a1_min": 1e-3,
         "terminal_tol": 0.0, "criterion": "P1"}
    pairs = nth * 101 * (stages - 1) * 101
    t0 = time.perf_counter()
    ctrl, _ = solve_nearest(p)
    runs = {"numpy": {"wall_s": time.perf_counter() - t0}}
    with tempfile.TemporaryDirectory(dir=outdir) as tmp:
        f = Path(tmp) / "n.jdtp"
        for method in ("reference", "fast"):
            for threads in (1, 2):
                r = run_case(solve, ["--preset", "paper", "--interp", "nearest", "--method", method,
                                     "--threads", str(threads), "--theta3-n", str(nth),
                                     "--stages", str(stages)], f)
                runs[f"libjdt {method}, {threads} thread{'s' if threads > 1 else ''}"] = r
        raw = np.fromfile(f, dtype=np.int16, count=stages * nth * 101, offset=4096)
    lib = raw.reshape(stages, nth, 101)
    differ = int((lib != ctrl).sum())
    return {"grid": f"{nth} x 101 nodes x {stages} stages, 101 controls", "pairs": pairs,
            "runs": runs, "differ": differ, "agree": 1 - differ / lib.size}


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--stages", type=int, default=31)
    ap.add_argument("--theta3-n", type=int, default=14811)
    ap.add_argument("--full", action="store_true", help="the paper preset (301 stages)")
    ap.add_argument("--numpy-theta3-n", type=int, default=741,
                    help="theta3 nodes of the reduced grid shared with the numpy peer")
    ap.add_argument("--numpy-stages", type=int, default=31)
    ap.add_argument("--no-numpy", action="store_true")
    a = ap.parse_args()
    stages = 301 if a.full else a.stages
    nth, nw, nu = a.theta3_n, 101, 101
    pairs = nth * nw * (stages - 1) * nu
    solve = f"{a.bin}/jdt-solve"
    outdir = Path(a.out)
    outdir.mkdir(parents=True, exist_ok=True)
    results = []
    with tempfile.TemporaryDirectory(dir=outdir) as tmp:
        for interp in ("nearest", "bilinear"):
            for method in ("reference", "fast"):
                for threads in (1, 2):
                    args = ["--preset", "paper", "--interp", interp, "--method", method,
                            "--threads", str(threads), "--stages", str(stages),
                            "--theta3-n", str(nth)]
                    r = run_case(solve, args, Path(tmp) / "b.jdtp")
                    r.update(interp=interp, method=method, threads=threads,
                             pairs_per_s=pairs / r["wall_s"])
                    results.append(r)
                    print(json.dumps(r), file=sys.stderr)

    peer = None if a.no_numpy else numpy_peer(solve, outdir, a.numpy_theta3_n, a.numpy_stages)

    def find(i, m, t):
        return next(r for r in results if (r["interp"], r["method"], r["threads"]) == (i, m, t))

    lines = [f"Grid {nth} x {nw} nodes x {stages} stages, {nu} controls "
             f"({pairs:.3g} node-control pairs); one command, same machine.", "",
             "| lookup | method | threads | wall (s) | pairs/s | vs reference | vs 1 thread | "
             "peak RssAnon (MiB) | peak RSS (MiB) |", "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in results:
        ref = find(r["interp"], "reference", r["threads"])
        one = find(r["interp"], r["method"], 1)
        lines.append(f"| {r['interp']} | {r['method']} | {r['threads']} | {r['wall_s']:.2f} | "
                     f"{r['pairs_per_s']:.3g} | {ref['wall_s'] / r['wall_s']:.2f}x | "
                     f"{one['wall_s'] / r['wall_s']:.2f}x | {r['peak_rss_anon_mib']:.1f} | "
                     f"{r['peak_rss_mib']:.1f} |")
    if peer:
        lines += ["", f"numpy peer (nearest, P1) on {peer['grid']}, {peer['pairs']:.3g} pairs:", "",
                  "| solver | wall (s) | pairs/s | vs numpy |", "|---|---:|---:|---:|"]
        for name, r in peer["runs"].items():
            lines.append(f"| {name} | {r['wall_s']:.2f} | {peer['pairs'] / r['wall_s']:.3g} | "
                         f"{peer['runs']['numpy']['wall_s'] / r['wall_s']:.1f}x |")
        lines.append(f"\nnumpy and libjdt agree on {peer['agree']:.4%} of the control indices "
                     f"({peer['differ']} differ).")
    text = "\n".join(lines)
    print(text)
    (outdir / "bench.json").write_text(json.dumps(
        {"grid": {"theta3_n": nth, "dtheta3_n": nw, "tau3_n": nu, "stages": stages},
         "pairs": pairs, "results": results, "numpy_peer": peer}, indent=2) + "\n")
    (outdir / "bench.md").write_text(text + "\n")
    print(f"\nwrote {outdir}/bench.json and bench.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
