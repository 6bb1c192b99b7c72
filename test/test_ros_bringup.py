"""
The ROS interface across two processes.

``adaptive-gripper bringup`` runs in a child process (its own ROS_DOMAIN_ID, the simulation as
fast as possible); this test is a client written from the contract.
"""

import math

from adaptive_gripper.cli.bringup_process import BringupProcess
from adaptive_gripper.control.modes import SETTLE_LIMIT
from adaptive_gripper.ros.client import client_session, make_goal, preset_part
from adaptive_gripper_interfaces.action import Grasp
from adaptive_gripper_interfaces.msg import ContactArray, LocatingState, MotorState, Part
from diagnostic_msgs.msg import DiagnosticArray
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

RESULT = Grasp.Result
STAGE = LocatingState


class Recorder:
    """Collects what the driver and the estimator publish."""

    def __init__(self, node):
        """Subscribe to locating_state, contacts, motor_state and /diagnostics."""
        self.states: list = []
        self.contacts: list = []
        self.motor: list = []
        self.diagnostics: list = []
        self.clock: list = []
        self.joints: list = []
        node.create_subscription(LocatingState, '/gripper/locating_state', self.states.append,
                                 1000)
        node.create_subscription(ContactArray, '/gripper/contacts', self.contacts.append, 1000)
        node.create_subscription(MotorState, '/gripper/motor_state', self.motor.append, 1000)
        node.create_subscription(DiagnosticArray, '/diagnostics', self.diagnostics.append, 10)
        node.create_subscription(Clock, '/clock', self.clock.append, 1000)
        node.create_subscription(JointState, '/gripper/joint_states', self.joints.append, 1000)

    def clear(self):
        """Forget everything received so far."""
        for items in (self.states, self.contacts, self.motor):
            items.clear()


@pytest.fixture(scope='module')
def shared_gripper(module_ros_domain_id):
    """
    Yield a client of the module's bring-up; check that the bring-up stops cleanly after.

    The tests share it: each spawns its own part and leaves the driver idle, with the default
    parameters.
    """
    bringup = BringupProcess(real_time_factor=0.0, discovery_wait=0.0).start()
    try:
        with client_session('test_client') as client:
            assert client.wait_for_driver(30.0), bringup.log()
            client.recorder = Recorder(client.node)
            yield client
    finally:
        code = bringup.stop()
    assert code == 0, f'bring-up exited with {code}:\n{bringup.log()}'
    assert not bringup.alive()


@pytest.fixture
def gripper(shared_gripper):
    """Yield the shared client; after the test, stop, so a test failed mid-grasp leaves none."""
    yield shared_gripper
    assert shared_gripper.trigger('stop').success


def stamp_key(message):
    return message.header.stamp.sec * 10**9 + message.header.stamp.nanosec


def assert_motor_cut(client, before, result):
    """
    Check that the motor command went to 0 V one control tick after the grasp ended.

    ``before`` is the newest motor state received when the request was sent (a stamp key);
    under load the received samples lag the driver by a few ticks, so the reference is the later
    of it and the tick the driver ended the grasp on (the result's final state).

    The tick in flight when the request came may still show the old voltage. From the next tick
    on, the applied voltage falls: with 0 V commanded, the driver's current limiter only lets
    the spinning motor brake at the limit (the applied voltage follows the back-EMF down), so
    it decays to 0 V and stays there; with any voltage still commanded it would not fall.
    """
    recorder = client.recorder
    before = max(before, stamp_key(result.final_state))
    # The recorder holds the module's samples (tens of thousands at factor 0): each look reads
    # only those received since the last, or the looks, one per callback, fall behind.
    later, looked = [], [0]

    def after_request():
        new = recorder.motor[looked[0]:]
        looked[0] += len(new)
        later.extend(message for message in new if stamp_key(message) > before)
        return later
    assert client.spin_until(lambda: len(after_request()) > 16, 30.0), len(later)
    after = [message.voltage for message in sorted(later, key=stamp_key)]
    falling = after[1:12]
    assert all(b <= a + 1e-9 for a, b in zip(falling, falling[1:])), after[:12]
    assert all(voltage == 0.0 for voltage in after[12:]), after[:16]


def grasp_until_stage(client, goal, stage, timeout=20.0):
    """Send a goal and spin until the feedback reports ``stage`` (or more); return the handle."""
    seen = []
    handle = client.send_grasp(goal, lambda feedback: seen.append(feedback.state.stage))
    assert client.spin_until(lambda: seen and max(seen) >= stage, timeout), seen
    return handle


