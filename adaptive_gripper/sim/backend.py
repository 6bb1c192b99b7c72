"""
The pybullet simulation backend of the gripper hardware interface.

:class:`SimulatedGripper` takes a pybullet client (a ``BulletClient``) connected with DIRECT (no
display) and a :class:`~adaptive_gripper.sim.model.GripperModel`; :func:`create_simulation`
makes both. The physics steps at a fixed time step (1 kHz by default) and is deterministic for a
given configuration: same commands, same results. Time is the driver loop's: each
:meth:`~SimulatedGripper.read` advances the physics by the period the loop hands over and stamps
the state with the loop's time (the plant holds still between reads). The gripper frame is
pybullet's world frame; gravity is turned by the configured tilt about X.

It implements :class:`~adaptive_gripper.hardware.interface.SimulationControls` (spawn a part,
reset the scene, inject a fault that acts on the physics and that the simulated drive reports as
a real drive's status word would). Sim-only extras: the part's pose, gap, weight and speed, the
linkage's mobility, pictures. Limits of the model: the linkage is planar and only the contact
link (and jaw 1's surfaces) collide with the part; the other links pass beside it.

Its rooms: the scene (:mod:`~adaptive_gripper.sim.scene`), the actuation per physics step
(:mod:`~adaptive_gripper.sim.drive`), the part (:mod:`~adaptive_gripper.sim.part`) and its
probe (:mod:`~adaptive_gripper.sim.part_readings`: what the simulation tells of it), the faults
(:mod:`~adaptive_gripper.sim.faults`), the pictures (:mod:`~adaptive_gripper.sim.render`) and
the silenced output (:mod:`~adaptive_gripper.sim.quiet`).
"""

import contextlib
import math
import os
from typing import Optional, Sequence

from adaptive_gripper.hardware.design import load_config
from adaptive_gripper.hardware.interface import (Capabilities, check_cycle, check_sim_fault,
                                                 DriveCommand, GripperHardware, HardwareError,
                                                 HardwareState, MotorReading, Reach,
                                                 SimulationControls)
from adaptive_gripper.hardware.motor import DCMotor, MotorParams
from adaptive_gripper.parts import PartSpec
from adaptive_gripper.sim import render
from adaptive_gripper.sim.drive import Drive
from adaptive_gripper.sim.faults import describe, FaultLog, InjectedFault
from adaptive_gripper.sim.model import build_model, description_urdf, GripperModel
from adaptive_gripper.sim.part import check_placement, MAX_YAW, PlacedPart
from adaptive_gripper.sim.part_readings import PartProbe
from adaptive_gripper.sim.quiet import BulletClient, pybullet, quiet_output
from adaptive_gripper.sim.scene import Scene, write_urdf
import numpy as np
from numpy.typing import NDArray


