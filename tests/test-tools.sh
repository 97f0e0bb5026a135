#!/bin/bash
# test-tools.sh - command-line tests of jdt-solve and jdt-trace.
#
# Usage: test-tools.sh JDT_SOLVE JDT_TRACE
#
# Usage errors must exit 2 and name the flag and its value; library errors
# must exit 1 and name the offending field; the happy path is a small solve
# whose trace is checked for shape (CSV header, row and field counts, valid
# JSON).  Everything runs in a fresh temporary directory.
set -u

if [ $# -ne 2 ]; then
    echo "usage: $0 JDT_SOLVE JDT_TRACE" >&2
    exit 2
fi
abspath() { case $1 in /*) printf '%s\n' "$1" ;; *) printf '%s/%s\n' "$PWD" "$1" ;; esac; }
SOLVE=$(abspath "$1")
TRACE=$(abspath "$2")
for t in "$SOLVE" "$TRACE"; do
    if [ ! -x "$t" ]; then
        echo "not an executable: $t" >&2
        exit 2
    fi
done

W=$(mktemp -d -t jdt-test-tools.XXXXXX) || exit 2
trap 'rm -rf "$W"' EXIT
cd "$W" || exit 2

PASS=0
FAIL=0
ok() { PASS=$((PASS + 1)); echo "ok   - $1"; }
bad() { FAIL=$((FAIL + 1)); echo "FAIL - $1"; shift; for l in "$@"; do echo "       $l"; done; }

HAVE_PY=0
if command -v python3 >/dev/null 2>&1; then HAVE_PY=1; fi

SMALL=(--theta3-n 41 --dtheta3-n 21 --tau3-n 21 --stages 11)

# expect NAME RC NEEDLE... -- COMMAND...
# Runs COMMAND; it must exit RC, print every NEEDLE on stderr, and (for a
# failure) print nothing on stdout.
expect() {
    local name=$1 want=$2 rc needles=() n missing=""
    shift 2
    while [ $# -gt 0 ] && [ "$1" != "--" ]; do needles+=("$1"); shift; done
    shift
    "$@" >out.txt 2>err.txt
    rc=$?
    for n in ${needles[@]+"${needles[@]}"}; do
        grep -qF -- "$n" err.txt || missing="$missing [$n]"
    done
    if [ "$rc" -ne "$want" ]; then
        bad "$name" "exit $rc, expected $want" "stderr: $(head -c 400 err.txt)"
    elif [ -n "$missing" ]; then
        bad "$name" "stderr lacks$missing" "stderr: $(head -c 400 err.txt)"
    elif [ "$want" -ne 0 ] && [ -s out.txt ]; then
        bad "$name" "a failure printed on stdout: $(head -c 200 out.txt)"
    else
        ok "$name"
    fi
}

# ---------------------------------------------------------------- jdt-solve
# usage errors: exit 2, the message names the flag and the value
expect "solve --theta3-n abc" 2 "--theta3-n" '"abc"' -- \
    "$SOLVE" --theta3-n abc -o u.jdtp
expect "solve --stages 99999999999" 2 "--stages" "99999999999" -- \
    "$SOLVE" --stages 99999999999 -o u.jdtp
expect "solve --criterion P3" 2 "--criterion" "P3" -- \
    "$SOLVE" --criterion P3 -o u.jdtp
expect "solve --interp cubic" 2 "--interp" "cubic" -- \
    "$SOLVE" --interp cubic -o u.jdtp
expect "solve --profile linear" 2 "--profile" "linear" -- \
    "$SOLVE" --profile linear -o u.jdtp
expect "solve --lengths 1,2" 2 "--lengths" "1,2" -- \
    "$SOLVE" --lengths 1,2 -o u.jdtp
expect "solve --lengths 1,2,3,4" 2 "--lengths" "1,2,3,4" -- \
    "$SOLVE" --lengths 1,2,3,4 -o u.jdtp
expect "solve --masses 1,x,3" 2 "--masses" "\"1,x,3\"" -- \
    "$SOLVE" --masses 1,x,3 -o u.jdtp
expect "solve --duration nan" 2 "--duration" "nan" -- \
    "$SOLVE" --duration nan -o u.jdtp
expect "solve --theta3-min 1e999" 2 "--theta3-min" "1e999" -- \
    "$SOLVE" --theta3-min 1e999 -o u.jdtp
expect "solve unknown option" 2 "--no-such-option" -- \
    "$SOLVE" --no-such-option -o u.jdtp
expect "solve missing -o" 2 "-o" -- "$SOLVE" "${SMALL[@]}"
expect "solve -o without a value" 2 "-o" -- "$SOLVE" -o
expect "solve --preset nope" 2 "--preset" "nope" -- \
    "$SOLVE" --preset nope -o u.jdtp
if [ -e u.jdtp ]; then bad "solve usage errors write no file" "u.jdtp exists"; else ok "solve usage errors write no file"; fi

# library errors: exit 1, the message names the field (and the value)
expect "solve --masses 1,-2,3" 1 "robot.mass[1]" "-2" "JDT_E_MASS" -- \
    "$SOLVE" --masses 1,-2,3 -o l.jdtp
expect "solve --lengths 1,0,1" 1 "robot.length[1]" "JDT_E_LENGTH" -- \
    "$SOLVE" --lengths 1,0,1 -o l.jdtp
expect "solve --theta3-min 1 --theta3-max 0" 1 "grid.theta3" "[1, 0]" "JDT_E_BOUNDS" -- \
    "$SOLVE" --theta3-min 1 --theta3-max 0 -o l.jdtp
expect "solve --dtheta3-n 1" 1 "grid.dtheta3.n" "JDT_E_GRID_SIZE" -- \
    "$SOLVE" --dtheta3-n 1 -o l.jdtp
expect "solve --tau3-n 32768" 1 "grid.tau3.n" "32768" "JDT_E_CONTROL_COUNT" -- \
    "$SOLVE" --tau3-n 32768 -o l.jdtp
expect "solve --duration 0" 1 "path.duration" "JDT_E_DURATION" -- \
    "$SOLVE" --duration 0 -o l.jdtp
expect "solve --elbow 3" 1 "elbow" "3" "JDT_E_ELBOW" -- \
    "$SOLVE" --elbow 3 -o l.jdtp
expect "solve --sing-min 1.5" 1 "sing_min" "1.5" "JDT_E_THRESHOLD" -- \
    "$SOLVE" --sing-min 1.5 -o l.jdtp
expect "solve --end 3,0" 1 "path" "JDT_E_UNREACHABLE" -- \
    "$SOLVE" --end 3,0 -o l.jdtp
expect "solve --start-theta3 2" 1 "start" "2" "JDT_E_START_OUTSIDE" -- \
    "$SOLVE" --start-theta3 2 -o l.jdtp
expect "solve --threads -1" 1 "threads" "-1" "JDT_E_THREADS" -- \
    "$SOLVE" "${SMALL[@]}" --threads -1 -q -o l.jdtp
expect "solve --checkpoint nan" 2 "--checkpoint" "nan" -- \
    "$SOLVE" "${SMALL[@]}" --checkpoint nan -q -o l.jdtp
expect "solve --checkpoint x" 2 "--checkpoint" "x" -- \
    "$SOLVE" "${SMALL[@]}" --checkpoint x -q -o l.jdtp
expect "solve unwritable -o" 1 "no-such-dir/x.jdtp" "JDT_E_CREATE" -- \
    "$SOLVE" "${SMALL[@]}" -q -o "$W/no-such-dir/x.jdtp"
mkdir adir
expect "solve -o an existing directory" 1 "adir" "JDT_E_CREATE" -- \
    "$SOLVE" "${SMALL[@]}" -q -o adir
expect "solve without a solution" 1 "JDT_E_NO_SOLUTION" -- \
    "$SOLVE" --theta3-n 21 --dtheta3-n 11 --tau3-n 2 --tau3-min -0.01 \
    --tau3-max 0.01 --stages 6 -q -o l.jdtp
left=$(ls -A | grep -v -e '^adir$' -e '^out.txt$' -e '^err.txt$')
if [ -n "$left" ] || [ -n "$(ls -A adir)" ]; then
    bad "failed solves leave no file" "left: $left $(ls -A adir)"
else
    ok "failed solves leave no file"
fi
rmdir adir

# happy path
expect "solve small" 0 -- "$SOLVE" "${SMALL[@]}" -q -o f.jdtp
if [ "$(wc -l <out.txt)" -eq 1 ] && grep -q '^{.*}$' out.txt; then
    ok "solve prints one JSON line"
else
    bad "solve prints one JSON line" "stdout: $(head -c 400 out.txt)"
fi
if [ "$HAVE_PY" = 1 ]; then
    size=$(wc -c <f.jdtp | tr -d ' ')
    if python3 -c '
import json, sys
d = json.load(open("out.txt"))
assert set(d) == {"policy", "cost0", "seconds", "bytes", "resumed_from"}, d
assert d["resumed_from"] == -1, d
assert d["policy"] == "f.jdtp", d
assert isinstance(d["cost0"], (int, float)) and d["cost0"] > 0, d
assert d["bytes"] == int(sys.argv[1]), d
' "$size" 2>err.txt; then
        ok "solve JSON line has policy, cost0, seconds, bytes, resumed_from"
    else
        bad "solve JSON line has policy, cost0, seconds, bytes, resumed_from" "$(cat err.txt)"
    fi
else
    echo "skip - solve JSON line (no python3)"
fi

# ---------------------------------------------------------------- jdt-trace
HEADER='t,theta1,theta2,theta3,dtheta1,dtheta2,dtheta3,ddtheta1,ddtheta2,ddtheta3,tau1,tau2,tau3,tau_d1,tau_d2,tau_d3,P1,P2,x,y'
expect "trace CSV" 0 -- "$TRACE" f.jdtp
cp out.txt trace.csv
if [ "$(head -n 1 trace.csv)" = "$HEADER" ]; then
    ok "trace CSV header"
else
    bad "trace CSV header" "got: $(head -n 1 trace.csv)"
fi
rows=$(($(wc -l <trace.csv) - 1))
if [ "$rows" -eq 11 ]; then ok "trace CSV has 11 rows"; else bad "trace CSV has 11 rows" "got $rows"; fi
badrows=$(tail -n +2 trace.csv | awk -F, '
    { if (NF != 20) { print NR ": " NF " fields"; next }
      for (i = 1; i <= NF; i++)
          if ($i !~ /^-?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?$/) { print NR ": field " i " = " $i; next } }')
if [ -z "$badrows" ]; then
    ok "trace CSV rows are 20 numbers"
else
    bad "trace CSV rows are 20 numbers" "$badrows"
fi

expect "trace --format json" 0 -- "$TRACE" --format json f.jdtp
if [ "$HAVE_PY" = 1 ]; then
    if python3 -c '
import json, sys
d = json.load(sys.stdin)
assert isinstance(d, list) and len(d) == 11, len(d)
for r in d:
    assert len(r) == 20 and all(isinstance(v, (int, float)) for v in r.values()), r
assert list(d[0]) == sys.argv[1].split(","), list(d[0])
' "$HEADER" <out.txt 2>err.txt; then
        ok "trace JSON is valid (11 objects of 20 numbers)"
    else
        bad "trace JSON is valid (11 objects of 20 numbers)" "$(cat err.txt)"
    fi
else
    echo "skip - trace JSON validity (no python3)"
fi

expect "trace --summary" 0 -- "$TRACE" --summary f.jdtp
if [ "$HAVE_PY" = 1 ]; then
    if python3 -c '
import json, sys
d = json.load(sys.stdin)
need = ["criterion", "grid", "dp_cost", "int_P1", "int_P2", "peak_P1",
        "peak_P2", "max_abs_dtheta"]
miss = [k for k in need if k not in d]
assert not miss, miss
assert d["criterion"] == "P1", d["criterion"]
assert d["grid"]["stages"] == 11 and d["grid"]["theta3"]["n"] == 41, d["grid"]
assert len(d["max_abs_dtheta"]) == 3
' <out.txt 2>err.txt; then
        ok "trace summary is valid JSON with the expected keys"
    else
        bad "trace summary is valid JSON with the expected keys" "$(cat err.txt)"
    fi
else
    echo "skip - trace summary validity (no python3)"
fi

expect "trace --verify on a good file" 0 -- "$TRACE" --verify --summary f.jdtp

# usage errors: exit 2, naming the flag and the value
expect "trace --format xml" 2 "--format" "xml" -- "$TRACE" --format xml f.jdtp
expect "trace --theta3 abc" 2 "--theta3" "abc" -- "$TRACE" --theta3 abc f.jdtp
expect "trace --dtheta3 inf" 2 "--dtheta3" "inf" -- "$TRACE" --dtheta3 inf f.jdtp
expect "trace --theta3 without a value" 2 "--theta3" -- "$TRACE" f.jdtp --theta3
expect "trace unknown option" 2 "--no-such-option" -- "$TRACE" --no-such-option f.jdtp
expect "trace missing FILE" 2 "FILE" -- "$TRACE"
expect "trace two FILEs" 2 "g.jdtp" -- "$TRACE" f.jdtp g.jdtp

# library errors: exit 1
expect "trace a missing file" 1 "missing.jdtp" "JDT_E_OPEN" -- "$TRACE" missing.jdtp
printf 'this is a text file, not a policy\n' >text.txt
expect "trace a text file" 1 "text.txt" "JDT_E_NOT_POLICY" -- "$TRACE" text.txt
: >empty.jdtp
expect "trace an empty file" 1 "JDT_E_NOT_POLICY" -- "$TRACE" empty.jdtp
expect "trace from outside the grid" 1 "theta3" "5" "JDT_E_START_OUTSIDE" -- \
    "$TRACE" --theta3 5 f.jdtp
expect "trace from an infeasible start" 1 "theta3 = 1.5" "JDT_E_START_INFEASIBLE" -- \
    "$TRACE" --theta3 1.5 f.jdtp

# a flipped payload byte: opens (trace without --verify works), --verify fails
cp f.jdtp flip.jdtp
off=4099
orig=$(od -An -tu1 -j "$off" -N 1 flip.jdtp | tr -d ' ')
new=$(((orig + 1) % 256))
# shellcheck disable=SC2059
printf "\\$(printf '%03o' "$new")" | dd of=flip.jdtp bs=1 seek="$off" conv=notrunc 2>/dev/null
if cmp -s f.jdtp flip.jdtp; then
    bad "payload byte flipped" "the file did not change"
else
    ok "payload byte flipped"
fi
expect "trace --verify on a flipped payload" 1 "stage 0" "JDT_E_SLAB_CRC" -- \
    "$TRACE" --verify flip.jdtp
expect "trace --verify --summary on a flipped payload" 1 "JDT_E_SLAB_CRC" -- \
    "$TRACE" --verify --summary flip.jdtp

# a header byte flipped: refused at open
cp f.jdtp hdr.jdtp
printf '\377' | dd of=hdr.jdtp bs=1 seek=4092 conv=notrunc 2>/dev/null
expect "trace a file with a bad header CRC" 1 "JDT_E_HEADER_CRC" -- "$TRACE" hdr.jdtp
# truncated
head -c 5000 f.jdtp >short.jdtp
expect "trace a truncated file" 1 "JDT_E_FILE_SIZE" -- "$TRACE" short.jdtp

# --start-pose sets the tip start by FK of the robot being solved, whatever
# the order of --start-pose and --lengths (the preset is read first "so that
# other flags override it in any order")
"$SOLVE" "${SMALL[@]}" -q --start-pose 0,30,30 --lengths 0.95,0.8,0.5 -o pose1.jdtp >/dev/null 2>err.txt
rc1=$?
"$SOLVE" "${SMALL[@]}" -q --lengths 0.95,0.8,0.5 --start-pose 0,30,30 -o pose2.jdtp >/dev/null 2>>err.txt
rc2=$?
if [ "$rc1" -ne 0 ] || [ "$rc2" -ne 0 ]; then
    bad "--start-pose with --lengths solves in either order" "exit $rc1, $rc2" "$(head -c 400 err.txt)"
else
    tip1=$("$TRACE" pose1.jdtp | sed -n 2p | cut -d, -f19,20)
    tip2=$("$TRACE" pose2.jdtp | sed -n 2p | cut -d, -f19,20)
    if [ "$tip1" = "$tip2" ]; then
        ok "--start-pose before/after --lengths gives the same start tip"
    else
        bad "--start-pose before/after --lengths gives the same start tip" \
            "--start-pose first: $tip1" "--lengths first:    $tip2"
    fi
fi

# SIGINT with --resume keeps the checkpoint; --resume then continues and
# writes the same bytes as an uninterrupted solve
MID=(--theta3-n 741 --stages 151 --interp nearest --threads 1)
"$SOLVE" "${MID[@]}" -q -o whole.jdtp >/dev/null 2>err.txt
"$SOLVE" "${MID[@]}" -q --resume --checkpoint 0 -o part.jdtp >/dev/null 2>err.txt &
pid=$!
for _ in $(seq 1 100); do
    [ -e .part.jdtp.ckpt ] && break
    sleep 0.02
done
kill -INT "$pid"
wait "$pid"
rc=$?
if [ "$rc" -eq 130 ] && grep -qF -- "--resume" err.txt && [ -e .part.jdtp.partial ] &&
   [ -e .part.jdtp.ckpt ] && [ ! -e part.jdtp ]; then
    ok "SIGINT with --resume exits 130 and keeps the checkpoint"
else
    bad "SIGINT with --resume exits 130 and keeps the checkpoint" "exit $rc" \
        "$(ls -A | tr '\n' ' ')" "$(head -c 300 err.txt)"
fi
"$SOLVE" "${MID[@]}" -q --resume -o part.jdtp >out.txt 2>err.txt
rc=$?
if [ "$rc" -eq 0 ] && cmp -s whole.jdtp part.jdtp && ! grep -q '"resumed_from": -1' out.txt &&
   [ ! -e .part.jdtp.partial ] && [ ! -e .part.jdtp.ckpt ]; then
    ok "--resume continues from the checkpoint to the same bytes"
else
    bad "--resume continues from the checkpoint to the same bytes" "exit $rc" \
        "$(cat out.txt)" "$(head -c 300 err.txt)"
fi

# jdt-control: the simulator with computed torque on the exact model
# tracks to integration error; independent-joint PD tracks far worse
CONTROL="$(dirname "$SOLVE")/jdt-control"
if [ -x "$CONTROL" ]; then
    ideal=$("$CONTROL" --ideal whole.jdtp 2>err.txt)
    pd=$("$CONTROL" whole.jdtp 2>>err.txt)
    if [ "$HAVE_PY" = 1 ] && python3 -c '
import json, sys
i, p = json.loads(sys.argv[1]), json.loads(sys.argv[2])
assert i["mode"] == "ideal" and p["mode"] == "track", (i, p)
assert max(i["max_error"]) < 1e-3 and i["max_tip_error"] < 1e-3, i
assert max(p["max_error"]) > 10 * max(i["max_error"]), (i, p)
' "$ideal" "$pd" 2>>err.txt; then
        ok "jdt-control: computed torque tracks to < 1e-3 rad, PD 10x worse"
    else
        bad "jdt-control: computed torque tracks to < 1e-3 rad, PD 10x worse" \
            "$ideal" "$pd" "$(head -c 300 err.txt)"
    fi
    expect "control without a policy" 2 "missing POLICY" -- "$CONTROL"
    expect "control --bandwidth 0" 2 "--bandwidth" -- "$CONTROL" --bandwidth 0 whole.jdtp
    expect "control on a missing file" 1 "nope.jdtp" "JDT_E_OPEN" -- "$CONTROL" nope.jdtp
    expect "control --reference bogus" 2 "--reference" '"bogus"' -- \
        "$CONTROL" --reference bogus whole.jdtp
    expect "control --legs 0" 2 "--legs" '"0"' -- "$CONTROL" --reference pinv --legs 0 whole.jdtp
    expect "control --legs x" 2 "--legs" '"x"' -- "$CONTROL" --reference pinv --legs x whole.jdtp
    expect "control --legs 2 with the dp reference" 2 "--legs" "pinv or local" -- \
        "$CONTROL" --legs 2 whole.jdtp
    expect "control --feedback --reference pinv" 2 "--feedback" "pinv" -- \
        "$CONTROL" --feedback --reference pinv whole.jdtp
    expect "control --feedback-accel --ideal" 2 "--feedback-accel" "--ideal" -- \
        "$CONTROL" --feedback-accel --ideal whole.jdtp
    fa=$("$CONTROL" --feedback-accel whole.jdtp 2>err.txt)
    fb=$("$CONTROL" --feedback whole.jdtp 2>>err.txt)
    if [ "$HAVE_PY" = 1 ] && python3 -c '
import json, sys
a, b = json.loads(sys.argv[1]), json.loads(sys.argv[2])
assert a["mode"] == "feedback-accel" and b["mode"] == "feedback", (a, b)
assert a["max_abs_tau"][2] != b["max_abs_tau"][2], (a, b)
assert a["max_abs_tau"][:2] != b["max_abs_tau"][:2] or a["max_error"] != b["max_error"], (a, b)
' "$fa" "$fb" 2>>err.txt; then
        ok "jdt-control --feedback-accel: its own mode, another joint-3 torque"
    else
        bad "jdt-control --feedback-accel: its own mode, another joint-3 torque" \
            "$fa" "$fb" "$(head -c 300 err.txt)"
    fi
    expect "control --rate 1e9 (too many periods)" 2 "--rate" '"1e9"' -- \
        "$CONTROL" --rate 1e9 whole.jdtp
    expect "control --reference-csv unwritable" 1 "no-such-dir/r.csv" -- \
        "$CONTROL" --reference pinv --reference-csv "$W/no-such-dir/r.csv" whole.jdtp

    # The references, against independent arithmetic (check_ref.py: its own
    # kinematics, uniform-rod dynamics and time profile, in plain Python):
    #  pinv: the tip on the line, J qd = xd, qd orthogonal to the null space
    #        of J, ddtheta = d/dt dtheta, and the return leg back to the start;
    #  local, local-p2: tau_d equals the independent dynamics and ddtheta3 is
    #        the minimum of |tau_d|^2 (|tau|^2) along the task's constraint
    #        (finite differences in ddtheta3), the rates are the derivatives
    #        of the angles; negative control: the pinv motion is not that
    #        minimum;
    #  dp: at the stage times the reference is jdt-trace's trace.
    cat >check_ref.py <<'PYEOF'
# Independent checks of jdt-control's references: own planar kinematics,
# own rigid-body dynamics (uniform rods), own time profile; pure Python.
import csv, json, math, sys

L = (1.0, 0.8, 0.5)
M = (10.0, 8.0, 5.0)
T = 1.01


def fk(q):
    a = x = y = 0.0
    for i in range(3):
        a += q[i]
        x += L[i] * math.cos(a)
        y += L[i] * math.sin(a)
    return x, y


A = fk((0.0, math.radians(30), math.radians(30)))
B = (1.36, 1.32)


def path(t, legs):
    """tip x, xd, xdd at t on the back-and-forth quintic line"""
    j = min(int(math.floor(t / T)), legs - 1)
    u = min(max((t - j * T) / T, 0.0), 1.0)
    a, b = (A, B) if j % 2 == 0 else (B, A)
    s = 10 * u**3 - 15 * u**4 + 6 * u**5
    sd = (30 * u**2 - 60 * u**3 + 30 * u**4) / T
    sdd = (60 * u - 180 * u**2 + 120 * u**3) / T**2
    return ([a[i] + (b[i] - a[i]) * s for i in range(2)],
            [(b[i] - a[i]) * sd for i in range(2)],
            [(b[i] - a[i]) * sdd for i in range(2)])


def phis(q):
    return [q[0], q[0] + q[1], q[0] + q[1] + q[2]]


def jac(q):
    p = phis(q)
    return [[-sum(L[i] * math.sin(p[i]) for i in range(k, 3)) for k in range(3)],
            [sum(L[i] * math.cos(p[i]) for i in range(k, 3)) for k in range(3)]]


def jdot_qd(q, qd):
    p, w = phis(q), phis(qd)
    return [-sum(L[i] * w[i] ** 2 * math.cos(p[i]) for i in range(3)),
            -sum(L[i] * w[i] ** 2 * math.sin(p[i]) for i in range(3))]


def inertia(q):
    """D = sum m Jv^T Jv + (m l^2 / 12) Jw^T Jw over the links' centres"""
    p = phis(q)
    D = [[0.0] * 3 for _ in range(3)]
    for i in range(3):
        jv = [[0.0] * 3 for _ in range(2)]
        for k in range(i + 1):
            jv[0][k] = -sum(L[j] * math.sin(p[j]) for j in range(k, i)) - L[i] / 2 * math.sin(p[i])
            jv[1][k] = sum(L[j] * math.cos(p[j]) for j in range(k, i)) + L[i] / 2 * math.cos(p[i])
        for r in range(3):
            for c in range(3):
                D[r][c] += M[i] * (jv[0][r] * jv[0][c] + jv[1][r] * jv[1][c])
                if r <= i and c <= i:
                    D[r][c] += M[i] * L[i] ** 2 / 12.0
    return D


def coriolis(q, qd):
    """h_i = sum_jk (dD_ij/dq_k - dD_jk/dq_i / 2) qd_j qd_k, central differences"""
    e = 1e-6
    dD = []
    for k in range(3):
        qp = list(q); qm = list(q)
        qp[k] += e; qm[k] -= e
        Dp, Dm = inertia(qp), inertia(qm)
        dD.append([[(Dp[r][c] - Dm[r][c]) / (2 * e) for c in range(3)] for r in range(3)])
    return [sum((dD[k][i][j] - 0.5 * dD[i][j][k]) * qd[j] * qd[k]
                for j in range(3) for k in range(3)) for i in range(3)]


# constant part of D_ii: its mean over theta2, theta3 (the cosines average out)
grid = [0.0, math.pi / 2, math.pi, 1.5 * math.pi]
DHAT = [sum(inertia((0.0, a, b))[i][i] for a in grid for b in grid) / 16.0 for i in range(3)]


def crit(q, qd, t, legs, alpha, p2):
    """(|tau_d|^2 or |tau|^2, tau_d) with ddtheta3 = alpha and the tip on the path"""
    _, _, xdd = path(t, legs)
    J, c = jac(q), jdot_qd(q, qd)
    r = [xdd[i] - c[i] - J[i][2] * alpha for i in range(2)]
    det = J[0][0] * J[1][1] - J[0][1] * J[1][0]
    qdd = [(r[0] * J[1][1] - J[0][1] * r[1]) / det, (J[0][0] * r[1] - J[1][0] * r[0]) / det, alpha]
    D, h = inertia(q), coriolis(q, qd)
    tau = [sum(D[i][j] * qdd[j] for j in range(3)) + h[i] for i in range(3)]
    td = [tau[i] - DHAT[i] * qdd[i] for i in range(3)]
    v = tau if p2 else td
    return sum(x * x for x in v), td


def rows(f):
    return [[float(x) for x in r] for r in list(csv.reader(open(f)))[1:]]


def stationary(r, legs, p2):
    """distance of ddtheta3 to the minimiser of the criterion, by finite differences"""
    q, qd, a = r[1:4], r[4:7], r[9]
    e = 1e-2 * (1.0 + abs(a))
    f0, f1, f2 = (crit(q, qd, r[0], legs, a + d, p2)[0] for d in (-e, 0.0, e))
    c1, c2 = (f2 - f0) / (2 * e), (f2 - 2 * f1 + f0) / (e * e)
    return c2, c1 / c2


def check_pinv(f, legs):
    R = rows(f)
    worst = [0.0] * 4
    for n, r in enumerate(R):
        q, qd = r[1:4], r[4:7]
        x, xd, _ = path(r[0], legs)
        tip = fk(q)
        J = jac(q)
        nul = [J[0][1] * J[1][2] - J[0][2] * J[1][1], J[0][2] * J[1][0] - J[0][0] * J[1][2],
               J[0][0] * J[1][1] - J[0][1] * J[1][0]]
        worst[0] = max(worst[0], math.hypot(tip[0] - x[0], tip[1] - x[1]))
        worst[1] = max(worst[1], max(abs(sum(J[i][k] * qd[k] for k in range(3)) - xd[i]) for i in range(2)))
        worst[2] = max(worst[2], abs(sum(nul[k] * qd[k] for k in range(3))) / math.sqrt(sum(v * v for v in nul)))
        h = R[min(n + 1, len(R) - 1)][0] - R[max(n - 1, 0)][0]
        # central differences of dtheta, except across a reversal (the
        # jerk changes sign there, so the difference is only O(h))
        if 0 < n < len(R) - 1 and abs(r[0] - T * round(r[0] / T)) > h:
            worst[3] = max(worst[3], max(abs(r[7 + k] - (R[n + 1][4 + k] - R[n - 1][4 + k]) / h) for k in range(3)))
    assert worst[0] < 1e-9, ("pinv tip off the line", worst)
    assert worst[1] < 1e-9, ("pinv: J qd != xd", worst)
    assert worst[2] < 1e-9, ("pinv: qd not orthogonal to the null space of J", worst)
    assert worst[3] < 1e-3, ("pinv: ddtheta is not d/dt dtheta", worst)
    return worst, R


def check_local(f, legs, p2):
    R = rows(f)
    worst_td = worst_off = 0.0
    for r in R[::10]:
        c2, off = stationary(r, legs, p2)
        assert c2 > 0, ("not a minimum", r[0], c2)
        worst_off = max(worst_off, abs(off) / (1.0 + abs(r[9])))
        _, td = crit(r[1:4], r[4:7], r[0], legs, r[9], 0)
        worst_td = max(worst_td, max(abs(td[i] - r[10 + i]) / (1.0 + abs(td[i])) for i in range(3)))
    assert worst_td < 1e-6, ("tau_d differs from the independent dynamics", worst_td)
    assert worst_off < 1e-6, ("ddtheta3 is not the local minimum", worst_off)
    return worst_td, worst_off, R


def check_derivatives(R, legs):
    """theta' = dtheta and dtheta' = ddtheta by central differences"""
    worst = [0.0, 0.0]
    for n in range(1, len(R) - 1):
        h = R[n + 1][0] - R[n - 1][0]
        if abs(R[n][0] - T * round(R[n][0] / T)) <= h:
            continue  # a reversal: the jerk changes sign, the difference is O(h)
        for k in range(3):
            worst[0] = max(worst[0], abs(R[n][4 + k] - (R[n + 1][1 + k] - R[n - 1][1 + k]) / h))
            worst[1] = max(worst[1], abs(R[n][7 + k] - (R[n + 1][4 + k] - R[n - 1][4 + k]) / h))
    w = max(max(abs(x) for x in r[4:7]) for r in R)
    a = max(max(abs(x) for x in r[7:10]) for r in R)
    assert worst[0] < 1e-4 * (1 + w) and worst[1] < 2e-4 * (1 + a), ("derivatives disagree", worst, w, a)


def main(mode, f, js, legs, extra=None):
    legs = int(legs)
    d = json.load(open(js))
    assert d["reference"] == mode and d["legs"] == legs, d
    if mode == "pinv":
        _, R = check_pinv(f, legs)
        # the reverse leg retraces the forward one: back to the start, at rest
        assert d["bounded"] and d["feasible"], d
        assert d["final_abs_dtheta3"] < 1e-12 and abs(d["theta3_drift"]) < 1e-6, d
        # negative control: the pinv motion is not the local minimum of P1
        assert max(abs(stationary(r, legs, 0)[1]) for r in R[100:-100:50]) > 1e-2
    elif mode in ("local", "local-p2"):
        _, _, R = check_local(f, legs, mode == "local-p2")
        check_derivatives(R, legs)
        assert d["feasible"] and len(R) == round(legs * T * 1000) + 1, d
        assert d["int_P1"] > 0 and d["peak_P1"] >= max(r[13] for r in R) * (1 - 1e-12), d
        w = max(abs(r[6]) for r in R)
        assert abs(w - d["max_abs_dtheta"][2]) < 1e-12, (w, d)
        assert d["bounded"] == (max(max(abs(x) for x in r[4:7]) for r in R) <= math.pi + 1e-9), d
    elif mode == "dp":
        # at the stage times the reference is the trace of jdt-trace
        R, tr = rows(f), rows(extra)
        N = len(tr)
        dt = tr[1][0] - tr[0][0]
        worst = 0.0
        for k in range(N):
            r = R[int(round(tr[k][0] * 1000))]
            assert abs(r[0] - tr[k][0]) < 1e-12, (r[0], tr[k][0])
            cols = range(1, 7) if k == N - 1 else list(range(1, 10)) + [(10, 13), (11, 14), (12, 15)]
            for c in cols:
                a, b = (c, c) if isinstance(c, int) else c
                worst = max(worst, abs(r[a] - tr[k][b]) / (1 + abs(tr[k][b])))
        assert worst < 1e-9, ("dp reference differs from the trace", worst)
        assert abs(dt * 1000 - round(dt * 1000)) < 1e-9
    else:
        raise SystemExit("unknown mode " + mode)


if __name__ == "__main__":
    main(*sys.argv[1:6])
PYEOF
    CTL=(--lengths 1,0.8,0.5 --masses 10,8,5 --start-pose 0,30,30 --end 1.36,1.32
         --duration 1.01 --profile quintic)
    if [ "$HAVE_PY" = 1 ] &&
       "$SOLVE" "${SMALL[@]}" "${CTL[@]}" -q -o ctl.jdtp >/dev/null 2>err.txt &&
       "$TRACE" ctl.jdtp >ctl-trace.csv 2>>err.txt; then
        for c in "pinv 2" "local 2" "local-p2 1" "dp 1"; do
            read -r ref legs <<<"$c"
            if "$CONTROL" --reference "$ref" --legs "$legs" --reference-csv "ref-$ref.csv" \
                   ctl.jdtp >"ref-$ref.json" 2>err.txt &&
               python3 check_ref.py "$ref" "ref-$ref.csv" "ref-$ref.json" "$legs" \
                   ctl-trace.csv 2>>err.txt; then
                ok "jdt-control --reference $ref (legs $legs) passes the independent check"
            else
                bad "jdt-control --reference $ref (legs $legs) passes the independent check" \
                    "$(head -c 300 "ref-$ref.json")" "$(tail -c 600 err.txt)"
            fi
        done
        # local torque minimisation whips joint 3 beyond the rate limit in
        # one motion; local |tau_d|^2 minimisation does not
        if python3 -c '
import json
p2, p1 = json.load(open("ref-local-p2.json")), json.load(open("ref-local.json"))
assert p2["feasible"] and not p2["bounded"] and p2["max_abs_dtheta"][2] > p2["rate_limit"], p2
assert p1["bounded"] and p1["rms_tip_error"] is not None, p1
' 2>err.txt; then
            ok "jdt-control: local-p2 is flagged unbounded, local is bounded"
        else
            bad "jdt-control: local-p2 is flagged unbounded, local is bounded" "$(cat err.txt)"
        fi
    else
        echo "skip - jdt-control reference checks (no python3 or no small solve)"
    fi
fi

echo "$PASS passed, $FAIL failed"
[ "$FAIL" -eq 0 ]
