"""
The shipped design's placement envelope in turn: up to which |psi| every grasp is located.

Run: ``nice -n 10 .venv/bin/python bench/turn_envelope.py [--workers 2]`` (616 grasps, about
6 minutes on two shared cores; resumes ``--out``). The shipped design grasps the family of an
optimisation specification (default ``config/optimize/table1_held.yaml``: T1, T2, C, P) under
its schemes, with its fixed settings (the 3 s time limit), at the initial gaps a = 25 to 40 mm
in 2.5 mm steps and the initial turns psi = 0, +-0.005, +-0.01, +-0.015, +-0.02, +-0.03 rad, as
the optimiser's trials do (a grasp counts as located by the success rule, the simulator's truth
agreeing). It prints the located grasps per gap and turn, every failure, per gap the largest
|psi| up to which every grasp at every turn of the grid no larger is located, and the gaps at
which every grasp is located square to S (the envelope in gap and turn). The held-out
placements of ``config/optimize/table1_held.yaml`` are drawn from it: between those gaps,
square to S.
``--best-of DIR`` grasps the best design of an optimisation run instead (``--out`` another
folder), for the same measurement of its envelope. ``--held-out`` grasps the specification's
held-out placements instead of the grid (the optimiser's own held-out comparison of that design,
without its trials) and prints their mean and worst location time, located and stalled grasps,
and the failures: ``--held-out --best-of DIR`` and ``--held-out`` alone re-measure a study's
comparison on today's engine.
"""

import argparse
import csv
from pathlib import Path
import sys

from adaptive_gripper.experiments.optimize import evaluate, grasp_tasks, LocalEngine, Record
from adaptive_gripper.experiments.optimize_spec import design_setup, load_spec, OptimizeError

ROOT = Path(__file__).resolve().parents[1]
OFFSETS = (0.025, 0.0275, 0.03, 0.0325, 0.035, 0.0375, 0.04)
YAWS = (0.0, 0.005, -0.005, 0.01, -0.01, 0.015, -0.015, 0.02, -0.02, 0.03, -0.03)


def turn_limit(rows: list[dict], yaws: list[float]) -> 'float | None':
    """Return the largest |psi| of the grid up to which every grasp is located (None: not 0)."""
    best = None
    for magnitude in sorted({abs(y) for y in yaws}):
        at = [r for r in rows if abs(float(r['yaw'])) <= magnitude + 1e-12]
        if evaluate(at).located < len(at):
            break
        best = magnitude
    return best


def best_values(trials_csv: Path, names: list[str]) -> tuple[dict, str]:
    """Return the variables of a run's best trial (feasible, lowest objective) and a label."""
    with open(trials_csv, newline='') as stream:
        rows = [row for row in csv.DictReader(stream) if row['feasible'] == 'true']
    objective = next(name for name in rows[0] if name.startswith('objective_'))
    best = min(rows, key=lambda row: (float(row[objective]), int(row['trial'])))
    return {name: float(best[name]) for name in names}, f'trial {best["trial"]}'


def main() -> int:
    """Run (or resume) the grasps; print the table, the failures and the envelope."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--spec', default=str(ROOT / 'config' / 'optimize' / 'table1_held.yaml'))
    parser.add_argument('--out', default=str(ROOT / 'docs' / 'sim' / 'turn_envelope'))
    parser.add_argument('--workers', type=int, default=2)
    parser.add_argument('--best-of', default=None, metavar='DIR',
                        help="grasp the best design of an optimisation run's DIR/trials.csv "
                             '(its variables, as the optimiser set them) instead of the shipped')
    parser.add_argument('--held-out', action='store_true',
                        help="grasp the specification's held-out placements, not the grid")
    args = parser.parse_args()
    spec = load_spec(args.spec)
    values, label = ({}, 'shipped') if args.best_of is None else best_values(
        Path(args.best_of) / 'trials.csv', [v.name for v in spec['variables']])
    setup, problem = design_setup(values, spec['_base'], spec['fixed'])
    assert problem is None, problem
    placements = (spec['held_out'] if args.held_out
                  else [(o, y) for o in OFFSETS for y in YAWS])
    work = grasp_tasks(spec, values, setup, placements, spec['family'], spec['schemes'], label)
    kind = 'held-out' if args.held_out else 'turn-envelope'
    try:
        record = Record(Path(args.out), f'{kind}-{label}-' + spec['identity'])
    except OptimizeError as error:
        print(f'turn_envelope.py: {error}', file=sys.stderr)
        return 2
    todo = [task for task in work if task['key'] not in record.rows]
    print(f'{label}: {len(work)} grasps, {len(todo)} to run', file=sys.stderr, flush=True)
    engine = LocalEngine(args.workers)
    try:
        engine.run(todo, lambda row: record.add(row, label))
    finally:
        engine.close()
        record.close()
    rows = [record.rows[task['key']] for task in work]
    if args.held_out:
        held = evaluate(rows)
        print(f'{label} on the {len(placements)} held-out placements of {args.spec}: mean '
              f'{held.mean_time:.3f} s, worst {held.worst_time:.3f} s over the located, '
              f'{held.located}/{held.grasps} located, {held.stalled} stalled')
        for failure in held.failures:
            print(f'  {failure}')
        return 0
    print(f'{label}: located of ' + str(len(spec['family']) * len(spec['schemes']))
          + ' (parts x schemes) per gap a (rows) and turn psi (columns, rad)')
    print('a mm  ' + ' '.join(f'{y:+7.3f}' for y in sorted(YAWS)))
    for offset in OFFSETS:
        cells = []
        for yaw in sorted(YAWS):
            at = [r for r in rows if float(r['offset']) == offset and float(r['yaw']) == yaw]
            cells.append(f'{evaluate(at).located:7d}')
        print(f'{offset * 1e3:4.1f}  ' + ' '.join(cells))
    print('failures:')
    for row in rows:
        if not (row['success'] and row['truth_on_stop']):
            print(f"  {row['part']} {row['scheme']} a = {float(row['offset']) * 1e3:g} mm psi = "
                  f"{float(row['yaw']):+g} rad: {row['error'] or 'success off S by the truth'}")
    limits = {offset: turn_limit([r for r in rows if float(r['offset']) == offset], YAWS)
              for offset in OFFSETS}
    print('per gap a, the largest |psi| of the grid up to which every grasp is located:')
    for offset, limit in limits.items():
        print(f'  a = {offset * 1e3:4.1f} mm: '
              + ('none (a grasp at psi = 0 fails)' if limit is None else f'{limit:g} rad'))
    inside = {offset: limit for offset, limit in limits.items() if limit is not None}
    located = sum(evaluate([r]).located for r in rows)
    print(f'{located} of {len(rows)} grasps located; every grasp located at psi = 0 at a = '
          + (', '.join(f'{o * 1e3:g}' for o in inside) + ' mm' if inside else 'no gap of the grid')
          + (f' (|psi| up to {min(inside.values()):g} rad at all of them)' if inside else ''))
    return 0


if __name__ == '__main__':
    sys.exit(main())
