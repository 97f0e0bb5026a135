"""Vectorised dynamics against an independent numpy implementation."""
import numpy as np
import pytest

import jdt


def rne(robot: jdt.Robot, q, qd, qdd):
    """Planar recursive Newton-Euler, vectorised over rows (written here)."""
    l = np.asarray(robot.lengths)
    m = np.asarray(robot.masses)
    I = m * l ** 2 / 12
    phi = np.cumsum(q, axis=1)
    w = np.cumsum(qd, axis=1)
    al = np.cumsum(qdd, axis=1)
    e = np.stack([np.cos(phi), np.sin(phi)], axis=-1)       # (N, 3, 2)
    ep = np.stack([-np.sin(phi), np.cos(phi)], axis=-1)
    n = q.shape[0]
    a_joint = np.zeros((n, 2))
    a_com = []
    for i in range(3):
        acc = al[:, i:i + 1] * ep[:, i] - (w[:, i:i + 1] ** 2) * e[:, i]
        a_com.append(a_joint + 0.5 * l[i] * acc)
        a_joint = a_joint + l[i] * acc
    cross = lambda a, b: a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    f_next = np.zeros((n, 2))
    n_next = np.zeros(n)
    tau = np.zeros((n, 3))
    for i in (2, 1, 0):
        f = m[i] * a_com[i] + f_next
        r_c = 0.5 * l[i] * e[:, i]
        r_p = l[i] * e[:, i]
        mom = n_next + I[i] * al[:, i] + cross(r_c, m[i] * a_com[i]) + cross(r_p, f_next)
        tau[:, i] = mom
        f_next, n_next = f, mom
    return tau


def test_dynamics_against_numpy_rne():
    rng = np.random.default_rng(7)
    for _ in range(20):
        robot = jdt.Robot(tuple(rng.uniform(0.2, 2, 3)), tuple(rng.uniform(0.5, 20, 3)))
        q = rng.uniform(-np.pi, np.pi, (500, 3))
        qd = rng.uniform(-5, 5, (500, 3))
        qdd = rng.uniform(-20, 20, (500, 3))
        tau, tau_d = jdt.dynamics(robot, q, qd, qdd)
        ref = rne(robot, q, qd, qdd)
        scale = np.maximum(1.0, np.abs(ref).max(axis=1, keepdims=True))
        assert np.abs(tau - ref).max() <= 1e-10 * scale.max()
        np.testing.assert_allclose(tau, ref, rtol=0, atol=1e-10 * float(scale.max()))
        # tau_d = tau - Dhat_ii qdd_i with Dhat the q-independent part of D_ii
        D = np.stack([rne(robot, q, np.zeros_like(q), np.tile(np.eye(3)[j], (500, 1)))
                      for j in range(3)], axis=2)
        grid = np.array([[0, a, b] for a in np.linspace(0, 2 * np.pi, 8, endpoint=False)
                         for b in np.linspace(0, 2 * np.pi, 8, endpoint=False)])
        Dg = np.stack([rne(robot, grid, np.zeros_like(grid), np.tile(np.eye(3)[j], (64, 1)))
                       for j in range(3)], axis=2)
        dhat = np.array([Dg[:, i, i].mean() for i in range(3)])
        np.testing.assert_allclose(jdt.constant_inertia(robot), dhat, rtol=1e-12)
        np.testing.assert_allclose(tau_d, ref - dhat * qdd, rtol=0, atol=1e-10 * float(scale.max()))
        np.testing.assert_allclose(jdt.inertia(robot, q), D, rtol=0, atol=1e-12 * D.max())


def test_one_row_and_shapes():
    r = jdt.Robot()
    q = np.array([0.1, 0.2, 0.3])
    tau, tau_d = jdt.dynamics(r, q, q, q)
    assert tau.shape == (3,) and tau_d.shape == (3,)
    assert jdt.inertia(r, q).shape == (3, 3)
    tau2, _ = jdt.dynamics(r, [list(q)], [list(q)], [list(q)])  # lists are converted
    np.testing.assert_array_equal(tau2[0], tau)


def test_no_copy_inputs_are_not_modified():
    r = jdt.Robot()
    q = np.random.default_rng(1).normal(size=(10, 3))
    q0 = q.copy()
    jdt.dynamics(r, q, q, q)
    np.testing.assert_array_equal(q, q0)


@pytest.mark.parametrize("bad,exc", [
    (np.zeros((4, 3), dtype=np.float32), TypeError),
    (np.zeros((4, 3), dtype=np.int64), TypeError),
    (np.zeros((4, 2)), ValueError),
    (np.zeros((4, 3, 1)), ValueError),
    (np.zeros((3, 4)).T, ValueError),          # not C-contiguous
    (np.zeros((4, 6))[:, ::2], ValueError),     # strided
])
def test_bad_arrays(bad, exc):
    ok = np.zeros((4, 3))
    with pytest.raises(exc):
        jdt.dynamics(jdt.Robot(), bad, ok, ok)


def test_rows_must_agree():
    with pytest.raises(ValueError, match="rows"):
        jdt.dynamics(jdt.Robot(), np.zeros((4, 3)), np.zeros((5, 3)), np.zeros((4, 3)))


def test_path_eval():
    p = jdt.Path()
    x, xd, xdd = p.eval([0.0, p.duration])
    np.testing.assert_allclose(x[0], p.start)
    np.testing.assert_allclose(x[1], p.end)
    np.testing.assert_allclose(xd, 0, atol=1e-15)
