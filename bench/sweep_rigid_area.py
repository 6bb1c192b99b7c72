"""
Sweep the simulated rigid jaw over a grid of (R, a) and compare with the analytic area (Fig. 6).

Every grid point is one simulated grasp of a cylinder (radius R, initial gap a to the stop S);
its outcome (located or a named failure) is compared with ``rigid_jaw.inside``. Prints the grid,
the agreement fraction, the disagreements with their distance to the polygon boundary and the
conditions they break, and the time per simulated point; writes the overlay PNG (and, with
``--json``, every point). Progress goes to stderr. Grid values on the command line are in mm.

Run: ``.venv/bin/python bench/sweep_rigid_area.py [--r 2 22 1] [--a 0 115 5] [--length 38]``.
"""

import argparse
import json
import math
from pathlib import Path
import sys
import time

from adaptive_gripper.sim.model import load_config
from adaptive_gripper.validation.rigid_area import (AGREEMENT_FILE, grid_axes, MM,
                                                    plot_agreement, plot_location_times,
                                                    PointResult, sweep, TIMES_FILE)

ROOT = Path(__file__).resolve().parents[1]


def _progress(start: float):
    def report(index: int, total: int, point: PointResult) -> None:
        outcome = 'located' if point.success else f'failed ({point.error})'
        mark = '' if point.agree else '  DISAGREES'
        sys.stderr.write(f'[{index}/{total}] R = {point.R * MM:5.1f} mm, a = {point.a * MM:6.1f}'
                         f' mm: predicted {"inside" if point.predicted else "outside"}, '
                         f'{outcome}, {point.wall_time:.2f} s{mark} '
                         f'({time.perf_counter() - start:.0f} s so far)\n')
        sys.stderr.flush()
    return report


def _seconds(value: 'float | None') -> str:
    return 'n/a' if value is None else f'{value:.2f} s'


def main() -> int:
    """Run the sweep and print its numbers."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--r', nargs=3, type=float, default=(2.0, 22.0, 1.0),
                        metavar=('FIRST', 'LAST', 'STEP'), help='radii R in mm')
    parser.add_argument('--a', nargs=3, type=float, default=(0.0, 115.0, 5.0),
                        metavar=('FIRST', 'LAST', 'STEP'), help='gaps a in mm')
    parser.add_argument('--length', type=float, default=38.0, help='part length l in mm')
    parser.add_argument('--yaw', type=float, default=0.0, help='initial yaw psi in degrees')
    parser.add_argument('--png', default=str(ROOT / 'docs' / 'sim' / AGREEMENT_FILE),
                        help='overlay figure to write')
    parser.add_argument('--times-png', default=str(ROOT / 'docs' / 'sim' / TIMES_FILE),
                        help='location time against contact angle figure to write')
    parser.add_argument('--json', default=None, help='also write every point to this file')
    parser.add_argument('--config', default=None,
                        help='simulation YAML (default: the packaged config/sim_rigid.yaml)')
    parser.add_argument('--solver-iterations', type=int, default=0,
                        help="override the configuration's physics solver iterations (0: keep)")
    args = parser.parse_args()
    try:
        radii, gaps = grid_axes([v / MM for v in args.r], [v / MM for v in args.a])
    except ValueError as exc:
        parser.error(str(exc))
    if not (math.isfinite(args.length) and math.isfinite(args.yaw)):
        parser.error('--length and --yaw must be finite')
    try:
        sim_config = load_config(args.config, 'rigid')
    except (OSError, ValueError) as exc:
        parser.error(f'--config: {exc}')
    if args.solver_iterations < 0:
        parser.error('--solver-iterations must be positive')
    if args.solver_iterations:
        sim_config['simulation']['solver_iterations'] = args.solver_iterations
    start = time.perf_counter()
    try:
        result = sweep(radii, gaps, args.length / MM, math.radians(args.yaw),
                       progress=_progress(start), sim_config=sim_config)
    except ValueError as exc:
        parser.error(str(exc))
    elapsed = time.perf_counter() - start
    summary = result.summary()
    png = plot_agreement(result, args.png)
    times_png = plot_location_times(result, args.times_png)
    print(f'simulation: {sim_config["_source"]}, solver iterations '
          f'{sim_config["simulation"]["solver_iterations"]}')
    print(f'grid: R {radii[0] * MM:g}..{radii[-1] * MM:g} mm ({len(radii)} values), '
          f'a {gaps[0] * MM:g}..{gaps[-1] * MM:g} mm ({len(gaps)} values), '
          f'l = {args.length:g} mm, psi = {args.yaw:g} deg: {summary["points"]} points')
    print(f'predicted inside {summary["predicted_inside"]}, located in simulation '
          f'{summary["simulated_success"]}')
    print(f'agreement: {summary["agreement"] * 100:.1f} % '
          f'({summary["points"] - summary["disagreements"]} of {summary["points"]})')
    print(f'disagreements: {summary["disagreements"]} ({summary["near_disagreements"]} within '
          f'{summary["near_steps"]:g} grid steps of the boundary, '
          f'{summary["far_disagreements"]} farther); largest distance '
          f'{summary["max_distance_mm"]:.1f} mm = {summary["max_grid_distance"]:.1f} steps')
    print(f'  predicted inside but failed: {summary["inside_but_failed"]} '
          f'{summary["failures_inside"]}')
    print(f'  predicted outside but located: {summary["outside_but_located"]}, conditions '
          f'broken {summary["conditions_broken"]}')
    critical = summary['simulated_alpha_min_deg']
    print(f'link 7 angle at first contact on the top edge: analytic alpha_min '
          f'{summary["alpha_min_deg"]:.2f} deg (arctan k_f f2), arctan f2 '
          f'{summary["alpha_friction_deg"]:.2f} deg, simulated '
          + (f'{critical:.2f} deg (median over radii)' if critical is not None else 'n/a'))
    if summary['locking_angle_deg'] is not None:
        print(f'self-locking angle 2 arctan(min(f2, mu7)) = {summary["locking_angle_deg"]:.1f}'
              f' deg (mu7 = {summary["face_friction"]:g}): {summary["located_below_locking"]}'
              ' points located from below it, median location time '
              f'{_seconds(summary["median_location_time_below_locking"])} (from above: '
              f'{_seconds(summary["median_location_time_above_locking"])})')
    for point in result.disagreements:
        outcome = 'located' if point.success else f'failed ({point.error})'
        angle = (f'{math.degrees(point.alpha_start):5.1f} deg'
                 if math.isfinite(point.alpha_start) else '  n/a   ')
        print(f'  R = {point.R * MM:5.1f} mm, a = {point.a * MM:6.1f} mm: {outcome:18s} '
              f'distance {point.distance * MM:+6.1f} mm = {point.grid_distance:+5.1f} steps, '
              f'alpha at contact {angle}, breaks {",".join(point.violated) or "-"}')
    print(f'time per point: {summary["wall_time_per_point"]:.3f} s wall, '
          f'{summary["cpu_time_per_point"]:.3f} s CPU, for {summary["sim_time_per_point"]:.3f} '
          f's simulated; whole sweep {elapsed:.1f} s')
    print(f'figures: {png}, {times_png}')
    if args.json:
        Path(args.json).write_text(json.dumps(
            {'summary': summary, 'points': [p.as_dict() for p in result.points]}, indent=1))
    return 0


if __name__ == '__main__':
    sys.exit(main())
