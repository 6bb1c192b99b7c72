"""
Configuration as ROS users give it, and what the driver names after it, across processes.

One bring-up in the namespace /left with a joint prefix and its own frame: edited copies of the
shipped parameter files apply there, integers are taken for doubles, a node-qualified ``-p``
follows the namespace; robot_description, joint_states and the markers carry the names.
"""

import math
from pathlib import Path
from xml.etree import ElementTree

from adaptive_gripper.cli.bringup_process import BringupProcess
from adaptive_gripper.ros.client import client_session, make_goal, preset_part
from adaptive_gripper.ros.description import joint_limits
from adaptive_gripper_interfaces.msg import LocatingState, MotorState
from diagnostic_msgs.msg import DiagnosticArray
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from rclpy.action import get_action_names_and_types
from rclpy.qos import DurabilityPolicy, QoSProfile
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from test_ros_launch import get_parameters
from visualization_msgs.msg import MarkerArray

TOP = Path(__file__).resolve().parents[1]


def edited(name: str, folder: Path, changes: dict) -> Path:
    """Write a copy of the shipped ``config/<name>.yaml`` with some lines' values changed."""
    lines = []
    for line in (TOP / 'config' / f'{name}.yaml').read_text().splitlines():
        key = line.split(':', 1)[0].strip()
        if key in changes and not line.lstrip().startswith('#'):
            indent = line[:len(line) - len(line.lstrip())]
            line = f'{indent}{key}: {changes.pop(key)}'
        lines.append(line)
    assert not changes, f'not in {name}.yaml: {changes}'
    path = folder / f'{name}.yaml'
    path.write_text('\n'.join(lines) + '\n')
    return path


@pytest.fixture(scope='module')
def left(module_ros_domain_id, tmp_path_factory):
    """Yield a client of a bring-up under /left from edited copies of both shipped files."""
    folder = tmp_path_factory.mktemp('config')
    # an integer for a double in the file (close_voltage: 11), as users write it
    driver_file = edited('gripper_driver', folder, {
        'default_current': '1.5', 'close_voltage': '11', 'joint_prefix': 'left_',
        'frame_id': 'left_gripper'})
    estimator_file = edited('locating_estimator', folder, {'confirm_time': '0.03',
                                                           'min_force': '0'})
    bringup = BringupProcess(real_time_factor=None, ros_args=[
        '-r', '__ns:=/left', '--params-file', str(driver_file), '--params-file',
        str(estimator_file), '-p', 'sim.real_time_factor:=0', '-p', 'idle_rate:=20',
        '-p', 'max_current:=7'], discovery_wait=0.0).start()
    try:
        with client_session('config_test', namespace='/left') as client:
            assert client.wait_for_driver(30.0), bringup.log()
            yield client
    finally:
        code = bringup.stop()
    assert code == 0, bringup.log()


def test_edited_shipped_files_apply_in_another_namespace(left):
    values = get_parameters(left, '/left/gripper_driver', [
        'default_current', 'close_voltage', 'sim.real_time_factor', 'idle_rate',
        'max_current', 'joint_prefix'])
    assert values == {'default_current': 1.5, 'close_voltage': 11.0,
                      'sim.real_time_factor': 0.0, 'idle_rate': 20.0, 'max_current': 7.0,
                      'joint_prefix': 'left_'}
    assert get_parameters(left, '/left/locating_estimator', ['confirm_time', 'min_force']) == {
        'confirm_time': 0.03, 'min_force': 0.0}
    # without control_msgs (as here) the driver serves its own action only
    actions = dict(get_action_names_and_types(left.node))
    assert '/left/grasp' in actions and '/left/gripper_cmd' not in actions


def test_an_integer_is_taken_for_a_double_at_run_time(left):
    service = left.node.create_client(SetParameters, '/left/gripper_driver/set_parameters')
    integer = ParameterValue(type=ParameterType.PARAMETER_INTEGER, integer_value=30)
    response = left.call(service, SetParameters.Request(
        parameters=[Parameter(name='feedback_rate', value=integer)]))
    assert response.results[0].successful, response.results[0].reason
    assert get_parameters(left, '/left/gripper_driver', ['feedback_rate']) == {
        'feedback_rate': 30.0}
    # a wrong type stays refused, with rclpy's reason
    response = left.call(service, SetParameters.Request(
        parameters=[Parameter(name='goal_policy', value=integer)]))
    assert not response.results[0].successful
    # a closing voltage above the design's 12 V supply is refused, and the value stays
    above = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=12.5)
    response = left.call(service, SetParameters.Request(
        parameters=[Parameter(name='close_voltage', value=above)]))
    assert not response.results[0].successful
    assert "above the drive's supply of 12 V" in response.results[0].reason
    assert get_parameters(left, '/left/gripper_driver', ['close_voltage']) == {
        'close_voltage': 11.0}


