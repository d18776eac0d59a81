"""The neural signal controller on synthetic linear plants: convergence, saturation, washout."""

import dataclasses
import math

import pytest

from gait_supervisor.control_law import NeuralSignalController
from gait_supervisor.errors import ConfigError, TargetError
from gait_supervisor.feedforward import FeedForwardMap
from gait_supervisor.params import DriveRegion, FeedForwardTable, PdGains, SupervisorParams
from gait_supervisor.params import WashoutParams
from gait_supervisor.steps import Foot, StepMetrics
from gait_supervisor.targets import RegionClipper, Target


class LinearPlant:
    """V(n+1) = a V(n) + b u_e(n) + c and f(n+1) = a_f f(n) + b_f u_s(n) + c_f."""

    def __init__(self, a=0.5, b=0.6, c=0.1, a_f=0.4, b_f=0.3, c_f=0.42, speed=0.56,
                 frequency=1.06):
        self.a, self.b, self.c = a, b, c
        self.a_f, self.b_f, self.c_f = a_f, b_f, c_f
        self.speed, self.frequency = speed, frequency
        self.time, self.index = 0.0, 0

    def step(self, drive):
        """Walk one step under drive; return its StepMetrics."""
        self.speed = self.a * self.speed + self.b * drive.u_e + self.c
        self.frequency = self.a_f * self.frequency + self.b_f * drive.u_s + self.c_f
        period = 1.0 / self.frequency
        metrics = StepMetrics(
            index=self.index, foot=Foot(self.index % 2), t_start=self.time,
            t_end=self.time + period, step_length=self.speed * period, step_period=period,
            step_frequency=self.frequency, speed=self.speed, froude=math.nan,
            double_support_fraction=math.nan, stance_fraction=math.nan,
            swing_fraction=math.nan)
        self.time, self.index = metrics.t_end, self.index + 1
        return metrics


def run(controller, plant, steps):
    """Close the loop for ``steps`` steps; return the list of (StepMetrics, Drive)."""
    history = []
    for _ in range(steps):
        metrics = plant.step(controller.drive)
        history.append((metrics, controller.update(metrics)))
    return history


def test_pd_law_converges_to_the_desired_speed_and_step_frequency():
    controller = NeuralSignalController(SupervisorParams())
    controller.set_desired_speed(0.8)
    controller.set_desired_step_frequency(1.2)
    plant = LinearPlant()
    history = run(controller, plant, 80)
    last, drive = history[-1]
    assert last.speed == pytest.approx(0.8, abs=1e-4)
    assert last.step_frequency == pytest.approx(1.2, abs=1e-4)
    # The plant's fixed point: u_e = ((1 - a) V - c) / b, u_s = ((1 - a_f) f - c_f) / b_f.
    assert drive.u_e == pytest.approx((0.5 * 0.8 - 0.1) / 0.6, abs=1e-3)
    assert drive.u_s == pytest.approx((0.6 * 1.2 - 0.42) / 0.3, abs=1e-3)
    assert not drive.saturated_e and not drive.saturated_s


def test_pd_law_saturates_and_recovers_without_windup():
    controller = NeuralSignalController(SupervisorParams())
    plant = LinearPlant(b=0.2)
    controller.set_desired_speed(1.2)   # needs u_e = (0.6 - 0.1) / 0.2 = 2.5 > u_e_max 1.0
    history = run(controller, plant, 40)
    assert [drive.u_e for _, drive in history[-10:]] == [1.0] * 10
    assert history[-1][1].saturated_e
    assert plant.speed == pytest.approx((0.2 * 1.0 + 0.1) / 0.5, abs=1e-3)
    controller.set_desired_speed(0.45)  # needs u_e = 0.625
    recovery = run(controller, plant, 1)
    assert recovery[0][1].u_e < 1.0    # no wound-up correction holding it at the limit
    assert not recovery[0][1].saturated_e
    history = run(controller, plant, 60)
    assert history[-1][1].u_e == pytest.approx(0.625, abs=1e-3)


