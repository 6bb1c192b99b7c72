"""
From the contacts on the part to its locating state (pure: no rclpy, no pybullet).

The part's contacts with the rigid jaw's surfaces (the guide, the wall and the basing stop S) are
its supports (Section 2.2). Contacts that a physics engine or a sensor reports as near-duplicates
(points a fraction of a millimetre apart with the same normal) are merged into one support, so
the support matrix counts each physical support once. The contacts of the contact link (and of
the rigid design's active link 7) are not supports: their forces add up to the clamping wrench
that the supports' reactions must balance.
"""

from dataclasses import dataclass, field
import math
from typing import Iterable, Optional, Sequence

from adaptive_gripper.hardware.interface import Contact
from adaptive_gripper.theory.supports import analyze_supports, DEFAULT_RTOL
import numpy as np
from numpy.typing import NDArray

#: Gripper surfaces that support the part (rigid jaw 1).
SUPPORT_BODIES = ('guide', 'wall', 'stop')
#: Gripper surfaces that clamp and drive the part.
CLAMP_BODIES = ('contact_link', 'active_link')


@dataclass(frozen=True)
class ObserverConfig:
    """
    Tuning of the contact observer.

    :param cluster_distance: contacts on one surface closer than this (m) merge into one support
    :param cluster_angle: ... and only when their normals differ by less than this (rad)
    :param rtol: rank tolerance of the support matrix (relative to its largest singular value)
    :param min_force: contacts with a smaller normal force (N) than this are ignored, except
        those that touch (see ``touch_distance``) which still count as supports without load
    :param support_bodies: surface names that are supports
    :param clamp_bodies: surface names whose forces make up the clamping wrench
    """

    cluster_distance: float = 0.003
    cluster_angle: float = 0.35
    rtol: float = DEFAULT_RTOL
    min_force: float = 0.0
    support_bodies: tuple[str, ...] = SUPPORT_BODIES
    clamp_bodies: tuple[str, ...] = CLAMP_BODIES

    def __post_init__(self) -> None:
        """Validate: positive distances and angle, rtol in (0, 1), non-negative force."""
        if not self.cluster_distance > 0:
            raise ValueError(f'cluster_distance must be positive, got {self.cluster_distance}')
        if not 0 < self.cluster_angle < np.pi:
            raise ValueError(f'cluster_angle must be in (0, pi) rad, got {self.cluster_angle}')
        if not 0 < self.rtol < 1:
            raise ValueError(f'rtol must be in (0, 1), got {self.rtol}')
        if not self.min_force >= 0:
            raise ValueError(f'min_force must be >= 0 N, got {self.min_force}')


@dataclass(frozen=True)
class Observation:
    """
    What the contacts say about the part at one instant (all in the gripper frame, SI).

    :param stamp: time of the contacts in s
    :param rank: rank of the support matrix R_d
    :param dof: 6 - rank
    :param determinant: det R_d when there are exactly six supports, else 0.0
    :param condition_number: sigma_1 / sigma_6 of R_d (inf below six independent supports)
    :param free_motions: basis of the motions the supports allow, shape (dof, 6), rows
        [vx, vy, vz, wx, wy, wz]
    :param reactions: support reactions in N under the clamping wrench, shape (N,), or None
        when nothing clamps the part
    :param reactions_positive: every reaction positive (and the supports balance the wrench)
    :param distance_to_stop: a, the gap between the part and the stop S in m (see
        :meth:`ContactObserver.observe`), nan when unknown
    :param contact_count: number of merged contacts on the part (supports and clamping)
    :param support_bodies: the surface of each support, length N
    :param support_points: support points in m, shape (N, 3)
    :param support_directions: unit directions of the supports' action on the part, (N, 3)
    :param clamp_wrench: the clamping wrench [Fx, Fy, Fz, Mx, My, Mz] (N, N m about S)
    :param touching: the clamping surfaces that touch the part
    :param on_stop: whether the part touches the stop S
    :param symmetric_free: the supports' only free motion is the part's own symmetry (a
        cylinder turning about its axis), which leaves the part where it is
    """

    stamp: float
    rank: int
    dof: int
    determinant: float
    condition_number: float
    free_motions: NDArray[np.float64]
    reactions: Optional[NDArray[np.float64]]
    reactions_positive: bool
    distance_to_stop: float
    contact_count: int
    support_bodies: tuple[str, ...]
    support_points: NDArray[np.float64]
    support_directions: NDArray[np.float64]
    clamp_wrench: NDArray[np.float64]
    touching: tuple[str, ...] = field(default=())
    on_stop: bool = False
    symmetric_free: bool = False

    @property
    def clamp_touching(self) -> bool:
        """Whether a clamping surface (the contact link) touches the part."""
        return bool(self.touching)

    @property
    def located(self) -> bool:
        """
        Whether the supports fix the part.

        Rank 6 (eq. 8), or rank 5 on the stop with the one free motion the part's own symmetry
        (a cylinder's turn about its axis, which leaves it where it is).
        """
        return self.rank == 6 or (self.on_stop and self.symmetric_free)


