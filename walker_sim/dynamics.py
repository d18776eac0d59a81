"""Named, checked wrappers around the compiled equations of motion (paper eqs. 4-13)."""

from __future__ import annotations

import dataclasses
import enum
from typing import Sequence

import numpy as np

from walker_sim import kernels as kn
from walker_sim.errors import StateError
from walker_sim.params import WalkerParams

COORDINATES = ('x_h', 'y_h', 'theta_1', 'theta_2', 'theta_b', 'theta_2s', 'theta_1f',
               'theta_2f')
JOINTS = ('hip_1', 'knee_1', 'ankle_1', 'hip_2', 'knee_2', 'ankle_2')


class Foot(enum.IntEnum):
    """Contact state of one foot."""

    AIR = kn.AIR
    HEEL = kn.HEEL
    TOE = kn.TOE
    FLAT = kn.FLAT
    HEEL_SLIDE = kn.HEEL_SLIDE
    TOE_SLIDE = kn.TOE_SLIDE
    FLAT_SLIDE = kn.FLAT_SLIDE


@dataclasses.dataclass(frozen=True)
class Mode:
    """Active constraint set: the swing-knee lock and each foot's contact with anchors.

    Anchors are the positions along the ground (m) where heel and toe were fixed.  `slides`
    gives, per foot, the direction a HEEL_SLIDE, TOE_SLIDE or FLAT_SLIDE foot slides along
    the ground (+1 forward, -1 backward): with a finite friction coefficient the ground's
    force on each of its sliding points is N (n - mu * direction * t).  0 for a foot that
    does not slide, and for the normal-only slides of unlimited friction (entered where the
    normal force is zero).
    """

    knee_locked: bool
    foot1: Foot
    foot2: Foot
    anchors: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    slides: tuple[int, int] = (0, 0)

    def __post_init__(self) -> None:
        for foot, direction in zip((self.foot1, self.foot2), self.slides):
            sliding = foot in (Foot.HEEL_SLIDE, Foot.TOE_SLIDE, Foot.FLAT_SLIDE)
            if (direction not in (-1, 0, 1) or (direction != 0 and not sliding)
                    or (foot == Foot.FLAT_SLIDE and direction == 0)):
                raise StateError(f'slide direction {direction} for a foot in state '
                                 f'{Foot(foot).name}: only a sliding foot has one (+1 or -1)')

    def arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """The (mode, anchors) arrays the kernels take (built once per Mode, read-only)."""
        cached = self.__dict__.get('_arrays')
        if cached is None:
            m = np.array([int(self.knee_locked), int(self.foot1), int(self.foot2),
                          int(self.slides[0]), int(self.slides[1])], dtype=np.int64)
            anchors = np.array(self.anchors, dtype=np.float64)
            m.flags.writeable = anchors.flags.writeable = False
            cached = (m, anchors)
            object.__setattr__(self, '_arrays', cached)
        return cached

    def foot(self, index: int) -> Foot:
        """Contact state of foot 1 or 2."""
        return self.foot1 if index == 1 else self.foot2

    def slide(self, index: int) -> int:
        """Slide direction of foot 1 or 2 (+1, -1, or 0: not sliding against friction)."""
        return self.slides[index - 1]


@dataclasses.dataclass(frozen=True)
class Constraint:
    """One constraint block of DESIGN.md section 3 (BODY, KNEE, HEEL, TOE or FLAT)."""

    kind: str
    foot: int = 0
    s0: float = 0.0

    @classmethod
    def body(cls) -> 'Constraint':
        """Upper body bisects the thighs."""
        return cls('body')

    @classmethod
    def knee(cls) -> 'Constraint':
        """Swing knee locked straight."""
        return cls('knee')

    @classmethod
    def heel(cls, foot: int, s0: float) -> 'Constraint':
        """Heel of foot 1 or 2 fixed at s0 (m along the ground)."""
        return cls('heel', foot, s0)

    @classmethod
    def toe(cls, foot: int, s0: float) -> 'Constraint':
        """Toe of foot 1 or 2 fixed at s0 (m along the ground)."""
        return cls('toe', foot, s0)

    @classmethod
    def flat(cls, foot: int, s0: float) -> 'Constraint':
        """Foot flat: heel fixed at s0 and the toe on the ground."""
        return cls('flat', foot, s0)


