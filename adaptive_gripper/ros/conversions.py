"""
Conversions between the pure core's records and adaptive_gripper_interfaces messages.

Frames: contacts, supports and free motions are in the gripper frame (see
:mod:`adaptive_gripper.hardware.interface`); units SI. No rclpy here: messages are plain Python
classes, so these functions are unit-tested without a ROS context.
"""

import math
from typing import Any, Iterable, Sequence

from adaptive_gripper.hardware.interface import (Contact, contact_array, CONTACT_DTYPE,
                                                 HardwareState, MotorReading)
from adaptive_gripper.parts import make_part, PartSpec
from adaptive_gripper_interfaces.msg import ContactArray, LocatingState, MotorState, Part
from adaptive_gripper_interfaces.msg import SupportContact
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point, Twist, Vector3
import numpy as np
from numpy.typing import NDArray
from sensor_msgs.msg import JointState
from std_msgs.msg import Header


SHAPES = {'cylinder': Part.SHAPE_CYLINDER, 'prism': Part.SHAPE_PRISM}
SHAPE_NAMES = {value: name for name, value in SHAPES.items()}


def stamp(seconds: float) -> Time:
    """Return the ROS time of ``seconds`` (s, >= 0)."""
    nanoseconds = int(round(seconds * 1e9))
    return Time(sec=nanoseconds // 1_000_000_000, nanosec=nanoseconds % 1_000_000_000)


def seconds(time: Time) -> float:
    """Return a ROS time (or duration-like message with sec and nanosec) in s."""
    return time.sec + time.nanosec * 1e-9


def part_to_msg(part: PartSpec) -> Part:
    """Return the Part message of a part spec (preset name kept, full geometry filled in)."""
    section = [Point(x=float(x), y=float(y), z=0.0) for x, y in np.asarray(part.section)]
    return Part(preset=part.preset, shape=SHAPES[part.shape], radius=float(part.radius),
                length=float(part.length), section=section)


def part_from_msg(message: Part) -> PartSpec:
    """
    Build and validate the part spec of a Part message (see :func:`parts.make_part`).

    A preset with SHAPE_UNSET and zero sizes is the preset as the paper gives it; sizes given next
    to a preset override it. Section vertices use x (u, across the part) and y (v, its height).

    :raises ValueError: unknown preset or shape, non-finite or non-positive size, bad section
    """
    section = [[point.x, point.y] for point in message.section]
    return make_part(message.preset, int(message.shape), float(message.radius),
                     float(message.length), section or None)


def contact_to_msg(contact: np.void) -> SupportContact:
    """Return the SupportContact message of one contact (an element of a contact array)."""
    x, y, z = contact['position'].tolist()
    nx, ny, nz = contact['normal'].tolist()
    fx, fy, fz = contact['friction'].tolist()
    return SupportContact(body=str(contact['body']), position=Point(x=x, y=y, z=z),
                          normal=Vector3(x=nx, y=ny, z=nz),
                          normal_force=float(contact['normal_force']),
                          friction=Vector3(x=fx, y=fy, z=fz))


def contacts_to_msg(contacts: 'NDArray[np.void] | Iterable[Contact] | None',
                    header: Header) -> ContactArray:
    """Return the ContactArray of a sample (an empty list when the backend senses none)."""
    return ContactArray(header=header,
                        contacts=[contact_to_msg(contact) for contact in contact_array(contacts)])


def contacts_from_msg(message: ContactArray) -> NDArray[np.void]:
    """Return the contacts of a ContactArray, one array of :data:`CONTACT_DTYPE`."""
    return np.array([(c.body, (c.position.x, c.position.y, c.position.z),
                      (c.normal.x, c.normal.y, c.normal.z), c.normal_force,
                      (c.friction.x, c.friction.y, c.friction.z)) for c in message.contacts],
                    dtype=CONTACT_DTYPE)


def motor_to_msg(motor: MotorReading, header: Header, stalled: bool = False,
                 fault: str = '') -> MotorState:
    """Return the MotorState message of a motor reading (``fault``: the drive's, '' if none)."""
    return MotorState(header=header, voltage=float(motor.voltage), current=float(motor.current),
                      velocity=float(motor.velocity), position=float(motor.position),
                      current_limit=float(motor.current_limit), limiting=bool(motor.limiting),
                      stalled=bool(stalled), fault=fault)


def joint_state_to_msg(state: HardwareState, header: Header, prefix: str = '',
                       motor_joint: str = '', torque_per_amp: float = math.nan,
                       still: bool = False,
                       limits: 'dict[str, tuple[float, float]] | None' = None) -> JointState:
    """
    Return the JointState of a hardware state.

    :param prefix: put before every joint name
    :param motor_joint: the joint the motor drives: its effort is ``torque_per_amp`` times the
        measured motor current (N m at the gear output); every other joint's is nan (a passive
        joint's torque is not measured)
    :param torque_per_amp: the drive's output torque per ampere, N m/A (nan: unknown)
    :param still: the backend held still since the last state (a simulation not stepped):
        every velocity is 0
    :param limits: joint name (without the prefix) -> (lower, upper): positions are clamped
        into them (a simulated joint can overshoot its stop by the solver's tolerance)
    """
    limits = limits or {}
    positions = []
    for name, value in zip(state.joint_names, state.joint_positions):
        lower, upper = limits.get(name, (-math.inf, math.inf))
        positions.append(min(max(float(value), lower), upper))
    current = float(state.motor.current)
    return JointState(
        header=header, name=[prefix + name for name in state.joint_names], position=positions,
        velocity=[0.0 if still else float(value) for value in state.joint_velocities],
        effort=[float(torque_per_amp) * current if name == motor_joint else math.nan
                for name in state.joint_names])


def twist(motion: Sequence[float]) -> Twist:
    """Return the Twist of a free motion [vx, vy, vz, wx, wy, wz] (m/s, rad/s per unit)."""
    vx, vy, vz, wx, wy, wz = (float(value) for value in motion)
    return Twist(linear=Vector3(x=vx, y=vy, z=vz), angular=Vector3(x=wx, y=wy, z=wz))


def twist_values(message: Twist) -> list[float]:
    """Return [vx, vy, vz, wx, wy, wz] of a Twist."""
    return [message.linear.x, message.linear.y, message.linear.z,
            message.angular.x, message.angular.y, message.angular.z]


def locating_to_msg(snapshot: Any, header: Header) -> LocatingState:
    """
    Return the LocatingState of a locating snapshot (see :mod:`adaptive_gripper.locating`).

    :param snapshot: a :class:`~adaptive_gripper.locating.locator.LocatingSnapshot` (or any
        record with its fields)
    :param header: stamp of the contacts it was computed from, gripper frame
    """
    return LocatingState(
        header=header, stage=int(snapshot.stage), stage_name=snapshot.stage_name,
        rank=int(snapshot.rank), dof=int(snapshot.dof),
        determinant=float(snapshot.determinant),
        condition_number=float(snapshot.condition_number),
        free_motions=[twist(row) for row in np.asarray(snapshot.free_motions).reshape(-1, 6)],
        reactions=[float(value) for value in np.asarray(snapshot.reactions).ravel()],
        reactions_positive=bool(snapshot.reactions_positive),
        distance_to_stop=float(snapshot.distance_to_stop),
        contact_count=int(snapshot.contact_count), source=snapshot.source,
        model_residual=float(getattr(snapshot, 'model_residual', math.nan)),
        evidence=str(getattr(snapshot, 'evidence', '')))
