"""Conversions between the supervisor's values and its ROS messages (the README's topic table)."""

import math

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from sensor_msgs.msg import JointState

from cpg_walker.common.names import CONTACT_NAMES
from gait_supervisor.errors import MeasurementError

DRIVE_NAMES = ('u_e', 'u_s')
STEP_METRICS_NAMES = (
    'step_index', 'foot', 'step_length', 'step_period', 'step_frequency', 'speed', 'froude',
    'double_support_fraction', 'u_e', 'u_s', 'stance_fraction', 'swing_fraction')
EVENT_KINDS = ('heel_strike', 'fall', 'reset')   # the kinds the supervisor acts on


def to_seconds(stamp):
    """builtin_interfaces/Time to float seconds."""
    return stamp.sec + stamp.nanosec * 1e-9


def to_stamp(seconds):
    """Float seconds (>= 0) to builtin_interfaces/Time, rounded to the nanosecond."""
    total = int(round(seconds * 1e9))
    return Time(sec=total // 1_000_000_000, nanosec=total % 1_000_000_000)


def gait_events(message):
    """Events of a gait_events DiagnosticArray that the supervisor acts on.

    The event time is the status's 'time' value when present (events batched in one array
    share the header), else the header stamp.

    Returns:
        A list of (kind, hardware_id, time s), in message order.
    """
    events = []
    header_time = to_seconds(message.header.stamp)
    for status in message.status:
        if status.name not in EVENT_KINDS:
            continue
        values = {item.key: item.value for item in status.values}
        try:
            time = float(values['time'])
        except (KeyError, ValueError):
            time = header_time
        if not math.isfinite(time):
            raise MeasurementError(f'{status.name} event time {values["time"]!r} is not finite')
        events.append((status.name, status.hardware_id, time))
    return events


def foot_contacts(message):
    """(time s, left foot on the ground, right foot on the ground) from foot_contacts.

    Raises:
        MeasurementError: A contact name is missing, the arrays differ in length or a flag
            is not finite.
    """
    return contact_sample(to_seconds(message.header.stamp), message.name, message.position)


def contact_sample(seconds, names, flags):
    """foot_contacts from its values: time s, names and position (the contact flags)."""
    if len(flags) != len(names):
        raise MeasurementError(f'foot_contacts has {len(names)} names but '
                               f'{len(flags)} positions')
    by_name = dict(zip(names, flags))
    missing = [name for name in CONTACT_NAMES if name not in by_name]
    if missing:
        raise MeasurementError(f'foot_contacts lacks {missing}')
    if not all(math.isfinite(by_name[name]) for name in CONTACT_NAMES):
        raise MeasurementError('foot_contacts holds a non-finite contact flag')
    down = {name: by_name[name] > 0.5 for name in CONTACT_NAMES}
    return (seconds, down['left_heel'] or down['left_toe'],
            down['right_heel'] or down['right_toe'])


def hip_sample(message):
    """(time s, hip forward position m) from an odom Odometry message."""
    return to_seconds(message.header.stamp), message.pose.pose.position.x


def ns_to_seconds(ns):
    """Integer nanoseconds of a stamp to float seconds, as to_seconds computes them."""
    sec, nanosec = divmod(ns, 1_000_000_000)
    return sec + nanosec * 1e-9


def drive_message(drive, seconds):
    """cpg/drive JointState: names u_e, u_s in ``position``, stamped at ``seconds``."""
    message = JointState(name=list(DRIVE_NAMES), position=[drive.u_e, drive.u_s])
    message.header.stamp = to_stamp(seconds)
    return message


def step_metrics_message(step, drive):
    """gait/step_metrics JointState for a step and the drive in effect during it.

    A value that could not be measured for this step (NaN in StepMetrics, e.g. the stance
    fraction of the first step) is left out, name and value, so no NaN reaches the topic.
    """
    values = (step.index, int(step.foot), step.step_length, step.step_period,
              step.step_frequency, step.speed, step.froude, step.double_support_fraction,
              drive.u_e, drive.u_s, step.stance_fraction, step.swing_fraction)
    pairs = [(name, float(v)) for name, v in zip(STEP_METRICS_NAMES, values)
             if math.isfinite(float(v))]
    message = JointState(name=[name for name, _ in pairs],
                         position=[value for _, value in pairs])
    message.header.stamp = to_stamp(step.t_end)
    return message


def status_message(name, level, text, values):
    """A DiagnosticStatus with the given level (DiagnosticStatus.OK/WARN/ERROR)."""
    return DiagnosticStatus(
        level=level, name=name, hardware_id=name, message=text,
        values=[KeyValue(key=key, value=_text(value)) for key, value in values.items()])


def _text(value):
    return f'{value:.6g}' if isinstance(value, float) else str(value)