#: Where each preset is placed: Table I's 30 mm, P at 10 mm (with joint B free the contact link
#: rolls P over before S from 20 mm on: docs/sim/adaptive.md, Table I).
PLACEMENT = {'T1': 0.03, 'T2': 0.03, 'C': 0.03, 'P': 0.01}


@pytest.mark.parametrize('part', ['T1', 'T2', 'C', 'P'])
def test_grasp_each_preset_stages_and_ranks(gripper, part):
    recorder = gripper.recorder
    assert gripper.spawn(preset_part(part), PLACEMENT[part]).success
    # the spawn's idle state is out before the grasp starts
    assert gripper.spin_until(lambda: recorder.states and
                              recorder.states[-1].stage == STAGE.STAGE_IDLE, 10.0)
    recorder.clear()
    feedback = []
    result = gripper.grasp(make_goal(preset_part(part), 'basic', timeout=10.0), feedback.append,
                           timeout=120)
    assert result.success, result.message
    assert result.error_code == RESULT.ERROR_NONE
    assert 0.0 < result.location_time <= result.total_time
    assert result.final_state.stage in (STAGE.STAGE_LOCATED, STAGE.STAGE_CLAMPED)
    assert feedback and all(item.elapsed >= 0.0 for item in feedback)

    # the grasp's states: from its start to the state it ended on (the clamp then holds)
    end = stamp_key(result.final_state)
    assert gripper.spin_until(
        lambda: any(stamp_key(state) >= end for state in recorder.states), 5.0)
    states = [state for state in recorder.states
              if state.stage != STAGE.STAGE_IDLE and stamp_key(state) <= end]
    assert all(state.source == 'contacts' for state in states)
    # a locating_state for every contacts sample of the grasp
    # (the samples before the first recorded state may have been answered before clear())
    first = min(stamp_key(state) for state in recorder.states)
    grasp_contacts = {stamp_key(message) for message in recorder.contacts
                      if first <= stamp_key(message) <= end}
    gripper.spin_until(
        lambda: grasp_contacts <= {stamp_key(state) for state in recorder.states}, 3.0)
    answered = {stamp_key(state) for state in recorder.states}
    assert len(grasp_contacts) > 20 and grasp_contacts <= answered
    # the stages in order, without going back
    stages = [state.stage for state in states]
    firsts = [stages.index(stage) for stage in sorted(set(stages))]
    assert firsts == sorted(firsts), stages
    assert STAGE.STAGE_APPROACH in stages and STAGE.STAGE_LOCATING in stages
    # rank 5 while locating: one free motion, the slide toward S (a contact may flicker for a
    # sample). The simulated cylinder is a 12-sided prism on a narrow flat: both edges of the
    # flat (rank 5) or one line, about which it may roll (rank 4).
    expected = (4, 5) if part == 'C' else (5,)
    sliding = [state.rank for state in states
               if state.stage == STAGE.STAGE_LOCATING and state.rank < 6]
    assert sliding and max(set(sliding), key=sliding.count) in expected, sliding
    # full rank once located: LOCATED (and CLAMPED) are entered at rank 6, or, for the
    # cylinder, at rank 5 with its free turn about its own axis (from the goal's radius)
    entered = [(now.rank, now.dof) for before, now in zip(states, states[1:])
               if now.stage >= STAGE.STAGE_LOCATED and now.stage != before.stage]
    full = {(6, 0), (5, 1)} if part == 'C' else {(6, 0)}
    assert entered and all(rank in full for rank in entered), entered

    # the part stays held: LOCATED or CLAMPED until release
    def held_states():
        return [state.stage for state in recorder.states if stamp_key(state) > end]
    assert gripper.spin_until(lambda: len(held_states()) >= 5, 5.0)
    after = held_states()
    assert all(stage in (STAGE.STAGE_LOCATED, STAGE.STAGE_CLAMPED) for stage in after), after

    released = gripper.trigger('release', timeout=30.0)
    assert released.success, released.message
    # open, the motor at 0 V: the unpowered linkage then creeps back a little on its springs
    # (about 0.04 rad/s) until the loop stops stepping it, SETTLE_LIMIT after the cut
    assert gripper.spin_until(lambda: recorder.motor[-1].voltage == 0.0, 20.0)
    assert abs(recorder.motor[-1].position) < 0.1 + 0.05 * SETTLE_LIMIT


