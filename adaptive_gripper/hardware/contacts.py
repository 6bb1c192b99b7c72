"""
Contact arrays: merging the near-duplicates an engine or a sensor reports (pure: numpy only).

A physics engine (or a tactile sensor) reports one physical support as several contacts a
fraction of a millimetre apart with the same normal. :func:`merge_contacts` turns them into one
contact each, so that a backend can report its contacts merged and the locating layer counts each
support once.

A sample's contacts are one array of
:data:`~adaptive_gripper.hardware.interface.CONTACT_DTYPE`, and the merging is vectorised over
it: the pairs that may merge are one boolean matrix, the greedy pass takes one row of it per
cluster, and the clusters' points, normals and forces are products of the clusters' membership
matrix with the array's fields. Those products sum in another order than a loop over the members
would: the merged values agree with a member-by-member sum to rounding (about 1e-16 relative),
not bit for bit.
"""

import math
from typing import Iterable

from adaptive_gripper.hardware.interface import Contact, contact_array, CONTACT_DTYPE
import numpy as np
from numpy.typing import NDArray


def surface_codes(contacts: NDArray[np.void]) -> NDArray[np.int64]:
    """Return a small integer per contact, equal on the same surface."""
    index: dict[str, int] = {}
    return np.array([index.setdefault(body, len(index)) for body in contacts['body'].tolist()],
                    dtype=np.int64)


def on_surfaces(contacts: NDArray[np.void], names: Iterable[str]) -> NDArray[np.bool_]:
    """Return which contacts are on one of the surfaces ``names`` (a boolean mask)."""
    names = set(names)
    return np.array([body in names for body in contacts['body'].tolist()], dtype=bool)


def merge_contacts(contacts: 'Iterable[Contact] | NDArray[np.void]', distance: float = 0.003,
                   angle: float = 0.35) -> NDArray[np.void]:
    """
    Merge near-duplicate contacts: same surface, points within ``distance``, normals alike.

    Greedy clustering in input order: the first contact not yet taken seeds a cluster of every
    later untaken contact on the same surface within ``distance`` of it and with a normal
    within ``angle`` of its normal. A cluster's point is the force-weighted mean of its points
    (the plain mean when all forces are zero), its normal the normalised force-weighted sum of
    its unit normals, its force the sum of its forces (normal and friction).

    :param contacts: contacts in the gripper frame (an array of
        :data:`~adaptive_gripper.hardware.interface.CONTACT_DTYPE`, or :class:`Contact` s)
    :param distance: merge radius in m
    :param angle: largest angle between merged normals in rad
    :return: the merged contacts (an array of that dtype), one per cluster, in the order of
        their seeds
    """
    return cluster_contacts(contacts, distance, angle)[0]


def cluster_contacts(contacts: 'Iterable[Contact] | NDArray[np.void]', distance: float = 0.003,
                     angle: float = 0.35) -> tuple[NDArray[np.void], NDArray[np.intp]]:
    """
    Merge near-duplicate contacts as :func:`merge_contacts` does; also return each cluster's seed.

    :return: (merged contacts, index in ``contacts`` of each one's seed); fewer than two
        contacts come back as they are
    """
    contacts = contact_array(contacts)
    count = len(contacts)
    if count < 2:
        return contacts, np.arange(count)
    position, normal = contacts['position'], contacts['normal']
    # Squared distances from the Gram matrix, |p|^2 + |q|^2 - 2 p.q: a pair's differs from the
    # sum of its squared differences by rounding, about 1e-16 of |p|^2 + |q|^2 (in the
    # gripper's workspace under 1e-17 m^2, against 9e-6 m^2 at the default radius).
    gram = position @ position.T
    squares = gram.diagonal()
    close = (squares[:, None] + squares) - 2.0 * gram < distance * distance
    codes = surface_codes(contacts)
    close &= normal @ normal.T > math.cos(angle)
    close &= codes[:, None] == codes
    close.flat[::count + 1] = True
    if np.count_nonzero(close) == count:
        # Nothing to merge: every contact is a cluster of its own, as it is.
        return contacts, np.arange(count)
    # The greedy pass, on the rows of ``close`` as bit masks (Python integers): the first free
    # contact seeds a cluster of the free contacts close to it.
    packed = np.packbits(close, axis=1, bitorder='little')
    width = packed.shape[1]
    rows = packed.tobytes()
    free = (1 << count) - 1
    seeds, clusters = [], []
    for seed in range(count):
        if free >> seed & 1:
            members = int.from_bytes(rows[seed * width:(seed + 1) * width], 'little') & free
            free ^= members
            seeds.append(seed)
            clusters.append(members.to_bytes(width, 'little'))
    bits = np.frombuffer(b''.join(clusters), dtype=np.uint8).reshape(len(seeds), width)
    membership = np.unpackbits(bits, axis=1, count=count, bitorder='little').astype(np.float64)
    force = contacts['normal_force']
    total = membership @ force
    # Force-weighted means (the plain mean for a cluster without load), the normal the unit
    # of the weighted sum of normals.
    weights = np.where((total > 0)[:, None], membership * force, membership)
    sums = weights.sum(axis=1)[:, None]
    direction = weights @ normal
    merged = np.empty(len(seeds), dtype=CONTACT_DTYPE)
    merged['body'] = contacts['body'][seeds]
    merged['position'] = (weights @ position) / sums
    merged['normal'] = direction / np.sqrt((direction * direction).sum(axis=1))[:, None]
    merged['normal_force'] = total
    merged['friction'] = membership @ contacts['friction']
    return merged, np.array(seeds, dtype=np.intp)
