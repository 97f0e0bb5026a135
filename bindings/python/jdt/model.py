"""Problem description and the arm model (the paper's eqs 6-11, corrected)."""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Tuple

import numpy as np

from ._arrays import as_rows3, ptr
from ._jdt_cffi import ffi, lib
from .errors import raise_for

_PROFILES = {"quintic": lib.JDT_PROFILE_QUINTIC, "cubic": lib.JDT_PROFILE_CUBIC}
_CRITERIA = {"P1": lib.JDT_CRITERION_P1, "P2": lib.JDT_CRITERION_P2}
_INTERPS = {"nearest": lib.JDT_INTERP_NEAREST, "bilinear": lib.JDT_INTERP_BILINEAR}


def _key(table: dict, value, what: str) -> str:
    for k, v in table.items():
        if v == value:
            return k
    raise ValueError(f"unknown {what} {value!r}")


def _code(table: dict, name: str, what: str) -> int:
    try:
        return table[name]
    except KeyError:
        raise ValueError(f"{what} = {name!r}: must be one of {sorted(table)}") from None


@dataclass(frozen=True)
class Robot:
    """Three uniform rods: lengths (m) and masses (kg)."""

    lengths: Tuple[float, float, float] = (1.0, 0.8, 0.5)
    masses: Tuple[float, float, float] = (10.0, 8.0, 5.0)

    def _c(self):
        r = ffi.new("jdt_robot *")
        if len(self.lengths) != 3 or len(self.masses) != 3:
            raise ValueError("Robot: lengths and masses need 3 values each")
        r.length = [float(x) for x in self.lengths]
        r.mass = [float(x) for x in self.masses]
        return r


@dataclass(frozen=True)
class Path:
    """Straight tip line start -> end (m) in `duration` s, rest to rest."""

    start: Tuple[float, float] = (1.9428203230275511, 0.83301270189221941)
    end: Tuple[float, float] = (1.36, 1.32)
    duration: float = 1.01
    profile: str = "quintic"

    def eval(self, t) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Tip position, velocity and acceleration at times t (arrays (N, 2))."""
        c = ffi.new("jdt_path *")
        _fill_path(c, self)
        ts = np.atleast_1d(np.asarray(t, dtype=np.float64))
        out = np.empty((3, ts.size, 2))
        x, xd, xdd = ffi.new("double[2]"), ffi.new("double[2]"), ffi.new("double[2]")
        err = ffi.new("jdt_error *")
        for i, ti in enumerate(ts):
            raise_for(lib.jdt_path_eval(c, float(ti), x, xd, xdd, err), err)
            out[0, i], out[1, i], out[2, i] = list(x), list(xd), list(xdd)
        return out[0], out[1], out[2]


@dataclass(frozen=True)
class Axis:
    """A uniform axis: n nodes from min to max."""

    min: float
    max: float
    n: int

    @property
    def nodes(self) -> np.ndarray:
        h = (self.max - self.min) / (self.n - 1)
        v = self.min + np.arange(self.n) * h
        v[-1] = self.max
        return v


@dataclass(frozen=True)
class Grid:
    """DP grid: theta3 (rad), dtheta3 (rad/s), tau3 controls (N m), stages."""

    theta3: Axis = Axis(-math.pi / 2, math.pi / 2, 14811)
    dtheta3: Axis = Axis(-math.pi, math.pi, 101)
    tau3: Axis = Axis(-10.0, 10.0, 101)
    stages: int = 301


def _fill_path(c, p: Path) -> None:
    c.start = [float(v) for v in p.start]
    c.end = [float(v) for v in p.end]
    c.duration = float(p.duration)
    c.profile = _code(_PROFILES, p.profile, "profile")


def _fill_axis(c, a: Axis) -> None:
    c.min, c.max, c.n = float(a.min), float(a.max), int(a.n)


@dataclass(frozen=True)
class Problem:
    """A complete DP problem.

    Args:
        robot, path, grid: the arm, the tip line and the DP grid.
        criterion: "P1" (|tau_d|^2, the JDT) or "P2" (|tau|^2).
        interp: next-stage cost lookup, "bilinear" (default) or "nearest".
        elbow: +1 or -1, the IK branch (sign of sin psi).
        start: initial (theta3, dtheta3) of the back-trace.
        sing_min, a1_min: feasibility thresholds (README "Feasibility").
        terminal_tol: |dtheta3(T)| bound; 0 means half a dtheta3 cell.
    """

    robot: Robot = field(default_factory=Robot)
    path: Path = field(default_factory=Path)
    grid: Grid = field(default_factory=Grid)
    criterion: str = "P1"
    interp: str = "bilinear"
    elbow: int = 1
    start: Tuple[float, float] = (math.pi / 6, 0.0)
    sing_min: float = 1e-2
    a1_min: float = 1e-3
    terminal_tol: float = 0.0

    @classmethod
    def paper(cls, criterion: str = "P1", **changes) -> "Problem":
        """The paper's problem (the C preset "paper"), with optional changes."""
        c = ffi.new("jdt_problem *")
        err = ffi.new("jdt_error *")
        raise_for(lib.jdt_problem_preset(c, b"paper", err), err)
        return replace(cls._from_c(c), criterion=criterion, **changes)

    def _c(self):
        c = ffi.new("jdt_problem *")
        c.robot = self.robot._c()[0]
        _fill_path(c.path, self.path)
        _fill_axis(c.grid.theta3, self.grid.theta3)
        _fill_axis(c.grid.dtheta3, self.grid.dtheta3)
        _fill_axis(c.grid.tau3, self.grid.tau3)
        c.grid.stages = int(self.grid.stages)
        c.criterion = _code(_CRITERIA, self.criterion, "criterion")
        c.interp = _code(_INTERPS, self.interp, "interp")
        c.elbow = int(self.elbow)
        c.start_theta3, c.start_dtheta3 = (float(v) for v in self.start)
        c.sing_min = float(self.sing_min)
        c.a1_min = float(self.a1_min)
        c.terminal_tol = float(self.terminal_tol)
        return c

    @classmethod
    def _from_c(cls, c) -> "Problem":
        g = c.grid
        return cls(
            robot=Robot(tuple(c.robot.length), tuple(c.robot.mass)),
            path=Path(tuple(c.path.start), tuple(c.path.end), c.path.duration,
                      _key(_PROFILES, c.path.profile, "profile")),
            grid=Grid(Axis(g.theta3.min, g.theta3.max, g.theta3.n),
                      Axis(g.dtheta3.min, g.dtheta3.max, g.dtheta3.n),
                      Axis(g.tau3.min, g.tau3.max, g.tau3.n), g.stages),
            criterion=_key(_CRITERIA, c.criterion, "criterion"),
            interp=_key(_INTERPS, c.interp, "interp"),
            elbow=c.elbow, start=(c.start_theta3, c.start_dtheta3),
            sing_min=c.sing_min, a1_min=c.a1_min, terminal_tol=c.terminal_tol)

    def validate(self) -> None:
        """Raise the library's error for the first invalid field, if any."""
        err = ffi.new("jdt_error *")
        raise_for(lib.jdt_problem_validate(self._c(), err), err)


