"""Shared fixtures: a small solved problem and the C tools' paths."""
import dataclasses
import math
import os
import subprocess

import pytest

import jdt


def small_problem(**changes) -> jdt.Problem:
    p = jdt.Problem.paper()
    g = jdt.Grid(jdt.Axis(-math.pi / 2, math.pi / 2, 201), jdt.Axis(-math.pi, math.pi, 41),
                 jdt.Axis(-10.0, 10.0, 41), 41)
    return dataclasses.replace(p, grid=g, **changes)


@pytest.fixture(scope="session")
def tools():
    trace, solve = os.environ.get("JDT_TRACE"), os.environ.get("JDT_SOLVE")
    if not trace or not solve:
        pytest.skip("JDT_TRACE/JDT_SOLVE not set (run through meson test)")
    return {"trace": trace, "solve": solve}


@pytest.fixture(scope="session")
def policy_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("pol") / "small.jdtp"
    jdt.solve(small_problem(), path).close()
    return path


def run(*cmd) -> str:
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
