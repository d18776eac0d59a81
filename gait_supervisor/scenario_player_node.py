"""scenario_player node: publishes a scenario's desired speed and step frequency in sim time."""


from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.task import Future
from std_msgs.msg import Float64

from cpg_walker.node_main import ClockJumps, run_node, spin_events
from cpg_walker.share import share_directories
from gait_supervisor import messages
from gait_supervisor.errors import ConfigError
from gait_supervisor.params import check_number
from gait_supervisor.scenarios import load_scenario, resolve_scenario_path, ScenarioPlayer

ON_END = ('idle', 'exit')




class ScenarioPlayerNode(Node):
    """Plays one scenario file against the sim clock."""

    def __init__(self):
        super().__init__('scenario_player',
                         parameter_overrides=[Parameter('use_sim_time', value=True)])
        self.declare_parameter('scenario', '', ParameterDescriptor(
            description='scenario file path, or a name in share/cpg_walker/config/scenarios',
            read_only=True))
        self.declare_parameter('on_end', 'idle', ParameterDescriptor(
            description="at end_time: 'idle' (keep republishing the last target) or 'exit'",
            read_only=True))
        self.declare_parameter('republish_period', 1.0, ParameterDescriptor(
            description='s of sim time between republications of the current target',
            read_only=True))
        self.declare_parameter('tick_period', 0.01, ParameterDescriptor(
            description='s of sim time between checks of the timeline', read_only=True))
        self.on_end = self.get_parameter('on_end').value
        if self.on_end not in ON_END:
            raise ConfigError(f'on_end = {self.on_end!r} is not one of {ON_END}')
        tick = check_number('tick_period', self.get_parameter('tick_period').value, 1e-4,
                            1.0, 's')
        path = resolve_scenario_path(self.get_parameter('scenario').value or '',
                                     share_directories())
        self.player = ScenarioPlayer(load_scenario(path),
                                     self.get_parameter('republish_period').value)
        self.done = Future()
        self._ended = False
        self._speed_pub = self.create_publisher(Float64, 'gait/desired_speed', 10)
        self._frequency_pub = self.create_publisher(Float64, 'gait/desired_step_frequency', 10)
        self._diag_pub = self.create_publisher(DiagnosticArray, 'diagnostics', 10)
        # The timeline follows /clock: a jump back restarts it (a walker reset), one ahead
        # skips targets; either is logged and counted.
        self.clock_jumps = ClockJumps(self, 'the timeline follows it (back: restarts)',
                                      min_forward_s=1.0)
        self.create_timer(tick, self._tick)
        self.create_timer(1.0, self._publish_diagnostics,
                          clock=Clock(clock_type=ClockType.STEADY_TIME))
        scenario = self.player.scenario
        self.get_logger().info(f'playing {scenario.name} from {path} until '
                               f'{scenario.end_time:.1f} s sim time')

    def _tick(self):
        now = self.get_clock().now().nanoseconds * 1e-9
        waypoint = self.player.tick(now)
        if waypoint is not None:
            self._frequency_pub.publish(Float64(data=waypoint.step_frequency))
            self._speed_pub.publish(Float64(data=waypoint.speed))
        if self.player.finished(now) and not self._ended:
            self._ended = True
            self.get_logger().info(f'scenario ended at {now:.3f} s ({self.on_end})')
            if self.on_end == 'exit':
                self.done.set_result(True)

    def _publish_diagnostics(self):
        scenario, current = self.player.scenario, self.player.current
        nan = float('nan')
        status = messages.status_message(
            'scenario_player', DiagnosticStatus.OK, 'ended' if self._ended else 'playing',
            {'scenario': scenario.name, 'end_time': scenario.end_time,
             'speed': current.speed if current else nan,
             'step_frequency': current.step_frequency if current else nan,
             'restarts': self.player.restarts, 'clock_jumps': self.clock_jumps.count})
        array = DiagnosticArray(status=[status])
        array.header.stamp = self.get_clock().now().to_msg()
        self._diag_pub.publish(array)


def main(args=None) -> int:
    """Run scenario_player until the scenario ends (on_end 'exit'), SIGINT or SIGTERM."""
    return run_node('scenario_player', ScenarioPlayerNode, (ConfigError,),
                    spin=lambda node: spin_events(node, until=node.done),
                    args=args)


if __name__ == '__main__':
    raise SystemExit(main())
