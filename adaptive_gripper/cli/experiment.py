"""
``adaptive-gripper experiment``: the paper's Table I in simulation, through the ROS interface.

Every preset under both schemes is grasped through the ``grasp`` action of a running driver:
jaws opened (``release``), the part placed at the same offset (``sim/spawn_part``), the grasp
sent and its location time recorded. Without ``--attach`` the command first starts its own
``bringup`` (simulation as fast as possible) and stops it afterwards: on the user's ROS_DOMAIN_ID
when it is set (refused if a driver already answers there), else on a private one.
"""

import argparse
from dataclasses import dataclass
import math
import os
from pathlib import Path
import sys
import time
from typing import Any, Callable

from adaptive_gripper import paper
from adaptive_gripper.cli.bringup_process import BringupProcess, private_domain_id
from adaptive_gripper.cli.common import CliError, print_json
from adaptive_gripper.control.grasp import SCHEMES
from adaptive_gripper.ros.client import (client_session, DriverGone, ERROR_NAMES, GripperClient,
                                         make_goal, preset_part)
from adaptive_gripper.ros.presence import DISCOVERY_WAIT, running_driver

HELP = "the paper's Table I in simulation through ROS"

PARTS = ('T1', 'T2', 'C', 'P')
# Table I of the paper: location time in s on the plastic prototype.
PAPER_TABLE = paper.TABLE_I
PAPER_MEAN_REDUCTION = paper.MEAN_REDUCTION

# Largest ROS_DOMAIN_ID that Fast DDS maps to valid UDP ports on Linux.
MAX_DOMAIN_ID = 232

# Wall time in s the private bring-up may take to answer.
BRINGUP_WAIT = 30.0


@dataclass
class Row:
    """One grasp of the experiment (times in s of simulation time)."""

    part: str
    scheme: str
    success: bool
    location_time: float
    total_time: float
    error: str


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``experiment``."""
    parser.add_argument('--json', action='store_true', help='print the result as JSON')
    parser.add_argument('--record', metavar='DIR', default=None,
                        help='record each grasp into DIR/<part>_<scheme>.mcap (Foxglove)')
    add_experiment_arguments(parser)


def add_experiment_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options shared with ``demo``."""
    parser.add_argument('--offset', type=float, default=0.03, metavar='A',
                        help='initial distance of each part from the stop S, m (default 0.03)')
    parser.add_argument('--timeout', type=float, default=10.0, metavar='S',
                        help='per-grasp timeout, s of simulation time (default 10; 0: the '
                             'driver default)')
    parser.add_argument('--attach', action='store_true',
                        help='use the driver already running (same ROS_DOMAIN_ID) instead of '
                             'starting a private bring-up')
    parser.add_argument('--namespace', default='/gripper', help='the driver namespace')
    parser.add_argument('--discovery-wait', type=float, default=DISCOVERY_WAIT, metavar='S',
                        help='with ROS_DOMAIN_ID set, how long to look over DDS for a driver '
                             'already running there before starting the bring-up, s (default '
                             f'{DISCOVERY_WAIT:g}; 0: only the drivers of this host, found at '
                             'once)')


def mean(values: 'list[float]') -> float:
    """Return the mean of ``values`` (nan for none)."""
    return sum(values) / len(values) if values else math.nan


def summary(rows: 'list[Row]') -> dict:
    """
    Return the contract's JSON: rows, mean_reduction, plus means and the paper's table.

    The mean reduction is ``1 - mean(joint_b_fixed) / mean(basic)`` over the parts located under
    both schemes, as the paper's 34 % is ``1 - 7.75 / 11.75``.
    """
    times = {(row.part, row.scheme): row.location_time for row in rows if row.success}
    both = [part for part in PARTS if (part, 'basic') in times
            and (part, 'joint_b_fixed') in times]
    basic = mean([times[(part, 'basic')] for part in both])
    fixed = mean([times[(part, 'joint_b_fixed')] for part in both])
    return {
        'rows': [{'part': row.part, 'scheme': row.scheme, 'success': row.success,
                  'location_time': row.location_time if row.success else None,
                  'total_time': row.total_time, 'error': row.error} for row in rows],
        'mean_reduction': 1.0 - fixed / basic if both else None,
        'mean_location_time': {'basic': basic if both else None,
                               'joint_b_fixed': fixed if both else None},
        'parts_compared': both,
        'paper': {'rows': PAPER_TABLE, 'mean_reduction': PAPER_MEAN_REDUCTION},
    }