def merge_contacts(contacts: Iterable[Contact], distance: float = 0.003,
                   angle: float = 0.35) -> list[Contact]:
    """
    Merge near-duplicate contacts: same surface, points within ``distance``, normals alike.

    Greedy clustering in input order: the first contact not yet taken seeds a cluster of every
    later untaken contact on the same surface within ``distance`` of it and with a normal
    within ``angle`` of its normal. A cluster's point is the force-weighted mean of its points
    (the plain mean when all forces are zero), its normal the normalised force-weighted sum of
    its unit normals, its force the sum of its forces.

    :param contacts: contacts in the gripper frame
    :param distance: merge radius in m
    :param angle: largest angle between merged normals in rad
    :return: the merged contacts, one per cluster, in the order of their seeds
    """
    return cluster_contacts(contacts, distance, angle)[0]


def cluster_contacts(contacts: Iterable[Contact], distance: float = 0.003,
                     angle: float = 0.35) -> tuple[list[Contact], list[int]]:
    """
    Merge near-duplicate contacts as :func:`merge_contacts` does; also return each cluster's seed.

    :return: (merged contacts, index in ``contacts`` of each one's seed)
    """
    contacts = list(contacts)
    count = len(contacts)
    if count < 2:
        return contacts, list(range(count))
    # Plain floats: an instant has a few dozen contacts at most, where numpy's overhead per call
    # (about 1 us) costs more than the arithmetic (this runs three times per control period).
    points = np.array([c.position for c in contacts], dtype=float).tolist()
    normals = np.array([c.normal for c in contacts], dtype=float).tolist()
    forces = [float(c.normal_force) for c in contacts]
    limit = distance * distance
    cosine = math.cos(angle)
    # Clusters never span two surfaces: the greedy pass runs on each surface's contacts alone,
    # and the clusters are put back in the order of their seeds.
    queues: dict[str, list[int]] = {}
    for index, contact in enumerate(contacts):
        queues.setdefault(contact.body, []).append(index)
    clusters = []
    for queue in queues.values():
        while queue:
            seed, members, rest = queue[0], [queue[0]], []
            (px, py, pz), (nx, ny, nz) = points[seed], normals[seed]
            for other in queue[1:]:
                (qx, qy, qz), (mx, my, mz) = points[other], normals[other]
                if ((qx - px) ** 2 + (qy - py) ** 2 + (qz - pz) ** 2 < limit
                        and nx * mx + ny * my + nz * mz > cosine):
                    members.append(other)
                else:
                    rest.append(other)
            clusters.append((seed, members))
            queue = rest
    clusters.sort()
    # Force-weighted means; the plain mean for a cluster without load.
    sums, totals = [], []
    for _, members in clusters:
        total = sum(forces[index] for index in members)
        row = [0.0] * 7
        for index in members:
            weight = forces[index] if total > 0 else 1.0
            (px, py, pz), (nx, ny, nz) = points[index], normals[index]
            row[0] += weight * px
            row[1] += weight * py
            row[2] += weight * pz
            row[3] += weight * nx
            row[4] += weight * ny
            row[5] += weight * nz
            row[6] += weight
        sums.append(row)
        totals.append(total)
    # One array for all clusters; each contact gets a row of it (numpy per row costs more).
    table = np.array(sums)
    centres = table[:, :3] / table[:, 6:7]
    directions = table[:, 3:6] / np.sqrt((table[:, 3:6] ** 2).sum(axis=1))[:, None]
    seeds = [seed for seed, _ in clusters]
    merged = [Contact(contacts[seed].body, centres[k], directions[k], totals[k])
              for k, seed in enumerate(seeds)]
    return merged, seeds


