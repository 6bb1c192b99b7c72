"""The published names and joint states, without ROS: the URDF renamed, joint_states built."""

import math
from pathlib import Path
from xml.etree import ElementTree

from adaptive_gripper.hardware.design import load_config
from adaptive_gripper.hardware.interface import HardwareState, MotorReading
from adaptive_gripper.ros.conversions import joint_state_to_msg
from adaptive_gripper.ros.description import (design_description, joint_limits,
                                              renamed_description)
from adaptive_gripper.sim.model import build_model, description_urdf
import pytest
from std_msgs.msg import Header


@pytest.fixture(scope='module')
def urdf():
    return description_urdf(build_model(load_config(None, 'adaptive'), 'adaptive'))


def test_a_design_files_description_is_its_model_and_follows_the_file(urdf, tmp_path):
    assert design_description('adaptive') == urdf
    assert design_description('rigid') == description_urdf(build_model(design='rigid'))
    # another design file (the optimiser's small study's best): other links
    best = Path(__file__).resolve().parents[1] / 'docs/sim/optimize_small/best_design.yaml'
    assert design_description('adaptive', str(best)) != urdf
    with pytest.raises(ValueError):
        design_description('adaptive', str(tmp_path / 'missing.yaml'))


def test_the_description_takes_the_frame_and_the_prefix(urdf):
    renamed = ElementTree.fromstring(renamed_description(urdf, 'left_gripper', 'left_'))
    original = ElementTree.fromstring(urdf)
    links = [link.get('name') for link in renamed.iter('link')]
    assert links == ['left_gripper' if link.get('name') == 'gripper' else
                     'left_' + link.get('name') for link in original.iter('link')]
    for before, after in zip(original.iter('joint'), renamed.iter('joint')):
        assert after.get('name') == 'left_' + before.get('name')
        for end in ('parent', 'child'):
            assert after.find(end).get('link') in links
    # the closed loops' comment stays, naming the renamed links
    assert '[left_link_8 - left_link_5 at (' in renamed_description(urdf, 'left_gripper', 'left_')
    # the defaults leave it as it was, comment and all
    assert renamed_description(urdf) == urdf
    with pytest.raises(ValueError, match='root link'):
        renamed_description('<robot name="x"><link name="base"/></robot>')


def test_joint_limits_are_the_revolute_joints(urdf):
    limits = joint_limits(urdf)
    assert limits['joint_o'] == (-0.05, 1.2)
    assert all(lower <= upper for lower, upper in limits.values())
    assert not any(name.endswith('_mount') for name in limits)


def state(positions, velocities, current=2.0):
    motor = MotorReading(voltage=12.0, current=current, velocity=velocities[0],
                         position=positions[0], current_limit=2.0, limiting=True)
    return HardwareState(stamp=1.0, motor=motor, joint_names=('joint_o', 'joint_e'),
                         joint_positions=tuple(positions), joint_velocities=tuple(velocities),
                         joint_b_locked=False, contacts=None)


def test_joint_states_effort_limits_and_stillness():
    limits = {'joint_o': (-0.05, 1.2), 'joint_e': (-1.2, 1.2)}
    moving = joint_state_to_msg(state([0.5, -1.22], [0.3, 21.0]), Header(), 'left_', 'joint_o',
                                10.5, still=False, limits=limits)
    assert list(moving.name) == ['left_joint_o', 'left_joint_e']
    # an overshoot past the stop is published at the stop
    assert list(moving.position) == [0.5, -1.2]
    assert list(moving.velocity) == [0.3, 21.0]
    assert moving.effort[0] == pytest.approx(21.0) and math.isnan(moving.effort[1])
    held = joint_state_to_msg(state([0.5, 0.1], [0.037, 0.02]), Header(), '', 'joint_o', 10.5,
                              still=True)
    assert list(held.velocity) == [0.0, 0.0]
    unknown = joint_state_to_msg(state([0.5, 0.1], [0.0, 0.0]), Header(), '', 'joint_o')
    assert all(math.isnan(value) for value in unknown.effort)
