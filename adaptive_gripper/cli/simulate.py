"""``adaptive-gripper simulate``: one grasp in the physics simulation, without ROS."""

import argparse
import math
from pathlib import Path
import sys

from adaptive_gripper.cli.common import check_output_file, CliError, print_json
from adaptive_gripper.control.grasp import GraspConfig, SCHEMES
from adaptive_gripper.hardware.interface import SIM_FAULTS
from adaptive_gripper.parts import make_part, PRESETS

HELP = 'one grasp in the physics simulation, without ROS'

DESIGNS = ('adaptive', 'rigid')

# A run taking longer than this (wall time, s) reports its progress on stderr, once a second.
PROGRESS_AFTER = 2.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``simulate``."""
    parser.add_argument('--part', required=True, choices=sorted(PRESETS),
                        help='part preset (T1, T2, C, P); --radius/--length make it custom')
    parser.add_argument('--scheme', default='basic', choices=sorted(SCHEMES),
                        help='joint B free (basic) or locked (joint_b_fixed); Table I')
    parser.add_argument('--design', default=None, choices=DESIGNS,
                        help='the adaptive jaw of Section 3.2 (default) or the rigid jaw of '
                             'Section 3.1; with --config, the design that file names')
    parser.add_argument('--offset', type=float, default=0.03,
                        help='a: initial gap between the part and the stop S, m (default 0.03)')
    parser.add_argument('--radius', type=float, default=0.0,
                        help='cylinder radius, m (with --part C: a custom cylinder)')
    parser.add_argument('--length', type=float, default=0.0, help='part length l, m')
    parser.add_argument('--yaw', type=float, default=0.0, help='psi: initial turn about Z, rad')
    parser.add_argument('--max-current', type=float, default=0.0,
                        help='driver current limit, A (0: the default)')
    parser.add_argument('--timeout', type=float, default=0.0, help='time limit, s (0: default)')
    parser.add_argument('--config', default=None, help='simulation YAML (config/sim_*.yaml)')
    parser.add_argument('--design-file', default=None, metavar='FILE',
                        help='the mechanism and drive to simulate (config/design/*.yaml, or a '
                             "best_design.yaml of optimize) instead of the engine file's; the "
                             "drive closes at the design's supply voltage")
    parser.add_argument('--render', metavar='DIR', default=None,
                        help='write PNG frames: first contact, mid-location, on the stop')
    parser.add_argument('--plot', metavar='FILE.png', default=None,
                        help='write the grasp timeline (stages, rank, current, position, gap)')
    parser.add_argument('--estimator', default='contacts', choices=('contacts', 'model'),
                        help='the locating source the grasp decides on: the sensed contacts '
                             '(default) or the model of the motor alone (no contacts used)')
    parser.add_argument('--compare', action='store_true',
                        help='run the other source beside it and report both (the grasp still '
                             'decides on --estimator)')
    parser.add_argument('--fault', default='', choices=('',) + SIM_FAULTS, metavar='KIND',
                        help='inject a simulated fault into the grasp, as the sim/inject_fault '
                             f'service does: {", ".join(SIM_FAULTS)} (part_jam: the part is '
                             'wedged where it lies and the drive reports nothing)')
    parser.add_argument('--fault-after', type=float, default=0.0, metavar='S',
                        help='... this long into the grasp, s of simulated time (default 0: '
                             'from its first control period)')
    parser.add_argument('--json', action='store_true', help='print the result as JSON')


def _finite(name: str, value: float) -> float:
    if not math.isfinite(value):
        raise CliError(f'--{name} must be a finite number, got {value}')
    return value


def _design(args: argparse.Namespace) -> 'tuple[str, dict | None]':
    """Return the design to simulate and the configuration read from --config (or None)."""
    if args.config is None:
        return args.design or DESIGNS[0], None
    # Imported here: the command line's other commands need no simulation model.
    from adaptive_gripper.hardware.design import load_config
    config = load_config(args.config, args.design or DESIGNS[0])
    named = config['design']
    if named not in DESIGNS:
        raise CliError(f'{args.config}: design {named!r} is not one of {", ".join(DESIGNS)}')
    if args.design is not None and args.design != named:
        raise CliError(f'--design {args.design} contradicts {args.config}, which describes the '
                       f'{named} design')
    return named, config


def _design_file(args: argparse.Namespace) -> tuple:
    """Return (design, configuration, grasp configuration) of --design-file."""
    from dataclasses import replace

    from adaptive_gripper.experiments.optimize_spec import assembly
    from adaptive_gripper.hardware.design import load_config
    # A design file of the other design is refused by its loader (--design names it).
    config = load_config(args.config, args.design or DESIGNS[0], args.design_file)
    if config['design'] == 'adaptive':
        problem = assembly(config, [args.scheme])
        if problem is not None:
            raise CliError(f'{args.design_file}: the linkage does not assemble: {problem}')
    # The drive closes at the design's supply voltage (as the optimiser measured it).
    return (config['design'], config,
            replace(GraspConfig(), close_voltage=float(config['drive']['supply_voltage'])))


def run(args: argparse.Namespace) -> int:
    """Run one grasp; print the result; exit 0 when located, 1 when the grasp failed."""
    for name in ('offset', 'radius', 'length', 'yaw', 'max_current', 'timeout', 'fault_after'):
        _finite(name.replace('_', '-'), getattr(args, name))
    if not 0.0 <= args.fault_after <= 3600.0:
        raise CliError(f'--fault-after must be within [0, 3600] s, got {args.fault_after}')
    if args.fault_after and not args.fault:
        raise CliError('--fault-after needs --fault KIND')
    if args.max_current < 0 or args.timeout < 0:
        raise CliError('--max-current and --timeout must not be negative')
    if args.render == '':
        raise CliError('--render needs a folder name, got an empty one')
    check_output_file(args.plot, '--plot', '.png')
    design, config = _design(args)
    grasp_config = GraspConfig()
    if args.design_file is not None:
        design, config, grasp_config = _design_file(args)
    if args.scheme == 'joint_b_fixed' and design == 'rigid':
        raise CliError('--scheme joint_b_fixed needs joint B: the rigid design has none')
    if (args.estimator == 'model' or args.compare) and design == 'rigid':
        raise CliError('--estimator model and --compare need the adaptive design: the model '
                       'follows the linkage of joint B')
    part = make_part(args.part, radius=args.radius, length=args.length)
    render_dir = Path(args.render) if args.render is not None else None
    if render_dir is not None:
        render_dir.mkdir(parents=True, exist_ok=True)
    # Imported here: the command line's other commands need no physics engine.
    from adaptive_gripper.sim.backend import create_simulation
    from adaptive_gripper.experiments.run import run_grasp
    gripper = create_simulation(design, config)
    try:
        on_frame = _frame_writer(render_dir) if render_dir is not None else None
        progress = _Progress()
        try:
            outcome = run_grasp(gripper, part, args.scheme, args.offset, args.yaw,
                                args.max_current, args.timeout, grasp_config,
                                on_frame=on_frame, on_progress=progress,
                                source=args.estimator, compare=args.compare, fault=args.fault,
                                fault_after=args.fault_after)
        except ValueError as error:
            raise CliError(str(error)) from None
    finally:
        gripper.close()
    if args.plot is not None:
        from adaptive_gripper.plots.timeline import plot_timeline
        said = (outcome.message if outcome.success
                else f'failed ({outcome.error}): {outcome.message}')
        plot_timeline(progress.samples, args.plot, f'{design} gripper, {args.part} '
                      f'({args.scheme}), a = {args.offset * 1e3:g} mm: {said}',
                      failed=not outcome.success)
    result = outcome.as_dict()
    result.update(part=args.part, scheme=args.scheme, design=design, offset=args.offset)
    if args.json:
        print_json(result)
    else:
        located = (f'located in {outcome.location_time:.3f} s' if outcome.success
                   else f'failed ({outcome.error}): {outcome.message}')
        print(f'{design} gripper, part {args.part}, scheme {args.scheme}, a = '
              f'{args.offset:g} m: {located}; simulated {outcome.sim_time:.3f} s in '
              f'{outcome.wall_time:.3f} s')
        for stamp, name in outcome.stages:
            print(f'  {stamp:8.3f} s  {name}')
        if outcome.compare is not None:
            _print_comparison(outcome.compare, args.estimator)
    return 0 if outcome.success else 1


def _print_comparison(other: dict, selected: str) -> None:
    """Print the other source's stages beside the selected one's."""
    located, cost = other['location_time'], other['cost_per_tick']
    where = (f'located {located:.3f} s after its first contact' if located is not None
             else 'not located')
    share = 100 * other['stage_agreement']
    print(f"beside it, source {other['source']}: {where}; same stage as {selected} on "
          f"{share:.1f} % of {other['ticks']} samples; {cost['selected'] * 1e6:.0f} us per "
          f"sample for {selected}, {cost['other'] * 1e6:.0f} us for {other['source']}")
    for stamp, name in other['stages']:
        print(f'  {stamp:8.3f} s  {name}')


def _frame_writer(folder: Path):
    """Return an on_frame callback writing each frame as a PNG labelled with time and stage."""
    from adaptive_gripper.plots import figures
    start: list = []

    def write(name: str, gripper, snapshot) -> None:
        image = gripper.render()
        start.append(start[0] if start else snapshot.stamp)
        figure = figures.figure(figsize=(image.shape[1] / 100, image.shape[0] / 100 + 0.35),
                                dpi=100)
        axes = figure.add_axes((0, 0, 1, image.shape[0] / (image.shape[0] + 35)))
        axes.imshow(image)
        axes.axis('off')
        figure.text(0.01, 0.99, f'{name.replace("_", " ")}: {snapshot.stamp - start[0]:.3f} s '
                    f'after the first contact, {snapshot.stage_name}, rank {snapshot.rank}',
                    va='top', fontsize=10)
        figure.savefig(folder / f'{name}.png')
    return write


class _Progress:
    """
    Writes one progress line on stderr per second of wall time once a run is long.

    It also keeps every sample for ``--plot``.
    """

    def __init__(self) -> None:
        self.next = PROGRESS_AFTER
        self.samples: list = []
        self._start: 'float | None' = None

    def __call__(self, wall: float, state, snapshot) -> None:
        from adaptive_gripper.plots.timeline import TimelineSample
        if self._start is None:
            self._start = state.stamp
        self.samples.append(TimelineSample(
            time=state.stamp - self._start, stage=snapshot.stage, rank=snapshot.rank,
            current=state.motor.current, position=state.motor.position,
            distance=snapshot.distance_to_stop))
        if wall >= self.next:
            self.next = wall + 1.0
            sys.stderr.write(f'simulate: {state.stamp:.2f} s simulated in {wall:.1f} s, '
                             f'{snapshot.stage_name}, gap {snapshot.distance_to_stop * 1e3:.1f}'
                             ' mm\n')
            sys.stderr.flush()
