"""
The RoboClaw backend against the emulated controller, without ROS.

Mostly on the in-memory transport (the device's bytes, no pty) with the fake plant, the device in
lockstep with the backend's cycles; then on the pty server with the pybullet plant: in lockstep,
a line fault ends a running grasp in the tick that meets it and reset recovers, and a grasp is
the same grasp as through the in-memory transport; in real time, the controller's serial
timeout stops a motor whose host hung up, and physics that falls behind is reported and caught
up, never skipped.
"""

from dataclasses import replace
import struct
import time

from adaptive_gripper.control.clock import SimulatedClock
from adaptive_gripper.control.grasp import ERROR_HARDWARE, ERROR_STOPPED
from adaptive_gripper.control.jobs import DriverSettings, GraspGoal
from adaptive_gripper.control.loop import DriverLoop
from adaptive_gripper.hardware import roboclaw_protocol as rc
from adaptive_gripper.hardware.fake import FakeGripper
from adaptive_gripper.hardware.interface import DriveCommand, LinkError, UnsupportedCommand
from adaptive_gripper.hardware.roboclaw import RoboClawGripper
from adaptive_gripper.hardware.roboclaw_link import load_config, make_link, RoboClawConfig
from adaptive_gripper.locating.sources import factory
from adaptive_gripper.parts import preset
from adaptive_gripper.sim.roboclaw_device import DeviceTransport, RoboClawDevice
from adaptive_gripper.sim.roboclaw_emulator import create_emulator, EmulatorServer, LAG_REPORT
from basicmicro.utils import initialize_crc_table
import pytest

#: The period of the in-memory rig's cycles, s.
PERIOD = 0.004
#: The test's link timeouts: the emulator is a thread or a process on a machine the suite
#: loads, not a controller that answers within a millisecond (test settings, not the shipped
#: config/roboclaw.yaml).
LENIENT = {'read_timeout': 1.0, 'retries': 4}


def basicmicro_crc(data: bytes) -> int:
    table, crc = initialize_crc_table(0x1021), 0
    for byte in data:
        crc = ((crc << 8) ^ table[(crc >> 8) ^ byte]) & 0xFFFF
    return crc


def pty_backend(server) -> RoboClawGripper:
    """Return a RoboClaw backend (opened) on the emulator ``server``'s pty, lenient timeouts."""
    config = replace(load_config(), port=server.port, **LENIENT)
    backend = RoboClawGripper(make_link(config), config)
    backend.open()
    return backend


def wait_for(condition, timeout: float = 10.0) -> bool:
    """Wait until ``condition()`` holds or ``timeout`` s have passed; return whether it held."""
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.01)
    return True


@pytest.fixture
def wired():
    """Return (backend, device, plant, clock): a RoboClaw on the fake plant, in memory."""
    plant = FakeGripper()
    device = RoboClawDevice(plant, lockstep=PERIOD)
    ports = []

    def port():
        ports.append(DeviceTransport(device))
        return ports[-1]
    config = RoboClawConfig(port='memory://roboclaw')
    backend = RoboClawGripper(make_link(config, port), config)
    backend.open()
    backend.ports = ports
    return backend, device, plant, SimulatedClock()


@pytest.mark.parametrize('data', [b'123456789', b'', bytes(range(256)), b'\x80\x10'])
def test_crc16_is_basicmicros(data):
    assert rc.crc16(data) == basicmicro_crc(data)
    assert rc.crc16(b'123456789') == 0x31C3


def test_open_sets_the_serial_timeout_the_current_limit_and_stops_the_motor(wired):
    backend, device, plant, _ = wired
    assert device.timeout == pytest.approx(0.2)
    assert device.duties == {1: 0, 2: 0}
    assert plant.motor.current_limit == pytest.approx(2.0)
    assert backend.state.contacts is None
    capabilities = backend.capabilities
    assert not capabilities.senses_contacts and capabilities.joint_b_lock
    assert capabilities.max_current == 10.0 and capabilities.real_time


