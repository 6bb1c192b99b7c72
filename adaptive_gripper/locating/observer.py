"""
From the contacts on the part to its locating state (pure: no rclpy, no pybullet).

The part's contacts with the rigid jaw's surfaces (the guide, the wall and the basing stop S) are
its supports (Section 2.2). Contacts that a physics engine or a sensor reports as near-duplicates
(points a fraction of a millimetre apart with the same normal) are merged into one support
(:func:`~adaptive_gripper.hardware.contacts.merge_contacts`), so the support matrix counts each
physical support once. The contacts of the contact link (and of the rigid design's active
link 7) are not supports: their forces add up to the clamping wrench that the supports'
reactions must balance.

Located means on the stop at full rank: a support on S, the gap to S within
:data:`STOP_TOLERANCE`, and rank 6 (or 5 with the one free motion the part's own symmetry).
Clamped means located and held: the supports, pushing only, balance the clamping wrench, and
still do with a disturbance of ``clamp_margin`` times the clamping force added along any of
+-X and +-Z (through the middle of the supports): a part called clamped stays put under such a
push (checked against the physics in test/test_clamp.py).
"""

from dataclasses import dataclass, field
import math
from typing import Iterable, Optional

from adaptive_gripper.hardware.contacts import cluster_contacts, on_surfaces
from adaptive_gripper.hardware.interface import Contact, contact_array
from adaptive_gripper.theory.supports import analyze_supports, DEFAULT_RTOL, holds_against
import numpy as np
from numpy.typing import NDArray


