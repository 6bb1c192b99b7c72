"""
How the RoboClaw backend reaches its controller: the wiring and units, and the serial link.

:class:`RoboClawConfig` is config/roboclaw.yaml (channels, encoder units, line speed, timeouts)
with the drive of the mechanism's design file (gear ratio, torque constant, efficiency, supply,
current limit: :data:`DRIVE_FIELDS`, config/design/<design>.yaml's ``drive``); :func:`make_link`
makes Basicmicro's ``basicmicro`` client for it on a pyserial port, or on any serial-like port a
factory makes (a test's ``loop://`` or pty).
"""

from dataclasses import dataclass, fields
import logging
import math
from pathlib import Path
from typing import Any, Callable

from adaptive_gripper.documents import read_document
from adaptive_gripper.files import config_path
from adaptive_gripper.hardware import roboclaw_protocol as rc
from adaptive_gripper.hardware.design import design_motor, load_design
from basicmicro import Basicmicro
import serial

# The link's failures are raised as LinkError naming the port; the library's own log lines
# (one per retry) would only repeat them.
logging.getLogger('basicmicro').setLevel(logging.CRITICAL)


@dataclass(frozen=True)
class RoboClawConfig:
    """
    The controller, its wiring and units, and the drive it powers.

    The wiring and units are the ``roboclaw:`` section of config/roboclaw.yaml; the drive
    (:data:`DRIVE_FIELDS`) is the design file's.

    :param port: serial device (or URL of pyserial's ``serial_for_url``)
    :param baud: bit/s
    :param address: packet-serial address, 0x80 to 0x87
    :param read_timeout: s a reply byte is waited for
    :param retries: attempts per command
    :param serial_timeout: s without a packet after which the controller stops its channels
    :param motor_channel: 1 or 2, the gearmotor's channel
    :param invert: positive duty opens the jaws
    :param encoder_counts_per_rev: quadrature counts per motor-shaft revolution
    :param gear_ratio: motor turns per gear-output turn
    :param torque_constant: the motor's Kt, N m/A (0: unknown; joint_states' effort is then nan)
    :param efficiency: the gearbox's efficiency, (0, 1]
    :param supply_voltage: nominal supply, V
    :param min_supply: supply below which power counts as lost, V
    :param max_current: largest current limit of the motor channel, A
    :param stroke: gear-output angle range open .. closed, rad
    :param status_every: cycles between reads of supply and error word
    :param brake_channel: joint B's brake channel (0: none)
    :param lock_duty: duty fraction that engages the brake
    :param stop_switch: the digital input a switch at the stop S is wired to, 'S4' or 'S5'
        ('': none); read every cycle in the status word (ReadError)
    """

    port: str = '/dev/ttyACM0'
    baud: int = 115200
    address: int = rc.DEFAULT_ADDRESS
    read_timeout: float = 0.01
    retries: int = 2
    serial_timeout: float = 0.2
    motor_channel: int = 1
    invert: bool = False
    encoder_counts_per_rev: float = 48.0
    gear_ratio: float = 750.0
    torque_constant: float = 0.0
    efficiency: float = 1.0
    supply_voltage: float = 12.0
    min_supply: float = 6.0
    max_current: float = 10.0
    stroke: tuple[float, float] = (0.0, 1.2)
    status_every: int = 10
    brake_channel: int = 2
    lock_duty: float = 1.0
    stop_switch: str = ''

    def __post_init__(self) -> None:
        """Validate every value (ValueError naming it)."""
        checks = {
            'baud': self.baud > 0, 'address': 0x80 <= self.address <= 0x87,
            'read_timeout': 0 < self.read_timeout <= 1.0, 'retries': 1 <= self.retries <= 10,
            'serial_timeout': 0 <= self.serial_timeout <= 25.5,
            'motor_channel': self.motor_channel in (1, 2),
            'encoder_counts_per_rev': self.encoder_counts_per_rev > 0,
            'gear_ratio': self.gear_ratio > 0, 'supply_voltage': self.supply_voltage > 0,
            'torque_constant': 0 <= self.torque_constant < 10.0,
            'efficiency': 0 < self.efficiency <= 1.0,
            'min_supply': 0 <= self.min_supply < self.supply_voltage,
            'max_current': 0 < self.max_current <= 60.0,
            'stroke': len(self.stroke) == 2 and self.stroke[0] < self.stroke[1],
            'status_every': self.status_every >= 1,
            'brake_channel': self.brake_channel in (0, 1, 2)
            and self.brake_channel != self.motor_channel,
            'lock_duty': 0 < self.lock_duty <= 1.0, 'port': bool(self.port),
            'stop_switch': self.stop_switch in ('',) + tuple(rc.INPUT_BITS)}
        for name, ok in checks.items():
            if not ok:
                raise ValueError(f'roboclaw: bad {name}: {getattr(self, name)!r}')

    @property
    def output_torque_per_amp(self) -> float:
        """Return the gear output's torque per motor ampere, eta N Kt, N m/A (nan: no Kt)."""
        if not self.torque_constant:
            return math.nan
        return self.efficiency * self.gear_ratio * self.torque_constant

    @property
    def radians_per_count(self) -> float:
        """Return the gear-output angle of one encoder count, rad."""
        return 2.0 * math.pi / (self.encoder_counts_per_rev * self.gear_ratio)


