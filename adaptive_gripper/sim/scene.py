"""
The gripper's scene in a pybullet client: the URDF, jaw 1's static surfaces, carriers and pins.

:class:`Scene` loads a :class:`~adaptive_gripper.sim.model.GripperModel` into a client in one
fixed order (same ids, same results), names its joints and links from ``getJointInfo`` and knows
which body is which gripper surface, so it reports the part's contacts (:meth:`Scene.contacts`).
It also computes the linkage's mobility (:meth:`Scene.mobility`). The part is
:mod:`adaptive_gripper.sim.part`'s.
"""

import os
import tempfile

from adaptive_gripper.hardware.contacts import merge_contacts
from adaptive_gripper.hardware.interface import contact_array, CONTACT_DTYPE
from adaptive_gripper.sim.model import GripperModel
from adaptive_gripper.sim.quiet import BulletClient, pybullet, quiet_output
import numpy as np
from numpy.typing import NDArray

# Collision groups: the part collides with jaw 1's surfaces and the clamping link only; the
# linkage passes beside jaw 1 (a planar model of links in planes of their own).
PART_GROUP, SURFACE_GROUP, CLAMP_GROUP = 1, 2, 4


def write_urdf(text: str, path: 'str | None' = None) -> str:
    """
    Write a URDF to a temporary file and return its path (the caller removes it).

    One path per gripper: pybullet keeps what it read from a file path for the life of the
    client, so a new path at every reset would grow it by ~7 kB a grasp. The file need only
    exist while pybullet loads it: ``path`` writes it again under the gripper's path (a new
    one should another process have taken that name meanwhile).
    """
    if path is not None:
        try:
            handle = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
        except FileExistsError:
            return write_urdf(text)
    else:
        handle, path = tempfile.mkstemp(suffix='.urdf', prefix='adaptive_gripper_')
    with os.fdopen(handle, 'w', encoding='utf-8') as stream:
        stream.write(text)
    return path


