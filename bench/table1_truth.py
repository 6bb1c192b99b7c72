"""
Table I's grasps on the contact source against the simulator's truth, at the answer and after.

Run: ``.venv/bin/python bench/table1_truth.py [--offset A] [--hold S] [--min-force N ...]
[--trace PART SCHEME]``.
Grasps T1, T2, C and P in the schemes basic and joint_b_fixed at a = 30 mm on the default
contact source, through the driver's loop as :func:`~adaptive_gripper.experiments.run.run_grasp`
runs it (the same settings, locator and sequence on one simulation as ``python -m
adaptive_gripper.experiments.table1``: the location times are the same), and keeps the loop
ticking ``--hold`` s into the hold. At the tick the grasp answers, and 0.1 s and 0.3 s later:

- ``truth@F``: the engine's contacts, analysed with the true gap
  and axis as :func:`~adaptive_gripper.experiments.sensorless.support_truth` does, at each
  ``--min-force`` F of the observer: rank, F(ull) or s(hort), supports on guide/wall/S (the
  line ``support_truth()`` is the library function itself, the free motions follow when short);
- ``source``: what the source answered from that tick's contacts (its gap estimate, its
  nominal axis): stage, rank, L when its observation has the part located, supports;
- ``geometry``: the collision shape (as the simulation builds it) against the guide, the wall
  and S, mm (negative: into the surface): its lowest point; both ends of its section's edge
  lowest on the guide (the far end: how far that face is lifted; a cylinder's is a facet of
  its polygon) and that edge's angle; its end face's nearest and farthest corner from the wall;
  its nearest point to S; its turn about Y since placed and its axis's angle to +Y, deg;
- ``engine``: the engine's contact points per surface, their normal force and least distance.

``--trace`` prints every 10th tick of one grasp (truth, source, gaps, tilt).

Validation only: nothing here feeds a source.
"""

import argparse
import math

from adaptive_gripper.control.jobs import GraspGoal
from adaptive_gripper.control.loop import DriverLoop
from adaptive_gripper.experiments.run import driver_settings
from adaptive_gripper.experiments.sensorless import support_truth
from adaptive_gripper.locating.locator import ContactLocator
from adaptive_gripper.locating.observer import ContactObserver, ObserverConfig
from adaptive_gripper.parts import polygon_centroid, preset
from adaptive_gripper.sim.backend import create_simulation
# The hull as the simulation builds it (bench only: a validation reads the engine's geometry).
from adaptive_gripper.sim.part import _extrude, _inset, DEFAULT_MARGIN
import numpy as np
import pybullet

PARTS = ('T1', 'T2', 'C', 'P')
SCHEMES = ('basic', 'joint_b_fixed')
LATER = (0.1, 0.3)


def _counts(bodies) -> str:
    bodies = list(bodies)
    return '/'.join(str(bodies.count(name)) for name in ('guide', 'wall', 'stop'))


def _free(observation) -> str:
    rows = np.round(observation.free_motions, 2)
    return ';'.join('[' + ' '.join(f'{v:g}' for v in row) + ']' for row in rows) or '-'


def truth(gripper, min_force: float) -> dict:
    """Return the engine's supports now (true gap and axis) at a threshold (N)."""
    probe = gripper.probe
    symmetry = probe.symmetry()
    observation = ContactObserver(ObserverConfig(min_force=min_force)).observe(
        gripper.state.stamp, gripper.scene.contacts(gripper.part_body),
        max(0.0, probe.stop_truth()[1]), symmetry=symmetry)
    return {'rank': observation.rank,
            'full': observation.rank == 6 or observation.symmetric_free,

            'supports': _counts(observation.support_bodies), 'free': _free(observation)}


def collision_vertices(gripper, part) -> tuple:
    """
    Return the part's collision hull in its own frame and the margin around it (m).

    As :class:`~adaptive_gripper.sim.part.PlacedPart` builds it: with ``true_size`` the section
    moved in by the margin, extruded to the length less it; the engine collides with that hull
    grown by the margin (the true-size prism with its edges rounded by the margin).
    """
    settings = gripper.model.settings
    margin = DEFAULT_MARGIN if settings.part_margin is None else settings.part_margin
    polygon = part.polygon(settings.cylinder_sides)
    section = polygon - polygon_centroid(polygon)
    inset = margin if settings.true_size else 0.0
    return _extrude(_inset(section, inset), part.length / 2 - inset), margin, len(section)


