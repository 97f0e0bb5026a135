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
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def rss_kib(pid: int):
    """RssAnon and RssFile of a live process, in KiB."""
    anon = fil = 0
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("RssAnon:"):
                    anon = int(line.split()[1])
                elif line.startswith("RssFile:"):
                    fil = int(line.split()[1])
    except OSError:
        pass
    return anon, fil


# the fast path's kernel variants, as the environment selects them
KERNEL_ENV = {"best": {}, "portable": {"JDT_KERNEL": "portable"},
              "portable, block bound": {"JDT_KERNEL": "blocks"},
              "lanes, no bound": {"JDT_PRUNE": "0"},
              "lanes, band bound": {"JDT_KERNEL": "band"},
              "chunks": {"JDT_KERNEL": "nodes"},
              "lanes on AVX2": {"JDT_KERNEL": "avx2"},
              "AVX-512, VGATHER": {"JDT_KERNEL": "avx512"},
              "AVX-512, gathers as loads": {"JDT_KERNEL": "avx512sg"}}


def cpuinfo(key: str) -> str:
    """The value of the first /proc/cpuinfo line for key ("" if none)."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                name, _, value = line.partition(":")
                if name.strip() == key:
                    return value.strip()
    except OSError:
        pass
    return ""


def cpu_flags() -> set:
    return set(cpuinfo("flags").split())


def cpu_kernel() -> str:
    """The eight-lane kernel this CPU runs (x86-64 builds with the target
    attribute): "AVX-512" (F and DQ, kernel_avx512.c), "AVX2" (with FMA,
    kernel_avx2.c) or "portable" (the run search in scalar C)."""
    flags = cpu_flags()
    if {"avx512f", "avx512dq", "avx2"} <= flags:
        return "AVX-512"
    if {"avx2", "fma"} <= flags:
        return "AVX2"
    return "portable"


# the AVX-512 row kernel's two builds (KERNEL_ENV's names)
AVX512_BUILDS = ("AVX-512, VGATHER", "AVX-512, gathers as loads")


def avx512_gathers() -> str:
    """The AVX-512 build libjdt takes on this CPU (kernel.c kern_isa): its
    gathers as loads on AMD (kernel_avx512sg.c), by VGATHER elsewhere."""
    return AVX512_BUILDS[cpuinfo("vendor_id") == "AuthenticAMD"]


def have_avx512() -> bool:
    """Whether this CPU runs libjdt's AVX-512 kernels (F and DQ)."""
    return cpu_kernel() == "AVX-512"


def run_case(exe: str, args, out: Path, env=None) -> dict:
    t0 = time.perf_counter()
    pid = os.fork()
    if pid == 0:
        fd = os.open(os.devnull, os.O_WRONLY)
        os.dup2(fd, 1)
        e = dict(os.environ)
        e.pop("JDT_KERNEL", None)
        e.pop("JDT_PRUNE", None)
        e.update(env or {})
        os.execve(exe, [exe] + args + ["-q", "-o", str(out)], e)
    peak_anon = peak_file = 0
    while True:
        wpid, status, ru = os.wait4(pid, os.WNOHANG)
        if wpid:
            break
        anon, fil = rss_kib(pid)
        peak_anon, peak_file = max(peak_anon, anon), max(peak_file, fil)
        time.sleep(0.02)
    wall = time.perf_counter() - t0
    if not os.WIFEXITED(status) or os.WEXITSTATUS(status) != 0:
        raise SystemExit(f"jdt-solve {' '.join(args)} failed with status {status}")
    return {"wall_s": wall, "peak_rss_anon_mib": peak_anon / 1024,
            "peak_rss_file_mib": peak_file / 1024, "peak_rss_mib": ru.ru_maxrss / 1024}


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


# item 6's grids: (name, theta3 nodes, dtheta3 nodes)
HUGE_GRIDS = {"paper": (14811, 101), "theta3": (444301, 101), "dtheta3": (14811, 1001)}


