"""Independent Lagrangian model of the seven-link walker, used by the tests as an oracle."""

import dataclasses
import functools
import time

import numpy as np
import sympy as sp

__all__ = [
    'BLOCK_KINDS',
    'COORDINATES',
    'IndependentModel',
    'JOINTS',
    'ModelValues',
    'get_model',
]

COORDINATES = ('x_h', 'y_h', 'theta_1', 'theta_2', 'theta_b', 'theta_2s', 'theta_1f', 'theta_2f')
JOINTS = ('hip_1', 'knee_1', 'ankle_1', 'hip_2', 'knee_2', 'ankle_2')
BLOCK_KINDS = ('body', 'knee', 'heel', 'toe', 'flat')

_PARAMETER_NAMES = (
    'm_body', 'l_body', 'c_body', 'm_thigh', 'l_thigh', 'm_shank', 'l_shank',
    'm_foot', 'foot_heel', 'foot_toe', 'gravity',
)


@dataclasses.dataclass(frozen=True)
class ModelValues:
    """Numbers of the model (SI), defaults as in DESIGN.md section 2.

    Attributes:
        m_body: upper-body mass, kg.
        l_body: upper-body length, m (inertia m l^2 / 12).
        c_body: hip to upper-body CoM, m.
        m_thigh: thigh mass, kg.
        l_thigh: thigh length, m.
        m_shank: shank mass, kg.
        l_shank: shank length, m.
        m_foot: foot mass, kg.
        foot_heel: ankle to heel along the sole, m.
        foot_toe: ankle to toe along the sole, m.
        gravity: gravitational acceleration along -y, m/s^2.
        slope: ground slope, rad (ground line through the origin at angle -slope).
    """

    m_body: float = 40.7
    l_body: float = 0.5
    c_body: float = 0.25
    m_thigh: float = 6.0
    l_thigh: float = 0.4
    m_shank: float = 2.8
    l_shank: float = 0.4
    m_foot: float = 0.87
    foot_heel: float = 0.05
    foot_toe: float = 0.15
    gravity: float = 9.81
    slope: float = 0.0

    def __post_init__(self):
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if not np.isfinite(value):
                raise ValueError(f'ModelValues.{field.name} must be finite, got {value!r}')
            if field.name != 'slope' and value <= 0.0:
                raise ValueError(f'ModelValues.{field.name} must be > 0, got {value!r}')

    @classmethod
    def from_params(cls, params):
        """Copy the like-named fields of any parameter object (e.g. WalkerParams)."""
        names = _PARAMETER_NAMES + ('slope',)
        return cls(**{name: float(getattr(params, name)) for name in names})

    def vector(self):
        """Return the mass/geometry parameters in the order of the lambdified functions."""
        return np.array([getattr(self, name) for name in _PARAMETER_NAMES])


def _rot(angle):
    """Unit vector at `angle` from the downward vertical, CCW positive."""
    return sp.Matrix([sp.sin(angle), -sp.cos(angle)])


def _along(angle):
    """Unit vector at `angle` from the horizontal, CCW positive."""
    return sp.Matrix([sp.cos(angle), sp.sin(angle)])


class _Symbols:
    """Symbols of coordinates, rates, parameters and joint commands."""

    def __init__(self):
        self.q = sp.Matrix(sp.symbols('x_h y_h th1 th2 thb th2s th1f th2f', real=True))
        self.qd = sp.Matrix(sp.symbols('xd_h yd_h thd1 thd2 thdb thd2s thd1f thd2f', real=True))
        self.p = sp.symbols('m_b l_b c_b m_t l_t m_s l_s m_f d_h d_t g', positive=True)
        self.e = sp.Matrix(sp.symbols('e0:6', real=True))
        self.k = sp.Matrix(sp.symbols('k0:6', real=True))
        self.c = sp.Matrix(sp.symbols('c0:6', real=True))
        self.gamma, self.s0 = sp.symbols('gamma s0', real=True)


