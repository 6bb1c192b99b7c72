"""``adaptive-gripper record FILE.mcap``: every topic of a running gripper into an MCAP file."""

import argparse
import math
from pathlib import Path
import time

from adaptive_gripper.cli.common import CliError
from adaptive_gripper.ros.client import client_session
from adaptive_gripper.ros.recording import McapRecorder, subscribe_all, TOPICS

HELP = 'record every topic of a running gripper into an MCAP file (opens in Foxglove)'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``record``."""
    parser.add_argument('file', metavar='FILE.mcap', help='the MCAP file to write')
    parser.add_argument('--duration', type=float, default=math.inf, metavar='S',
                        help='stop after S s of wall time (default: until Ctrl-C)')
    parser.add_argument('--namespace', default='/gripper', help='the driver namespace')


def run(args: argparse.Namespace) -> int:
    """Record until the duration is over or Ctrl-C; print what was written."""
    if not args.duration > 0.0:
        raise CliError(f'--duration must be > 0 s, got {args.duration}')
    path = Path(args.file)
    if path.suffix != '.mcap':
        raise CliError(f'{args.file}: the file name must end in .mcap')
    if not path.parent.is_dir():
        raise CliError(f'{args.file}: no folder {path.parent}')
    with open(path, 'wb') as stream, \
            client_session('adaptive_gripper_record', args.namespace) as client:
        recorder = McapRecorder(stream, args.namespace)
        subscribe_all(client.node, recorder.write, args.namespace)
        print(f'recording {len(TOPICS)} topics of {args.namespace} into {path} '
              '(Ctrl-C to stop)', flush=True)
        deadline = time.monotonic() + args.duration
        try:
            client.spin_until(lambda: False, max(0.0, deadline - time.monotonic()))
        except KeyboardInterrupt:
            pass
        recorder.finish()
    written = ', '.join(f'{topic} {count}' for topic, count in recorder.counts.items() if count)
    print(f'wrote {sum(recorder.counts.values())} messages to {path}: {written or "none"}')
    return 0
