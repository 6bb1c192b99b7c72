"""
One grasp path: the same grasp in-process and through ROS, to the control tick, run after run.

The in-process runs are :func:`adaptive_gripper.experiments.run.run_grasp`; the ROS runs go through
the action of an ``adaptive-gripper bringup`` child process (its own ROS_DOMAIN_ID), whose every
``locating_state`` sample of the grasp is recorded. Compared: success, the location time and the
total time in control ticks, and the stage of every control sample.
"""

import math

from adaptive_gripper.cli.bringup_process import BringupProcess
from adaptive_gripper.experiments.run import driver_settings, run_grasp
from adaptive_gripper.parts import preset
from adaptive_gripper.ros.client import client_session, make_goal, preset_part
from adaptive_gripper.sim.backend import create_simulation
from adaptive_gripper_interfaces.msg import LocatingState
import pytest
from rclpy.qos import QoSProfile, ReliabilityPolicy

PARTS = ('T1', 'T2', 'C', 'P')
SCHEMES = ('basic', 'joint_b_fixed')
PERIOD = driver_settings().period
OFFSET = 0.03
HELD = (LocatingState.STAGE_LOCATED, LocatingState.STAGE_CLAMPED)
#: Table I's grasps the simulated gripper does not locate (docs/sim/adaptive.md, Table I): through
#: ROS they fail as they do in process, at the same tick.
NOT_LOCATED = {('P', 'basic'), ('P', 'joint_b_fixed')}


def ticks(seconds: float) -> int:
    """Return a duration in whole control ticks."""
    return round(seconds / PERIOD)


def signature(success: bool, location_time: float, total_time: float, stages: list) -> tuple:
    """Return what must agree between two runs of one grasp: outcome, times in ticks, stages."""
    return success, ticks(location_time), ticks(total_time), tuple(stages)


@pytest.fixture(scope='module')
def in_process() -> dict:
    """Return the in-process signature of every preset and scheme."""
    gripper = create_simulation('adaptive')
    try:
        runs = {}
        for part in PARTS:
            for scheme in SCHEMES:
                run = run_grasp(gripper, preset(part), scheme, OFFSET)
                runs[part, scheme] = signature(run.success, run.location_time or 0.0,
                                               run.sim_time, [stage for _, stage in run.samples])
        return runs
    finally:
        gripper.close()


class GraspThroughRos:
    """Spawns, grasps and records the locating_state samples of each grasp through ROS."""

    def __init__(self, client) -> None:
        """Subscribe (reliable, deep) to locating_state."""
        self.client = client
        self.states: list = []
        qos = QoSProfile(depth=5000, reliability=ReliabilityPolicy.RELIABLE)
        client.node.create_subscription(LocatingState, '/gripper/locating_state',
                                        self.states.append, qos)

    def grasp(self, part: str, scheme: str) -> tuple:
        """Grasp once; return the signature and the stages published after the result."""
        client = self.client
        assert client.spawn(preset_part(part), OFFSET).success
        # the spawn's idle state is out before the grasp starts
        assert client.spin_until(lambda: self.states and
                                 self.states[-1].stage == LocatingState.STAGE_IDLE, 10.0)
        self.states.clear()
        result = client.grasp(make_goal(preset_part(part), scheme, timeout=10.0), timeout=120.0)
        # every control sample of the grasp, up to the state the result reports
        end = result.final_state.header.stamp
        stamps = [state.header.stamp for state in self.states]
        assert client.spin_until(lambda: end in stamps or stamps.extend(
            state.header.stamp for state in self.states[len(stamps):]), 5.0)
        last = stamps.index(end)
        samples = [state for state in self.states[:last + 1]
                   if state.stage != LocatingState.STAGE_IDLE]
        # a few of the held states after the result, before the release
        assert client.spin_until(lambda: len(self.states) > last + 5, 5.0)
        after = [state.stage for state in self.states[last + 1:]]
        released = client.trigger('release', timeout=30.0)
        assert released.success, released.message
        return signature(result.success, result.location_time, result.total_time,
                         [state.stage for state in samples]), result, after


def bringup_session(real_time_factor: float, ros_args: 'list[str] | None' = None):
    """Yield a GraspThroughRos on a fresh bring-up; check that it stops cleanly."""
    bringup = BringupProcess(ros_args, real_time_factor=real_time_factor,
                             discovery_wait=0.0).start()
    try:
        with client_session('one_path_client') as client:
            assert client.wait_for_driver(30.0), bringup.log()
            yield GraspThroughRos(client)
    finally:
        code = bringup.stop()
    assert code == 0, f'bring-up exited with {code}:\n{bringup.log()}'


@pytest.fixture(scope='module')
def fast(module_ros_domain_id):
    """Yield a session on the module's bring-up at sim.real_time_factor 0 (grasps spawn)."""
    yield from bringup_session(0.0)


@pytest.fixture
def fast_model(ros_domain_id):
    """Yield a session on a bring-up at factor 0 whose estimator's source is the model."""
    yield from bringup_session(0.0, ['-p', 'source:=model'])


@pytest.fixture
def real_time(ros_domain_id):
    """Yield a session on a fresh bring-up at sim.real_time_factor 1 (its own domain)."""
    yield from bringup_session(1.0)


def test_each_preset_and_scheme_through_ros_is_the_in_process_grasp(in_process, fast):
    for part in PARTS:
        for scheme in SCHEMES:
            expected = in_process[part, scheme]
            assert expected[0] == ((part, scheme) not in NOT_LOCATED), (part, scheme)
            first, result, after = fast.grasp(part, scheme)
            assert first == expected, (part, scheme, result.message)
            again, _, _ = fast.grasp(part, scheme)
            assert again == expected, (part, scheme)


@pytest.mark.parametrize(('part', 'scheme'), [('T1', 'basic'), ('C', 'joint_b_fixed')])
def test_real_time_through_ros_is_the_in_process_grasp(in_process, real_time, part, scheme):
    signature_, result, _ = real_time.grasp(part, scheme)
    assert signature_ == in_process[part, scheme], result.message


def test_ten_cylinder_grasps_all_located_and_held(fast):
    for attempt in range(10):
        (success, *_), result, after = fast.grasp('C', 'basic')
        assert success and result.final_state.stage in HELD, (attempt, result.message)
        assert after and all(stage in HELD for stage in after), (attempt, after)


def test_the_model_source_through_ros_is_the_in_process_grasp_on_the_model(fast_model):
    gripper = create_simulation('adaptive')
    try:
        run = run_grasp(gripper, preset('T1'), 'joint_b_fixed', OFFSET, source='model')
    finally:
        gripper.close()
    assert run.success, run.message
    expected = signature(run.success, run.location_time, run.sim_time,
                         [stage for _, stage in run.samples])
    got, result, _ = fast_model.grasp('T1', 'joint_b_fixed')
    assert got == expected, result.message
    states = fast_model.states
    assert states and all(state.source == 'model' for state in states)
    assert result.final_state.source == 'model'
    assert result.final_state.stage in HELD and math.isfinite(result.final_state.model_residual)