def test_duty_current_limit_and_brake_reach_the_plant_and_read_back_in_si(wired):
    backend, device, plant, clock = wired
    backend.write(DriveCommand(voltage=6.0, current_limit=3.0, joint_b_locked=True))
    assert device.duties[1] == round(0.5 * rc.MAX_DUTY) and device.duties[2] == rc.MAX_DUTY
    assert plant.motor.voltage_command == pytest.approx(6.0, abs=1e-3)
    assert plant.motor.current_limit == pytest.approx(3.0) and plant.locked
    for _ in range(50):
        state = backend.read(*clock.tick(PERIOD))
    # Lockstep: each cycle moved the plant one period; the reading is stamped with the loop's time.
    assert plant.stamp == pytest.approx(50 * PERIOD) and state.stamp == clock.now()
    per_count = backend.config.radians_per_count
    assert plant.position > 100 * per_count
    assert state.motor.position == pytest.approx(plant.position, abs=per_count)
    assert state.motor.velocity == pytest.approx(plant.motor.velocity, abs=per_count)
    assert state.motor.current == pytest.approx(plant.motor.current, abs=0.01)
    assert state.motor.voltage == pytest.approx(plant.motor.voltage, abs=12.0 / rc.MAX_DUTY)
    assert state.joint_b_locked and state.supply_voltage == pytest.approx(12.0)
    assert state.motor.current_limit == pytest.approx(3.0) and not state.faults


def test_a_read_without_time_passing_uses_no_line_and_moves_nothing(wired):
    backend, device, plant, clock = wired
    backend.set_voltage(12.0)
    backend.read(*clock.tick(PERIOD))
    backend.read(*clock.tick(PERIOD))
    packets, position = device.counts['packets'], plant.position
    state = backend.read(clock.now(), 0.0)
    assert device.counts['packets'] == packets and plant.position == position
    assert state.stamp == clock.now() and state.motor == backend.state.motor


def test_an_unchanged_voltage_is_not_sent_again_and_reads_cost_few_bytes(wired):
    backend, device, plant, clock = wired
    backend.set_voltage(12.0)
    sent = backend.ports[-1].written
    packets = device.counts['packets']
    backend.set_voltage(12.0)
    assert backend.ports[-1].written == sent and device.counts['packets'] == packets
    before = device.counts['bytes_in'] + device.counts['bytes_out']
    ticks = backend.config.status_every * 10
    for _ in range(ticks):
        backend.read(*clock.tick(PERIOD))
    per_tick = (device.counts['bytes_in'] + device.counts['bytes_out'] - before) / ticks
    # Encoder, speed, currents, duties every tick; supply and errors every status_every.
    assert per_tick == pytest.approx(9 + 9 + 8 + 8 + (6 + 8) / backend.config.status_every)
    # At 115200 bit/s (10 bits a byte) the line alone allows this many ticks per second.
    assert 115200 / 10 / per_tick >= 300


class Switched(FakeGripper):
    """The fake plant with a switch at S, closed by the test."""

    closed = False

    @property
    def state(self):
        return replace(super().state, stop_switch=self.closed)


def test_a_switch_wired_to_s4_is_read_every_tick_in_the_status_word():
    plant = Switched()
    device = RoboClawDevice(plant, replace(RoboClawConfig(), stop_switch='S4'),
                            lockstep=PERIOD)
    config = RoboClawConfig(port='memory://roboclaw', stop_switch='S4')
    backend = RoboClawGripper(make_link(config, lambda: DeviceTransport(device)), config)
    backend.open()
    clock = SimulatedClock()
    capabilities = backend.capabilities
    assert capabilities.senses_stop and capabilities.current_resolution == 0.01
    assert backend.read(*clock.tick(PERIOD)).stop_switch is False
    plant.closed = True
    assert backend.read(*clock.tick(PERIOD)).stop_switch is True
    plant.closed = False
    assert backend.read(*clock.tick(PERIOD)).stop_switch is False
    # Wired to S5, S4's bit means nothing; without a switch the state says None.
    plant.closed = True
    device.config = replace(device.config, stop_switch='S5')
    assert backend.read(*clock.tick(PERIOD)).stop_switch is False
    plain = RoboClawConfig(port='memory://roboclaw')
    assert RoboClawGripper(make_link(plain, lambda: DeviceTransport(device)),
                           plain).state.stop_switch is None
    assert backend.time_step > RoboClawGripper(make_link(plain), plain).time_step
    with pytest.raises(ValueError, match='stop_switch'):
        RoboClawConfig(stop_switch='S3')


