"""
The part in the simulation: its body (hull, inertia, placement) and its pose, gap and weight.

:func:`check_placement` refuses a part that the jaws cannot take; :class:`PlacedPart` creates its
body in a pybullet client and answers the geometric queries a control period asks (of one pose:
see :meth:`PlacedPart.moved`).
"""

import math

from adaptive_gripper.hardware.interface import Reach
from adaptive_gripper.parts import PartSpec, polygon_area, polygon_centroid, section_inertia
from adaptive_gripper.sim.model import GripperModel
from adaptive_gripper.sim.quiet import BulletClient, pybullet
from adaptive_gripper.sim.scene import CLAMP_GROUP, PART_GROUP, SURFACE_GROUP
import numpy as np
from numpy.typing import NDArray

# pybullet's collision margin of a convex hull it creates, m.
DEFAULT_MARGIN = 0.001

#: A part is placed turned by less than this about Z, rad (exclusive).
MAX_YAW = math.pi / 4


def check_placement(reach: Reach, part: PartSpec, offset: float, yaw: float) -> None:
    """
    Refuse a placement the jaws cannot take.

    :param reach: the jaws' workspace
    :param part: the part
    :param offset: a, the gap between the part and the stop S, m
    :param yaw: psi, rad
    :raises ValueError: a gap or yaw out of range, a part too large for the jaws
    """
    if not (math.isfinite(offset) and 0.0 <= offset <= reach.max_offset):
        raise ValueError(f'offset {offset} m is outside [0, {reach.max_offset:.3f}] m')
    if not (math.isfinite(yaw) and abs(yaw) < MAX_YAW):
        raise ValueError(f'yaw {yaw} rad is outside (-pi/4, pi/4)')
    if part.height > reach.max_height:
        raise ValueError(f'part height {part.height:.4f} m exceeds the open jaw clearance '
                         f'{reach.max_height:.4f} m')
    if part.length > reach.max_length:
        raise ValueError(f'part length {part.length:.4f} m exceeds the '
                         f'{reach.max_length:.4f} m between the walls')


