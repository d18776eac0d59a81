"""cpg_controller node: runs the CPG core once per joint_states, in lockstep with walker_sim."""

from __future__ import annotations

import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from nav_msgs.msg import Odometry as OdometryMsg
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rcl_interfaces.msg import ParameterDescriptor
from sensor_msgs.msg import JointState

from cpg_controller.assembly import parse_contacts, parse_drive, parse_odometry
from cpg_controller.assembly import SensorAssembler
from cpg_controller.errors import CpgError
from cpg_controller.network import Cpg
from cpg_controller.params import CpgParams, load_cpg_params
from cpg_controller.signals import JOINT_NAMES, LEGS, Sensors, UNIT_NAMES


def stamp_ns(header) -> int:
    """Integer nanoseconds of a message header's stamp."""
    return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec


class CpgController(Node):
    """Subscribes to the walker's state, publishes joint_commands, cpg/state, diagnostics."""

    def __init__(self) -> None:
        super().__init__('cpg_controller',
                         parameter_overrides=[Parameter('use_sim_time', value=True)])
        self.declare_parameter('config', '', ParameterDescriptor(
            description='CPG YAML file (config/cpg.yaml format); empty = built-in defaults',
            read_only=True))
        self.declare_parameter('stale_timeout', 0.5, ParameterDescriptor(
            description='wall s to wait for the odom and foot_contacts of a joint_states '
                        'stamp before answering it with the held command', read_only=True))
        path = self.get_parameter('config').value
        params = load_cpg_params(path) if path else CpgParams()
        self.cpg = Cpg(params)
        # Compile the kernels now (numba, cached after the first run), not on the first step.
        Cpg(params).step(Sensors(), params.drive.u_e_nominal, params.drive.u_s_nominal)
        self.u_e, self.u_s = params.drive.u_e_nominal, params.drive.u_s_nominal
        self.assembler = SensorAssembler()
        self.stale_timeout = float(self.get_parameter('stale_timeout').value)
        self.odom = self.contacts = self.pending = self.commands = None
        self.last_ns = None
        self.counts = {'steps': 0, 'frozen': 0, 'rejected_drive': 0, 'rejected_input': 0,
                       'clamped_dt': 0}
        self.last_problem = ''
        self.pub_commands = self.create_publisher(JointState, 'joint_commands', 10)
        self.pub_state = self.create_publisher(JointState, 'cpg/state', 10)
        self.pub_diag = self.create_publisher(DiagnosticArray, 'diagnostics', 10)
        self.create_subscription(JointState, 'joint_states', self.on_joint_states, 10)
        self.create_subscription(JointState, 'foot_contacts', self.on_contacts, 10)
        self.create_subscription(OdometryMsg, 'odom', self.on_odom, 10)
        self.create_subscription(DiagnosticArray, 'gait_events', self.on_events, 10)
        self.create_subscription(JointState, 'cpg/drive', self.on_drive, 10)
        wall = rclpy.clock.Clock(clock_type=rclpy.clock.ClockType.STEADY_TIME)
        self.create_timer(1.0, self.publish_diagnostics, clock=wall)
        self.create_timer(0.05, self.check_stale, clock=wall)
        self.get_logger().info(f'cpg_controller ready (config {path or "defaults"})')

    def problem(self, counter: str, message: str) -> None:
        self.counts[counter] += 1
        self.last_problem = message
        self.get_logger().error(message, throttle_duration_sec=1.0)

    def on_drive(self, msg: JointState) -> None:
        try:
            u_e, u_s = parse_drive(msg.name, msg.position)
            self.cpg.check_drive(u_e, u_s)
        except CpgError as err:
            self.problem('rejected_drive', f'cpg/drive rejected, keeping u_e={self.u_e}, '
                         f'u_s={self.u_s}: {err}')
            return
        self.u_e, self.u_s = u_e, u_s

    def on_events(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            try:
                if status.name == 'heel_strike':
                    self.assembler.add_heel_strike(stamp_ns(msg.header), status.hardware_id)
                elif status.name in ('start', 'reset'):
                    self.on_start(status, stamp_ns(msg.header))
            except CpgError as err:
                self.problem('rejected_input', f'gait_events entry ignored: {err}')

    def on_start(self, status, stamp: int) -> None:
        """The walker (re)starts: reset the oscillators for its stance side and, when its
        initial state is just after a heel strike, start the step clock there."""
        values = {kv.key: kv.value for kv in status.values}
        at_strike = values.get('at_heel_strike', '0.0') not in ('0', '0.0')
        side = status.hardware_id if status.hardware_id in LEGS else 'left'
        if status.name == 'reset' or self.last_ns is None:
            self.cpg.reset(side, self.u_e)
            self.assembler = SensorAssembler(stance_leg=side)
            self.last_ns = None
        if at_strike and self.assembler.last_strike_ns is None:
            self.assembler.last_strike_ns = stamp

    def on_odom(self, msg: OdometryMsg) -> None:
        pose, twist = msg.pose.pose, msg.twist.twist
        try:
            self.odom = parse_odometry(stamp_ns(msg.header), pose.position.x, pose.position.y,
                                       pose.orientation.z, pose.orientation.w, twist.angular.z)
        except CpgError as err:
            self.problem('rejected_input', f'odom ignored: {err}')
        self.try_step()

    def on_contacts(self, msg: JointState) -> None:
        try:
            self.contacts = parse_contacts(stamp_ns(msg.header), msg.name, msg.position,
                                           msg.effort)
        except CpgError as err:
            self.problem('rejected_input', f'foot_contacts ignored: {err}')
        self.try_step()

    def on_joint_states(self, msg: JointState) -> None:
        if self.pending is not None:
            self.answer_frozen('a newer joint_states arrived first')
        self.pending = (msg, time.monotonic())
        self.try_step()

    def check_stale(self) -> None:
        if self.pending is not None and time.monotonic() - self.pending[1] > self.stale_timeout:
            self.answer_frozen(f'no odom/foot_contacts with its stamp within '
                               f'{self.stale_timeout} s')

    def try_step(self) -> None:
        if self.pending is None or self.odom is None or self.contacts is None:
            return
        msg = self.pending[0]
        ns = stamp_ns(msg.header)
        if self.odom.stamp != ns or self.contacts.stamp != ns:
            return
        self.pending = None
        try:
            sensors = self.assembler.build(ns, msg.name, msg.position, msg.velocity,
                                           self.odom, self.contacts)
            if self.last_ns is None:
                self.commands = self.cpg.output(sensors, self.u_s)
            else:
                self.commands = self.cpg.step(sensors, self.u_e, self.u_s, self.step_dt(ns))
        except CpgError as err:
            self.problem('rejected_input', f'step at {ns} ns frozen: {err}')
            self.publish(msg.header, frozen=True)
            return
        self.last_ns = ns
        self.counts['steps'] += 1
        self.publish(msg.header)

    def step_dt(self, ns: int) -> float:
        dt = (ns - self.last_ns) * 1e-9
        max_step = self.cpg.params.timing.max_step
        if dt > max_step:
            self.counts['clamped_dt'] += 1
            self.get_logger().warning(f'dt {dt:.4f} s clamped to {max_step} s',
                                      throttle_duration_sec=1.0)
            return max_step
        return dt  # dt <= 0 raises CpgInputError in the core: the step is frozen

    def answer_frozen(self, why: str) -> None:
        msg, _ = self.pending
        self.pending = None
        self.counts['frozen'] += 1
        self.last_problem = f'frozen: {why}'
        self.get_logger().warning(f'oscillators frozen: {why}', throttle_duration_sec=1.0)
        self.publish(msg.header, frozen=True)

    def publish(self, header, frozen: bool = False) -> None:
        if self.commands is None:
            return  # nothing valid to hold yet
        out = JointState(header=header, name=list(JOINT_NAMES))
        out.header.frame_id = ''
        out.position = self.commands.equilibrium.tolist()
        out.effort = self.commands.stiffness.tolist()
        self.pub_commands.publish(out)
        if frozen:
            return
        state = JointState(header=out.header, name=list(UNIT_NAMES))
        state.position = list(self.cpg.unit_outputs)
        state.effort = out.position + out.effort
        self.pub_state.publish(state)

    def publish_diagnostics(self) -> None:
        status = DiagnosticStatus(name='cpg_controller', hardware_id='cpg')
        status.level = DiagnosticStatus.OK if not self.last_problem else DiagnosticStatus.WARN
        status.message = self.last_problem or 'running'
        status.values = [KeyValue(key=k, value=str(v)) for k, v in self.counts.items()]
        status.values += [KeyValue(key='u_e', value=repr(self.u_e)),
                          KeyValue(key='u_s', value=repr(self.u_s))]
        self.last_problem = ''
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(msg)


def main(args=None) -> None:
    """Run the cpg_controller node until interrupted; exit 1 on a bad configuration."""
    rclpy.init(args=args)
    node = None
    try:
        node = CpgController()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except CpgError as err:
        rclpy.logging.get_logger('cpg_controller').fatal(f'cannot start: {err}')
        raise SystemExit(1) from None
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