def test_bad_values_are_refused_before_anything_is_sent(wired):
    backend, device, plant, clock = wired
    packets = device.counts['packets']
    for command in (DriveCommand(voltage=float('nan')), DriveCommand(current_limit=11.0),
                    DriveCommand(current_limit=0.0), DriveCommand(voltage=5.0,
                                                                  current_limit=-1.0)):
        with pytest.raises(ValueError):
            backend.write(command)
    for time_, period in ((float('nan'), PERIOD), (0.0, -PERIOD), (0.0, float('inf'))):
        with pytest.raises(ValueError):
            backend.read(time_, period)
    assert device.counts['packets'] == packets and device.duties[1] == 0
    rigid = RoboClawGripper(backend.link, backend.config, design='rigid')
    with pytest.raises(UnsupportedCommand):
        rigid.set_joint_b_locked(True)


def test_a_write_with_a_bad_crc_is_ignored_by_the_device():
    plant = FakeGripper()
    device = RoboClawDevice(plant)
    packet = rc.with_crc(bytes([0x80, rc.M1DUTY]) + struct.pack('>h', 1000))
    assert device.feed(packet) == bytes([rc.ACK]) and device.duties[1] == 1000
    bad = packet[:-1] + bytes([packet[-1] ^ 1])
    assert device.feed(struct.pack('>BBh', 0x80, rc.M1DUTY, 2000) + bad[-2:]) == b''
    assert device.duties[1] == 1000 and device.counts['crc_errors'] == 1
    # Another address is not answered; a read is answered with a CRC over request and reply.
    assert device.feed(bytes([0x81, rc.GETMBATT])) == b''
    reply = device.feed(bytes([0x80, rc.GETMBATT]))
    assert struct.unpack('>H', reply[:2])[0] == 120
    assert rc.crc16(bytes([0x80, rc.GETMBATT]) + reply[:2]) == struct.unpack('>H', reply[2:])[0]


def test_the_device_stops_its_motor_without_packets_for_the_serial_timeout():
    now = [0.0]
    plant = FakeGripper()
    device = RoboClawDevice(plant, clock=lambda: now[0])
    device.feed(rc.with_crc(bytes([0x80, rc.SETTIMEOUT, 2])))
    device.feed(rc.with_crc(bytes([0x80, rc.M1DUTY]) + struct.pack('>h', 20000)))
    now[0] = 0.15
    assert not device.check_timeout() and device.duties[1] == 20000
    now[0] = 0.25
    assert device.check_timeout() and device.duties[1] == 0
    assert plant.motor.voltage_command == 0.0


def test_in_lockstep_each_encoder_read_after_the_first_advances_the_plant_one_period():
    plant = FakeGripper()
    device = RoboClawDevice(plant, lockstep=PERIOD)
    encoder = bytes([0x80, rc.GETM1ENC])
    speed = bytes([0x80, rc.GETM1SPEED])
    for expected in (0.0, PERIOD, 2 * PERIOD):
        device.feed(encoder)
        assert device.time == pytest.approx(expected) and plant.stamp == pytest.approx(expected)
        # Asked again at once (its reply late or lost): the same cycle.
        device.feed(encoder)
        assert device.time == pytest.approx(expected)
        device.feed(speed)
    # Other reads and writes take no time; the serial timeout counts the plant's time.
    device.feed(rc.with_crc(bytes([0x80, rc.SETTIMEOUT, 1])))
    device.feed(rc.with_crc(bytes([0x80, rc.M1DUTY]) + struct.pack('>h', 20000)))
    for command in (rc.GETM1SPEED, rc.GETCURRENTS, rc.GETPWMS, rc.GETMBATT, rc.GETERROR):
        device.feed(bytes([0x80, command]))
    assert device.time == pytest.approx(2 * PERIOD)
    assert not device.check_timeout()
    for _ in range(30):
        device.feed(encoder + speed)
    assert device.time == pytest.approx(32 * PERIOD)
    assert not device.check_timeout() and device.duties[1] == 20000
    with pytest.raises(ValueError, match='lockstep'):
        RoboClawDevice(plant, lockstep=-1.0)


