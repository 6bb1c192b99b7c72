"""Message conversions and goal validation of the ROS layer (no ROS context needed)."""

import math

from adaptive_gripper.hardware.interface import Contact, contact_array
from adaptive_gripper.locating.locator import LocatingSnapshot
from adaptive_gripper.parts import preset, same_part
from adaptive_gripper.ros import conversions
from adaptive_gripper.ros.client import make_goal, preset_part
from adaptive_gripper.ros.goals import GoalLimits, GoalRefused, part_extent, validate_goal
from adaptive_gripper_interfaces.action import Grasp
from adaptive_gripper_interfaces.msg import Part
from geometry_msgs.msg import Point
import numpy as np
import pytest
from std_msgs.msg import Header

LIMITS = GoalLimits(design='adaptive', max_current=10.0, default_current=2.0,
                    default_timeout=30.0, max_height=0.06, max_width=0.08, max_length=0.05)


@pytest.mark.parametrize('name', ['T1', 'T2', 'C', 'P'])
def test_part_round_trip(name):
    spec = preset(name)
    back = conversions.part_from_msg(conversions.part_to_msg(spec))
    assert same_part(spec, back)
    # A bare preset name means the preset itself.
    assert same_part(conversions.part_from_msg(Part(preset=name)), spec)


def test_custom_prism_from_message():
    section = [Point(x=0.0, y=0.0), Point(x=0.04, y=0.0), Point(x=0.0, y=0.03)]
    part = conversions.part_from_msg(Part(shape=Part.SHAPE_PRISM, length=0.04, section=section))
    assert part.shape == 'prism' and part.length == 0.04
    assert part_extent(part) == pytest.approx(0.05)
    assert not same_part(part, preset('T1'))


@pytest.mark.parametrize('message, words', [
    (Part(preset='X9'), 'preset'),
    (Part(), 'shape'),
    (Part(shape=Part.SHAPE_CYLINDER, radius=-0.01), 'radius'),
    (Part(shape=Part.SHAPE_CYLINDER, radius=float('nan')), 'radius'),
    (Part(shape=7), 'shape'),
    (Part(shape=Part.SHAPE_PRISM, section=[Point(x=0.0), Point(x=0.01)]), 'vertices'),
])
def test_bad_parts_are_named(message, words):
    with pytest.raises(ValueError, match=words):
        conversions.part_from_msg(message)


def test_contact_round_trip():
    contact = Contact('stop', np.array([0.0, 0.01, 0.02]), np.array([1.0, 0.0, 0.0]), 3.5)
    header = Header(frame_id='gripper', stamp=conversions.stamp(1.25))
    message = conversions.contacts_to_msg([contact], header)
    (back,) = conversions.contacts_from_msg(message)
    assert back['body'] == 'stop' and back['normal_force'] == 3.5
    np.testing.assert_array_equal(back['position'], contact.position)
    np.testing.assert_array_equal(back['normal'], contact.normal)
    np.testing.assert_array_equal(conversions.contacts_from_msg(conversions.contacts_to_msg(
        contact_array([contact]), header)), contact_array([contact]))
    assert conversions.seconds(message.header.stamp) == pytest.approx(1.25)
    assert conversions.contacts_to_msg(None, header).contacts == []


@pytest.mark.parametrize('value', [0.0, 1e-9, 1.5, 12345.678901234])
def test_stamp_round_trip(value):
    assert conversions.seconds(conversions.stamp(value)) == pytest.approx(value, abs=1e-9)


def test_locating_state_from_snapshot():
    free = np.array([[0.0, 1.0, 0.0, 0.0, 0.0, 0.0]])
    snapshot = LocatingSnapshot(stamp=2.0, stage=3, stage_name='LOCATING', rank=5, dof=1,
                                determinant=0.0, condition_number=math.inf, free_motions=free,
                                reactions=np.array([1.0, 2.0]), reactions_positive=False,
                                distance_to_stop=0.012, contact_count=7)
    message = conversions.locating_to_msg(snapshot, Header(frame_id='gripper'))
    assert (message.stage, message.stage_name, message.rank, message.dof) == (3, 'LOCATING', 5, 1)
    assert conversions.twist_values(message.free_motions[0]) == [0, 1, 0, 0, 0, 0]
    assert list(message.reactions) == [1.0, 2.0]
    assert message.source == 'contacts' and message.contact_count == 7


def test_valid_goal_takes_defaults():
    goal = validate_goal(make_goal(Part(preset='C'), 'joint_b_fixed'), LIMITS)
    assert goal.scheme == 'joint_b_fixed'
    assert (goal.max_current, goal.timeout) == (2.0, 30.0)
    goal = validate_goal(make_goal(Part(preset='C'), 'basic', 4.0, 5.0), LIMITS)
    assert (goal.max_current, goal.timeout) == (4.0, 5.0)
    assert validate_goal(make_goal(Part(preset='C'), timeout=3600.0), LIMITS).timeout == 3600.0


@pytest.mark.parametrize('changes, words', [
    ({'scheme': 9}, 'scheme'),
    ({'max_current': -1.0}, 'max_current'),
    ({'max_current': 50.0}, 'exceeds'),
    ({'max_current': float('inf')}, 'max_current'),
    ({'timeout': float('nan')}, 'timeout'),
    ({'timeout': 3600.5}, 'timeout 3600.5 s exceeds the driver maximum 3600 s'),
    ({'timeout': 4.7e9}, 'exceeds the driver maximum'),
    ({'part': Part(preset='nope')}, 'preset'),
    ({'part': Part(shape=Part.SHAPE_CYLINDER, radius=0.2)}, 'tall'),
    ({'part': Part(preset='C', length=0.3)}, 'long'),
])
def test_invalid_goals_are_refused_with_a_reason(changes, words):
    goal = make_goal(Part(preset='C'))
    for name, value in changes.items():
        setattr(goal, name, value)
    with pytest.raises(GoalRefused, match=words) as refused:
        validate_goal(goal, LIMITS)
    assert refused.value.code == Grasp.Result.ERROR_INVALID_GOAL


def test_rigid_design_has_no_joint_b():
    rigid = GoalLimits('rigid', 10.0, 2.0, 30.0)
    with pytest.raises(GoalRefused, match='joint B'):
        validate_goal(make_goal(Part(preset='C'), 'joint_b_fixed'), rigid)


def test_unknown_scheme_name():
    with pytest.raises(ValueError, match='scheme'):
        make_goal(Part(preset='C'), 'sideways')


def test_a_preset_with_a_nul_is_refused_before_it_is_sent():
    # on the wire 'T1\x00x' would be 'T1': the driver could not tell
    with pytest.raises(ValueError, match='NUL'):
        preset_part('T1\x00x')
    with pytest.raises(ValueError, match='NUL'):
        make_goal(Part(preset='T1\x00'))
    assert make_goal(Part(preset='T1')).part.preset == 'T1'
