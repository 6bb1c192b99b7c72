"""
The pybullet simulation backend of the gripper hardware interface.

:class:`SimulatedGripper` takes a pybullet client connected with DIRECT (no display) and a
:class:`~adaptive_gripper.sim.model.GripperModel`; :func:`create_simulation` makes both. The
physics steps at a fixed time step (1 kHz by default) and is deterministic for a given
configuration: same commands, same results. Per step, the DC-motor model
(:mod:`adaptive_gripper.hardware.motor`) turns the commanded voltage into the torque on the motor
joint, and the torsion spring-dampers of joints B and F act on the linkage. Joint B is locked by
a fixed pybullet constraint at its present angle.

The gripper frame is pybullet's world frame; gravity is turned by the configured tilt about X.

It implements :class:`~adaptive_gripper.hardware.interface.SimulationControls` (spawn a part,
reset the scene, inject a fault: :meth:`~SimulatedGripper.inject_fault`). Injected faults act on
the physics (a blocked rotor, a frozen encoder, a dead supply, a part pulled out, an exception in
the backend, a late control tick) and the simulated drive reports them in the state's ``faults``
and ``fault_kinds`` as a real drive's status word would, until :meth:`clear_faults`.

Further sim-only extras (not in any interface): :meth:`~SimulatedGripper.remove_part`,
:meth:`~SimulatedGripper.part_gap`, :meth:`~SimulatedGripper.part_pose`,
:meth:`~SimulatedGripper.part_weight_wrench`, :meth:`~SimulatedGripper.mechanism_dof`,
:meth:`~SimulatedGripper.render`. The limits a driver validates goals against (the largest part
the open jaw clears, the largest offset) are in its capabilities' ``reach``. Limits of the model:
the linkage is planar and only the contact link (and jaw 1's surfaces) collide with the part; the
other links are assumed to pass beside it.
"""

import contextlib
import ctypes
import math
import os
import sys
import tempfile
from typing import Iterator, Optional

from adaptive_gripper.hardware.contacts import merge_contacts
from adaptive_gripper.hardware.interface import (Capabilities, check_sim_fault, Contact,
                                                 DriveCommand, GripperHardware, HardwareError,
                                                 HardwareState, MotorReading,
                                                 SimulationControls, UnsupportedCommand)
from adaptive_gripper.hardware.motor import DCMotor, load_motor_params, MotorParams
from adaptive_gripper.parts import PartSpec, polygon_area, polygon_centroid, section_inertia
from adaptive_gripper.sim.model import (build_model, description_urdf, GripperModel,
                                        load_config, Reach)
import numpy as np
from numpy.typing import NDArray


@contextlib.contextmanager
def _quiet_output() -> Iterator[None]:
    """
    Send what the C library prints on stdout and stderr meanwhile to /dev/null.

    pybullet prints its build time on import and importer warnings, which would spoil the JSON
    that commands write on stdout and their one-line errors on stderr.
    """
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    try:
        with open(os.devnull, 'w') as sink:
            os.dup2(sink.fileno(), 1)
            os.dup2(sink.fileno(), 2)
            try:
                yield
            finally:
                ctypes.CDLL(None).fflush(None)
                os.dup2(saved[0], 1)
                os.dup2(saved[1], 2)
    finally:
        for descriptor in saved:
            os.close(descriptor)


with _quiet_output():
    import pybullet

# Collision groups: the part collides with jaw 1's surfaces and the clamping link only; the
# linkage passes beside jaw 1 (a planar model of links in planes of their own).
_PART_GROUP, _SURFACE_GROUP, _CLAMP_GROUP = 1, 2, 4

# Collision margin of a convex hull (pybullet's default for shapes it creates), m: Bullet adds
# it around the hull's vertices, so a part's hull is made this much smaller on every face.
_HULL_MARGIN = 0.001

# The engine may apply up to this multiple of the gearmotor's torque at its current limit to
# hold the motor joint at the motor model's speed (beyond it, the gear train gives).
_DRIVE_MARGIN = 1.5

# Within this angle (rad) of a motor end stop the jaw counts as on it.
_END_STOP_BAND = 1e-3

# Vertical field of view of the rendering camera, deg.
_FIELD_OF_VIEW = 40.0

# Opening: voltage per rad of remaining travel, and the angle (rad) counted as open.
_OPEN_GAIN = 40.0
_OPEN_TOLERANCE = 0.01

# Injected faults: a stuck control tick lasts this long by default, s; the simulated drive flags
# a blocked rotor after it has been driven this long without turning, s.
_STUCK_TICK = 0.15
_BLOCKED_DETECT = 0.02


class InjectedFault(HardwareError):
    """The exception a ``backend_exception`` fault raises from the next step."""


