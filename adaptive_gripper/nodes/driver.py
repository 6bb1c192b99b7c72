"""
The ``gripper_driver`` node: the hardware backend, the grasp action and the services.

The node is thin: the work is the pure :class:`adaptive_gripper.control.loop.DriverLoop`, which
a control thread of the node ticks (so the loop's pace depends on no executor). Each tick steps
the backend one control period, locates the part from the sensed contacts and drives the grasp
executor on that locating state, in this process: the grasp decides on the state of the same
tick, with no round trip over DDS. The node then publishes the tick: ``joint_states``,
``motor_state``, ``contacts``, ``/clock`` (on the simulated clock) and, through its
:class:`~adaptive_gripper.nodes.estimator.LocatingEstimator` node, ``locating_state``: every
control sample of a grasp, exactly the state the grasp decided on.

Time: the loop's clock (parameter ``clock``; :mod:`adaptive_gripper.control.clock`) stamps every
message and decides everything. ``auto`` takes the simulated clock for a backend whose plant
moves only as the loop steps it (the simulation, the fake), published on ``/clock``, and the
steady clock for a real drive. The node only paces the ticks: on the simulated clock at
``sim.real_time_factor`` (0: back to back while the gripper moves, a grasp or an opening, and
real time while it holds a part); on the steady clock at the control rate, as a real drive
needs. With nothing commanded and nothing moving the loop only reads the backend, at
``idle_rate``.

Where control_msgs is installed, the node also serves MoveIt's gripper interface, the
``gripper_cmd`` and ``parallel_gripper_cmd`` actions
(:mod:`adaptive_gripper.nodes.gripper_command`), on the same grasp path.

The node knows no concrete backend: it creates the one named by ``backend`` from the registry
(entry points ``adaptive_gripper.backends``) and offers the ``sim/*`` services (``spawn_part``,
``inject_fault``) only when that backend has the simulation's controls.

The node is composed of its parts: the loop, :class:`~adaptive_gripper.nodes.driver_topics.
DriverTopics` (what it publishes) and :class:`~adaptive_gripper.nodes.driver_requests.
DriverRequests` (the answers of the action and the services). Requests never block the executor
on the loop's work for long: the action's execute callback and the ``locate`` service hand the
validated goal to the loop and wait on its :class:`concurrent.futures.Future` (bounded); cancel,
stop and reset are queued for the next tick; feedback and results come from the loop.

The control thread never dies silently: an exception outside the loop's own guarded tick (in
the pacing, the publishing, the diagnostics) is logged, latched as the loop's fault (the grasp
ends with ERROR_HARDWARE, the motor is cut, goals are refused until ``reset``) and the thread
goes on ticking.
"""

import threading
import time
from typing import Any

from adaptive_gripper.control.clock import make_clock
from adaptive_gripper.control.jobs import DriverSettings, TickOutput
from adaptive_gripper.control.loop import DriverLoop
from adaptive_gripper.hardware.design import load_design
from adaptive_gripper.hardware.interface import HardwareError, SimulationControls
from adaptive_gripper.hardware.registry import create_backend
from adaptive_gripper.nodes.driver_parameters import check_currents, PARAMETERS, RENAMED
from adaptive_gripper.nodes.driver_requests import DriverRequests
from adaptive_gripper.nodes.driver_topics import DriverTopics
from adaptive_gripper.nodes.estimator import LocatingEstimator
from adaptive_gripper.nodes.gripper_command import (control_msgs_actions, DriverSide,
                                                    GripperCommandServers)
from adaptive_gripper.ros.description import design_description
from adaptive_gripper.ros.goals import max_offset, max_yaw
from adaptive_gripper.ros.parameters import declare_all, values
from adaptive_gripper.ros.presence import claim_driver, DISCOVERY_WAIT
from adaptive_gripper.ros.spin import spin_node
from adaptive_gripper.theory.jaw_design import load_params
from adaptive_gripper_interfaces.action import Grasp
from adaptive_gripper_interfaces.srv import InjectFault, Locate, SpawnPart
from rcl_interfaces.msg import SetParametersResult
from rclpy.action import ActionServer, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from std_srvs.srv import Trigger


