"""Every message, service and action of the contract, with its fields and constants."""

from adaptive_gripper_interfaces.action import Grasp
from adaptive_gripper_interfaces.msg import (ContactArray, LocatingState, MotorState, Part,
                                             SupportContact)
from adaptive_gripper_interfaces.srv import Locate, SpawnPart
import pytest

GOAL_FIELDS = {'part': 'adaptive_gripper_interfaces/Part', 'scheme': 'uint8',
               'max_current': 'double', 'timeout': 'double'}
RESULT_FIELDS = {'success': 'boolean', 'error_code': 'uint8', 'message': 'string',
                 'location_time': 'double', 'total_time': 'double',
                 'final_state': 'adaptive_gripper_interfaces/LocatingState'}
ERRORS = {'ERROR_NONE': 0, 'ERROR_INVALID_GOAL': 1, 'ERROR_BUSY': 2,
          'ERROR_OUTSIDE_ADAPTIVITY_AREA': 3, 'ERROR_TIMEOUT': 4, 'ERROR_STALLED': 5,
          'ERROR_PART_LOST': 6, 'ERROR_HARDWARE': 7, 'ERROR_CANCELED': 8, 'ERROR_STOPPED': 9}
STAGES = {'STAGE_IDLE': 0, 'STAGE_APPROACH': 1, 'STAGE_ADAPTING': 2, 'STAGE_LOCATING': 3,
          'STAGE_LOCATED': 4, 'STAGE_CLAMPED': 5, 'STAGE_RELEASING': 6, 'STAGE_FAILED': 7}


@pytest.mark.parametrize('message, fields', [
    (Part, {'preset': 'string', 'shape': 'uint8', 'radius': 'double', 'length': 'double',
            'section': 'sequence<geometry_msgs/Point>'}),
    (LocatingState, {'header': 'std_msgs/Header', 'stage': 'uint8', 'stage_name': 'string',
                     'rank': 'uint8', 'dof': 'uint8', 'determinant': 'double',
                     'condition_number': 'double',
                     'free_motions': 'sequence<geometry_msgs/Twist>',
                     'reactions': 'sequence<double>', 'reactions_positive': 'boolean',
                     'distance_to_stop': 'double', 'contact_count': 'uint32',
                     'source': 'string'}),
    (MotorState, {'header': 'std_msgs/Header', 'voltage': 'double', 'current': 'double',
                  'velocity': 'double', 'position': 'double', 'current_limit': 'double',
                  'limiting': 'boolean', 'stalled': 'boolean'}),
    (SupportContact, {'body': 'string', 'position': 'geometry_msgs/Point',
                      'normal': 'geometry_msgs/Vector3', 'normal_force': 'double'}),
    (ContactArray, {'header': 'std_msgs/Header',
                    'contacts': 'sequence<adaptive_gripper_interfaces/SupportContact>'}),
    (Grasp.Goal, GOAL_FIELDS),
    (Grasp.Result, RESULT_FIELDS),
    (Grasp.Feedback, {'state': 'adaptive_gripper_interfaces/LocatingState',
                      'motor': 'adaptive_gripper_interfaces/MotorState', 'elapsed': 'double'}),
    (Locate.Request, GOAL_FIELDS),
    (Locate.Response, RESULT_FIELDS),
    (SpawnPart.Request, {'part': 'adaptive_gripper_interfaces/Part', 'offset': 'double',
                         'yaw': 'double'}),
    (SpawnPart.Response, {'success': 'boolean', 'message': 'string'}),
])
def test_fields(message, fields):
    actual = message.get_fields_and_field_types()
    for name, kind in fields.items():
        assert actual.get(name) == kind, f'{message.__name__}.{name}'


@pytest.mark.parametrize('holder, constants', [
    (Part, {'SHAPE_UNSET': 0, 'SHAPE_CYLINDER': 1, 'SHAPE_PRISM': 2}),
    (LocatingState, STAGES),
    (Grasp.Goal, {'SCHEME_BASIC': 0, 'SCHEME_JOINT_B_FIXED': 1}),
    (Locate.Request, {'SCHEME_BASIC': 0, 'SCHEME_JOINT_B_FIXED': 1}),
    (Grasp.Result, ERRORS),
    (Locate.Response, ERRORS),
])
def test_constants(holder, constants):
    for name, value in constants.items():
        assert getattr(holder, name) == value, f'{holder.__name__}.{name}'


def test_the_pure_core_uses_the_messages_codes():
    # The core (grasp executor, stage machine, schemes) has no message imports: its constants
    # are copies, kept equal to the interfaces' here.
    from adaptive_gripper import grasp
    from adaptive_gripper.locating import stages
    for name in ERRORS:
        assert getattr(grasp, name) == getattr(Grasp.Result, name), name
    for name in STAGES:
        assert getattr(stages, name[len('STAGE_'):]) == getattr(LocatingState, name), name
        assert stages.STAGE_NAMES[getattr(LocatingState, name)] == name[len('STAGE_'):]
    assert grasp.SCHEMES == {'basic': Grasp.Goal.SCHEME_BASIC,
                             'joint_b_fixed': Grasp.Goal.SCHEME_JOINT_B_FIXED}
    assert {getattr(Part, f'SHAPE_{name.upper()}') for name in ('unset', 'cylinder', 'prism')} \
        == {0, 1, 2}
