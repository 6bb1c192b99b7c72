"""
What ``gripper_driver`` publishes: each control tick, its description, its diagnostics.

:class:`DriverTopics` owns the driver's publishers and builds their messages from the loop's
:class:`~adaptive_gripper.control.jobs.TickOutput`: ``joint_states``, ``motor_state``,
``contacts``, ``/clock`` (on the simulated clock) and, through the driver's
:class:`~adaptive_gripper.nodes.estimator.LocatingEstimator`, ``locating_state``; once,
``robot_description``; once a second, ``/diagnostics``. Only the topics someone listens to are
built. It remembers the header each locating state went out with, so that a grasp's result
reports the state of the tick that ended it with that tick's stamp.
"""

from collections import deque
from typing import Any

from adaptive_gripper.control.jobs import TickOutput
from adaptive_gripper.hardware.interface import GripperHardware, HardwareState
from adaptive_gripper.locating.locator import LocatingSnapshot
from adaptive_gripper.ros import conversions
from adaptive_gripper.ros.description import joint_limits, renamed_description
from adaptive_gripper.ros.diagnostics import driver_diagnostics
from adaptive_gripper_interfaces.msg import ContactArray, LocatingState, MotorState
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile
from rosgraph_msgs.msg import Clock as ClockMessage
from sensor_msgs.msg import JointState
from std_msgs.msg import Header, String


class DriverTopics:
    """
    The driver's publishers and their messages.

    :param node: the driver node (the publishers are its)
    :param estimator: the node that publishes ``locating_state`` and ``locating_markers``
    :param backend: the hardware backend (its capabilities name the motor joint and its
        torque per ampere)
    :param description: the gripper's URDF, published latched as ``robot_description`` under
        this driver's names (None: none is published)
    :param frame: the frame of every header (parameter ``frame_id``)
    :param prefix: the joint names' prefix (parameter ``joint_prefix``)
    :param simulated: the loop runs on the simulated clock: ``/clock`` is published
    """

    def __init__(self, node: Node, estimator: Any, backend: GripperHardware, frame: str,
                 prefix: str, simulated: bool, description: 'str | None' = None) -> None:
        """Create the publishers; publish ``robot_description`` once."""
        self.estimator = estimator
        self.frame = frame
        self.prefix = prefix
        capabilities = backend.capabilities
        self.motor_joint = capabilities.motor_joint
        self.torque_per_amp = capabilities.output_torque_per_amp
        self.joint_pub = node.create_publisher(JointState, 'joint_states', 10)
        self.motor_pub = node.create_publisher(MotorState, 'motor_state', 10)
        self.contacts_pub = node.create_publisher(ContactArray, 'contacts', 1000)
        self.diagnostics_pub = node.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.clock_pub = node.create_publisher(ClockMessage, '/clock', 10) if simulated else None
        self._joint_limits: dict = {}
        self._joint_stamp: 'float | None' = None
        self._published: deque = deque(maxlen=256)
        if description is not None:
            # The description's names (root 'gripper', joint_o, ...) become this driver's.
            self._joint_limits = joint_limits(description)
            latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
            self.description_pub = node.create_publisher(String, 'robot_description', latched)
            self.description_pub.publish(
                String(data=renamed_description(description, frame, prefix)))

    def header(self, state: HardwareState) -> Header:
        """Return the header of a state: its stamp (the loop's time), the driver's frame."""
        return Header(stamp=conversions.stamp(state.stamp), frame_id=self.frame)

    def publish(self, output: TickOutput, fault: str = '') -> None:
        """
        Publish one tick (only the topics someone listens to are built).

        :param fault: the loop's latched fault, added to the drive's own on ``motor_state``
        """
        state = output.state
        header = self.header(state)
        if self.clock_pub is not None and self.clock_pub.get_subscription_count():
            self.clock_pub.publish(ClockMessage(clock=header.stamp))
        # A backend read without stepping and without time passing held still (an idle
        # simulation): its last step's velocities are not motion now.
        still = not output.stepped and state.stamp == self._joint_stamp
        self._joint_stamp = state.stamp
        if self.joint_pub.get_subscription_count():
            self.joint_pub.publish(conversions.joint_state_to_msg(
                state, header, self.prefix, self.motor_joint, self.torque_per_amp, still,
                self._joint_limits))
        if self.motor_pub.get_subscription_count():
            faults = '; '.join(dict.fromkeys(tuple(state.faults) + ((fault,) if fault else ())))
            self.motor_pub.publish(conversions.motor_to_msg(
                state.motor, header, output.stalled or 'motor_stall' in state.fault_kinds,
                faults))
        if self.contacts_pub.get_subscription_count():
            self.contacts_pub.publish(conversions.contacts_to_msg(state.contacts, header))
        self.estimator.publish(output.locating, header)
        self._published.append((output.locating, header))

    def published_header(self, snapshot: LocatingSnapshot) -> Header:
        """
        Return the header ``snapshot`` was published with (the loop may have ticked on since).

        A snapshot no longer among the last published ones (a result composed after the loop
        ran on for more than their number of ticks, as a fast simulation does after a failed
        grasp) gets the header of its own sample: its stamp, the driver's frame, never a later
        time.
        """
        return next((header for published, header in reversed(self._published)
                     if published is snapshot), None) or Header(
            stamp=conversions.stamp(snapshot.stamp), frame_id=self.frame)

    def locating(self, snapshot: LocatingSnapshot, header: Header) -> LocatingState:
        """Return the LocatingState message of a snapshot."""
        return conversions.locating_to_msg(snapshot, header)

    def publish_diagnostics(self, loop: Any, name: str, backend: str, overruns: int,
                            tick_wall: float, pace: float) -> None:
        """Publish the driver's status (see :func:`~adaptive_gripper.ros.diagnostics`)."""
        self.diagnostics_pub.publish(driver_diagnostics(
            loop, name, backend, self.header(loop.state), overruns=overruns,
            tick_wall=tick_wall, real_time_factor=pace))