class SimulatedGripper(GripperHardware, SimulationControls):
    """A simulated gripper (adaptive or rigid design) with its DC motor, in one pybullet client."""

    #: A part is spawned turned by less than this about Z, rad (exclusive).
    max_yaw = MAX_YAW

    def __init__(self, client: BulletClient, model: GripperModel,
                 motor_params: 'MotorParams | None' = None) -> None:
        """
        Load the gripper into ``client`` (connected with ``pybullet.DIRECT``).

        :param client: the pybullet client (it carries its client id); this object steps it, owns
            its contents and disconnects it in :meth:`close`
        :param model: the design (see :func:`adaptive_gripper.sim.model.build_model`)
        :param motor_params: the DC motor (None: the design's drive, ``model.drive``)
        """
        self._client = client
        self._urdf_path: 'str | None' = None
        self.model = model
        self.motor = DCMotor(motor_params or model.drive)
        #: Physics steps taken since creation (settling included).
        self.steps = 0
        # The loop's time of the last read, s (a reset keeps it).
        self._stamp = 0.0
        self._build()

    def _build(self) -> None:
        """(Re)load everything into the client, in one fixed order (same ids, same results)."""
        self._dt = self.model.settings.time_step
        # The URDF is on disk only while it loads: a process killed later leaves no file.
        self._urdf_path = write_urdf(self.model.urdf, self._urdf_path)
        try:
            self.scene = Scene(self._client, self.model, self._urdf_path)
        finally:
            with contextlib.suppress(OSError):
                os.unlink(self._urdf_path)
        self._drive = Drive(self._client, self.scene, self.motor)
        self._faults = FaultLog()
        # The part of the loop's periods not yet stepped, s (a fresh scene owes none).
        self._owed = 0.0
        self._part: Optional[PlacedPart] = None
        # The constraint of a part_jam (None: the part is free).
        self._jam: Optional[int] = None
        self._state = self._read_state()

    # --- the scene ----------------------------------------------------------------------------

    @property
    def body(self) -> int:
        """Return the pybullet body id of the gripper's linkage."""
        return self.scene.body

    @property
    def joints(self) -> dict[str, int]:
        """Return the revolute joints' ids by name."""
        return self.scene.joints

    @property
    def links(self) -> dict[str, int]:
        """Return the links' ids by name (jaw 1 is the base, -1)."""
        return self.scene.links

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Return the revolute joints' names, in the order of the state's joint arrays."""
        return self.scene.joint_names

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
        readings = self.model.readings
        return Capabilities(senses_contacts=True, joint_b_lock=bool(self.model.lockable_joint),
                            stroke=tuple(self.scene.motor_range), min_current=1e-3,
                            max_current=params.max_current,
                            supply_voltage=params.supply_voltage, reach=self.model.reach,
                            motor_joint=self.model.motor_joint,
                            output_torque_per_amp=params.output_torque_per_amp, real_time=False,
                            senses_stop=readings.stop_switch,
                            current_resolution=readings.current_resolution)

    @property
    def client(self) -> BulletClient:
        """Return the pybullet client: a ``BulletClient``, whose calls carry the client id."""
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
            self._drive.opening = False

    def _set_joint_b_locked(self, locked: bool) -> None:
        """Lock joint B at its present angle, or free it (see :meth:`Drive.set_joint_b_locked`)."""
        self._drive.set_joint_b_locked(locked)
        self._state = self._read_state()

    @property
    def joint_b_locked(self) -> bool:
        """Return whether joint B is locked."""
        return self._drive.lock is not None

    def open_jaws(self) -> None:
        """Drive the motor back to its open position (angle 0), then stop it."""
        self._drive.opening = True

    def clear_faults(self) -> None:
        """Clear latched faults and end injected ones; the motor is left at 0 V."""
        self._free_jam()
        if 'part_slip' in self._faults.injected:
            self.remove_part()
        self._faults.clear()
        self.motor.set_voltage(0.0)
        self._drive.opening = False
        self._state = self._read_state()

    def inject_fault(self, kind: str, duration: float = 0.0) -> str:
        """
        Inject a fault from the next step on, until :meth:`clear_faults` (or :meth:`reset`).

        - ``motor_stall``: the rotor is blocked (the motor joint holds); the drive flags it
          once driven 20 ms without turning.
        - ``encoder_loss``: the encoder reading freezes at its present value, velocity 0.
        - ``power_loss``: the drive's supply drops to 0 V (no torque, supply reads 0).
        - ``part_slip``: the part loses its friction and is pulled out along +Y.
        - ``part_jam``: the part is wedged where it lies (a constraint stronger than the
          drive); the drive reports nothing, as a real one would not.
        - ``backend_exception``: the next read raises :class:`InjectedFault`.

        A ``stuck_tick`` is injected by the driver loop on its clock (a late tick is the loop's
        fault, not the plant's): here it is refused.

        :return: what was injected, in words
        :raises ValueError: an unknown kind, a bad duration, part_slip or part_jam without a
            part, stuck_tick
        """
        check_sim_fault(kind, duration)
        if kind == 'stuck_tick':
            raise ValueError("stuck_tick is the control loop's fault: inject it through the "
                             'driver loop (DriverLoop.inject_fault), which delays its clock')
        if kind in ('part_slip', 'part_jam') and self._part is None:
            raise ValueError(f'{kind} needs a part in the gripper: spawn one first')
        stamp = self._stamp
        faults = self._faults
        duration = faults.inject(kind, duration)
        if kind == 'encoder_loss':
            faults.frozen_position = self._state.motor.position
            faults.flag('encoder_loss', 'encoder lost: the motor position reading is frozen at '
                        f'{faults.frozen_position:.4f} rad')
        elif kind == 'power_loss':
            faults.flag('power_loss', 'power lost: the drive supply is at 0 V')
        elif kind == 'part_slip':
            self._part.pull_out()
            faults.flag('part_slip', 'part slipped: it lost its grip and was pulled out of the '
                        'jaws')
        elif kind == 'part_jam' and self._jam is None:
            self._jam = self._part.pin()
        self._state = self._read_state()
        return f'{kind} injected at t = {stamp:.3f} s: {describe(kind, duration)}'

    @property
    def state(self) -> HardwareState:
        """Return the last state read (the physics does not advance)."""
        return self._state

    def read(self, time: float, period: float) -> HardwareState:
        """
        Advance the physics by ``period`` s and return the state, stamped ``time``.

        The physics takes whole time steps: the part of a period that does not fill one is
        carried to the next read, so the physics keeps the loop's time to within half a step at
        any control rate (150 Hz: 7, 7, 6 ms of 1 ms steps). Period 0: the last state stands.
        With a ``read_skew`` (``readings:`` of the configuration) the encoder is read that long
        before the rest of the state, as the reads of a serial drive follow one another.
        """
        check_cycle(time, period)
        injected = self._faults.injected
        if period > 0.0 and injected.pop('backend_exception', None) is not None:
            self._faults.flag('backend_exception', 'injected backend exception')
            raise InjectedFault('injected backend exception in the simulation step')
        self._stamp = float(time)
        self._owed += period
        steps = int(round(self._owed / self._dt))
        self._owed -= steps * self._dt
        encoder = None
        if steps > 0:
            late = min(steps, int(round(self.model.readings.read_skew / self._dt)))
            if late:
                self._advance(steps - late)
                motor_state = self._client.getJointState(self.scene.body, self.scene.motor_id)
                encoder = (motor_state[0], motor_state[1])
                self._advance(late)
            else:
                self._advance(steps)
        self._state = self._read_state(encoder)
        return self._state

    def _advance(self, steps: int) -> None:
        """Run the physics ``steps`` time steps with the drive's faults in effect."""
        injected = self._faults.injected
        self._drive.run(steps, blocked='motor_stall' in injected,
                        unpowered='power_loss' in injected)
        self.steps += steps
        if 'motor_stall' in injected:
            self._faults.watch_blocked(self.steps * self._dt, self.motor.voltage_command)

    def close(self) -> None:
        """Disconnect the pybullet client (idempotent; its URDF file is gone since it loaded)."""
        # Once disconnected, a BulletClient holds no id (so its __del__ leaves it alone).
        if self._client.isConnected():
            self._client.disconnect()
        self._urdf_path = None

    # --- state --------------------------------------------------------------------------------

    def _read_state(self, encoder: 'tuple[float, float] | None' = None) -> HardwareState:
        """
        Read the state now; ``encoder``: the motor's (position, velocity) read earlier instead.

        The current is rounded to the drive's resolution and the switch at S read where the
        configuration's ``readings:`` say so.
        """
        if self._part is not None:
            self._part.moved()
        scene, faults, readings = self.scene, self._faults, self.model.readings
        states = self._client.getJointStates(scene.body, scene.joint_ids)
        motor_state = states[scene.joint_names.index(self.model.motor_joint)]
        motor = self.motor
        position, velocity = encoder if encoder is not None else motor_state[:2]
        if 'encoder_loss' in faults.injected:
            position, velocity = faults.frozen_position, 0.0
        current = motor.current
        if readings.current_resolution > 0:
            current = round(current / readings.current_resolution) * readings.current_resolution
        reading = MotorReading(voltage=motor.voltage, current=current,
                               velocity=velocity, position=position,
                               current_limit=motor.current_limit, limiting=motor.limiting)
        contacts = scene.contacts(self.part_body)
        switch = None
        if readings.stop_switch:
            pressed = contacts['normal_force'][contacts['body'] == 'stop']
            switch = bool(len(pressed)) and float(pressed.sum()) >= readings.stop_switch_force
        return HardwareState(
            stamp=self._stamp, motor=reading, joint_names=scene.joint_names,
            joint_positions=tuple(s[0] for s in states),
            joint_velocities=tuple(s[1] for s in states),
            joint_b_locked=self._drive.lock is not None, contacts=contacts,
            faults=faults.texts, fault_kinds=faults.kinds,
            supply_voltage=0.0 if 'power_loss' in faults.injected
            else motor.params.supply_voltage, stop_switch=switch)

    # --- sim-only extras ----------------------------------------------------------------------

    @property
    def part(self) -> Optional[PartSpec]:
        """Return the part in the gripper, or None."""
        return self._part.spec if self._part is not None else None

    @property
    def part_body(self) -> Optional[int]:
        """Return the pybullet body id of the part in the gripper, or None."""
        return self._part.body if self._part is not None else None

    @property
    def probe(self) -> PartProbe:
        """
        Return what the simulation tells of the part in the gripper (sim-only readings).

        :raises HardwareError: no part in the gripper
        """
        part = self._placed()
        return PartProbe(self._client, part, self.scene.surface_of,
                         self.model.settings.contact_tolerance)

    def _placed(self) -> PlacedPart:
        if self._part is None:
            raise HardwareError('no part in the gripper')
        return self._part

    def spawn_part(self, part: PartSpec, offset: float, yaw: float = 0.0) -> None:
        """
        Place a part on the guide and let it settle (sim-only).

        The scene starts afresh (see :meth:`reset`: jaws open, joint B free, motor off, the
        previous part gone), so a grasp of a spawned part gives the same result whatever ran
        before. The part lies with its axis along +Y, its end face on the wall (y = 0; the rigid
        design: wall 8 at y = -b), its nearest point at ``offset`` from the stop S, turned by
        ``yaw`` (psi) about +Z; the physics then runs for the configured settle time. Placing a
        part is outside the loop's time: the stamp stays that of the last read.

        :param part: the part (see :mod:`adaptive_gripper.parts`)
        :param offset: a, the gap between the part and the stop S, m (>= 0)
        :param yaw: psi in rad, |psi| < pi/4
        :raises ValueError: a gap or yaw out of range, a part too large for the jaws
        """
        check_placement(self.reach, part, offset, yaw)
        self.reset()
        self._part = PlacedPart(self._client, self.model, part, offset, yaw)
        settle = int(round(self.model.settings.settle_time / self._dt))
        if settle > 0:
            self._advance(settle)
        self._state = self._read_state()

    def reset(self) -> None:
        """
        Return to the state after construction: no part, joint B free, open, motor off (sim-only).

        The stamp stays the loop's (stamps stay monotonic); everything else is rebuilt as in a
        new simulation (restoring a saved state is not enough: a new part body would get a new
        id and so another place in the solver's order), so repeated grasps in one gripper give
        the results of fresh ones.
        """
        self.motor.reset()
        self._build()

    def push_part(self, force: 'Sequence[float] | None',
                  point: 'Sequence[float]' = (0.0, 0.0, 0.0)) -> None:
        """
        Push the part with ``force`` (N) at ``point`` (m, gripper frame) every physics step.

        A disturbance for validation (sim-only), until the next call with ``force`` None, a
        reset or a spawn.

        :raises HardwareError: no part in the gripper
        """
        if force is None:
            self._drive.push = None
            return
        body = self._placed().body
        self._drive.push = (body, tuple(float(v) for v in force),
                            tuple(float(v) for v in point))

    def _free_jam(self) -> None:
        """End a part_jam: the part is free again."""
        if self._jam is not None:
            self._client.removeConstraint(self._jam)
            self._jam = None

    def remove_part(self) -> None:
        """Take the part out of the simulation (no-op without one)."""
        self._free_jam()
        if self._part is not None:
            self._part.remove()
        self._part = None
        self._state = self._read_state()

    def robot_description(self) -> str:
        """Return the URDF of this design rooted at the gripper frame (see description_urdf)."""
        return description_urdf(self.model)

    def mechanism_dof(self) -> int:
        """Return the mobility of the linkage in its present pose (see :meth:`Scene.mobility`)."""
        return self.scene.mobility(self._drive.lock is not None)

    def render(self, width: int = 0, height: int = 0,
               distance: float = 0.0) -> NDArray[np.uint8]:
        """
        Render the scene with pybullet's TinyRenderer, seen from -Y (X right, Z up).

        :param width: image width in pixels (0: the configured render size)
        :param height: image height in pixels (0: the configured render size)
        :param distance: camera distance from the target in m (0: the design's default)
        :return: RGB image, shape (height, width, 3)
        """
        width = width or self.model.settings.render_size[0]
        height = height or self.model.settings.render_size[1]
        return render.render(self._client, self.scene, self.part_body, width, height, distance)

    def camera(self, width: int, height: int, distance: float = 0.0) -> tuple[list, list]:
        """
        Return the view and projection matrices of :meth:`render` (pybullet's layout).

        :param distance: camera distance from the target in m (0: the design's default)
        """
        return render.camera(self._client, self.scene, self.part_body, width, height, distance)


def create_simulation(design: str = 'adaptive', config: 'dict | str | None' = None,
                      motor_params: 'MotorParams | None' = None,
                      design_file: 'str | None' = None) -> SimulatedGripper:
    """
    Create a simulated gripper in a private pybullet DIRECT client.

    :param design: 'adaptive' or 'rigid' (used when ``config`` does not name one)
    :param config: a configuration (an engine file and its design, as
        :func:`~adaptive_gripper.hardware.design.load_config` returns them), an engine file's
        path, or None for the packaged config/sim_<design>.yaml and config/design/<design>.yaml
    :param motor_params: the DC motor (None: the design's drive)
    :param design_file: the design file instead of the one the engine file names (with a
        ``config`` that is a path or None)
    :return: the gripper; call :meth:`SimulatedGripper.close` to free the client
    """
    if config is None or isinstance(config, (str, os.PathLike)):
        config = load_config(config, design, design_file)
    model = build_model(config, design)
    with quiet_output():
        # BulletClient hands connect its (empty) options, which pybullet echoes as argv[0].
        client = BulletClient(pybullet.DIRECT)
    try:
        return SimulatedGripper(client, model, motor_params)
    except Exception:
        client.disconnect()
        raise


def create_backend(design: str, options: dict) -> SimulatedGripper:
    """
    Entry point ``simulation``: :func:`create_simulation` of ``design``.

    :param options: ``config`` names an engine file ('': config/sim_<design>.yaml),
        ``design_file`` a design file ('': the one the engine file names)
    """
    return create_simulation(design=design, config=options.get('config') or None,
                             design_file=options.get('design_file') or None)
