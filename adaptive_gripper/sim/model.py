"""
The simulated grippers' descriptions: configuration files and URDF text (pure: no pybullet).

Both designs are planar linkages in the XZ plane of the gripper frame (all joint axes along +Y).
The URDF holds the kinematic tree; the closed loops that URDF cannot express are listed in
:attr:`GripperModel.closures` and added by the backend as pybullet constraints. Every link frame
is parallel to the gripper frame in the open pose (all joint angles 0) with its origin at the
joint to its parent, so a joint's angle is the turn of its child about +Y relative to the open
pose, and a positive motor angle closes the jaw. The URDF text is written by
:mod:`adaptive_gripper.sim.urdf`.
"""

from dataclasses import dataclass, field
import math
from typing import Any
from xml.etree import ElementTree

from adaptive_gripper.hardware.design import config_number, design_motor, design_reach, load_config
from adaptive_gripper.hardware.interface import Reach
from adaptive_gripper.hardware.motor import MotorParams
from adaptive_gripper.sim.urdf import bar_box, block_box, box_extent, UrdfWriter
from adaptive_gripper.theory.jaw_design import load_params, RigidJawParams
import numpy as np
from numpy.typing import NDArray

#: The adaptive design's tree joints, as joint_states publishes them (parent -> child at point).
ADAPTIVE_JOINTS = (
    ('joint_o', 'jaw_1', 'link_3', 'O'),
    ('joint_b', 'link_3', 'link_9', 'B'),
    ('joint_e', 'link_9', 'link_5', 'E'),
    ('joint_e4', 'link_5', 'link_4', 'E'),
    ('joint_f', 'link_5', 'link_7', 'F'),
    ('joint_g', 'link_4', 'link_6', 'G'),
    ('joint_q', 'jaw_1', 'link_8', 'Q'),
)
#: The adaptive design's loop closures: (link, link, point), pins added as constraints.
ADAPTIVE_CLOSURES = (('link_8', 'link_5', 'F'), ('link_6', 'link_7', 'H'))
#: Bars drawn and weighed for each moving link of the adaptive design (point pairs).
ADAPTIVE_BARS = {'link_3': ('O', 'B'), 'link_9': ('B', 'E'), 'link_8': ('Q', 'F'),
                 'link_5': ('E', 'F'), 'link_4': ('E', 'G'), 'link_7': ('F', 'H'),
                 'link_6': ('G', 'H')}
#: Named points of the adaptive linkage.
ADAPTIVE_POINTS = ('O', 'Q', 'B', 'E', 'F', 'G', 'H')


@dataclass(frozen=True)
class SimSettings:
    """Physics settings shared by both designs (the ``simulation:`` section), SI units."""

    time_step: float
    solver_iterations: int
    solver_residual: float
    gravity: float
    tilt: float
    settle_time: float
    contact_tolerance: float
    merge_distance: float
    render_size: tuple[int, int]
    cylinder_sides: int = 12
    friction_anchor: bool = True
    true_size: bool = True
    part_margin: 'float | None' = None

    @property
    def gravity_vector(self) -> NDArray[np.float64]:
        """Return gravity in the gripper frame (m/s^2): -Z turned by ``tilt`` about X toward -Y."""
        return self.gravity * np.array([0.0, -math.sin(self.tilt), -math.cos(self.tilt)])


@dataclass(frozen=True)
class DriveReadings:
    """
    What the simulated drive reports as a real drive would (the ``readings:`` section), SI units.

    :param current_resolution: the current is reported rounded to this, A (a RoboClaw: 0.01;
        0: the motor model's value)
    :param read_skew: the current (and everything but the encoder) is read this long after the
        encoder within one control tick, s (a RoboClaw's four reads at 115200 baud: about
        0.002; 0: all at once); at most one tick's physics steps
    :param stop_switch: a switch in the face of the stop S reports whether the part touches it
        (:attr:`~adaptive_gripper.hardware.interface.HardwareState.stop_switch`)
    :param stop_switch_force: ... closing at this normal force on S, N (0: on touch, as a
        presence sensor does)
    """

    current_resolution: float = 0.0
    read_skew: float = 0.0
    stop_switch: bool = False
    stop_switch_force: float = 0.0