def test_locate_service_and_diagnostics(gripper):
    assert gripper.spawn(preset_part('T1'), 0.03).success
    response = gripper.locate(make_goal(preset_part('T1'), timeout=10.0), timeout=120.0)
    assert response.success, response.message
    assert response.error_code == RESULT.ERROR_NONE
    assert 0.0 < response.location_time <= response.total_time
    assert response.final_state.stage >= STAGE.STAGE_LOCATED
    recorder = gripper.recorder

    def values():
        return {item.key: item.value for item in recorder.diagnostics[-1].status[0].values}
    assert gripper.spin_until(lambda: recorder.diagnostics and int(values()['grasps']) >= 1,
                              5.0)
    status = recorder.diagnostics[-1].status[0]
    assert status.name.endswith('gripper_driver')
    # simulation as fast as possible: /clock is published and the stamps follow it
    clock = [message.clock.sec * 10**9 + message.clock.nanosec for message in recorder.clock]
    assert len(clock) > 10 and clock == sorted(clock)
    assert stamp_key(recorder.motor[-1]) <= clock[-1] + 10**9
    joints = recorder.joints[-1]
    assert 'joint_b' in joints.name and len(joints.position) == len(joints.name)
    for key in ('motor_current', 'motor_voltage', 'fault', 'grasps_succeeded',
                'control_overruns'):
        assert key in values()


@pytest.mark.parametrize('goal, words', [
    (make_goal(Part(preset='Q')), 'preset'),
    (make_goal(Part(shape=Part.SHAPE_CYLINDER, radius=-0.01)), 'radius'),
    (make_goal(Part(shape=Part.SHAPE_CYLINDER, radius=0.3)), 'stroke'),
    (make_goal(Part(preset='C'), timeout=-1.0), 'timeout'),
    # a timeout past the maximum is refused where the driver takes it, not run detached
    (make_goal(Part(preset='C'), timeout=4.7e9), 'timeout 4.7e+09 s exceeds the driver maximum'),
    (make_goal(Part(preset='C'), max_current=1e6), 'max_current'),
    (Grasp.Goal(part=Part(preset='C'), scheme=7), 'scheme'),
    (make_goal(Part(shape=Part.SHAPE_CYLINDER, radius=1e-300, length=0.04)), 'radius'),
])
def test_invalid_goals_are_aborted_with_a_reason(gripper, goal, words):
    handle = gripper.send_grasp(goal)
    result = gripper.grasp_result(handle, timeout=10.0)
    assert not result.success
    assert result.error_code == RESULT.ERROR_INVALID_GOAL
    assert words in result.message
    assert handle.status == 6  # GoalStatus.STATUS_ABORTED
    # the node is still up and answers
    assert gripper.trigger('reset').success


def test_a_spawn_of_a_part_too_small_is_refused_and_the_driver_goes_on(gripper):
    tiny = Part(shape=Part.SHAPE_CYLINDER, radius=1e-300, length=0.04)
    answer = gripper.spawn(tiny, 0.03)
    assert not answer.success and 'radius' in answer.message
    answer = gripper.spawn(preset_part('T1'), 0.5)
    assert not answer.success and 'offset' in answer.message
    assert gripper.spawn(preset_part('T1'), 0.03).success
    assert gripper.grasp(make_goal(preset_part('T1'), timeout=10.0), timeout=60.0).success


def test_busy_then_cancel_cuts_the_motor(gripper):
    recorder = gripper.recorder
    assert gripper.spawn(preset_part('T1'), 0.04).success
    first = grasp_until_stage(gripper, make_goal(preset_part('T1'), timeout=60.0),
                              STAGE.STAGE_APPROACH)
    second = gripper.grasp(make_goal(preset_part('T1')), timeout=10.0)
    assert second.error_code == RESULT.ERROR_BUSY and 'already running' in second.message
    assert gripper.spin_until(lambda: recorder.motor and recorder.motor[-1].voltage > 0.0, 10.0)
    before = max(stamp_key(message) for message in recorder.motor)
    assert gripper.cancel(first).return_code == 0
    result = gripper.grasp_result(first, timeout=10.0)
    assert result.error_code == RESULT.ERROR_CANCELED and not result.success
    assert first.status == 5  # GoalStatus.STATUS_CANCELED
    assert_motor_cut(gripper, before, result)


def test_stop_ends_the_grasp_and_cuts_the_motor(gripper):
    recorder = gripper.recorder
    # a first stop while idle: the service's reply path is discovered before the one timed
    assert gripper.trigger('stop').success
    # A grasp at factor 0 can end on its own between the sample seen and the stop's arrival (a
    # loaded machine delays the test, not the simulation): then it was not the case under test,
    # and the grasp runs again (at most three times).
    for _attempt in range(3):
        assert gripper.spawn(preset_part('P'), 0.04).success
        handle = grasp_until_stage(gripper, make_goal(preset_part('P'), timeout=60.0),
                                   STAGE.STAGE_APPROACH)
        # the feedback can overtake the motor topic: wait for a sample of the drive running
        assert gripper.spin_until(lambda: recorder.motor and recorder.motor[-1].voltage > 0.0,
                                  10.0)
        before = max(stamp_key(message) for message in recorder.motor)
        stopped = gripper.trigger('stop')
        result = gripper.grasp_result(handle, timeout=10.0)
        assert stopped.success, stopped.message
        if 'grasp aborted' in stopped.message:
            break
        assert result.error_code != RESULT.ERROR_STOPPED, (stopped.message, result.message)
    assert 'grasp aborted' in stopped.message
    assert result.error_code == RESULT.ERROR_STOPPED and not result.success
    assert_motor_cut(gripper, before, result)