@pytest.mark.parametrize('mode', ['drop', 'crc'])
def test_a_line_fault_raises_link_error_naming_the_port_until_reset(wired, mode):
    backend, device, plant, clock = wired
    backend.set_voltage(12.0)
    device.line_fault = mode
    with pytest.raises(LinkError, match='memory://roboclaw'):
        backend.read(*clock.tick(PERIOD))
    # Lost: nothing more is tried, except a blind stop the device still obeys.
    with pytest.raises(LinkError, match='reset'):
        backend.read(*clock.tick(PERIOD))
    with pytest.raises(LinkError):
        backend.set_voltage(0.0)
    assert device.duties[1] == 0
    with pytest.raises(LinkError):
        backend.clear_faults()
    device.line_fault = ''
    backend.clear_faults()
    assert not backend.state.faults and device.timeout == pytest.approx(0.2)


def test_a_low_supply_is_a_power_loss_fault(wired):
    backend, device, plant, clock = wired
    plant.motor.params = replace(plant.motor.params, supply_voltage=5.0)
    state = backend.state
    assert not state.faults
    for _ in range(backend.config.status_every):
        state = backend.read(*clock.tick(PERIOD))
    assert state.fault_kinds == ('power_loss',) and 'memory://roboclaw' in state.faults[0]


def test_the_config_file_loads_and_bad_values_are_named(tmp_path):
    config = load_config(port='/dev/ttyUSB3', baud=0)
    assert config.port == '/dev/ttyUSB3' and config.baud == 115200
    assert config.brake_channel == 2 and config.motor_channel == 1
    # The shipped link timeouts are a real controller's (basicmicro's defaults), not a test's.
    assert (config.read_timeout, config.retries) == (0.01, 2)
    bad = tmp_path / 'bad.yaml'
    bad.write_text('roboclaw:\n  motor_channel: 3\n')
    with pytest.raises(ValueError, match='motor_channel'):
        load_config(bad)
    bad.write_text('roboclaw:\n  colour: red\n')
    with pytest.raises(ValueError, match='colour'):
        load_config(bad)
    # the stroke lies within the mechanism's end stops (the design file's)
    bad.write_text('roboclaw:\n  stroke: [0.0, 1.5]\n')
    with pytest.raises(ValueError, match=r'stroke \[0.0, 1.5\] rad leaves the design.s motor '
                                         r'range \[-0.05, 1.2\]'):
        load_config(bad)


def test_the_driver_loop_over_the_line_ends_a_grasp_on_a_fault_and_reset_recovers(wired):
    backend, device, plant, clock = wired
    loop = DriverLoop(backend, DriverSettings(control_rate=1 / PERIOD), clock=clock)
    future = loop.submit_grasp(GraspGoal(preset('T1'), 'basic', 2.0, 30.0))
    for _ in range(10):
        loop.tick()
    assert not future.done() and device.duties[1] > 0 and plant.position > 0
    device.line_fault = 'drop'
    loop.tick()
    outcome = future.result(0)
    assert outcome.error_code == ERROR_HARDWARE and 'memory://roboclaw' in outcome.message
    assert device.duties[1] == 0
    device.line_fault = ''
    reset = loop.reset()
    loop.tick()
    assert reset.result(0) == 'faults cleared, motor at 0 V'
    again = loop.submit_grasp(GraspGoal(preset('T1'), 'joint_b_fixed', 2.0, 30.0))
    loop.tick()
    assert device.duties[1] > 0 and device.duties[2] == rc.MAX_DUTY
    loop.stop()
    loop.tick()
    assert again.result(0).error_code == ERROR_STOPPED and device.duties[1] == 0


