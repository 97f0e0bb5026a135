"""jdt: minimum joint-disturbance-torque motion planning for a 3R planar arm.

A numpy-friendly layer over the C library libjdt (cffi, API mode)::

    import jdt
    problem = jdt.Problem.paper(criterion="P1")
    with jdt.solve(problem, "p1.jdtp") as policy:
        traj = policy.trace()
        print(traj.summary["peak_P1"], traj.theta.shape)
"""
from ._jdt_cffi import ffi as _ffi, lib as _lib
from .errors import *  # noqa: F401,F403  (JdtError and one class per code)
from .errors import ERRORS, JdtError, PolicyClosedError
from .model import Axis, Grid, Path, Problem, Robot, constant_inertia, dynamics, inertia
from .policy import COLUMNS, Policy, Trajectory, solve

__version__ = _ffi.string(_lib.jdt_version()).decode()

__all__ = ["Axis", "Grid", "Path", "Problem", "Robot", "constant_inertia", "dynamics",
           "inertia", "solve", "Policy", "Trajectory", "COLUMNS", "JdtError",
           "PolicyClosedError", "ERRORS", "__version__"]
