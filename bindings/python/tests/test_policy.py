"""Solve, open, trace through Python: the same bits as the C tools."""
import dataclasses
import math

import numpy as np
import pytest

import jdt
from conftest import run, small_problem


def test_csv_equals_jdt_trace_bit_for_bit(policy_file, tools):
    with jdt.Policy.open(policy_file) as pol:
        py_csv = pol.trace().to_csv()
    assert py_csv == run(tools["trace"], str(policy_file))


def test_csv_from_other_start_equals_tool(policy_file, tools):
    with jdt.Policy.open(policy_file) as pol:
        py_csv = pol.trace(theta3=0.6, dtheta3=0.05).to_csv()
    assert py_csv == run(tools["trace"], "--theta3", "0.6", "--dtheta3", "0.05", str(policy_file))


def test_python_solve_writes_the_same_file_as_jdt_solve(tmp_path, tools):
    prob = small_problem(criterion="P2", interp="nearest")
    jdt.solve(prob, tmp_path / "py.jdtp").close()
    g = prob.grid
    run(tools["solve"], "--criterion", "P2", "--interp", "nearest", "--theta3-n", str(g.theta3.n),
        "--dtheta3-n", str(g.dtheta3.n), "--tau3-n", str(g.tau3.n), "--stages", str(g.stages),
        "-q", "-o", str(tmp_path / "c.jdtp"))
    assert (tmp_path / "py.jdtp").read_bytes() == (tmp_path / "c.jdtp").read_bytes()


def test_summary_matches_tool(policy_file, tools):
    import json
    with jdt.Policy.open(policy_file) as pol:
        s = pol.trace().summary
    c = json.loads(run(tools["trace"], "--summary", str(policy_file)))
    for k in ("dp_cost", "traced_cost", "int_P1", "int_P2", "peak_P1", "peak_P2", "max_abs_dtheta"):
        assert s[k] == c[k]


def test_trajectory_fields(policy_file):
    with jdt.Policy.open(policy_file) as pol:
        tr = pol.trace()
        n = pol.problem.grid.stages
    assert len(tr) == n
    for name, shape in (("t", (n,)), ("theta", (n, 3)), ("dtheta", (n, 3)), ("ddtheta", (n, 3)),
                        ("tau", (n, 3)), ("tau_d", (n, 3)), ("P1", (n,)), ("P2", (n,)),
                        ("tip", (n, 2))):
        a = getattr(tr, name)
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == shape, name
    np.testing.assert_array_equal(tr.P1, (tr.tau_d ** 2).sum(axis=1))
    d = tr.to_dict()
    assert list(d)[:20] == jdt.COLUMNS and d["summary"]["peak_P1"] == tr.summary["peak_P1"]
    assert tr.theta[0, 2] == pol.problem.start[0]


def test_query_reproduces_the_trace(policy_file):
    with jdt.Policy.open(policy_file) as pol:
        tr = pol.trace()
        for k in range(0, len(tr) - 1, 7):
            c = pol.query(tr.t[k], tr.theta[k, 2], tr.dtheta[k, 2])
            assert c["stage"] == k
            assert c["theta"] == tuple(tr.theta[k]) and c["ddtheta"] == tuple(tr.ddtheta[k])
            assert c["tau"] == tuple(tr.tau[k]) and c["tau_d"] == tuple(tr.tau_d[k])
            assert abs(c["tau3"] - tr.tau[k, 2]) < 1e-9
        with pytest.raises(jdt.StartOutsideError):
            pol.query(0.0, 5.0, 0.0)
        with pytest.raises(jdt.ArgumentError):
            pol.query(-1.0, tr.theta[0, 2], 0.0)


def test_controls_view_no_copy(policy_file):
    pol = jdt.Policy.open(policy_file)
    g = pol.problem.grid
    c = pol.controls
    assert c.shape == (g.stages, g.theta3.n, g.dtheta3.n) and c.dtype == np.int16
    assert not c.flags.writeable and not c.flags.owndata
    with pytest.raises(ValueError):
        c[0, 0, 0] = 1
    # two views share the same memory: the mapping, not copies
    assert np.shares_memory(c, pol.controls)
    data = jdt._ffi.new("const int16_t **")
    dims = jdt._ffi.new("int32_t[3]")
    assert jdt._lib.jdt_policy_controls(pol._h(), data, dims, jdt._ffi.NULL) == 0
    assert c.__array_interface__["data"][0] == int(jdt._ffi.cast("uintptr_t", data[0]))
    assert ((c >= -1) & (c < g.tau3.n)).all()
    pol.close()


def test_control_at(policy_file):
    with jdt.Policy.open(policy_file) as pol:
        g = pol.problem.grid
        th, w = pol.problem.start
        i = round((th - g.theta3.min) / ((g.theta3.max - g.theta3.min) / (g.theta3.n - 1)))
        j = round((w - g.dtheta3.min) / ((g.dtheta3.max - g.dtheta3.min) / (g.dtheta3.n - 1)))
        idx = pol.controls[3, i, j]
        assert pol.control_at(3, th, w) == pytest.approx(g.tau3.min + idx * 0.5)
        with pytest.raises(jdt.StageError):
            pol.control_at(g.stages, th, w)
        with pytest.raises(jdt.StartOutsideError):
            pol.control_at(0, 10.0, 0.0)


