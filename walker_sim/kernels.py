"""Compiled kernels: kinematics, equations of motion (paper eqs. 4-9), impacts (eq. 13), RK4.

Notation maps to the paper: ``q = (x_h, y_h, th1, th2, thb, th2s, th1f, th2f)`` (eq. 1), ``J``
the Jacobian of each stick's CoM and angle (eq. 2), ``M_q = J' M J`` (eq. 6),
``F_q = J' (F - M Jdot qdot)`` (eq. 7), ``Phi`` the constraint Jacobian and the KKT system of
eq. 9.  Kinematics is written in closed form for planar sticks: a point is the hip plus a sum of
lever arms ``a_j u(th_j)`` with ``u`` a unit vector of one angle, so ``dp/dth_j = a_j u'(th_j)``
and, because ``u'' = -u``, the convective acceleration is ``-sum_j a_j thdot_j^2 u(th_j)``.

Everything here is a pure function of arrays; ``walker_sim.dynamics`` wraps it with named types.
"""

import numpy as np
from numba import njit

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
    """Spring-damper torques tau = k (eq - phi) - c phidot; the rigid stance knee gives 0."""
    phi, phid = joint_angles(q, qd)
    tau = k * (eq - phi) - c * phid
    tau[1] = 0.0
    return tau


@njit(cache=True)
def mass_and_forces(P, a, q, qd, eq, k, c):
    """M_q (eq. 6) and F_q (eq. 7) of the unconstrained 8-coordinate system."""
    pos, jac, conv = kinematics(a, q, qd)
    m, inertia = body_masses(P)
    M = np.zeros((NQ, NQ))
    F = np.zeros(NQ)
    g = P[P_G]
    for b in range(6):
        mb = m[b]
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
        M[2 + b, 2 + b] += inertia[b]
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
def count_rows(mode):
    """Number of constraint rows of a mode (knee_locked, foot1 state, foot2 state)."""
    n = 1 + (1 if mode[0] else 0)
    for f in (mode[1], mode[2]):
        if f == HEEL or f == TOE:
            n += 2
        elif f == FLAT:
            n += 3
        elif f == HEEL_SLIDE or f == TOE_SLIDE:
            n += 1
        elif f == FLAT_SLIDE:
            n += 2
    return n


@njit(cache=True)
def _point_row(Phi, rhs, xi, row, jac, conv, pos, pt, d0, d1, anchor):
    """One constraint row d . p(q) - anchor = 0 for point pt along direction (d0, d1)."""
    Phi[row, XH] = d0
    Phi[row, YH] = d1
    for j in range(6):
        Phi[row, 2 + j] = d0 * jac[pt, 0, j] + d1 * jac[pt, 1, j]
    rhs[row] = -(d0 * conv[pt, 0] + d1 * conv[pt, 1])
    xi[row] = d0 * pos[pt, 0] + d1 * pos[pt, 1] - anchor


@njit(cache=True)
def friction_factor(P, mode, foot):
    """-mu s of a foot's sliding point: its tangential force per unit normal force
    (0 when the foot does not slide against a finite friction coefficient)."""
    mu = P[P_MU]
    s = mode[M_SLIDE1 + foot]
    if s == 0 or not np.isfinite(mu):
        return 0.0
    return -mu * s