#: Gripper surfaces that support the part (rigid jaw 1).
SUPPORT_BODIES = ('guide', 'wall', 'stop')
#: Gripper surfaces that clamp and drive the part.
CLAMP_BODIES = ('contact_link', 'active_link')
#: Largest gap to the stop S of a located part, m (a part on S is at 0).
STOP_TOLERANCE = 1e-3
#: The permutation symbol eps_ijk: (r x F)_i = eps_ijk r_j F_k.
_LEVI_CIVITA = np.zeros((3, 3, 3))
_LEVI_CIVITA[0, 1, 2] = _LEVI_CIVITA[1, 2, 0] = _LEVI_CIVITA[2, 0, 1] = 1.0
_LEVI_CIVITA[0, 2, 1] = _LEVI_CIVITA[2, 1, 0] = _LEVI_CIVITA[1, 0, 2] = -1.0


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
    :param clamp_margin: a clamped part's supports also balance a disturbance of this fraction
        of the clamping force (along +-X and +-Z, see :func:`clamp_disturbances`)
    """

    cluster_distance: float = 0.003
    cluster_angle: float = 0.35
    rtol: float = DEFAULT_RTOL
    min_force: float = 0.0
    support_bodies: tuple[str, ...] = SUPPORT_BODIES
    clamp_bodies: tuple[str, ...] = CLAMP_BODIES
    clamp_margin: float = 0.2

    def __post_init__(self) -> None:
        """Validate: positive distances and angle, rtol in (0, 1), non-negative force, margin."""
        if not self.cluster_distance > 0:
            raise ValueError(f'cluster_distance must be positive, got {self.cluster_distance}')
        if not 0 < self.cluster_angle < np.pi:
            raise ValueError(f'cluster_angle must be in (0, pi) rad, got {self.cluster_angle}')
        if not 0 < self.rtol < 1:
            raise ValueError(f'rtol must be in (0, 1), got {self.rtol}')
        if not self.min_force >= 0:
            raise ValueError(f'min_force must be >= 0 N, got {self.min_force}')
        if not 0 <= self.clamp_margin <= 10:
            raise ValueError(f'clamp_margin must be within [0, 10], got {self.clamp_margin}')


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
    :param reactions_positive: the supports balance the clamping wrench by pushing alone (see
        :func:`~adaptive_gripper.theory.supports.analyze_supports`)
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
    :param clamped: located, and the supports balance the clamping wrench pushing alone, also
        with the disturbances of :func:`clamp_disturbances` added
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
    clamped: bool = False

    @property
    def clamp_touching(self) -> bool:
        """Whether a clamping surface (the contact link) touches the part."""
        return bool(self.touching)

    @property
    def located(self) -> bool:
        """
        Whether the part is located: on the stop S, and the supports fix it.

        A support on S, the gap to S within :data:`STOP_TOLERANCE`, and rank 6 (eq. 8) or rank
        5 with the one free motion the part's own symmetry (a cylinder's turn about its axis,
        which leaves it where it is).
        """
        return (self.on_stop and self.distance_to_stop <= STOP_TOLERANCE
                and (self.rank == 6 or self.symmetric_free))


class ContactObserver:
    """Turns the contacts of one instant into an :class:`Observation`."""

    def __init__(self, config: 'ObserverConfig | None' = None) -> None:
        """Create an observer with ``config`` (None: the defaults)."""
        self.config = config or ObserverConfig()
        self._twist_key: tuple[float, ...] = ()
        self._twist_value = np.zeros(6)

    def observe(self, stamp: float, contacts: 'Iterable[Contact] | NDArray[np.void]',
                distance_to_stop: 'float | None' = None,
                external_wrench: 'NDArray[np.float64] | None' = None,
                symmetry: 'tuple[NDArray[np.float64], NDArray[np.float64]] | None' = None
                ) -> Observation:
        """
        Analyse the supports of the part.

        :param stamp: time of the contacts in s
        :param contacts: the part's contacts in the gripper frame: an array of
            :data:`~adaptive_gripper.hardware.interface.CONTACT_DTYPE` (or :class:`Contact` s)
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
        contacts = contact_array(contacts)
        merged, _ = cluster_contacts(contacts[contacts['normal_force'] >= config.min_force],
                                     config.cluster_distance, config.cluster_angle)
        supports = merged[on_surfaces(merged, config.support_bodies)]
        clamps = merged[on_surfaces(merged, config.clamp_bodies)]
        wrench = clamp_wrench(clamps)
        if external_wrench is not None:
            wrench = wrench + np.asarray(external_wrench, dtype=float)
        points, directions = supports['position'], supports['normal']
        loaded = len(clamps) > 0 and float(wrench @ wrench) > 0.0
        analysis = analyze_supports(points, directions, wrench if loaded else None, config.rtol)
        bodies = supports['body'].tolist()
        on_stop = 'stop' in bodies
        if distance_to_stop is None:
            distance_to_stop = (0.0 if on_stop else
                                float(points[:, 0].min()) if len(points) else float('nan'))
        touching = tuple(sorted(set(clamps['body'].tolist())))
        symmetric = (symmetry is not None and analysis.dof == 1
                     and abs(float(np.dot(analysis.free_motions[0],
                                          self._twist(symmetry)))) > 0.95)
        if symmetric and loaded:
            # A part's spin about its own axis leaves it where it is (located at rank 5): the
            # clamp's moment about that axis is friction's to carry, not the supports'.
            wrench = _without_spin(wrench, symmetry)
            analysis = analyze_supports(points, directions, wrench, config.rtol)
        located = (on_stop and float(distance_to_stop) <= STOP_TOLERANCE
                   and (analysis.rank == 6 or symmetric))
        clamped = (located and analysis.reactions_positive
                   and holds_against(analysis.matrix, wrench,
                                     clamp_disturbances(wrench, points, config.clamp_margin),
                                     config.rtol))
        return Observation(
            stamp=float(stamp), rank=analysis.rank, dof=analysis.dof,
            determinant=analysis.determinant, condition_number=analysis.condition_number,
            free_motions=analysis.free_motions, reactions=analysis.reactions,
            reactions_positive=analysis.reactions_positive,
            distance_to_stop=float(distance_to_stop), contact_count=len(merged),
            support_bodies=tuple(bodies), support_points=points,
            support_directions=directions, clamp_wrench=wrench, touching=touching,
            on_stop=on_stop, symmetric_free=symmetric, clamped=bool(clamped))

    def _twist(self, symmetry: 'tuple[NDArray[np.float64], NDArray[np.float64]]'
               ) -> NDArray[np.float64]:
        """Return the unit twist of the turn about a symmetry axis, kept for the next sample."""
        point, axis = (np.asarray(v, dtype=float) for v in symmetry)
        key = (*point.tolist(), *axis.tolist())
        if key != self._twist_key:
            self._twist_key, self._twist_value = key, symmetry_twist(point, axis)
        return self._twist_value


