# ruff: noqa: F401  (this module re-exports the three kernel modules' names)
"""Compiled kernels: kinematics, equations of motion (paper eqs. 4-9), impacts (eq. 13), RK4.

Notation maps to the paper: ``q = (x_h, y_h, th1, th2, thb, th2s, th1f, th2f)`` (eq. 1), ``J``
the Jacobian of each stick's CoM and angle (eq. 2), ``M_q = J' M J`` (eq. 6),
``F_q = J' (F - M Jdot qdot)`` (eq. 7), ``Phi`` the constraint Jacobian and the KKT system of
eq. 9.  Kinematics is written in closed form for planar sticks: a point is the hip plus a sum of
lever arms ``a_j u(th_j)`` with ``u`` a unit vector of one angle, so ``dp/dth_j = a_j u'(th_j)``
and, because ``u'' = -u``, the convective acceleration is ``-sum_j a_j thdot_j^2 u(th_j)``.

Everything here is a pure function of arrays; ``walker_sim.dynamics`` wraps it with named types.
The kernels live in three modules: kernels_body (indices, kinematics, M_q, F_q), kernels_contact
(constraints, KKT, impacts, projection) and kernels_events (guards, RK4, event location);
this module gathers their names.
"""

from walker_sim.kernels_body import (
    P_MB, P_LB, P_CB, P_MT, P_LT, P_MS, P_LS, P_MF, P_DH, P_DT, P_G, P_SLOPE, P_ML, P_CL, P_IL,
    P_STEP_X, P_STEP_H, P_MU, M_KNEE, M_FOOT1, M_FOOT2, M_SLIDE1, M_SLIDE2, XH, YH, TH1, TH2,
    THB, TH2S, TH1F, TH2F, NQ, _DOWN, _UP, _HORIZ, ANGLE_KIND, PT_LEG, PT_THIGH, PT_BODY,
    PT_SHANK, PT_FOOT1, PT_FOOT2, PT_HEEL1, PT_TOE1, PT_HEEL2, PT_TOE2, PT_KNEE2, PT_ANKLE1,
    PT_ANKLE2, NPT, AIR, HEEL, TOE, FLAT, HEEL_SLIDE, TOE_SLIDE, FLAT_SLIDE, NF_KNEE, NF_SIZE,
    G_KNEE_STRIKE, G_KNEE_UNLOCK, G_HIP_LOW, G_TILT, G_CONE1, G_CONE2, G_SLIDE1, G_SLIDE2, NG,
    INACTIVE, lever_arms, kinematics, body_masses, joint_angles, joint_torques,
    mass_and_forces, ground_at, height_above_ground, point_velocities,
)
from walker_sim.kernels_contact import (
    count_rows, _point_row, friction_factor, constraints, matvec, matvec_t, gram, solve_small,
    accelerations, solve_kkt, named, impact, _impact, residual, project,
)
from walker_sim.kernels_events import (
    guards, rk4_step, rk4_step_from, guards_at, _locate, advance,
)
