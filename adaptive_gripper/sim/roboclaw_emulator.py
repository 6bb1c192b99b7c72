"""
An emulator of a RoboClaw's packet-serial protocol whose motor is the simulated gripper.

:class:`RoboClawDevice` speaks the protocol byte for byte (the commands of
:mod:`adaptive_gripper.hardware.roboclaw_protocol`, CRC-16 checked on every write and sent on
every reply) over a *plant*: any :class:`~adaptive_gripper.hardware.interface.GripperHardware`,
normally the pybullet gripper, whose DC-motor model turns the duty into torque on the mechanism.
A duty on the motor channel is a voltage (duty times the supply), the controller's current limit
is the motor model's limiter, the brake channel locks joint B; encoder counts and speeds come
from the motor angle through the encoder resolution and the gear ratio of config/roboclaw.yaml.
The controller's serial timeout stops both channels when no valid packet arrives for that long.

:class:`DeviceTransport` hands a device to a backend as a serial-like port in memory (unit
tests); :class:`EmulatorServer` serves it on a pseudo-terminal in real time (``adaptive-gripper
emulate roboclaw``): the physics advances with the wall clock, replies leave no earlier than the
request and reply would take on the wire at the baud rate, and line faults can be injected:
``drop`` (no replies), ``crc`` (replies with a corrupted CRC), ``hangup`` (the port goes away:
its path, a symlink, vanishes until the line is back).
"""

import os
import select
import threading
import time
import tty
from typing import Callable

from adaptive_gripper.hardware import roboclaw_protocol as rc
from adaptive_gripper.hardware.interface import DriveCommand, GripperHardware
from adaptive_gripper.hardware.roboclaw import RoboClawConfig

LINE_FAULTS = ('', 'drop', 'crc', 'hangup')
VERSION = 'USB Roboclaw 2x15a v4.2.8 (adaptive_gripper emulator)'
#: Current of the energised brake solenoid, A.
BRAKE_CURRENT = 0.5
#: Bits per byte on the wire (start, 8 data, stop).
BITS_PER_BYTE = 10


