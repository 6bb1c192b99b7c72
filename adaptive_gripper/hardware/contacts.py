"""
Contact records: merging the near-duplicates an engine or a sensor reports (pure: numpy only).

A physics engine (or a tactile sensor) reports one physical support as several contacts a
fraction of a millimetre apart with the same normal. :func:`merge_contacts` turns them into one
:class:`~adaptive_gripper.hardware.interface.Contact` each, so that a backend can report its
contacts merged and the locating layer counts each support once.
"""

import math
from typing import Iterable

from adaptive_gripper.hardware.interface import Contact
import numpy as np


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
    rows = np.hstack([np.array([c.position for c in contacts], dtype=float),
                      np.array([c.normal for c in contacts], dtype=float)]).tolist()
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
            px, py, pz, nx, ny, nz = rows[seed]
            for other in queue[1:]:
                qx, qy, qz, mx, my, mz = rows[other]
                if ((qx - px) ** 2 + (qy - py) ** 2 + (qz - pz) ** 2 < limit
                        and nx * mx + ny * my + nz * mz > cosine):
                    members.append(other)
                else:
                    rest.append(other)
            clusters.append((seed, members))
            queue = rest
    clusters.sort()
    # Force-weighted means (the plain mean for a cluster without load), the normal the unit
    # of the weighted sum of normals.
    merged, seeds = [], []
    for seed, members in clusters:
        total = sum(forces[index] for index in members)
        sx = sy = sz = tx = ty = tz = sw = 0.0
        for index in members:
            weight = forces[index] if total > 0 else 1.0
            px, py, pz, nx, ny, nz = rows[index]
            sx += weight * px
            sy += weight * py
            sz += weight * pz
            tx += weight * nx
            ty += weight * ny
            tz += weight * nz
            sw += weight
        length = math.sqrt(tx * tx + ty * ty + tz * tz)
        merged.append(Contact(contacts[seed].body, np.array([sx / sw, sy / sw, sz / sw]),
                              np.array([tx / length, ty / length, tz / length]), total))
        seeds.append(seed)
    return merged, seeds