def clamp_disturbances(wrench: NDArray[np.float64], points: NDArray[np.float64],
                       margin: float) -> list[NDArray[np.float64]]:
    """
    Return the disturbances a clamped part must withstand: pushes along +-X and +-Z.

    :param wrench: the clamping wrench [Fx, Fy, Fz, Mx, My, Mz] (N, N m about S)
    :param points: the support points, shape (N, 3), m: the pushes act through their middle
    :param margin: each push is this fraction of the clamping force ``|(Fx, Fy, Fz)|``
    :return: four wrenches [F, c x F] about S, shape (6,) each (none without supports)
    """
    if not len(points):
        return []
    size = margin * math.sqrt(float(wrench[:3] @ wrench[:3]))
    centre = points.mean(axis=0)
    pushes = []
    for axis in (0, 2):
        for sign in (1.0, -1.0):
            force = np.zeros(3)
            force[axis] = sign * size
            pushes.append(np.concatenate([force, np.cross(centre, force)]))
    return pushes


def _without_spin(wrench: NDArray[np.float64],
                  symmetry: 'tuple[NDArray[np.float64], NDArray[np.float64]]'
                  ) -> NDArray[np.float64]:
    """Return ``wrench`` less its moment about the symmetry axis (a pure couple along it)."""
    axis = np.asarray(symmetry[1], dtype=float)
    axis = axis / np.linalg.norm(axis)
    point = np.asarray(symmetry[0], dtype=float)
    # The moment about the axis through ``point``: (M - point x F) . axis.
    spin = float((wrench[3:] - np.cross(point, wrench[:3])) @ axis)
    return np.concatenate([wrench[:3], wrench[3:] - spin * axis])


def clamp_wrench(clamps: NDArray[np.void]) -> NDArray[np.float64]:
    """
    Return the clamping wrench of contacts: the sum of their forces and of their moments r x F.

    A contact's force is its normal force along its normal plus its friction force: the rubber
    plate of the contact link drags the part toward S by friction, the main part of its push.

    :param clamps: the clamping contacts, an array of
        :data:`~adaptive_gripper.hardware.interface.CONTACT_DTYPE` (gripper frame)
    :return: [Fx, Fy, Fz, Mx, My, Mz] in N and N m about S, shape (6,) (zeros without a
        contact)
    """
    force = clamps['normal_force'][:, None] * clamps['normal'] + clamps['friction']
    wrench = np.empty(6)
    wrench[:3] = force.sum(axis=0)
    # The sum of the moments r x F: eps_ijk r_j F_k, summed over the contacts.
    wrench[3:] = np.einsum('ijk,nj,nk->i', _LEVI_CIVITA, clamps['position'], force)
    return wrench


def symmetry_twist(point: NDArray[np.float64], axis: NDArray[np.float64]) -> NDArray[np.float64]:
    """
    Return the unit twist [v, w] of a turn about an axis (shape (6,)).

    :param point: a point of the axis [x, y, z] in m
    :param axis: its direction [x, y, z] (any nonzero length)
    """
    axis = axis / np.linalg.norm(axis)
    px, py, pz = point.tolist()
    ax, ay, az = axis.tolist()
    twist = np.array([py * az - pz * ay, pz * ax - px * az, px * ay - py * ax, ax, ay, az])
    twist /= np.linalg.norm(twist)
    return twist