NAMESPACE = '/gripper'
# A finished goal's result stays available this long, s (rclpy's default, 900 s, holds every
# goal of a long run in memory).
RESULT_KEPT = 60
#: After a failure of the control thread outside the tick, it waits this long before it goes
#: on (wall time, s): a failure that repeats every tick does not spin a core.
FAILURE_PAUSE = 0.1
# Wall time the control thread gets to finish its tick when the node is destroyed, s.
THREAD_JOIN = 1.0


class GripperDriver(Node):
    """
    The gripper driver node (``gripper_driver``, namespace ``/gripper`` by default).

    It creates its :class:`LocatingEstimator` node beside it, in the same context and namespace
    (:attr:`estimator`): spin both.
    """

    def __init__(self, **kwargs: Any) -> None:
        """Declare parameters; create the backend, the loop, the interfaces, start the loop."""
        kwargs.setdefault('namespace', NAMESPACE)
        super().__init__('gripper_driver', **kwargs)
        declare_all(self, PARAMETERS, check_currents, RENAMED)
        self.real_time_factor = self._param('sim.real_time_factor')
        self._backend_name = self._param('backend')
        options = {'port': self._param('serial.port'), 'baud': self._param('serial.baud'),
                   'config': self._param('backend_config'),
                   'design_file': self._param('design_file')}
        backend = create_backend(self._backend_name, self._param('design'), options)
        design = load_design(self._param('design_file') or None, backend.design)
        # The estimator's source 'auto' follows what the backend senses; its model source
        # places the plate by the backend's design.
        self.estimator = LocatingEstimator(
            context=self.context, namespace=self.get_namespace(),
            senses_contacts=backend.capabilities.senses_contacts, design=design,
            current_resolution=backend.capabilities.current_resolution)
        clock = make_clock(self._param('clock'), not backend.capabilities.real_time)
        self.loop = DriverLoop(backend, self._settings(), self.estimator.new_locator,
                               clock=clock)
        # Real time is only the pace: the simulated clock's at the factor, a real drive's at 1.
        self.pace = self.real_time_factor if clock.simulated else 1.0
        self.fast = self.pace == 0.0
        rigid_params = (load_params(design['params_file'] or None)
                        if backend.design == 'rigid' else None)
        self.add_on_set_parameters_callback(self._check_against_backend)
        reason = self._backend_reason({name: self._param(name) for name in (
            'sim.default_offset', 'sim.default_yaw', 'close_voltage')})
        if reason is not None:
            backend.close()
            self.estimator.destroy_node()
            raise ValueError(f'gripper_driver: {reason}')
        self.add_post_set_parameters_callback(self._on_parameters_set)

        self._wake = threading.Event()
        prefix = self._param('joint_prefix')
        # The backend's own description (the simulation's), else the design file's (a real
        # drive knows its motor, not its links).
        describe = getattr(backend, 'robot_description', None)
        description = (describe() if describe is not None
                       else design_description(backend.design, self._param('design_file')))
        self.topics = DriverTopics(self, self.estimator, backend, self._param('frame_id'),
                                   prefix, clock.simulated, description)
        self.requests = DriverRequests(self.loop, self.topics, self._wake.set,
                                       self.get_logger(), self.pace, rigid_params)
        requests = self.requests
        group = ReentrantCallbackGroup()
        self.action_server = ActionServer(
            self, Grasp, 'grasp', execute_callback=requests.execute,
            goal_callback=lambda goal: GoalResponse.ACCEPT,
            cancel_callback=requests.on_cancel, callback_group=group,
            result_timeout=RESULT_KEPT)
        self.create_service(Locate, 'locate', requests.on_locate, callback_group=group)
        self.create_service(Trigger, 'stop', requests.on_stop, callback_group=group)
        self.create_service(Trigger, 'release', requests.on_release, callback_group=group)
        self.create_service(Trigger, 'reset', requests.on_reset, callback_group=group)
        # MoveIt's and ros2_controllers' gripper interface, where control_msgs is installed
        actions = control_msgs_actions()
        self.gripper_command = None if actions is None else GripperCommandServers(
            self, actions, group, DriverSide(
                run_goal=requests.run_goal, release=requests.release_outcome,
                stop=requests.stop_motor, cancel=lambda: requests.on_cancel(None),
                state=lambda: self.loop.state, header=self.topics.header,
                parameter=self._param, joint=prefix + self.topics.motor_joint,
                torque_per_amp=self.topics.torque_per_amp))
        if isinstance(backend, SimulationControls):
            self.create_service(SpawnPart, 'sim/spawn_part', requests.on_spawn,
                                callback_group=group)
            self.create_service(InjectFault, 'sim/inject_fault', requests.on_inject,
                                callback_group=group)

        self._stopping = threading.Event()
        self._overruns = 0
        self._tick_wall = 0.0
        self._next_diagnostics = 0.0
        #: Failures of the control thread outside the loop's tick, so far.
        self.thread_failures = 0
        self._thread = threading.Thread(target=self._run, name='gripper_control', daemon=True)
        self._thread.start()
        self.get_logger().info(
            f'{backend.design} gripper on the {self._backend_name} backend, '
            f'{self._param("control_rate"):g} Hz control on the '
            f'{"simulated" if clock.simulated else "steady"} clock, paced at '
            f'{self.pace:g} x real time')

    def _param(self, name: str) -> Any:
        return self.get_parameter(name).value

    def _settings(self) -> DriverSettings:
        return DriverSettings.from_values(values(self, PARAMETERS))

    def _backend_reason(self, values: dict) -> 'str | None':
        """Return why a closing voltage or spawn defaults are beyond the backend, or None."""
        backend = self.loop.hardware if hasattr(self, 'loop') else None
        if backend is None:
            return None
        voltage, supply = values.get('close_voltage'), backend.capabilities.supply_voltage
        if voltage is not None and voltage > supply:
            return (f"close_voltage {voltage:g} V is above the drive's supply of {supply:g} V "
                    "(the design file's drive.supply_voltage; 0 closes at the supply)")
        if not hasattr(backend, 'spawn_part'):
            return None
        offset, yaw = values.get('sim.default_offset'), values.get('sim.default_yaw')
        reach = max_offset(backend)
        if offset is not None and offset > reach:
            return (f'sim.default_offset {offset:g} m is beyond the reach of the jaws: at most '
                    f'{reach:g} m')
        limit = max_yaw(backend)
        if yaw is not None and not abs(yaw) < limit:
            return f'sim.default_yaw {yaw:g} rad is outside (-{limit:g}, {limit:g}) rad'
        return None

    def _check_against_backend(self, parameters: list) -> SetParametersResult:
        reason = self._backend_reason({parameter.name: parameter.value
                                       for parameter in parameters})
        return SetParametersResult(successful=reason is None, reason=reason or '')

    def _on_parameters_set(self, parameters: list) -> None:
        self.loop.settings = self._settings()

    # -- the control thread -------------------------------------------------------------------

    def _run(self) -> None:
        """Tick the loop at its pace until the node is destroyed; a failure is latched."""
        schedule = {'deadline': time.monotonic()}
        while not self._stopping.is_set():
            try:
                self._cycle(schedule)
            except Exception as error:  # noqa: B902 (the thread must outlive any failure)
                self._thread_failed(error)

    def _cycle(self, schedule: dict) -> None:
        """One tick, its publishing and its wait until the next (pacing)."""
        loop = self.loop
        period = loop.settings.period
        started = time.monotonic()
        paced_from_idle = loop.mode == 'idle'
        loop.tick(self._publish)
        self._tick_wall = time.monotonic() - started
        if started >= self._next_diagnostics:
            self._next_diagnostics = started + 1.0
            self.topics.publish_diagnostics(
                loop, f'{self.get_namespace().strip("/")}/gripper_driver', self._backend_name,
                self._overruns, self._tick_wall, self.pace)
        now = time.monotonic()
        # As fast as possible: every commanded motion; a held clamp keeps real time.
        if self.fast and loop.mode in ('grasping', 'opening', 'settling'):
            schedule['deadline'] = now
            if self._wake.is_set():
                self._wake.clear()
            return
        if loop.mode == 'idle':
            deadline = now + 1.0 / self._param('idle_rate')
        else:
            # the first tick after idle (woken early by a request) starts the schedule
            deadline = (started if paced_from_idle else schedule['deadline'])
            deadline += period / (self.pace or 1.0)
            if deadline < now - period:
                if loop.mode == 'grasping':
                    self._overruns += 1
                deadline = now
        schedule['deadline'] = deadline
        self._wake.wait(max(0.0, deadline - now))
        self._wake.clear()

    def _thread_failed(self, error: Exception) -> None:
        """Log and latch a failure of the control thread (the loop answers and cuts the motor)."""
        self.thread_failures += 1
        text = f'{type(error).__name__}: {error}'
        self.get_logger().error(f'control thread failure (latched as a fault): {text}')
        try:
            self.loop.fail(f'control thread failure: {text}')
        except Exception as latch:  # noqa: B902 (nothing more to do than say so)
            self.get_logger().error(f'could not latch the failure: {latch!r}')
        self._stopping.wait(FAILURE_PAUSE)

    # -- shutting down (adaptive_gripper.ros.spin.EndsRequests) ---------------------------------

    def end_requests(self) -> None:
        """End the active grasp (ERROR_STOPPED), cut the motor, refuse new goals."""
        self.requests.end_requests()

    def requests_idle(self) -> bool:
        """Return whether no request callback is running."""
        return self.requests.requests_idle()

    def _publish(self, output: TickOutput) -> None:
        self.topics.publish(output, self.loop.fault)

    def destroy_node(self) -> None:
        """Stop the control thread, cut the motor, release the backend, destroy both nodes."""
        self._stopping.set()
        self._wake.set()
        self._thread.join(timeout=THREAD_JOIN)
        try:
            self.loop.hardware.set_voltage(0.0)
        except HardwareError as error:
            # A lost link: the backend has sent its blind stop; the device's own timeout does
            # the rest. Shutting down goes on.
            self.get_logger().warning(f'could not stop the motor on shutdown: {error}')
        finally:
            self.loop.hardware.close()
            self.action_server.destroy()
            if self.gripper_command is not None:
                self.gripper_command.destroy()
            self.estimator.destroy_node()
            super().destroy_node()


