"""The driver loop and the stall rule without ROS: jobs, commands, modes, faults, determinism."""

import math
from types import SimpleNamespace

from adaptive_gripper.control.grasp import (ERROR_BUSY, ERROR_CANCELED, ERROR_HARDWARE,
                                            ERROR_INVALID_GOAL, ERROR_NONE,
                                            ERROR_OUTSIDE_ADAPTIVITY_AREA)
from adaptive_gripper.control.jobs import DriverSettings, GraspGoal
from adaptive_gripper.control.loop import DriverLoop
from adaptive_gripper.control.stall import StallDetector
from adaptive_gripper.locating.sources import factory
from adaptive_gripper.locating.stages import APPROACH, FAILED, IDLE, is_located, LOCATED, RELEASING
from adaptive_gripper.parts import make_part, preset
from adaptive_gripper.sim.backend import create_simulation
import pytest


def motor(position: float, limiting: bool = True) -> SimpleNamespace:
    return SimpleNamespace(position=position, limiting=limiting)


def test_stall_is_judged_by_progress_over_the_window_not_by_chattering_speed():
    detector = StallDetector(window=0.3, speed=0.02)
    # +-0.02 rad/s of chatter around a fixed angle (a jaw against its end stop)
    flags = [detector.update(k * 0.004, motor(1.2 + 0.0001 * (-1) ** k)) for k in range(100)]
    assert not any(flags[:74]) and all(flags[76:])
    detector.reset()
    # a motor turning steadily at 0.05 rad/s under the limit is not stalled
    assert not any(detector.update(k * 0.004, motor(0.05 * k * 0.004)) for k in range(200))
    # leaving the limit clears it at once
    assert not detector.update(1.0, motor(0.0, limiting=False))
    with pytest.raises(ValueError):
        StallDetector(window=0.0, speed=0.02)


@pytest.fixture(scope='module')
def gripper():
    sim = create_simulation('adaptive')
    yield sim
    sim.close()


def goal(part: str = 'T1', scheme: str = 'basic', timeout: float = 10.0) -> GraspGoal:
    return GraspGoal(part=preset(part), scheme=scheme, max_current=2.0, timeout=timeout)


def run_until(loop: DriverLoop, future, limit: int = 5000) -> list:
    outputs = []
    while not future.done() and limit:
        outputs.append(loop.tick())
        limit -= 1
    return outputs


def test_a_grasp_is_answered_after_its_last_sample_is_published_and_then_held(gripper):
    loop = DriverLoop(gripper, DriverSettings())
    loop.spawn(preset('T1'), 0.03)
    published = []
    future = loop.submit_grasp(goal())
    while not future.done():
        loop.tick(lambda output: published.append((output, future.done())))
    outcome = future.result()
    assert outcome.success and outcome.error_code == ERROR_NONE
    # the result's state is the last grasp sample, published before the answer
    assert published[-1][0].locating is outcome.final and not published[-1][1]
    assert all(output.grasp_sample for output, _ in published[1:])
    assert outcome.final.stage >= LOCATED and loop.mode == 'holding'
    # Held, the state is live: a new observation every tick, and the part stays located.
    held = [loop.tick().locating for _ in range(100)]
    assert len({id(state.observation) for state in held}) == len(held)
    assert [state.stamp for state in held] == sorted({state.stamp for state in held})
    assert all(is_located(state.stage) for state in held) and loop.hold_warning == ''
    opened = loop.release()
    run_until(loop, opened)
    assert opened.result() == 'jaws open'
    assert loop.locating.stage == IDLE


def test_a_held_part_knocked_off_the_stop_leaves_located_within_a_tenth_of_a_second(gripper):
    # No fault flag: only what the source observes says the part is no longer on S.
    loop = DriverLoop(gripper, DriverSettings())
    loop.spawn(preset('T1'), 0.03)
    future = loop.submit_grasp(goal())
    run_until(loop, future)
    assert future.result().success
    for _ in range(25):
        assert is_located(loop.tick().locating.stage)
    client, body = gripper.client, gripper.part_body
    position, orientation = client.getBasePositionAndOrientation(body)
    client.resetBasePositionAndOrientation(body, (position[0] + 0.01, *position[1:]),
                                           orientation)
    knocked = loop.state.stamp
    outputs = [loop.tick() for _ in range(50)]
    left = next(o for o in outputs if not is_located(o.locating.stage))
    assert left.state.stamp - knocked <= 0.1 + 1e-9, left.state.stamp - knocked
    assert 'no longer located' in loop.hold_warning


