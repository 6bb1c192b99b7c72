"""``adaptive-gripper optimize``: the design chosen by an optimiser over simulated grasps."""

import argparse
import os
from pathlib import Path
import sys

from adaptive_gripper.cli.common import CliError
from adaptive_gripper.files import share_path

HELP = ('choose the adaptive design (link lengths, springs, stop, drive) with an optimiser '
        '(Optuna) over simulated grasps, on local processes or a Dask cluster')

EPILOG = """\
The specification (config/optimize/*.yaml, docs/sim/optimize.md) names the variables and their
bounds, the part family, the schemes, the tuning and the held-out placements and the
objectives. Trials run in generations of `batch` designs sampled from the seed, so the same seed
gives the same trials on one worker or many. DIR gets grasps.csv (every grasp, as it arrives),
trials.csv, best_design.yaml (simulate --design-file loads it), history.png, pareto.png and
report.md (the best design against the shipped one on held-out placements, Table I, the
envelope). Run the same command again to resume a run that stopped: only the grasps the record
lacks are run. Ctrl-C or SIGTERM stops cleanly (exit 130 or 143). Exit 0 with a feasible best
design, 1 without one or when a worker died, 2 on bad input."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``optimize``."""
    parser.epilog = EPILOG
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.add_argument('spec', metavar='SPEC.yaml',
                        help='optimisation specification: a file, or the name of a shipped one '
                             '(small, full: config/optimize/ of the installed package)')
    parser.add_argument('--out', required=True, metavar='DIR',
                        help="the run's folder (created; an existing run of the same "
                             'specification is resumed)')
    parser.add_argument('--trials', type=int, default=None,
                        help="number of trials (default: the specification's trials)")
    engine = parser.add_mutually_exclusive_group()
    engine.add_argument('--workers', type=int, default=0,
                        help='local processes (default: the CPU count; 1: in this process)')
    engine.add_argument('--scheduler', default=None, metavar='tcp://HOST:PORT',
                        help='run the grasps on this Dask cluster (the study lives there too)')
    parser.add_argument('--seed', type=int, default=None,
                        help="the sampler's seed (default: the specification's seed)")


def spec_file(given: str) -> Path:
    """Return the specification file: the path given, else a shipped spec of that name."""
    path = Path(given)
    if path.is_file() or os.sep in given:
        return path
    try:
        return share_path('config/optimize', given if given.endswith('.yaml') else
                          f'{given}.yaml')
    except FileNotFoundError:
        raise CliError(f'{given}: no such file, nor a shipped optimisation specification') \
            from None


def _say(line: str) -> None:
    sys.stderr.write(f'optimize: {line}\n')
    sys.stderr.flush()


def run(args: argparse.Namespace) -> int:
    """Run or resume the study; 0 when it found a feasible best design."""
    # Imported here: the other commands need neither the simulation nor Optuna.
    from adaptive_gripper.experiments import optimize, optimize_spec
    from adaptive_gripper.plots.optimize import write_outputs
    if args.workers < 0:
        raise CliError(f'--workers must be at least 1, got {args.workers}')
    if args.trials is not None and args.trials < 1:
        raise CliError(f'--trials must be at least 1, got {args.trials}')
    if args.seed is not None and args.seed < 0:
        raise CliError(f'--seed must not be negative, got {args.seed}')
    workers = args.workers or os.cpu_count() or 1
    try:
        source = spec_file(args.spec)
        raw = optimize_spec.read_raw(source)
        if args.seed is not None:
            raw['seed'] = args.seed
        spec = optimize_spec.load_spec(raw, origin=str(source))
    except optimize_spec.OptimizeError as exc:
        raise CliError(str(exc)) from None
    try:
        outcome = optimize.optimize(spec, args.out, trials=args.trials, workers=workers,
                                    scheduler=args.scheduler, progress=_say)
    except optimize_spec.OptimizeError as exc:
        raise CliError(str(exc)) from None
    except optimize.WorkerLost as exc:
        _say(f'{exc}: the finished grasps are in {args.out}/grasps.csv; run the same command '
             'again to resume')
        return 1
    except KeyboardInterrupt:
        # SIGINT or SIGTERM (adaptive_gripper.signals): the command line says which.
        _say(f'the finished grasps are in {args.out}/grasps.csv; run the same command again to '
             'resume')
        raise
    write_outputs(Path(args.out), spec, outcome)
    best = outcome.best
    print(f'{len(outcome.trials)} trials ({sum(t.feasible for t in outcome.trials)} feasible, '
          f'{outcome.trials_loaded} whole from the record) in {args.out} on {outcome.engine}; '
          f'{outcome.grasps_run} grasps run, {outcome.grasps_loaded} from the record')
    if best is None:
        print('no feasible design: every trial failed a constraint (see trials.csv)')
        return 1
    print(f'best: trial {best.number}: ' + ', '.join(
        f'{name} {value:.4g}' for name, value in zip(spec['objectives'], best.objectives)))
    final = outcome.final
    for name in ('best', 'shipped'):
        if final[name]['problem'] is not None:
            print(f'the {name} design cannot be compared: {final[name]["problem"]}')
    if all(final[name]['problem'] is None for name in ('best', 'shipped')):
        held = final['best']['held_out'], final['shipped']['held_out']
        print(f'held-out placements: mean location time {held[0].mean_time:.3f} s '
              f'({held[0].located}/{held[0].grasps} located) against {held[1].mean_time:.3f} s '
              f'({held[1].located}/{held[1].grasps}) for the shipped design')
        if 'robustness' in final['best']:
            beyond = final['best']['robustness'], final['shipped']['robustness']
            print(f'beyond the envelope (robustness): {beyond[0].located}/{beyond[0].grasps} '
                  f'located against {beyond[1].located}/{beyond[1].grasps} for the shipped '
                  'design')
    print(f'design file: {Path(args.out) / "best_design.yaml"}; report: '
          f'{Path(args.out) / "report.md"}')
    return 0
