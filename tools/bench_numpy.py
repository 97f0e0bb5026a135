"""A plain numpy implementation of libjdt's DP, for ./tools/bench.

The same discretisation (README "The dynamic programme"): the same model,
integrator, nearest-node lookup, terminal set and tie rule, vectorised over
all nodes and controls of a stage at once.  Nearest mode only.  Written from
the documented semantics, not from the C code; numpy's transcendental
functions may differ from libm in the last bit, so the bench reports how
many control indices agree instead of demanding identical bytes.
"""
from __future__ import annotations

import math

import numpy as np


def _wrap(a):
    return a - 2 * math.pi * np.ceil((a - math.pi) / (2 * math.pi)) * ((a > math.pi) | (a <= -math.pi))


def solve_nearest(p: dict) -> tuple[np.ndarray, np.ndarray]:
    """Returns (controls [stages, n_theta3, n_dtheta3] int16, V0)."""
    l1, l2, l3 = p["lengths"]
    m1, m2, m3 = p["masses"]
    d1 = m1 * l1 * l1 / 3 + m2 * l2 * l2 / 3 + m3 * l3 * l3 / 3 + m2 * l1 * l1 + m3 * l1 * l1 + m3 * l2 * l2
    d2 = m2 * l2 * l2 / 3 + m3 * l3 * l3 / 3 + m3 * l2 * l2
    d3 = m3 * l3 * l3 / 3
    A, B, C = l1 * l2 * (0.5 * m2 + m3), 0.5 * m3 * l1 * l3, 0.5 * m3 * l2 * l3
    (thmin, thmax, nth), (wmin, wmax, nw), (umin, umax, nu) = p["theta3"], p["dtheta3"], p["tau3"]
    N, T = p["stages"], p["duration"]
    hth, hw, hu = (thmax - thmin) / (nth - 1), (wmax - wmin) / (nw - 1), (umax - umin) / (nu - 1)
    th = thmin + np.arange(nth) * hth
    th[-1] = thmax
    w = wmin + np.arange(nw) * hw
    w[-1] = wmax
    u = umin + np.arange(nu) * hu
    dt = T / (N - 1)
    half_dt2 = 0.5 * dt * dt
    tol = p["terminal_tol"] or 0.5 * hw
    sx, sy = p["start"]
    ex_, ey_ = p["end"]
    ctrl = np.empty((N, nth, nw), dtype=np.int16)
    Vnext = None
    feasT = None
    for k in range(N - 1, -1, -1):
        t = T * k / (N - 1)
        uu = min(max(t / T, 0.0), 1.0)
        s = uu ** 3 * (10 + uu * (-15 + 6 * uu))
        sd = 30 * uu * uu * (1 + uu * (-2 + uu)) / T
        sdd = 60 * uu * (1 + uu * (-3 + 2 * uu)) / (T * T)
        x = np.array([sx + s * (ex_ - sx), sy + s * (ey_ - sy)])
        xd = np.array([sd * (ex_ - sx), sd * (ey_ - sy)])
        xdd = np.array([sdd * (ex_ - sx), sdd * (ey_ - sy)])
        # IK of the virtual two-link arm, per theta3 node
        wx, wy = l2 + l3 * np.cos(th), l3 * np.sin(th)
        rho2 = wx * wx + wy * wy
        rho = np.sqrt(rho2)
        cpsi = (x[0] * x[0] + x[1] * x[1] - l1 * l1 - rho2) / (2 * l1 * rho)
        ik = (cpsi >= -1) & (cpsi <= 1)
        cp = np.clip(cpsi, -1, 1)
        spsi = p["elbow"] * np.sqrt(1 - cp * cp)
        q1 = _wrap(math.atan2(x[1], x[0]) - np.arctan2(rho * spsi, l1 + rho * cp))
        q2 = _wrap(np.arctan2(spsi, cp) - np.arctan2(wy, wx))
        phi = np.stack([q1, q1 + q2, q1 + q2 + th])
        cph, sph = np.cos(phi), np.sin(phi)
        exs, eys = np.array([l1, l2, l3])[:, None] * cph, np.array([l1, l2, l3])[:, None] * sph
        J3 = np.stack([-eys[2], exs[2]])
        J2 = np.stack([J3[0] - eys[1], J3[1] + exs[1]])
        J1 = np.stack([J2[0] - eys[0], J2[1] + exs[0]])
        det = J1[0] * J2[1] - J2[0] * J1[1]
        Ji = np.stack([J2[1] / det, -J2[0] / det, -J1[1] / det, J1[0] / det])
        f1 = -(Ji[0] * J3[0] + Ji[1] * J3[1])
        f2 = -(Ji[2] * J3[0] + Ji[3] * J3[1])
        v01 = Ji[0] * xd[0] + Ji[1] * xd[1]
        v02 = Ji[2] * xd[0] + Ji[3] * xd[1]
        c2, c3, c23 = np.cos(q2), np.cos(th), np.cos(q2 + th)
        s2, s3, s23 = np.sin(q2), np.sin(th), np.sin(q2 + th)
        D33 = d3
        D23 = d3 + C * c3
        D13 = D23 + B * c23
        D22 = d2 + 2 * (C * c3)
        D12 = D22 + A * c2 + B * c23
        D11 = d1 + 2 * (A * c2 + B * c23 + C * c3)
        t1 = np.stack([D11 * f1 + D12 * f2 + D13, D12 * f1 + D22 * f2 + D23, D13 * f1 + D23 * f2 + D33])
        a1 = t1[2]
        feas = ik & (np.abs(spsi) >= p["sing_min"]) & (np.abs(a1) >= p["a1_min"])
        td1 = np.stack([t1[0] - d1 * f1, t1[1] - d2 * f2, t1[2] - d3])
        # per (theta3, dtheta3) node
        W = w[None, :]
        dq1 = v01[:, None] + f1[:, None] * W
        dq2 = v02[:, None] + f2[:, None] * W
        om = [dq1, dq1 + dq2, dq1 + dq2 + W]
        jx = np.zeros_like(dq1)
        jy = np.zeros_like(dq1)
        for i, li in enumerate((l1, l2, l3)):
            ww = om[i] * om[i] * li
            jx = jx - ww * cph[i][:, None]
            jy = jy - ww * sph[i][:, None]
        ax, ay = xdd[0] - jx, xdd[1] - jy
        g1 = Ji[0][:, None] * ax + Ji[1][:, None] * ay
        g2 = Ji[2][:, None] * ax + Ji[3][:, None] * ay
        As2, Bs23, Cs3 = (A * s2)[:, None], (B * s23)[:, None], (C * s3)[:, None]
        w1, w2_, w3 = dq1, dq2, W
        w12 = w1 + w2_
        c3t = Cs3 * w3 * (2 * w12 + w3)
        h1 = -As2 * w2_ * (w1 + w12) - Bs23 * (w2_ + w3) * (w1 + w12 + w3) - c3t
        h2 = (As2 + Bs23) * w1 * w1 - c3t
        h3 = Bs23 * w1 * w1 + Cs3 * w12 * w12
        col = lambda a: a[:, None]
        tau0 = [col(D11) * g1 + col(D12) * g2 + h1, col(D12) * g1 + col(D22) * g2 + h2,
                col(D13) * g1 + col(D23) * g2 + h3]
        a0 = tau0[2]
        if p["criterion"] == "P1":
            v0 = [tau0[0] - d1 * g1, tau0[1] - d2 * g2, tau0[2]]
            v1 = td1
        else:
            v0, v1 = tau0, t1
        Q0 = v0[0] * v0[0] + v0[1] * v0[1] + v0[2] * v0[2]
        Q1 = 2 * (v0[0] * col(v1[0]) + v0[1] * col(v1[1]) + v0[2] * col(v1[2]))
        Q2 = col(v1[0] * v1[0] + v1[1] * v1[1] + v1[2] * v1[2])
        inv_a1 = col(1.0 / a1)
        alpha = (u[None, None, :] - a0[:, :, None]) * inv_a1[:, :, None]
        P = Q0[:, :, None] + alpha * (Q1[:, :, None] + alpha * Q2[:, :, None])
        if k == N - 1:
            best_u = np.argmin(np.where(np.isnan(P), np.inf, P), axis=2)
            V = np.where(np.abs(W) <= tol, 0.0, np.inf) * np.ones((nth, 1))
            feasT = feas
        else:
            th2 = th[:, None, None] + W[:, :, None] * dt + alpha * half_dt2
            w2 = W[:, :, None] + alpha * dt
            inbox = (th2 >= thmin) & (th2 <= thmax) & (w2 >= wmin) & (w2 <= wmax)
            i2 = np.clip(((np.clip(th2, thmin, thmax) - thmin) * (1.0 / hth) + 0.5).astype(np.int64), 0, nth - 1)
            if k == N - 2:
                Vs = np.where((np.abs(w2) <= tol) & feasT[i2], 0.0, np.inf)
            else:
                j2 = np.clip(((np.clip(w2, wmin, wmax) - wmin) * (1.0 / hw) + 0.5).astype(np.int64), 0, nw - 1)
                Vs = Vnext[i2, j2]
            cost = np.where(inbox, dt * P + Vs, np.inf)
            best_u = np.argmin(cost, axis=2)
            V = np.take_along_axis(cost, best_u[:, :, None], axis=2)[:, :, 0]
            best_u = np.where(np.isinf(V), -1, best_u)
        best_u = np.where(feas[:, None], best_u, -1)
        if k < N - 1:
            V = np.where(feas[:, None], V, np.inf)
        else:
            V = np.where(feas[:, None], V, np.inf)
        ctrl[k] = best_u
        Vnext = V
    return ctrl, Vnext
