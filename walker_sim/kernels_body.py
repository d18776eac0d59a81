"""Compiled kernels, the body: the indices every kernel shares (parameters, q, points, foot
states, force slots, guards), kinematics, masses, joint torques, M_q and F_q (paper eqs. 1-7)
and the ground's height.  See walker_sim.kernels for the notation."""

import numpy as np
from numba import njit
from walker_sim import kernel_cache  # noqa: F401 (numba's cache keyed by all kernel sources)

# Indices into the parameter array built by WalkerParams.as_array().
P_MB, P_LB, P_CB, P_MT, P_LT, P_MS, P_LS, P_MF, P_DH, P_DT, P_G, P_SLOPE = range(12)
P_ML, P_CL, P_IL = 12, 13, 14
P_STEP_X, P_STEP_H = 15, 16  # step-down edge along the ground line (m, +inf = none), drop m
P_MU = 17  # Coulomb friction coefficient of heel and toe (+inf: contacts never slip)

# Entries of the mode array: knee locked, foot 1 and foot 2 states, then each foot's slide
# direction along the ground (+1 forward, -1 backward, 0 none or normal-only).
M_KNEE, M_FOOT1, M_FOOT2, M_SLIDE1, M_SLIDE2 = range(5)

# Indices into q.
XH, YH, TH1, TH2, THB, TH2S, TH1F, TH2F = range(8)
NQ = 8

# Kinds of angle: legs and shanks from the downward vertical, the body from the upward
# vertical, feet from the horizontal.
_DOWN, _UP, _HORIZ = 0, 1, 2
ANGLE_KIND = np.array([_DOWN, _DOWN, _UP, _DOWN, _HORIZ, _HORIZ], dtype=np.int64)

# Points: six CoMs, then heel/toe of each foot, swing knee and both ankles.
PT_LEG, PT_THIGH, PT_BODY, PT_SHANK, PT_FOOT1, PT_FOOT2 = range(6)
PT_HEEL1, PT_TOE1, PT_HEEL2, PT_TOE2, PT_KNEE2, PT_ANKLE1, PT_ANKLE2 = range(6, 13)
NPT = 13

# Foot contact states.  HEEL_SLIDE / TOE_SLIDE hold only the point's normal distance.  With
# a finite friction coefficient mu the ground's force on a sliding point is
# N (n - mu s t), s its slide direction (Coulomb's law, a non-associated force column).
# With unlimited friction a slide is normal-only: the contact a no-slip point passes
# through when its normal force reaches zero while the tangential force does not (mu N is
# then ~0), instead of chattering.  FLAT_SLIDE (finite friction only) is a flat foot
# sliding on heel and toe, both normal rows with that force.
AIR, HEEL, TOE, FLAT, HEEL_SLIDE, TOE_SLIDE, FLAT_SLIDE = 0, 1, 2, 3, 4, 5, 6

# Named force slots: knee stop, then per foot heel tangential/normal, toe tangential/normal.
NF_KNEE = 0
NF_SIZE = 9

# Guards: each fires when its value crosses from >= 0 to < 0.
G_KNEE_STRIKE, G_KNEE_UNLOCK = 0, 1
G_HIP_LOW, G_TILT = 10, 11
# With a finite friction coefficient: a sticking foot's force leaves its friction cone
# (mu N - |T|, per foot), a sliding point's speed along its slide direction reaches zero.
G_CONE1, G_CONE2, G_SLIDE1, G_SLIDE2 = 12, 13, 14, 15
NG = 16
INACTIVE = 1e300


