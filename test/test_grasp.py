"""The grasp executor on a scripted hardware backend: success, each named failure, bad goals."""

from dataclasses import dataclass, field

from adaptive_gripper.control.grasp import (ERROR_CANCELED, ERROR_HARDWARE,
                                            ERROR_OUTSIDE_ADAPTIVITY_AREA, ERROR_PART_LOST,
                                            ERROR_STALLED, ERROR_TIMEOUT, GraspConfig,
                                            GraspController)
from adaptive_gripper.hardware.interface import (Capabilities, DriveCommand, GripperHardware,
                                                 HardwareState, MotorReading, UnsupportedCommand)
from adaptive_gripper.locating.stages import ADAPTING, APPROACH, CLAMPED, LOCATED, LOCATING
import numpy as np
import pytest


class ScriptedHardware(GripperHardware):
    """A backend whose motor reading the test sets; it records what it was commanded."""

    def __init__(self, joint_b: bool = True) -> None:
        self.stamp = 0.0
        self.voltage = 0.0
        self.limit = 10.0
        self.locked = False
        self.joint_b = joint_b
        self.velocity = 1.0
        self.limiting = False
        self.faults: tuple = ()

    design = 'scripted'
    time_step = 0.01

    @property
    def capabilities(self) -> Capabilities:
        return Capabilities(senses_contacts=True, joint_b_lock=self.joint_b, max_current=10.0)

    def write(self, command: DriveCommand) -> None:
        if command.current_limit is not None:
            if command.current_limit > 10.0:
                raise ValueError('above the driver maximum')
            self.limit = command.current_limit
        if command.joint_b_locked is not None:
            if not self.joint_b:
                raise UnsupportedCommand('no joint B')
            self.locked = command.joint_b_locked
        if command.voltage is not None:
            self.voltage = command.voltage

    def open_jaws(self) -> None:
        self.voltage = -1.0

    def read(self, time: float, period: float) -> HardwareState:
        self.stamp = time
        return self.state

    @property
    def state(self) -> HardwareState:
        motor = MotorReading(self.voltage, 0.2, self.velocity, 0.0, self.limit, self.limiting)
        return HardwareState(self.stamp, motor, ('joint_o',), (0.0,), (self.velocity,),
                             self.locked, (), self.faults)

    def clear_faults(self) -> None:
        self.faults = ()


@dataclass
class Locating:
    stage: int = APPROACH
    rank: int = 5
    contact_count: int = 3


@dataclass
class Run:
    hardware: ScriptedHardware = field(default_factory=ScriptedHardware)
    config: GraspConfig = field(default_factory=lambda: GraspConfig(timeout=2.0))

    def __post_init__(self) -> None:
        self.controller = GraspController(self.hardware, self.config)

    def ticks(self, count: int, locating: Locating):
        status = None
        for _ in range(count):
            status = self.controller.tick(self.hardware.read(self.hardware.stamp + 0.01, 0.01),
                                          locating)
        return status


def test_success_once_located_through_the_window_with_the_drive_holding() -> None:
    run = Run()
    run.controller.start('joint_b_fixed', max_current=1.5)
    assert run.hardware.locked and run.hardware.limit == 1.5 and run.hardware.voltage == 12.0
    run.ticks(20, Locating(APPROACH))
    run.ticks(30, Locating(ADAPTING))
    run.ticks(40, Locating(LOCATING))
    # Located: the drive stops closing and holds (its target a little past the angle, 0 rad).
    status = run.ticks(1, Locating(LOCATED, 6))
    hold = run.config.hold_advance * run.config.hold_gain
    assert status.active and run.hardware.voltage == pytest.approx(min(0.5, hold))
    # Not before every sample of the window (settle_time, 0.1 s) has been located ...
    status = run.ticks(9, Locating(CLAMPED, 6))
    assert status.active
    status = run.ticks(1, Locating(CLAMPED, 6))
    assert status.done and status.success and status.error == ''
    assert status.location_time == pytest.approx(0.70)
    assert 'clamped' in status.message
    assert run.hardware.voltage == pytest.approx(min(0.5, hold))  # the hold goes on


def test_a_sample_off_the_stop_restarts_the_window() -> None:
    run = Run()
    run.controller.start()
    run.ticks(5, Locating(ADAPTING))
    run.ticks(8, Locating(LOCATED, 6))
    status = run.ticks(1, Locating(LOCATING, 5))
    assert status.active and run.controller.hold is not None
    status = run.ticks(10, Locating(LOCATED, 6))
    assert status.active
    status = run.ticks(1, Locating(LOCATED, 6))
    assert status.success


def test_a_part_that_leaves_the_stop_is_closed_on_again_then_lost() -> None:
    run = Run()
    run.controller.start()
    run.ticks(5, Locating(ADAPTING))
    for again in range(run.config.relocate_limit):
        run.ticks(3, Locating(LOCATED, 6))
        assert run.controller.hold is not None
        status = run.ticks(6, Locating(LOCATING, 5))
        # Lost for relocate_time (0.05 s: six samples 0.01 s apart): the drive closes again.
        assert status.active and run.controller.hold is None
        assert run.hardware.voltage == 12.0 and status.relocations == again + 1
    run.ticks(3, Locating(LOCATED, 6))
    status = run.ticks(6, Locating(LOCATING, 5))
    assert status.done and not status.success and status.error == 'lost_stop'
    assert status.error_code == ERROR_PART_LOST and run.hardware.voltage == 0.0


