"""Mechanical and simulation parameters of the seven-link walker, with units and bounds."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from cpg_walker.common.yaml_config import ConfigFileError, read_yaml
from walker_sim.errors import ParameterError


def _field(default: float, unit: str, low: float, high: float, origin: str,
           inf_ok: bool = False) -> Any:
    return dataclasses.field(
        default=default,
        metadata={'unit': unit, 'low': low, 'high': high, 'origin': origin, 'inf_ok': inf_ok})


# Largest |step_x| that is a position rather than "no step", m.
STEP_X_LIMIT = 1e4


@dataclasses.dataclass(frozen=True)
class WalkerParams:
    """Body segment parameters (SI).  Sticks with uniform mass, I = m L^2 / 12.

    Defaults: a 60 kg walker with 0.8 m legs (the paper), segment masses from Dempster/Winter
    fractions (DESIGN.md section 2).
    """

    m_body: float = _field(40.7, 'kg', 1.0, 200.0, 'Winter: head, arms and trunk of 60 kg')
    l_body: float = _field(0.50, 'm', 0.05, 1.5, 'upper-body stick length')
    c_body: float = _field(0.25, 'm', 0.0, 1.5, 'hip to upper-body CoM')
    m_thigh: float = _field(6.0, 'kg', 0.1, 50.0, 'Winter: 0.100 of body mass')
    l_thigh: float = _field(0.40, 'm', 0.05, 1.0, 'half the 0.8 m leg (paper)')
    m_shank: float = _field(2.8, 'kg', 0.1, 50.0, 'Winter: 0.0465 of body mass')
    l_shank: float = _field(0.40, 'm', 0.05, 1.0, 'half the 0.8 m leg (paper)')
    m_foot: float = _field(0.87, 'kg', 0.01, 10.0, 'Winter: 0.0145 of body mass')
    foot_heel: float = _field(0.05, 'm', 0.0, 0.3, 'ankle to heel along the sole')
    foot_toe: float = _field(0.15, 'm', 0.01, 0.4, 'ankle to toe along the sole')
    gravity: float = _field(9.81, 'm/s^2', 0.0, 30.0, 'standard gravity')
    slope: float = _field(0.0, 'rad', -0.2, 0.2, 'ground inclination, positive = downhill')
    step_x: float = _field(math.inf, 'm', -STEP_X_LIMIT, STEP_X_LIMIT,
                           'edge of a step-down along the ground line; +inf = no step',
                           inf_ok=True)
    step_height: float = _field(0.0, 'm', 0.0, 0.2, 'drop of the ground after the edge')
    friction_coefficient: float = _field(
        math.inf, '-', 0.0, 10.0,
        'Coulomb friction of heel and toe on the ground; +inf = the paper\'s sufficient '
        'friction (contacts never slip)', inf_ok=True)

    def __post_init__(self) -> None:
        validate_ranges(self, 'WalkerParams')
        if self.c_body > self.l_body:
            raise ParameterError(
                f'WalkerParams: c_body = {self.c_body} m lies beyond l_body = {self.l_body} m')

    @property
    def leg_length(self) -> float:
        """Hip to ankle, m."""
        return self.l_thigh + self.l_shank

    @property
    def total_mass(self) -> float:
        """Whole-body mass, kg."""
        return self.m_body + 2.0 * (self.m_thigh + self.m_shank + self.m_foot)

    @property
    def stance_leg_com(self) -> float:
        """Hip to CoM of the locked thigh + shank composite, m."""
        m_t, m_s, l_t = self.m_thigh, self.m_shank, self.l_thigh
        return (m_t * l_t / 2.0 + m_s * (l_t + self.l_shank / 2.0)) / (m_t + m_s)

    @property
    def stance_leg_inertia(self) -> float:
        """Moment of inertia of the locked thigh + shank about its CoM, kg m^2."""
        c = self.stance_leg_com
        m_t, m_s, l_t, l_s = self.m_thigh, self.m_shank, self.l_thigh, self.l_shank
        return (m_t * l_t ** 2 / 12.0 + m_t * (l_t / 2.0 - c) ** 2
                + m_s * l_s ** 2 / 12.0 + m_s * (l_t + l_s / 2.0 - c) ** 2)

    def as_array(self) -> np.ndarray:
        """Pack into the flat float64 array the compiled kernels read (see dynamics.P_*)."""
        return np.array([
            self.m_body, self.l_body, self.c_body, self.m_thigh, self.l_thigh, self.m_shank,
            self.l_shank, self.m_foot, self.foot_heel, self.foot_toe, self.gravity, self.slope,
            self.m_thigh + self.m_shank, self.stance_leg_com, self.stance_leg_inertia,
            self.step_x, self.step_height, self.friction_coefficient,
        ], dtype=np.float64)

    @property
    def has_friction_limit(self) -> bool:
        """Whether contacts can slip (a finite friction coefficient)."""
        return math.isfinite(self.friction_coefficient)

    @property
    def has_step(self) -> bool:
        """Whether the ground has a step-down (a finite edge and a height above 0)."""
        return math.isfinite(self.step_x) and self.step_height > 0.0

    def ground_height(self, s: float) -> float:
        """Ground height along its normal at coordinate s along the ground line, m.

        0 before the step's edge (s < step_x), -step_height from the edge on.
        """
        return 0.0 - self.step_height if s >= self.step_x else 0.0


KNEE_RELEASE_POLICIES = ('heel_strike', 'heel_off')


@dataclasses.dataclass(frozen=True)
class SimParams:
    """Integration, event and joint-damping settings of the simulator."""

    control_period: float = _field(0.002, 's', 1e-4, 0.05, 'zero-order hold of commands')
    substeps: int = _field(1, '-', 1, 100, 'RK4 steps per control period')
    event_time_tol: float = _field(1e-7, 's', 1e-12, 1e-6, 'root-finding tolerance')
    position_guard_offset: float = _field(1e-7, 'm', 0.0, 1e-5, 'contact guards fire here')
    force_guard_offset: float = _field(1e-6, 'N', 0.0, 1.0, 'unilateral force guards')
    slide_guard_offset: float = _field(1e-6, 'm/s', 0.0, 1e-3,
                                       'a slide ends when its speed reverses by this')
    penetration_limit: float = _field(1e-6, 'm', 1e-9, 1e-2, 'deeper is a reported fall')
    damping_hip: float = _field(0.5, 'N m s/rad', 0.0, 50.0, 'stand-in gait')
    damping_knee: float = _field(2.0525, 'N m s/rad', 0.0, 50.0, 'stand-in gait')
    damping_ankle_contact: float = _field(2.0, 'N m s/rad', 0.0, 50.0, 'stand-in gait')
    damping_ankle_air: float = _field(0.2, 'N m s/rad', 0.0, 50.0, 'stand-in gait')
    max_stiffness: float = _field(2000.0, 'N m/rad', 0.0, 1e5, 'command clamp')
    max_equilibrium: float = _field(1.5, 'rad', 0.1, 3.2, 'command clamp, |phi_eq|')
    fall_hip_height: float = _field(0.45, 'm', 0.0, 2.0, 'hip lower than this is a fall')
    fall_body_tilt: float = _field(1.0, 'rad', 0.1, 3.2, '|theta_b| above this is a fall')
    swing_clearance: float = _field(0.002, 'm', 0.0, 0.1, 'lift that starts a swing')
    bent_knee_landing: float = _field(2e-3, 'rad', 0.0, 0.5, 'knee flexion at heel strike')
    max_events_in_window: int = _field(40, '-', 5, 10000, 'chatter (Zeno) cap')
    chatter_window: float = _field(0.05, 's', 1e-3, 10.0, 'window of the chatter cap')
    knee_release: str = dataclasses.field(
        default='heel_strike', metadata={'choices': KNEE_RELEASE_POLICIES})

    def __post_init__(self) -> None:
        validate_ranges(self, 'SimParams')
        if self.knee_release not in KNEE_RELEASE_POLICIES:
            raise ParameterError(
                f"SimParams: knee_release = {self.knee_release!r} is not one of "
                f'{KNEE_RELEASE_POLICIES}')

    @property
    def dt(self) -> float:
        """RK4 step, s."""
        return self.control_period / self.substeps


def validate_ranges(obj: Any, where: str) -> None:
    """Check every numeric field of a parameter dataclass against its metadata bounds."""
    for f in dataclasses.fields(obj):
        if 'low' not in f.metadata:
            continue
        value = getattr(obj, f.name)
        want_int = isinstance(f.default, int) and not isinstance(f.default, bool)
        ok_type = isinstance(value, int) if want_int else isinstance(value, (int, float))
        if isinstance(value, bool) or not ok_type:
            kind = 'an integer' if want_int else 'a number'
            raise ParameterError(f'{where}: {f.name} = {value!r} is not {kind}')
        low, high = f.metadata['low'], f.metadata['high']
        if f.metadata.get('inf_ok') and value == math.inf:
            continue
        if not math.isfinite(value) or not low <= value <= high:
            extra = ' or .inf' if f.metadata.get('inf_ok') else ''
            raise ParameterError(
                f"{where}: {f.name} = {value!r} {f.metadata['unit']} is outside "
                f'[{low}, {high}]{extra}')


def _build(cls: type, data: Mapping[str, Any], where: str) -> Any:
    known = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ParameterError(f'{where}: unknown key(s) {unknown}; allowed: {sorted(known)}')
    values = dict(data)
    for f in dataclasses.fields(cls):
        # YAML null stands for +inf where a field allows it (step_x: no step).
        if f.metadata.get('inf_ok') and f.name in values and values[f.name] is None:
            values[f.name] = math.inf
    try:
        return cls(**values)
    except ParameterError as err:
        raise ParameterError(f'{where}: {err}') from None


def load_walker_config(path: str | Path) -> tuple[WalkerParams, SimParams]:
    """Read `walker:` and `simulation:` sections of a YAML file, validated.

    Raises:
        ParameterError: naming the file, the key, the value and the allowed range.
    """
    path = Path(path)
    try:
        data = read_yaml(path) or {}
    except ConfigFileError as err:
        raise ParameterError(f'cannot read parameters: {err}') from None
    if not isinstance(data, dict):
        raise ParameterError(f'{path}: top level must be a mapping')
    unknown = sorted(set(data) - {'walker', 'simulation'})
    if unknown:
        raise ParameterError(f'{path}: unknown section(s) {unknown}')
    sections = []
    for name, cls in (('walker', WalkerParams), ('simulation', SimParams)):
        section = data.get(name) or {}
        if not isinstance(section, dict):
            raise ParameterError(f'{path}: section {name!r} must be a mapping')
        sections.append(_build(cls, section, f'{path} [{name}]'))
    return sections[0], sections[1]
