"""
Table I of the paper in the simulation, without ROS: location times of T1, T2, C, P per scheme.

Run ``python -m adaptive_gripper.sim.table1``: one grasp per part and scheme (each in the state
of a new simulation), printed beside the paper's measured times. The simulated times come from
the physics (motor, linkage, springs, friction) and the contact-based stages; nothing in them is
a per-part or per-scheme constant.
"""

import sys

from adaptive_gripper import paper
from adaptive_gripper.parts import preset
from adaptive_gripper.sim.backend import create_simulation
from adaptive_gripper.sim.run import GraspRun, run_grasp

#: The paper's Table I, location time in s.
PAPER = paper.TABLE_I
PARTS = ('T1', 'T2', 'C', 'P')
SCHEMES = ('basic', 'joint_b_fixed')


def reduction(basic: dict, fixed: dict) -> float:
    """Return the reduction of the mean location time, as the paper's 34 %: 1 - mean / mean."""
    return 1.0 - sum(fixed.values()) / sum(basic.values())


def run_table(offset: float = 0.03) -> dict[tuple[str, str], GraspRun]:
    """Grasp every preset in both schemes; return the runs keyed by (part, scheme)."""
    gripper = create_simulation('adaptive')
    try:
        return {(part, scheme): run_grasp(gripper, preset(part), scheme, offset)
                for part in PARTS for scheme in SCHEMES}
    finally:
        gripper.close()


def main() -> int:
    """Print the simulated Table I beside the paper's; exit 1 if a grasp failed."""
    runs = run_table()
    times = {scheme: {part: runs[part, scheme].location_time for part in PARTS}
             for scheme in SCHEMES}
    print(f'{"location time, s":26}' + ''.join(f'{part:>8}' for part in PARTS)
          + f'{"mean":>8}')
    failed = False
    for scheme in SCHEMES:
        row = times[scheme]
        failed = failed or any(value is None for value in row.values())
        cells = ''.join(f'{value:8.3f}' if value is not None else f'{"failed":>8}'
                        for value in row.values())
        mean = (f'{sum(row.values()) / len(row):8.3f}' if not failed else f'{"-":>8}')
        print(f'{"simulation, " + scheme:26}{cells}{mean}')
    for scheme in SCHEMES:
        row = PAPER[scheme]
        print(f'{"paper, " + scheme:26}' + ''.join(f'{row[p]:8.2f}' for p in PARTS)
              + f'{sum(row.values()) / len(row):8.2f}')
    if failed:
        print('a grasp failed: no reduction')
        return 1
    per_part = ', '.join(
        f'{part} {100 * (1 - times["joint_b_fixed"][part] / times["basic"][part]):.0f} %'
        for part in PARTS)
    print(f'mean reduction with joint B fixed: simulation '
          f'{100 * reduction(times["basic"], times["joint_b_fixed"]):.1f} %, paper '
          f'{100 * reduction(PAPER["basic"], PAPER["joint_b_fixed"]):.1f} % '
          f'(per part: {per_part})')
    return 0


if __name__ == '__main__':
    sys.exit(main())