def test_a_drive_region_keeps_the_drive_inside_its_polygon_without_windup():
    # A triangle inside the default box: u_e + u_s <= 2.0 cuts its top-right corner off.
    region = DriveRegion(vertices=((0.2, 0.5), (1.0, 0.5), (1.0, 1.0), (0.2, 1.8)))
    controller = NeuralSignalController(SupervisorParams(drive_region=region))
    plant = LinearPlant(b=0.2)
    controller.set_desired_speed(1.2)       # wants u_e 2.5: beyond the box and the region
    controller.set_desired_step_frequency(1.3)
    history = run(controller, plant, 60)
    for _, drive in history:
        assert drive.u_e + drive.u_s <= 2.0 + 1e-9 and 0.2 <= drive.u_e <= 1.0
    last = history[-1][1]
    assert last.saturated_e and last.u_e + last.u_s == pytest.approx(2.0, abs=1e-9)
    controller.set_desired_speed(0.45)       # reachable again: leaves the boundary at once
    assert run(controller, plant, 1)[0][1].u_e < last.u_e


def test_drive_region_vertices_outside_the_box_are_config_errors():
    with pytest.raises(ConfigError, match='drive_region.vertices'):
        SupervisorParams(drive_region=DriveRegion(vertices=((0.2, 0.5), (1.5, 0.5),
                                                            (0.2, 1.0))))
    with pytest.raises(ConfigError, match='enclose no area'):
        DriveRegion(vertices=((0.3, 0.6), (0.4, 0.7), (0.5, 0.8)))


def test_first_update_without_a_previous_step_uses_no_derivative():
    gains = PdGains(speed_p=0.0, speed_d=5.0, frequency_p=0.0, frequency_d=5.0)
    controller = NeuralSignalController(SupervisorParams(gains=gains))
    drive = controller.update(LinearPlant().step(controller.drive))
    assert (drive.u_e, drive.u_s) == (0.5, 1.0)


def flip_plant_run(washout_enabled, steps=30):
    """Speed deviations with multiplier -1.08 (a flip instability), drive = feed-forward."""
    params = SupervisorParams(
        gains=PdGains(0.0, 0.0, 0.0, 0.0),
        washout=WashoutParams(enabled=washout_enabled, speed_gain=0.3))
    controller = NeuralSignalController(params)
    controller.set_desired_speed(0.6)
    plant = LinearPlant(a=-1.08, b=1.0, c=0.6 * 2.08 - 0.5, speed=0.62)
    return [metrics.speed - 0.6 for metrics, _ in run(controller, plant, steps)]


def test_washout_removes_a_flip_instability():
    without = flip_plant_run(False)
    with_washout = flip_plant_run(True)
    assert abs(without[-1]) > 5 * abs(without[0])
    assert without[-1] * without[-2] < 0           # left/right alternation growing
    assert abs(with_washout[-1]) < 1e-6


def test_washout_is_zero_on_a_periodic_gait():
    drives = []
    for enabled in (False, True):
        params = SupervisorParams(washout=WashoutParams(enabled=enabled, speed_gain=2.0,
                                                        frequency_gain=2.0))
        controller = NeuralSignalController(params)
        plant = LinearPlant(a=0.0, b=0.0, c=0.56, a_f=0.0, b_f=0.0, c_f=1.06)
        drives.append([drive for _, drive in run(controller, plant, 5)])
    assert drives[0] == drives[1]


def test_desired_values_outside_the_region_are_clipped_and_flagged():
    controller = NeuralSignalController(SupervisorParams())
    update = controller.set_desired_speed(2.0)
    assert update.clipped and controller.clipped
    assert update.requested.speed == 2.0
    assert (update.applied.speed, update.applied.step_frequency) == pytest.approx((1.3, 1.06))
    update = controller.set_desired_speed(1.0)
    assert not update.clipped
    assert (update.applied.speed, update.applied.step_frequency) == (1.0, 1.06)


def test_region_clipper_projects_onto_the_nearest_edge():
    clipper = RegionClipper([(0.3, 0.8), (1.3, 0.8), (1.3, 1.6), (0.3, 1.6)])
    assert clipper.contains(0.5, 1.0) and clipper.contains(0.3, 0.8)
    assert not clipper.contains(0.2, 1.0)
    clipped, flag = clipper.clip(Target(0.1, 1.2))
    assert flag and (clipped.speed, clipped.step_frequency) == pytest.approx((0.3, 1.2))
    clipped, flag = clipper.clip(Target(2.0, 2.0))
    assert flag and (clipped.speed, clipped.step_frequency) == pytest.approx((1.3, 1.6))