@njit(cache=True)
def lever_arms(P):
    """Lever arm of every point on each of the six angles th1..th2f (rows = points)."""
    a = np.zeros((NPT, 6))
    L = P[P_LT] + P[P_LS]
    mid = 0.5 * (P[P_DT] - P[P_DH])
    a[PT_LEG, 0] = P[P_CL]
    a[PT_THIGH, 1] = 0.5 * P[P_LT]
    a[PT_BODY, 2] = P[P_CB]
    a[PT_SHANK, 1] = P[P_LT]
    a[PT_SHANK, 3] = 0.5 * P[P_LS]
    for pt, foot_arm in ((PT_FOOT1, mid), (PT_HEEL1, -P[P_DH]), (PT_TOE1, P[P_DT])):
        a[pt, 0] = L
        a[pt, 4] = foot_arm
    for pt, foot_arm in ((PT_FOOT2, mid), (PT_HEEL2, -P[P_DH]), (PT_TOE2, P[P_DT])):
        a[pt, 1] = P[P_LT]
        a[pt, 3] = P[P_LS]
        a[pt, 5] = foot_arm
    a[PT_KNEE2, 1] = P[P_LT]
    a[PT_ANKLE1, 0] = L
    a[PT_ANKLE2, 1] = P[P_LT]
    a[PT_ANKLE2, 3] = P[P_LS]
    return a


@njit(cache=True)
def kinematics(a, q, qd):
    """Positions (NPT, 2), Jacobian columns of the angles (NPT, 2, 6), convective terms."""
    u = np.empty((6, 2))
    du = np.empty((6, 2))
    for j in range(6):
        s, c = np.sin(q[2 + j]), np.cos(q[2 + j])
        kind = ANGLE_KIND[j]
        if kind == _DOWN:
            u[j, 0], u[j, 1], du[j, 0], du[j, 1] = s, -c, c, s
        elif kind == _UP:
            u[j, 0], u[j, 1], du[j, 0], du[j, 1] = -s, c, -c, -s
        else:
            u[j, 0], u[j, 1], du[j, 0], du[j, 1] = c, s, -s, c
    pos = np.empty((NPT, 2))
    jac = np.empty((NPT, 2, 6))
    conv = np.empty((NPT, 2))
    for p in range(NPT):
        px, py, cx, cy = q[XH], q[YH], 0.0, 0.0
        for j in range(6):
            arm = a[p, j]
            px += arm * u[j, 0]
            py += arm * u[j, 1]
            jac[p, 0, j] = arm * du[j, 0]
            jac[p, 1, j] = arm * du[j, 1]
            w2 = arm * qd[2 + j] * qd[2 + j]
            cx -= w2 * u[j, 0]
            cy -= w2 * u[j, 1]
        pos[p, 0], pos[p, 1] = px, py
        conv[p, 0], conv[p, 1] = cx, cy
    return pos, jac, conv


@njit(cache=True)
def body_masses(P):
    """Masses and CoM inertias of leg, thigh, body, shank, foot 1, foot 2."""
    m = np.array([P[P_ML], P[P_MT], P[P_MB], P[P_MS], P[P_MF], P[P_MF]])
    lf = P[P_DH] + P[P_DT]
    inertia = np.array([P[P_IL], P[P_MT] * P[P_LT] ** 2 / 12.0, P[P_MB] * P[P_LB] ** 2 / 12.0,
                        P[P_MS] * P[P_LS] ** 2 / 12.0, P[P_MF] * lf * lf / 12.0,
                        P[P_MF] * lf * lf / 12.0])
    return m, inertia


@njit(cache=True)
def joint_angles(q, qd):
    """Clinical joint angles and rates: hip1, knee1 (always 0), ankle1, hip2, knee2, ankle2."""
    phi = np.array([q[TH1] - q[THB], 0.0, q[TH1F] - q[TH1],
                    q[TH2] - q[THB], q[TH2] - q[TH2S], q[TH2F] - q[TH2S]])
    phid = np.array([qd[TH1] - qd[THB], 0.0, qd[TH1F] - qd[TH1],
                     qd[TH2] - qd[THB], qd[TH2] - qd[TH2S], qd[TH2F] - qd[TH2S]])
    return phi, phid


