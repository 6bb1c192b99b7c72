"""
CLAMPED against the physics: a part called clamped stays put under the stated disturbance.

The observer calls a located part clamped when its supports, pushing only, balance the clamping
wrench and also that wrench plus a push of ``clamp_margin`` (20 %) of the clamping force along
+-X and +-Z through the middle of the supports. Here each such push is applied in the
simulation to a part the held grasp reports CLAMPED; the part must not move. A push several
times larger moves it: the check can fail.
"""

from adaptive_gripper.control.jobs import DriverSettings, GraspGoal
from adaptive_gripper.control.loop import DriverLoop
from adaptive_gripper.locating.observer import clamp_disturbances, ObserverConfig
from adaptive_gripper.locating.stages import CLAMPED
from adaptive_gripper.parts import preset
from adaptive_gripper.sim.backend import create_simulation
import numpy as np
import pytest

#: A part that moves less than this (m, rad) under a push stays put.
STILL_DISTANCE = 5e-4
STILL_ANGLE = 0.01


@pytest.fixture(scope='module')
def gripper():
    sim = create_simulation('adaptive')
    yield sim
    sim.close()


def clamped_hold(gripper, part: str, scheme: str) -> tuple:
    """Grasp, then tick the hold until a CLAMPED sample; return (loop, that observation)."""
    loop = DriverLoop(gripper, DriverSettings())
    loop.spawn(preset(part), 0.03)
    future = loop.submit_grasp(GraspGoal(preset(part), scheme, 2.0, 10.0))
    for _ in range(5000):
        if future.done():
            break
        loop.tick()
    assert future.result().success, future.result().message
    for _ in range(250):
        output = loop.tick()
        if output.locating.stage == CLAMPED:
            return loop, output.locating.observation
    pytest.fail(f'{part} {scheme} held 1 s without a CLAMPED sample')


def moved_by(gripper, loop, force, point, ticks: int = 50) -> tuple[float, float]:
    """Push the part for ``ticks`` control periods; return how far it moved (m) and turned."""
    before, turn_before = gripper.client.getBasePositionAndOrientation(gripper.part_body)
    gripper.push_part(force, point)
    for _ in range(ticks):
        loop.tick()
    gripper.push_part(None)
    after, turn_after = gripper.client.getBasePositionAndOrientation(gripper.part_body)
    angle = 2 * np.arccos(min(1.0, abs(float(np.dot(turn_before, turn_after)))))
    return float(np.linalg.norm(np.subtract(after, before))), float(angle)


@pytest.mark.parametrize('part, scheme', [('T1', 'basic'), ('T1', 'joint_b_fixed'),
                                          ('T2', 'joint_b_fixed')])
def test_a_clamped_part_holds_under_the_stated_disturbance(gripper, part, scheme):
    # Each push on a part reported CLAMPED just before it: a push can leave the part located
    # but no longer clamped (the stage then says so), so each one starts from a new grasp.
    loop, observation = clamped_hold(gripper, part, scheme)
    pushes = clamp_disturbances(observation.clamp_wrench, observation.support_points,
                                ObserverConfig().clamp_margin)
    for index in range(len(pushes)):
        if index:
            loop, observation = clamped_hold(gripper, part, scheme)
        push = clamp_disturbances(observation.clamp_wrench, observation.support_points,
                                  ObserverConfig().clamp_margin)[index]
        centre = observation.support_points.mean(axis=0)
        distance, angle = moved_by(gripper, loop, push[:3], centre)
        assert distance < STILL_DISTANCE and angle < STILL_ANGLE, (push[:3], distance, angle)


def test_a_push_far_beyond_the_margin_moves_the_part(gripper):
    loop, observation = clamped_hold(gripper, 'T1', 'basic')
    force = float(np.linalg.norm(observation.clamp_wrench[:3]))
    centre = observation.support_points.mean(axis=0)
    distance, angle = moved_by(gripper, loop, (5.0 * force, 0.0, 0.0), centre)
    assert distance > STILL_DISTANCE or angle > STILL_ANGLE