def test_a_goal_that_meets_a_dead_line_as_it_starts_is_answered_with_the_fault(wired):
    backend, device, plant, clock = wired
    loop = DriverLoop(backend, DriverSettings(control_rate=1 / PERIOD), clock=clock)
    device.line_fault = 'drop'
    future = loop.submit_grasp(GraspGoal(preset('T1'), 'basic', 2.0, 30.0))
    loop.tick()
    outcome = future.result(0)
    assert outcome.error_code == ERROR_HARDWARE and 'memory://roboclaw' in outcome.message
    assert loop.fault and loop.counts['failed'] == 1


@pytest.mark.parametrize('mode', ['drop', 'crc', 'hangup'])
def test_over_the_pty_a_line_fault_ends_a_grasp_in_the_tick_that_meets_it(mode):
    settings = DriverSettings(control_rate=150.0)
    server = create_emulator('T1', 0.03, lockstep=settings.period)
    try:
        backend = pty_backend(server)
        loop = DriverLoop(backend, settings, clock=SimulatedClock())
        future = loop.submit_grasp(GraspGoal(preset('T1'), 'basic', 2.0, 30.0))
        for _ in range(15):
            loop.tick()
        device = server.device
        assert not future.done() and device.duties[1] > 0
        assert device.time == pytest.approx(15 * settings.period)
        server.set_line_fault(mode)
        # The first tick after the fault ends the grasp: its reads fail within the link's
        # timeouts (bench/bench_serial.py measures how long that takes on the wall clock).
        ticks = 0
        while not future.done() and ticks < 20:
            loop.tick()
            ticks += 1
        outcome = future.result(0)
        assert outcome.error_code == ERROR_HARDWARE and server.port in outcome.message
        assert ticks == 1, ticks
        if mode == 'hangup':
            # No host, no control cycles: in lockstep the plant waits where it was (the
            # controller's serial timeout, in real time, is the next test's).
            assert device.duties[1] > 0 and device.time == pytest.approx(15 * settings.period)
        else:
            # The blind stop reaches the controller (sent without waiting for an answer); the
            # tick's cycle, its retries included, took one period.
            assert wait_for(lambda: device.duties[1] == 0), device.duties
            assert device.time == pytest.approx(16 * settings.period)
        server.set_line_fault('')
        reset = loop.reset()
        loop.tick()
        assert reset.result(0) == 'faults cleared, motor at 0 V' and device.duties[1] == 0
        backend.close()
    finally:
        server.stop()


def test_in_real_time_the_serial_timeout_stops_the_motor_of_a_host_that_hung_up():
    server = create_emulator('T1', 0.03)
    try:
        backend = pty_backend(server)
        backend.set_voltage(12.0)
        device = server.device
        assert device.duties[1] > 0 and device.timeout == pytest.approx(0.2)
        server.set_line_fault('hangup')
        # The physics runs on with the wall clock; 0.2 s without a packet stop the channels.
        assert wait_for(lambda: device.duties[1] == 0), device.counts
        assert device.counts['timeouts'] == 1
        backend.close()
    finally:
        server.stop()


class CountingPlant(FakeGripper):
    """The fake plant, counting the physics steps it is handed."""

    def __init__(self) -> None:
        super().__init__()
        self.reads = 0

    def read(self, time: float, period: float):
        self.reads += 1
        return super().read(time, period)


def test_in_real_time_physics_that_falls_behind_is_reported_and_caught_up_not_skipped(tmp_path):
    plant = CountingPlant()
    lines: list = []
    server = EmulatorServer(RoboClawDevice(plant), str(tmp_path / 'claw'),
                            report=lines.append).start()
    try:
        dt = plant.time_step
        stall = 0.3
        assert wait_for(lambda: plant.reads > 10)
        # The server's loop cannot run while its lock is held: a machine too busy for it.
        with server._lock:
            time.sleep(stall)
            stalled_at, seen = plant.reads, len(lines)
        assert wait_for(lambda: any('caught up' in line for line in lines[seen:])), lines
        caught_up_at = plant.reads
    finally:
        server.stop()
    assert any('behind the wall clock' in line for line in lines[seen:]), lines
    assert server.fell_behind >= 1 and server.max_lag >= stall - 0.05
    assert server.max_lag > LAG_REPORT
    # Every physics step the stall held up was run afterwards, none was dropped.
    assert caught_up_at - stalled_at >= stall / dt - 2, (caught_up_at, stalled_at)
    assert server.device.time == pytest.approx(plant.reads * dt)


