"""Solving, policy files and back-traced trajectories."""
from __future__ import annotations

import io
import os
from typing import Callable, Dict, Optional, Union

import numpy as np

from ._jdt_cffi import ffi, lib
from .errors import ERRORS, JdtError, PolicyClosedError, raise_for
from .model import Problem

#: the CSV columns of jdt-trace, in jdt_trace_row order
COLUMNS = ("t,theta1,theta2,theta3,dtheta1,dtheta2,dtheta3,ddtheta1,ddtheta2,ddtheta3,"
           "tau1,tau2,tau3,tau_d1,tau_d2,tau_d3,P1,P2,x,y").split(",")

ProgressFn = Callable[[int, int], Optional[bool]]


class _SolveState:
    def __init__(self, progress: Optional[ProgressFn]) -> None:
        self.progress = progress
        self.exc: Optional[BaseException] = None


def _on_error(exc_type, exc, tb) -> int:  # called by cffi if the callback raised
    state = _current.get("state")
    if state is not None and state.exc is None:
        state.exc = exc
    return 1  # cancel the solve


_current: Dict[str, _SolveState] = {}


@ffi.def_extern(onerror=_on_error)
def _jdt_py_progress(userdata, done, total):
    state = ffi.from_handle(userdata)
    _current["state"] = state
    if state.progress is not None and state.progress(int(done), int(total)):
        return 1
    return 0


def solve(problem: Problem, path: Union[str, os.PathLike], progress: Optional[ProgressFn] = None,
          threads: int = 0, method: str = "fast", resume: bool = False,
          checkpoint_s: float = 60.0) -> "Policy":
    """Solve `problem` by DP, write the policy file `path`, and open it.

    Args:
        problem: the problem (see :class:`jdt.Problem`).
        path: the policy file; written to a temporary file and renamed, so a
            failed or interrupted solve leaves no file that opens as complete.
        progress: called as progress(stages_done, stages_total) after each
            stage; return True to cancel (raises :class:`jdt.CancelledError`).
            An exception raised inside it (KeyboardInterrupt included) stops
            the solve and is re-raised.
        threads: worker threads, 0 for the OpenMP default.
        method: "fast" (exact pruning) or "reference" (every control); both
            write the same bytes.
        resume: continue from the newest valid checkpoint of the same problem
            beside `path` (else start afresh), and keep the checkpoint when
            cancelled; the result is byte-identical to an uninterrupted solve.
        checkpoint_s: seconds between checkpoints (0: every stage, < 0: never).
    Returns:
        the opened :class:`jdt.Policy`; its ``resumed_from`` is the stage the
        solve continued from, or -1.
    """
    c = problem._c()
    opts = ffi.new("jdt_solve_options *")
    lib.jdt_solve_options_init(opts)
    opts.threads = int(threads)
    methods = {"fast": lib.JDT_SOLVE_FAST, "reference": lib.JDT_SOLVE_REFERENCE}
    if method not in methods:
        raise ValueError(f"method = {method!r}: must be 'fast' or 'reference'")
    opts.method = methods[method]
    opts.resume = 1 if resume else 0
    opts.checkpoint_s = float(checkpoint_s)
    resumed = ffi.new("int *", -1)
    opts.resumed_from = resumed
    state = _SolveState(progress)
    handle = ffi.new_handle(state)
    opts.progress = lib._jdt_py_progress
    opts.userdata = handle
    cost0 = ffi.new("double *")
    err = ffi.new("jdt_error *")
    _current["state"] = state
    try:
        rc = lib.jdt_solve(c, os.fsencode(path), opts, cost0, err)
    finally:
        _current.pop("state", None)
    if state.exc is not None:
        raise state.exc
    raise_for(rc, err)
    pol = Policy.open(path)
    pol.resumed_from = int(resumed[0])
    return pol


class _Mapping:
    """Owns the C handle; freed by ffi.gc when nothing refers to it."""

    def __init__(self, path: Union[str, os.PathLike]) -> None:
        out = ffi.new("jdt_policy **")
        err = ffi.new("jdt_error *")
        raise_for(lib.jdt_policy_open(os.fsencode(path), out, err), err)
        self.handle = ffi.gc(out[0], lib.jdt_policy_close)