def _readings(data: dict, where: str) -> DriveReadings:
    raw = data.get('readings') or {}
    if not isinstance(raw, dict):
        raise ValueError(f'{where}: readings must be a mapping')
    unknown = sorted(set(raw) - {'current_resolution', 'read_skew', 'stop_switch',
                                 'stop_switch_force'})
    if unknown:
        raise ValueError(f'{where}: unknown readings key(s) {", ".join(unknown)}')
    values = {name: config_number(raw, name, where) for name in
              ('current_resolution', 'read_skew', 'stop_switch_force') if name in raw}
    for name, value in values.items():
        if not value >= 0:
            raise ValueError(f'{where}: readings.{name} must not be negative')
    if values.get('read_skew', 0.0) > 0.05:
        raise ValueError(f'{where}: readings.read_skew must be at most 0.05 s')
    switch = raw.get('stop_switch', False)
    if not isinstance(switch, bool):
        raise ValueError(f'{where}: readings.stop_switch must be true or false')
    return DriveReadings(stop_switch=switch, **values)


@dataclass(frozen=True)
class GripperModel:
    """
    A design ready for the backend: URDF text, surfaces, closures and motor joint.

    :param design: 'adaptive' or 'rigid'
    :param urdf: the URDF document
    :param settings: physics settings
    :param friction: link name -> friction factor, and 'part'
    :param part_density: kg/m^3
    :param surfaces: link name -> surface name in contacts ('guide', 'wall', 'stop',
        'contact_link', 'active_link')
    :param closures: (link a, link b, pin point [x, y, z] in the gripper frame, open pose)
    :param springs: joint name -> (stiffness N m/rad, damping N m s/rad, rest angle rad, lower
        and upper end stop rad, end-stop stiffness N m/rad)
    :param motor_joint: name of the joint on the motor
    :param lockable_joint: name of joint B ('' when the design has none)
    :param lock_force: strength of joint B's lock, N
    :param points: named points of the linkage in the open pose, [x, z] in m
    :param reach: description of the workspace limits, see :class:`Reach`
    :param drive: the DC gearmotor on the motor joint (the design file's ``drive``)
    :param surface_boxes: jaw 1's surfaces as boxes: link name -> (centre [x, y, z], half
        extents), in the gripper frame
    :param carried_shapes: links whose collision box the backend carries as a rigid body of
        its own fixed to the link (a solver shortcut, same mechanics)
    :param extra: design-specific values (the rigid design's parameters)
    :param readings: what its drive reports (resolution, skew of the reads, a switch at S)
    """

    design: str
    urdf: str
    settings: SimSettings
    friction: dict[str, float]
    part_density: float
    surfaces: dict[str, str]
    closures: tuple[tuple[str, str, tuple[float, float, float]], ...]
    springs: dict[str, tuple[float, float, float, float, float, float]]
    motor_joint: str
    lockable_joint: str
    lock_force: float
    points: dict[str, tuple[float, float]]
    reach: 'Reach'
    drive: MotorParams
    surface_boxes: dict[str, tuple[tuple[float, ...], tuple[float, ...]]] = field(
        default_factory=dict)
    carried_shapes: tuple[str, ...] = ()
    extra: dict[str, Any] = field(default_factory=dict)
    readings: DriveReadings = DriveReadings()