def test_a_hold_is_not_a_stall() -> None:
    run = Run()
    run.controller.start()
    run.ticks(5, Locating(ADAPTING))
    run.hardware.velocity, run.hardware.limiting = 0.0, True
    status = run.ticks(40, Locating(LOCATED, 6))
    assert status.success


def test_stall_at_the_end_stop_without_contact_is_no_contact_within_reach() -> None:
    run = Run()
    run.controller.start()
    run.hardware.velocity, run.hardware.limiting = 0.0, True
    status = run.ticks(40, Locating(APPROACH))
    assert status.done and status.error == 'no_contact'
    assert status.error_code == ERROR_OUTSIDE_ADAPTIVITY_AREA and run.hardware.voltage == 0.0


def test_stall_in_contact_before_the_stop_is_stalled() -> None:
    run = Run()
    run.controller.start()
    run.ticks(5, Locating(ADAPTING))
    run.hardware.velocity, run.hardware.limiting = 0.0, True
    status = run.ticks(40, Locating(LOCATING))
    assert status.error == 'stalled' and status.error_code == ERROR_STALLED


@dataclass
class Sensed:
    """What the contacts say: whether a clamping surface touches the part, and the supports."""

    clamp_touching: bool
    located: bool = False
    on_stop: bool = False
    support_bodies: tuple = ('guide', 'wall')
    free_motions: np.ndarray = field(default_factory=lambda: np.eye(6)[[0]])


@dataclass
class SensedLocating(Locating):
    observation: Sensed = field(default_factory=lambda: Sensed(True))


@pytest.mark.parametrize('off_ticks, jaw_off', [(40, True), (20, False), (0, False)])
def test_a_stall_with_the_jaw_off_the_part_says_so(off_ticks: int, jaw_off: bool) -> None:
    # The part was pushed out past the contact link: the motor stalls at its end stop with no
    # clamping contact over the whole stall window (0.3 s). Not so when the link touched the
    # part within the window (its contacts come and go) or touches it still.
    run = Run()
    run.controller.start()
    run.ticks(5, SensedLocating(ADAPTING))
    run.hardware.velocity, run.hardware.limiting = 0.0, True
    run.ticks(40 - off_ticks, SensedLocating(LOCATING))
    status = run.ticks(off_ticks, SensedLocating(LOCATING, observation=Sensed(False)))
    status = status or run.controller.status
    assert status.done and status.error == 'stalled' and status.error_code == ERROR_STALLED
    assert ('jaw off the part' in status.message) == jaw_off
    assert ('before the stop' in status.message) != jaw_off


@pytest.mark.parametrize('wall, motion, off_wall',
                         [(False, 1, True), (True, 1, False), (False, 0, False)])
def test_a_part_held_on_the_stop_but_off_the_wall_is_named(wall: bool, motion: int,
                                                           off_wall: bool) -> None:
    # Located, then held on S short of full rank for confirm_limit (1 s): the message names a
    # part off the wall (no support on it, its one free motion along its axis, Y) as such.
    run = Run(config=GraspConfig(timeout=5.0))
    run.controller.start()
    run.ticks(5, SensedLocating(ADAPTING))
    run.ticks(1, SensedLocating(LOCATED, 6, observation=Sensed(True, True, True)))
    bodies = ('guide', 'stop', 'wall') if wall else ('guide', 'stop')
    short = Sensed(True, False, True, bodies, np.eye(6)[[motion]])
    status = run.ticks(110, SensedLocating(LOCATED, 5, observation=short))
    assert status.done and status.error == 'stalled' and status.error_code == ERROR_STALLED
    assert status.message.startswith('on the stop S but not located')
    assert ('off the wall' in status.message) == off_wall
    assert ('shape and size' in status.message) != off_wall


@pytest.mark.parametrize('locating, error', [(Locating(LOCATING, 0, 0), 'part_lost'),
                                             (Locating(LOCATING, 2, 2), 'tipped')])
def test_part_lost_or_tipped(locating: Locating, error: str) -> None:
    run = Run()
    run.controller.start()
    run.ticks(5, Locating(ADAPTING))
    status = run.ticks(30, locating)
    assert status.error == error and status.error_code == ERROR_PART_LOST


def test_timeout_bounds_every_grasp() -> None:
    run = Run()
    run.controller.start(timeout=0.5)
    status = run.ticks(60, Locating(LOCATING))
    assert status.error == 'timeout' and status.error_code == ERROR_TIMEOUT
    assert status.elapsed == pytest.approx(0.5, abs=0.011)


def test_hardware_fault_and_cancel() -> None:
    run = Run()
    run.controller.start()
    run.hardware.faults = ('overtemperature',)
    assert run.ticks(1, Locating()).error_code == ERROR_HARDWARE
    run.hardware.faults = ()
    run.controller.start()
    status = run.controller.cancel(run.hardware.stamp)
    assert status.error_code == ERROR_CANCELED and not status.active


def test_bad_goals_change_nothing() -> None:
    run = Run(ScriptedHardware(joint_b=False))
    with pytest.raises(ValueError, match='joint B'):
        run.controller.start('joint_b_fixed')
    with pytest.raises(ValueError, match='scheme'):
        run.controller.start('sideways')
    with pytest.raises(ValueError, match='max_current'):
        run.controller.start('basic', max_current=20.0)
    assert run.hardware.voltage == 0.0 and not run.controller.active
    assert run.hardware.limit == 10.0 and not run.hardware.locked
    run.controller.start('basic')
    with pytest.raises(ValueError, match='already running'):
        run.controller.start('basic')