class RoboClawDevice:
    """The controller: bytes in, bytes out, over a plant; see the module docstring."""

    def __init__(self, plant: GripperHardware, config: 'RoboClawConfig | None' = None,
                 clock: Callable[[], float] = time.monotonic) -> None:
        """Serve ``plant`` at ``config``'s address, wiring and units."""
        self.plant = plant
        self.config = config or RoboClawConfig()
        self._clock = clock
        self._buffer = bytearray()
        self.line_fault = ''
        self.duties = {1: 0, 2: 0}
        self.timeout = 0.0
        self._last_packet = clock()
        self.counts = {'packets': 0, 'bytes_in': 0, 'bytes_out': 0, 'crc_errors': 0,
                       'dropped': 0, 'timeouts': 0}

    def feed(self, data: bytes) -> bytes:
        """Take bytes from the host; return the controller's replies to the complete packets."""
        self.counts['bytes_in'] += len(data)
        self._buffer += data
        out = bytearray()
        buffer = self._buffer
        address = self.config.address
        while len(buffer) >= 2:
            if buffer[0] != address:
                del buffer[0]
                continue
            command = buffer[1]
            if command in rc.READS:
                del buffer[:2]
                out += self._answer(self._read(command), command)
            elif command in rc.WRITE_LENGTHS:
                size = 2 + rc.WRITE_LENGTHS[command] + 2
                if len(buffer) < size:
                    break
                packet = bytes(buffer[:size])
                del buffer[:size]
                if rc.crc16(packet[:-2]) != int.from_bytes(packet[-2:], 'big'):
                    # A real controller ignores a packet with a bad CRC: no acknowledgement.
                    self.counts['crc_errors'] += 1
                    continue
                self._write(command, rc.write_values(command, packet[2:-2]))
                out += self._answer(bytes([rc.ACK]), command, ack=True)
            else:
                del buffer[0]
        self.counts['bytes_out'] += len(out)
        return bytes(out)

    def _answer(self, data: bytes, command: int, ack: bool = False) -> bytes:
        self.counts['packets'] += 1
        self._last_packet = self._clock()
        if self.line_fault == 'drop':
            self.counts['dropped'] += 1
            return b''
        if ack:
            return data
        reply = rc.with_crc(data, bytes([self.config.address, command]))
        if self.line_fault == 'crc':
            reply = reply[:-2] + bytes([reply[-2] ^ 0xFF, reply[-1] ^ 0x5A])
        return reply

    def check_timeout(self) -> bool:
        """Stop both channels when no packet came for the serial timeout; return if it did."""
        if (self.timeout > 0 and any(self.duties.values())
                and self._clock() - self._last_packet > self.timeout):
            self.counts['timeouts'] += 1
            for channel in (1, 2):
                self._set_duty(channel, 0)
            return True
        return False

    # -- commands ------------------------------------------------------------------------------

    def _set_duty(self, channel: int, duty: int) -> None:
        config = self.config
        self.duties[channel] = duty
        if channel == config.motor_channel:
            sign = -1.0 if config.invert else 1.0
            supply = self.plant.capabilities.supply_voltage
            self.plant.write(DriveCommand(voltage=sign * duty / rc.MAX_DUTY * supply))
        elif channel == config.brake_channel and self.plant.capabilities.joint_b_lock:
            locked = abs(duty) >= 0.5 * config.lock_duty * rc.MAX_DUTY
            self.plant.write(DriveCommand(joint_b_locked=locked))

    def _write(self, command: int, values: tuple) -> None:
        config = self.config
        if command == rc.SETTIMEOUT:
            self.timeout = values[0] / 10.0
        elif command in (rc.M1DUTY, rc.M2DUTY):
            self._set_duty(1 if command == rc.M1DUTY else 2,
                           max(-rc.MAX_DUTY, min(rc.MAX_DUTY, values[0])))
        elif command in (rc.SETM1MAXCURRENT, rc.SETM2MAXCURRENT):
            channel = 1 if command == rc.SETM1MAXCURRENT else 2
            if channel == config.motor_channel and values[0] > 0:
                self.plant.write(DriveCommand(current_limit=min(
                    values[0] / 100.0, self.plant.capabilities.max_current)))

    def _read(self, command: int) -> bytes:
        config = self.config
        state = self.plant.read()
        motor = state.motor
        sign = -1.0 if config.invert else 1.0
        per_count = config.radians_per_count
        supply = state.supply_voltage
        supply = self.plant.capabilities.supply_voltage if supply != supply else supply
        motor_channel, brake = config.motor_channel, config.brake_channel
        if command in (rc.GETM1ENC, rc.GETM2ENC):
            count = int(round(sign * motor.position / per_count)) if (
                (command == rc.GETM1ENC) == (motor_channel == 1)) else 0
            values = (count, 0x80 if count < 0 else 0)
        elif command in (rc.GETM1SPEED, rc.GETM2SPEED):
            speed = int(round(sign * motor.velocity / per_count)) if (
                (command == rc.GETM1SPEED) == (motor_channel == 1)) else 0
            values = (speed, 1 if speed < 0 else 0)
        elif command == rc.GETMBATT:
            values = (int(round(max(0.0, supply) * 10)),)
        elif command == rc.GETPWMS:
            applied = int(round(sign * motor.voltage / max(supply, 1e-3) * rc.MAX_DUTY))
            applied = max(-rc.MAX_DUTY, min(rc.MAX_DUTY, applied)) if supply > 0 else 0
            pwm = {motor_channel: applied, brake: self.duties.get(brake, 0)}
            values = (pwm.get(1, 0), pwm.get(2, 0))
        elif command == rc.GETCURRENTS:
            amps = {motor_channel: int(round(abs(motor.current) * 100)),
                    brake: int(BRAKE_CURRENT * 100) if self.duties.get(brake) else 0}
            values = (amps.get(1, 0), amps.get(2, 0))
        elif command == rc.GETERROR:
            values = (rc.ERROR_MBATLOW if supply < config.min_supply else 0,)
        elif command == rc.GETM1MAXCURRENT:
            values = (int(round(motor.current_limit * 100)), 0)
        else:
            values = (VERSION,)
        return rc.read_reply(command, values)


