"""
Table I of the paper in the simulation, without ROS: location times of T1, T2, C, P per scheme.

Run ``python -m adaptive_gripper.experiments.table1``: one grasp per part and scheme (each in the
state of a new simulation), printed beside the paper's measured times. The simulated times come
from the physics (motor, linkage, springs, friction) and the contact-based stages; nothing in them
is a per-part or per-scheme constant.

The paper does not give its prototype's drive speed. ``--close-voltage`` and ``--gear-ratio``
run the table with a slower (or faster) drive, to compare the times themselves rather than only
their ratio; ``--help`` lists the options.
"""

import argparse
from dataclasses import replace
import sys

from adaptive_gripper import paper
from adaptive_gripper.arguments import OneLineParser
from adaptive_gripper.control.grasp import GraspConfig
from adaptive_gripper.experiments.run import driver_settings, GraspRun, run_grasp
from adaptive_gripper.hardware.design import design_motor, load_design
from adaptive_gripper.hardware.motor import MotorParams
from adaptive_gripper.parts import preset
from adaptive_gripper.sim.backend import create_simulation

#: The paper's Table I, location time in s.
PAPER = paper.TABLE_I
PARTS = ('T1', 'T2', 'C', 'P')
SCHEMES = ('basic', 'joint_b_fixed')


def reduction(basic: dict, fixed: dict) -> float:
    """Return the reduction of the mean location time, as the paper's 34 %: 1 - mean / mean."""
    return 1.0 - sum(fixed.values()) / sum(basic.values())


def run_table(offset: float = 0.03, motor_params: 'MotorParams | None' = None,
              config: 'GraspConfig | None' = None) -> dict[tuple[str, str], GraspRun]:
    """
    Grasp every preset in both schemes; return the runs keyed by (part, scheme).

    :param motor_params: the DC gearmotor (None: the design's, config/design/adaptive.yaml)
    :param config: the grasp configuration (None: the driver's, config/gripper_driver.yaml)
    """
    gripper = create_simulation('adaptive', motor_params=motor_params)
    try:
        return {(part, scheme): run_grasp(gripper, preset(part), scheme, offset, config=config)
                for part in PARTS for scheme in SCHEMES}
    finally:
        gripper.close()


def parse_arguments(argv: 'list[str] | None' = None) -> argparse.Namespace:
    """Parse the command line (exit 2 with one line on stderr for a bad value)."""
    parser = OneLineParser(
        prog='python -m adaptive_gripper.experiments.table1',
        description="Table I of the paper in simulation, beside the paper's times.")
    parser.add_argument('--close-voltage', type=float, default=None, metavar='V',
                        help="motor voltage while closing, V (default: the driver's)")
    parser.add_argument('--gear-ratio', type=float, default=None, metavar='N',
                        help="gearbox ratio (default: the design's, 750)")
    parser.add_argument('--timeout', type=float, default=None, metavar='S',
                        help="time limit of each grasp, s (default: the driver's)")
    args = parser.parse_args(argv)
    checks = (('--close-voltage', args.close_voltage, 0.0, 12.0),
              ('--gear-ratio', args.gear_ratio, 1.0, 1e6),
              ('--timeout', args.timeout, 0.0, 3600.0))
    for name, value, low, high in checks:
        if value is not None and not low < value <= high:
            parser.error(f'{name} must be in ({low:g}, {high:g}], got {value:g}')
    return args


def main(argv: 'list[str] | None' = None) -> int:
    """Print the simulated Table I beside the paper's; exit 1 if a grasp was not located."""
    args = parse_arguments(argv)
    motor = design_motor(load_design(None, 'adaptive'))
    if args.gear_ratio is not None:
        motor = replace(motor, gear_ratio=args.gear_ratio)
    config = driver_settings().grasp_config(motor.supply_voltage)
    if args.close_voltage is not None:
        config = replace(config, close_voltage=args.close_voltage)
    if args.timeout is not None:
        config = replace(config, timeout=args.timeout)
    print(f'drive: {config.close_voltage:g} V closing, gear ratio {motor.gear_ratio:g}, '
          f'current limit {config.current_limit:g} A, time limit {config.timeout:g} s',
          flush=True)
    runs = run_table(motor_params=motor, config=config)
    failures = [f'{part} {scheme}: {run.error}' for (part, scheme), run in runs.items()
                if not run.success]
    times = {scheme: {part: runs[part, scheme].location_time for part in PARTS}
             for scheme in SCHEMES}
    # The means and the reduction over the parts located under both schemes, as the paper's.
    both = [part for part in PARTS
            if all(times[scheme][part] is not None for scheme in SCHEMES)]
    print(f'{"location time, s":26}' + ''.join(f'{part:>8}' for part in PARTS)
          + f'{"mean":>8}')
    for scheme in SCHEMES:
        row = times[scheme]
        cells = ''.join(f'{value:8.3f}' if value is not None else f'{"failed":>8}'
                        for value in row.values())
        mean = (f'{sum(row[part] for part in both) / len(both):8.3f}' if both
                else f'{"-":>8}')
        print(f'{"simulation, " + scheme:26}{cells}{mean}')
    for scheme in SCHEMES:
        row = PAPER[scheme]
        print(f'{"paper, " + scheme:26}' + ''.join(f'{row[p]:8.2f}' for p in PARTS)
              + f'{sum(row.values()) / len(row):8.2f}')
    print(f'{"paper / simulation":26}' + ''.join(
        f'{PAPER["basic"][p] / times["basic"][p]:8.1f}' if times['basic'][p] else f'{"-":>8}'
        for p in PARTS) + '   (basic)')
    print(f'{"":26}' + ''.join(
        f'{PAPER["joint_b_fixed"][p] / times["joint_b_fixed"][p]:8.1f}'
        if times['joint_b_fixed'][p] else f'{"-":>8}' for p in PARTS) + '   (joint B fixed)')
    if both:
        per_part = ', '.join(
            f'{part} {100 * (1 - times["joint_b_fixed"][part] / times["basic"][part]):.0f} %'
            for part in both)
        located = {scheme: {part: times[scheme][part] for part in both} for scheme in SCHEMES}
        print(f'mean reduction with joint B fixed: simulation '
              f'{100 * reduction(located["basic"], located["joint_b_fixed"]):.1f} % over '
              f'{", ".join(both)}, paper '
              f'{100 * reduction(PAPER["basic"], PAPER["joint_b_fixed"]):.1f} % '
              f'(per part: {per_part})')
    else:
        print('mean reduction with joint B fixed: no part located under both schemes')
    if failures:
        print(f'not located ({"; ".join(failures)}): exit 1')
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
