"""
The driver node's parts: its request answers on a loop without a node, its control thread guard.

:class:`~adaptive_gripper.nodes.driver_requests.DriverRequests` answers the services on a loop
that a thread of the test ticks; the control thread of a real node (the fake backend, in a
private context) survives a failure of its publishing, latches it as a fault and ticks on.
"""

import dataclasses
import threading
import time

from adaptive_gripper.control.loop import DriverLoop
from adaptive_gripper.hardware.fake import FakeGripper
from adaptive_gripper.nodes.driver import GripperDriver
from adaptive_gripper.nodes.driver_requests import DriverRequests
from adaptive_gripper.ros import conversions
from adaptive_gripper_interfaces.action import Grasp
from adaptive_gripper_interfaces.msg import LocatingState, Part
from adaptive_gripper_interfaces.srv import Locate, SpawnPart
import pytest
import rclpy
from rclpy.context import Context
from rclpy.parameter import Parameter
from std_msgs.msg import Header
from std_srvs.srv import Trigger


class Logger:
    """Collects what the answers log."""

    def __init__(self) -> None:
        self.lines: list = []

    def warning(self, text: str) -> None:
        self.lines.append(text)

    error = info = warning


class Topics:
    """The messages the answers need, as DriverTopics builds them, without publishers."""

    def header(self, state) -> Header:
        return Header(stamp=conversions.stamp(state.stamp), frame_id='gripper')

    def published_header(self, snapshot) -> Header:
        return self.header(snapshot)

    def locating(self, snapshot, header) -> LocatingState:
        return conversions.locating_to_msg(snapshot, header)


@pytest.fixture
def ticked():
    """Yield a loop on the fake backend that a thread ticks, and its DriverRequests."""
    loop = DriverLoop(FakeGripper())
    stop = threading.Event()
    wake = threading.Event()

    def run() -> None:
        while not stop.is_set():
            loop.tick()
            wake.wait(0.002)
            wake.clear()
    thread = threading.Thread(target=run, daemon=True)
    thread.start()
    yield loop, DriverRequests(loop, topics=Topics(), wake=wake.set, logger=Logger(), pace=0.0,
                               rigid_params=None)
    stop.set()
    thread.join(5.0)


def test_the_triggers_are_answered_on_a_loop_without_a_node(ticked) -> None:
    loop, requests = ticked
    answer = requests.on_stop(Trigger.Request(), Trigger.Response())
    assert answer.success and answer.message == 'motor at 0 V'
    answer = requests.on_reset(Trigger.Request(), Trigger.Response())
    assert answer.success and answer.message == 'faults cleared, motor at 0 V'


def test_a_refused_goal_is_answered_with_its_code_and_nothing_moves(ticked) -> None:
    loop, requests = ticked
    goal = Locate.Request(part=Part(preset='X'), scheme=0)
    result = requests.run_goal(goal)
    assert not result.success and result.error_code == Grasp.Result.ERROR_INVALID_GOAL
    assert loop.mode == 'idle' and loop.counts['refused'] == 1
    assert any('refused' in line for line in requests.logger.lines)


def test_a_spawn_on_a_backend_without_simulation_is_refused_in_words(ticked) -> None:
    loop, requests = ticked
    answer = requests.on_spawn(SpawnPart.Request(part=Part(preset='T1'), offset=0.02),
                               SpawnPart.Response())
    assert not answer.success and 'not a simulation' in answer.message


@pytest.mark.ros
def test_a_failure_of_the_control_thread_is_latched_and_the_thread_ticks_on(ros_domain_id):
    context = Context()
    rclpy.init(context=context, domain_id=ros_domain_id)
    driver = GripperDriver(context=context, parameter_overrides=[
        Parameter('backend', value='fake'), Parameter('idle_rate', value=250.0)])
    try:
        failures = {'left': 1}
        publish = driver.topics.publish

        def flaky(output, fault=''):
            if failures['left']:
                failures['left'] -= 1
                raise RuntimeError('publisher gone')
            publish(output, fault)
        driver.topics.publish = flaky
        deadline = time.monotonic() + 10.0
        while not driver.loop.fault and time.monotonic() < deadline:
            time.sleep(0.01)
        assert driver.thread_failures == 1
        assert 'control thread failure: RuntimeError: publisher gone' in driver.loop.fault
        ticks = driver.loop.counts['ticks']
        deadline = time.monotonic() + 10.0
        while driver.loop.counts['ticks'] < ticks + 5 and time.monotonic() < deadline:
            time.sleep(0.01)
        assert driver._thread.is_alive() and driver.loop.counts['ticks'] >= ticks + 5
        assert driver.loop.reset().result(5.0) == 'faults cleared, motor at 0 V'
        assert not driver.loop.fault
    finally:
        driver.destroy_node()
        rclpy.try_shutdown(context=context)


def test_a_result_carries_the_header_its_state_was_published_with_else_its_own_stamp(
        ros_domain_id):
    # A grasp's result is composed when the action thread gets to it; a fast simulation may
    # have ticked on by more than the published headers the driver keeps (as after a failed
    # grasp): the final state is then dated by its own sample, never by a later tick.
    context = Context()
    rclpy.init(context=context, domain_id=ros_domain_id)
    driver = GripperDriver(context=context, parameter_overrides=[
        Parameter('backend', value='fake'), Parameter('idle_rate', value=250.0)])
    try:
        deadline = time.monotonic() + 10.0
        while driver.loop.counts['ticks'] < 5 and time.monotonic() < deadline:
            time.sleep(0.01)
        published = driver.loop.locating
        header = driver.topics.published_header(published)
        assert conversions.seconds(header.stamp) == pytest.approx(published.stamp, abs=1e-9)
        unpublished = dataclasses.replace(published, stamp=published.stamp - 12.5)
        old = driver.topics.published_header(unpublished)
        assert conversions.seconds(old.stamp) == pytest.approx(published.stamp - 12.5, abs=1e-9)
        assert old.frame_id == header.frame_id
    finally:
        driver.destroy_node()
        rclpy.try_shutdown(context=context)
