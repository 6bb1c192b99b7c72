"""
Fuzz the driver: thousands of random goals, locate calls, spawns and parameter sets, one bring-up.

Run: ``.venv/bin/python bench/fuzz_driver.py [COUNT] [SEED]`` (default 1000 requests, seed 1).
Prints what was sent and answered by kind, the valid grasps that succeeded, whether the
bring-up survived, and whether its log holds a traceback.
"""

import importlib
from pathlib import Path
import sys
import time

from adaptive_gripper.cli.bringup_process import BringupProcess, private_domain_id
from adaptive_gripper.ros.client import client_session

# The fuzz is a test harness (its checks are asserts): it lives with the tests.
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'test'))
fuzz = importlib.import_module('driver_fuzz').fuzz


def main() -> int:
    """Run the fuzz; exit 1 if a request went unanswered or the bring-up died."""
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 1
    domain = private_domain_id()
    bringup = BringupProcess(real_time_factor=0.0, domain_id=domain, discovery_wait=0.0).start()
    start = time.perf_counter()
    try:
        with client_session('fuzz_bench', domain_id=domain) as client:
            if not client.wait_for_driver(60.0):
                print('the bring-up did not come up', file=sys.stderr)
                return 1

            def progress(index: int, report) -> None:
                if (index + 1) % 100 == 0:
                    print(f'  {index + 1}/{count} requests, {time.perf_counter() - start:.0f} s',
                          file=sys.stderr)
            report = fuzz(client, count, seed, progress=progress)
        alive = bringup.alive()
    finally:
        code = bringup.stop()
    log = bringup.log()
    print(f'{count} requests (seed {seed}) in {time.perf_counter() - start:.1f} s')
    for kind, sent in sorted(report.sent.items()):
        print(f'  {kind:12} sent {sent:5}, answered {report.answered.get(kind, 0):5}')
    print(f'  valid grasps located: {report.succeeded} of {report.sent.get("valid grasp", 0)}')
    print(f'  unanswered: {len(report.unanswered)} {report.unanswered[:3]}')
    print(f'  bring-up alive at the end: {alive}, exit status {code}, '
          f'traceback in its log: {"Traceback" in log}')
    return 0 if alive and not report.unanswered and 'Traceback' not in log else 1


if __name__ == '__main__':
    sys.exit(main())