class DeviceTransport:
    """A serial-like port in memory onto a :class:`RoboClawDevice` (pyserial's used subset)."""

    def __init__(self, device: RoboClawDevice) -> None:
        """Connect to ``device``; open at once."""
        self.device = device
        self._rx = bytearray()
        self.is_open = True
        self.written = 0

    def write(self, data: bytes) -> int:
        """Send bytes to the device; its replies become readable."""
        if not self.is_open:
            raise OSError('port closed')
        self.written += len(data)
        self._rx += self.device.feed(bytes(data))
        return len(data)

    def read(self, size: int = 1) -> bytes:
        """Return up to ``size`` bytes of replies (fewer: the read timed out)."""
        data = bytes(self._rx[:size])
        del self._rx[:size]
        return data

    def reset_input_buffer(self) -> None:
        """Drop unread replies."""
        self._rx.clear()

    flushInput = reset_input_buffer  # noqa: N815 (pyserial's old name, which basicmicro uses)

    def reset_output_buffer(self) -> None:
        """Nothing is buffered on the way out."""

    def close(self) -> None:
        """Close the port."""
        self.is_open = False


class EmulatorServer:
    """Serve a device on a pty in real time, its plant stepped with the wall clock."""

    def __init__(self, device: RoboClawDevice, link_path: str, baud: int = 115200,
                 line_time: bool = True) -> None:
        """
        Serve ``device``; the port's stable path is the symlink ``link_path``.

        :param baud: bit/s of the emulated line: a reply leaves no earlier than request and
            reply would take on the wire
        :param line_time: pace replies at ``baud`` (False: as fast as the pty)
        """
        self.device = device
        self.link_path = link_path
        self.baud = baud
        self.line_time = line_time
        self.lag = 0.0
        #: The most physics steps the emulator was ever behind the wall clock.
        self.max_behind = 0
        self._master = -1
        self._slave = -1
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name='roboclaw_emulator', daemon=True)

    @property
    def port(self) -> str:
        """Return the path to connect to."""
        return self.link_path

    def start(self) -> 'EmulatorServer':
        """Open the pty and start serving; return self."""
        self._open_pty()
        self._thread.start()
        return self

    def _open_pty(self) -> None:
        master, slave = os.openpty()
        tty.setraw(slave)
        self._master, self._slave = master, slave
        temporary = f'{self.link_path}.{os.getpid()}.tmp'
        if os.path.lexists(temporary):
            os.unlink(temporary)
        os.symlink(os.ttyname(slave), temporary)
        os.replace(temporary, self.link_path)

    def _close_pty(self) -> None:
        for descriptor in (self._master, self._slave):
            if descriptor >= 0:
                os.close(descriptor)
        self._master = self._slave = -1
        if os.path.lexists(self.link_path):
            os.unlink(self.link_path)

    def set_line_fault(self, mode: str) -> None:
        """Inject a line fault: 'drop', 'crc', 'hangup'; '' puts the line back."""
        if mode not in LINE_FAULTS:
            raise ValueError(f"unknown line fault '{mode}': use drop, crc, hangup or ''")
        with self._lock:
            if mode == 'hangup' and self._master >= 0:
                self._close_pty()
            elif mode != 'hangup' and self._master < 0:
                self._open_pty()
            self.device.line_fault = '' if mode == 'hangup' else mode

    def stop(self) -> None:
        """Stop serving, close the pty, remove the link."""
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=5.0)
        with self._lock:
            self._close_pty()

    def _run(self) -> None:
        plant = self.device.plant
        dt = plant.time_step
        start = time.monotonic()
        steps = 0
        # Replies on their way: (time they have fully crossed the wire, bytes).
        pending: list[tuple[float, bytes]] = []
        while not self._stop.is_set():
            with self._lock:
                master = self._master
            now = time.monotonic()
            due = start + (steps + 1) * dt
            if pending:
                due = min(due, pending[0][0])
            ready = []
            if master >= 0:
                try:
                    ready, _, _ = select.select([master], [], [], max(0.0, due - now))
                except (OSError, ValueError):
                    ready = []
            else:
                pending.clear()
                time.sleep(dt)
            if ready:
                pending += self._serve(master)
            while pending and pending[0][0] <= time.monotonic():
                self._send(master, pending.pop(0)[1])
            self.device.check_timeout()
            behind = int((time.monotonic() - start) / dt) - steps
            self.max_behind = max(self.max_behind, behind)
            if behind > 0:
                # One physics step at a time, the line served between them: a reply waits at
                # most one step's computation. Over 50 steps behind, the backlog is dropped.
                plant.step(dt)
                steps += 1
                if behind > 50:
                    self.lag += (behind - 1) * dt
                    steps = int((time.monotonic() - start) / dt)

    def _serve(self, master: int) -> list[tuple[float, bytes]]:
        """Read what the host sent; return the replies with the time they may leave."""
        received = time.monotonic()
        try:
            data = os.read(master, 4096)
        except OSError:
            return []
        reply = self.device.feed(data)
        if not reply:
            return []
        wire = (len(data) + len(reply)) * BITS_PER_BYTE / self.baud if self.line_time else 0.0
        return [(received + wire, reply)]

    def _send(self, master: int, reply: bytes) -> None:
        try:
            os.write(master, reply)
        except OSError:
            pass


