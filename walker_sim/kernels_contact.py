"""Compiled kernels, the contacts: constraint rows with their force columns (Coulomb friction
on sliding points), the KKT system of eq. 9, impacts (eq. 13), projection, and the small
linear algebra they use.  See walker_sim.kernels for the notation."""

import numpy as np
from numba import njit
from walker_sim import kernel_cache  # noqa: F401 (numba's cache keyed by all kernel sources)

from walker_sim.kernels_body import (
    P_SLOPE, P_MU, M_SLIDE1, XH, YH, TH1, TH2, THB, TH2S, NQ, PT_HEEL1, PT_TOE1, HEEL, TOE,
    FLAT, HEEL_SLIDE, TOE_SLIDE, FLAT_SLIDE, NF_KNEE, NF_SIZE, kinematics, mass_and_forces,
    ground_at,
)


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
    sol = solve_kkt(M, C, Phi, F, crhs)
    return sol[:NQ], named(sol[NQ:], slot, fric), sol[NQ:]


@njit(cache=True)
def solve_kkt(M, C, Phi, top, bottom):
    """Solve [[M, -C'], [Phi, 0]] [x; lam] = [top; bottom] (C = Phi without friction)."""
    n = Phi.shape[0]
    A = np.zeros((NQ + n, NQ + n))
    b = np.zeros(NQ + n)
    A[:NQ, :NQ] = M
    for r in range(n):
        for i in range(NQ):
            A[i, NQ + r] = -C[r, i]
            A[NQ + r, i] = Phi[r, i]
    b[:NQ] = top
    b[NQ:] = bottom
    return solve_small(A, b)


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
    sol = solve_kkt(M, C, Phi, matvec(M, qd), np.zeros(Phi.shape[0]))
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