def huge(a, solve: str, outdir: Path) -> int:
    """Item 6: the paper grid, theta3 30x finer (a policy larger than RAM)
    and dtheta3 10x finer, each solved, traced and verified in turn, after
    a check of free disk; one table of all three."""
    import shutil
    names = [n for n in a.huge_grids.split(",") if n]
    bad = [n for n in names if n not in HUGE_GRIDS]
    if bad or not names:
        print(f"bench: --huge-grids: unknown grid {bad[0] if bad else '(none)'!r}; "
              f"choose from {','.join(HUGE_GRIDS)}", file=sys.stderr)
        return 2
    rows = []
    for name in names:
        nth, nw = HUGE_GRIDS[name]
        if name == "theta3" and a.huge_theta3_n:
            nth = a.huge_theta3_n
        # policy; scratch: two cost-to-go stages, two slabs, the band
        # tables, the cell minima
        need = 4096 + nth * nw * 301 * 2 + nth * nw * (16 + 4 + 16 + 8) + (1 << 26)
        free = shutil.disk_usage(outdir).free
        print(f"grid {nth} x {nw} x 301: needs {need / 1e9:.1f} GB on disk "
              f"(policy + scratch), {free / 1e9:.1f} GB free", file=sys.stderr)
        if free < need:
            print(f"bench: not enough free disk for the {nth} x {nw} grid in {outdir}: "
                  f"{free / 1e9:.1f} GB free, {need / 1e9:.1f} GB needed; skipped",
                  file=sys.stderr)
            return 3
        f = outdir / f"huge-{name}.jdtp"
        args = ["--preset", "paper", "--interp", a.huge_interp, "--theta3-n", str(nth),
                "--dtheta3-n", str(nw), "--threads", "2"]
        r = run_case(solve, args, f)
        t0 = time.perf_counter()
        tr = subprocess.run([str(Path(solve).parent / "jdt-trace"), str(f), "--summary"],
                            check=True, capture_output=True, text=True)
        r["trace_wall_s"] = time.perf_counter() - t0
        r["trace_summary"] = json.loads(tr.stdout)
        t0 = time.perf_counter()
        subprocess.run([str(Path(solve).parent / "jdt-trace"), str(f), "--verify"],
                       check=True, capture_output=True, text=True)
        r["verify_wall_s"] = time.perf_counter() - t0
        r.update(name=name, grid=f"{nth} x {nw} x 301", interp=a.huge_interp,
                 policy_bytes=f.stat().st_size,
                 pairs_per_s=nth * nw * 300 * 101 / r["wall_s"])
        if not a.keep_huge:
            f.unlink()
        print(json.dumps(r), file=sys.stderr)
        rows.append(r)
    lines = [f"Item 6's grids ({a.huge_interp}, P1, 2 threads), each solved, traced "
             "(`jdt-trace --summary`) and verified (`jdt-trace --verify`, every "
             "stage's CRC) in turn; RssAnon and RssFile sampled every 20 ms.", "",
             "| grid | policy | solve | peak RssAnon | peak RssFile | DP cost | traced cost | "
             "`--verify` |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        t = r["trace_summary"]
        lines.append(f"| {r['grid']} | {r['policy_bytes'] / 1e9:.2f} GB | {r['wall_s']:.1f} s | "
                     f"{r['peak_rss_anon_mib']:.1f} MiB | {r['peak_rss_file_mib']:.0f} MiB | "
                     f"{t['dp_cost']:.2f} | {t['traced_cost']:.2f} | {r['verify_wall_s']:.1f} s |")
    text = "\n".join(lines)
    (outdir / "huge.json").write_text(json.dumps(rows, indent=2) + "\n")
    (outdir / "huge.md").write_text(text + "\n")
    print(text)
    print(f"\nwrote {outdir}/huge.json and huge.md")
    return 0


def sweep(solve: str, outdir: Path) -> int:
    """Fixed and per-control cost of a node: one thread, the paper preset
    with a fifth of its theta3 nodes, 51, 101 and 201 controls over the same
    torque range; a least-squares line through ns per node against the
    controls a node."""
    nth, nw, stages = 2963, 101, 301
    nodes = nth * nw * (stages - 1)
    rows = []
    with tempfile.TemporaryDirectory(dir=outdir) as tmp:
        for interp in ("nearest", "bilinear"):
            pts = []
            for nu in (51, 101, 201):
                args = ["--preset", "paper", "--interp", interp, "--threads", "1",
                        "--theta3-n", str(nth), "--tau3-n", str(nu)]
                r = run_case(solve, args, Path(tmp) / "s.jdtp")
                pts.append((nu, 1e9 * r["wall_s"] / nodes))
                print(json.dumps({"interp": interp, "tau3_n": nu, **r}), file=sys.stderr)
            n = len(pts)
            mx = sum(x for x, _ in pts) / n
            my = sum(y for _, y in pts) / n
            slope = (sum((x - mx) * (y - my) for x, y in pts) /
                     sum((x - mx) ** 2 for x, _ in pts))
            rows.append((interp, pts, my - slope * mx, slope))
    lines = [f"Cost of a node, 1 thread: paper preset with {nth} theta3 nodes "
             f"({nodes:.3g} nodes), 51 / 101 / 201 controls.", "",
             "| lookup | ns a node (51 / 101 / 201 controls) | fixed ns a node | ns a control |",
             "|---|---|---:|---:|"]
    for interp, pts, a0, b in rows:
        lines.append(f"| {interp} | {' / '.join('%.1f' % y for _, y in pts)} | "
                     f"{a0:.1f} | {b:.2f} |")
    text = "\n".join(lines)
    print(text)
    (outdir / "sweep.json").write_text(json.dumps(
        [{"interp": i, "ns_per_node": [{"tau3_n": x, "ns": y} for x, y in p],
          "fixed_ns": f, "ns_per_control": b} for i, p, f, b in rows], indent=2) + "\n")
    print(f"\nwrote {outdir}/sweep.json")
    return 0


def parse_profile(text: str) -> dict:
    """The "jdt-profile KEY VALUE" lines a -Dkernel_profile=true build
    prints at exit."""
    kv = {}
    for line in text.splitlines():
        f = line.split()
        if len(f) == 3 and f[0] == "jdt-profile":
            kv[f[1]] = float(f[2])
    return kv


def split(solve: str, outdir: Path, stages: int) -> int:
    """Where the eight-lane row kernel's time goes (AVX-512 or its AVX2
    build): a second build with
    -Dkernel_profile=true (build-profile/) times its phases by the
    time-stamp counter and counts what its bounds leave; the paper preset,
    one thread, both lookups, next to the plain build's wall time.  (At
    the bench's default 31 stages the successors move too far a control
    for the run search, so the split takes the paper's 301.)"""
    root = Path(__file__).resolve().parent.parent
    bdir = root / "build-profile"
    meson = str(Path(sys.executable).parent / "meson")
    if not (bdir / "build.ninja").exists():
        subprocess.run([meson, "setup", str(bdir), "--buildtype=release",
                        "-Dkernel_profile=true", "-Dtests=disabled", "-Dpython=disabled"],
                       cwd=root, check=True, stdout=subprocess.DEVNULL)
    subprocess.run([meson, "compile", "-C", str(bdir)], check=True, stdout=subprocess.DEVNULL)
    prof = str(bdir / "tools" / "jdt-solve")
    rows = []
    with tempfile.TemporaryDirectory(dir=outdir) as tmp:
        for interp, kernel in (("nearest", "best"), ("bilinear", "best"),
                               ("nearest", "lanes, band bound")):
            args = ["--preset", "paper", "--interp", interp, "--threads", "1",
                    "--stages", str(stages)]
            env = dict(os.environ)
            env.pop("JDT_KERNEL", None)
            env.pop("JDT_PRUNE", None)
            env.update(KERNEL_ENV[kernel])
            plain = run_case(solve, args, Path(tmp) / "s.jdtp", KERNEL_ENV[kernel])
            t0 = time.perf_counter()
            pr = subprocess.run([prof] + args + ["-q", "-o", str(Path(tmp) / "p.jdtp")],
                                check=True, capture_output=True, text=True, env=env)
            wall = time.perf_counter() - t0
            kv = parse_profile(pr.stderr)
            if not kv.get("vectors"):
                raise SystemExit("bench --split: the profile build reported no vector of the "
                                 "row kernel (no AVX-512 or AVX2 kernel on this CPU?)")
            if kv.get("lanes_runs"):
                # the first cut's reach, in a run of its own: its counting
                # would shift the phases' ticks
                pr = subprocess.run([prof] + args + ["-q", "-o", str(Path(tmp) / "p.jdtp")],
                                    check=True, capture_output=True, text=True,
                                    env={**env, "JDT_PROFILE_REACH": "1"})
                rk = parse_profile(pr.stderr)
                for k in ("reach_b0", "reach_best", "reach_lanes"):
                    kv[k] = rk.get(k, 0.0)
            rows.append({"interp": interp, "kernel": kernel, "plain_wall_s": plain["wall_s"],
                         "profile_wall_s": wall, "counters": kv})
            print(json.dumps(rows[-1]), file=sys.stderr)
    lines = [f"Paper preset ({stages} stages), 1 thread: the run search's phases in "
             "time-stamp-counter ticks per vector of eight nodes (`-Dkernel_profile=true`, "
             "build-profile/), and what its bounds leave.", "",
             "| | " + " | ".join(r["interp"] + ("" if r["kernel"] == "best" else
                                                ", " + r["kernel"]) for r in rows) + " |",
             "|---|" + "---:|" * len(rows)]

    def row(name, fn):
        lines.append(f"| {name} | " + " | ".join(fn(r["counters"]) for r in rows) + " |")

    def per(key, by, fmt="{:.0f}"):
        """counter key over counter by, or - where by is 0"""
        return lambda c: fmt.format(c[key] / c[by]) if c.get(by) else "-"

    row("run search: set-up (the intervals, positions, eps, the box, P's vertex, the first cost, the row minima, the cut)",
        per("ticks_prep", "vectors_runs"))
    row("run search: the walk over the runs", per("ticks_walk", "vectors_runs"))
    row("run search: the exact cost, the hull (bilinear: the tight bound)",
        per("ticks_post", "vectors_runs"))
    row("rows without the run search: the band or vlow bound (per such vector)",
        lambda c: (f"{c['ticks_band'] / (c['vectors'] - c['vectors_runs']):.0f}"
                   if c['vectors'] > c['vectors_runs'] else "-"))
    row("the scan of the survivors (per vector, all vectors)", per("ticks_scan", "vectors"))
    row("the row kernel's share of the profiled run", per("ticks_rows", "process_ticks", "{:.0%}"))
    row("rows the run search takes", per("rows_runs", "rows_n", "{:.1%}"))
    row("runs a lane walks", per("lane_steps", "lanes_runs", "{:.2f}"))
    row("walk steps a vector (the most of its lanes)", per("steps", "vectors_runs", "{:.2f}"))
    row("bilinear: runs a lane the tight bound tests", per("runs_tested", "lanes_runs", "{:.2f}"))
    row("bilinear: runs a lane it keeps", per("runs_kept", "lanes_runs", "{:.2f}"))
    row("the first cut's half-width from b0 (controls, at most all of them; "
        "JDT_PROFILE_REACH=1)",
        lambda c: f"{c['reach_b0'] / 1000 / c['reach_lanes']:.1f}" if c.get("reach_lanes") else "-")
    row("the same from the better of the walk's exact costs",
        lambda c: f"{c['reach_best'] / 1000 / c['reach_lanes']:.1f}" if c.get("reach_lanes") else "-")
    row("lanes whose one survivor is already costed", per("lanes_one", "lanes", "{:.1%}"))
    row("vectors that scan", per("vectors_scanned", "vectors", "{:.1%}"))
    row("controls a scanned lane", per("controls_scanned", "lanes_scanned", "{:.2f}"))
    lines.append("| wall, profile build (s) | " +
                 " | ".join(f"{r['profile_wall_s']:.2f}" for r in rows) + " |")
    lines.append("| wall, plain build (s) | " +
                 " | ".join(f"{r['plain_wall_s']:.2f}" for r in rows) + " |")
    lines += ["", f"Counter: {rows[0]['counters']['tsc_hz'] / 1e9:.2f} GHz; a pair of reads "
              f"costs {rows[0]['counters']['timer_pair_ticks']:.0f} ticks. The timers slow the "
              "profile build (its wall against the plain build's above) and hold back the "
              "overlap of one phase with the next, so the phases' ticks are indicative; the "
              "counts are exact."]
    text = "\n".join(lines)
    print(text)
    (outdir / "split.json").write_text(json.dumps(rows, indent=2) + "\n")
    (outdir / "split.md").write_text(text + "\n")
    print(f"\nwrote {outdir}/split.json and split.md")
    return 0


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
    ap.add_argument("--huge", action="store_true",
                    help="only item 6's grids (the paper's, theta3 30x finer: a 27 GB policy, "
                         "dtheta3 10x finer), each solve + trace + verify")
    ap.add_argument("--huge-grids", default="paper,theta3,dtheta3",
                    help="which of them, comma-separated")
    ap.add_argument("--huge-theta3-n", type=int, default=0,
                    help="theta3 nodes of the 'theta3' grid (default 444301)")
    ap.add_argument("--huge-interp", default="bilinear")
    ap.add_argument("--keep-huge", action="store_true")
    ap.add_argument("--sweep", action="store_true",
                    help="only the fixed and per-control cost of a node (51/101/201 controls)")
    ap.add_argument("--split", action="store_true",
                    help="only the kernel's time split (a -Dkernel_profile=true build, 1 thread)")
    ap.add_argument("--queries", type=int, default=1000000,
                    help="jdt_policy_query calls timed by jdt-bench-query")
    a = ap.parse_args()
    solve = f"{a.bin}/jdt-solve"
    outdir = Path(a.out)
    outdir.mkdir(parents=True, exist_ok=True)
    if a.huge:
        return huge(a, solve, outdir)
    if a.sweep:
        return sweep(solve, outdir)
    if a.split:
        return split(solve, outdir, 301)
    stages = 301 if a.full else a.stages
    nth, nw, nu = a.theta3_n, 101, 101
    pairs = nth * nw * (stages - 1) * nu
    # (interp, criterion, method, threads, kernel)
    cases = []
    isa = cpu_kernel()
    avx512 = isa == "AVX-512"
    lanes8 = isa != "portable"
    for interp in ("nearest", "bilinear"):
        for crit in (("P1", "P2") if a.full else ("P1",)):
            for threads in (1, 2):
                cases.append((interp, crit, "fast", threads, "best"))
        # the portable kernel (the run search in scalar C) and its previous
        # default (node_fast's block bound)
        cases.append((interp, "P1", "fast", 2, "portable, block bound"))
        if lanes8:
            # on AVX-512 or AVX2 CPUs: the portable kernel, the lane-a-node
            # kernel without any bound, with the band bound alone (without
            # the run search), and the node-by-node chunk kernel (elsewhere
            # each of them is the portable kernel, "best")
            cases.append((interp, "P1", "fast", 2, "portable"))
            cases.append((interp, "P1", "fast", 2, "lanes, no bound"))
            cases.append((interp, "P1", "fast", 2, "lanes, band bound"))
            cases.append((interp, "P1", "fast", 2, "chunks"))
        if avx512:
            # the same kernels' AVX2 build, beside AVX-512, and the AVX-512
            # build that this CPU's vendor does not take (the gathers by
            # VGATHER or as loads)
            cases.append((interp, "P1", "fast", 2, "lanes on AVX2"))
            other = next(b for b in AVX512_BUILDS if b != avx512_gathers())
            cases.append((interp, "P1", "fast", 2, other))
        cases.append((interp, "P1", "reference", 2, "best"))
        if not a.full:
            cases.append((interp, "P1", "reference", 1, "best"))
    results = []
    with tempfile.TemporaryDirectory(dir=outdir) as tmp:
        for interp, crit, method, threads, kernel in cases:
            args = ["--preset", "paper", "--interp", interp, "--criterion", crit,
                    "--method", method, "--threads", str(threads), "--stages", str(stages),
                    "--theta3-n", str(nth)]
            env = KERNEL_ENV[kernel]
            r = run_case(solve, args, Path(tmp) / "b.jdtp", env)
            r.update(interp=interp, criterion=crit, method=method, threads=threads,
                     kernel=kernel, pairs_per_s=pairs / r["wall_s"])
            results.append(r)
            print(json.dumps(r), file=sys.stderr)
        # real-time query latency on the last policy (bilinear, P1)
        q = subprocess.run([str(Path(solve).parent / "jdt-bench-query"), str(Path(tmp) / "b.jdtp"),
                            str(a.queries)], check=True, capture_output=True, text=True)
        query = json.loads(q.stdout)
        print(json.dumps(query), file=sys.stderr)

    peer = None if a.no_numpy else numpy_peer(solve, outdir, a.numpy_theta3_n, a.numpy_stages)

    def find(i, c, m, t, k="best"):
        return next((r for r in results
                     if (r["interp"], r["criterion"], r["method"], r["threads"], r["kernel"])
                     == (i, c, m, t, k)), None)

    best_name = {"AVX-512": "the AVX-512 row kernel, " + {
                     "AVX-512, VGATHER": "its gathers by VGATHER",
                     "AVX-512, gathers as loads": "its gathers as loads"}[avx512_gathers()],
                 "AVX2": "the row kernel on AVX2 (no AVX-512)",
                 "portable": "the portable run search"}[isa]
    lines = [f"Grid {nth} x {nw} nodes x {stages} stages, {nu} controls "
             f"({pairs:.3g} node-control pairs); one command, same machine "
             f"(the best kernel here: {best_name}).", "",
             "| lookup | criterion | method | kernel | threads | wall (s) | pairs/s | "
             "vs reference (2 threads) | vs 1 thread | peak RssAnon (MiB) | peak RSS (MiB) |",
             "|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in results:
        ref = find(r["interp"], "P1", "reference", 2)
        one = find(r["interp"], r["criterion"], r["method"], 1, r["kernel"])
        vs_ref = f"{ref['wall_s'] / r['wall_s']:.2f}x" if ref and r["criterion"] == "P1" else "-"
        vs_one = f"{one['wall_s'] / r['wall_s']:.2f}x" if one else "-"
        lines.append(f"| {r['interp']} | {r['criterion']} | {r['method']} | {r['kernel']} | "
                     f"{r['threads']} | {r['wall_s']:.2f} | {r['pairs_per_s']:.3g} | {vs_ref} | "
                     f"{vs_one} | {r['peak_rss_anon_mib']:.1f} | {r['peak_rss_mib']:.1f} |")
    lines += ["", f"jdt_policy_query ({query['interp']} policy of this grid, {query['queries']} "
              f"queries at random times and states near the traced motion): median "
              f"{query['median_ns']} ns, 99th percentile {query['p99_ns']} ns, 99.9th percentile "
              f"{query['p999_ns']} ns, max {query['max_ns']} ns; the clock itself costs "
              f"{query['clock_median_ns']} ns; {query['errors']} queries returned an error."]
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
         "avx512": avx512, "kernel_isa": isa,
         "avx512_gathers": avx512_gathers() if avx512 else None,
         "pairs": pairs, "results": results, "query": query, "numpy_peer": peer},
        indent=2) + "\n")
    (outdir / "bench.md").write_text(text + "\n")
    print(f"\nwrote {outdir}/bench.json and bench.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
