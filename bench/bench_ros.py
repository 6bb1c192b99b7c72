"""
Speed of the ROS layer: bring-up, grasp overhead beyond the physics, locating_state rate, cancel.

Each measurement runs ``adaptive-gripper bringup`` in a child process on a private ROS_DOMAIN_ID
and talks to it as a client would. Run: ``.venv/bin/python bench/bench_ros.py``. Prints rates and
ratios; asserts nothing (wall times depend on the machine and its load).
"""

import statistics
import time

from adaptive_gripper.grasp import GraspConfig, GraspController
from adaptive_gripper.hardware.sim_backend import create_simulation
from adaptive_gripper.locating.locator import ContactLocator
from adaptive_gripper.parts import preset
from adaptive_gripper.ros.client import client_session, make_goal, preset_part
from adaptive_gripper.ros.process import BringupProcess, private_domain_id
from adaptive_gripper_interfaces.msg import ContactArray, LocatingState, MotorState

CONTROL_PERIOD = 0.004  # the driver's default control rate, 250 Hz
OFFSET = 0.03


def key(message) -> int:
    """Return a message's stamp in ns."""
    return message.header.stamp.sec * 10**9 + message.header.stamp.nanosec


def core_grasp(part: str, scheme: str) -> tuple[float, float, int]:
    """
    Run the driver's loop in-process (physics, contact locator, controller), no ROS.

    :return: wall time s, simulated time s, control ticks
    """
    sim = create_simulation('adaptive')
    try:
        sim.reset()
        sim.spawn_part(preset(part), OFFSET)
        controller = GraspController(sim, GraspConfig(timeout=10.0))
        locator = ContactLocator()
        start = sim.read().stamp
        status = controller.start(scheme, stamp=start)
        locator.start(start)
        ticks = 0
        wall = time.perf_counter()
        while not status.done:
            state = sim.step(CONTROL_PERIOD)
            status = controller.tick(state, locator.update(state.stamp, state.contacts or ()))
            ticks += 1
        return time.perf_counter() - wall, state.stamp - start, ticks
    finally:
        sim.close()


def bench_bringup(runs: int = 3) -> None:
    """Time from starting the child process until the action server and services answer."""
    times = []
    for _ in range(runs):
        domain = private_domain_id()
        start = time.perf_counter()
        with BringupProcess(real_time_factor=0.0, domain_id=domain), \
                client_session('bench_bringup', domain_id=domain) as client:
            if not client.wait_for_driver(60.0):
                raise RuntimeError('the bring-up did not come up within 60 s')
            times.append(time.perf_counter() - start)
    print(f'bring-up to action server ready: median {statistics.median(times):.2f} s '
          f'(runs: {", ".join(f"{t:.2f}" for t in times)})')


def bench_grasps(parts: 'tuple[str, ...]' = ('T1', 'C', 'P')) -> None:
    """Grasp round trip through the action vs the same loop in-process; locating_state rate."""
    domain = private_domain_id()
    with BringupProcess(real_time_factor=0.0, domain_id=domain), \
            client_session('bench_grasp', domain_id=domain) as client:
        client.wait_for_driver(60.0)
        states: list = []
        contacts: list = []
        client.node.create_subscription(LocatingState, '/gripper/locating_state',
                                        states.append, 10000)
        client.node.create_subscription(ContactArray, '/gripper/contacts', contacts.append,
                                        10000)
        for part in parts:
            core_wall, core_sim, ticks = core_grasp(part, 'basic')
            client.spawn(preset_part(part), OFFSET)
            client.spin_until(lambda: False, 0.2)
            states.clear()
            contacts.clear()
            start = time.perf_counter()
            result = client.grasp(make_goal(preset_part(part), 'basic', timeout=10.0),
                                  timeout=300.0)
            wall = time.perf_counter() - start
            during = [key(message) for message in contacts]
            client.spin_until(lambda: False, 0.5)
            answered = {key(state) for state in states}
            first = min(answered) if answered else 0
            samples = [stamp for stamp in during if stamp >= first]
            grasp_states = [state for state in states if key(state) <= max(during, default=0)]
            print(f'grasp {part} basic: {"located" if result.success else result.message}; '
                  f'sim {result.total_time:.2f} s, {ticks} ticks in-process')
            print(f'  wall: ROS action {wall:.2f} s, in-process loop {core_wall:.2f} s '
                  f'(sim {core_sim:.2f} s): overhead {wall - core_wall:.2f} s, '
                  f'{1e3 * (wall - core_wall) / max(1, len(samples)):.2f} ms per control tick, '
                  f'ratio {wall / core_wall:.1f}x; simulation speed {result.total_time / wall:.2f}'
                  f'x real time')
            print(f'  locating_state: {len(grasp_states) / wall:.0f} Hz of wall time, '
                  f'{len(grasp_states) / max(result.total_time, 1e-9):.0f} Hz of sim time; '
                  f'{sum(stamp in answered for stamp in samples)} of {len(samples)} contacts '
                  f'samples answered')


def bench_cancel(real_time_factor: float, runs: int = 3) -> None:
    """Wall time from a cancel request to its answer, to the motor cut and to the result."""
    domain = private_domain_id()
    with BringupProcess(real_time_factor=real_time_factor, domain_id=domain), \
            client_session('bench_cancel', domain_id=domain) as client:
        client.wait_for_driver(60.0)
        motor: list = []
        client.node.create_subscription(
            MotorState, '/gripper/motor_state',
            lambda message: motor.append((time.perf_counter(), message)), 10000)
        answers, cuts, results = [], [], []
        for _ in range(runs):
            client.spawn(preset_part('P'), 0.04)
            seen: list = []
            handle = client.send_grasp(make_goal(preset_part('P'), timeout=30.0),
                                       lambda feedback: seen.append(feedback.state.stage))
            client.spin_until(lambda: bool(seen), 10.0)
            client.spin_until(lambda: False, 0.1)
            start = time.perf_counter()
            client.cancel(handle)
            answers.append(time.perf_counter() - start)
            client.grasp_result(handle, 10.0)
            results.append(time.perf_counter() - start)
            client.spin_until(lambda: False, 0.2)
            # the cut: the first sample after the request whose voltage falls below the command
            after = [(when, message) for when, message in motor if when > start]
            cut = next((when for when, message in after
                        if message.voltage < 11.99), None)
            cuts.append((cut - start) if cut is not None else float('nan'))
            client.trigger('release', 30.0)
        print(f'cancel (real_time_factor {real_time_factor:g}): answered in '
              f'{1e3 * statistics.median(answers):.1f} ms, motor voltage falling on the topic '
              f'after {1e3 * statistics.median(cuts):.1f} ms, result after '
              f'{1e3 * statistics.median(results):.1f} ms (medians of {runs}; control period '
              f'{1e3 * CONTROL_PERIOD:.0f} ms)')


def main() -> None:
    """Run every measurement."""
    bench_bringup()
    bench_grasps()
    bench_cancel(1.0)
    bench_cancel(0.0)


if __name__ == '__main__':
    main()