def parameter(name, value):
    if isinstance(value, str):
        return Parameter(name=name, value=ParameterValue(type=ParameterType.PARAMETER_STRING,
                                                         string_value=value))
    return Parameter(name=name, value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE,
                                                     double_value=value))


def test_invalid_parameters_are_refused(gripper):
    client = gripper.node.create_client(SetParameters, '/gripper/gripper_driver/set_parameters')
    cases = [(parameter('goal_policy', 'sometimes'),
              "goal_policy must be one of reject, preempt, got 'sometimes'"),
             (parameter('max_current', -1.0), 'max_current out of range Min: 0.05'),
             (parameter('default_current', 50.0), 'default_current 50 A exceeds max_current'),
             (parameter('feedback_rate', math.nan), 'feedback_rate out of range Min: 20.0'),
             (parameter('control_rate', 300.0), 'read-only parameter: control_rate'),
             (parameter('', 1.0), "no parameter named ''")]
    for item, words in cases:
        response = gripper.call(client, SetParameters.Request(parameters=[item]))
        (outcome,) = response.results
        assert not outcome.successful, item.name
        assert words in outcome.reason, (item.name, outcome.reason)
    # a refused value changes nothing
    getter = gripper.node.create_client(GetParameters, '/gripper/gripper_driver/get_parameters')
    names = ['goal_policy', 'max_current', 'default_current', 'feedback_rate', 'control_rate']
    kept = gripper.call(getter, GetParameters.Request(names=names)).values
    assert [kept[0].string_value] + [value.double_value for value in kept[1:]] == [
        'reject', 10.0, 2.0, 25.0, 250.0]
    response = gripper.call(client, SetParameters.Request(
        parameters=[parameter('goal_policy', 'preempt')]))
    assert response.results[0].successful

    # goal_policy preempt: a new goal cancels the active grasp instead of being refused
    assert gripper.spawn(preset_part('P'), 0.04).success
    first = grasp_until_stage(gripper, make_goal(preset_part('P'), timeout=60.0),
                              STAGE.STAGE_APPROACH)
    second = gripper.send_grasp(make_goal(preset_part('P'), timeout=0.5))
    preempted = gripper.grasp_result(first, timeout=10.0)
    assert preempted.error_code == RESULT.ERROR_CANCELED and 'preempted' in preempted.message
    # the second grasp ran (not refused as busy) and ended on its own 0.5 s limit
    assert gripper.grasp_result(second, timeout=30.0).error_code == RESULT.ERROR_TIMEOUT
    response = gripper.call(client, SetParameters.Request(
        parameters=[parameter('goal_policy', 'reject')]))
    assert response.results[0].successful


def test_rigid_design_refuses_parts_outside_the_adaptivity_area(ros_domain_id):
    with BringupProcess(real_time_factor=0.0, ros_args=['-p', 'design:=rigid'],
                        discovery_wait=0.0) as bringup, \
            client_session('test_rigid') as client:
        assert client.wait_for_driver(30.0), bringup.log()
        # R = 18 mm at a = 30 mm (the default offset) lies above the line (16) of Fig. 6
        large = Part(shape=Part.SHAPE_CYLINDER, radius=0.018, length=0.038)
        result = client.grasp(make_goal(large), timeout=10.0)
        assert result.error_code == RESULT.ERROR_OUTSIDE_ADAPTIVITY_AREA, result.message
        assert 'adaptivity area' in result.message
        # ... and R = 18 mm at a = 0 lies inside it: the same part then gets past the check
        assert client.spawn(large, 0.0).success
        small = Part(shape=Part.SHAPE_CYLINDER, radius=0.008, length=0.038)
        result = client.grasp(make_goal(small, 'joint_b_fixed'), timeout=10.0)
        assert result.error_code == RESULT.ERROR_INVALID_GOAL and 'joint B' in result.message
        handle = grasp_until_stage(client, make_goal(large, timeout=30.0),
                                   STAGE.STAGE_APPROACH)
        assert client.trigger('stop').success
        result = client.grasp_result(handle, timeout=10.0)
        assert result.error_code == RESULT.ERROR_STOPPED, result.message
        assert not bringup.log().count('Traceback')