def run_rows(client: GripperClient, offset: float, timeout: float,
             progress: Callable[[str], None], record: 'Path | None' = None) -> 'list[Row]':
    """
    Grasp every preset under both schemes through the action; return the rows in order.

    :param record: a folder: each grasp is recorded into ``<part>_<scheme>.mcap`` there
    """
    rows = []
    total = len(PARTS) * len(SCHEMES)
    router = None
    if record is not None:
        from adaptive_gripper.ros import recording
        # log times on the driver's time base; robot_description (latched) in every file
        recording.follow_driver_clock(client)
        router = recording.Latched(recording.latched_topics(client.namespace))
        recording.subscribe_all(client.node, router.write, client.namespace)
        # the recorder's subscriptions match before the first grasp
        client.spin_until(lambda: False, 1.0)
    for part_name in PARTS:
        for scheme in SCHEMES:
            progress(f'[{len(rows) + 1}/{total}] {part_name} {scheme}: ')
            released = client.trigger('release', timeout=30.0)
            if not released.success:
                raise CliError(f'cannot open the jaws before {part_name}: {released.message}')
            part = preset_part(part_name)
            spawned = client.spawn(part, offset)
            if not spawned.success:
                raise CliError(f'cannot place {part_name}: {spawned.message}')
            stream = recorder = None
            if router is not None:
                stream = open(record / f'{part_name}_{scheme}.mcap', 'wb')
                recorder = recording.McapRecorder(stream, client.namespace,
                                                  recording.graph_offers(client.node))
                router.start(recorder, client.node.get_clock().now().nanoseconds)
            try:
                result = client.grasp(make_goal(part, scheme, timeout=timeout), timeout=600.0)
            finally:
                if recorder is not None:
                    _settle(client, recorder)
                    router.stop()
                    recorder.finish()
                    stream.close()
            error = '' if result.success else (
                f'{ERROR_NAMES.get(result.error_code, result.error_code)}: {result.message}')
            rows.append(Row(part_name, scheme, bool(result.success), result.location_time,
                            result.total_time, error))
            progress(f'location time {result.location_time:.2f} s\n' if result.success
                     else f'failed ({error})\n')
    client.trigger('release', timeout=30.0)
    return rows


def _settle(client: GripperClient, recorder: Any, limit: float = 2.0) -> None:
    """
    Wait (at most ``limit`` s) until two more locating states have come after the result.

    The driver goes on publishing while it holds the part, and one publisher's samples arrive
    in order: then the recording has every locating state of the grasp.
    """
    from adaptive_gripper.ros.recording import full_topic
    topic = full_topic(client.namespace, 'locating_state')
    seen = recorder.counts.get(topic, 0)
    client.spin_until(lambda: recorder.counts.get(topic, 0) >= seen + 2, limit)


def user_domain_id(environ: 'dict[str, str] | None' = None) -> 'int | None':
    """
    Return the ROS_DOMAIN_ID the user set, or None when it is unset or empty.

    :raises CliError: the variable is not an integer in [0, MAX_DOMAIN_ID]
    """
    text = (os.environ if environ is None else environ).get('ROS_DOMAIN_ID', '').strip()
    if not text:
        return None
    if not text.isdigit() or int(text) > MAX_DOMAIN_ID:
        raise CliError(f'ROS_DOMAIN_ID must be an integer in [0, {MAX_DOMAIN_ID}], got {text!r}')
    return int(text)