def dynamics(robot: Robot, q, qd, qdd) -> Tuple[np.ndarray, np.ndarray]:
    """Joint torques and joint disturbance torques of N states in one C call.

    Args:
        q, qd, qdd: float64 arrays of shape (N, 3) (or (3,)), C-contiguous.
    Returns:
        (tau, tau_d), each of shape (N, 3) (or (3,) for 1-D input).
    """
    one = np.ndim(q) == 1
    q = as_rows3("q", q)
    qd = as_rows3("qd", qd, q.shape[0])
    qdd = as_rows3("qdd", qdd, q.shape[0])
    tau = np.empty_like(q)
    tau_d = np.empty_like(q)
    err = ffi.new("jdt_error *")
    rc = lib.jdt_dynamics(robot._c(), q.shape[0], ptr(q), ptr(qd), ptr(qdd), ptr(tau),
                          ptr(tau_d), err)
    raise_for(rc, err)
    return (tau[0], tau_d[0]) if one else (tau, tau_d)


def inertia(robot: Robot, q) -> np.ndarray:
    """The inertia matrix D(q): shape (3, 3), or (N, 3, 3) for q of shape (N, 3)."""
    one = np.ndim(q) == 1
    qa = as_rows3("q", q)
    out = np.empty((qa.shape[0], 3, 3))
    r = robot._c()
    err = ffi.new("jdt_error *")
    for i in range(qa.shape[0]):
        raise_for(lib.jdt_inertia(r, ptr(qa[i]), ptr(out[i]), err), err)
    return out[0] if one else out


def constant_inertia(robot: Robot) -> np.ndarray:
    """The constant inertias (Dhat11, Dhat22, Dhat33) of eqs 6-8."""
    out = np.empty(3)
    err = ffi.new("jdt_error *")
    raise_for(lib.jdt_constant_inertia(robot._c(), ptr(out), err), err)
    return out
