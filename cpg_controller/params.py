"""Frozen, validated CPG parameters (unit, bounds, origin per field) and their YAML loader.

Origins: SI = stand-in gait (/work/shared/reference/stand-in-gait.md, the known-good level
gait this configuration reproduces); SP = starting point (cpg-starting-point.md);
M11 = Matsuoka (2011) relations, see oscillators.py; T91 = Taga et al. (1991).
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any, Mapping

from cpg_controller.errors import CpgParamError
from cpg_walker.common.yaml_config import ConfigFileError, read_yaml

SI, SP = 'stand-in gait', 'starting point'


def _field(default: float, unit: str, low: float, high: float, origin: str) -> Any:
    return dataclasses.field(
        default=default, metadata={'unit': unit, 'low': low, 'high': high, 'origin': origin})


def validate_ranges(obj: Any) -> None:
    """Check every numeric field of a parameter dataclass against its bounds.

    Raises:
        CpgParamError: naming the field, the value, its unit and the allowed range.
    """
    for f in dataclasses.fields(obj):
        if 'low' not in f.metadata:
            continue
        value = getattr(obj, f.name)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise CpgParamError(f'{f.name} = {value!r} is not a number')
        low, high, unit = f.metadata['low'], f.metadata['high'], f.metadata['unit']
        if not math.isfinite(value) or not low <= value <= high:
            raise CpgParamError(
                f'{f.name} = {value!r} {unit} is outside the allowed range [{low}, {high}]')


def _check_order(obj: Any, low_name: str, high_name: str) -> None:
    low, high = getattr(obj, low_name), getattr(obj, high_name)
    if not low < high:
        raise CpgParamError(f'{low_name} = {low!r} must be below {high_name} = {high!r}')


@dataclasses.dataclass(frozen=True)
class HipParams:
    """Hip equilibrium units (the rhythm generator) and hip stiffness."""

    tau_rise: float = _field(0.14935, 's', 0.005, 2.0, 'tau_a / 3; period 2 T_s of SI (M11)')
    tau_adapt: float = _field(0.44805, 's', 0.01, 10.0, '3 tau_r: near-sinusoidal (M11)')
    adaptation: float = _field(2.5, '-', 0.0, 10.0, 'beta, SP and T91')
    mutual_inhibition: float = _field(1.4, '-', 0.0, 10.0, 'w_fe > 1 + tau_r/tau_a (M11)')
    left_right_inhibition: float = _field(0.1, '-', 0.0, 5.0, 'w_lr: anti-phase, near-sine')
    tonic_weight: float = _field(1.0, '-', 0.01, 10.0, 'c_hip, SP')
    output_gain: float = _field(0.8945, 'rad', 0.0, 5.0, 'A_h = 0.2156 rad at u_e = 0.5 (SI)')
    offset: float = _field(0.0, 'rad', -0.6, 0.6, 'symmetric gait')
    rate_to_equilibrium: float = _field(0.0203612, 's', 0.0, 0.5, 'g_d, SI')
    rate_to_neuron: float = _field(0.0, 's/rad', 0.0, 5.0, 'derivative feedback on neurons')
    stiffness: float = _field(195.83, 'N m/rad', 0.0, 1000.0, 'SI')
    reset_strength: float = _field(1.0, '-', 0.0, 1.0, 'Taga-style phase reset, 1 = full')
    reset_phase: float = _field(0.242882, 'rad', -math.pi, math.pi, 'psi, SI')
    swing_flexion: float = _field(
        0.0, 'rad', 0.0, 1.0,
        'flexion added to the non-stance hip from heel strike to its knee gate; 0 = off')
    washout_gain: float = _field(3.0, 's/rad', 0.0, 10.0, 'closed loop: 2 flips, 4.5 falls')
    washout_reference_rate: float = _field(1.0, '-', 0.001, 1.0,
                                           'a: 1 = previous step, < 1 = running mean')
    equilibrium_min: float = _field(-0.6, 'rad', -1.5, 1.5, 'SP')
    equilibrium_max: float = _field(0.6, 'rad', -1.5, 1.5, 'SP')
    stiffness_min: float = _field(20.0, 'N m/rad', 0.0, 1000.0, 'SP: ~50 needed to walk')
    stiffness_max: float = _field(500.0, 'N m/rad', 0.0, 2000.0, 'SP range x 2')

    def __post_init__(self) -> None:
        validate_ranges(self)
        _check_order(self, 'equilibrium_min', 'equilibrium_max')
        _check_order(self, 'stiffness_min', 'stiffness_max')
        total = self.mutual_inhibition + self.left_right_inhibition
        if not 1.0 + self.tau_rise / self.tau_adapt < total < 1.0 + self.adaptation:
            raise CpgParamError(
                f'mutual_inhibition + left_right_inhibition = {total!r} must lie in '
                f'(1 + tau_rise/tau_adapt, 1 + adaptation) = '
                f'({1.0 + self.tau_rise / self.tau_adapt:.4g}, {1.0 + self.adaptation:.4g}) '
                'for the hips to oscillate (Matsuoka 2011)')


@dataclasses.dataclass(frozen=True)
class KneeParams:
    """Knee equilibrium units (a fast follower by default) and knee stiffness."""

    tau_rise: float = _field(0.005, 's', 0.002, 2.0, 'fast: SI switches at once')
    tau_adapt: float = _field(0.2, 's', 0.005, 10.0, '10 tau_r')
    adaptation: float = _field(0.0, '-', 0.0, 10.0, 'beta 0: a follower, no overshoot')
    mutual_inhibition: float = _field(0.5, '-', 0.0, 10.0, 'gain 1 / (1 + b - w) = 2')
    tonic_weight: float = _field(1.0, '-', 0.0, 10.0, 'c_knee, SP')
    hip_coupling: float = _field(0.0, '-', -5.0, 5.0, 'hip -> knee (f->f, e->e), SP 1.0')
    output_gain: float = _field(1.5, 'rad', 0.0, 5.0, 'g_knee, SP')
    offset: float = _field(0.0, 'rad', -0.5, 1.2, 'SI: extended = 0')
    flexion_drive: float = _field(0.4809, '-', 0.0, 10.0, 'K_f = 0.7214 rad at u_e 0.5, SI')
    extension_drive: float = _field(0.4809, '-', 0.0, 10.0, 'equilibrium 0 after the gate')
    extension_delay: float = _field(0.1410496, 's', 0.0, 2.0, 't_ke, SI')
    extension_inter_leg_angle: float = _field(0.3921589, 'rad', -1.0, 1.5, 'alpha_ke, SI')
    extension_rate_to_equilibrium: float = _field(
        0.0, 's', 0.0, 0.5, 'extension damping k g (N m s/rad); 0: SI (speed_envelope.md)')
    clearance_gain: float = _field(0.0, '1/m', 0.0, 100.0, 'SP: 10; SI walks without')
    clearance_reference: float = _field(0.03, 'm', 0.0, 0.3, 'SP')
    stiffness: float = _field(21.461, 'N m/rad', 0.0, 500.0, 'SI')
    equilibrium_min: float = _field(0.0, 'rad', -0.5, 1.5, 'no hyperextension')
    equilibrium_max: float = _field(1.2, 'rad', 0.0, 2.5, 'SP')
    stiffness_min: float = _field(2.0, 'N m/rad', 0.0, 500.0, 'SP')
    stiffness_max: float = _field(60.0, 'N m/rad', 0.0, 1000.0, 'SP range x 2')

    def __post_init__(self) -> None:
        validate_ranges(self)
        _check_order(self, 'equilibrium_min', 'equilibrium_max')
        _check_order(self, 'stiffness_min', 'stiffness_max')


@dataclasses.dataclass(frozen=True)
class AnkleParams:
    """Ankle equilibrium units, role programs, reflexes and ankle stiffness."""

    tau_rise: float = _field(0.0425, 's', 0.002, 2.0, 'SP: half the hip (DESIGN)')
    tau_adapt: float = _field(0.51, 's', 0.005, 10.0, 'SP: half the hip (DESIGN)')
    adaptation: float = _field(2.5, '-', 0.0, 10.0, 'SP')
    mutual_inhibition: float = _field(2.0, '-', 0.0, 10.0, 'SP')
    tonic_weight: float = _field(1.0, '-', 0.0, 10.0, 'SP')
    hip_coupling: float = _field(1.0, '-', -5.0, 5.0, 'hip -> ankle (f->f, e->e), SP')
    output_gain: float = _field(0.0, 'rad', 0.0, 2.0, 'SP 0.3; 0 reproduces SI')
    offset_stance: float = _field(0.0212156, 'rad', -0.5, 0.5, 'a_mid, SI')
    offset_trailing: float = _field(-0.0613977, 'rad', -0.5, 0.5, 'trailing push, SI')
    offset_swing: float = _field(0.0, 'rad', -0.5, 0.7, 'overridden by level_gain = 1')
    drive_gain_stance: float = _field(0.0, 'rad', -1.0, 1.0,
                                      'd offset_stance / d u_e; 0: SI (speed_envelope.md)')
    drive_gain_trailing: float = _field(0.0, 'rad', -1.0, 1.0,
                                        'd offset_trailing / d u_e; 0: SI')
    stiffness_stance: float = _field(244.585, 'N m/rad', 0.0, 2000.0, 'SI')
    stiffness_trailing: float = _field(143.2335, 'N m/rad', 0.0, 2000.0, 'SI')
    stiffness_swing: float = _field(23.3515, 'N m/rad', 0.0, 500.0, 'SI')
    level_gain: float = _field(1.0, '-', 0.0, 1.0, 'swing foot held level, SI')
    level_angle: float = _field(0.1550566, 'rad', -0.5, 0.7, 'delta_f toe-up, SI')
    clearance_gain: float = _field(0.0, '1/m', 0.0, 100.0, 'into the dorsiflexor')
    rate_to_equilibrium: float = _field(0.0, 's', 0.0, 0.5, 'ankle derivative feedback')
    rate_to_neuron: float = _field(0.05, 's/rad', 0.0, 5.0, 'SP (0 effect if gain 0)')
    touchdown_match_gain: float = _field(1.0, '-', 0.0, 1.0, 'SI: a_0 = ankle at strike')
    touchdown_match_tau: float = _field(0.034, 's', 0.001, 1.0, 'SI smoothstep, 0.1135 s')
    swing_match_gain: float = _field(0.0, '-', 0.0, 1.0,
                                     'swing ankle starts at its toe-off angle; 0 = off')
    swing_match_tau: float = _field(0.1, 's', 0.001, 1.0,
                                    'two cascaded lags from the toe-off angle to the program')
    push_off_offset: float = _field(0.0, 'rad', -1.0, 0.0,
                                    'stance plantarflexion burst; 0 = off (speed_envelope.md)')
    push_off_stiffness: float = _field(0.0, 'N m/rad', 0.0, 1000.0, 'added during the burst')
    push_off_height: float = _field(0.02, 'm', 0.0, 0.3, 'swing heel below this: burst on')
    push_off_knee_angle: float = _field(0.01, 'rad', 0.0, 0.5, 'swing knee this straight')
    heel_off_push_offset: float = _field(
        0.0, 'rad', -1.0, 0.0, 'burst from the stance heel lift off; 0 = off (reference.py)')
    heel_off_push_stiffness: float = _field(0.0, 'N m/rad', 0.0, 1000.0,
                                            'added to the stance ankle at full burst')
    heel_off_push_rise_tau: float = _field(0.0, 's', 0.0, 1.0,
                                           'first-order onset of that burst; 0 = a step')
    heel_off_height: float = _field(0.0, 'm', 0.0, 0.1,
                                    'stance heel off its contact and at least this high')
    dorsiflexion_stiffness: float = _field(0.0, 'N m/rad^2', 0.0, 5000.0, 'SP: 1000')
    dorsiflexion_rate_stiffness: float = _field(0.0, 'N m s/rad^2', 0.0, 500.0, 'SP: 50')
    equilibrium_min: float = _field(-0.3, 'rad', -1.0, 1.0, 'SP, SI clip')
    equilibrium_max: float = _field(0.7, 'rad', -1.0, 1.2, 'SP, SI clip')
    stiffness_min: float = _field(5.0, 'N m/rad', 0.0, 500.0, 'SP')
    stiffness_max: float = _field(800.0, 'N m/rad', 0.0, 2000.0, 'SP')

    def __post_init__(self) -> None:
        validate_ranges(self)
        _check_order(self, 'equilibrium_min', 'equilibrium_max')
        _check_order(self, 'stiffness_min', 'stiffness_max')


@dataclasses.dataclass(frozen=True)
class StiffnessUnitParams:
    """Stiffness (S) units: co-activation driven, coupled first-order units."""

    time_constant: float = _field(0.05, 's', 0.002, 5.0, 'tau_s, SP')
    coactivation_hip: float = _field(0.0, '-', 0.0, 10.0, 'sigma_hip')
    coactivation_knee: float = _field(0.0, '-', 0.0, 10.0, 'sigma_knee')
    coactivation_ankle: float = _field(0.0, '-', 0.0, 10.0, 'sigma_ankle')
    modulation_hip: float = _field(0.2, '-', 0.0, 5.0, 'rho, SP')
    modulation_knee: float = _field(0.2, '-', 0.0, 5.0, 'rho, SP')
    modulation_ankle: float = _field(0.2, '-', 0.0, 5.0, 'rho, SP')
    hip_left_right: float = _field(0.5, '-', 0.0, 0.95, 'SP; < 1 keeps the units stable')
    hip_to_knee: float = _field(1.0, '-', 0.0, 5.0, 'ipsilateral, SP')
    hip_to_ankle: float = _field(1.0, '-', 0.0, 5.0, 'ipsilateral, SP')

    def __post_init__(self) -> None:
        validate_ranges(self)


@dataclasses.dataclass(frozen=True)
class DriveParams:
    """Admissible descending inputs u_e, u_s and how u_s sets rhythm and stiffness."""

    u_e_nominal: float = _field(0.5, '-', 0.01, 5.0, 'SP')
    u_e_min: float = _field(0.2, '-', 0.01, 5.0, 'supervisor saturation, SP')
    u_e_max: float = _field(1.0, '-', 0.01, 5.0, 'supervisor saturation, SP')
    u_s_nominal: float = _field(1.0, '-', 0.05, 10.0, 'SP')
    u_s_min: float = _field(0.5, '-', 0.05, 10.0, 'supervisor saturation, SP')
    u_s_max: float = _field(2.5, '-', 0.05, 10.0, 'supervisor saturation, SP')
    rhythm_exponent: float = _field(0.5, '-', 0.0, 2.0, 'tau ~ u_s^-p: tracks sqrt(k)')
    stiffness_exponent: float = _field(1.0, '-', 0.0, 2.0, 'k ~ u_s^q, SP')

    def __post_init__(self) -> None:
        validate_ranges(self)
        _check_order(self, 'u_e_min', 'u_e_max')
        _check_order(self, 'u_s_min', 'u_s_max')
        for name in ('u_e', 'u_s'):
            low, nominal, high = (getattr(self, f'{name}_{k}') for k in ('min', 'nominal', 'max'))
            if not low <= nominal <= high:
                raise CpgParamError(
                    f'{name}_nominal = {nominal!r} is outside [{name}_min, {name}_max] = '
                    f'[{low}, {high}]')


@dataclasses.dataclass(frozen=True)
class TimingParams:
    """Control period and the admissible step."""

    control_period: float = _field(0.002, 's', 1e-4, 0.05, 'DESIGN: 2 ms')
    max_step: float = _field(0.02, 's', 1e-4, 0.2, 'longer steps are clamped')

    def __post_init__(self) -> None:
        validate_ranges(self)
        if self.max_step < self.control_period:
            raise CpgParamError(f'max_step = {self.max_step!r} s is below control_period = '
                                f'{self.control_period!r} s')


SECTIONS = {
    'hip': HipParams, 'knee': KneeParams, 'ankle': AnkleParams,
    'stiffness_units': StiffnessUnitParams, 'drive': DriveParams, 'timing': TimingParams,
}


@dataclasses.dataclass(frozen=True)
class CpgParams:
    """All CPG parameters, one frozen section per concept (see SECTIONS)."""

    hip: HipParams = dataclasses.field(default_factory=HipParams)
    knee: KneeParams = dataclasses.field(default_factory=KneeParams)
    ankle: AnkleParams = dataclasses.field(default_factory=AnkleParams)
    stiffness_units: StiffnessUnitParams = dataclasses.field(
        default_factory=StiffnessUnitParams)
    drive: DriveParams = dataclasses.field(default_factory=DriveParams)
    timing: TimingParams = dataclasses.field(default_factory=TimingParams)

    def __post_init__(self) -> None:
        for name, cls in SECTIONS.items():
            if not isinstance(getattr(self, name), cls):
                raise CpgParamError(f'{name} must be a {cls.__name__}')

    def with_values(self, **sections: Mapping[str, float]) -> 'CpgParams':
        """Return a copy with some fields replaced, e.g. with_values(hip={'stiffness': 150}).

        Raises:
            CpgParamError: unknown section or key, or a value out of range.
        """
        changes = {}
        for name, values in sections.items():
            if name not in SECTIONS:
                raise CpgParamError(f'unknown section {name!r}; allowed: {sorted(SECTIONS)}')
            changes[name] = _build(SECTIONS[name], {**dataclasses.asdict(getattr(self, name)),
                                                    **values}, name)
        return dataclasses.replace(self, **changes)


def _build(cls: type, data: Mapping[str, Any], where: str) -> Any:
    known = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - known)
    if unknown:
        raise CpgParamError(f'{where}: unknown key(s) {unknown}; allowed: {sorted(known)}')
    try:
        return cls(**dict(data))
    except CpgParamError as err:
        raise CpgParamError(f'{where}.{err}') from None


def load_cpg_params(path: str | Path) -> CpgParams:
    """Read and validate a CPG YAML file (top-level keys: the names in SECTIONS).

    Missing sections and keys take their defaults.

    Raises:
        CpgParamError: naming the file, the section.key, the value and the allowed range.
    """
    path = Path(path)
    try:
        data = read_yaml(path)
    except ConfigFileError as err:
        raise CpgParamError(f'cannot read CPG parameters: {err}') from None
    data = {} if data is None else data
    if not isinstance(data, dict):
        raise CpgParamError(f'{path}: the top level must be a mapping of sections')
    unknown = sorted(set(data) - set(SECTIONS))
    if unknown:
        raise CpgParamError(f'{path}: unknown section(s) {unknown}; allowed: {sorted(SECTIONS)}')
    sections = {}
    for name, cls in SECTIONS.items():
        section = data.get(name) or {}
        if not isinstance(section, dict):
            raise CpgParamError(f'{path}: section {name!r} must be a mapping')
        try:
            sections[name] = _build(cls, section, name)
        except CpgParamError as err:
            raise CpgParamError(f'{path}: {err}') from None
    return CpgParams(**sections)


def cpg_yaml(params: CpgParams, comment: str = '') -> str:
    """A CPG YAML file of params (every section and key, each with its unit, allowed range
    and the built-in default's origin as a comment, or the built-in value where params
    differs) that load_cpg_params reads back as params; comment lines first.
    """
    lines = [f'# {line}'.rstrip() for line in comment.splitlines()]
    defaults = CpgParams()
    for name in SECTIONS:
        lines.append(f'{name}:')
        section, default = getattr(params, name), getattr(defaults, name)
        for f in dataclasses.fields(section):
            m, value, built_in = f.metadata, getattr(section, f.name), getattr(default, f.name)
            origin = m['origin'] if value == built_in else f'built-in {built_in!r}'
            entry = f'{f.name}: {value!r}'
            lines.append(f"  {entry:<38}  # {m['unit']}, [{m['low']}, {m['high']}], {origin}")
    return '\n'.join(lines) + '\n'
