"""
``sim/inject_fault`` through ROS: a bring-up in a child process, the test a client (two processes).

Each injected fault ends a running grasp with its own error code and a message within 0.2 s of
simulated time, leaves the motor at 0 V, shows on motor_state and /diagnostics, and ``reset``
recovers: the next grasp succeeds. The fault is armed before the grasp (``after``): it lands 0.2 s
into it, however fast the simulation runs (at factor 0 a grasp can end before a request sent
during it arrives).

A success is true when it is answered, and the held state after it is live: the grasp answers
only after every sample of its confirmation window was located (on S at full rank); a part
pulled out of the held grasp (``part_slip``) leaves LOCATED at once and shows on /diagnostics.
"""

import re

from adaptive_gripper.cli.bringup_process import BringupProcess
from adaptive_gripper.ros.client import client_session, make_goal, preset_part
from adaptive_gripper.ros.conversions import seconds
from adaptive_gripper_interfaces.action import Grasp
from adaptive_gripper_interfaces.msg import LocatingState, MotorState
from adaptive_gripper_interfaces.srv import InjectFault
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
import pytest

RESULT = Grasp.Result
# The executor's confirmation window (GraspConfig.settle_time), s of backend time.
WINDOW = 0.1
FAULTS = [
    (InjectFault.Request.FAULT_MOTOR_STALL, RESULT.ERROR_MOTOR_STALL, 'rotor is blocked'),
    (InjectFault.Request.FAULT_ENCODER_LOSS, RESULT.ERROR_ENCODER_LOST, 'encoder lost'),
    (InjectFault.Request.FAULT_POWER_LOSS, RESULT.ERROR_POWER_LOST, 'power lost'),
    (InjectFault.Request.FAULT_PART_SLIP, RESULT.ERROR_PART_LOST, 'part slipped'),
    (InjectFault.Request.FAULT_BACKEND_EXCEPTION, RESULT.ERROR_HARDWARE,
     'injected backend exception'),
    (InjectFault.Request.FAULT_STUCK_TICK, RESULT.ERROR_CONTROL_STUCK, 'control tick stuck'),
]


@pytest.fixture(scope='module')
def client(module_ros_domain_id):
    """Yield a client of one bring-up at real-time factor 0 for the module."""
    bringup = BringupProcess(real_time_factor=0.0, discovery_wait=0.0).start()
    try:
        with client_session('fault_client') as client:
            assert client.wait_for_driver(30.0), bringup.log()
            client.motor = []
            client.diagnostics = []
            client.states = []
            client.node.create_subscription(MotorState, '/gripper/motor_state',
                                            client.motor.append, 1000)
            client.node.create_subscription(LocatingState, '/gripper/locating_state',
                                            client.states.append, 10000)
            client.node.create_subscription(DiagnosticArray, '/diagnostics',
                                            client.diagnostics.append, 10)
            yield client
    finally:
        code = bringup.stop()
    assert code == 0, f'bring-up exited with {code}:\n{bringup.log()}'


def test_an_unknown_fault_is_refused_in_words_and_the_driver_goes_on(client):
    answer = client.inject_fault('meteor')
    assert not answer.success and 'motor_stall' in answer.message
    answer = client.inject_fault('stuck_tick', duration=-1.0)
    assert not answer.success and 'duration' in answer.message
    answer = client.inject_fault('stuck_tick', duration=-1.0, after=0.2)
    assert not answer.success and 'duration' in answer.message
    answer = client.inject_fault('power_loss', after=float('nan'))
    assert not answer.success and 'after' in answer.message
    assert client.trigger('reset').success


@pytest.mark.parametrize('fault, code, words', FAULTS)
def test_each_fault_ends_the_grasp_with_its_code_and_reset_recovers(client, fault, code, words):
    assert client.trigger('reset').success
    # This test's samples only: a look over the module's would fall behind the callbacks.
    client.motor.clear()
    assert client.spawn(preset_part('P'), 0.03).success
    answer = client.inject_fault(fault, after=0.2)
    assert answer.success and 'armed' in answer.message, answer.message
    handle = client.send_grasp(make_goal(preset_part('P')))
    result = client.grasp_result(handle, 30.0)
    assert result.error_code == code, result.message
    assert words in result.message and 'reset' in result.message
    # Injected 0.2 s into the grasp (backend time); ended within 0.2 s of it. An exception
    # ends the grasp in the very tick, before the tick's time is counted.
    assert 0.2 - 1e-6 <= result.total_time <= 0.4 + 1e-6, result.total_time
    ended = seconds(result.final_state.header.stamp)

    def faulted():
        # Samples from the tick the grasp ended on that show the fault: at factor 0 the
        # simulated clock stands still once nothing moves, so a motor that stopped in that tick
        # is sampled at its stamp from then on.
        return [m for m in client.motor if seconds(m.header.stamp) >= ended and m.fault]
    # The motor is cut: the applied voltage reaches 0 V and stays there; the fault shows.
    assert client.spin_until(lambda: any(m.voltage == 0.0 for m in faulted()), 10.0)
    assert client.spin_until(lambda: len(faulted()) > 10, 10.0)
    assert faulted()[-1].voltage == 0.0
    assert all(m.fault for m in client.motor if seconds(m.header.stamp) > ended)
    client.diagnostics.clear()
    assert client.spin_until(lambda: client.diagnostics, 5.0)
    values = {kv.key: kv.value for kv in client.diagnostics[-1].status[0].values}
    assert values['fault'] != 'none' and client.diagnostics[-1].status[0].level == b'\x02'
    refused = client.grasp(make_goal(preset_part('T1')), timeout=30.0)
    assert not refused.success and 'reset' in refused.message
    assert client.trigger('reset').success
    again = client.grasp(make_goal(preset_part('T1'), 'joint_b_fixed'), timeout=60.0)
    assert again.success, again.message
    assert client.trigger('release', 30.0).success


