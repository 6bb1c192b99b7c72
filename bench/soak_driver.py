"""
Soak: hundreds of consecutive grasps through the action in one bring-up, and its memory.

Run: ``.venv/bin/python bench/soak_driver.py [COUNT]`` (default 500). Presets and schemes rotate;
each grasp is spawned, grasped and released. Prints how many were located, the bring-up's RSS
after a warm-up of 150 grasps (the action server keeps each result for 60 s: about 100 grasps
at this pace) and at the end, and its wall time per grasp.
"""

import sys
import time

from adaptive_gripper.cli.bringup_process import BringupProcess, private_domain_id
from adaptive_gripper.ros.client import client_session, make_goal, preset_part

PARTS = ('T1', 'T2', 'C', 'P')
SCHEMES = ('basic', 'joint_b_fixed')
WARM_UP = 150


def rss_kib(pid: int) -> int:
    """Return a process's resident set size in KiB (Linux /proc)."""
    with open(f'/proc/{pid}/status') as stream:
        for line in stream:
            if line.startswith('VmRSS:'):
                return int(line.split()[1])
    raise RuntimeError('no VmRSS')


def main() -> int:
    """Run the soak; exit 1 unless every grasp was located and the bring-up survived."""
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 500
    domain = private_domain_id()
    bringup = BringupProcess(real_time_factor=0.0, domain_id=domain, discovery_wait=0.0).start()
    located, failures, warm = 0, [], None
    start = time.perf_counter()
    try:
        with client_session('soak', domain_id=domain) as client:
            client.wait_for_driver(60.0)
            pid = bringup.process.pid
            for index in range(count):
                part = PARTS[index % 4]
                scheme = SCHEMES[(index // 4) % 2]
                client.spawn(preset_part(part), 0.03)
                result = client.grasp(make_goal(preset_part(part), scheme, timeout=10.0),
                                      timeout=120.0)
                located += result.success
                if not result.success:
                    failures.append(f'{index} {part} {scheme}: {result.message}')
                client.trigger('release', 30.0)
                if index + 1 == WARM_UP:
                    warm = rss_kib(pid)
                if (index + 1) % 50 == 0:
                    print(f'  {index + 1}/{count}: {located} located, RSS {rss_kib(pid)} KiB, '
                          f'{time.perf_counter() - start:.0f} s', file=sys.stderr)
            end = rss_kib(pid)
        alive = bringup.alive()
    finally:
        code = bringup.stop()
    per_grasp = (time.perf_counter() - start) / count
    print(f'{count} grasps: {located} located; RSS after {WARM_UP}: {warm} KiB, at the end: {end}'
          f' KiB, growth {(end - warm) / 1024:.1f} MiB; {per_grasp:.2f} s per grasp (spawn, '
          f'grasp, release); bring-up alive {alive}, exit {code}')
    for failure in failures[:10]:
        print(f'  failed: {failure}')
    return 0 if located == count and alive else 1


if __name__ == '__main__':
    sys.exit(main())