def test_idle_reads_without_stepping_so_a_later_grasp_is_the_same(gripper):
    loop = DriverLoop(gripper)
    results = []
    for idle_ticks in (0, 50):
        loop.spawn(preset('P'), 0.03)
        stamp = loop.state.stamp
        for _ in range(idle_ticks):
            assert not loop.tick().stepped
        assert loop.state.stamp == stamp
        future = loop.submit_grasp(goal('P', 'joint_b_fixed'))
        samples = [output.locating.stage for output in run_until(loop, future)]
        results.append((round(future.result().location_time / loop.settings.period), samples))
    assert results[0] == results[1]


@pytest.mark.parametrize('source', ['contacts', 'model'])
def test_the_states_between_grasps_name_the_loops_source(gripper, source):
    loop = DriverLoop(gripper, locator_factory=factory(source))
    assert loop.tick().locating.source == source
    loop.spawn(preset('T1'), 0.03)
    output = loop.tick()
    assert output.locating.stage == IDLE and output.locating.source == source
    future = loop.submit_grasp(goal('T1', 'joint_b_fixed'))
    outputs = run_until(loop, future)
    assert future.result().success
    assert outputs and {o.locating.source for o in outputs} == {source}


def test_busy_preempt_cancel_and_invalid_start(gripper):
    loop = DriverLoop(gripper)
    loop.spawn(preset('T2'), 0.03)
    first = loop.submit_grasp(goal('T2'))
    loop.tick()
    busy = loop.submit_grasp(goal('T2'))
    assert busy.done() and busy.result().error_code == ERROR_BUSY
    loop.settings = DriverSettings(goal_policy='preempt')
    second = loop.submit_grasp(goal('T2'))
    loop.tick()
    assert first.result().error_code == ERROR_CANCELED
    assert first.result().final.stage == FAILED
    assert loop.stop_active(ERROR_CANCELED, 'canceled by the test')
    run_until(loop, second)
    assert second.result().error_code == ERROR_CANCELED
    # the cancel cut the motor (the command; the applied voltage decays under the limiter)
    assert gripper.motor.voltage_command == 0.0 and loop.mode == 'settling'
    # a scheme the executor refuses: answered, nothing moves
    for _ in range(2000):
        if loop.mode == 'idle':
            break
        loop.tick()
    assert loop.mode == 'idle'
    before = gripper.state
    bad = loop.submit_grasp(GraspGoal(part=preset('T2'), scheme='nonsense', max_current=2.0,
                                      timeout=1.0))
    loop.tick()
    assert bad.result(0).error_code == ERROR_INVALID_GOAL and 'nonsense' in bad.result().message
    assert gripper.motor.voltage_command == 0.0 and loop.mode == 'idle'
    assert gripper.state.joint_positions == before.joint_positions


def test_out_of_reach_ends_soon_after_the_jaw_reaches_its_end(gripper):
    loop = DriverLoop(gripper)
    loop.spawn(make_part('C', radius=0.008), 0.11)
    future = loop.submit_grasp(GraspGoal(part=make_part('C', radius=0.008), scheme='basic',
                                         max_current=2.0, timeout=20.0))
    touched = set()
    for _ in range(10000):
        if future.done():
            break
        loop.tick()
        touched |= set(gripper.scene.contacts(gripper.part_body)['body'].tolist())
    outcome = future.result()
    # The contact link never touched it (the simulation's truth: the engine's contacts of the
    # part, every tick), so the grasp names no contact within reach, not a stall in contact.
    assert touched == {'guide', 'wall'}, touched
    assert [stage for _, stage in outcome.history] == [APPROACH, FAILED]
    assert outcome.error_code == ERROR_OUTSIDE_ADAPTIVITY_AREA, outcome.message
    assert 'no contact within reach' in outcome.message
    assert outcome.total_time < 5.0, outcome.message


def test_a_fault_in_the_tick_ends_the_grasp_latches_and_is_cleared_by_reset(gripper):
    loop = DriverLoop(gripper)
    loop.spawn(preset('T1'), 0.03)
    future = loop.submit_grasp(goal())
    for _ in range(20):
        loop.tick()
    original = gripper.read

    def broken(time, period):
        raise ZeroDivisionError('division by zero')
    gripper.read = broken
    try:
        output = loop.tick()
    finally:
        gripper.read = original
    assert output.locating.stage == FAILED
    outcome = future.result()
    assert outcome.error_code == ERROR_HARDWARE and 'ZeroDivisionError' in outcome.message
    assert 'ZeroDivisionError' in loop.fault
    assert gripper.motor.voltage_command == 0.0 and loop.mode == 'settling'
    refused = loop.submit_grasp(goal())
    assert refused.result().error_code == ERROR_HARDWARE and 'reset' in refused.result().message
    cleared = loop.reset()
    loop.tick()
    assert cleared.result() == 'faults cleared, motor at 0 V' and not loop.fault
    again = loop.submit_grasp(goal())
    run_until(loop, again)
    assert again.result().success