def test_a_part_jam_through_the_service_is_never_located_and_reset_frees_the_part(client):
    assert client.trigger('reset').success
    assert client.spawn(preset_part('T1'), 0.03).success
    answer = client.inject_fault(InjectFault.Request.FAULT_PART_JAM, after=0.2)
    assert answer.success and 'armed' in answer.message, answer.message
    client.states.clear()
    result = client.grasp(make_goal(preset_part('T1'), 'joint_b_fixed', timeout=3.0),
                          timeout=60.0)
    # Wedged 0.2 s into the closing, short of S: the drive reports nothing (no drive fault), and
    # the grasp ends on what its source sees, a stall or the time limit, never located.
    assert not result.success, result.message
    assert result.error_code in (RESULT.ERROR_STALLED, RESULT.ERROR_TIMEOUT), result.message
    assert not any(located(state) for state in client.states)
    assert result.final_state.distance_to_stop > 0.005, result.final_state.distance_to_stop
    # The contact link slid over the wedged part (the jaw is past it): after reset the jam is
    # gone, and the part placed again is located.
    assert client.trigger('reset').success
    assert client.spawn(preset_part('T1'), 0.03).success
    again = client.grasp(make_goal(preset_part('T1'), 'joint_b_fixed'), timeout=60.0)
    assert again.success, again.message
    assert client.trigger('release', 30.0).success


def located(state: LocatingState) -> bool:
    """Return whether the state's stage is LOCATED or CLAMPED."""
    return state.stage in (state.STAGE_LOCATED, state.STAGE_CLAMPED)


def window_before(client, result) -> list:
    """Return the locating states of the window that ends at the result's final state."""
    end = seconds(result.final_state.header.stamp)
    assert client.spin_until(lambda: any(seconds(s.header.stamp) >= end
                                         for s in client.states), 10.0)
    return [s for s in client.states if end - WINDOW - 1e-6 <= seconds(s.header.stamp) <= end]


def test_p_with_joint_b_fixed_at_40_mm_is_located_for_real_when_it_answers(client):
    assert client.trigger('reset').success
    assert client.spawn(preset_part('P'), 0.04).success
    client.states.clear()
    result = client.grasp(make_goal(preset_part('P'), 'joint_b_fixed'), timeout=60.0)
    if result.success:
        final = result.final_state
        assert located(final) and final.rank == 6, final
        assert final.distance_to_stop == 0.0 and final.dof == 0
        window = window_before(client, result)
        # One sample per control period (250 Hz) over the whole window, every one located.
        assert len(window) >= int(WINDOW * 250), len(window)
        assert all(located(s) and s.rank == 6 and s.distance_to_stop == 0.0
                   for s in window), [(s.stage_name, s.rank) for s in window]
    else:
        assert result.error_code in (RESULT.ERROR_PART_LOST, RESULT.ERROR_STALLED), result
        assert result.final_state.stage == result.final_state.STAGE_FAILED
    assert client.trigger('release', 30.0).success


def test_a_part_pulled_out_of_the_hold_leaves_located_at_once_and_shows(client):
    assert client.trigger('reset').success
    assert client.spawn(preset_part('T1'), 0.03).success
    result = client.grasp(make_goal(preset_part('T1')), timeout=60.0)
    assert result.success, result.message
    answered = seconds(result.final_state.header.stamp)
    # Held: live samples go on, located.
    assert client.spin_until(lambda: sum(seconds(s.header.stamp) > answered + 0.2
                                         for s in client.states) > 5, 10.0)
    held = [s for s in client.states if seconds(s.header.stamp) > answered]
    assert all(located(s) for s in held[:50])
    answer = client.inject_fault('part_slip')
    assert answer.success, answer.message
    injected = float(re.search(r'at t = ([0-9.]+) s', answer.message).group(1))

    def after() -> list:
        return [s for s in client.states if seconds(s.header.stamp) >= injected - 1e-6]
    assert client.spin_until(lambda: any(not located(s) for s in after()), 10.0)
    left = next(s for s in after() if not located(s))
    assert seconds(left.header.stamp) - injected <= 0.1 + 1e-6, (left.stage_name, injected)
    client.diagnostics.clear()
    assert client.spin_until(lambda: client.diagnostics, 5.0)
    status = client.diagnostics[-1].status[0]
    assert status.level == DiagnosticStatus.ERROR and 'part slipped' in status.message
    assert client.trigger('reset').success