def test_names_follow_the_prefix_and_the_frame(left):
    node = left.node
    descriptions, joints, markers, states, diagnostics, motors = [], [], [], [], [], []
    latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    node.create_subscription(String, '/left/robot_description', descriptions.append, latched)
    node.create_subscription(JointState, '/left/joint_states', joints.append, 100)
    node.create_subscription(MarkerArray, '/left/locating_markers', markers.append, 100)
    node.create_subscription(LocatingState, '/left/locating_state', states.append, 1000)
    node.create_subscription(DiagnosticArray, '/diagnostics', diagnostics.append, 10)
    node.create_subscription(MotorState, '/left/motor_state', motors.append, 1000)
    assert left.spin_until(lambda: descriptions and joints, 20.0)
    robot = ElementTree.fromstring(descriptions[0].data)
    links = {link.get('name') for link in robot.iter('link')}
    names = {joint.get('name') for joint in robot.iter('joint')}
    assert 'left_gripper' in links and 'gripper' not in links
    assert all(link == 'left_gripper' or link.startswith('left_') for link in links)
    assert all(name.startswith('left_') for name in names)
    moving = {joint.get('name') for joint in robot.iter('joint') if joint.get('type') != 'fixed'}
    assert set(joints[-1].name) <= moving and 'left_joint_o' in joints[-1].name
    assert joints[-1].header.frame_id == 'left_gripper'

    limits = joint_limits(descriptions[0].data)
    assert left.spawn(preset_part('T1'), 0.03).success
    joints.clear()
    motors.clear()
    result = left.grasp(make_goal(preset_part('T1'), timeout=10.0), timeout=60.0)
    assert result.success, result.message
    end = stamp(result.final_state)
    assert left.spin_until(lambda: markers and joints and stamp(joints[-1]) > end, 10.0)
    assert all(marker.header.frame_id == 'left_gripper' for marker in markers[-1].markers)
    assert states[-1].header.frame_id == 'left_gripper'
    motor = list(joints[-1].name).index('left_joint_o')
    for message in joints:
        assert len(message.effort) == len(message.name)
        for name, position in zip(message.name, message.position):
            lower, upper = limits[name]
            assert lower <= position <= upper, (name, position)
    # the motor joint's effort is the measured current's torque at the output, eta N Kt i
    # (the design's drive), the passive joints' unmeasured (nan)
    currents = {stamp(message): message.current for message in motors}
    pairs = [(message.effort, currents[stamp(message)]) for message in joints
             if stamp(message) in currents]
    assert len(pairs) > 20
    for effort, current in pairs:
        assert effort[motor] == pytest.approx(0.7 * 750 * 0.02 * current, rel=1e-9, abs=1e-12)
        assert all(math.isnan(value) for index, value in enumerate(effort) if index != motor)
    assert max(current for _, current in pairs) > 1.0
    # opened and left to settle (the unpowered linkage creeps on its springs) until idle: the
    # simulation then holds still, and so every velocity is 0
    assert left.trigger('release', timeout=30.0).success
    assert left.spin_until(lambda: mode(diagnostics) == 'idle', 20.0), mode(diagnostics)
    # The settling's last messages may still be on their way (one writer: they come first);
    # from the first still one on, every one is still.
    joints.clear()

    def still(message) -> bool:
        return all(value == 0.0 for value in message.velocity)
    assert left.spin_until(lambda: sum(map(still, joints)) >= 3, 10.0), joints[-1:]
    first = next(index for index, message in enumerate(joints) if still(message))
    assert all(still(message) for message in joints[first:]), joints[-1]


def stamp(message) -> int:
    """Return a message's header stamp in ns."""
    return message.header.stamp.sec * 10**9 + message.header.stamp.nanosec


def mode(diagnostics: list) -> str:
    """Return the driver's mode in the latest diagnostics ('' before any)."""
    for array in reversed(diagnostics):
        for status in array.status:
            if status.name.endswith('gripper_driver'):
                return {item.key: item.value for item in status.values}.get('mode', '')
    return ''