def geometry(gripper, part) -> dict:
    """
    Return the part's collision shape against the guide (z = 0), the wall and S (x = 0).

    Gaps in m (negative: into the surface): its lowest point; the edge of its section lowest on
    the guide (both its ends: the far end's gap is how far that face is lifted off the guide;
    and its angle to the guide, deg); its end face's nearest and farthest corner from the wall;
    its nearest point to S; its turn about Y since it was placed (deg) and its axis's angle to
    +Y (deg).
    """
    probe = gripper.probe
    local, margin, count = collision_vertices(gripper, part)
    position, orientation = probe.pose()
    rotation = np.array(pybullet.getMatrixFromQuaternion(orientation)).reshape(3, 3)
    points = local @ rotation.T + position
    wall_y = probe._placed.wall_y
    # Section vertex k has the corners 2k (y = -half, on the wall) and 2k + 1.
    low_z = np.minimum(points[0::2, 2], points[1::2, 2]) - margin
    edges = [(k, (k + 1) % count) for k in range(count)]
    low_edge = min(edges, key=lambda e: max(low_z[e[0]], low_z[e[1]]))
    ends = sorted((low_z[low_edge[0]], low_z[low_edge[1]]))
    run = np.linalg.norm(points[2 * low_edge[0], [0, 2]] - points[2 * low_edge[1], [0, 2]])
    end = points[0::2, 1] - wall_y - margin
    return {'guide_low': float(low_z.min()), 'edge_near': float(ends[0]),
            'edge_far': float(ends[1]),
            'edge_deg': math.degrees(math.asin(min(1.0, (ends[1] - ends[0]) / run))),
            'wall_near': float(end.min()), 'wall_far': float(end.max()),
            'stop': float(points[:, 0].min()) - margin,
            'roll_deg': math.degrees(math.atan2(rotation[0, 2], rotation[2, 2])),
            'axis_deg': math.degrees(math.acos(min(1.0, abs(rotation[1, 1]))))}


def engine(gripper) -> dict:
    """
    Return the engine's contact points of the part on each support surface.

    Per surface: their number, the sum of their normal forces (N) and their smallest contact
    distance (m; negative: penetration).
    """
    surface_of = gripper.scene.surface_of
    result = {name: [0, 0.0, math.inf] for name in ('guide', 'wall', 'stop')}
    for point in gripper.scene._client.getContactPoints(bodyA=gripper.part_body):
        row = result.get(surface_of.get((point[2], point[4])))
        if row is not None:
            row[0] += 1
            row[1] += float(point[9])
            row[2] = min(row[2], float(point[8]))
    return result


class RecordingLocator(ContactLocator):
    """The default contact source, recording the truth beside its own view at each tick."""

    def __init__(self, gripper, min_forces) -> None:
        """Record ``gripper``'s truth at each of ``min_forces`` (N)."""
        super().__init__()
        self.gripper = gripper
        self.min_forces = min_forces
        self.records: list[dict] = []

    def step(self, state):
        """Step the source as the loop does, then record."""
        snapshot = super().step(state)
        gripper = self.gripper
        observation = snapshot.observation
        self.records.append({
            'stamp': state.stamp, 'stage': snapshot.stage_name, 'rank': snapshot.rank,
            'source_supports': _counts(observation.support_bodies),
            'source_located': bool(observation.located),
            'engine': engine(gripper), 'library': support_truth(gripper),
            'truth': {force: truth(gripper, force) for force in self.min_forces},
            'geometry': geometry(gripper, gripper.probe.part)})
        return snapshot


def grasp(gripper, settings, name: str, scheme: str, offset: float, hold: float,
          min_forces) -> dict:
    """One grasp as run_grasp runs it, then ``hold`` s of the driver's hold; the records."""
    part = preset(name)
    made: list = []

    def factory():
        made.append(RecordingLocator(gripper, min_forces))
        return made[-1]
    loop = DriverLoop(gripper, settings, locator_factory=factory)
    config = settings.grasp_config(gripper.capabilities.supply_voltage)
    loop.spawn(part, offset, 0.0)
    future = loop.submit_grasp(GraspGoal(part=part, scheme=scheme,
                                         max_current=config.current_limit,
                                         timeout=config.timeout))
    ticks = int(config.timeout * settings.control_rate) + 100
    while not future.done() and ticks > 0:
        ticks -= 1
        loop.tick()
    outcome = future.result()
    locator = made[-1]
    answer = len(locator.records) - 1
    answer_stamp = locator.records[answer]['stamp']
    while loop.mode == 'holding' and locator.records[-1]['stamp'] < answer_stamp + hold - 1e-9:
        loop.tick()
    records = locator.records
    picked = {'answer': records[answer]}
    for later in LATER:
        if later <= hold:
            target = answer_stamp + later
            near = min(range(answer, len(records)),
                       key=lambda k: abs(records[k]['stamp'] - target))
            if abs(records[near]['stamp'] - target) < 0.5 / settings.control_rate + 1e-9:
                picked[f'+{later:g}s'] = records[near]
    full_from = next((records[k]['stamp'] - answer_stamp for k in range(answer, len(records))
                      if records[k]['truth'][min_forces[0]]['full']
                      and records[k]['geometry']['stop'] <= 1e-3), None)
    mismatches = sum(record['library']['rank'] != record['truth'][0.0]['rank']
                     for record in records if 0.0 in record['truth'])
    return {'success': outcome.success, 'records': records, 'answer': answer,
            'mismatches': mismatches, 'location_time': outcome.location_time,
            'error': outcome.error, 'picked': picked, 'full_from': full_from,
            'held_to': records[-1]['stamp'] - answer_stamp}


