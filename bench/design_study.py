"""
Design study of the adaptive gripper: crank length x supply voltage, four presets, both schemes.

Runs ``config/sweeps/adaptive_design.yaml`` on the sweep engine (resuming ``--out``), writes the
heat map of the mean location time (one panel per part and scheme, the optimum and the shipped
design marked) and prints, per design, the mean location time over the eight grasps, the
optimum against the shipped design (crank scale 1.0, 12 V), per scheme, and every failure.
``--parts T1 T2 C`` prints the means and the optimum over those parts' grasps only (the
picture and the failures stay whole): the table of a study where one part fails everywhere.

Run: ``.venv/bin/python bench/design_study.py [--workers N] [--scheduler ADDRESS]
[--parts NAME ...]``.
"""

import argparse
import math
import os
from pathlib import Path
import sys

from adaptive_gripper.experiments.sweep import run_sweep
from adaptive_gripper.experiments.sweep_spec import load_spec
from adaptive_gripper.plots.sweep import cells, optimum, plot_sweep, read_csv

ROOT = Path(__file__).resolve().parents[1]
X, Y = 'linkage.crank_scale', 'drive.voltage'


def _mean(rows: list[dict]) -> float:
    times = [row['location_time'] for row in rows]
    return sum(times) / len(times) if rows and all(row['success'] for row in rows) else math.nan


def main() -> int:
    """Run the study and print its result."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--spec', default=str(ROOT / 'config' / 'sweeps' / 'adaptive_design.yaml'))
    parser.add_argument('--out', default=str(ROOT / 'docs' / 'sim' / 'design_study.csv'))
    parser.add_argument('--png', default=str(ROOT / 'docs' / 'sim' / 'design_study.png'))
    parser.add_argument('--workers', type=int, default=os.cpu_count() or 1)
    parser.add_argument('--scheduler', default=None)
    parser.add_argument('--parts', nargs='+', default=None, metavar='NAME',
                        help="the parts the table's means are over (default: every part)")
    args = parser.parse_args()
    spec = load_spec(args.spec)
    run_sweep(spec, args.out, workers=args.workers, scheduler=args.scheduler)
    rows = read_csv(args.out)
    baseline = tuple(spec['plot']['baseline'])
    plot_sweep(rows, args.png, X, Y, 'location_time', baseline=baseline,
               title=spec.get('description', ''))
    print(f'{len(rows)} grasps, {sum(bool(r["success"]) for r in rows)} located')
    failures = [row for row in rows if not row['success']]
    if args.parts:
        rows = [row for row in rows if row['part'] in args.parts]
        if not rows:
            print(f'no grasps of {" ".join(args.parts)} in {args.out}', file=sys.stderr)
            return 2
    print(f'mean location time over the {len(rows) // len(cells(rows, X, Y))} grasps of each '
          f'design{" of " + ", ".join(args.parts) if args.parts else ""}, s ({X} across, {Y} '
          f'down; nan: a grasp failed):')
    xs = sorted({row[X] for row in rows})
    print('         ' + ''.join(f'{x:>8g}' for x in xs))
    for y in sorted({row[Y] for row in rows}):
        means = [_mean([r for r in rows if r[X] == x and r[Y] == y]) for x in xs]
        print(f'{y:6g} V ' + ''.join(f'{m:8.3f}' for m in means))
    best = optimum(rows, X, Y)
    shipped = _mean([r for r in rows if (r[X], r[Y]) == baseline])
    if best is not None:
        print(f'optimum: {X} = {best.x:g}, {Y} = {best.y:g}: {best.mean_time:.3f} s against '
              f'{shipped:.3f} s shipped ({(1 - best.mean_time / shipped) * 100:.1f} % less)')
        for scheme in spec['schemes']:
            at_best = _mean([r for r in rows if r['scheme'] == scheme
                             and (r[X], r[Y]) == (best.x, best.y)])
            at_shipped = _mean([r for r in rows if r['scheme'] == scheme
                                and (r[X], r[Y]) == baseline])
            print(f'  {scheme}: {at_best:.3f} s against {at_shipped:.3f} s')
    for row in failures:
        print(f'failed: {row["part"]} {row["scheme"]} {X} = {row[X]:g}, {Y} = {row[Y]:g}: '
              f'{row["error"]} after {row["sim_time"]:.2f} s, final rank {row["final_rank"]:g}')
    print(f'figure: {args.png}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