#: The fields of :class:`RoboClawConfig` that are the drive's: the design file's, not the wiring's.
DRIVE_FIELDS = ('gear_ratio', 'torque_constant', 'efficiency', 'supply_voltage', 'max_current')


def load_config(path: 'str | Path | None' = None, design: str = 'adaptive',
                design_file: 'str | Path | None' = None, **overrides: Any) -> RoboClawConfig:
    """
    Load :class:`RoboClawConfig` from a YAML file (None or '': config/roboclaw.yaml).

    :param design: the mechanism whose drive the controller powers
    :param design_file: its design file (None or '': config/design/<design>.yaml)
    :param overrides: values that replace the file's (e.g. ``port``, ``baud``); falsy ones
        are ignored
    :raises ValueError: unknown keys or bad values, naming them
    """
    file = Path(path) if path else config_path('roboclaw.yaml')
    data = read_document(file) or {}
    section = data.get('roboclaw', data) if isinstance(data, dict) else None
    if not isinstance(section, dict):
        raise ValueError(f'{file}: expected a mapping under roboclaw:')
    values = dict(section)
    brake = values.pop('joint_b', None) or {}
    if not isinstance(brake, dict):
        raise ValueError(f'{file}: joint_b must be a mapping')
    if 'channel' in brake:
        values['brake_channel'] = brake['channel']
    if 'lock_duty' in brake:
        values['lock_duty'] = brake['lock_duty']
    known = {item.name for item in fields(RoboClawConfig)} - set(DRIVE_FIELDS)
    unknown = sorted(set(values) - known)
    if unknown:
        raise ValueError(f'{file}: unknown roboclaw key(s): {", ".join(unknown)} (gear, motor, '
                         "supply and current limit are the design file's drive)")
    mechanism = load_design(design_file or None, design)
    drive = design_motor(mechanism)
    values.update({name: getattr(drive, name) for name in DRIVE_FIELDS})
    values.update({key: value for key, value in overrides.items() if value})
    if 'stroke' in values:
        values['stroke'] = tuple(float(v) for v in values['stroke'])
    try:
        config = RoboClawConfig(**values)
    except TypeError as error:
        raise ValueError(f'{file}: {error}') from None
    # The stroke the controller drives over lies within the mechanism's end stops.
    ends = (mechanism.get('linkage') or {}).get('motor_range')
    if ends is not None and not ends[0] <= config.stroke[0] < config.stroke[1] <= ends[1]:
        raise ValueError(f"{file}: stroke {list(config.stroke)} rad leaves the design's motor "
                         f'range {list(ends)} rad (linkage.motor_range)')
    return config


class _Link(Basicmicro):
    """Basicmicro's client on a port made by a factory (its own Open insists on a 1 s timeout)."""

    def __init__(self, port_factory: Callable[[], Any], name: str, timeout: float,
                 retries: int) -> None:
        super().__init__(name, 0, timeout=timeout, retries=retries)
        self._factory = port_factory

    def Open(self) -> bool:  # noqa: N802 (Basicmicro's name)
        """Open the port through the factory; return whether it is open."""
        self.close()
        try:
            self._port = self._factory()
        except (serial.SerialException, OSError, ValueError):
            self._port = None
            return False
        self._connected = True
        return True

    def send_raw(self, data: bytes) -> None:
        """Write ``data`` as is, waiting for nothing (OSError, SerialException on failure)."""
        if self._port is None:
            raise OSError('port closed')
        self._port.write(data)


def make_link(config: RoboClawConfig,
              port_factory: 'Callable[[], Any] | None' = None) -> Basicmicro:
    """
    Return a ``basicmicro`` client for ``config`` (not yet open).

    :param port_factory: makes the serial-like port (None: pyserial's ``serial_for_url`` of
        ``config.port`` at ``config.baud`` with ``config.read_timeout``)
    """
    def open_port() -> Any:
        return serial.serial_for_url(config.port, baudrate=config.baud,
                                     timeout=config.read_timeout,
                                     write_timeout=max(0.05, config.read_timeout))
    return _Link(port_factory or open_port, config.port, config.read_timeout, config.retries)