class Policy:
    """An open policy file; the control tensor stays memory-mapped.

    Use as a context manager, or call :meth:`close`.  Arrays returned by
    :attr:`controls` keep the mapping alive until they are garbage
    collected; every other method raises :class:`jdt.PolicyClosedError`
    after close().
    """

    def __init__(self, mapping: _Mapping, path: str) -> None:
        self._map: Optional[_Mapping] = mapping
        self.path = path
        c = ffi.new("jdt_problem *")
        err = ffi.new("jdt_error *")
        raise_for(lib.jdt_policy_problem(mapping.handle, c, err), err)
        self.problem: Problem = Problem._from_c(c)
        #: the stage a resumed :func:`jdt.solve` continued from; -1 otherwise
        self.resumed_from: int = -1

    @classmethod
    def open(cls, path: Union[str, os.PathLike]) -> "Policy":
        """Open and validate a policy file (raises the library's errors)."""
        return cls(_Mapping(path), os.fspath(path))

    def _h(self):
        if self._map is None:
            raise PolicyClosedError(f"{self.path}: the policy is closed")
        return self._map.handle

    def close(self) -> None:
        """Release the policy (the mapping goes when no controls view is left)."""
        self._map = None

    @property
    def closed(self) -> bool:
        return self._map is None

    def __enter__(self) -> "Policy":
        self._h()
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __repr__(self) -> str:
        state = "closed" if self.closed else "open"
        g = self.problem.grid
        return (f"<jdt.Policy {self.path!r} {state}: {self.problem.criterion}, "
                f"{g.theta3.n} x {g.dtheta3.n} x {g.stages} stages>")

    def verify(self) -> None:
        """Check every stage slab's CRC (raises :class:`jdt.SlabCrcError`)."""
        err = ffi.new("jdt_error *")
        raise_for(lib.jdt_policy_verify(self._h(), err), err)

    @property
    def controls(self) -> np.ndarray:
        """Read-only int16 view of the mapped tensor (stages, n_theta3, n_dtheta3).

        Entries index the tau3 axis; -1 marks nodes without an admissible
        control.  No copy is made.
        """
        h = self._h()
        data = ffi.new("const int16_t **")
        dims = ffi.new("int32_t[3]")
        err = ffi.new("jdt_error *")
        raise_for(lib.jdt_policy_controls(h, data, dims, err), err)
        shape = (dims[0], dims[1], dims[2])
        n = shape[0] * shape[1] * shape[2]
        # the pointer's destructor holds the mapping: the view keeps it alive
        keep = ffi.gc(ffi.cast("int16_t *", data[0]), lambda _p, m=self._map: None)
        arr = np.frombuffer(ffi.buffer(keep, 2 * n), dtype=np.int16).reshape(shape)
        arr.flags.writeable = False
        return arr

    def control_at(self, stage: int, theta3: float, dtheta3: float) -> float:
        """tau3 (N m) stored at the node nearest (theta3, dtheta3) of a stage.

        Raises :class:`jdt.StageError` for a stage out of range,
        :class:`jdt.StartOutsideError` outside the grid, and
        :class:`jdt.InfeasibleError` where the node has no admissible control.
        """
        self._h()
        g = self.problem.grid
        if not 0 <= stage < g.stages:
            raise ERRORS[lib.JDT_E_STAGE](lib.JDT_E_STAGE,
                                          f"stage = {stage}: must be in [0, {g.stages})")
        for name, v, a in (("theta3", theta3, g.theta3), ("dtheta3", dtheta3, g.dtheta3)):
            if not a.min <= v <= a.max:
                raise ERRORS[lib.JDT_E_START_OUTSIDE](
                    lib.JDT_E_START_OUTSIDE, f"{name} = {v!r}: outside [{a.min!r}, {a.max!r}]")
        # the library's nearest node: trunc((x - min) * (1 / step) + 0.5)
        i = int((theta3 - g.theta3.min) * (1.0 / ((g.theta3.max - g.theta3.min) / (g.theta3.n - 1)))
                + 0.5)
        j = int((dtheta3 - g.dtheta3.min)
                * (1.0 / ((g.dtheta3.max - g.dtheta3.min) / (g.dtheta3.n - 1))) + 0.5)
        c = int(self.controls[stage, min(i, g.theta3.n - 1), min(j, g.dtheta3.n - 1)])
        if c < 0:
            raise ERRORS[lib.JDT_E_INFEASIBLE](
                lib.JDT_E_INFEASIBLE, f"stage {stage}: no admissible control at "
                f"(theta3, dtheta3) = ({theta3!r}, {dtheta3!r})")
        return g.tau3.min + c * (g.tau3.max - g.tau3.min) / (g.tau3.n - 1)

    def query(self, t: float, theta3: float, dtheta3: float) -> dict:
        """The controller's command at time t from a measured state.

        Returns a dict: ``stage``, ``tau3`` (the policy's optimal joint-3
        torque, in its lookup mode), and 3-tuples ``theta``, ``dtheta``,
        ``ddtheta`` (references), ``tau`` and ``tau_d`` (model feedforward
        torques and their disturbance part).  Raises the library's errors
        (:class:`jdt.ArgumentError`, :class:`jdt.StartOutsideError`,
        :class:`jdt.InfeasibleError`).
        """
        h = self._h()
        c = ffi.new("jdt_command *")
        err = ffi.new("jdt_error *")
        raise_for(lib.jdt_policy_query(h, float(t), float(theta3), float(dtheta3), c, err), err)
        return {"stage": int(c.stage), "tau3": float(c.tau3),
                "theta": tuple(c.theta), "dtheta": tuple(c.dtheta),
                "ddtheta": tuple(c.ddtheta), "tau": tuple(c.tau), "tau_d": tuple(c.tau_d)}

    def cost0(self, theta3: float, dtheta3: float) -> float:
        """The DP's cost-to-go at stage 0 at (theta3, dtheta3) (+inf if none)."""
        out = ffi.new("double *")
        err = ffi.new("jdt_error *")
        raise_for(lib.jdt_policy_cost0(self._h(), float(theta3), float(dtheta3), out, err), err)
        return out[0]

    def trace(self, theta3: Optional[float] = None, dtheta3: Optional[float] = None) -> "Trajectory":
        """Follow the policy from (theta3, dtheta3) (default: the problem's start)."""
        h = self._h()
        th = self.problem.start[0] if theta3 is None else float(theta3)
        w = self.problem.start[1] if dtheta3 is None else float(dtheta3)
        n = lib.jdt_policy_stages(h)
        rows = ffi.new("jdt_trace_row[]", n)
        s = ffi.new("jdt_trace_summary *")
        err = ffi.new("jdt_error *")
        raise_for(lib.jdt_trace(h, th, w, rows, n, s, err), err)
        return Trajectory(rows, n, s, self.problem, (th, w))