def model_grasp(backend, part: str, scheme: str, settings):
    """Grasp on the model estimator on the simulated clock, tick by tick; return the outcome."""
    loop = DriverLoop(backend, settings, factory(
        'model', current_resolution=backend.capabilities.current_resolution),
        clock=SimulatedClock())
    future = loop.submit_grasp(GraspGoal(preset(part), scheme, 2.0, 30.0))
    for _ in range(int(30.0 * settings.control_rate) + 100):
        if future.done():
            break
        loop.tick()
    return future.result(0)


def run_lockstep_grasp(backend, plant_time, part: str, scheme: str, settings) -> tuple:
    """Grasp on the model estimator on the simulated clock; return the outcome's signature."""
    outcome = model_grasp(backend, part, scheme, settings)
    ticks = settings.control_rate
    return (outcome.success, round(outcome.location_time * ticks),
            round(outcome.total_time * ticks), tuple(stage for _, stage in outcome.history),
            round(plant_time() * ticks), outcome.error)


def test_a_grasp_over_the_pty_in_lockstep_is_the_grasp_over_memory_tick_for_tick():
    """Bytes through a pty and a thread of their own, or in memory: the same grasp, to the tick."""
    from adaptive_gripper.sim.backend import create_simulation
    settings = DriverSettings(control_rate=150.0)
    plant = create_simulation()
    server = create_emulator('T1', 0.03, lockstep=settings.period)
    try:
        plant.spawn_part(preset('T1'), 0.03)
        device = RoboClawDevice(plant, lockstep=settings.period)
        config = RoboClawConfig(port='memory://roboclaw')
        memory = RoboClawGripper(make_link(config, lambda: DeviceTransport(device)), config)
        memory.open()
        in_memory = run_lockstep_grasp(memory, lambda: device.time, 'T1', 'joint_b_fixed',
                                       settings)
        over_pty = run_lockstep_grasp(pty_backend(server), lambda: server.device.time, 'T1',
                                      'joint_b_fixed', settings)
    finally:
        server.stop()
        plant.close()
    assert in_memory[0], in_memory
    assert over_pty == in_memory


@pytest.mark.slow
@pytest.mark.parametrize('part', ['T1', 'T2', 'C', 'P'])
@pytest.mark.parametrize('scheme', ['basic', 'joint_b_fixed'])
def test_the_model_estimator_over_the_protocol_in_lockstep_matches_the_simulation(part, scheme):
    """
    The same grasp through the protocol, in lockstep with the physics, as the simulation's.

    What differs is only the line: bytes, CRC, and the controller's units (encoder counts,
    10 mA of current, 1/32767 of duty), which round what the model reads. The docs claim the
    same outcome, the location time within one control tick and the end of the grasp in the
    same tick (docs/hardware/README.md).
    """
    from adaptive_gripper.sim.backend import create_simulation
    from adaptive_gripper.experiments.run import driver_settings, run_grasp
    settings = driver_settings()
    simulation = create_simulation()
    plant = create_simulation()
    try:
        reference = run_grasp(simulation, preset(part), scheme, offset=0.03, source='model')
        plant.spawn_part(preset(part), 0.03)
        device = RoboClawDevice(plant, lockstep=settings.period)
        config = RoboClawConfig(port='memory://roboclaw')
        backend = RoboClawGripper(make_link(config, lambda: DeviceTransport(device)), config)
        backend.open()
        success, located, total, _, _, error = run_lockstep_grasp(
            backend, lambda: device.time, part, scheme, settings)
    finally:
        simulation.close()
        plant.close()
    rate = settings.control_rate
    assert success == reference.success and error == reference.error, reference.message
    # With joint B free and no switch at S the motor shows no step at S: both paths say
    # stalled. P meets S above its resting face and can turn about it, which the motor cannot
    # see: never located on the motor (full rank unconfirmed).
    assert success == (scheme == 'joint_b_fixed' and part != 'P'), reference.message
    if success:
        assert abs(located - round(reference.location_time * rate)) <= 1
    assert total == round(reference.sim_time * rate)