def create_emulator(part: str = 'T1', offset: float = 0.03, design: str = 'adaptive',
                    config: 'RoboClawConfig | None' = None, link_path: str = '',
                    baud: int = 0) -> EmulatorServer:
    """
    Build the pybullet gripper with ``part`` at ``offset`` (m) and serve it (started).

    :param link_path: the port's path ('' : /tmp/adaptive_gripper_roboclaw_<pid>)
    :param baud: the emulated line's bit/s (0: the config's)
    """
    from adaptive_gripper.sim.backend import create_simulation
    from adaptive_gripper.parts import preset
    plant = create_simulation(design=design)
    if part:
        plant.spawn_part(preset(part), offset)
    device = RoboClawDevice(plant, config)
    path = link_path or f'/tmp/adaptive_gripper_roboclaw_{os.getpid()}'
    return EmulatorServer(device, path, baud or device.config.baud).start()


class EmulatorProcess:
    """
    ``adaptive-gripper emulate roboclaw`` in a child process; line faults through its stdin.

    :param port: the port path it serves (a symlink to its pty)
    :param arguments: further options of ``emulate`` (e.g. ['--part', 'P'])
    """

    def __init__(self, port: str, arguments: 'list[str] | None' = None) -> None:
        """Prepare the command (nothing runs before :meth:`start`)."""
        import sys
        self.port = port
        self.command = [sys.executable, '-m', 'adaptive_gripper.cli.main', 'emulate',
                        'roboclaw', '--port', port, *(arguments or [])]
        self.process = None
        self.lines: list[str] = []
        self._pending = b''

    def start(self, timeout: float = 30.0) -> 'EmulatorProcess':
        """Start it and wait (bounded) until its port exists; return self."""
        import subprocess
        # Unbuffered bytes: select() on a buffered reader misses lines already buffered.
        self.process = subprocess.Popen(self.command, stdin=subprocess.PIPE,
                                        stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                        bufsize=0)
        deadline = time.monotonic() + timeout
        while not os.path.exists(self.port):
            if self.process.poll() is not None or time.monotonic() > deadline:
                output = self.stop()
                raise RuntimeError(f'the emulator did not come up on {self.port}: {output}')
            time.sleep(0.05)
        return self

    def line(self, mode: str, timeout: float = 5.0) -> None:
        """Set the line: 'drop', 'crc', 'hangup' or 'ok'; return once the emulator has."""
        self._send(mode)
        self._expect(f'line: {mode}', timeout)

    def status(self, timeout: float = 5.0) -> str:
        """Ask for the duties and the line; return the 'status:' line it prints (bounded)."""
        self._send('status')
        return self._expect('status:', timeout)

    def _send(self, word: str) -> None:
        self.process.stdin.write(word.encode() + b'\n')

    def _expect(self, start: str, timeout: float) -> str:
        """Return the next line it prints that starts with ``start`` (bounded wait)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            while b'\n' in self._pending:
                line, self._pending = self._pending.split(b'\n', 1)
                text = line.decode(errors='replace')
                self.lines.append(text)
                if text.startswith(start):
                    return text.strip()
            if select.select([self.process.stdout], [], [], 0.1)[0]:
                self._pending += os.read(self.process.stdout.fileno(), 4096)
        raise TimeoutError(f"no '{start}' from the emulator within {timeout:g} s")

    def stop(self, grace: float = 10.0) -> str:
        """Stop it (Ctrl-C, then kill after ``grace`` s); return what it printed."""
        import signal
        import subprocess
        if self.process is None:
            return ''
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGINT)
            try:
                self.process.wait(grace)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(grace)
        output = self._pending + self.process.stdout.read()
        self.process.stdin.close()
        self.process.stdout.close()
        return '\n'.join(self.lines + [output.decode(errors='replace')])
