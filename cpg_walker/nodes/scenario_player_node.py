"""scenario_player node: publishes a scenario's desired speed and step frequency in sim time."""

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.task import Future
from std_msgs.msg import Float64

from cpg_walker.ros.node_main import ClockJumps, run_node, spin_events
from cpg_walker.ros.node_parameters import declare_checked
from cpg_walker.common.parameters import NodeParameterError, Param
from cpg_walker.common.share import share_directories
from cpg_walker.ros import supervisor_messages as messages
from gait_supervisor.errors import ConfigError
from gait_supervisor.scenarios import load_scenario, resolve_scenario_path, ScenarioPlayer

ON_END = ('idle', 'exit')


#: The node's parameters (cpg_walker.common.parameters checks them all at start).
PARAMS = (
    Param('scenario', '', 'scenario file path, or a name in share/cpg_walker/config/scenarios',
          kind='str'),
    Param('on_end', 'idle', "at end_time: 'idle' (keep republishing the last target) or "
          "'exit'", kind='str', choices=ON_END),
    Param('republish_period', 1.0, 's of sim time between republications of the current '
          'target', above=0.0, high=3600.0, unit='s'),
    Param('tick_period', 0.01, 's of sim time between checks of the timeline', low=1e-4,
          high=1.0, unit='s'),
)


class ScenarioPlayerNode(Node):
    """Plays one scenario file against the sim clock."""

    def __init__(self):
        super().__init__('scenario_player',
                         parameter_overrides=[Parameter('use_sim_time', value=True)])
        try:
            settings = declare_checked(self, PARAMS)
        except NodeParameterError as err:
            raise ConfigError(str(err)) from None
        self.on_end = settings['on_end']
        tick = settings['tick_period']
        path = resolve_scenario_path(settings['scenario'], share_directories())
        self.player = ScenarioPlayer(load_scenario(path), settings['republish_period'])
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
