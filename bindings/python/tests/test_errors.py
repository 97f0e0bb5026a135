"""Every C error becomes the exception of its code, with the C message."""
import dataclasses
import math

import numpy as np
import pytest

import jdt
from conftest import small_problem


def test_table_covers_every_status():
    names = {n for n in dir(jdt._lib) if n.startswith("JDT_E_")}
    assert len(names) >= 36
    assert {getattr(jdt._lib, n) for n in names} == set(jdt.ERRORS)
    for code, cls in jdt.ERRORS.items():
        assert issubclass(cls, jdt.JdtError) and cls.code == code
        assert jdt._ffi.string(jdt._lib.jdt_status_name(code)).decode() in cls.__doc__
    assert len(set(jdt.ERRORS.values())) == len(jdt.ERRORS)


@pytest.mark.parametrize("change,exc,words", [
    (dict(robot=jdt.Robot(lengths=(1.0, -0.8, 0.5))), jdt.LengthError, ["robot.length[1]", "-0.8"]),
    (dict(robot=jdt.Robot(masses=(10, 8, math.nan))), jdt.MassError, ["robot.mass[2]", "nan"]),
    (dict(path=jdt.Path(duration=0.0)), jdt.DurationError, ["path.duration", "0"]),
    (dict(path=jdt.Path(end=(9.0, 9.0))), jdt.UnreachableError, ["path.end"]),
    (dict(criterion="P1", elbow=0), jdt.ElbowError, ["elbow = 0"]),
    (dict(start=(3.0, 0.0)), jdt.StartOutsideError, ["start", "3"]),
    (dict(sing_min=2.0), jdt.ThresholdError, ["sing_min", "2"]),
])
def test_bad_problem(change, exc, words, tmp_path):
    p = dataclasses.replace(small_problem(), **change)
    for call in (p.validate, lambda: jdt.solve(p, tmp_path / "x.jdtp")):
        with pytest.raises(exc) as ei:
            call()
        assert isinstance(ei.value, ValueError)
        for w in words:
            assert w in str(ei.value)
        assert ei.value.code == exc.code and ei.value.name.startswith("JDT_E_")
    assert list(tmp_path.iterdir()) == []


def test_bad_grid():
    g = small_problem().grid
    with pytest.raises(jdt.GridSizeError, match=r"grid.dtheta3.n = 1"):
        dataclasses.replace(small_problem(), grid=dataclasses.replace(
            g, dtheta3=jdt.Axis(-1, 1, 1))).validate()
    with pytest.raises(jdt.BoundsError, match=r"grid.theta3"):
        dataclasses.replace(small_problem(), grid=dataclasses.replace(
            g, theta3=jdt.Axis(1, -1, 5))).validate()
    with pytest.raises(jdt.ControlCountError):
        dataclasses.replace(small_problem(), grid=dataclasses.replace(
            g, tau3=jdt.Axis(-1, 1, 40000))).validate()


def test_python_level_choices():
    with pytest.raises(ValueError, match="criterion"):
        dataclasses.replace(small_problem(), criterion="P3").validate()
    with pytest.raises(ValueError, match="interp"):
        dataclasses.replace(small_problem(), interp="cubic").validate()


def test_open_errors(tmp_path, policy_file):
    with pytest.raises(jdt.OpenError, match="missing.jdtp"):
        jdt.Policy.open(tmp_path / "missing.jdtp")
    (tmp_path / "text.jdtp").write_text("hello, not a policy\n" * 400)
    with pytest.raises(jdt.NotPolicyError):
        jdt.Policy.open(tmp_path / "text.jdtp")
    data = bytearray(policy_file.read_bytes())
    (tmp_path / "short.jdtp").write_bytes(data[:-1])
    with pytest.raises(jdt.FileSizeError):
        jdt.Policy.open(tmp_path / "short.jdtp")
    bad = bytearray(data)
    bad[100] ^= 1
    (tmp_path / "crc.jdtp").write_bytes(bad)
    with pytest.raises(jdt.HeaderCrcError):
        jdt.Policy.open(tmp_path / "crc.jdtp")
    bad = bytearray(data)
    bad[4096 + 10] ^= 0x40
    (tmp_path / "slab.jdtp").write_bytes(bad)
    with jdt.Policy.open(tmp_path / "slab.jdtp") as pol:
        with pytest.raises(jdt.SlabCrcError, match="stage 0"):
            pol.verify()


def test_trace_errors(policy_file):
    with jdt.Policy.open(policy_file) as pol:
        with pytest.raises(jdt.StartOutsideError):
            pol.trace(theta3=5.0)
        with pytest.raises(jdt.ArgumentError):
            pol.trace(theta3=math.nan)


def test_dynamics_errors():
    with pytest.raises(jdt.ArgumentError, match=r"q\[1\]\[2\]"):
        q = np.zeros((3, 3))
        q[1, 2] = np.inf
        jdt.dynamics(jdt.Robot(), q, np.zeros((3, 3)), np.zeros((3, 3)))
    with pytest.raises(jdt.MassError):
        jdt.constant_inertia(jdt.Robot(masses=(0, 1, 1)))


def test_solve_errors(tmp_path):
    with pytest.raises(jdt.CreateError):
        jdt.solve(small_problem(), tmp_path / "no" / "such" / "dir.jdtp")
    with pytest.raises(jdt.CreateError):
        jdt.solve(small_problem(), tmp_path)
    with pytest.raises(jdt.ThreadsError):
        jdt.solve(small_problem(), tmp_path / "t.jdtp", threads=-1)
    assert list(tmp_path.iterdir()) == []
