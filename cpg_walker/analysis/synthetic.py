"""Synthetic walking runs with known step length, period and contact timing, written as bags."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

from cpg_walker.analysis.kinematics import FOOT_POINT_NAMES, JOINT_NAMES

__all__ = ['SyntheticGait', 'write_synthetic_bag']


@dataclass(frozen=True)
class SyntheticGait:
    """A periodic gait whose per-step metrics are known exactly.

    Hip x is V t plus a term periodic in the step period, so the hip travels exactly
    step_length_m between heel strikes. Heel strikes alternate left, right, ... at
    t0_s + k step_period_s; each foot stays in contact from its heel strike for
    (1 + double_support_fraction) step periods, so each step has exactly that double-support
    fraction and each stride a stance fraction of (1 + double_support_fraction) / 2.

    Attributes:
        step_length_m: Hip travel per step (m).
        step_period_s: Time between heel strikes (s).
        n_steps: Heel strikes written.
        rate_hz: Sample rate of joint_states, odom, foot_contacts and clock (Hz).
        double_support_fraction: Fraction of each step with both feet down.
        t0_s: Sim time of the first heel strike (s); samples start 0.2 s before it.
        hip_amplitude_rad, knee_amplitude_rad, ankle_amplitude_rad: Joint angle amplitudes.
        desired_speed_m_s: Published once on gait/desired_speed at the start (m/s).
        topic_prefix: Namespace of every topic ('' for '/').
    """

    step_length_m: float = 0.5
    step_period_s: float = 0.8
    n_steps: int = 20
    rate_hz: float = 500.0
    double_support_fraction: float = 0.2
    t0_s: float = 1.0
    hip_amplitude_rad: float = 0.3
    knee_amplitude_rad: float = 0.5
    ankle_amplitude_rad: float = 0.15
    desired_speed_m_s: float = 0.6
    topic_prefix: str = ''

    @property
    def heel_strike_times(self) -> np.ndarray:
        """Heel strike times (s)."""
        return self.t0_s + self.step_period_s * np.arange(self.n_steps)

    def joint_angles(self, t: np.ndarray) -> np.ndarray:
        """Joint angles (rad), shape (len(t), 6), in JOINT_NAMES order."""
        out = np.empty((len(t), 6))
        stride = 2.0 * self.step_period_s
        for side, shift in ((0, 0.0), (1, self.step_period_s)):
            phase = 2.0 * np.pi * (t - self.t0_s - shift) / stride
            out[:, 3 * side] = self.hip_amplitude_rad * np.cos(phase)
            out[:, 3 * side + 1] = self.knee_amplitude_rad * 0.5 * (1.0 - np.cos(2.0 * phase))
            out[:, 3 * side + 2] = self.ankle_amplitude_rad * np.sin(phase)
        return out

    def hip_x(self, t: np.ndarray) -> np.ndarray:
        """Hip x (m): constant speed plus a wobble that repeats every step."""
        speed = self.step_length_m / self.step_period_s
        wobble = 0.01 * np.sin(2.0 * np.pi * (t - self.t0_s) / self.step_period_s)
        return speed * t + wobble

    def contacts(self, t: np.ndarray) -> np.ndarray:
        """Contact flags, shape (len(t), 4), FOOT_POINT_NAMES order (heel and toe together)."""
        out = np.zeros((len(t), 4))
        stance = (1.0 + self.double_support_fraction) * self.step_period_s
        # k = -1 is the right foot's strike one step before the first recorded one
        for k in range(-1, self.n_steps):
            strike = self.t0_s + k * self.step_period_s
            side = k % 2
            down = (t >= strike - 1e-9) & (t < strike + stance - 1e-9)
            out[down, 2 * side:2 * side + 2] = 1.0
        return out


def _header(types, stamp_ns: int, frame: str):
    time = types['builtin_interfaces/msg/Time'](
        sec=int(stamp_ns // 1_000_000_000), nanosec=int(stamp_ns % 1_000_000_000))
    return types['std_msgs/msg/Header'](stamp=time, frame_id=frame)


def _odometry(types, stamp_ns, x, y, pitch, vx):
    t = types
    pose = t['geometry_msgs/msg/Pose'](
        position=t['geometry_msgs/msg/Point'](x=x, y=y, z=0.0),
        orientation=t['geometry_msgs/msg/Quaternion'](
            x=0.0, y=0.0, z=float(np.sin(pitch / 2.0)), w=float(np.cos(pitch / 2.0))))
    twist = t['geometry_msgs/msg/Twist'](
        linear=t['geometry_msgs/msg/Vector3'](x=vx, y=0.0, z=0.0),
        angular=t['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.0))
    return t['nav_msgs/msg/Odometry'](
        header=_header(t, stamp_ns, 'world'), child_frame_id='hip',
        pose=t['geometry_msgs/msg/PoseWithCovariance'](pose=pose, covariance=np.zeros(36)),
        twist=t['geometry_msgs/msg/TwistWithCovariance'](twist=twist, covariance=np.zeros(36)))


def _event(types, stamp_ns: int, kind: str, foot: str, step: int):
    t = types
    values = [t['diagnostic_msgs/msg/KeyValue'](key='time', value=f'{stamp_ns * 1e-9:.9f}'),
              t['diagnostic_msgs/msg/KeyValue'](key='step', value=str(step))]
    status = t['diagnostic_msgs/msg/DiagnosticStatus'](
        level=0, name=kind, message=f'{kind} {foot}', hardware_id=foot, values=values)
    return t['diagnostic_msgs/msg/DiagnosticArray'](
        header=_header(t, stamp_ns, 'world'), status=[status])


def _events(gait: SyntheticGait) -> list[tuple[int, str, str, int]]:
    stance = (1.0 + gait.double_support_fraction) * gait.step_period_s
    events = []
    for k, strike in enumerate(gait.heel_strike_times):
        foot = ('left', 'right')[k % 2]
        events.append((round(strike * 1e9), 'heel_strike', foot, k))
        events.append((round((strike + stance) * 1e9), 'toe_off', foot, k))
    return sorted(events)


def write_synthetic_bag(
    path: Path | str,
    gait: SyntheticGait | tuple[SyntheticGait, ...] = SyntheticGait(),
    storage: str = 'mcap',
    with_contacts: bool = True,
    with_events: bool = True,
) -> int:
    """Write gait as a bag with the topics of the README's topic table the analysis reads.

    A tuple of gaits is written one after the other into the one bag, each walk starting
    with a `start` event at its first sample, as a walker restarted during a recording
    leaves it (sim time goes back at each new walk when their times overlap).

    Returns:
        The number of messages written.
    """
    store = get_typestore(Stores.ROS2_JAZZY)
    types = store.types
    plugin = StoragePlugin.MCAP if storage == 'mcap' else StoragePlugin.SQLITE3
    gaits = gait if isinstance(gait, tuple) else (gait,)
    names = {'js': list(JOINT_NAMES), 'fc': list(FOOT_POINT_NAMES)}
    count = 0
    prefix = gaits[0].topic_prefix
    with Writer(path, version=9, storage_plugin=plugin) as writer:
        def conn(topic, msgtype):
            return writer.add_connection(f'{prefix}/{topic}', msgtype, typestore=store)

        def put(connection, stamp, msg):
            nonlocal count
            writer.write(connection, int(stamp), store.serialize_cdr(msg, connection.msgtype))
            count += 1

        c_clock = conn('clock', 'rosgraph_msgs/msg/Clock')
        c_js = conn('joint_states', 'sensor_msgs/msg/JointState')
        c_odom = conn('odom', 'nav_msgs/msg/Odometry')
        c_fc = conn('foot_contacts', 'sensor_msgs/msg/JointState') if with_contacts else None
        c_ev = conn('gait_events', 'diagnostic_msgs/msg/DiagnosticArray') if with_events else None
        c_ds = conn('gait/desired_speed', 'std_msgs/msg/Float64')
        for walk in gaits:
            n = int(round((walk.n_steps * walk.step_period_s + 0.2) * walk.rate_hz))
            stamps = round((walk.t0_s - 0.2) * 1e9) + np.arange(n) * round(1e9 / walk.rate_hz)
            t = stamps * 1e-9
            joints, hip_x, contacts = walk.joint_angles(t), walk.hip_x(t), walk.contacts(t)
            put(c_ds, stamps[0], types['std_msgs/msg/Float64'](data=walk.desired_speed_m_s))
            events = _events(walk) if with_events else []
            if with_events and len(gaits) > 1:
                put(c_ev, stamps[0], _event(types, int(stamps[0]), 'start', 'left', 0))
            js_type, zeros6 = types['sensor_msgs/msg/JointState'], np.zeros(6)
            for i, stamp in enumerate(stamps):
                while events and events[0][0] <= stamp:
                    ev_stamp, kind, foot, step = events.pop(0)
                    put(c_ev, ev_stamp, _event(types, ev_stamp, kind, foot, step))
                clock = types['rosgraph_msgs/msg/Clock'](clock=_header(types, stamp, '').stamp)
                put(c_clock, stamp, clock)
                put(c_js, stamp, js_type(header=_header(types, stamp, ''), name=names['js'],
                                         position=joints[i], velocity=zeros6, effort=zeros6))
                speed = walk.step_length_m / walk.step_period_s
                put(c_odom, stamp, _odometry(types, stamp, float(hip_x[i]), 0.78, 0.05, speed))
                if c_fc is not None:
                    put(c_fc, stamp, js_type(header=_header(types, stamp, ''), name=names['fc'],
                                             position=contacts[i], velocity=np.zeros(4),
                                             effort=contacts[i] * 300.0))
    return count