def _points(s):
    """Hip, knee, ankle, heel and toe positions and the bodies (mass, inertia, CoM, angle)."""
    x, y, th1, th2, thb, th2s, th1f, th2f = s.q
    m_b, l_b, c_b, m_t, l_t, m_s, l_s, m_f, d_h, d_t, _ = s.p
    hip = sp.Matrix([x, y])
    knee2 = hip + l_t * _rot(th2)
    ankle = {1: hip + (l_t + l_s) * _rot(th1), 2: knee2 + l_s * _rot(th2s)}
    foot_angle = {1: th1f, 2: th2f}
    heel = {i: ankle[i] - d_h * _along(foot_angle[i]) for i in (1, 2)}
    toe = {i: ankle[i] + d_t * _along(foot_angle[i]) for i in (1, 2)}
    m_l = m_t + m_s
    c_l = (m_t * l_t / 2 + m_s * (l_t + l_s / 2)) / m_l
    i_l = (m_t * l_t**2 / 12 + m_t * (l_t / 2 - c_l)**2
           + m_s * l_s**2 / 12 + m_s * (l_t + l_s / 2 - c_l)**2)
    i_f = m_f * (d_h + d_t)**2 / 12
    bodies = [
        (m_l, i_l, hip + c_l * _rot(th1), th1),
        (m_t, m_t * l_t**2 / 12, hip + l_t / 2 * _rot(th2), th2),
        (m_b, m_b * l_b**2 / 12, hip + c_b * sp.Matrix([-sp.sin(thb), sp.cos(thb)]), thb),
        (m_s, m_s * l_s**2 / 12, knee2 + l_s / 2 * _rot(th2s), th2s),
    ]
    for i in (1, 2):
        centre = ankle[i] + (d_t - d_h) / 2 * _along(foot_angle[i])
        bodies.append((m_f, i_f, centre, foot_angle[i]))
    return {'heel': heel, 'toe': toe, 'bodies': bodies}


def _joint_angles(s):
    """Clinical joint angles phi in the order of JOINTS (knee 1 is locked: identically 0)."""
    _, _, th1, th2, thb, th2s, th1f, th2f = s.q
    return sp.Matrix([th1 - thb, 0, th1f - th1, th2 - thb, th2 - th2s, th2f - th2s])


def _time_derivative(expr, s):
    """d/dt of an expression of q along qd."""
    return (sp.Matrix([expr]).jacobian(s.q) * s.qd)[0]


def _energies(s, geometry):
    """Kinetic, gravitational and spring energy (J) as sympy expressions."""
    g = s.p[-1]
    kinetic = 0
    potential = 0
    for mass, inertia, centre, angle in geometry['bodies']:
        velocity = centre.jacobian(s.q) * s.qd
        rate = _time_derivative(angle, s)
        kinetic += mass * (velocity.dot(velocity)) / 2 + inertia * rate**2 / 2
        potential += mass * g * centre[1]
    phi = _joint_angles(s)
    # The stance knee is rigid: its spring stores nothing, whatever its command.
    spring = sum(s.k[j] * (phi[j] - s.e[j])**2 / 2 for j in range(6) if JOINTS[j] != 'knee_1')
    return kinetic, potential, spring


def _equations_of_motion(s, kinetic, potential, spring):
    """Mass matrix, generalized force and damping power from Lagrange's equations.

    With L = T - V: M = d2T/dqd2 and
    F = -(d/dq (dT/dqd)) qd + dT/dq - dV/dq - dV_spring/dq + Q_damping, so M qdd = F.
    """
    dt_dqd = sp.Matrix([kinetic]).jacobian(s.qd).T
    mass = dt_dqd.jacobian(s.qd)
    convective = dt_dqd.jacobian(s.q) * s.qd - sp.Matrix([kinetic]).jacobian(s.q).T
    conservative = sp.Matrix([potential + spring]).jacobian(s.q).T
    phi = _joint_angles(s)
    phi_rate = phi.jacobian(s.q) * s.qd
    damping = phi.jacobian(s.q).T * sp.Matrix([-s.c[j] * phi_rate[j] for j in range(6)])
    force = -convective - conservative + damping
    damping_power = -sum(s.c[j] * phi_rate[j]**2 for j in range(6))
    return mass, force, damping_power