_ROWS = {'heel': 2, 'toe': 2, 'flat': 3, 'body': 1, 'knee': 1}


def mode_from_constraints(blocks: Sequence[Constraint]) -> tuple[Mode, list[int]]:
    """Build a Mode from constraint blocks; also the kernel row index of each block's rows."""
    kinds = [b.kind for b in blocks]
    if kinds.count('body') != 1:
        raise StateError('the BODY constraint must appear exactly once')
    feet = {1: Foot.AIR, 2: Foot.AIR}
    anchors = [0.0, 0.0, 0.0, 0.0]
    for b in blocks:
        if b.kind in ('heel', 'toe', 'flat'):
            if b.foot not in feet or feet[b.foot] != Foot.AIR:
                raise StateError(f'foot {b.foot} is constrained twice or does not exist')
            feet[b.foot] = {'heel': Foot.HEEL, 'toe': Foot.TOE, 'flat': Foot.FLAT}[b.kind]
            anchors[2 * (b.foot - 1) + (1 if b.kind == 'toe' else 0)] = b.s0
            if b.kind == 'flat':  # the toe stands on the heel's level (a step's ground)
                anchors[2 * (b.foot - 1) + 1] = b.s0
    mode = Mode('knee' in kinds, feet[1], feet[2], tuple(anchors))
    start = {'body': 0, 'knee': 1}
    row = 1 + int(mode.knee_locked)
    for foot in (1, 2):
        start[f'foot{foot}'] = row
        row += {Foot.AIR: 0, Foot.HEEL: 2, Foot.TOE: 2, Foot.FLAT: 3}[feet[foot]]
    order = []
    for b in blocks:
        first = start[b.kind] if b.kind in start else start[f'foot{b.foot}']
        order.extend(range(first, first + _ROWS[b.kind]))
    return mode, order


def _check(q: np.ndarray, name: str, n: int = 8) -> np.ndarray:
    arr = np.asarray(q, dtype=np.float64)
    if arr.shape != (n,) or not np.all(np.isfinite(arr)):
        raise StateError(f'{name} must be {n} finite numbers, got {arr!r}')
    return arr


