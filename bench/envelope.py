"""
The working envelope of the adaptive gripper, and whether its successes tell the truth.

Runs ``config/sweeps/adaptive_envelope.yaml`` (every preset and scheme over the gap a and the
turn psi) and ``config/sweeps/adaptive_design.yaml`` (the design study) on the sweep engine,
resuming the CSVs of ``docs/sim``, draws the envelope (``docs/sim/envelope.png``) and prints:

- per part and scheme, how many of the turns are located at each gap, and the envelope's
  limits: the largest gap up to which every placement of the grid is located, over every turn
  and square to S (psi = 0) alone (with the gaps located square to S beyond it);
- over both sweeps, the successes whose answered state is below the part's full rank, or
  whose part the simulator's truth has off the stop S when the grasp answered (both should be
  0), and the share of successes answered CLAMPED.

Run: ``.venv/bin/python bench/envelope.py [--workers N]``.
"""

import argparse
import math
import os
from pathlib import Path
import sys

from adaptive_gripper.experiments.sweep import run_sweep
from adaptive_gripper.experiments.sweep_spec import load_spec
from adaptive_gripper.parts import preset
from adaptive_gripper.plots.sweep import plot_sweep, read_csv

ROOT = Path(__file__).resolve().parents[1]
SWEEPS = ROOT / 'config' / 'sweeps'
DOCS = ROOT / 'docs' / 'sim'


def full_rank(part: str) -> int:
    """Return a preset's full rank: 6, or 5 for a cylinder (its spin leaves it located)."""
    return 5 if preset(part).shape == 'cylinder' else 6


def _limit(members: list[dict], offsets: list[float]) -> float:
    """Return the largest gap up to which every member is located (nan: not the first)."""
    limit = math.nan
    for offset in offsets:
        at = [row for row in members if row['offset'] == offset]
        if not all(row['success'] for row in at):
            break
        limit = offset
    return limit


def envelope_table(rows: list[dict]) -> list[str]:
    """
    Return the table's lines: located turns per gap, and the limits, per part and scheme.

    The limits: over every turn of the grid, and square to S (psi = 0) alone, with the gaps
    located square to S beyond that limit.
    """
    offsets = sorted({row['offset'] for row in rows})
    lines = ['located turns (of ' + str(len({row['yaw'] for row in rows})) + ') per gap a, mm:',
             f'{"part, scheme":20}' + ''.join(f'{a * 1e3:5.0f}' for a in offsets)
             + '  limit, mm  limit at psi = 0, mm (and located beyond it)']
    for part in sorted({row['part'] for row in rows}):
        for scheme in ('basic', 'joint_b_fixed'):
            members = [row for row in rows if row['part'] == part and row['scheme'] == scheme]
            if not members:
                continue
            counts = [sum(bool(row['success']) for row in members if row['offset'] == offset)
                      for offset in offsets]
            square = [row for row in members if row['yaw'] == 0.0]
            limit, square_limit = _limit(members, offsets), _limit(square, offsets)
            beyond = [f'{row["offset"] * 1e3:.0f}' for row in sorted(
                square, key=lambda row: row['offset']) if row['success']
                and not row['offset'] <= square_limit]
            lines.append(f'{part + ", " + scheme:20}' + ''.join(f'{c:5d}' for c in counts)
                         + (f'  {limit * 1e3:9.0f}' if math.isfinite(limit) else '       none')
                         + (f'  {square_limit * 1e3:9.0f}' if math.isfinite(square_limit)
                            else '       none')
                         + (f' ({", ".join(beyond)})' if beyond else ''))
    return lines


def truth_summary(rows: list[dict]) -> list[str]:
    """Return the lines on the successes: below full rank, off S by the truth, CLAMPED."""
    located = [row for row in rows if row['success']]
    low = [row for row in located if int(row['final_rank']) < full_rank(str(row['part']))]
    off = [row for row in located if not row['truth_on_stop']]
    clamped = [row for row in located if row['final_stage'] == 'CLAMPED']
    again = [row for row in located if row['relocations']]
    lines = [f'{len(rows)} grasps, {len(located)} successes: {len(low)} below full rank, '
             f"{len(off)} off the stop S by the simulator's truth; "
             f'{len(clamped)} ({100 * len(clamped) / max(1, len(located)):.1f} %) answered '
             f'CLAMPED; {len(again)} after the drive closed again']
    for row in (low + off)[:20]:
        lines.append(f'  {row["part"]} {row["scheme"]} a = {row["offset"]:g}: rank '
                     f'{row["final_rank"]:g}, truth on S {row["truth_on_stop"]}, gap '
                     f'{row["truth_gap"]:g} m')
    return lines


def main() -> int:
    """Run both sweeps (resuming), draw the envelope, print the tables."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--workers', type=int, default=os.cpu_count() or 1)
    parser.add_argument('--scheduler', default=None)
    args = parser.parse_args()
    results = {}
    for name, out in (('adaptive_envelope', 'envelope.csv'),
                      ('adaptive_design', 'design_study.csv')):
        spec = load_spec(SWEEPS / f'{name}.yaml')
        run_sweep(spec, DOCS / out, workers=args.workers, scheduler=args.scheduler)
        results[name] = read_csv(DOCS / out)
    envelope = results['adaptive_envelope']
    plot_sweep(envelope, DOCS / 'envelope.png', 'offset', 'yaw', 'success',
               title='adaptive gripper: share located over the gap a and the turn psi '
                     '(config/sweeps/adaptive_envelope.yaml)')
    print('\n'.join(envelope_table(envelope)))
    print('envelope sweep: ' + truth_summary(envelope)[0])
    print('design study: ' + truth_summary(results['adaptive_design'])[0])
    print('both: ' + '\n'.join(truth_summary(envelope + results['adaptive_design'])))
    return 0


if __name__ == '__main__':
    sys.exit(main())