class ContactObserver:
    """Turns the contacts of one instant into an :class:`Observation`."""

    def __init__(self, config: 'ObserverConfig | None' = None) -> None:
        """Create an observer with ``config`` (None: the defaults)."""
        self.config = config or ObserverConfig()

    def observe(self, stamp: float, contacts: Sequence[Contact],
                distance_to_stop: 'float | None' = None,
                external_wrench: 'NDArray[np.float64] | None' = None,
                symmetry: 'tuple[NDArray[np.float64], NDArray[np.float64]] | None' = None
                ) -> Observation:
        """
        Analyse the supports of the part.

        :param stamp: time of the contacts in s
        :param contacts: the part's contacts in the gripper frame
        :param distance_to_stop: the gap a in m when known otherwise (the simulation knows the
            part's pose; a drive model can estimate it); None: estimated from the contacts as 0
            on the stop, else the smallest x of the supports (an upper bound of the gap)
        :param external_wrench: a known load on the part besides the contacts (its weight),
            [Fx, Fy, Fz, Mx, My, Mz] in N, N m about S, added to the clamping wrench; None: 0
        :param symmetry: the part's axis of rotational symmetry, (a point [x, y, z] in m, a
            direction [x, y, z]), for a cylinder; None for a part without one
        :return: the observation
        """
        config = self.config
        merged = merge_contacts(
            (c for c in contacts if c.normal_force >= config.min_force),
            config.cluster_distance, config.cluster_angle)
        supports = [c for c in merged if c.body in config.support_bodies]
        clamps = [c for c in merged if c.body in config.clamp_bodies]
        wrench = np.zeros(6)
        if clamps:
            positions = np.array([c.position for c in clamps])
            forces = np.array([c.normal_force * c.normal for c in clamps])
            # r x F of every contact at once (np.cross costs ~15 us a call on short arrays).
            moments = (positions[:, [1, 2, 0]] * forces[:, [2, 0, 1]]
                       - positions[:, [2, 0, 1]] * forces[:, [1, 2, 0]])
            wrench[:3] = forces.sum(axis=0)
            wrench[3:] = moments.sum(axis=0)
        if external_wrench is not None:
            wrench = wrench + np.asarray(external_wrench, dtype=float)
        points = np.array([c.position for c in supports]).reshape(-1, 3)
        directions = np.array([c.normal for c in supports]).reshape(-1, 3)
        loaded = bool(clamps) and float(np.linalg.norm(wrench)) > 0.0
        analysis = analyze_supports(points, directions, wrench if loaded else None, config.rtol)
        on_stop = any(c.body == 'stop' for c in supports)
        if distance_to_stop is None:
            distance_to_stop = (0.0 if on_stop else
                                float(points[:, 0].min()) if len(points) else float('nan'))
        touching = tuple(sorted({c.body for c in clamps}))
        symmetric = (symmetry is not None and analysis.dof == 1
                     and _is_symmetry(analysis.free_motions[0], symmetry))
        return Observation(
            stamp=float(stamp), rank=analysis.rank, dof=analysis.dof,
            determinant=analysis.determinant, condition_number=analysis.condition_number,
            free_motions=analysis.free_motions, reactions=analysis.reactions,
            reactions_positive=analysis.reactions_positive,
            distance_to_stop=float(distance_to_stop), contact_count=len(merged),
            support_bodies=tuple(c.body for c in supports), support_points=points,
            support_directions=directions, clamp_wrench=wrench, touching=touching,
            on_stop=on_stop, symmetric_free=symmetric)


def _is_symmetry(motion: NDArray[np.float64],
                 symmetry: 'tuple[NDArray[np.float64], NDArray[np.float64]]') -> bool:
    """Whether a unit free motion [v, w] is (nearly) the turn about the symmetry axis."""
    point, axis = (np.asarray(v, dtype=float) for v in symmetry)
    axis = axis / np.linalg.norm(axis)
    twist = np.concatenate([np.cross(point, axis), axis])
    twist /= np.linalg.norm(twist)
    return abs(float(np.dot(motion, twist))) > 0.95