def test_release_during_a_grasp_ends_it_then_opens(gripper):
    loop = DriverLoop(gripper)
    loop.spawn(preset('T1'), 0.03)
    future = loop.submit_grasp(goal())
    for _ in range(30):
        loop.tick()
    opened = loop.release()
    loop.tick()
    assert not future.result().success and loop.locating.stage in (RELEASING, IDLE)
    run_until(loop, opened)
    assert opened.result() == 'jaws open'
    # Closed further, the jaws take a while to open. A release sent again while they open (by a
    # client that took its reply for lost) joins the opening: both are answered when open.
    # (The released part is placed again first: a goal for it as the opening left it is refused.)
    loop.spawn(preset('T1'), 0.03)
    loop.submit_grasp(goal())
    for _ in range(150):
        loop.tick()
    assert gripper.state.motor.position > 0.3
    opened = loop.release()
    loop.tick()
    assert loop.mode == 'opening' and not opened.done()
    again = loop.release()
    run_until(loop, opened)
    assert opened.result() == 'jaws open' and again.result(0) == 'jaws open'


def grasp_held(loop: DriverLoop, part: str = 'T1') -> None:
    """Spawn ``part`` and grasp it: the loop holds it afterwards."""
    loop.spawn(preset(part), 0.03)
    future = loop.submit_grasp(goal(part))
    run_until(loop, future)
    assert future.result().success and loop.mode == 'holding', future.result().message


def test_a_held_part_is_not_grasped_again_and_a_released_one_is_placed_first(gripper):
    loop = DriverLoop(gripper)
    grasp_held(loop)
    # held: a grasp from the clamp would only stall; the goal is refused and the hold goes on
    held = loop.submit_grasp(goal())
    loop.tick()
    assert held.result().error_code == ERROR_BUSY and 'release' in held.result().message
    assert loop.mode == 'holding' and loop.counts['refused'] == 1
    opened = loop.release()
    run_until(loop, opened)
    assert opened.result() == 'jaws open'
    # released: the opening moved it; the goal says so and the motor is not driven
    again = loop.submit_grasp(goal())
    loop.tick()
    outcome = again.result()
    assert outcome.error_code == ERROR_INVALID_GOAL and 'place it again' in outcome.message
    assert loop.mode != 'grasping' and loop.state.motor.voltage == 0.0
    # placed again, it is grasped as the first time; another part is placed by its goal
    loop.spawn(preset('T1'), 0.03)
    placed = loop.submit_grasp(goal())
    run_until(loop, placed)
    assert placed.result().success
    other = loop.submit_grasp(goal('T2'))
    run_until(loop, other)
    assert other.result().success and loop.in_gripper(preset('T2'))


def test_a_release_with_no_grasp_since_the_spawn_leaves_the_part_placed(gripper):
    loop = DriverLoop(gripper)
    loop.spawn(preset('T1'), 0.03)
    opened = loop.release()
    run_until(loop, opened)
    future = loop.submit_grasp(goal())
    run_until(loop, future)
    assert future.result().success


def test_on_a_drive_without_simulation_a_released_part_is_grasped_again():
    from adaptive_gripper.hardware.fake import FakeGripper
    loop = DriverLoop(FakeGripper())
    first = loop.submit_grasp(goal(timeout=1.0))
    run_until(loop, first, 2000)
    opened = loop.release()
    run_until(loop, opened, 5000)
    # the driver cannot know where a released part lies: the grasp runs (and says what it met)
    second = loop.submit_grasp(goal(timeout=1.0))
    run_until(loop, second, 2000)
    assert second.result().error != 'refused' and math.isfinite(second.result().start_stamp)


def test_an_internal_error_outside_the_tick_ends_the_grasp_and_latches(gripper):
    loop = DriverLoop(gripper)
    loop.spawn(preset('T1'), 0.03)
    future = loop.submit_grasp(goal())
    for _ in range(20):
        loop.tick()
    latched = loop.fail('OverflowError: timeout value is too large')
    loop.tick()
    assert latched.result().startswith('fault latched')
    outcome = future.result()
    assert outcome.error_code == ERROR_HARDWARE and 'OverflowError' in outcome.message
    assert loop.mode in ('settling', 'idle') and 'OverflowError' in loop.fault
    assert loop.state.motor.voltage == 0.0 or loop.mode == 'settling'
    refused = loop.submit_grasp(goal())
    assert refused.result().error_code == ERROR_HARDWARE
    cleared = loop.reset()
    loop.tick()
    assert cleared.done() and not loop.fault