def _block_expressions(s, geometry):
    """xi(q) of every constraint block, keyed by (kind, foot)."""
    _, _, th1, th2, thb, th2s, _, _ = s.q
    tangent = sp.Matrix([sp.cos(s.gamma), -sp.sin(s.gamma)])
    normal = sp.Matrix([sp.sin(s.gamma), sp.cos(s.gamma)])
    blocks = {
        ('body', 0): sp.Matrix([thb - (th1 + th2) / 2]),
        ('knee', 0): sp.Matrix([th2 - th2s]),
    }
    for i in (1, 2):
        heel, toe = geometry['heel'][i], geometry['toe'][i]
        blocks[('heel', i)] = sp.Matrix([tangent.dot(heel) - s.s0, normal.dot(heel)])
        blocks[('toe', i)] = sp.Matrix([tangent.dot(toe) - s.s0, normal.dot(toe)])
        blocks[('flat', i)] = sp.Matrix(
            [tangent.dot(heel) - s.s0, normal.dot(heel), normal.dot(toe)])
    return blocks


def _lambdify(s, args, expr):
    return sp.lambdify(args, expr, modules='numpy', cse=True)


class IndependentModel:
    """Numeric functions lambdified once from the symbolic model.

    All arrays are float, SI: q (8,) in m and rad, qd (8,) in m/s and rad/s, joint arrays (6,)
    in JOINTS order (equilibrium rad, stiffness N m/rad, damping N m s/rad).
    """

    def __init__(self):
        start = time.perf_counter()
        s = _Symbols()
        geometry = _points(s)
        kinetic, potential, spring = _energies(s, geometry)
        mass, force, damping_power = _equations_of_motion(s, kinetic, potential, spring)
        self.derivation_seconds = time.perf_counter() - start
        qp = (s.q, s.p)
        full = (s.q, s.qd, s.p, s.e, s.k, s.c)
        self._mass = _lambdify(s, qp, mass)
        self._force = _lambdify(s, full, force)
        self._energy = _lambdify(s, full, [kinetic, potential, spring])
        grad_q = sp.Matrix([kinetic + potential + spring]).jacobian(s.q)
        self._energy_gradient_q = _lambdify(s, full, grad_q)
        self._damping_power = _lambdify(s, full, damping_power)
        self._points = _lambdify(s, qp, [geometry['heel'][1], geometry['toe'][1],
                                         geometry['heel'][2], geometry['toe'][2]])
        self._blocks = {}
        for key, xi in _block_expressions(s, geometry).items():
            jac = xi.jacobian(s.q)
            bias = (jac * s.qd).jacobian(s.q) * s.qd
            args = (s.q, s.qd, s.p, s.gamma, s.s0)
            self._blocks[key] = (_lambdify(s, args, xi), _lambdify(s, args, jac),
                                 _lambdify(s, args, bias))
        self.build_seconds = time.perf_counter() - start

    def mass_matrix(self, values, q):
        """M(q), (8, 8), kg and kg m and kg m^2."""
        return np.array(self._mass(_vec(q, 8), values.vector()), dtype=float)

    def generalized_forces(self, values, q, qd, equilibrium, stiffness, damping):
        """F(q, qd) with M qdd = F for the unconstrained system, (8,), N and N m."""
        args = _full_args(values, q, qd, equilibrium, stiffness, damping)
        return np.array(self._force(*args), dtype=float).reshape(8)

    def energies(self, values, q, qd, equilibrium, stiffness):
        """(kinetic, gravitational, spring) energy, J."""
        args = _full_args(values, q, qd, equilibrium, stiffness, np.zeros(6))
        return tuple(float(x) for x in self._energy(*args))

    def power_balance(self, values, q, qd, equilibrium, stiffness, damping, qdd):
        """(dE/dt along (qd, qdd), damping power), W; E = kinetic + gravity + spring."""
        args = _full_args(values, q, qd, equilibrium, stiffness, damping)
        grad_q = np.array(self._energy_gradient_q(*args), dtype=float).reshape(8)
        momentum = self.mass_matrix(values, q) @ args[1]
        return float(grad_q @ args[1] + momentum @ qdd), float(self._damping_power(*args))

    def contact_points(self, values, q):
        """Heel 1, toe 1, heel 2, toe 2 positions in world, (4, 2), m."""
        pts = self._points(_vec(q, 8), values.vector())
        return np.array([np.asarray(p, dtype=float).reshape(2) for p in pts])

    def constraint(self, values, q, qd, block):
        """(xi, Phi, Phi_dot qd) of one block, shapes (r,), (r, 8), (r,).

        Args:
            values: ModelValues (its slope sets the ground line).
            q: coordinates (8,).
            qd: rates (8,).
            block: ('body',), ('knee',) or (kind, foot, s0) with kind 'heel', 'toe' or 'flat',
                foot 1 or 2 and s0 the anchor's coordinate along the ground, m.
        """
        key, s0 = _block_key(block)
        args = (_vec(q, 8), _vec(qd, 8), values.vector(), float(values.slope), s0)
        xi, jac, bias = (np.array(f(*args), dtype=float) for f in self._blocks[key])
        rows = jac.shape[0]
        return xi.reshape(rows), jac.reshape(rows, 8), bias.reshape(rows)

    def stacked_constraints(self, values, q, qd, blocks):
        """(xi, Phi, Phi_dot qd) of a list of blocks, rows in the given order."""
        parts = [self.constraint(values, q, qd, block) for block in blocks]
        return tuple(np.concatenate([p[i] for p in parts]) for i in range(3))

    def constrained_accelerations(self, values, q, qd, equilibrium, stiffness, damping, blocks):
        """Solve [[M, -Phi^T], [Phi, 0]] [qdd; lam] = [F; -Phi_dot qd].

        Returns:
            (qdd (8,), multipliers (r,)), in rad/s^2, m/s^2 and N or N m; rows as in blocks.
        """
        mass = self.mass_matrix(values, q)
        force = self.generalized_forces(values, q, qd, equilibrium, stiffness, damping)
        _, jac, bias = self.stacked_constraints(values, q, qd, blocks)
        rows = jac.shape[0]
        kkt = np.block([[mass, -jac.T], [jac, np.zeros((rows, rows))]])
        solution = np.linalg.solve(kkt, np.concatenate([force, -bias]))
        return solution[:8], solution[8:]


def _vec(x, n):
    arr = np.asarray(x, dtype=float).reshape(-1)
    if arr.shape != (n,) or not np.all(np.isfinite(arr)):
        raise ValueError(f'expected {n} finite numbers, got {x!r}')
    return arr


def _full_args(values, q, qd, equilibrium, stiffness, damping):
    return (_vec(q, 8), _vec(qd, 8), values.vector(), _vec(equilibrium, 6),
            _vec(stiffness, 6), _vec(damping, 6))


def _block_key(block):
    kind = block[0]
    if kind in ('body', 'knee') and len(block) == 1:
        return (kind, 0), 0.0
    if kind in ('heel', 'toe', 'flat') and len(block) == 3 and block[1] in (1, 2):
        return (kind, int(block[1])), float(block[2])
    raise ValueError(f'unknown constraint block {block!r}')


@functools.lru_cache(maxsize=1)
def get_model():
    """The model, derived and lambdified once per interpreter."""
    return IndependentModel()
