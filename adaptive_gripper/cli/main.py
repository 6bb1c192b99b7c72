"""
Entry point of ``adaptive-gripper``: registers every subcommand of the contract.

Each subcommand lives in its own module ``adaptive_gripper.cli.<name>`` that defines
``HELP`` (one line), ``add_arguments(parser)`` and ``run(args) -> int``. A subcommand whose
module has not landed yet is still registered; running it says so and exits with status 2.
"""

import importlib
import importlib.util
import sys

from adaptive_gripper.cli.common import CliError, OneLineParser

# name -> (module, help shown before the module exists, issue that brings it)
SUBCOMMANDS = {
    'analyze': ('analyze', 'rigid-jaw analysis of Section 3.1 (adaptivity area)', 3),
    'supports': ('supports', 'rank, free motions and reactions of a support set', 3),
    'simulate': ('simulate', 'one grasp in the physics simulation, without ROS', 4),
    'bringup': ('bringup', 'both ROS nodes in one process on the simulation backend', 5),
    'grasp': ('grasp', 'grasp a part through the ROS action, with live progress', 5),
    'monitor': ('monitor', 'print each locating stage change published on ROS', 5),
    'experiment': ('experiment', "the paper's Table I in simulation through ROS", 5),
    'record': ('record', 'record every topic of a running gripper into an MCAP file', 13),
    'sweep': ('sweep', 'a design sweep of simulated grasps into a CSV (local or Dask)', 14),
    'demo': ('demo', 'the main job: show what the package does', 2),
    'emulate': ('emulate', 'emulate a RoboClaw motor controller on a pty (hardware in the loop)',
                10),
}


def _module_name(name: str) -> str:
    return f'adaptive_gripper.cli.{SUBCOMMANDS[name][0]}'


def _landed(name: str) -> bool:
    return importlib.util.find_spec(_module_name(name)) is not None


def build_parser(command: 'str | None' = None) -> OneLineParser:
    """
    Build the top-level parser with one sub-parser per subcommand.

    Only the module of ``command`` (the subcommand about to run) is imported, so that a command
    does not pay for, or print the banners of, the others' imports (rclpy, pybullet). The others
    are listed with their one-line help.
    """
    parser = OneLineParser(
        prog='adaptive-gripper',
        description='Adaptive gripper that locates parts in hand: theory, simulation, ROS 2.')
    subparsers = parser.add_subparsers(dest='command', metavar='COMMAND',
                                       parser_class=OneLineParser)
    subparsers.required = True
    for name, (_, help_text, issue) in SUBCOMMANDS.items():
        if not _landed(name):
            note = f'{help_text} (not available yet: issue {issue})'
            sub = subparsers.add_parser(name, help=note, description=note)
            sub.set_defaults(run=None, issue=issue)
        elif name == command:
            module = importlib.import_module(_module_name(name))
            sub = subparsers.add_parser(name, help=module.HELP, description=module.HELP)
            module.add_arguments(sub)
            sub.set_defaults(run=module.run)
        else:
            subparsers.add_parser(name, help=help_text, add_help=False)
    return parser


def main(argv: 'list[str] | None' = None) -> int:
    """Run the command line; return the exit status (0 success, 2 bad input)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    command = next((arg for arg in argv if not arg.startswith('-')), None)
    parser = build_parser(command if command in SUBCOMMANDS else None)
    args = parser.parse_args(argv)
    if args.run is None:
        sys.stderr.write(f'adaptive-gripper {args.command}: not available yet '
                         f'(issue {args.issue} has not landed)\n')
        return 2
    try:
        return int(args.run(args) or 0)
    except (CliError, ValueError, OSError) as exc:
        message = ' '.join(str(exc).split()) or type(exc).__name__
        sys.stderr.write(f'adaptive-gripper {args.command}: error: {message}\n')
        return 2
    except KeyboardInterrupt:
        sys.stderr.write(f'adaptive-gripper {args.command}: interrupted\n')
        return 130


if __name__ == '__main__':
    sys.exit(main())