def test_region_clipper_keeps_a_reachable_speed_and_moves_the_frequency():
    # A slanted band: at 0.5 m/s the polygon spans 1.0-1.2 Hz.
    clipper = RegionClipper([(0.3, 0.8), (0.7, 1.2), (0.7, 1.4), (0.3, 1.0)])
    assert clipper.frequency_band(0.5) == pytest.approx((1.0, 1.2))
    assert clipper.frequency_band(0.8) is None
    clipped, flag = clipper.clip(Target(0.5, 0.6))   # nearest edge point would be slower
    assert flag and (clipped.speed, clipped.step_frequency) == pytest.approx((0.5, 1.0))
    clipped, flag = clipper.clip(Target(0.5, 2.0))
    assert flag and (clipped.speed, clipped.step_frequency) == pytest.approx((0.5, 1.2))
    clipped, flag = clipper.clip(Target(0.9, 1.3))   # beyond its speeds: nearest point
    assert flag and (clipped.speed, clipped.step_frequency) == pytest.approx((0.7, 1.3))


@pytest.mark.parametrize('value', [math.nan, math.inf, -0.1, 3.5, 'fast', True])
def test_invalid_desired_speed_is_rejected_and_the_target_kept(value):
    controller = NeuralSignalController(SupervisorParams())
    controller.set_desired_speed(0.8)
    with pytest.raises(TargetError, match='desired speed'):
        controller.set_desired_speed(value)
    assert controller.target.speed == 0.8


@pytest.mark.parametrize('value', [math.nan, -math.inf, 0.0, -1.0, 4.5])
def test_invalid_desired_step_frequency_is_rejected_and_the_target_kept(value):
    controller = NeuralSignalController(SupervisorParams())
    with pytest.raises(TargetError, match='desired step frequency'):
        controller.set_desired_step_frequency(value)
    assert controller.target.step_frequency == 1.06


def grid_table(**changes):
    table = FeedForwardTable(
        speeds=(0.4, 0.8, 1.2), step_frequencies=(1.0, 1.2),
        u_e=((0.4, 0.5), (0.6, 0.7), (0.8, 0.9)), u_s=((1.0, 1.4), (1.0, 1.4), (1.0, 1.4)))
    return dataclasses.replace(table, **changes)


def test_feed_forward_is_bilinear_inside_and_clamped_outside():
    ff = FeedForwardMap(grid_table())
    assert ff(0.6, 1.1) == pytest.approx((0.55, 1.2))
    assert ff(1.0, 1.05) == pytest.approx((0.725, 1.1))
    assert ff(2.0, 0.5) == pytest.approx((0.8, 1.0))


def test_scattered_feed_forward_skips_unmeasured_cells():
    ff = FeedForwardMap(grid_table(interpolation='scattered',
                                   u_e=((0.4, 0.5), (0.6, math.nan), (0.8, 0.9))))
    assert ff(0.4, 1.0)[0] == pytest.approx(0.4)
    assert ff(1.2, 1.2)[0] == pytest.approx(0.9)
    assert 0.5 < ff(0.8, 1.2)[0] < 0.9
    assert math.isfinite(ff(0.8, 1.2)[0])


def test_bilinear_table_with_a_hole_is_a_config_error():
    with pytest.raises(ConfigError, match=r'u_e\[1\]\[1\] = nan'):
        grid_table(u_e=((0.4, 0.5), (0.6, math.nan), (0.8, 0.9)))


def test_feed_forward_sets_the_drive_for_a_new_target_at_the_next_heel_strike():
    controller = NeuralSignalController(SupervisorParams(feed_forward=grid_table()))
    assert controller.drive.u_e == pytest.approx(0.51, abs=1e-9)   # at (0.56 m/s, 1.06 Hz)
    controller.set_desired_speed(1.2)
    controller.set_desired_step_frequency(1.2)
    assert controller.drive.u_e == pytest.approx(0.51)   # unchanged until a heel strike
    drive = controller.update(None)
    assert (drive.u_e, drive.u_s) == pytest.approx((0.9, 1.4))