def _settings(data: dict, where: str) -> SimSettings:
    sim = data.get('simulation')
    if not isinstance(sim, dict):
        raise ValueError(f'{where}: missing section simulation')
    size = sim.get('render_size', [640, 480])
    settings = SimSettings(
        time_step=config_number(sim, 'time_step', where),
        solver_iterations=int(config_number(sim, 'solver_iterations', where)),
        solver_residual=config_number(sim, 'solver_residual', where),
        gravity=config_number(sim, 'gravity', where), tilt=config_number(sim, 'tilt', where),
        settle_time=config_number(sim, 'settle_time', where),
        contact_tolerance=config_number(sim, 'contact_tolerance', where),
        merge_distance=config_number(sim, 'merge_distance', where),
        render_size=(int(size[0]), int(size[1])),
        cylinder_sides=int(config_number(sim, 'cylinder_sides', where)) if 'cylinder_sides' in sim
        else 12,
        friction_anchor=bool(sim.get('friction_anchor', True)),
        true_size=bool(sim.get('true_size', True)),
        part_margin=config_number(sim, 'part_margin', where) if 'part_margin' in sim else None)
    if not 1e-4 <= settings.time_step <= 0.01:
        raise ValueError(f'{where}: time_step must be within [1e-4, 0.01] s')
    if settings.solver_iterations < 1:
        raise ValueError(f'{where}: solver_iterations must be at least 1')
    if settings.cylinder_sides < 8:
        raise ValueError(f'{where}: cylinder_sides must be at least 8')
    if settings.part_margin is not None and not 1e-5 <= settings.part_margin <= 0.002:
        raise ValueError(f'{where}: part_margin must be within [1e-5, 0.002] m')
    for name in ('gravity', 'settle_time', 'contact_tolerance', 'merge_distance'):
        if getattr(settings, name) < 0:
            raise ValueError(f'{where}: {name} must not be negative')
    return settings


def build_model(config: 'dict | None' = None, design: str = 'adaptive') -> GripperModel:
    """Build the :class:`GripperModel` of a configuration (None: the packaged default)."""
    data = config if config is not None else load_config(design=design)
    kind = data.get('design', design)
    if kind == 'adaptive':
        return _adaptive_model(data)
    if kind == 'rigid':
        return _rigid_model(data)
    raise ValueError(f'unknown design {kind!r}: expected adaptive or rigid')


def _points(linkage: dict, where: str) -> dict[str, NDArray[np.float64]]:
    raw = linkage.get('points')
    names = ADAPTIVE_POINTS
    if not isinstance(raw, dict) or set(raw) != set(names):
        raise ValueError(f'{where}: linkage.points must name exactly {", ".join(names)}')
    points = {}
    for name in names:
        value = np.asarray(raw[name], dtype=float)
        if value.shape != (2,) or not np.all(np.isfinite(value)):
            raise ValueError(f'{where}: linkage.points.{name} must be [x, z] in m')
        points[name] = value
    return points


