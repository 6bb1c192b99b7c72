"""
The RoboClaw backend through ROS: emulator and bring-up in child processes, the test a client.

``adaptive-gripper emulate roboclaw --lockstep RATE`` serves a pty whose motor is the simulated
gripper, its physics in lockstep with the driver's control cycles; the bring-up runs with
``backend:=roboclaw`` on that port and ``clock:=simulated`` at the same control rate. So the
grasps here do not depend on how busy the machine is. Line faults from the emulator end a
running grasp with ERROR_HARDWARE naming the port, the controller's motor is stopped or (hung
up) left where nothing moves it, and ``reset`` recovers once the line is back. The grasp to
success needs the sensorless (model) estimator: the RoboClaw senses no contacts.
"""

import re
from xml.etree import ElementTree

from adaptive_gripper.cli.bringup_process import BringupProcess
from adaptive_gripper.documents import read_document
from adaptive_gripper.files import config_path
from adaptive_gripper.ros.client import client_session, make_goal, preset_part
from adaptive_gripper.ros.description import design_description, joint_limits
from adaptive_gripper_interfaces.action import Grasp
from emulator_process import EmulatorProcess
import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from test_roboclaw import LENIENT
import yaml

RESULT = Grasp.Result
#: The rig's control rate, Hz (the rate recommended on a RoboClaw at 115200 baud).
RATE = 150.0


def start_rig(folder, part='T1', offset=0.03, real_time_factor=1.0):
    """
    Start the emulator in lockstep in ``folder`` and a RoboClaw bring-up on its port.

    The bring-up gets the test's lenient link timeouts (test_roboclaw.LENIENT): the emulator is
    a process of its own on a machine the suite loads, not a controller that answers within a
    millisecond.

    :return: (emulator, bring-up, port)
    """
    port = str(folder / 'roboclaw')
    config = folder / 'roboclaw.yaml'
    document = read_document(config_path('roboclaw.yaml'))
    document['roboclaw'].update(LENIENT)
    config.write_text(yaml.safe_dump(document))
    emulator = EmulatorProcess(port, ['--part', part, '--offset', repr(offset),
                                      '--lockstep', repr(RATE)]).start()
    bringup = BringupProcess(['-p', 'backend:=roboclaw', '-p', f'serial.port:={port}',
                              '-p', f'backend_config:={config}', '-p', f'control_rate:={RATE}',
                              '-p', 'clock:=simulated'],
                             real_time_factor=real_time_factor, discovery_wait=0.0).start()
    return emulator, bringup, port


def physics_time(status: str) -> float:
    """Return the emulator's physics time from its 'status:' line, s."""
    return float(re.search(r'physics at ([0-9.]+) s', status).group(1))


@pytest.fixture(scope='class')
def rig(module_ros_domain_id, tmp_path_factory):
    """
    Yield (client, emulator, port) of an emulator and a RoboClaw bring-up shared by a class.

    Each test leaves the line up, no fault latched and no grasp running.
    """
    emulator, bringup, port = start_rig(tmp_path_factory.mktemp('rig'))
    try:
        with client_session('roboclaw_client') as client:
            assert client.wait_for_driver(30.0), bringup.log()
            yield client, emulator, port
    finally:
        code = bringup.stop()
        emulator.stop()
    assert code == 0, f'bring-up exited with {code}:\n{bringup.log()}'


def running_grasp(client, part='T1', scheme='basic'):
    """
    Send a goal and spin until its feedback shows it running; return the handle.

    The driver paces the simulated clock at real time, so T1's basic grasp runs for about
    1.7 s of wall time after this returns (longer on a busy machine, never shorter).
    """
    elapsed = []
    handle = client.send_grasp(make_goal(preset_part(part), scheme, timeout=20.0),
                               lambda feedback: elapsed.append(feedback.elapsed))
    running = client.spin_until(lambda: elapsed and elapsed[-1] >= 0.1, 20.0)
    assert running, client.grasp_result(handle, 10.0).message
    return handle