@njit(cache=True)
def constraints(P, mode, anchors, pos, jac, conv):
    """Phi, -Phidot qdot, contact residuals xi and the named-force slot of each row.

    The BODY and KNEE residuals need q and are filled by `residual`.

    anchors = (heel1, toe1, heel2, toe2) positions along the ground, m.  A normal row holds
    its point at the ground height of that point's anchor (the level it touched down on).

    Also returns C, the direction of each row's force in q (Phi's row, but n - mu s t for a
    point sliding against friction), and fric, the tangential force per unit normal force
    of each row (-mu s on such a row, else 0).
    """
    n = count_rows(mode)
    Phi = np.zeros((n, NQ))
    rhs = np.zeros(n)
    xi = np.zeros(n)
    slot = np.full(n, -1, dtype=np.int64)
    fric = np.zeros(n)
    fpt = np.zeros(n, dtype=np.int64)  # the point of a sliding row
    Phi[0, TH1] = -0.5
    Phi[0, TH2] = -0.5
    Phi[0, THB] = 1.0
    row = 1
    if mode[0]:
        Phi[row, TH2] = 1.0
        Phi[row, TH2S] = -1.0
        slot[row] = NF_KNEE
        row += 1
    sg, cg = np.sin(P[P_SLOPE]), np.cos(P[P_SLOPE])
    for foot in range(2):
        state = mode[1 + foot]
        heel, toe = PT_HEEL1 + 2 * foot, PT_TOE1 + 2 * foot
        base = 1 + 4 * foot
        if state == HEEL or state == FLAT:
            _point_row(Phi, rhs, xi, row, jac, conv, pos, heel, cg, -sg, anchors[2 * foot])
            slot[row] = base
            row += 1
        if state == HEEL or state == FLAT or state == HEEL_SLIDE or state == FLAT_SLIDE:
            level = ground_at(P, anchors[2 * foot])
            _point_row(Phi, rhs, xi, row, jac, conv, pos, heel, sg, cg, level)
            slot[row] = base + 1
            if state == HEEL_SLIDE or state == FLAT_SLIDE:
                fric[row], fpt[row] = friction_factor(P, mode, foot), heel
            row += 1
        if state == TOE:
            _point_row(Phi, rhs, xi, row, jac, conv, pos, toe, cg, -sg, anchors[2 * foot + 1])
            slot[row] = base + 2
            row += 1
        if state == TOE or state == FLAT or state == TOE_SLIDE or state == FLAT_SLIDE:
            level = ground_at(P, anchors[2 * foot + 1])
            _point_row(Phi, rhs, xi, row, jac, conv, pos, toe, sg, cg, level)
            slot[row] = base + 3
            if state == TOE_SLIDE or state == FLAT_SLIDE:
                fric[row], fpt[row] = friction_factor(P, mode, foot), toe
            row += 1
    C = Phi.copy()
    for r in range(n):
        if fric[r] != 0.0:  # a sliding point's force: N (n + fric t), t = (cg, -sg)
            pt = fpt[r]
            C[r, XH] += fric[r] * cg
            C[r, YH] -= fric[r] * sg
            for j in range(6):
                C[r, 2 + j] += fric[r] * (cg * jac[pt, 0, j] - sg * jac[pt, 1, j])
    return Phi, rhs, xi, slot, C, fric


@njit(cache=True)
def matvec(A, x):
    """A @ x by explicit loops.

    numba's `@` and `np.linalg` call BLAS and LAPACK, whose kernels OpenBLAS picks by CPU
    at run time with different summation orders; loops make every CPU compute the same bits.
    """
    out = np.zeros(A.shape[0])
    for i in range(A.shape[0]):
        acc = 0.0
        for j in range(A.shape[1]):
            acc += A[i, j] * x[j]
        out[i] = acc
    return out


@njit(cache=True)
def matvec_t(A, x):
    """A.T @ x by explicit loops (see matvec)."""
    out = np.zeros(A.shape[1])
    for j in range(A.shape[1]):
        acc = 0.0
        for i in range(A.shape[0]):
            acc += A[i, j] * x[i]
        out[j] = acc
    return out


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


@njit(cache=True)
def gram(A):
    """A @ A.T by explicit loops (see matvec)."""
    n, m = A.shape
    out = np.zeros((n, n))
    for i in range(n):
        for j in range(n):
            acc = 0.0
            for k in range(m):
                acc += A[i, k] * A[j, k]
            out[i, j] = acc
    return out


@njit(cache=True)
def solve_small(A, b):
    """Solve A x = b in place by Gaussian elimination with partial pivoting (n <= ~20).

    Faster than LAPACK's gesv through numba for the 9-16 unknowns of the KKT systems, and
    the same bits on every CPU (see matvec).
    Raises np.linalg.LinAlgError for a singular A.
    """
    n = A.shape[0]
    for col in range(n):
        piv, big = col, abs(A[col, col])
        for r in range(col + 1, n):
            if abs(A[r, col]) > big:
                piv, big = r, abs(A[r, col])
        if big < 1e-13:
            raise np.linalg.LinAlgError('singular KKT matrix')
        if piv != col:
            for j in range(col, n):
                A[col, j], A[piv, j] = A[piv, j], A[col, j]
            b[col], b[piv] = b[piv], b[col]
        inv = 1.0 / A[col, col]
        for r in range(col + 1, n):
            f = A[r, col] * inv
            if f != 0.0:
                for j in range(col + 1, n):
                    A[r, j] -= f * A[col, j]
                b[r] -= f * b[col]
    for r in range(n - 1, -1, -1):
        acc = b[r]
        for j in range(r + 1, n):
            acc -= A[r, j] * b[j]
        b[r] = acc / A[r, r]
    return b