def test_view_outlives_close_without_crash(policy_file):
    pol = jdt.Policy.open(policy_file)
    c = pol.controls
    expected = c.sum(dtype=np.int64)
    pol.close()
    del pol
    import gc
    gc.collect()
    assert c.sum(dtype=np.int64) == expected  # the mapping is still there


def test_use_after_close_raises(policy_file):
    pol = jdt.Policy.open(policy_file)
    pol.close()
    for call in (lambda: pol.trace(), lambda: pol.controls, lambda: pol.verify(),
                 lambda: pol.cost0(0.5, 0.0), lambda: pol.control_at(0, 0.5, 0.0)):
        with pytest.raises(jdt.PolicyClosedError):
            call()
    with pytest.raises(jdt.PolicyClosedError):
        with pol:
            pass
    with jdt.Policy.open(policy_file) as again:  # reopening works
        assert again.trace().summary["dp_cost"] == again.cost0(*again.problem.start)


def test_problem_roundtrip(policy_file):
    with jdt.Policy.open(policy_file) as pol:
        assert pol.problem == small_problem()
    assert jdt.Problem.paper().grid == jdt.Grid()


def test_progress_and_cancel(tmp_path):
    seen = []
    pol = jdt.solve(small_problem(), tmp_path / "a.jdtp", progress=lambda d, t: seen.append((d, t)))
    pol.close()
    n = small_problem().grid.stages
    assert seen == [(k, n) for k in range(1, n + 1)]
    with pytest.raises(jdt.CancelledError):
        jdt.solve(small_problem(), tmp_path / "b.jdtp", progress=lambda d, t: d >= 3)
    assert not (tmp_path / "b.jdtp").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.jdtp"]


def test_resume_after_cancel_is_byte_identical(tmp_path):
    prob = small_problem()
    ref = tmp_path / "ref.jdtp"
    jdt.solve(prob, ref, checkpoint_s=-1).close()
    out = tmp_path / "r.jdtp"
    with pytest.raises(jdt.CancelledError):
        jdt.solve(prob, out, progress=lambda d, t: d >= 4, resume=True, checkpoint_s=0)
    assert not out.exists()
    assert (tmp_path / ".r.jdtp.partial").exists() and (tmp_path / ".r.jdtp.ckpt").exists()
    with jdt.solve(prob, out, resume=True) as pol:
        assert pol.resumed_from == prob.grid.stages - 4
    assert out.read_bytes() == ref.read_bytes()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.jdtp", "ref.jdtp"]


def test_keyboard_interrupt_stops_cleanly(tmp_path):
    def boom(done, total):
        if done == 2:
            raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        jdt.solve(small_problem(), tmp_path / "k.jdtp", progress=boom)
    assert list(tmp_path.iterdir()) == []


def test_sigint_during_solve(tmp_path):
    import os
    import signal
    import threading

    # a real SIGINT from another thread while the C solve runs
    def fire():
        os.kill(os.getpid(), signal.SIGINT)
    threading.Timer(0.3, fire).start()
    big = dataclasses.replace(small_problem(), grid=jdt.Grid(
        jdt.Axis(-math.pi / 2, math.pi / 2, 1201), jdt.Axis(-math.pi, math.pi, 61),
        jdt.Axis(-10, 10, 61), 301))
    with pytest.raises(KeyboardInterrupt):
        jdt.solve(big, tmp_path / "s.jdtp")
    assert list(tmp_path.iterdir()) == []


def test_reference_method_same_bytes(tmp_path):
    jdt.solve(small_problem(), tmp_path / "f.jdtp").close()
    jdt.solve(small_problem(), tmp_path / "r.jdtp", method="reference").close()
    assert (tmp_path / "f.jdtp").read_bytes() == (tmp_path / "r.jdtp").read_bytes()
    with pytest.raises(ValueError, match="method"):
        jdt.solve(small_problem(), tmp_path / "x.jdtp", method="slow")


def test_figures_cli_errors(tmp_path):
    import jdt.figures
    assert jdt.figures.main([str(tmp_path)]) == 1  # no policies there


def test_figures_draw(tmp_path):
    pytest.importorskip("matplotlib")
    import jdt.figures
    for crit in ("P1", "P2"):
        jdt.solve(small_problem(criterion=crit), tmp_path / f"policy-{crit}.jdtp").close()
    assert jdt.figures.main([str(tmp_path)]) == 0
    pngs = sorted(p.name for p in tmp_path.glob("*.png"))
    assert len(pngs) == 8 and all((tmp_path / n).stat().st_size > 10000 for n in pngs)
