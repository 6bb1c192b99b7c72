"""``adaptive-gripper supports FILE``: rank, free motions and reactions of a support set."""

import argparse

from adaptive_gripper.cli.common import CliError, print_json
from adaptive_gripper.theory.support_set import load_support_set
from adaptive_gripper.theory.supports import analyze_supports, DEFAULT_RTOL, SupportAnalysis
import numpy as np

HELP = 'rank, free motions and reactions of a support set (Section 2.2)'

_AXES = ('vx', 'vy', 'vz', 'wx', 'wy', 'wz')


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add FILE, --json and --rtol."""
    parser.add_argument('file', metavar='FILE',
                        help='YAML or JSON: supports: [{point: [x,y,z], direction: [x,y,z]}, ...] '
                             'and optionally wrench: [Fx,Fy,Fz,Mx,My,Mz] (SI units)')
    parser.add_argument('--json', action='store_true', help='print JSON (the contract keys)')
    parser.add_argument('--rtol', type=float, default=DEFAULT_RTOL,
                        help='rank tolerance relative to the largest singular value '
                             f'(default {DEFAULT_RTOL:g})')


def to_json(analysis: SupportAnalysis) -> dict:
    """Return the contract's JSON object for an analysis (plus residual, singular values)."""
    data = {
        'rank': analysis.rank,
        'dof': analysis.dof,
        'determinant': analysis.determinant,
        'condition_number': analysis.condition_number,
        'free_motions': analysis.free_motions.tolist(),
        'singular_values': analysis.singular_values.tolist(),
        'support_count': int(analysis.matrix.shape[0]),
        'rtol': analysis.rtol,
    }
    if analysis.reactions is not None:
        data.update(reactions=analysis.reactions.tolist(),
                    reactions_positive=analysis.reactions_positive,
                    equilibrium=analysis.equilibrium, residual=analysis.residual)
    return data


def _motion_text(motion: np.ndarray) -> str:
    terms = [f'{value:+.4f} {axis}' for value, axis in zip(motion, _AXES) if abs(value) > 1e-9]
    return ' '.join(terms)


def report(analysis: SupportAnalysis, names: tuple) -> str:
    """Return a short readable report of an analysis."""
    count = analysis.matrix.shape[0]
    state = 'located' if analysis.located else f'{analysis.dof} free motion(s)'
    lines = [f'{count} supports: rank {analysis.rank}, dof {analysis.dof} ({state})',
             f'determinant {analysis.determinant:.6g}'
             + ('' if count == 6 else ' (defined for six supports only)'),
             f'condition number {analysis.condition_number:.6g}']
    lines += [f'free motion: {_motion_text(motion)}' for motion in analysis.free_motions]
    if analysis.reactions is not None:
        lines.append(f'equilibrium: {"yes" if analysis.equilibrium else "no"} '
                     f'(residual {analysis.residual:.3g})')
        for index, value in enumerate(analysis.reactions):
            label = names[index] or f'support {index + 1}'
            lines.append(f'  reaction {label}: {value:.6g} N')
        lines.append(f'all reactions positive: {"yes" if analysis.reactions_positive else "no"}')
    return '\n'.join(lines)


def run(args: argparse.Namespace) -> int:
    """Analyse the support set in FILE and print the result."""
    support_set = load_support_set(args.file)
    if not 0.0 < args.rtol < 1.0:
        raise CliError(f'--rtol must lie in (0, 1), got {args.rtol}')
    try:
        analysis = analyze_supports(support_set.points, support_set.directions,
                                    support_set.wrench, rtol=args.rtol)
    except ValueError as exc:
        raise CliError(f'{args.file}: supports: {exc}') from None
    if args.json:
        print_json(to_json(analysis))
    else:
        print(report(analysis, support_set.names))
    return 0