class TestOneRig:
    """The tests that share one rig (``rig`` is class-scoped)."""

    def test_no_simulation_services_on_the_serial_backend(self, rig):
        client, _, _ = rig

        # the driver's services come with its node's graph entry: once its stop service is listed,
        # the simulation's would be too
        def services():
            if ('gripper_driver', '/gripper') not in client.node.get_node_names_and_namespaces():
                return set()
            return {name for name, _ in client.node.get_service_names_and_types_by_node(
                'gripper_driver', '/gripper')}
        assert client.spin_until(lambda: '/gripper/stop' in services(), 10.0)
        listed = services()
        assert '/gripper/sim/spawn_part' not in listed
        assert '/gripper/sim/inject_fault' not in listed
        assert not client.spawn_client.service_is_ready()
        assert not client.inject_client.service_is_ready()

    def test_the_design_files_description_is_published_and_joint_states_stay_inside_it(
            self, rig):
        client, _, _ = rig
        node = client.node
        descriptions, joints = [], []
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        node.create_subscription(String, '/gripper/robot_description', descriptions.append,
                                 latched)
        node.create_subscription(JointState, '/gripper/joint_states', joints.append, 10)
        assert client.spin_until(lambda: descriptions and joints, 20.0)
        # The serial backend describes nothing itself: the URDF is the design file's, the one
        # the simulated driver publishes for the same design.
        assert descriptions[0].data == design_description('adaptive')
        robot = ElementTree.fromstring(descriptions[0].data)
        assert {'joint_o', 'joint_b', 'joint_f'} <= {j.get('name') for j in robot.iter('joint')}
        lower, upper = joint_limits(descriptions[0].data)['joint_o']
        assert list(joints[-1].name) == ['joint_o']
        assert lower <= joints[-1].position[0] <= upper

    @pytest.mark.parametrize('mode', ['drop', 'crc', 'hangup'])
    def test_a_line_fault_ends_the_grasp_with_error_hardware_and_reset_recovers(self, rig, mode):
        client, emulator, port = rig
        handle = running_grasp(client)
        emulator.line(mode)
        result = client.grasp_result(handle, 30.0)
        assert result.error_code == RESULT.ERROR_HARDWARE, result.message
        assert port in result.message and 'reset' in result.message
        # Ended by the fault, within the goal's 20 s of the driver's clock (in one process the
        # tick that meets the fault ends the grasp: test_roboclaw.py).
        assert 0.1 <= result.total_time < 20.0, result.total_time
        if mode == 'hangup':
            # No blind stop reaches a hung-up controller; in lockstep nothing moves its plant
            # without the host's cycles either.
            frozen = physics_time(emulator.status())
            client.spin_until(lambda: False, 0.3)
            assert physics_time(emulator.status()) == frozen
        else:
            # The backend's blind stop reached the controller.
            assert client.spin_until(lambda: 'duty M1 0 ' in emulator.status(), 10.0), (
                emulator.status())
        # While the fault is latched, goals are refused; reset fails while the line is down.
        refused = client.grasp(make_goal(preset_part('T1')), timeout=30.0)
        assert refused.error_code == RESULT.ERROR_HARDWARE and 'reset' in refused.message
        if mode == 'hangup':
            answer = client.trigger('reset', timeout=30.0)
            assert not answer.success and port in answer.message
        emulator.line('ok')
        assert client.trigger('reset', timeout=30.0).success
        assert 'duty M1 0 ' in emulator.status()
        handle = running_grasp(client)
        assert client.trigger('stop').success
        assert client.grasp_result(handle, 30.0).error_code == RESULT.ERROR_STOPPED


@pytest.mark.parametrize('part', ['T1', 'P'])
@pytest.mark.parametrize('scheme', ['basic', 'joint_b_fixed'])
def test_the_emulated_grasp_is_located_at_the_tick_of_the_simulation(ros_domain_id, tmp_path,
                                                                     part, scheme):
    """
    A grasp over ROS and the pty, in lockstep, against the same grasp in process.

    The RoboClaw has no contacts: only the sensorless estimator can locate (the driver's
    estimator source 'auto' picks the model for a backend without contact sensing). The
    references run in this process at the same control rate, same part and offset: the same
    grasp through the protocol in memory, which the emulated one must equal tick for tick at
    any load, and the simulation backend's, whose location time it must equal to the control
    tick (within one: the controller's units round what the model reads; docs/hardware).
    """
    from dataclasses import replace
    from adaptive_gripper.hardware.roboclaw_link import make_link, RoboClawConfig
    from adaptive_gripper.hardware.roboclaw import RoboClawGripper
    from adaptive_gripper.parts import preset
    from adaptive_gripper.sim.backend import create_simulation
    from adaptive_gripper.sim.roboclaw_device import DeviceTransport, RoboClawDevice
    from adaptive_gripper.experiments.run import driver_settings, run_grasp
    from test_roboclaw import run_lockstep_grasp
    settings = replace(driver_settings(), control_rate=RATE)
    simulation = create_simulation()
    plant = create_simulation()
    try:
        simulated = run_grasp(simulation, preset(part), scheme, offset=0.03, source='model',
                              settings=settings)
        plant.spawn_part(preset(part), 0.03)
        device = RoboClawDevice(plant, lockstep=settings.period)
        config = RoboClawConfig(port='memory://roboclaw')
        backend = RoboClawGripper(make_link(config, lambda: DeviceTransport(device)), config)
        backend.open()
        protocol = run_lockstep_grasp(backend, lambda: device.time, part, scheme, settings)
    finally:
        simulation.close()
        plant.close()
    located = simulated.success
    assert protocol[0] == located, simulated.message
    # With joint B free the motor shows no step at S: T1 ends stalled, unconfirmed, on both
    # paths. P meets S above its resting face and can turn about it, which the motor cannot
    # see: never located on the motor (full rank unconfirmed).
    assert located == (scheme == 'joint_b_fixed' and part != 'P'), simulated.message
    emulator, bringup, _ = start_rig(tmp_path, part, real_time_factor=0.0)
    try:
        with client_session('roboclaw_client') as client:
            assert client.wait_for_driver(30.0), bringup.log()
            result = client.grasp(make_goal(preset_part(part), scheme), timeout=120.0)
    finally:
        bringup.stop()
        emulator.stop()
    assert result.final_state.source == 'model'
    # Tick for tick the grasp through the protocol in this process, at any load.
    ticks = (round(result.location_time * RATE), round(result.total_time * RATE))
    assert (result.success, *ticks) == protocol[:3], result.message
    if not located:
        assert result.error_code == RESULT.ERROR_STALLED, result.message
        assert ('full rank unconfirmed' if part == 'P' else 'no sign of the stop S') \
            in result.message, result.message
        return
    assert abs(ticks[0] - round(simulated.location_time * RATE)) <= 1
    assert ticks[1] == round(simulated.sim_time * RATE)