def run_experiment(args: argparse.Namespace, progress: Callable[[str], None]) -> 'list[Row]':
    """Run the experiment against an attached bring-up or one of its own."""
    if not (math.isfinite(args.offset) and 0.0 <= args.offset <= 1.0):
        raise CliError(f'--offset must be within [0, 1] m, got {args.offset}')
    if not (math.isfinite(args.timeout) and args.timeout >= 0.0):
        raise CliError(f'--timeout must be finite and >= 0 s, got {args.timeout}')
    wait = args.discovery_wait
    if not (math.isfinite(wait) and 0.0 <= wait <= 60.0):
        raise CliError(f'--discovery-wait must be within [0, 60] s, got {wait}')
    record = getattr(args, 'record', None)
    if record is not None and not (record and Path(record).is_dir()):
        raise CliError(f'--record {record!r}: no such folder')
    user_domain = user_domain_id()
    domain = bringup = None
    if not args.attach:
        domain = user_domain if user_domain is not None else private_domain_id()
    with client_session('adaptive_gripper_experiment', args.namespace,
                        domain_id=domain) as client:
        try:
            if not args.attach:
                if user_domain is not None:
                    # As long as a bring-up looks before it starts its own driver.
                    running = running_driver(client.node.context, client.namespace, wait)
                    if running is not None:
                        raise CliError(f'{running}; or pass --attach to use it')
                progress(f'starting the simulated bring-up (ROS_DOMAIN_ID {domain}, as fast as '
                         'possible)\n')
                # It has just looked (or the domain is its own): its bring-up need not look again
                # over DDS; this host's lock still keeps a second driver out.
                bringup = BringupProcess(real_time_factor=0.0, domain_id=domain,
                                         discovery_wait=0.0).start()
            _wait_for_driver(client, bringup)
            return run_rows(client, args.offset, args.timeout, progress,
                            Path(record) if record else None)
        finally:
            if bringup is not None:
                bringup.stop()


def _wait_for_driver(client: GripperClient, bringup: 'BringupProcess | None') -> None:
    """
    Wait until the driver answers; with a bring-up of its own, only while that one runs.

    :raises CliError: no answer within BRINGUP_WAIT s, or the bring-up ended (it refuses to
        start beside a driver that already runs on its domain), with its last line
    """
    deadline = time.monotonic() + BRINGUP_WAIT
    while time.monotonic() < deadline:
        if bringup is not None and not bringup.alive():
            break
        # Until its own driver is up, another driver that answers is not the one to use.
        if bringup is not None and not bringup.ready():
            client.spin_until(lambda: False, 0.1)
            continue
        if client.wait_for_driver(min(1.0, deadline - time.monotonic())):
            if bringup is None or bringup.alive():
                return
            break
    detail = bringup.log().strip().splitlines()[-1:] if bringup else []
    what = ('the private bring-up ended' if bringup is not None and not bringup.alive()
            else f'no gripper_driver answered within {BRINGUP_WAIT:g} s')
    raise CliError(what + (f': {detail[0]}' if detail else ''))


def table_lines(data: dict) -> 'list[str]':
    """Return the table of simulated location times beside the paper's Table I."""
    times = {(row['part'], row['scheme']): row['location_time'] for row in data['rows']}
    header = f'{"location time (s)":<28}' + ''.join(f'{part:>8}' for part in PARTS) + \
        f'{"mean":>8}'
    lines = [header]
    labels = {'basic': 'basic scheme', 'joint_b_fixed': 'joint B fixed'}
    for scheme in SCHEMES:
        simulated = [times.get((part, scheme)) for part in PARTS]
        paper = [PAPER_TABLE[scheme][part] for part in PARTS]
        mean_sim = data['mean_location_time'][scheme]
        lines.append(f'{labels[scheme] + ", simulated":<28}' + ''.join(
            f'{value:8.2f}' if value is not None else f'{"failed":>8}' for value in simulated)
            + (f'{mean_sim:8.2f}' if mean_sim is not None else f'{"-":>8}'))
        lines.append(f'{labels[scheme] + ", paper":<28}' + ''.join(
            f'{value:8.2f}' for value in paper) + f'{mean(paper):8.2f}')
    reduction = data['mean_reduction']
    lines.append('mean reduction with joint B fixed: simulated '
                 + (f'{reduction * 100:.0f} %' if reduction is not None else 'n/a')
                 + f', paper {PAPER_MEAN_REDUCTION * 100:.0f} %')
    return lines


def run(args: argparse.Namespace) -> int:
    """Run the experiment; print JSON (--json) or the table."""
    def progress(text: str) -> None:
        sys.stderr.write(text)
        sys.stderr.flush()

    try:
        rows = run_experiment(args, progress)
    except (DriverGone, TimeoutError) as error:
        sys.stderr.write(f'\nadaptive-gripper experiment: failed: {error}\n')
        return 1
    data = summary(rows)
    if args.json:
        print_json(data)
    else:
        print('\n'.join(table_lines(data)))
    return 0 if all(row.success for row in rows) else 1