def _adaptive_model(data: dict) -> GripperModel:
    where = data.get('_source', 'adaptive configuration')
    settings = _settings(data, where)
    jaw = data['jaw1']
    linkage = data['linkage']
    points = _points(linkage, where)
    bar = tuple(float(v) for v in linkage['bar'])
    density = config_number(linkage, 'density', where)
    urdf = UrdfWriter('adaptive_gripper')
    length, width = jaw['guide_length'], jaw['guide_width']
    urdf.link('jaw_1', [], 0.0)
    # Jaw 1's surfaces are links of their own so that a contact names its surface.
    fixed = {'guide': block_box((-0.02, length), (-0.01, width), (-0.01, 0.0)),
             'wall': block_box((-0.02, length), (-0.01, 0.0), (0.0, jaw['wall_height'])),
             'stop': block_box((-0.01, 0.0), (0.0, width), (0.0, jaw['stop_height']))}
    for name, box in fixed.items():
        urdf.link(name, [box], 1000.0)
        urdf.joint(f'{name}_mount', 'fixed', 'jaw_1', name, np.zeros(3))
    colours = {'link_3': 'link_3', 'link_9': 'spring', 'link_8': 'spring', 'link_4': 'group',
               'link_5': 'group', 'link_7': 'group', 'link_6': 'contact'}
    # Bars are staggered along Y as the plates of a real linkage would be.
    depth = {'link_3': 0.046, 'link_9': 0.040, 'link_8': 0.046, 'link_4': 0.034,
             'link_5': 0.040, 'link_7': 0.034, 'link_6': float(linkage['plate_y'])}
    origins = {'jaw_1': np.zeros(2)}
    for _, _, child, point in ADAPTIVE_JOINTS:
        origins[child] = points[point]
    plate = tuple(float(v) for v in linkage['plate'])
    pad = np.asarray(linkage['pad'], dtype=float)
    if pad.shape != (2, 2) or not np.all(np.isfinite(pad)):
        raise ValueError(f'{where}: linkage.pad must be two points [[x, z], [x, z]] in m')
    for name, (p, q) in ADAPTIVE_BARS.items():
        start, end = points[p] - origins[name], points[q] - origins[name]
        boxes = [bar_box(start, end, depth[name], bar, colours[name])]
        if name == 'link_6':
            # The rubber plate under link 6, from pad[0] to pad[1] (its lower face contacts),
            # and the web joining it to the pins G and H.
            low, high = pad - origins[name]
            along = (high - low) / np.linalg.norm(high - low)
            lift = -np.array([along[1], -along[0]]) * plate[0] / 2
            boxes.append(bar_box(low + lift, high + lift, depth[name], (plate[0], plate[1]),
                                 'rubber', collision=True))
            boxes.append(bar_box(end, (low + high) / 2 + 2 * lift, depth[name], bar,
                                 colours[name]))
        urdf.link(name, boxes, density, config_number(linkage, 'link_6_mass', where)
                  if name == 'link_6' else None)
    springs_cfg = linkage['springs']
    free = tuple(float(v) for v in linkage['joint_range'])
    for name, parent, child, point in ADAPTIVE_JOINTS:
        origin = points[point] - origins[parent]
        if name == 'joint_o':
            limits = tuple(float(v) for v in linkage['motor_range'])
        elif name in springs_cfg and not float(linkage.get('end_stop_stiffness', 0.0)):
            limits = tuple(float(v) for v in springs_cfg[name]['range'])
        else:
            # With end_stop_stiffness > 0, spring joints have soft (rubber) end stops in the
            # backend instead of hard limits.
            limits = free
        urdf.joint(name, 'revolute', parent, child, np.array([origin[0], 0.0, origin[1]]),
                   limits)
    end_stop = config_number(linkage, 'end_stop_stiffness', where)
    springs = {name: (config_number(spec, 'stiffness', where),
                      config_number(spec, 'damping', where), float(spec.get('rest', 0.0)),
                      float(spec['range'][0]), float(spec['range'][1]), end_stop)
               for name, spec in springs_cfg.items()}
    closures = tuple((a, b, (float(points[p][0]), float(depth[a]), float(points[p][1])))
                     for a, b, p in ADAPTIVE_CLOSURES)
    friction = {key: float(value) for key, value in data['friction'].items()}
    link_friction = {'guide': friction['guide'], 'wall': friction['wall'],
                     'stop': friction['stop'], 'link_6': friction['rubber'],
                     'part': friction['part']}
    reach = design_reach(data)
    del plate
    return GripperModel(
        design='adaptive', urdf=urdf.text(), settings=settings, friction=link_friction,
        part_density=config_number(data, 'part_density', where),
        surfaces={'guide': 'guide', 'wall': 'wall', 'stop': 'stop', 'link_6': 'contact_link'},
        closures=closures, springs=springs, motor_joint='joint_o', lockable_joint='joint_b',
        lock_force=config_number(linkage, 'lock_force', where),
        points={k: (float(v[0]), float(v[1])) for k, v in points.items()}, reach=reach,
        drive=design_motor(data),
        surface_boxes={name: box_extent(box) for name, box in fixed.items()},
        carried_shapes=tuple(data.get('carried_shapes', ('link_6',))),
        readings=_readings(data, where))


def rigid_face(params: RigidJawParams, alpha: float) -> tuple[NDArray[np.float64],
                                                              NDArray[np.float64]]:
    """
    Return link 7's face line at the face angle ``alpha`` (rad), in the XZ plane.

    The face passes at the signed distance h - c from the hinge N = (-b1, H) along its unit
    normal toward the part, (-sin alpha, -cos alpha): a cylinder of radius R touching it from
    below satisfies eq. (15).

    :return: (foot point [x, z] in m, unit direction [cos alpha, -sin alpha] along the face)
    """
    hinge = np.array([-params.b1, params.H])
    normal = np.array([-math.sin(alpha), -math.cos(alpha)])
    return hinge + (params.h - params.c) * normal, np.array([math.cos(alpha), -math.sin(alpha)])


