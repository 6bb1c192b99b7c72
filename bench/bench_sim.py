"""
How much faster than real time a whole simulated grasp runs, per part and scheme.

Run: ``.venv/bin/python bench/bench_sim.py [--repeat N]``. Prints, for each preset and scheme,
the simulated time of the grasp (start of closing until located), the wall-clock and the CPU
time the grasp loop took (physics, contacts, locator and executor; without building the
simulation and spawning the part), both ratios and the 1-minute load average at the end of the
case; and the same for the rigid design on a cylinder inside its adaptivity area. The machine
is shared: the CPU-time ratio is what the code achieves, the wall-clock one what the load left.
"""

import argparse
import os
import statistics

from adaptive_gripper.parts import make_part, PartSpec, preset
from adaptive_gripper.sim.backend import create_simulation
from adaptive_gripper.sim.run import run_grasp

TARGET = 20.0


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


def main() -> None:
    """Measure and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--repeat', type=int, default=3, help='grasps per case (best counts)')
    args = parser.parse_args()
    print(f'{os.cpu_count()} cores; load average {os.getloadavg()[0]:.2f} at the start')
    print(f'{"design":9} {"part":5} {"scheme":14} {"sim s":>7} {"wall s":>7} {"x wall":>7} '
          f'{"CPU s":>7} {"x CPU":>7} {"load":>5}')
    ratios, cpu_ratios = [], []
    cases = [('adaptive', name, preset(name), scheme, 0.03)
             for name in ('T1', 'T2', 'C', 'P') for scheme in ('basic', 'joint_b_fixed')]
    cases.append(('rigid', 'R12', make_part('C', radius=0.012), 'basic', 0.01))
    for design, name, part, scheme, offset in cases:
        sim, wall, cpu, located = measure(design, part, scheme, offset, args.repeat)
        ratios.append(sim / wall)
        cpu_ratios.append(sim / cpu)
        note = '' if located else '  (not located)'
        print(f'{design:9} {name:5} {scheme:14} {sim:7.3f} {wall:7.3f} {sim / wall:7.1f} '
              f'{cpu:7.3f} {sim / cpu:7.1f} {os.getloadavg()[0]:5.2f}{note}')
    print(f'wall clock: median {statistics.median(ratios):.1f} x real time, worst '
          f'{min(ratios):.1f} x; CPU: median {statistics.median(cpu_ratios):.1f} x, worst '
          f'{min(cpu_ratios):.1f} x (target {TARGET:g} x)')


if __name__ == '__main__':
    main()
