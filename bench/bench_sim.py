"""
How much faster than real time a whole simulated grasp runs, per part and scheme.

Run: ``.venv/bin/python bench/bench_sim.py [--repeat N]``. Prints, for each preset and scheme,
the simulated time of the grasp (start of closing until located), the wall-clock and the CPU
time the grasp loop took (physics, contacts, locator and executor; without building the
simulation and spawning the part), both ratios and the 1-minute load average at the end of the
case; and the same for the rigid design on a cylinder inside its adaptivity area. The machine
is shared: the CPU-time ratio is what the code achieves, the wall-clock one what the load left.

``--split`` prints instead where the time of the eight adaptive grasps goes, per simulated
second: each piece of the control tick is timed by a wrapper (which adds about 1 us a call).
"""

import argparse
import collections
import os
import statistics
import time
from typing import Any

from adaptive_gripper.control.loop import DriverLoop
from adaptive_gripper.experiments.run import run_grasp
from adaptive_gripper.locating.locator import ContactLocator
from adaptive_gripper.locating.observer import ContactObserver
from adaptive_gripper.parts import make_part, PartSpec, preset
from adaptive_gripper.sim.backend import create_simulation, SimulatedGripper
from adaptive_gripper.sim.drive import Drive
from adaptive_gripper.sim.scene import Scene

TARGET = 20.0

#: The cases: (design, part, radius of a custom cylinder in m (0: the preset), scheme, offset
#: a in m): every preset under both schemes, and a cylinder inside the rigid jaw's area.
CASES = [('adaptive', name, 0.0, scheme, 0.03)
         for name in ('T1', 'T2', 'C', 'P') for scheme in ('basic', 'joint_b_fixed')]
CASES.append(('rigid', 'C', 0.012, 'basic', 0.01))


def case_part(name: str, radius: float) -> PartSpec:
    """Return a case's part: the preset, or a cylinder of ``radius``."""
    return make_part(name, radius=radius) if radius else preset(name)


def case_label(name: str, radius: float) -> str:
    """Return a case's part as printed: the preset's name, or R and the radius in mm."""
    return f'R{radius * 1000:g}' if radius else name


def measure(design: str, part: PartSpec, scheme: str, offset: float,
            repeat: int) -> tuple[float, float, float, bool]:
    """Return (simulated s, best wall s, best CPU s, located) over ``repeat`` fresh grasps."""
    gripper = create_simulation(design)
    walls, cpus, sim, located = [], [], 0.0, True
    try:
        for _ in range(repeat):
            run = run_grasp(gripper, part, scheme, offset)
            walls.append(run.wall_time)
            cpus.append(run.cpu_time)
            sim, located = run.sim_time, located and run.success
    finally:
        gripper.close()
    return sim, min(walls), min(cpus), located


# The pieces of a control tick that --split times, nested as printed.
PIECES = [('the control tick, all of it', DriverLoop, 'tick'),
          ('  backend read (physics and state read)', SimulatedGripper, 'read'),
          ('    physics loop (motor model, springs, drives)', Drive, 'run'),
          ('      stepSimulation', None, 'stepSimulation'),
          ('    state read', SimulatedGripper, '_read_state'),
          ('      contacts and their merging', Scene, 'contacts'),
          ('  locator', ContactLocator, 'update'),
          ('    observer (merge, support matrix, reactions)', ContactObserver, 'observe')]


def timed(spent: collections.Counter, key: str, function: Any) -> Any:
    """Return ``function`` wrapped to add its wall time to ``spent[key]``."""
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        start = time.perf_counter()
        try:
            return function(*args, **kwargs)
        finally:
            spent[key] += time.perf_counter() - start
    return wrapper


def split() -> None:
    """Print where the time of the eight adaptive grasps goes, ms per simulated second."""
    spent: collections.Counter = collections.Counter()
    for label, owner, name in PIECES:
        if owner is not None:
            setattr(owner, name, timed(spent, label, getattr(owner, name)))
    gripper = create_simulation('adaptive')
    client = gripper.client
    client.stepSimulation = timed(spent, PIECES[3][0], client.stepSimulation)
    simulated = cpu = 0.0
    try:
        for name in ('T1', 'T2', 'C', 'P'):
            for scheme in ('basic', 'joint_b_fixed'):
                run = run_grasp(gripper, preset(name), scheme, 0.03)
                simulated, cpu = simulated + run.sim_time, cpu + run.cpu_time
    finally:
        gripper.close()
    print(f'{simulated:.2f} s simulated in {cpu:.2f} s of CPU ({simulated / cpu:.1f} x real '
          f'time, with the timers); ms per simulated second:')
    for label, _, _ in PIECES:
        print(f'{label:50} {1000 * spent[label] / simulated:7.1f}')


def main() -> None:
    """Measure and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--repeat', type=int, default=3, help='grasps per case (best counts)')
    parser.add_argument('--split', action='store_true',
                        help='print where the time goes instead (ms per simulated second)')
    args = parser.parse_args()
    if args.split:
        split()
        return
    print(f'{os.cpu_count()} cores; load average {os.getloadavg()[0]:.2f} at the start')
    print(f'{"design":9} {"part":5} {"scheme":14} {"sim s":>7} {"wall s":>7} {"x wall":>7} '
          f'{"CPU s":>7} {"x CPU":>7} {"load":>5}')
    ratios, cpu_ratios = [], []
    for design, name, radius, scheme, offset in CASES:
        sim, wall, cpu, located = measure(design, case_part(name, radius), scheme, offset,
                                          args.repeat)
        label = case_label(name, radius)
        ratios.append(sim / wall)
        cpu_ratios.append(sim / cpu)
        note = '' if located else '  (not located)'
        print(f'{design:9} {label:5} {scheme:14} {sim:7.3f} {wall:7.3f} {sim / wall:7.1f} '
              f'{cpu:7.3f} {sim / cpu:7.1f} {os.getloadavg()[0]:5.2f}{note}')
    print(f'wall clock: median {statistics.median(ratios):.1f} x real time, worst '
          f'{min(ratios):.1f} x; CPU: median {statistics.median(cpu_ratios):.1f} x, worst '
          f'{min(cpu_ratios):.1f} x (target {TARGET:g} x)')


if __name__ == '__main__':
    main()
