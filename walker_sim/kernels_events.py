"""Compiled kernels, the events: guard values, RK4 with projection, and the integration to the
first guard crossing (Illinois root finding).  See walker_sim.kernels for the notation."""

import numpy as np
from numba import njit
from walker_sim import kernel_cache  # noqa: F401 (numba's cache keyed by all kernel sources)

from walker_sim.kernels_body import (
    P_SLOPE, P_MU, M_SLIDE1, XH, YH, TH2, THB, TH2S, PT_HEEL1, PT_TOE1, PT_HEEL2, PT_TOE2, AIR,
    HEEL, TOE, FLAT, HEEL_SLIDE, TOE_SLIDE, FLAT_SLIDE, NF_KNEE, G_KNEE_STRIKE, G_KNEE_UNLOCK,
    G_HIP_LOW, G_TILT, G_CONE1, G_SLIDE1, NG, INACTIVE, kinematics, height_above_ground,
)
from walker_sim.kernels_contact import (
    accelerations, project,
)


@njit(cache=True)
def guards(P, q, pos, nf, mode, offsets, vt):
    """Guard values; an event happens where one crosses from >= 0 to < 0.

    offsets = (position offset m, force offset N, fall hip height m, fall tilt rad, slide
    speed offset m/s).  Heights of heel, toe and hip are taken above the ground under each
    (a step-down's lower level beyond its edge).  vt = each foot's sliding point's velocity
    along the ground (m/s; read only for a foot sliding against finite friction).
    """
    g = np.full(NG, INACTIVE)
    mu = P[P_MU]
    if np.isfinite(mu):
        for foot in range(2):
            state = mode[1 + foot]
            b = 1 + 4 * foot
            if state == HEEL or state == TOE or state == FLAT:
                g[G_CONE1 + foot] = (mu * (nf[b + 1] + nf[b + 3])
                                     - abs(nf[b] + nf[b + 2]) + offsets[1])
            elif mode[M_SLIDE1 + foot] != 0:  # HEEL_SLIDE, TOE_SLIDE or FLAT_SLIDE
                g[G_SLIDE1 + foot] = mode[M_SLIDE1 + foot] * vt[foot] + offsets[4]
    sg, cg = np.sin(P[P_SLOPE]), np.cos(P[P_SLOPE])
    if mode[0]:
        g[G_KNEE_UNLOCK] = nf[NF_KNEE] + offsets[1]
    else:
        g[G_KNEE_STRIKE] = q[TH2] - q[TH2S] + offsets[0]
    for foot in range(2):
        state = mode[1 + foot]
        heel, toe = PT_HEEL1 + 2 * foot, PT_TOE1 + 2 * foot
        base = 2 + 4 * foot
        if state == AIR or state == TOE or state == TOE_SLIDE:
            g[base] = height_above_ground(P, sg, cg, pos[heel, 0], pos[heel, 1]) + offsets[0]
        if state == AIR or state == HEEL or state == HEEL_SLIDE:
            g[base + 1] = height_above_ground(P, sg, cg, pos[toe, 0], pos[toe, 1]) + offsets[0]
        if state == HEEL or state == FLAT or state == HEEL_SLIDE or state == FLAT_SLIDE:
            g[base + 2] = nf[1 + 4 * foot + 1] + offsets[1]
        if state == TOE or state == FLAT or state == TOE_SLIDE or state == FLAT_SLIDE:
            g[base + 3] = nf[1 + 4 * foot + 3] + offsets[1]
    g[G_HIP_LOW] = height_above_ground(P, sg, cg, q[XH], q[YH]) - offsets[2]
    g[G_TILT] = offsets[3] - abs(q[THB])
    return g


@njit(cache=True)
def rk4_step(P, a, q, qd, h, eq, k, c, mode, anchors):
    """One classical RK4 step of size h followed by projection onto the constraints."""
    a1, _, _ = accelerations(P, a, q, qd, eq, k, c, mode, anchors)
    return rk4_step_from(P, a, q, qd, a1, h, eq, k, c, mode, anchors)


@njit(cache=True)
def rk4_step_from(P, a, q, qd, a1, h, eq, k, c, mode, anchors):
    """RK4 step given the first stage's accelerations a1 = qdd(q, qd)."""
    # Element by element: q + 0.5 h qd and so on, each value as the array expressions give
    # it, in three reused pairs of arrays.
    n, half, sixth = q.shape[0], 0.5 * h, h / 6.0
    qs, vs = np.empty(n), np.empty(n)
    q_sum, v_sum = np.empty(n), np.empty(n)
    for i in range(n):
        qs[i], vs[i] = q[i] + half * qd[i], qd[i] + half * a1[i]    # stage 2
    a2, _, _ = accelerations(P, a, qs, vs, eq, k, c, mode, anchors)
    for i in range(n):
        q_sum[i], v_sum[i] = qd[i] + 2.0 * vs[i], a1[i] + 2.0 * a2[i]
        qs[i], vs[i] = q[i] + half * vs[i], qd[i] + half * a2[i]    # stage 3
    a3, _, _ = accelerations(P, a, qs, vs, eq, k, c, mode, anchors)
    for i in range(n):
        q_sum[i], v_sum[i] = q_sum[i] + 2.0 * vs[i], v_sum[i] + 2.0 * a3[i]
        qs[i], vs[i] = q[i] + h * vs[i], qd[i] + h * a3[i]          # stage 4
    a4, _, _ = accelerations(P, a, qs, vs, eq, k, c, mode, anchors)
    qn, vn = np.empty(n), np.empty(n)
    for i in range(n):
        qn[i] = q[i] + sixth * (q_sum[i] + vs[i])
        vn[i] = qd[i] + sixth * (v_sum[i] + a4[i])
    return project(P, a, qn, vn, mode, anchors)


