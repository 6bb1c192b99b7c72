"""
MoveIt's gripper interface: control_msgs GripperCommand and ParallelGripperCommand on the driver.

The bring-up and a client of the two actions (test/gripper_command_client.py, as MoveIt's
simple controller manager drives a gripper) run in processes of their own with the control_msgs
test double on their path (test/gripper_command_env.py); this process has no control_msgs.
"""

import json
import subprocess
import sys

from adaptive_gripper.cli.bringup_process import BringupProcess
from adaptive_gripper.control.modes import OPEN_ANGLE
from adaptive_gripper.nodes.gripper_command import closes, ran_into_stall
from adaptive_gripper_interfaces.action import Grasp
from gripper_command_env import control_msgs_prefix, environment
import pytest

CLIENT = [sys.executable, __file__.replace('test_gripper_command.py', 'gripper_command_client.py')]
RESULT = Grasp.Result
# the design file's drive: eta N Kt, the output torque per ampere
TORQUE_PER_AMP = 0.7 * 750 * 0.02


def test_gripper_command_semantics_of_positions_and_stalls():
    assert not closes(0.0) and not closes(OPEN_ANGLE) and closes(OPEN_ANGLE + 1e-3)
    assert closes(1.2)
    stalled = Grasp.Result(success=False, error_code=RESULT.ERROR_STALLED, total_time=2.0)
    no_contact = Grasp.Result(success=False, error_code=RESULT.ERROR_OUTSIDE_ADAPTIVITY_AREA,
                              total_time=1.0)
    refused = Grasp.Result(success=False, error_code=RESULT.ERROR_OUTSIDE_ADAPTIVITY_AREA)
    timeout = Grasp.Result(success=False, error_code=RESULT.ERROR_TIMEOUT, total_time=30.0)
    assert ran_into_stall(stalled) and ran_into_stall(no_contact)
    assert not ran_into_stall(refused) and not ran_into_stall(timeout)
    assert not ran_into_stall(Grasp.Result(success=True))


@pytest.fixture(scope='module')
def control_msgs():
    """Return the prefix of the control_msgs double (built once, then kept)."""
    return control_msgs_prefix()


def run_commands(env: dict, commands: list) -> list:
    """Run the client with ``commands``; return its outcome per command."""
    done = subprocess.run([*CLIENT, '/gripper', json.dumps(commands)], env=env,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return [json.loads(line) for line in done.stdout.splitlines()]


@pytest.mark.slow
def test_gripper_command_closes_by_grasping_and_opens_by_releasing(ros_domain_id,
                                                                   control_msgs):
    env = environment(control_msgs)
    bringup = BringupProcess(real_time_factor=0.0, discovery_wait=0.0)
    bringup.env = env
    with bringup:
        outcomes = run_commands(env, [
            {'action': 'spawn', 'part': 'T1', 'offset': 0.03},
            {'action': 'single', 'position': 1.0, 'max_effort': 0.0},
            {'action': 'single', 'position': 0.0, 'max_effort': 0.0},
            # 0.05 A is below the motor's friction: it stalls where it is
            {'action': 'spawn', 'part': 'T1', 'offset': 0.03},
            {'action': 'single', 'position': 1.0, 'max_effort': 0.05},
            {'action': 'single', 'position': 1.0, 'max_effort': -1.0},
            {'action': 'spawn', 'part': 'T1', 'offset': 0.03},
            {'action': 'parallel', 'name': ['joint_o'], 'position': [1.2], 'effort': [3.0]},
            {'action': 'parallel', 'name': ['finger'], 'position': [1.2]},
            {'action': 'parallel', 'name': [], 'position': [0.0]}])
        log = bringup.log()
    assert all(line['spawned'] for line in outcomes if 'spawned' in line)
    close, opened, tiny, refused, parallel, wrong_joint, parallel_open = [
        line for line in outcomes if 'spawned' not in line]
    assert bringup.process.returncode == 0, log
    # closing: a grasp of the configured part (T1), located: succeeded, at the part's angle
    assert close['status'] == 'succeeded' and close['reached_goal'] and not close['stalled']
    assert OPEN_ANGLE < close['position'] < 1.2 and close['feedback'] > 0
    assert close['effort'] > 0.0
    assert opened['status'] == 'succeeded' and opened['reached_goal']
    # the angle when the result was built: the unpowered linkage creeps on a little
    assert opened['position'] < OPEN_ANGLE + 0.02 and not opened['stalled']
    # a current limit the motor cannot move at: stalled short of the goal, aborted
    assert tiny['status'] == 'aborted' and tiny['stalled'] and not tiny['reached_goal']
    assert tiny['position'] < OPEN_ANGLE
    assert tiny['effort'] == pytest.approx(0.0, abs=TORQUE_PER_AMP * 0.05 * 1.01)
    # a goal the driver refuses: aborted, nothing ran (not a stall)
    assert refused['status'] == 'aborted' and not refused['stalled']
    assert 'max_current must be finite and >= 0 A' in log
    # ParallelGripperCommand: the motor joint by name, effort[0] the current limit
    assert parallel['status'] == 'succeeded' and parallel['reached_goal']
    assert parallel['name'] == ['joint_o'] and OPEN_ANGLE < parallel['position'][0] < 1.2
    assert parallel['effort'][0] <= TORQUE_PER_AMP * 3.0 * 1.01 and parallel['feedback'] > 0
    assert wrong_joint['status'] == 'aborted' and 'needs a position for joint_o' in log
    assert parallel_open['status'] == 'succeeded'
    assert parallel_open['position'][0] < OPEN_ANGLE + 0.02