def check_parameters(context: Any, overrides: 'list | None' = None) -> float:
    """
    Check the parameters the driver and its estimator would start with, before either exists.

    Each is declared on a short-lived node of the same name and namespace (so the same files and
    ``-p`` rules apply), without services and publishers, and refused as the nodes refuse it: a
    bad value stops a bring-up at once, before its discovery wait (``ros/presence.py``) and
    before its backend is opened.

    :param overrides: the driver's parameter overrides (as for :class:`GripperDriver`)
    :return: the driver's ``discovery_wait``, s (how long to look for a running driver)
    :raises rclpy.exceptions.ParameterException: a value of the wrong type or out of range
    :raises ValueError: a combination refused (a default current above the maximum)
    """
    from adaptive_gripper.nodes import estimator
    wait = DISCOVERY_WAIT
    for name, specs, cross_check, given, renamed in (
            ('gripper_driver', PARAMETERS, check_currents, overrides or [], RENAMED),
            ('locating_estimator', estimator.PARAMETERS, estimator.check_configs, [], None)):
        node = Node(name, namespace=NAMESPACE, context=context, parameter_overrides=given,
                    start_parameter_services=False, enable_rosout=False)
        try:
            declare_all(node, specs, cross_check, renamed)
            if node.has_parameter('discovery_wait'):
                wait = float(node.get_parameter('discovery_wait').value)
        finally:
            node.destroy_node()
    return wait


def main(args: 'list[str] | None' = None) -> int:
    """
    Run the driver and its estimator (``ros2 run adaptive_gripper gripper_driver``).

    It refuses to start (exit status 2) when a driver already answers in its namespace on its
    ROS domain; SIGINT and SIGTERM stop it cleanly (exit status 0).
    """
    claims = []

    def check(context: Any, stop: threading.Event) -> 'str | None':
        wait = check_parameters(context)
        claim, reason = claim_driver(context, NAMESPACE, wait, cancel=stop)
        claims.append(claim)
        return reason
    try:
        return spin_node(GripperDriver, lambda: MultiThreadedExecutor(num_threads=4), args,
                         check=check)
    finally:
        for claim in claims:
            if claim is not None:
                claim.release()