@njit(cache=True)
def guards_at(P, a, q, qd, eq, k, c, mode, anchors, offsets):
    """Guard values, named forces, the lowest heel/toe height and qdd at a state."""
    qdd, nf, _ = accelerations(P, a, q, qd, eq, k, c, mode, anchors)
    pos, jac, _ = kinematics(a, q, qd)
    sg, cg = np.sin(P[P_SLOPE]), np.cos(P[P_SLOPE])
    low = INACTIVE
    for pt in (PT_HEEL1, PT_TOE1, PT_HEEL2, PT_TOE2):
        low = min(low, height_above_ground(P, sg, cg, pos[pt, 0], pos[pt, 1]))
    vt = np.zeros(2)
    for foot in range(2):
        if mode[M_SLIDE1 + foot] != 0:
            pt = PT_HEEL1 + 2 * foot + (1 if mode[1 + foot] == TOE_SLIDE else 0)
            vx, vy = qd[XH], qd[YH]
            for j in range(6):
                vx += jac[pt, 0, j] * qd[2 + j]
                vy += jac[pt, 1, j] * qd[2 + j]
            vt[foot] = cg * vx - sg * vy
    return guards(P, q, pos, nf, mode, offsets, vt), nf, low, qdd


@njit(cache=True)
def _locate(P, a, q0, qd0, h, eq, k, c, mode, anchors, offsets, gi, g0, g1, tol):
    """Illinois root finding of guard gi on tau in (0, h]; returns the tau just past it."""
    lo, hi, glo, ghi = 0.0, h, g0, g1
    side = 0
    for it in range(100):
        if hi - lo <= tol:
            break
        tau = hi - ghi * (hi - lo) / (ghi - glo)
        if not lo < tau < hi or it >= 40:
            tau = 0.5 * (lo + hi)
        qt, vt = rk4_step(P, a, q0, qd0, tau, eq, k, c, mode, anchors)
        gt = guards_at(P, a, qt, vt, eq, k, c, mode, anchors, offsets)[0][gi]
        if gt < 0.0:
            hi, ghi = tau, gt
            if side == -1:
                glo *= 0.5
            side = -1
        else:
            lo, glo = tau, gt
            if side == 1:
                ghi *= 0.5
            side = 1
    return hi


@njit(cache=True)
def advance(P, a, q, qd, nsteps, h, eq, k, c, mode, anchors, offsets, tol):
    """Integrate up to nsteps RK4 steps of size h, stopping at the first guard crossing.

    Returns (q, qd, time advanced, index of the guard that fired or -1, lowest heel/toe
    height seen at any accepted step, named contact forces at the returned state).
    """
    g0, nf0, low, acc0 = guards_at(P, a, q, qd, eq, k, c, mode, anchors, offsets)
    for gi in range(NG):
        if g0[gi] < 0.0:
            return q, qd, 0.0, gi, low, nf0
    elapsed = 0.0
    for _ in range(nsteps):
        q1, qd1 = rk4_step_from(P, a, q, qd, acc0, h, eq, k, c, mode, anchors)
        g1, nf1, low1, acc1 = guards_at(P, a, q1, qd1, eq, k, c, mode, anchors, offsets)
        first, t_first = -1, h
        for gi in range(NG):
            if g1[gi] < 0.0:
                tau = _locate(P, a, q, qd, h, eq, k, c, mode, anchors, offsets, gi,
                              g0[gi], g1[gi], tol)
                if tau < t_first or first < 0:
                    first, t_first = gi, tau
        if first >= 0:
            qe, qde = rk4_step_from(P, a, q, qd, acc0, t_first, eq, k, c, mode, anchors)
            ge, nfe, lowe, _ = guards_at(P, a, qe, qde, eq, k, c, mode, anchors, offsets)
            # A guard below zero at the located time but not at the step's end dipped and
            # came back inside the step (a lifted toe that touches down again within it):
            # it crossed first, so locate it in (0, t_first].
            for _again in range(NG):
                earlier = -1
                for gi in range(NG):
                    if gi != first and ge[gi] < 0.0 <= g0[gi]:
                        tau = _locate(P, a, q, qd, t_first, eq, k, c, mode, anchors, offsets,
                                      gi, g0[gi], ge[gi], tol)
                        if tau < t_first:
                            earlier, t_first = gi, tau
                if earlier < 0:
                    break
                first = earlier
                qe, qde = rk4_step_from(P, a, q, qd, acc0, t_first, eq, k, c, mode, anchors)
                ge, nfe, lowe, _ = guards_at(P, a, qe, qde, eq, k, c, mode, anchors, offsets)
            return qe, qde, elapsed + t_first, first, min(low, lowe), nfe
        q, qd, g0, nf0, acc0 = q1, qd1, g1, nf1, acc1
        low = min(low, low1)
        elapsed += h
    return q, qd, elapsed, -1, low, nf0