class Model:
    """The walker's equations of motion for one parameter set."""

    def __init__(self, params: WalkerParams) -> None:
        self.params = params
        self.P = params.as_array()
        self.arms = kn.lever_arms(self.P)

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """M_q = J' M J (eq. 6), 8x8."""
        z = np.zeros(6)
        return kn.mass_and_forces(self.P, self.arms, _check(q, 'q'), np.zeros(8), z, z, z)[0]

    def generalized_forces(self, q, qd, equilibrium, stiffness, damping) -> np.ndarray:
        """F_q of eq. 7 plus the joint springs: M_q qdd = F_q without constraints."""
        return kn.mass_and_forces(self.P, self.arms, _check(q, 'q'), _check(qd, 'qd'),
                                  _check(equilibrium, 'equilibrium', 6),
                                  _check(stiffness, 'stiffness', 6),
                                  _check(damping, 'damping', 6))[1]

    def accelerations(self, q, qd, equilibrium, stiffness, damping, mode: Mode):
        """Constrained qdd and named forces (kernels.NF_*) in a mode (eq. 9)."""
        m, anchors = mode.arrays()
        qdd, nf, _ = kn.accelerations(self.P, self.arms, _check(q, 'q'), _check(qd, 'qd'),
                                      np.asarray(equilibrium, float),
                                      np.asarray(stiffness, float),
                                      np.asarray(damping, float), m, anchors)
        return qdd, nf

    def points(self, q: np.ndarray) -> np.ndarray:
        """World positions (13, 2) of the kernels.PT_* points, m."""
        return kn.kinematics(self.arms, _check(q, 'q'), np.zeros(8))[0]

    def point_velocities(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """World velocities (13, 2) of the kernels.PT_* points, m/s."""
        _, jac, _ = kn.kinematics(self.arms, q, qd)
        return kn.point_velocities(jac, np.asarray(qd, float))

    def heights(self, q: np.ndarray) -> np.ndarray:
        """Signed normal distance of heel1, toe1, heel2, toe2 above the ground under each
        point (a step-down's lower level from its edge on), m."""
        pts = self.points(q)[kn.PT_HEEL1:kn.PT_TOE2 + 1]
        g = self.params.slope
        normal = pts[:, 0] * np.sin(g) + pts[:, 1] * np.cos(g)
        along = pts[:, 0] * np.cos(g) - pts[:, 1] * np.sin(g)
        return normal - self.ground_heights(along)

    def ground_heights(self, s: np.ndarray) -> np.ndarray:
        """Ground height along its normal (m) at coordinates s (m) along the ground line."""
        p = self.params
        return np.where(np.asarray(s, float) >= p.step_x, 0.0 - p.step_height, 0.0)

    def along_ground(self, point: np.ndarray) -> float:
        """Coordinate of a world point along the ground line, m."""
        g = self.params.slope
        return float(point[0] * np.cos(g) - point[1] * np.sin(g))

    def kinetic_energy(self, q: np.ndarray, qd: np.ndarray) -> float:
        """Kinetic energy, J."""
        return float(0.5 * qd @ self.mass_matrix(q) @ qd)

    def potential_energy(self, q: np.ndarray) -> float:
        """Gravitational potential energy (world y up), J."""
        m, _ = kn.body_masses(self.P)
        pts = self.points(q)
        return float(self.params.gravity * np.sum(m * pts[:6, 1]))

    def spring_energy(self, q, equilibrium, stiffness) -> float:
        """Energy stored in the joint springs (the rigid stance knee excluded), J."""
        phi, _ = kn.joint_angles(np.asarray(q, float), np.zeros(8))
        e = 0.5 * np.asarray(stiffness) * (phi - np.asarray(equilibrium)) ** 2
        e[1] = 0.0
        return float(np.sum(e))

    def impact(self, q, qd, mode: Mode) -> tuple[np.ndarray, np.ndarray]:
        """Post-impact velocity and named impulses (eq. 13) into a mode's constraint set."""
        m, anchors = mode.arrays()
        return kn.impact(self.P, self.arms, _check(q, 'q'), _check(qd, 'qd'), m, anchors)

    def residual(self, q: np.ndarray, mode: Mode) -> np.ndarray:
        """Constraint residual xi(q) of a mode (rad or m)."""
        m, anchors = mode.arrays()
        return kn.residual(self.P, self.arms, _check(q, 'q'), m, anchors)[0]

    def constraints_independent(self, q: np.ndarray, mode: Mode) -> bool:
        """Whether the mode's constraint rows are independent at q (smallest singular value
        of Phi above 1e-6 of the largest), so that q'' and the contact forces are unique."""
        sv = np.linalg.svd(self.constraint_jacobian(q, mode), compute_uv=False)
        return bool(sv[-1] > 1e-6 * sv[0])

    def constraint_jacobian(self, q: np.ndarray, mode: Mode) -> np.ndarray:
        """Phi = d xi / dq of a mode."""
        m, anchors = mode.arrays()
        return kn.residual(self.P, self.arms, _check(q, 'q'), m, anchors)[1]


def _model(params: WalkerParams) -> Model:
    cache = _model.__dict__.setdefault('cache', {})
    if params not in cache:
        cache[params] = Model(params)
    return cache[params]


def mass_matrix(params: WalkerParams, q: np.ndarray) -> np.ndarray:
    """M_q (eq. 6) at q."""
    return _model(params).mass_matrix(q)


def generalized_forces(params, q, qd, equilibrium, stiffness, damping) -> np.ndarray:
    """Unconstrained right-hand side F_q with gravity, springs, damping, convective terms."""
    return _model(params).generalized_forces(q, qd, equilibrium, stiffness, damping)


def constrained_accelerations(params, q, qd, equilibrium, stiffness, damping,
                              blocks: Sequence[Constraint]):
    """qdd and the multipliers of eq. 9, multipliers in the order of `blocks`' rows."""
    mode, order = mode_from_constraints(blocks)
    m, anchors = mode.arrays()
    model = _model(params)
    qdd, _, lam = kn.accelerations(model.P, model.arms, _check(q, 'q'), _check(qd, 'qd'),
                                   _check(equilibrium, 'equilibrium', 6),
                                   _check(stiffness, 'stiffness', 6),
                                   _check(damping, 'damping', 6), m, anchors)
    return qdd, lam[order]