class Trajectory:
    """A traced motion: numpy arrays over the N stages (views of one C buffer).

    Attributes:
        t (N,), theta, dtheta, ddtheta, tau, tau_d (N, 3), P1, P2 (N,),
        tip (N, 2); accelerations and torques of row k act from t[k] on.
        summary: dict of dp_cost, traced_cost, int_P1, int_P2, peak_P1,
        peak_P2, max_abs_dtheta.
    """

    def __init__(self, rows, n: int, s, problem: Problem, start) -> None:
        self._rows = rows  # keeps the C buffer alive
        a = np.frombuffer(ffi.buffer(rows), dtype=np.float64).reshape(n, len(COLUMNS))
        a.flags.writeable = False
        self.array = a
        self.problem = problem
        self.start = start
        self.t = a[:, 0]
        self.theta = a[:, 1:4]
        self.dtheta = a[:, 4:7]
        self.ddtheta = a[:, 7:10]
        self.tau = a[:, 10:13]
        self.tau_d = a[:, 13:16]
        self.P1 = a[:, 16]
        self.P2 = a[:, 17]
        self.tip = a[:, 18:20]
        self.summary = {
            "dp_cost": s.dp_cost, "traced_cost": s.traced_cost, "int_P1": s.int_P1,
            "int_P2": s.int_P2, "peak_P1": s.peak_P1, "peak_P2": s.peak_P2,
            "max_abs_dtheta": list(s.max_abs_dtheta),
        }

    def __len__(self) -> int:
        return self.array.shape[0]

    def to_csv(self, file: Union[None, str, os.PathLike, io.TextIOBase] = None) -> str:
        """The CSV that jdt-trace prints (same header, %.17g, byte for byte).

        Writes it to `file` (a path or a text stream) if given; returns it.
        """
        lines = [",".join(COLUMNS)]
        lines += [",".join("%.17g" % v for v in row) for row in self.array.tolist()]
        text = "\n".join(lines) + "\n"
        if isinstance(file, (str, os.PathLike)):
            with open(file, "w", newline="") as f:
                f.write(text)
        elif file is not None:
            file.write(text)
        return text

    def to_dict(self) -> Dict[str, np.ndarray]:
        """Column name -> array (copies), plus the summary under "summary"."""
        d = {name: self.array[:, i].copy() for i, name in enumerate(COLUMNS)}
        d["summary"] = dict(self.summary)
        return d


__all__ = ["solve", "Policy", "Trajectory", "COLUMNS", "JdtError"]
