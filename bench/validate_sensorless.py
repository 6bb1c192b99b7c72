"""
The sensorless (model) locating source against the contact source, in simulation.

Run: ``.venv/bin/python bench/validate_sensorless.py [--count N] [--seed S] [--json FILE]
[--quantize] [--stop-switch] [--true-size [--part-margin M]]``.
Every grasp decides on the model (the motor alone); the contact source runs beside it on the
same samples. Prints one line per grasp and then the issue's numbers: Table I and ``--count``
randomized custom parts and offsets (located exactly when the contact source locates; the
location times within 2 control periods; the share of samples with the same stage, and the
samples on which they differ by stage pair), jams and misses (kinds ``wrong_part``: a goal
naming another part than the one held; ``miss``: parts out of reach; ``jam``: parts pinned
short of the stop: none may end located; counted apart, ``jams_and_misses_located`` for the
last two and ``wrong_part_located`` with those grasps' residuals beside the true grasps'
range, and split by the simulator's truth into the part held on S or not), the located onsets
within 2 periods
of the part's arrival at S (the simulator's truth, each source), the grasps located on S short
of the part's full rank by the simulator's truth (``model_located_short_of_full_rank``: the
rank of the part's supports in the engine as the grasp answered, ``truth_rank`` and
``truth_full`` of each result; the column ``truth``: S on S, that rank, = at or < short of
the full rank (a cylinder's 5 is full only with the turn about its axis free); the same of
the contact source as a check), and the cost per sample of each
source (wall clock; the machine is shared), overall and per scheme. ``--quantize`` reads the
drive as a RoboClaw reports it (the current in 10 mA steps, read 2 ms after the encoder: the
simulation's
``readings:``); ``--stop-switch`` fits the switch at S, on which the model then locates.
``--true-size`` grasps parts of their true size (``simulation.true_size``)
instead of the shipped ones grown by the collision margin, to which the model's tuning is fitted;
``--part-margin`` sets that margin (m, ``simulation.part_margin``).
"""

import argparse
import json
import math
import os

from adaptive_gripper.experiments.sensorless import cases, compare, summary
from adaptive_gripper.hardware.design import load_config
from adaptive_gripper.sim.backend import create_simulation


def _time(value: 'float | None') -> str:
    return '   -  ' if value is None else f'{value:6.3f}'


def main() -> None:
    """Run the cases and print the table and the summary."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--count', type=int, default=40, help='randomized parts (default 40)')
    parser.add_argument('--seed', type=int, default=8, help='their random seed (default 8)')
    parser.add_argument('--json', default=None, help='write every result and the summary here')
    parser.add_argument('--quantize', action='store_true',
                        help="the drive's readings as a RoboClaw's: current in 10 mA steps, read "
                             '2 ms after the encoder')
    parser.add_argument('--stop-switch', action='store_true',
                        help='a switch at S (the model locates on it)')
    parser.add_argument('--true-size', action='store_true',
                        help='parts of their true size, not grown by the collision margin')
    parser.add_argument('--part-margin', type=float, default=None,
                        help="the parts' collision margin, m (default: pybullet's 1 mm)")
    args = parser.parse_args()
    print(f'{os.cpu_count()} cores; load average {os.getloadavg()[0]:.2f} at the start')
    print(f'{"case":50} {"kind":10} {"on model":>13} {"on cont.":>9} {"lt model":>8} '
          f'{"lt cont":>7} {"agree":>6} {"resid":>6} {"truth":>5} evidence')
    config = load_config(None, 'adaptive')
    if args.true_size:
        config['simulation']['true_size'] = True
    if args.part_margin is not None:
        config['simulation']['part_margin'] = args.part_margin
    readings = config.setdefault('readings', {})
    if args.quantize:
        readings.update(current_resolution=0.01, read_skew=0.002)
    if args.stop_switch:
        readings.update(stop_switch=True)
    gripper = create_simulation('adaptive', config)
    results, kinds = [], []
    try:
        for case in cases(args.count, args.seed):
            result = compare(gripper, case.goal, case.spawned, case.scheme, case.offset,
                             case.label, pinned=case.pinned)
            results.append(result)
            kinds.append(case.kind)
            residual = '' if math.isnan(result.residual) else f'{result.residual:6.3f}'
            # The truth of the model's grasp as it answered: on S or not, rank of full rank.
            truth = (f'{"S" if result.truth_on_stop else "-"}{result.truth_rank.get("model")}'
                     f'{"=" if result.truth_full.get("model") else "<"}{result.full_rank}')
            outcome = {name: 'located' if ok else result.error[name]
                       for name, ok in result.success.items()}
            print(f'{case.label[:50]:50} {case.kind:10} {outcome["model"]:>13} '
                  f'{outcome["contacts"]:>9} {_time(result.location_time["model"]):>8} '
                  f'{_time(result.location_time["contacts"]):>7} {result.agreement:6.3f} '
                  f'{residual:>6} {truth:>5} {result.evidence}', flush=True)
    finally:
        gripper.close()
    numbers = summary(results, kinds)
    print(json.dumps(numbers, indent=2))
    if args.json:
        with open(args.json, 'w') as stream:
            json.dump({'summary': numbers, 'results': [dict(r.as_dict(), kind=kind)
                                                       for r, kind in zip(results, kinds)]},
                      stream, indent=1, default=str)


if __name__ == '__main__':
    main()
