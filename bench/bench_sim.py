"""
How much faster than real time a whole simulated grasp runs, per part and scheme.

Run: ``.venv/bin/python bench/bench_sim.py [--repeat N]``. Prints, for each preset and scheme,
the simulated time of the grasp (start of closing until located), the wall time it took and
their ratio; and the same for the rigid design on a cylinder inside its adaptivity area.
"""

import argparse
import statistics
import time

from adaptive_gripper.hardware.sim_backend import create_simulation
from adaptive_gripper.parts import make_part, preset
from adaptive_gripper.sim.run import run_grasp

TARGET = 20.0


def measure(design: str, part, scheme: str, offset: float, repeat: int) -> tuple:
    """Return (simulated s, best wall s, ratio, located) over ``repeat`` fresh grasps."""
    gripper = create_simulation(design)
    try:
        walls, sim, located = [], 0.0, True
        for _ in range(repeat):
            start = time.perf_counter()
            run = run_grasp(gripper, part, scheme, offset)
            walls.append(time.perf_counter() - start)
            sim, located = run.sim_time, located and run.success
    finally:
        gripper.close()
    wall = min(walls)
    return sim, wall, sim / wall, located


def main() -> None:
    """Measure and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--repeat', type=int, default=3, help='grasps per case (best counts)')
    args = parser.parse_args()
    print(f'{"design":9} {"part":5} {"scheme":14} {"sim s":>7} {"wall s":>7} {"x real":>7}')
    ratios = []
    cases = [('adaptive', name, preset(name), scheme, 0.03)
             for name in ('T1', 'T2', 'C', 'P') for scheme in ('basic', 'joint_b_fixed')]
    cases.append(('rigid', 'R12', make_part('C', radius=0.012), 'basic', 0.01))
    for design, name, part, scheme, offset in cases:
        sim, wall, ratio, located = measure(design, part, scheme, offset, args.repeat)
        ratios.append(ratio)
        note = '' if located else '  (not located)'
        print(f'{design:9} {name:5} {scheme:14} {sim:7.3f} {wall:7.3f} {ratio:7.1f}{note}')
    print(f'median {statistics.median(ratios):.1f} x real time, worst {min(ratios):.1f} x '
          f'(target {TARGET:g} x)')


if __name__ == '__main__':
    main()