def _rigid_model(data: dict) -> GripperModel:
    where = data.get('_source', 'rigid configuration')
    settings = _settings(data, where)
    params = load_params(data.get('params_file') or None)
    jaw = data['jaw1']
    link = data['link7']
    alpha0 = config_number(link, 'alpha_open', where)
    urdf = UrdfWriter('rigid_gripper')
    length, height = float(jaw['guide_length']), float(jaw['wall_height'])
    b = params.b
    urdf.link('jaw_1', [], 0.0)
    fixed = {'guide': block_box((-0.04, length), (-b - 0.01, b + 0.01), (-0.01, 0.0)),
             'wall_8': block_box((-0.02, length), (-b - 0.01, -b), (0.0, height)),
             'wall_9': block_box((-0.02, length), (b, b + 0.01), (0.0, height)),
             'stop': block_box((-0.01, 0.0), (-b, b), (0.0, params.h))}
    for name, box in fixed.items():
        urdf.link(name, [box], 1000.0)
        urdf.joint(f'{name}_mount', 'fixed', 'jaw_1', name, np.zeros(3))
    hinge = np.array([-params.b1, params.H])
    foot, along = rigid_face(params, alpha0)
    thickness = config_number(link, 'thickness', where)
    face_length = config_number(link, 'face_length', where)
    outward = -np.array([-math.sin(alpha0), -math.cos(alpha0)])  # away from the part
    blade = bar_box(foot - hinge + outward * thickness / 2,
                    foot - hinge + face_length * along + outward * thickness / 2, 0.0,
                    (thickness, params.e), 'active', collision=True)
    bracket = bar_box(np.zeros(2), foot - hinge + outward * thickness, 0.0,
                      (thickness, params.e), 'active')
    urdf.link('link_7', [blade, bracket], config_number(link, 'density', where))
    alpha_max = config_number(link, 'alpha_range', where)
    urdf.joint('joint_n', 'revolute', 'jaw_1', 'link_7', np.array([hinge[0], 0.0, hinge[1]]),
               (-0.02, alpha_max - alpha0))
    friction = {key: float(value) for key, value in data['friction'].items()}
    link_friction = {'guide': params.f2, 'wall_8': params.f3, 'wall_9': params.f3,
                     'stop': params.f1, 'link_7': friction['active_link'],
                     'part': friction['part']}
    reach = design_reach(data)
    return GripperModel(
        design='rigid', urdf=urdf.text(), settings=settings, friction=link_friction,
        part_density=config_number(data, 'part_density', where),
        surfaces={'guide': 'guide', 'wall_8': 'wall', 'wall_9': 'wall', 'stop': 'stop',
                  'link_7': 'active_link'},
        closures=(), springs={}, motor_joint='joint_n', lockable_joint='', lock_force=0.0,
        points={'N': (float(hinge[0]), float(hinge[1]))}, reach=reach, drive=design_motor(data),
        surface_boxes={name: box_extent(box) for name, box in fixed.items()},
        carried_shapes=tuple(data.get('carried_shapes', ())),
        extra={'params': params, 'alpha_open': alpha0}, readings=_readings(data, where))


def description_urdf(model: GripperModel) -> str:
    """
    Return the design's URDF for viewers (``robot_description``): rooted at the gripper frame.

    The model's tree starts at jaw 1, which sits at the gripper frame's origin; this document
    adds the root link ``gripper`` (the frame of contacts and markers) with a fixed joint to
    jaw 1. URDF describes trees only: the linkage's closed loops are listed in a comment, one
    per loop-closure pin (links and the pin's point in the open pose), and drawn open (each
    link hangs from its tree parent); the simulation closes them with constraints.
    """
    root = ElementTree.fromstring(model.urdf)
    gripper = ElementTree.Element('link', name='gripper')
    joint = ElementTree.Element('joint', name='gripper_to_jaw_1', type='fixed')
    ElementTree.SubElement(joint, 'parent', link='gripper')
    ElementTree.SubElement(joint, 'child', link='jaw_1')
    ElementTree.SubElement(joint, 'origin', xyz='0 0 0', rpy='0 0 0')
    closures = ' '.join(f'[{a} - {b} at ({x:.4f}, {y:.4f}, {z:.4f}) m]'
                        for a, b, (x, y, z) in model.closures)
    loops = closures or 'none'
    root.insert(0, ElementTree.Comment(
        f' Closed loops (not expressible in URDF; the simulation pins them): {loops} '))
    root.insert(1, gripper)
    root.insert(2, joint)
    return ElementTree.tostring(root, encoding='unicode')
