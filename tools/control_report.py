"""The closed-loop tables and figures of the README (run by tools/control-report).

Usage: control_report.py JDT_CONTROL OUTDIR QUINTIC_P1 QUINTIC_P2 CUBIC_P1 CUBIC_P2 [FLAGS...]

Runs jdt-control (extra FLAGS go to every run) and prints markdown tables:
tracking of the P1- and P2-optimal motions of both profiles, the policy in
feedback, actuator saturation, the local baselines against the global DP
solution, and the baselines over long back-and-forth motions.  Writes the
CSVs the figures are drawn from to OUTDIR.  Errors are in mrad and mm.
"""
import json
import os
import subprocess
import sys

CTL, OUT = sys.argv[1], sys.argv[2]
POL = {("quintic", "P1"): sys.argv[3], ("quintic", "P2"): sys.argv[4],
       ("cubic", "P1"): sys.argv[5], ("cubic", "P2"): sys.argv[6]}
EXTRA = sys.argv[7:]


def run(policy, *flags):
    r = subprocess.run([CTL, *flags, *EXTRA, policy], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        sys.exit("jdt-control %s failed: %s" % (" ".join(flags), r.stderr.strip()))
    return json.loads(r.stdout)


def mrad(v):
    return "n/a" if v is None else " / ".join("%.2f" % (1e3 * x) for x in v)


def mm(v):
    return "n/a" if v is None else "%.2f" % (1e3 * v)


def g(v, fmt="%.1f"):
    return "n/a" if v is None else fmt % v


def flagtext(flags):
    return "`%s`" % " ".join(flags) if flags else "(defaults)"


def table_tracking():
    print("| profile | jdt-control flags | policy | RMS error, joints 1/2/3 (mrad) "
          "| max error (mrad) | RMS tip error (mm) | max tip error (mm) |")
    print("|---|---|---|---|---|---:|---:|")
    for prof in ("quintic", "cubic"):
        for flags in ([], ["--ideal"], ["--no-ff"], ["--mass-error", "0.1"],
                      ["--mass-error", "-0.1"], ["--theta0-error", "0.01"]):
            for c in ("P1", "P2"):
                d = run(POL[prof, c], *flags)
                print("| %s | %s | %s | %s | %s | %s | %s |" % (
                    prof, flagtext(flags), c, mrad(d["rms_error"]), mrad(d["max_error"]),
                    mm(d["rms_tip_error"]), mm(d["max_tip_error"])))


def table_feedback():
    print("| profile | jdt-control flags | policy | RMS tip error (mm) | max tip error (mm) "
          "| RMS joint error (mrad) | max measured abs dtheta3 (rad/s) | query fallbacks "
          "| peak commanded abs tau, joints 1/2/3 (N m) |")
    print("|---|---|---|---:|---:|---|---:|---:|---|")
    for mode in ("--feedback", "--feedback-accel"):
        for prof in ("quintic", "cubic"):
            for flags in ([], ["--theta0-error", "0.01"], ["--mass-error", "0.1"],
                          ["--mass-error", "-0.1"]):
                for c in ("P1", "P2"):
                    d = run(POL[prof, c], mode, *flags)
                    print("| %s | %s | %s | %s | %s | %s | %.2f | %d | %s |" % (
                        prof, flagtext([mode] + flags), c, mm(d["rms_tip_error"]),
                        mm(d["max_tip_error"]), mrad(d["rms_error"]), d["max_abs_qd"][2],
                        d["query_fallbacks"], " / ".join("%.0f" % x for x in d["max_abs_tau"])))


def table_saturation():
    print("| profile | --tau-max (N m) | mode | policy | periods saturated | RMS error (mrad) "
          "| max error (mrad) | RMS tip error (mm) | max tip error (mm) |")
    print("|---|---|---|---|---:|---|---|---:|---:|")
    for prof in ("quintic", "cubic"):
        for lim in ("none", "100,60,10", "80,30,6", "60,22,4"):
            for mode in ([], ["--feedback"]):
                for c in ("P1", "P2"):
                    flags = mode + ([] if lim == "none" else ["--tau-max", lim])
                    d = run(POL[prof, c], *flags)
                    print("| %s | %s | %s | %s | %.1f%% | %s | %s | %s | %s |" % (
                        prof, lim, "feedback" if mode else "track", c,
                        100 * d["saturated_fraction"], mrad(d["rms_error"]),
                        mrad(d["max_error"]), mm(d["rms_tip_error"]), mm(d["max_tip_error"])))


REFS = (("dp", "P1", "global DP, P1-optimal"), ("dp", "P2", "global DP, P2-optimal"),
        ("pinv", "P1", "pseudo-inverse (min-norm velocity)"),
        ("local", "P1", "local min of abs(tau_d)^2"), ("local-p2", "P1", "local min of abs(tau)^2"))


def yn(b):
    return "yes" if b else "**no**"


def table_baselines():
    print("| profile | reference | integral of P1 (N^2 m^2 s) | peak P1 (N^2 m^2) "
          "| integral of P2 | max abs dtheta, joints 1/2/3 (rad/s) | final abs dtheta3 (rad/s) "
          "| bounded | max error (mrad) | RMS tip error (mm) | max tip error (mm) |")
    print("|---|---|---:|---:|---:|---|---:|---|---|---:|---:|")
    for prof in ("quintic", "cubic"):
        for ref, c, name in REFS:
            d = run(POL[prof, c], "--reference", ref)
            print("| %s | %s | %.1f | %.1f | %.1f | %s | %s | %s | %s | %s | %s |" % (
                prof, name, d["int_P1"], d["peak_P1"], d["int_P2"],
                " / ".join("%.2f" % x for x in d["max_abs_dtheta"]),
                g(d["final_abs_dtheta3"], "%.3f"), yn(d["bounded"]), mrad(d["max_error"]),
                mm(d["rms_tip_error"]), mm(d["max_tip_error"])))


def table_long():
    print("| reference | legs (s) | feasible | bounded | leaves the DP grid at (s) "
          "| max abs dtheta, joints 1/2/3 (rad/s) | theta3(end) - theta3(0) (rad) "
          "| integral of P1 per leg | peak P1 | max tip error (mm) |")
    print("|---|---|---|---|---:|---|---:|---:|---:|---:|")
    for ref in ("pinv", "local", "local-p2"):
        for legs in (1, 2, 10, 50):
            d = run(POL["quintic", "P1"], "--reference", ref, "--legs", str(legs))
            feas = "yes" if d["feasible"] else "**no** (singular at %.3f s)" % d["failed_at"]
            print("| %s | %d (%.2f) | %s | %s | %s | %s | %s | %s | %.1f | %s |" % (
                ref, legs, d["duration"], feas, yn(d["bounded"]),
                g(d["left_grid_at"], "%.3f"),
                " / ".join("%.2f" % x for x in d["max_abs_dtheta"]),
                g(d["theta3_drift"], "%+.3f"),
                "%.1f" % (d["int_P1"] / legs) if d["feasible"] else "n/a",
                d["peak_P1"], mm(d["max_tip_error"])))


def csvs():
    """the series the figures show"""
    def o(name):
        return os.path.join(OUT, name)

    for prof in ("quintic", "cubic"):
        for c in ("P1", "P2"):
            tag = "%s-%s" % (prof, c)
            run(POL[prof, c], "--csv", o("track-%s.csv" % tag))
            run(POL[prof, c], "--feedback", "--csv", o("feedback-%s.csv" % tag))
    for ref in ("pinv", "local", "local-p2"):
        run(POL["quintic", "P1"], "--reference", ref, "--csv", o("track-quintic-%s.csv" % ref))
        run(POL["quintic", "P1"], "--reference", ref, "--legs", "10",
            "--reference-csv", o("reference-long-%s.csv" % ref))
    run(POL["quintic", "P1"], "--reference-csv", o("reference-long-dp.csv"))


if __name__ == "__main__":
    sections = (("Tracking the planned motions", table_tracking),
                ("The policy in feedback", table_feedback),
                ("Actuator limits", table_saturation),
                ("Global DP against local baselines (default controller)", table_baselines),
                ("Baselines over long back-and-forth motions (quintic)", table_long))
    for title, fn in sections:
        print("### %s\n" % title)
        fn()
        print()
    csvs()
