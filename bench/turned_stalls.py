"""
Why slightly turned parts end ``stalled``: the locator's answer against the simulator's truth.

Run: ``nice -n 10 .venv/bin/python bench/turned_stalls.py`` (48 grasps, about 25 s on one core).
Each preset under both schemes is placed at a = 20, 30, 40 mm turned by psi = 0.03 and 0.045
rad and grasped once with the shipped design, as ``adaptive-gripper simulate`` does. One line per
grasp: the outcome and the rank it ended at; by the simulator's truth (for this report only, no
source reads it) whether the part is on S, its gap to S and to the wall, whether it ever reached
S and how far its end face got off the wall while on S, and the largest turn of the part from its
placement; what the locator's supports were at the end (surface: merged supports) and the motor
angle and current. The failures are then counted in two kinds: on S with the end face off the
wall (the free motion along the part's axis is real), and off S after having been on it.
"""

from collections import Counter
import math
import sys

from adaptive_gripper.experiments.run import run_grasp
from adaptive_gripper.parts import preset
from adaptive_gripper.sim.backend import create_simulation
import numpy as np
import pybullet

PARTS = ('P', 'C', 'T2', 'T1')
SCHEMES = ('basic', 'joint_b_fixed')
OFFSETS = (0.02, 0.03, 0.04)
YAWS = (0.03, 0.045)


def _rotation(quaternion) -> np.ndarray:
    return np.array(pybullet.getMatrixFromQuaternion(list(quaternion))).reshape(3, 3)


def grasp(part_name: str, scheme: str, offset: float, yaw: float) -> dict:
    """Grasp once; return the row's values."""
    gripper = create_simulation('adaptive')
    seen = {'start': None, 'turn': 0.0, 'reached': False, 'off_wall': 0.0, 'last': None}

    def follow(wall: float, state, snapshot) -> None:
        probe = gripper.probe
        rotation = _rotation(probe.pose()[1])
        if seen['start'] is None:
            seen['start'] = rotation
        cosine = (np.trace(rotation @ seen['start'].T) - 1) / 2
        seen['turn'] = max(seen['turn'], math.acos(max(-1.0, min(1.0, cosine))))
        if probe.stop_truth()[0]:
            seen['reached'] = True
            seen['off_wall'] = max(seen['off_wall'], probe.wall_truth()[1])
        seen['last'] = (state, snapshot)
    try:
        run = run_grasp(gripper, preset(part_name), scheme, offset, yaw, on_progress=follow)
        on_wall, wall_gap = gripper.probe.wall_truth()
    finally:
        gripper.close()
    state, snapshot = seen['last']
    supports = Counter(snapshot.observation.support_bodies)
    return {'part': part_name, 'scheme': scheme, 'a': offset, 'psi': yaw,
            'outcome': run.error or 'located', 'rank': run.final_state['rank'],
            'on_s': run.truth['on_stop'], 'gap': run.truth['distance_to_stop'],
            'on_wall': on_wall, 'wall_gap': wall_gap, 'reached': seen['reached'],
            'off_wall': seen['off_wall'], 'turn': seen['turn'],
            'supports': ' '.join(f'{name}:{count}' for name, count in sorted(supports.items())),
            'motor': state.motor.position, 'current': state.motor.current,
            'message': run.message}


def main() -> int:
    """Run the grasps; print the table and the counts."""
    rows = []
    print('part scheme         a mm  psi    outcome   rank  on S  gap mm  wall mm  reached S  '
          'off wall on S mm  turn rad  motor rad  I A  supports')
    for part_name in PARTS:
        for scheme in SCHEMES:
            for offset in OFFSETS:
                for yaw in YAWS:
                    row = grasp(part_name, scheme, offset, yaw)
                    rows.append(row)
                    print(f"{row['part']:4} {row['scheme']:14} {row['a'] * 1e3:4.0f}  "
                          f"{row['psi']:.3f}  {row['outcome']:9} {row['rank']:4}  "
                          f"{'yes' if row['on_s'] else 'no':4} {row['gap'] * 1e3:7.2f} "
                          f"{row['wall_gap'] * 1e3:8.2f}  {'yes' if row['reached'] else 'no':9}  "
                          f"{row['off_wall'] * 1e3:16.2f}  {row['turn']:8.2f}  "
                          f"{row['motor']:9.3f} {row['current']:4.1f}  {row['supports']}",
                          flush=True)
    failed = [row for row in rows if row['outcome'] != 'located']
    on_s = [row for row in failed if row['on_s']]
    off_wall = [row for row in on_s if not row['on_wall']]
    left = [row for row in failed if not row['on_s'] and row['reached']]
    print(f'{len(rows)} grasps, {len(rows) - len(failed)} located; {len(failed)} failed: '
          f'{len(on_s)} on S by the truth ({len(off_wall)} of them off the wall, '
          f'{min((r["wall_gap"] for r in off_wall), default=math.nan) * 1e3:.1f} to '
          f'{max((r["wall_gap"] for r in off_wall), default=math.nan) * 1e3:.1f} mm), '
          f'{len(left)} off S after having reached it, '
          f'{len(failed) - len(on_s) - len(left)} never on S')
    kinds = Counter(row['outcome'] for row in failed)
    print('failures by outcome: '
          + ', '.join(f'{name} {count}' for name, count in sorted(kinds.items())))
    for row in failed:
        print(f"  {row['part']} {row['scheme']} {row['a'] * 1e3:.0f} mm {row['psi']:g} rad: "
              f"{row['message']}")
    located = [row for row in rows if row['outcome'] == 'located']
    false = [row for row in located
             if not row['on_s'] or row['rank'] < (5 if row['part'] == 'C' else 6)]
    print(f'located answers off S or below full rank by the truth: {len(false)}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
