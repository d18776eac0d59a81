"""Conversions between supervisor values and ROS messages, and their errors."""

import dataclasses
import math

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
import pytest
from sensor_msgs.msg import JointState

from cpg_walker.ros import supervisor_messages as messages
from gait_supervisor.control_law import Drive
from gait_supervisor.errors import MeasurementError
from gait_supervisor.steps import Foot, StepMetrics


def contacts(names, flags, seconds=2.5):
    message = JointState(name=names, position=flags)
    message.header.stamp = messages.to_stamp(seconds)
    return message


def test_stamps_round_trip_to_the_nanosecond():
    stamp = messages.to_stamp(12.345678901)
    assert (stamp.sec, stamp.nanosec) == (12, 345678901)
    assert messages.to_seconds(stamp) == pytest.approx(12.345678901, abs=1e-9)


def test_foot_contacts_count_a_heel_or_a_toe_as_on_the_ground():
    names = ['right_toe', 'left_heel', 'left_toe', 'right_heel']   # matched by name
    assert messages.foot_contacts(contacts(names, [1.0, 0.0, 0.0, 0.0])) == (2.5, False, True)
    assert messages.foot_contacts(contacts(names, [0.0, 0.0, 1.0, 0.0])) == (2.5, True, False)


@pytest.mark.parametrize('names, flags, text', [
    (['left_heel', 'left_toe', 'right_heel', 'right_toe'], [1.0, 0.0, 1.0], '4 names but 3'),
    (['left_heel', 'left_toe', 'right_heel'], [1.0, 0.0, 1.0], "lacks \\['right_toe'\\]"),
    (['left_heel', 'left_toe', 'right_heel', 'right_toe'], [1.0, math.nan, 1.0, 0.0],
     'non-finite'),
])
def test_malformed_foot_contacts_raise(names, flags, text):
    with pytest.raises(MeasurementError, match=text):
        messages.foot_contacts(contacts(names, flags))


def event(name, foot, time=None):
    values = [] if time is None else [KeyValue(key='time', value=time)]
    return DiagnosticStatus(name=name, hardware_id=foot, values=values)


def test_gait_events_keep_the_kinds_the_supervisor_uses_with_their_own_times():
    array = DiagnosticArray(status=[
        event('heel_strike', 'left', '3.25'), event('toe_off', 'right', '3.30'),
        event('fall', 'left'), event('heel_strike', 'right', 'soon')])
    array.header.stamp = messages.to_stamp(3.5)
    assert messages.gait_events(array) == [
        ('heel_strike', 'left', 3.25), ('fall', 'left', 3.5), ('heel_strike', 'right', 3.5)]


def test_a_gait_event_with_an_infinite_time_raises():
    array = DiagnosticArray(status=[event('heel_strike', 'left', 'inf')])
    with pytest.raises(MeasurementError, match='not finite'):
        messages.gait_events(array)


def test_drive_and_step_metrics_messages_follow_the_topic_table():
    drive = messages.drive_message(Drive(0.61, 1.2), 4.0)
    assert (list(drive.name), list(drive.position)) == (['u_e', 'u_s'], [0.61, 1.2])
    assert drive.header.stamp.sec == 4
    step = StepMetrics(index=3, foot=Foot.RIGHT, t_start=4.0, t_end=4.8, step_length=0.4,
                       step_period=0.8, step_frequency=1.25, speed=0.5, froude=0.178,
                       double_support_fraction=0.3, stance_fraction=0.65,
                       swing_fraction=0.35)
    message = messages.step_metrics_message(step, Drive(0.55, 0.9))
    values = dict(zip(message.name, message.position))
    assert values == {
        'step_index': 3.0, 'foot': 1.0, 'step_length': 0.4, 'step_period': 0.8,
        'step_frequency': 1.25, 'speed': 0.5, 'froude': 0.178,
        'double_support_fraction': 0.3, 'u_e': 0.55, 'u_s': 0.9, 'stance_fraction': 0.65,
        'swing_fraction': 0.35}
    assert messages.to_seconds(message.header.stamp) == pytest.approx(4.8)
    unmeasured = dataclasses.replace(step, stance_fraction=math.nan, swing_fraction=math.nan)
    message = messages.step_metrics_message(unmeasured, Drive(0.55, 0.9))
    assert 'stance_fraction' not in message.name and 'swing_fraction' not in message.name
    assert len(message.name) == len(message.position) == 10