@pytest.mark.slow
@pytest.mark.parametrize('part', ['T1', 'T2', 'C', 'P'])
@pytest.mark.parametrize('scheme', ['basic', 'joint_b_fixed'])
def test_with_the_switch_at_s_on_s4_the_model_grasps_every_preset_in_both_schemes(part, scheme):
    """
    Over the protocol, in lockstep: the model source, the switch at S wired to input S4.

    The controller reads the current in 10 mA steps (the model's thresholds have that floor)
    and the switch in its status word; with it, joint B free is located too
    (docs/hardware/README.md, "A switch at S").
    """
    from adaptive_gripper.hardware.design import load_config as load_sim
    from adaptive_gripper.sim.backend import create_simulation
    from adaptive_gripper.experiments.run import driver_settings
    from adaptive_gripper.experiments.sensorless import support_truth
    settings = driver_settings()
    sim = load_sim(None, 'adaptive')
    sim['readings'] = dict(sim.get('readings') or {}, stop_switch=True)
    plant = create_simulation('adaptive', sim)
    try:
        plant.spawn_part(preset(part), 0.03)
        config = RoboClawConfig(port='memory://roboclaw', stop_switch='S4')
        device = RoboClawDevice(plant, config, lockstep=settings.period)
        backend = RoboClawGripper(make_link(config, lambda: DeviceTransport(device)), config)
        backend.open()
        outcome = model_grasp(backend, part, scheme, settings)
        touching = plant.probe.stop_truth()[0]
        truth = support_truth(plant)
    finally:
        plant.close()
    assert outcome.final.source == 'model'
    # The switch says the part is on S, not that it lies flat on the guide and against the
    # wall: P, which meets S above its resting face and can turn about it (at 30 mm it does,
    # and rolls off S as the drive closes on), is never located on it (unconfirmed); the
    # others are, at full rank.
    if part == 'P':
        assert not outcome.success and 'unconfirmed' in outcome.message, outcome.message
    else:
        assert outcome.success, outcome.message
        assert outcome.final.evidence == 'stop_switch' and touching
        assert truth['full'], truth


@pytest.mark.slow
def test_emulate_prints_its_port_serves_it_and_stops_cleanly(tmp_path):
    import subprocess
    import sys
    port = str(tmp_path / 'claw')
    command = [sys.executable, '-m', 'adaptive_gripper.cli.main', 'emulate', 'roboclaw',
               '--port', port, '--duration', '1.5', '--fault', 'drop', '--fault-after', '0.5']
    done = subprocess.run(command, capture_output=True, text=True, timeout=60,
                          stdin=subprocess.DEVNULL)
    assert done.returncode == 0, done.stderr
    assert f'serial.port:={port}' in done.stdout and 'line fault: drop' in done.stdout
    assert 'physics in real time' in done.stdout and 'none skipped' in done.stdout
    assert not (tmp_path / 'claw').exists()
    lockstep = subprocess.run(command[:7] + ['--duration', '0.5', '--lockstep', '150'],
                              capture_output=True, text=True, timeout=60,
                              stdin=subprocess.DEVNULL)
    assert lockstep.returncode == 0, lockstep.stderr
    assert 'lockstep at 150 Hz' in lockstep.stdout and 'clock:=simulated' in lockstep.stdout
    for option in (['--offset', '0.5'], ['--lockstep', '-3']):
        bad = subprocess.run(command[:5] + option, capture_output=True, text=True,
                             timeout=60, stdin=subprocess.DEVNULL)
        assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1
        assert option[0] in bad.stderr
