"""Driver of ./tools/bench (standard library only).

Each case runs jdt-solve as a child process.  Wall time is measured around
it, peak RSS comes from wait4's rusage, and RssAnon is sampled from
/proc/PID/status every 20 ms.  Throughput is node-control pairs per second:
n_theta3 * n_dtheta3 * (stages - 1) * n_tau3 / wall.  Ratios are taken
between cases of the same command (same machine, same moment).
"""
import argparse
import json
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


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--stages", type=int, default=31)
    ap.add_argument("--theta3-n", type=int, default=14811)
    ap.add_argument("--full", action="store_true", help="the paper preset (301 stages)")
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
    text = "\n".join(lines)
    print(text)
    (outdir / "bench.json").write_text(json.dumps(
        {"grid": {"theta3_n": nth, "dtheta3_n": nw, "tau3_n": nu, "stages": stages},
         "pairs": pairs, "results": results}, indent=2) + "\n")
    (outdir / "bench.md").write_text(text + "\n")
    print(f"\nwrote {outdir}/bench.json and bench.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
