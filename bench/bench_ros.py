"""
Speed of the ROS layer: a grasp at the physics' speed, locating_state rate, idle CPU, cancel.

Each measurement runs ``adaptive-gripper bringup`` in a child process on a private ROS_DOMAIN_ID
and talks to it as a client would; the in-process numbers are the same grasps through
:func:`adaptive_gripper.experiments.run.run_grasp` (the driver's loop without ROS), measured in the
same run. Run: ``.venv/bin/python bench/bench_ros.py``. Prints times and ratios; asserts nothing
(wall times depend on the machine and its load).
"""

import os
import statistics
import threading
import time

from adaptive_gripper.cli.bringup_process import BringupProcess, private_domain_id
from adaptive_gripper.experiments.run import driver_settings, run_grasp
from adaptive_gripper.parts import preset
from adaptive_gripper.ros.client import client_session, make_goal, preset_part
from adaptive_gripper.sim.backend import create_simulation
from adaptive_gripper_interfaces.msg import LocatingState, MotorState
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.qos import QoSProfile, ReliabilityPolicy

CONTROL_PERIOD = driver_settings().period
OFFSET = 0.03
PARTS = ('T1', 'T2', 'C', 'P')
SCHEMES = ('basic', 'joint_b_fixed')


def bench_bringup(runs: int = 3) -> None:
    """Time from starting the child process until the action server and services answer."""
    times = []
    for _ in range(runs):
        domain = private_domain_id()
        start = time.perf_counter()
        with BringupProcess(real_time_factor=0.0, domain_id=domain, discovery_wait=0.0), \
                client_session('bench_bringup', domain_id=domain) as client:
            if not client.wait_for_driver(60.0):
                raise RuntimeError('the bring-up did not come up within 60 s')
            times.append(time.perf_counter() - start)
    print(f'bring-up to action server ready: median {statistics.median(times):.2f} s '
          f'(runs: {", ".join(f"{t:.2f}" for t in times)})')


def diagnostics_value(messages: list, key: str) -> float:
    """Return a value of the driver's latest /diagnostics message, as a float."""
    return float({item.key: item.value for item in messages[-1].status[0].values}[key])


def bench_grasps(real_time_factor: float, runs: int = 3) -> None:
    """
    Wall time per grasp through the action vs in-process; locating_state seen outside.

    For each preset and scheme the in-process grasp and the ROS grasp alternate ``runs`` times
    (medians), so that the machine's load meets both alike. The driver's own loop time of the
    grasp (``last_grasp_wall_time`` on /diagnostics) splits the ROS wall time into the ticks and
    the round trips of goal and result.
    """
    sim = create_simulation('adaptive')
    domain = private_domain_id()
    with BringupProcess(real_time_factor=real_time_factor, domain_id=domain, discovery_wait=0.0), \
            client_session('bench_grasp', domain_id=domain) as client:
        client.wait_for_driver(60.0)
        states: list = []
        diagnostics: list = []
        best_effort = QoSProfile(depth=10000, reliability=ReliabilityPolicy.BEST_EFFORT)
        client.node.create_subscription(LocatingState, '/gripper/locating_state',
                                        states.append, best_effort)
        client.node.create_subscription(DiagnosticArray, '/diagnostics', diagnostics.append, 10)
        ratios = []
        print(f'grasps through the action at sim.real_time_factor {real_time_factor:g} '
              f'(medians of {runs}; ROS: goal sent to result received; loop: the ticks of the '
              'grasp in the driver):')
        for part in PARTS:
            for scheme in SCHEMES:
                core, ros, loop, seen = [], [], [], []
                for _ in range(runs):
                    core.append(run_grasp(sim, preset(part), scheme, OFFSET).wall_time)
                    client.spawn(preset_part(part), OFFSET)
                    client.spin_until(lambda: False, 0.05)
                    states.clear()
                    start = time.perf_counter()
                    result = client.grasp(make_goal(preset_part(part), scheme, timeout=10.0),
                                          timeout=300.0)
                    ros.append(time.perf_counter() - start)
                    count = len(diagnostics)
                    client.spin_until(lambda: len(diagnostics) > count, 3.0)
                    loop.append(diagnostics_value(diagnostics, 'last_grasp_wall_time'))
                    end = result.final_state.header.stamp
                    stamps = [state.header.stamp for state in states]
                    seen.append(stamps.index(end) + 1 if end in stamps else 0)
                ticks = round(result.total_time / CONTROL_PERIOD)
                core_wall, ros_wall = statistics.median(core), statistics.median(ros)
                ratio = ros_wall / core_wall
                ratios.append(ratio)
                print(f'  {part:2} {scheme:13} {"located" if result.success else "FAILED"}: '
                      f'ROS {ros_wall:6.3f} s (loop {statistics.median(loop):6.3f} s), '
                      f'in-process {core_wall:6.3f} s, ratio {ratio:5.2f}x, '
                      f'{1e3 * (ros_wall - core_wall) / max(1, ticks):5.2f} ms/tick more; '
                      f'locating_state {min(seen)}/{ticks} samples seen, '
                      f'sim {result.total_time:.3f} s = {result.total_time / ros_wall:.2f}x '
                      'real time')
        print(f'  ratio ROS / in-process: median {statistics.median(ratios):.2f}x, '
              f'max {max(ratios):.2f}x (at factor 1 the pace is real time by design)')
    sim.close()


def cpu_seconds(pid: int) -> float:
    """Return the user + system CPU time of a process, s (Linux /proc)."""
    with open(f'/proc/{pid}/stat') as stream:
        fields = stream.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def bench_idle(seconds: float = 5.0) -> None:
    """CPU share of an idle bring-up (default real-time factor, a part spawned, nothing moving)."""
    domain = private_domain_id()
    bringup = BringupProcess(real_time_factor=1.0, domain_id=domain, discovery_wait=0.0)
    with bringup, client_session('bench_idle', domain_id=domain) as client:
        client.wait_for_driver(60.0)
        client.spawn(preset_part('T1'), OFFSET)
        client.spin_until(lambda: False, 1.0)
        pid = bringup.process.pid
        before, start = cpu_seconds(pid), time.perf_counter()
        done = threading.Event()
        done.wait(seconds)
        share = (cpu_seconds(pid) - before) / (time.perf_counter() - start)
    print(f'idle bring-up: {100 * share:.1f} % of a core (over {seconds:g} s, no subscriber)')


def bench_cancel(real_time_factor: float, runs: int = 3) -> None:
    """Wall time from a cancel request to its answer, to the motor cut and to the result."""
    domain = private_domain_id()
    with BringupProcess(real_time_factor=real_time_factor, domain_id=domain, discovery_wait=0.0), \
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
    bench_grasps(0.0)
    bench_grasps(1.0, runs=1)
    bench_idle()
    bench_cancel(1.0)
    bench_cancel(0.0)


if __name__ == '__main__':
    main()