@njit(cache=True)
def accelerations(P, a, q, qd, eq, k, c, mode, anchors):
    """Solve the KKT system of eq. 9: returns qdd (8) and the named forces (NF_SIZE)."""
    M, F, pos, jac, conv = mass_and_forces(P, a, q, qd, eq, k, c)
    Phi, crhs, _, slot, C, fric = constraints(P, mode, anchors, pos, jac, conv)
    n = Phi.shape[0]
    A = np.zeros((NQ + n, NQ + n))
    b = np.zeros(NQ + n)
    A[:NQ, :NQ] = M
    A[:NQ, NQ:] = -C.T
    A[NQ:, :NQ] = Phi
    b[:NQ] = F
    b[NQ:] = crhs
    sol = solve_small(A, b)
    return sol[:NQ], named(sol[NQ:], slot, fric), sol[NQ:]


@njit(cache=True)
def named(lam, slot, fric):
    """Named forces (NF_SIZE) from the rows' multipliers; a sliding point's friction force
    goes into its tangential slot."""
    nf = np.zeros(NF_SIZE)
    for r in range(lam.shape[0]):
        if slot[r] >= 0:
            nf[slot[r]] = lam[r]
            if fric[r] != 0.0:
                nf[slot[r] - 1] = fric[r] * lam[r]
    return nf


@njit(cache=True)
def impact(P, a, q, qd, mode, anchors):
    """Fully inelastic impact (eq. 13) into the constraint set of `mode`.

    Returns the post-impact velocity and the named impulses.  A point that slides against
    friction takes its impulse along n - mu s t (Coulomb's law during the impact, s its slide
    direction); without such a point this is the mass-weighted projection of qdot onto
    Phi qdot = 0.
    """
    return _impact(P, a, q, qd, mode, anchors, True)


@njit(cache=True)
def _impact(P, a, q, qd, mode, anchors, frictional):
    zeros6 = np.zeros(6)
    M, _, pos, jac, conv = mass_and_forces(P, a, q, qd, zeros6, zeros6, zeros6)
    Phi, _, _, slot, C, fric = constraints(P, mode, anchors, pos, jac, conv)
    if not frictional:
        C = Phi
        fric = np.zeros(Phi.shape[0])
    n = Phi.shape[0]
    A = np.zeros((NQ + n, NQ + n))
    b = np.zeros(NQ + n)
    A[:NQ, :NQ] = M
    A[:NQ, NQ:] = -C.T
    A[NQ:, :NQ] = Phi
    b[:NQ] = matvec(M, qd)
    sol = solve_small(A, b)
    return sol[:NQ], named(sol[NQ:], slot, fric)


@njit(cache=True)
def residual(P, a, q, mode, anchors):
    """Constraint residual xi(q) and Phi(q) of a mode."""
    zeros = np.zeros(NQ)
    pos, jac, conv = kinematics(a, q, zeros)
    Phi, _, xi, _, _, _ = constraints(P, mode, anchors, pos, jac, conv)
    xi[0] = q[THB] - 0.5 * (q[TH1] + q[TH2])
    if mode[0]:
        xi[1] = q[TH2] - q[TH2S]
    return xi, Phi


@njit(cache=True)
def project(P, a, q, qd, mode, anchors):
    """Drift control: Gauss-Newton onto xi(q) = 0, then qdot onto Phi qdot = 0.

    Skipped while the residuals stay below 1e-10 (RK4 drifts far less than that per step).
    """
    xi, Phi = residual(P, a, q, mode, anchors)
    if np.max(np.abs(xi)) < 1e-10 and np.max(np.abs(matvec(Phi, qd))) < 1e-10:
        return q, qd
    q = q.copy()
    for _ in range(3):
        if np.max(np.abs(xi)) < 1e-13:
            break
        q -= matvec_t(Phi, solve_small(gram(Phi), xi.copy()))
        xi, Phi = residual(P, a, q, mode, anchors)
    qd_new, _ = _impact(P, a, q, qd, mode, anchors, False)  # a projection, not an impact
    return q, qd_new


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
    q2, v2 = q + 0.5 * h * qd, qd + 0.5 * h * a1
    a2, _, _ = accelerations(P, a, q2, v2, eq, k, c, mode, anchors)
    q3, v3 = q + 0.5 * h * v2, qd + 0.5 * h * a2
    a3, _, _ = accelerations(P, a, q3, v3, eq, k, c, mode, anchors)
    q4, v4 = q + h * v3, qd + h * a3
    a4, _, _ = accelerations(P, a, q4, v4, eq, k, c, mode, anchors)
    qn = q + h / 6.0 * (qd + 2.0 * v2 + 2.0 * v3 + v4)
    vn = qd + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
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
            _, nfe, lowe, _ = guards_at(P, a, qe, qde, eq, k, c, mode, anchors, offsets)
            return qe, qde, elapsed + t_first, first, min(low, lowe), nfe
        q, qd, g0, nf0, acc0 = q1, qd1, g1, nf1, acc1
        low = min(low, low1)
        elapsed += h
    return q, qd, elapsed, -1, low, nf0