class SimulatedGripper(GripperHardware, SimulationControls):
    """A simulated gripper (adaptive or rigid design) with its DC motor, in one pybullet client."""

    #: A part is spawned turned by less than this about Z, rad (exclusive).
    max_yaw = math.pi / 4

    def __init__(self, client: int, model: GripperModel,
                 motor_params: 'MotorParams | None' = None) -> None:
        """
        Load the gripper into ``client`` (connected with ``pybullet.DIRECT``).

        :param client: pybullet physics client id; this object steps it and owns its contents
        :param model: the design (see :func:`adaptive_gripper.sim.model.build_model`)
        :param motor_params: the DC motor (None: config/motor.yaml)
        """
        self._client = client
        self._urdf_path: 'str | None' = None
        self.model = model
        self.motor = DCMotor(motor_params or load_motor_params())
        self._steps = 0
        self._build()

    def _build(self) -> None:
        """(Re)load everything into the client, in one fixed order (same ids, same results)."""
        client, model = self._client, self.model
        settings = model.settings
        self._dt = settings.time_step
        pybullet.resetSimulation(physicsClientId=client)
        pybullet.setPhysicsEngineParameter(
            fixedTimeStep=self._dt, numSolverIterations=settings.solver_iterations,
            solverResidualThreshold=settings.solver_residual,
            numSubSteps=0, deterministicOverlappingPairs=1, physicsClientId=client)
        pybullet.setGravity(*settings.gravity_vector, physicsClientId=client)
        self.body = self._load_urdf(model.urdf)
        self.joints: dict[str, int] = {}
        self.links: dict[str, int] = {'jaw_1': -1}
        for index in range(pybullet.getNumJoints(self.body, physicsClientId=client)):
            info = pybullet.getJointInfo(self.body, index, physicsClientId=client)
            self.links[info[12].decode()] = index
            if info[2] == pybullet.JOINT_REVOLUTE:
                self.joints[info[1].decode()] = index
        self.joint_names = tuple(self.joints)
        self._joint_ids = [self.joints[name] for name in self.joint_names]
        pybullet.setJointMotorControlArray(
            self.body, self._joint_ids, pybullet.VELOCITY_CONTROL,
            forces=[0.0] * len(self._joint_ids), physicsClientId=client)
        self._surface_of = {(self.body, self.links[link]): name
                            for link, name in model.surfaces.items()
                            if link not in model.surface_boxes}
        for link, friction in model.friction.items():
            if link in self.links:
                pybullet.changeDynamics(self.body, self.links[link], lateralFriction=friction,
                                        physicsClientId=client)
        # Jaw 1's surfaces collide as static bodies of their own: a contact with a link of the
        # linkage's multibody costs the solver several times more than one with a static body.
        for link, (centre, half) in model.surface_boxes.items():
            pybullet.setCollisionFilterGroupMask(self.body, self.links[link], 0, 0,
                                                 physicsClientId=client)
            shape = pybullet.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half,
                                                  physicsClientId=client)
            # A speck as its visual: the URDF's link draws the surface (or leaves it out).
            speck = pybullet.createVisualShape(pybullet.GEOM_SPHERE, radius=1e-6,
                                               physicsClientId=client)
            static = pybullet.createMultiBody(0.0, shape, speck, centre, physicsClientId=client)
            pybullet.setCollisionFilterGroupMask(static, -1, _SURFACE_GROUP, _PART_GROUP,
                                                 physicsClientId=client)
            pybullet.changeDynamics(static, -1, lateralFriction=model.friction[link],
                                    physicsClientId=client)
            self._surface_of[(static, -1)] = model.surfaces[link]
        self._carried = [self._carry(link) for link in model.carried_shapes]
        for link, surface in model.surfaces.items():
            if link not in model.surface_boxes and link not in model.carried_shapes:
                # A clamping link of the multibody itself (the rigid design's link 7).
                pybullet.setCollisionFilterGroupMask(self.body, self.links[link], _CLAMP_GROUP,
                                                     _PART_GROUP, physicsClientId=client)
        self._closures = [self._pin(a, b, point) for a, b, point in model.closures]
        self._motor_id = self.joints[model.motor_joint]
        info = pybullet.getJointInfo(self.body, self._motor_id, physicsClientId=client)
        self._motor_range = (info[8], info[9])
        self._spring_ids = {self.joints[name]: gains for name, gains in model.springs.items()}
        self._lock: Optional[float] = None
        self._opening = False
        self._faults: list[tuple[str, str]] = []
        self._injected: dict[str, float] = {}
        self._frozen_position = 0.0
        self._blocked_since: Optional[float] = None
        self._part: Optional[int] = None
        self._part_spec: Optional[PartSpec] = None
        self._part_vertices = np.zeros((0, 3))
        self._part_mass = 0.0
        self._inertial_offset = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
        self._frame: 'tuple[tuple, tuple, NDArray[np.float64]] | None' = None
        self._state = self._read_state()

    # --- construction -------------------------------------------------------------------------

    def _load_urdf(self, text: str) -> int:
        # One file per gripper, written once: pybullet keeps what it read from a file path for
        # the life of the client, so a new path at every reset would grow it by ~7 kB a grasp.
        if self._urdf_path is None:
            handle, path = tempfile.mkstemp(suffix='.urdf', prefix='adaptive_gripper_')
            with os.fdopen(handle, 'w', encoding='utf-8') as stream:
                stream.write(text)
            self._urdf_path = path
        with _quiet_output():
            return pybullet.loadURDF(self._urdf_path, useFixedBase=True,
                                     flags=pybullet.URDF_USE_INERTIA_FROM_FILE,
                                     physicsClientId=self._client)

    def _com_frame(self, link: int) -> tuple:
        state = pybullet.getLinkState(self.body, link, physicsClientId=self._client)
        return state[0], state[1]

    def _local(self, link: int, point: 'tuple | NDArray[np.float64]') -> tuple:
        """Return a world point in the link's centre-of-mass frame."""
        position, orientation = self._com_frame(link)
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
        shape = pybullet.getCollisionShapeData(self.body, link, physicsClientId=client)[0]
        pybullet.setCollisionFilterGroupMask(self.body, link, 0, 0, physicsClientId=client)
        com = self._com_frame(link)
        world = pybullet.multiplyTransforms(com[0], com[1], shape[5], shape[6])
        box = pybullet.createCollisionShape(pybullet.GEOM_BOX,
                                            halfExtents=[v / 2 for v in shape[3]],
                                            physicsClientId=client)
        mass = self.model.part_density * float(np.prod(shape[3]))
        speck = pybullet.createVisualShape(pybullet.GEOM_SPHERE, radius=1e-6,
                                           physicsClientId=client)
        carrier = pybullet.createMultiBody(mass, box, speck, world[0], world[1],
                                           physicsClientId=client)
        pybullet.setCollisionFilterGroupMask(carrier, -1, _CLAMP_GROUP, _PART_GROUP,
                                             physicsClientId=client)
        pybullet.changeDynamics(carrier, -1, lateralFriction=self.model.friction[link_name],
                                physicsClientId=client)
        inverse = pybullet.invertTransform(*com)
        relative = pybullet.multiplyTransforms(inverse[0], inverse[1], *world)
        constraint = pybullet.createConstraint(
            self.body, link, carrier, -1, pybullet.JOINT_FIXED, (0, 0, 0), relative[0],
            (0, 0, 0), relative[1], (0, 0, 0, 1), physicsClientId=client)
        pybullet.changeConstraint(constraint, maxForce=1e4, physicsClientId=client)
        self._surface_of[(carrier, -1)] = self.model.surfaces[link_name]
        return carrier

    def _pin(self, link_a: str, link_b: str, point: tuple[float, float, float]) -> int:
        """Close a loop: a pin joint (point-to-point constraint) at a world point."""
        a, b = self.links[link_a], self.links[link_b]
        constraint = pybullet.createConstraint(
            self.body, a, self.body, b, pybullet.JOINT_POINT2POINT, (0, 1, 0),
            self._local(a, point), self._local(b, point), physicsClientId=self._client)
        pybullet.changeConstraint(constraint, maxForce=1e4, physicsClientId=self._client)
        return constraint

    # --- GripperHardware ----------------------------------------------------------------------

    @property
    def design(self) -> str:
        """Return 'adaptive' or 'rigid'."""
        return self.model.design

    @property
    def time_step(self) -> float:
        """Return the physics time step in s."""
        return self._dt

    @property
    def reach(self) -> Reach:
        """Return the workspace limits a part must satisfy (sim-only; see :class:`Reach`)."""
        return self.model.reach

    @property
    def capabilities(self) -> Capabilities:
        """Return what the simulation senses (everything, contacts included) and its limits."""
        params = self.motor.params
        return Capabilities(senses_contacts=True, joint_b_lock=bool(self.model.lockable_joint),
                            stroke=tuple(self._motor_range), min_current=1e-3,
                            max_current=params.max_current,
                            supply_voltage=params.supply_voltage, reach=self.model.reach)

    @property
    def client(self) -> int:
        """Return the pybullet client id."""
        return self._client

    def write(self, command: DriveCommand) -> None:
        """
        Command the drive; every value is checked before any is applied.

        Voltage in V (clipped to the supply; ends an :meth:`open_jaws`), current limit in A
        (ValueError outside (0, max_current]), joint B.
        """
        if command.voltage is not None and not math.isfinite(command.voltage):
            raise ValueError(f'voltage must be finite, got {command.voltage}')
        if command.current_limit is not None:
            self.motor.set_current_limit(command.current_limit)
        if command.joint_b_locked is not None:
            self._set_joint_b_locked(bool(command.joint_b_locked))
        if command.voltage is not None:
            self.motor.set_voltage(command.voltage)
            self._opening = False

    def _set_joint_b_locked(self, locked: bool) -> None:
        """
        Lock joint B at its present angle, or free it (adaptive design only).

        The lock is the joint's own constraint row in the solver (a position servo of the
        configured strength, as a brake on the pin): one row, so it cannot fight the joint.
        """
        name = self.model.lockable_joint
        if not name:
            raise UnsupportedCommand(f'the {self.design} design has no joint B')
        joint = self.joints[name]
        client = self._client
        if locked and self._lock is None:
            self._lock = pybullet.getJointState(self.body, joint, physicsClientId=client)[0]
            pybullet.setJointMotorControl2(self.body, joint, pybullet.POSITION_CONTROL,
                                           targetPosition=self._lock, targetVelocity=0.0,
                                           force=self.model.lock_force, positionGain=0.2,
                                           velocityGain=1.0, physicsClientId=client)
        elif not locked and self._lock is not None:
            self._lock = None
            pybullet.setJointMotorControl2(self.body, joint, pybullet.VELOCITY_CONTROL,
                                           force=0.0, physicsClientId=client)
        self._state = self._read_state()

    @property
    def joint_b_locked(self) -> bool:
        """Return whether joint B is locked."""
        return self._lock is not None

    def open_jaws(self) -> None:
        """Drive the motor back to its open position (angle 0), then stop it."""
        self._opening = True

    def clear_faults(self) -> None:
        """Clear latched faults and end injected ones; the motor is left at 0 V."""
        if 'part_slip' in self._injected:
            self.remove_part()
        self._faults.clear()
        self._injected.clear()
        self._blocked_since = None
        self.motor.set_voltage(0.0)
        self._opening = False
        self._state = self._read_state()

    def inject_fault(self, kind: str, duration: float = 0.0) -> str:
        """
        Inject a fault from the next step on, until :meth:`clear_faults` (or :meth:`reset`).

        - ``motor_stall``: the rotor is blocked (the motor joint holds); the drive flags it
          once driven 20 ms without turning.
        - ``encoder_loss``: the encoder reading freezes at its present value, velocity 0.
        - ``power_loss``: the drive's supply drops to 0 V (no torque, supply reads 0).
        - ``part_slip``: the part loses its friction and is pulled out along +Y.
        - ``backend_exception``: the next step raises :class:`InjectedFault`.
        - ``stuck_tick``: the next step lasts ``duration`` s (default 0.15) instead of one
          control period: the motor runs on unsupervised, as behind a stuck control tick.

        :return: what was injected, in words
        :raises ValueError: an unknown kind, a bad duration, part_slip without a part
        """
        check_sim_fault(kind, duration)
        if kind == 'part_slip' and self._part is None:
            raise ValueError('part_slip needs a part in the gripper: spawn one first')
        stamp = self._steps * self._dt
        self._injected[kind] = duration or _STUCK_TICK
        client = self._client
        if kind == 'encoder_loss':
            self._frozen_position = self._state.motor.position
            self._flag('encoder_loss', 'encoder lost: the motor position reading is frozen at '
                       f'{self._frozen_position:.4f} rad')
        elif kind == 'power_loss':
            self._flag('power_loss', 'power lost: the drive supply is at 0 V')
        elif kind == 'part_slip':
            pybullet.changeDynamics(self._part, -1, lateralFriction=0.0, physicsClientId=client)
            position, orientation = pybullet.getBasePositionAndOrientation(
                self._part, physicsClientId=client)
            pulled = (position[0], position[1] + 0.5, position[2])
            pybullet.resetBasePositionAndOrientation(self._part, pulled, orientation,
                                                     physicsClientId=client)
            pybullet.resetBaseVelocity(self._part, (0, 0, 0), (0, 0, 0), physicsClientId=client)
            self._flag('part_slip', 'part slipped: it lost its grip and was pulled out of the '
                       'jaws')
        self._state = self._read_state()
        what = {'motor_stall': 'rotor blocked', 'encoder_loss': 'encoder frozen',
                'power_loss': 'supply at 0 V', 'part_slip': 'part pulled out',
                'backend_exception': 'the next step raises',
                'stuck_tick': f'the next step lasts {self._injected[kind]:g} s'}[kind]
        return f'{kind} injected at t = {stamp:.3f} s: {what}'

    def _flag(self, kind: str, text: str) -> None:
        if all(existing != kind for existing, _ in self._faults):
            self._faults.append((kind, text))

    def read(self) -> HardwareState:
        """Return the latest state without advancing."""
        return self._state

    def step(self, duration: float) -> HardwareState:
        """Advance by ``duration`` s, rounded to whole physics steps (at least one)."""
        if not (math.isfinite(duration) and duration >= 0):
            raise ValueError(f'duration must be a non-negative number of s, got {duration}')
        injected = self._injected
        if injected.pop('backend_exception', None) is not None:
            self._flag('backend_exception', 'injected backend exception')
            raise InjectedFault('injected backend exception in the simulation step')
        stuck = injected.pop('stuck_tick', None)
        steps = max(1, int(round((stuck or duration) / self._dt)))
        client, body, motor = self._client, self.body, self.motor
        blocked = 'motor_stall' in injected
        unpowered = 'power_loss' in injected
        locked_b = self.joints.get(self.model.lockable_joint) if self._lock is not None else None
        # The springs of the free joints (a locked joint B is held by its brake alone), looked up
        # once: the loop below runs at the physics rate.
        free = [(joint, gains) for joint, gains in self._spring_ids.items() if joint != locked_b]
        free_ids = [joint for joint, _ in free]
        free_gains = [gains for _, gains in free]
        ids = [self._motor_id] + free_ids
        drive_force = _DRIVE_MARGIN * motor.params.output_torque(motor.current_limit)
        upper, lower = (self._motor_range[1] - _END_STOP_BAND,
                        self._motor_range[0] + _END_STOP_BAND)
        for _ in range(steps):
            states = pybullet.getJointStates(body, ids, physicsClientId=client)
            if self._opening:
                remaining = states[0][0]
                if remaining <= _OPEN_TOLERANCE:
                    self._opening = False
                    motor.set_voltage(0.0)
                else:
                    motor.set_voltage(-min(motor.params.supply_voltage, _OPEN_GAIN * remaining))
            # The gearmotor is a speed source for the engine: the torque its velocity motor
            # needed last step is the load the motor model's rotor feels (DCMotor.advance). A
            # load beyond the drive's strength stops the joint, and the rotor with it (they
            # are geared together): the model then takes the joint's speed.
            angle, joint_speed, _, load = states[0]
            if unpowered:
                motor.voltage_command = 0.0
            if abs(load) >= 0.999 * drive_force:
                motor.velocity = joint_speed
            if blocked:
                motor.velocity = 0.0
                motor.step(self._dt, 0.0)
                speed = 0.0
            else:
                speed = motor.advance(self._dt, load)
            # The jaw's end stops are rigid: the rotor stops there (its momentum is lost).
            if (angle >= upper and speed > 0) or (angle <= lower and speed < 0):
                speed = motor.velocity = 0.0
            pybullet.setJointMotorControl2(body, self._motor_id, pybullet.VELOCITY_CONTROL,
                                           targetVelocity=speed,
                                           force=drive_force * (100.0 if blocked else 1.0),
                                           physicsClientId=client)
            pybullet.setJointMotorControlArray(
                body, free_ids, pybullet.TORQUE_CONTROL,
                forces=[_spring_torque(spring, state[0], state[1])
                        for state, spring in zip(states[1:], free_gains)],
                physicsClientId=client)
            pybullet.stepSimulation(physicsClientId=client)
        self._steps += steps
        if blocked:
            self._detect_blocked()
        self._state = self._read_state()
        return self._state

    def _detect_blocked(self) -> None:
        """Flag a rotor driven without turning for _BLOCKED_DETECT s (the drive's protection)."""
        stamp = self._steps * self._dt
        if abs(self.motor.voltage_command) < 0.5:
            self._blocked_since = None
            return
        if self._blocked_since is None:
            self._blocked_since = stamp
        if stamp - self._blocked_since >= _BLOCKED_DETECT - 1e-9:
            self._flag('motor_stall', 'motor stalled: the rotor is blocked (driven at '
                       f'{self.motor.voltage_command:.1f} V, no encoder counts)')

    def close(self) -> None:
        """Disconnect the pybullet client and remove its URDF file (idempotent)."""
        if self._client is not None and pybullet.isConnected(self._client):
            pybullet.disconnect(self._client)
        if self._urdf_path is not None:
            with contextlib.suppress(OSError):
                os.unlink(self._urdf_path)
            self._urdf_path = None

    # --- state --------------------------------------------------------------------------------

    def _read_state(self) -> HardwareState:
        self._frame = None
        states = pybullet.getJointStates(self.body, self._joint_ids, physicsClientId=self._client)
        motor_state = states[self.joint_names.index(self.model.motor_joint)]
        motor = self.motor
        position, velocity = motor_state[0], motor_state[1]
        if 'encoder_loss' in self._injected:
            position, velocity = self._frozen_position, 0.0
        reading = MotorReading(voltage=motor.voltage, current=motor.current,
                               velocity=velocity, position=position,
                               current_limit=motor.current_limit, limiting=motor.limiting)
        return HardwareState(
            stamp=self._steps * self._dt, motor=reading, joint_names=self.joint_names,
            joint_positions=tuple(s[0] for s in states),
            joint_velocities=tuple(s[1] for s in states),
            joint_b_locked=self._lock is not None, contacts=self._contacts(),
            faults=tuple(text for _, text in self._faults),
            fault_kinds=tuple(kind for kind, _ in self._faults),
            supply_voltage=0.0 if 'power_loss' in self._injected
            else motor.params.supply_voltage)

    def _contacts(self) -> tuple[Contact, ...]:
        """Return the part's contacts with the gripper's surfaces (near-duplicates merged)."""
        if self._part is None:
            return ()
        tolerance = self.model.settings.contact_tolerance
        raw = []
        for point in pybullet.getContactPoints(bodyA=self._part, physicsClientId=self._client):
            surface = self._surface_of.get((point[2], point[4]))
            if surface is None or point[8] > tolerance:
                continue
            # normalOnB points from the gripper (B) toward the part (A): the action on the part.
            raw.append(Contact(surface, np.array(point[6]), np.array(point[7]),
                               max(0.0, float(point[9]))))
        return tuple(merge_contacts(raw, self.model.settings.merge_distance, 0.05))

    # --- sim-only extras ----------------------------------------------------------------------

    def spawn_part(self, part: PartSpec, offset: float, yaw: float = 0.0) -> None:
        """
        Place a part on the guide and let it settle (sim-only).

        The scene starts afresh (see :meth:`reset`: jaws open, joint B free, motor off, the
        previous part gone), so a grasp of a spawned part gives the same result whatever ran
        before. The part lies with its axis along +Y, its end face on the wall (y = 0; the rigid
        design: wall 8 at y = -b), its nearest point at ``offset`` from the stop S, turned by
        ``yaw`` (psi) about +Z; the physics then runs for the configured settle time.

        :param part: the part (see :mod:`adaptive_gripper.parts`)
        :param offset: a, the gap between the part and the stop S, m (>= 0)
        :param yaw: psi in rad, |psi| < pi/4
        :raises ValueError: a gap or yaw out of range, a part too large for the jaws
        """
        reach = self.reach
        if not (math.isfinite(offset) and 0.0 <= offset <= reach.max_offset):
            raise ValueError(f'offset {offset} m is outside [0, {reach.max_offset:.3f}] m')
        if not (math.isfinite(yaw) and abs(yaw) < self.max_yaw):
            raise ValueError(f'yaw {yaw} rad is outside (-pi/4, pi/4)')
        if part.height > reach.max_height:
            raise ValueError(f'part height {part.height:.4f} m exceeds the open jaw clearance '
                             f'{reach.max_height:.4f} m')
        if part.length > reach.max_length:
            raise ValueError(f'part length {part.length:.4f} m exceeds the '
                             f'{reach.max_length:.4f} m between the walls')
        self.reset()
        polygon = part.polygon(self.model.settings.cylinder_sides)
        centroid = polygon_centroid(polygon)
        section = polygon - centroid
        half = part.length / 2
        # Section (u, v) -> (x, z); axis along y. Vertices relative to the centre of mass: the
        # nominal outline, which the geometric queries (gap, pose, pictures) read.
        vertices = _extrude(section, half)
        mass = part.mass(self.model.part_density)
        inertia, orientation = _part_inertia(polygon, part.length, mass)
        rotation = np.array(pybullet.getMatrixFromQuaternion(
            pybullet.getQuaternionFromEuler((0, 0, yaw)))).reshape(3, 3)
        placed = vertices @ rotation.T
        wall_y = -self.model.extra['params'].b if self.design == 'rigid' else 0.0
        centre = np.array([offset - placed[:, 0].min(), wall_y + 2e-4 - placed[:, 1].min(),
                           1e-4 - placed[:, 2].min()])
        client = self._client
        # A convex hull's margin lies outside its vertices: with true_size the hull is the
        # section moved in by the margin on every face, so that hull and margin make the nominal
        # prism (a cylinder's many-sided prism with edges rounded by the margin); without it the
        # part collides as its outline grown by the margin.
        margin = _HULL_MARGIN if self.model.settings.true_size else 0.0
        shape = pybullet.createCollisionShape(
            pybullet.GEOM_MESH,
            vertices=_extrude(_inset(section, margin), half - margin).tolist(),
            physicsClientId=client)
        visual = pybullet.createVisualShape(pybullet.GEOM_MESH, vertices=vertices.tolist(),
                                            indices=_hull_indices(len(section)),
                                            rgbaColor=(0.95, 0.75, 0.1, 1),
                                            physicsClientId=client)
        base_orientation = pybullet.getQuaternionFromEuler((0, 0, yaw))
        self._inertial_offset = ((0.0, 0.0, 0.0), orientation)
        self._part = pybullet.createMultiBody(
            mass, shape, visual, basePosition=centre.tolist(),
            baseOrientation=base_orientation, baseInertialFramePosition=(0, 0, 0),
            baseInertialFrameOrientation=orientation, physicsClientId=client)
        pybullet.setCollisionFilterGroupMask(self._part, -1, _PART_GROUP,
                                             _SURFACE_GROUP | _CLAMP_GROUP,
                                             physicsClientId=client)
        # With friction anchors a contact holds the point where it started sticking and its
        # friction corrects the drift from it (Bullet's positional friction correction); without
        # them the iterative solver lets a part wedged within its friction cone creep.
        pybullet.changeDynamics(self._part, -1, lateralFriction=self.model.friction['part'],
                                localInertiaDiagonal=inertia.tolist(),
                                frictionAnchor=int(self.model.settings.friction_anchor),
                                physicsClientId=client)
        self._part_spec = part
        self._part_vertices = vertices
        self._part_mass = mass
        if self.model.settings.settle_time > 0:
            self.step(self.model.settings.settle_time)
        self._state = self._read_state()

    def reset(self) -> None:
        """
        Return to the state after construction: no part, joint B free, open, motor off (sim-only).

        The clock keeps running (stamps stay monotonic); everything else is rebuilt as in a
        new simulation (restoring a saved state is not enough: a new part body would get a new
        id and so another place in the solver's order), so repeated grasps in one gripper give
        the results of fresh ones.
        """
        self.motor.reset()
        self._build()

    def remove_part(self) -> None:
        """Take the part out of the simulation (no-op without one)."""
        if self._part is not None:
            pybullet.removeBody(self._part, physicsClientId=self._client)
        self._part = None
        self._part_spec = None
        self._state = self._read_state()

    def robot_description(self) -> str:
        """Return the URDF of this design rooted at the gripper frame (see description_urdf)."""
        return description_urdf(self.model)

    @property
    def part(self) -> Optional[PartSpec]:
        """Return the part in the gripper, or None."""
        return self._part_spec

    @property
    def part_body(self) -> Optional[int]:
        """Return the pybullet body id of the part in the gripper, or None."""
        return self._part

    def _part_frame(self) -> tuple[tuple, tuple, NDArray[np.float64]]:
        """
        Return the part's frame: position (m), quaternion [x, y, z, w], rotation matrix (3, 3).

        Kept until the state changes (every change ends in :meth:`_read_state`): a control
        period asks for the gap, the weight and the axis of one pose.
        """
        if self._part is None:
            raise HardwareError('no part in the gripper')
        if self._frame is None:
            position, orientation = pybullet.getBasePositionAndOrientation(
                self._part, physicsClientId=self._client)
            # pybullet reports the inertial frame; undo its rotation to get the part's frame.
            inverse = pybullet.invertTransform(*self._inertial_offset)
            position, orientation = pybullet.multiplyTransforms(position, orientation, *inverse)
            rotation = np.array(pybullet.getMatrixFromQuaternion(orientation)).reshape(3, 3)
            self._frame = (position, orientation, rotation)
        return self._frame

    def part_pose(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Return the part's centre of mass [x, y, z] (m) and its orientation [x, y, z, w]."""
        position, orientation, _ = self._part_frame()
        return np.array(position), np.array(orientation)

    def part_vertices(self) -> NDArray[np.float64]:
        """Return the part's hull vertices in the gripper frame, m, shape (V, 3)."""
        position, _, rotation = self._part_frame()
        return self._part_vertices @ rotation.T + position

    def part_symmetry(self) -> 'tuple[NDArray[np.float64], NDArray[np.float64]] | None':
        """Return a cylinder's axis (a point in m, a unit direction) in the gripper frame."""
        if self._part_spec is None or self._part_spec.shape != 'cylinder':
            return None
        position, _, rotation = self._part_frame()
        return np.array(position), rotation[:, 1].copy()

    def part_gap(self) -> float:
        """Return a, the gap between the part's nearest point and the stop face x = 0, m."""
        position, _, rotation = self._part_frame()
        # Only the vertices' x is needed: the first row of the rotation.
        return float((self._part_vertices @ rotation[0]).min() + position[0])

    def part_weight_wrench(self) -> NDArray[np.float64]:
        """Return the part's weight as a wrench [F, r x F] about S (N, N m), shape (6,)."""
        (x, y, z), _, _ = self._part_frame()
        fx, fy, fz = (self._part_mass * self.model.settings.gravity_vector).tolist()
        return np.array([fx, fy, fz, y * fz - z * fy, z * fx - x * fz, x * fy - y * fx])

    def part_speed(self) -> float:
        """Return the speed of the part's centre of mass, m/s."""
        if self._part is None:
            return 0.0
        velocity, _ = pybullet.getBaseVelocity(self._part, physicsClientId=self._client)
        return float(np.linalg.norm(velocity))

    def mechanism_dof(self) -> int:
        """
        Return the mobility of the linkage in its present pose (parts ignored).

        Computed, not counted: the Jacobian of the loop-closure pins (and of joint B's lock)
        with respect to the tree's joint angles, by finite differences; mobility = number of
        joints - rank. The simulation state is restored afterwards.
        """
        client, body = self._client, self.body
        saved = pybullet.saveState(physicsClientId=client)
        angles = np.array([s[0] for s in pybullet.getJointStates(body, self._joint_ids,
                                                                 physicsClientId=client)])

        def residual(values: NDArray[np.float64]) -> NDArray[np.float64]:
            for joint, value in zip(self._joint_ids, values):
                pybullet.resetJointState(body, joint, value, physicsClientId=client)
            errors = []
            for constraint in self._closures:
                info = pybullet.getConstraintInfo(constraint, physicsClientId=client)
                points = []
                for link, pivot in ((info[1], info[6]), (info[3], info[7])):
                    position, orientation = self._com_frame(link)
                    points.append(np.array(pybullet.multiplyTransforms(
                        position, orientation, pivot, (0, 0, 0, 1))[0]))
                errors.extend((points[0] - points[1])[[0, 2]])
            if self._lock is not None:
                errors.append(values[self.joint_names.index(self.model.lockable_joint)])
            return np.array(errors)

        base = residual(angles)
        step = 1e-6
        jacobian = np.zeros((len(base), len(angles)))
        for column in range(len(angles)):
            shifted = angles.copy()
            shifted[column] += step
            jacobian[:, column] = (residual(shifted) - base) / step
        pybullet.restoreState(saved, physicsClientId=client)
        pybullet.removeState(saved, physicsClientId=client)
        rank = np.linalg.matrix_rank(jacobian, tol=1e-6) if len(base) else 0
        return len(angles) - int(rank)

    def render(self, width: int = 0, height: int = 0,
               distance: float = 0.0) -> NDArray[np.uint8]:
        """
        Render the scene with pybullet's TinyRenderer, seen from -Y (X right, Z up).

        :return: RGB image, shape (height, width, 3)
        """
        width = width or self.model.settings.render_size[0]
        height = height or self.model.settings.render_size[1]
        view, projection = self.camera(width, height, distance)
        # The camera looks through the wall in front of the linkage (at y < 0).
        for link in ('wall', 'wall_8'):
            if link in self.links:
                pybullet.changeVisualShape(self.body, self.links[link], rgbaColor=(1, 1, 1, 0),
                                           physicsClientId=self._client)
        image = pybullet.getCameraImage(width, height, view, projection,
                                        renderer=pybullet.ER_TINY_RENDERER,
                                        physicsClientId=self._client)
        return np.reshape(np.asarray(image[2], dtype=np.uint8), (height, width, 4))[:, :, :3]

    def camera(self, width: int, height: int, distance: float = 0.0) -> tuple[list, list]:
        """
        Return the view and projection matrices of :meth:`render` (pybullet's layout).

        :param distance: camera distance from the target in m (0: the design's default)
        """
        low, high = self._scene_box()
        target = 0.5 * (low + high)
        if not distance:
            # The mechanism and the part fill about 85 % of the frame (seen along Y).
            half_height = math.tan(math.radians(_FIELD_OF_VIEW / 2))
            needed = max((high[2] - low[2]) / 2, (high[0] - low[0]) / 2 * height / width)
            distance = needed / (0.85 * half_height) + (high[1] - low[1]) / 2
        view = pybullet.computeViewMatrix((target[0], target[1] - distance, target[2]),
                                          target.tolist(), (0, 0, 1))
        projection = pybullet.computeProjectionMatrixFOV(_FIELD_OF_VIEW, width / height, 0.01,
                                                         2.0)
        return view, projection

    def _scene_box(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Return the corners (m) of the box around every link of the gripper and the part."""
        client = self._client
        boxes = [pybullet.getAABB(self.body, link, physicsClientId=client)
                 for link in range(-1, pybullet.getNumJoints(self.body, physicsClientId=client))]
        if self._part is not None:
            boxes.append(pybullet.getAABB(self._part, physicsClientId=client))
        corners = np.array([corner for box in boxes for corner in box])
        return corners.min(axis=0), corners.max(axis=0)


def _spring_torque(spring: tuple[float, ...], angle: float, velocity: float) -> float:
    """Return a torsion spring-damper's torque (N m) with stiff rubber end stops."""
    stiffness, damping, rest, lower, upper, stop = spring
    torque = -stiffness * (angle - rest) - damping * velocity
    if angle > upper:
        torque -= stop * (angle - upper)
    elif angle < lower:
        torque -= stop * (angle - lower)
    return torque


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


def create_simulation(design: str = 'adaptive', config: 'dict | str | None' = None,
                      motor_params: 'MotorParams | None' = None) -> SimulatedGripper:
    """
    Create a simulated gripper in a private pybullet DIRECT client.

    :param design: 'adaptive' or 'rigid' (used when ``config`` does not name one)
    :param config: a configuration dict (see config/sim_*.yaml), a path to one, or None for the
        packaged config/sim_<design>.yaml
    :param motor_params: the DC motor (None: config/motor.yaml)
    :return: the gripper; call :meth:`SimulatedGripper.close` to free the client
    """
    if config is None or isinstance(config, (str, os.PathLike)):
        config = load_config(config, design)
    model = build_model(config, design)
    client = pybullet.connect(pybullet.DIRECT)
    try:
        return SimulatedGripper(client, model, motor_params)
    except Exception:
        pybullet.disconnect(client)
        raise


def create_backend(design: str, options: dict) -> SimulatedGripper:
    """Entry point ``simulation``: :func:`create_simulation` of ``design`` (options unused)."""
    return create_simulation(design=design)