def _since(value: 'float | None') -> str:
    return 'never' if value is None else f'{value:+.3f} s'


def _mm(value: float) -> str:
    return '   nan' if not math.isfinite(value) else f'{1000 * value:6.2f}'


def _trace(result: dict) -> None:
    records = result['records']
    start = records[0]['stamp']
    print('    t (s)  stage      truth  source S mm   guide edge mm (deg)    wall far mm'
          '  roll')
    for k, record in enumerate(records):
        if k % 10 and k != result['answer']:
            continue
        geo = record['geometry']
        first = next(iter(record['truth'].values()))
        mark = ' <- answer' if k == result['answer'] else ''
        print(f'    {record["stamp"] - start:6.3f} {record["stage"]:10} '
              f'{first["rank"]}{"F" if first["full"] else "s"} {first["supports"]:6} '
              f'{record["rank"]}{"L" if record["source_located"] else "-"}    {_mm(geo["stop"])} '
              f'{_mm(geo["edge_near"])}..{_mm(geo["edge_far"])} ({geo["edge_deg"]:5.1f}) '
              f'{_mm(geo["wall_far"])} {geo["roll_deg"]:7.1f}{mark}')


def main() -> None:
    """Run the grasps and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--offset', type=float, default=0.03, help='a, m (default 0.03)')
    parser.add_argument('--hold', type=float, default=0.3,
                        help='how long to keep holding after the answer, s (default 0.3)')
    parser.add_argument('--min-force', type=float, nargs='+', default=[0.0, 0.01, 0.1],
                        help="the truth's observer thresholds, N (default 0 (the default "
                             "ObserverConfig's), 0.01 and 0.1)")
    parser.add_argument('--trace', nargs=2, metavar=('PART', 'SCHEME'), default=None,
                        help='also print every 10th tick of this grasp (truth, gaps, tilt)')
    args = parser.parse_args()
    settings = driver_settings()
    forces = tuple(args.min_force)
    gripper = create_simulation('adaptive')
    print(f'control rate {settings.control_rate:g} Hz; a = {1000 * args.offset:g} mm; '
          f'the source: ContactLocator (observer min_force '
          f'{ObserverConfig().min_force:g} N); gaps of the collision shape, mm '
          '(negative: into the surface)')
    print('truth: rank F(ull)/s(hort), supports guide/wall/S; '
          'source: its stage, rank (L: located), supports')
    try:
        for name in PARTS:
            for scheme in SCHEMES:
                result = grasp(gripper, settings, name, scheme, args.offset, args.hold, forces)
                time = result['location_time']
                print(f'\n{name} {scheme}: success {result["success"]} '
                      f'{result["error"]} location time '
                      f'{"-" if time is None else f"{time:.3f}"} s; truth full on S from '
                      f'{_since(result["full_from"])}'
                      f' (held {result["held_to"]:.3f} s)')
                if result['mismatches']:
                    print(f'  (support_truth() and the 0 N truth differ on '
                          f'{result["mismatches"]} ticks)')
                if args.trace and tuple(args.trace) == (name, scheme):
                    _trace(result)
                for label, record in result['picked'].items():
                    geo = record['geometry']
                    truths = '  '.join(
                        f'truth@{force:g}N {t["rank"]}{"F" if t["full"] else "s"} '
                        f'{t["supports"]}' for force, t in record['truth'].items())
                    print(f'  {label:>6} {truths}  source {record["stage"]} {record["rank"]}'
                          f'{"L" if record["source_located"] else "-"} '
                          f'{record["source_supports"]}')
                    print(f'         geometry: guide {_mm(geo["guide_low"])}, lowest edge '
                          f'{_mm(geo["edge_near"])} ..{_mm(geo["edge_far"])} '
                          f'({geo["edge_deg"]:5.2f} deg), wall {_mm(geo["wall_near"])} '
                          f'..{_mm(geo["wall_far"])}, S {_mm(geo["stop"])}; roll '
                          f'{geo["roll_deg"]:7.2f} deg, axis {geo["axis_deg"]:5.2f} deg')
                    library = record['library']
                    print(f'         support_truth(): rank {library["rank"]} full '
                          f'{library["full"]} supports {library["supports"]}')
                    print('         engine points/force N/least distance mm: ' + ', '.join(
                        f'{name} {n}/{f:.2f}/{_mm(d).strip()}'
                        for name, (n, f, d) in record['engine'].items()))
                    first = record['truth'][forces[0]]
                    if not first['full']:
                        print(f'         truth free motions [vx vy vz wx wy wz]: '
                              f'{first["free"]}')
    finally:
        gripper.close()


if __name__ == '__main__':
    main()