class PlacedPart:
    """A part's rigid body in a pybullet client, with its nominal outline."""

    def __init__(self, client: BulletClient, model: GripperModel, part: PartSpec, offset: float,
                 yaw: float) -> None:
        """
        Create the part's body on the guide (see :meth:`SimulatedGripper.spawn_part`).

        The part lies with its axis along +Y, its end face on the wall (y = 0; the rigid
        design: wall 8 at y = -b), its nearest point at ``offset`` from the stop S, turned by
        ``yaw`` (psi) about +Z.

        :param client: the pybullet client (it carries its client id)
        :param model: the gripper's design
        :param part: the part (checked with :func:`check_placement`)
        :param offset: a, m
        :param yaw: psi, rad
        """
        self._client = client
        self.spec = part
        polygon = part.polygon(model.settings.cylinder_sides)
        centroid = polygon_centroid(polygon)
        section = polygon - centroid
        half = part.length / 2
        # Section (u, v) -> (x, z); axis along y. Vertices relative to the centre of mass: the
        # nominal outline, which the geometric queries (gap, pose, pictures) read.
        vertices = _extrude(section, half)
        mass = part.mass(model.part_density)
        inertia, orientation = _part_inertia(polygon, part.length, mass)
        rotation = np.array(pybullet.getMatrixFromQuaternion(
            pybullet.getQuaternionFromEuler((0, 0, yaw)))).reshape(3, 3)
        placed = vertices @ rotation.T
        wall_y = -model.extra['params'].b if model.design == 'rigid' else 0.0
        centre = np.array([offset - placed[:, 0].min(), wall_y + 2e-4 - placed[:, 1].min(),
                           1e-4 - placed[:, 2].min()])
        # A convex hull's collision margin (``simulation.part_margin``; pybullet's default is
        # 1 mm) lies outside its vertices: with true_size the hull is the section moved in by the
        # margin on every face, so that hull and margin make the nominal prism with its edges
        # rounded by the margin; without it the part collides as its outline grown by it.
        own_margin = model.settings.part_margin
        hull_margin = DEFAULT_MARGIN if own_margin is None else own_margin
        margin = hull_margin if model.settings.true_size else 0.0
        shape = client.createCollisionShape(
            pybullet.GEOM_MESH,
            vertices=_extrude(_inset(section, margin), half - margin).tolist())
        visual = client.createVisualShape(pybullet.GEOM_MESH, vertices=vertices.tolist(),
                                          indices=_hull_indices(len(section)),
                                          rgbaColor=(0.95, 0.75, 0.1, 1))
        base_orientation = pybullet.getQuaternionFromEuler((0, 0, yaw))
        # pybullet reports the inertial frame; this undoes its rotation to give the part's frame.
        self._from_inertial = pybullet.invertTransform((0.0, 0.0, 0.0), orientation)
        #: The pybullet body id.
        self.body = client.createMultiBody(
            mass, shape, visual, basePosition=centre.tolist(),
            baseOrientation=base_orientation, baseInertialFramePosition=(0, 0, 0),
            baseInertialFrameOrientation=orientation)
        client.setCollisionFilterGroupMask(self.body, -1, PART_GROUP,
                                           SURFACE_GROUP | CLAMP_GROUP)
        # With friction anchors a contact holds the point where it started sticking and its
        # friction corrects the drift from it (Bullet's positional friction correction); without
        # them the iterative solver lets a part wedged within its friction cone creep.
        client.changeDynamics(self.body, -1, lateralFriction=model.friction['part'],
                              localInertiaDiagonal=inertia.tolist(),
                              frictionAnchor=int(model.settings.friction_anchor))
        if own_margin is not None:
            client.changeDynamics(self.body, -1, collisionMargin=own_margin)
        self.mass = mass
        #: Where the wall the part's end face is placed on lies, y in m.
        self.wall_y = wall_y
        #: How far the collision shape lies outside the outline, m (0 with true_size).
        self.outside = 0.0 if model.settings.true_size else hull_margin
        self._vertices = vertices
        self._frame: 'tuple[tuple, tuple, NDArray[np.float64]] | None' = None

    def moved(self) -> None:
        """Forget the pose read last (call after every change of the simulation)."""
        self._frame = None

    def frame(self) -> tuple[tuple, tuple, NDArray[np.float64]]:
        """
        Return the part's frame: position (m), quaternion [x, y, z, w], rotation matrix (3, 3).

        Kept until :meth:`moved`: a control period asks for the gap, the weight and the axis of
        one pose.
        """
        if self._frame is None:
            position, orientation = self._client.getBasePositionAndOrientation(
                self.body)
            position, orientation = pybullet.multiplyTransforms(position, orientation,
                                                                *self._from_inertial)
            rotation = np.array(pybullet.getMatrixFromQuaternion(orientation)).reshape(3, 3)
            self._frame = (position, orientation, rotation)
        return self._frame

    def pose(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Return the centre of mass [x, y, z] (m) and the orientation [x, y, z, w]."""
        position, orientation, _ = self.frame()
        return np.array(position), np.array(orientation)

    def symmetry(self) -> 'tuple[NDArray[np.float64], NDArray[np.float64]] | None':
        """Return a cylinder's axis (a point in m, a unit direction), None for a prism."""
        if self.spec.shape != 'cylinder':
            return None
        position, _, rotation = self.frame()
        return np.array(position), rotation[:, 1].copy()

    def vertices(self) -> NDArray[np.float64]:
        """Return the hull vertices in the gripper frame, m, shape (V, 3)."""
        position, _, rotation = self.frame()
        return self._vertices @ rotation.T + position

    def gap(self) -> float:
        """Return a, the gap between the part's nearest point and the stop face x = 0, m."""
        position, _, rotation = self.frame()
        # Only the vertices' x is needed: the first row of the rotation.
        return float((self._vertices @ rotation[0]).min() + position[0])

    def pull_out(self) -> None:
        """Take the part's friction away and pull it out of the jaws along +Y (a slip)."""
        client = self._client
        client.changeDynamics(self.body, -1, lateralFriction=0.0)
        position, orientation = client.getBasePositionAndOrientation(
            self.body)
        pulled = (position[0], position[1] + 0.5, position[2])
        client.resetBasePositionAndOrientation(self.body, pulled, orientation)
        client.resetBaseVelocity(self.body, (0, 0, 0), (0, 0, 0))

    def pin(self) -> int:
        """
        Wedge the part where it lies, as a burr or a chip on the guide would: a jam.

        A fixed constraint stronger than anything the drive can push (its 10 A limit: about
        100 N m at the gear output); the part then moves no further.

        :return: the constraint's id
        """
        client = self._client
        position, orientation = client.getBasePositionAndOrientation(self.body)
        constraint = client.createConstraint(self.body, -1, -1, -1, pybullet.JOINT_FIXED,
                                             (0, 0, 0), (0, 0, 0), position, (0, 0, 0, 1),
                                             orientation)
        client.changeConstraint(constraint, maxForce=1e4)
        return constraint

    def remove(self) -> None:
        """Remove the body from the client."""
        self._client.removeBody(self.body)


def _part_inertia(polygon: NDArray[np.float64], length: float,
                  mass: float) -> tuple[NDArray[np.float64], tuple]:
    """Principal moments (kg m^2) and the quaternion of their axes for an extruded section."""
    i_uu, i_vv, i_uv = section_inertia(polygon)
    area = polygon_area(polygon)
    density = mass / (area * length)
    # Section coordinates (u, v) are (x, z); the axis is y.
    tensor = density * np.array([
        [length * i_uu + area * length ** 3 / 12, 0.0, -length * i_uv],
        [0.0, length * (i_uu + i_vv), 0.0],
        [-length * i_uv, 0.0, length * i_vv + area * length ** 3 / 12]])
    moments, axes = np.linalg.eigh(tensor)
    if np.linalg.det(axes) < 0:
        axes[:, 0] = -axes[:, 0]
    return moments, _quaternion(axes)


def _quaternion(matrix: NDArray[np.float64]) -> tuple[float, float, float, float]:
    """Return the quaternion [x, y, z, w] of a rotation matrix."""
    trace = np.trace(matrix)
    if trace > 0:
        s = 2.0 * math.sqrt(1.0 + trace)
        return ((matrix[2, 1] - matrix[1, 2]) / s, (matrix[0, 2] - matrix[2, 0]) / s,
                (matrix[1, 0] - matrix[0, 1]) / s, s / 4)
    i = int(np.argmax(np.diag(matrix)))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2.0 * math.sqrt(1.0 + matrix[i, i] - matrix[j, j] - matrix[k, k])
    q = [0.0, 0.0, 0.0, 0.0]
    q[i] = s / 4
    q[j] = (matrix[j, i] + matrix[i, j]) / s
    q[k] = (matrix[k, i] + matrix[i, k]) / s
    q[3] = (matrix[k, j] - matrix[j, k]) / s
    return tuple(q)


def _extrude(section: NDArray[np.float64], half: float) -> NDArray[np.float64]:
    """Return the vertices (u, -half, v), (u, +half, v) of a section (K, 2) extruded along Y."""
    return np.array([[u, y, v] for u, v in section for y in (-half, half)])


def _inset(section: NDArray[np.float64], distance: float) -> NDArray[np.float64]:
    """
    Return a convex polygon (K, 2), either orientation, with every edge moved in by ``distance``.

    Each vertex goes to the meeting point of its two edges' moved lines: along the bisector of
    the inward normals by distance / cos(half the turn between them).
    """
    edges = np.roll(section, -1, axis=0) - section
    edges /= np.linalg.norm(edges, axis=1)[:, None]
    sign = 1.0 if polygon_area(section) > 0 else -1.0
    normals = sign * np.column_stack([-edges[:, 1], edges[:, 0]])   # inward, edge k
    before = np.roll(normals, 1, axis=0)                              # edge k - 1
    bisector = normals + before
    return section + distance * bisector / (1.0 + np.sum(normals * before, axis=1))[:, None]


def _hull_indices(count: int) -> list[int]:
    """Triangles of an extruded convex polygon with vertices (k, -y), (k, +y) interleaved."""
    indices = []
    for k in range(count):
        a, b = 2 * k, 2 * ((k + 1) % count)
        indices += [a, b, a + 1, b, b + 1, a + 1]
    for k in range(1, count - 1):
        indices += [0, 2 * (k + 1), 2 * k, 1, 2 * k + 1, 2 * (k + 1) + 1]
    return indices