class Scene:
    """The gripper loaded into a freshly reset pybullet client (no part)."""

    def __init__(self, client: BulletClient, model: GripperModel, urdf_path: str) -> None:
        """
        Reset ``client`` and load the gripper of ``model`` from ``urdf_path`` (its URDF).

        :param client: the pybullet client (it carries its client id)
        :param model: the design (see :func:`adaptive_gripper.sim.model.build_model`)
        :param urdf_path: a file with ``model.urdf`` (see :func:`write_urdf`)
        """
        self._client = client
        self.model = model
        settings = model.settings
        client.resetSimulation()
        client.setPhysicsEngineParameter(
            fixedTimeStep=settings.time_step, numSolverIterations=settings.solver_iterations,
            solverResidualThreshold=settings.solver_residual,
            numSubSteps=0, deterministicOverlappingPairs=1)
        client.setGravity(*settings.gravity_vector)
        with quiet_output():
            self.body = client.loadURDF(urdf_path, useFixedBase=True,
                                        flags=pybullet.URDF_USE_INERTIA_FROM_FILE)
        #: Revolute joints and links by name (jaw 1 is the base, -1).
        self.joints: dict[str, int] = {}
        self.links: dict[str, int] = {'jaw_1': -1}
        for index in range(client.getNumJoints(self.body)):
            info = client.getJointInfo(self.body, index)
            self.links[info[12].decode()] = index
            if info[2] == pybullet.JOINT_REVOLUTE:
                self.joints[info[1].decode()] = index
        self.joint_names = tuple(self.joints)
        self.joint_ids = [self.joints[name] for name in self.joint_names]
        client.setJointMotorControlArray(
            self.body, self.joint_ids, pybullet.VELOCITY_CONTROL,
            forces=[0.0] * len(self.joint_ids))
        #: The gripper surface of each (body, link) the part may touch.
        self.surface_of = {(self.body, self.links[link]): name
                           for link, name in model.surfaces.items()
                           if link not in model.surface_boxes}
        for link, friction in model.friction.items():
            if link in self.links:
                client.changeDynamics(self.body, self.links[link], lateralFriction=friction)
        # Jaw 1's surfaces collide as static bodies of their own: a contact with a link of the
        # linkage's multibody costs the solver several times more than one with a static body.
        for link, (centre, half) in model.surface_boxes.items():
            client.setCollisionFilterGroupMask(self.body, self.links[link], 0, 0)
            shape = client.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half)
            # A speck as its visual: the URDF's link draws the surface (or leaves it out).
            speck = client.createVisualShape(pybullet.GEOM_SPHERE, radius=1e-6)
            static = client.createMultiBody(0.0, shape, speck, centre)
            client.setCollisionFilterGroupMask(static, -1, SURFACE_GROUP, PART_GROUP)
            client.changeDynamics(static, -1, lateralFriction=model.friction[link])
            self.surface_of[(static, -1)] = model.surfaces[link]
        self.carried = [self._carry(link) for link in model.carried_shapes]
        for link, surface in model.surfaces.items():
            if link not in model.surface_boxes and link not in model.carried_shapes:
                # A clamping link of the multibody itself (the rigid design's link 7).
                client.setCollisionFilterGroupMask(self.body, self.links[link], CLAMP_GROUP,
                                                   PART_GROUP)
        self.closures = [self._pin(a, b, point) for a, b, point in model.closures]
        self.motor_id = self.joints[model.motor_joint]
        info = client.getJointInfo(self.body, self.motor_id)
        #: The motor joint's range, rad: (open, closed).
        self.motor_range = (info[8], info[9])
        #: Spring-damper gains by joint id (see the drive's spring_torque).
        self.spring_ids = {self.joints[name]: gains for name, gains in model.springs.items()}

    def contacts(self, part_body: 'int | None') -> NDArray[np.void]:
        """
        Return the part's contacts with the gripper's surfaces (near-duplicates merged).

        :return: an array of :data:`~adaptive_gripper.hardware.interface.CONTACT_DTYPE`
        """
        if part_body is None:
            return contact_array(())
        settings = self.model.settings
        tolerance, surface_of = settings.contact_tolerance, self.surface_of
        raw = []
        for point in self._client.getContactPoints(bodyA=part_body):
            surface = surface_of.get((point[2], point[4]))
            if surface is None or point[8] > tolerance:
                continue
            # normalOnB points from the gripper (B) toward the part (A): the action on the part;
            # the lateral friction forces along their directions act on the part (A) too.
            (ax, ay, az), (bx, by, bz) = point[11], point[13]
            first, second = float(point[10]), float(point[12])
            raw.append((surface, point[6], point[7], max(0.0, float(point[9])),
                        (first * ax + second * bx, first * ay + second * by,
                         first * az + second * bz)))
        return merge_contacts(np.array(raw, dtype=CONTACT_DTYPE), settings.merge_distance, 0.05)

    def com_frame(self, link: int) -> tuple:
        """Return a link's centre-of-mass frame: position (m), quaternion [x, y, z, w]."""
        state = self._client.getLinkState(self.body, link)
        return state[0], state[1]

    def _local(self, link: int, point: 'tuple | NDArray[np.float64]') -> tuple:
        """Return a world point in the link's centre-of-mass frame."""
        position, orientation = self.com_frame(link)
        inverse = pybullet.invertTransform(position, orientation)
        return pybullet.multiplyTransforms(inverse[0], inverse[1], list(point),
                                           (0, 0, 0, 1))[0]

    def _carry(self, link_name: str) -> int:
        """
        Move a link's collision box to a light rigid body fixed to the link; return its id.

        A contact with a link of the multibody costs the solver a pass through the whole tree
        per row and iteration; with a rigid body fixed to the link it costs one fixed constraint
        whatever the number of contact points.
        """
        client, link = self._client, self.links[link_name]
        shape = client.getCollisionShapeData(self.body, link)[0]
        client.setCollisionFilterGroupMask(self.body, link, 0, 0)
        com = self.com_frame(link)
        world = pybullet.multiplyTransforms(com[0], com[1], shape[5], shape[6])
        box = client.createCollisionShape(pybullet.GEOM_BOX,
                                          halfExtents=[v / 2 for v in shape[3]])
        mass = self.model.part_density * float(np.prod(shape[3]))
        speck = client.createVisualShape(pybullet.GEOM_SPHERE, radius=1e-6)
        carrier = client.createMultiBody(mass, box, speck, world[0], world[1])
        client.setCollisionFilterGroupMask(carrier, -1, CLAMP_GROUP, PART_GROUP)
        client.changeDynamics(carrier, -1, lateralFriction=self.model.friction[link_name])
        inverse = pybullet.invertTransform(*com)
        relative = pybullet.multiplyTransforms(inverse[0], inverse[1], *world)
        constraint = client.createConstraint(
            self.body, link, carrier, -1, pybullet.JOINT_FIXED, (0, 0, 0), relative[0],
            (0, 0, 0), relative[1], (0, 0, 0, 1))
        client.changeConstraint(constraint, maxForce=1e4)
        self.surface_of[(carrier, -1)] = self.model.surfaces[link_name]
        return carrier

    def _pin(self, link_a: str, link_b: str, point: tuple[float, float, float]) -> int:
        """Close a loop: a pin joint (point-to-point constraint) at a world point."""
        a, b = self.links[link_a], self.links[link_b]
        constraint = self._client.createConstraint(
            self.body, a, self.body, b, pybullet.JOINT_POINT2POINT, (0, 1, 0),
            self._local(a, point), self._local(b, point))
        self._client.changeConstraint(constraint, maxForce=1e4)
        return constraint

    def mobility(self, joint_b_locked: bool) -> int:
        """
        Return the mobility of the linkage in its present pose (parts ignored).

        Computed, not counted: the Jacobian of the loop-closure pins (and of joint B's lock)
        with respect to the tree's joint angles, by finite differences; mobility = number of
        joints - rank. The simulation state is restored afterwards.

        :param joint_b_locked: joint B is locked (its angle is held)
        """
        client, body = self._client, self.body
        saved = client.saveState()
        angles = np.array([s[0] for s in client.getJointStates(body, self.joint_ids)])

        def residual(values: NDArray[np.float64]) -> NDArray[np.float64]:
            for joint, value in zip(self.joint_ids, values):
                client.resetJointState(body, joint, value)
            errors = []
            for constraint in self.closures:
                info = client.getConstraintInfo(constraint)
                points = []
                for link, pivot in ((info[1], info[6]), (info[3], info[7])):
                    position, orientation = self.com_frame(link)
                    points.append(np.array(pybullet.multiplyTransforms(
                        position, orientation, pivot, (0, 0, 0, 1))[0]))
                errors.extend((points[0] - points[1])[[0, 2]])
            if joint_b_locked:
                errors.append(values[self.joint_names.index(self.model.lockable_joint)])
            return np.array(errors)

        base = residual(angles)
        step = 1e-6
        jacobian = np.zeros((len(base), len(angles)))
        for column in range(len(angles)):
            shifted = angles.copy()
            shifted[column] += step
            jacobian[:, column] = (residual(shifted) - base) / step
        client.restoreState(saved)
        client.removeState(saved)
        rank = np.linalg.matrix_rank(jacobian, tol=1e-6) if len(base) else 0
        return len(angles) - int(rank)