@njit(cache=True)
def joint_torques(q, qd, eq, k, c):
    """Spring-damper torques tau = k (eq - phi) - c phidot; the rigid stance knee gives 0.

    (joint_angles' values, element by element, without its arrays.)
    """
    phi = (q[TH1] - q[THB], 0.0, q[TH1F] - q[TH1],
           q[TH2] - q[THB], q[TH2] - q[TH2S], q[TH2F] - q[TH2S])
    phid = (qd[TH1] - qd[THB], 0.0, qd[TH1F] - qd[TH1],
            qd[TH2] - qd[THB], qd[TH2] - qd[TH2S], qd[TH2F] - qd[TH2S])
    tau = np.empty(6)
    for i in range(6):
        tau[i] = k[i] * (eq[i] - phi[i]) - c[i] * phid[i]
    tau[1] = 0.0
    return tau


@njit(cache=True)
def body_mass(P, b):
    """Mass (kg) and CoM inertia (kg m^2) of body b, as body_masses gives them."""
    if b == 0:
        return P[P_ML], P[P_IL]
    if b == 1:
        return P[P_MT], P[P_MT] * P[P_LT] ** 2 / 12.0
    if b == 2:
        return P[P_MB], P[P_MB] * P[P_LB] ** 2 / 12.0
    if b == 3:
        return P[P_MS], P[P_MS] * P[P_LS] ** 2 / 12.0
    lf = P[P_DH] + P[P_DT]
    return P[P_MF], P[P_MF] * lf * lf / 12.0


@njit(cache=True)
def mass_and_forces(P, a, q, qd, eq, k, c):
    """M_q (eq. 6) and F_q (eq. 7) of the unconstrained 8-coordinate system."""
    pos, jac, conv = kinematics(a, q, qd)
    M = np.zeros((NQ, NQ))
    F = np.zeros(NQ)
    g = P[P_G]
    for b in range(6):
        mb, inertia_b = body_mass(P, b)
        fx = -mb * conv[b, 0]
        fy = -mb * (g + conv[b, 1])
        M[XH, XH] += mb
        M[YH, YH] += mb
        F[XH] += fx
        F[YH] += fy
        for i in range(6):
            jx, jy = jac[b, 0, i], jac[b, 1, i]
            if jx == 0.0 and jy == 0.0:
                continue
            M[XH, 2 + i] += mb * jx
            M[YH, 2 + i] += mb * jy
            F[2 + i] += jx * fx + jy * fy
            for j in range(i, 6):
                M[2 + i, 2 + j] += mb * (jx * jac[b, 0, j] + jy * jac[b, 1, j])
        M[2 + b, 2 + b] += inertia_b
    for r in range(NQ):  # symmetric fill
        for s_ in range(r):
            M[r, s_] = M[s_, r]
    tau = joint_torques(q, qd, eq, k, c)
    # Generalized joint forces (dphi/dq)' tau for the linear joint angles.
    F[TH1] += tau[0] - tau[2]
    F[THB] -= tau[0] + tau[3]
    F[TH1F] += tau[2]
    F[TH2] += tau[3] + tau[4]
    F[TH2S] += -tau[4] - tau[5]
    F[TH2F] += tau[5]
    return M, F, pos, jac, conv


@njit(cache=True)
def ground_at(P, s):
    """Ground height along the ground's normal (m) at coordinate s (m) along its line.

    0 before the step-down's edge, -step_height from the edge on (0 everywhere without one).
    """
    if s >= P[P_STEP_X]:
        return 0.0 - P[P_STEP_H]
    return 0.0


@njit(cache=True)
def height_above_ground(P, sg, cg, x, y):
    """Normal distance (m) of world point (x, y) above the ground under it (at its own s)."""
    return sg * x + cg * y - ground_at(P, cg * x - sg * y)




@njit(cache=True)
def point_velocities(jac, qd):
    """World velocities (NPT, 2) of the points from kinematics' Jacobian (see matvec)."""
    out = np.empty((jac.shape[0], 2))
    for p in range(jac.shape[0]):
        for i in range(2):
            acc = 0.0
            for j in range(jac.shape[2]):
                acc += jac[p, i, j] * qd[2 + j]
            out[p, i] = qd[i] + acc
    return out
