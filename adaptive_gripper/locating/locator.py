"""
The observer and the stage machine together: contacts in, a LocatingState-like record out.

A physics engine (and a tactile sensor) reports a face contact as a few points that come and
go from one sample to the next (pybullet keeps at most four per pair of bodies, and a part
rocking under the clamp shows only an edge for a while). The locator therefore keeps the
supports of the last ``memory`` seconds and analyses them with the new ones, each earlier
support moved along the guide (X) by as much as the part has moved since (the change of its gap
to the stop): a support the part rests on stays a support while it is still there. A surface
that no longer touches the part at all is forgotten at once, and the clamping contacts are
always the present ones (their forces make the clamping wrench).
"""

from dataclasses import dataclass
import math
from typing import Optional, Sequence

from adaptive_gripper.hardware.interface import Contact
from adaptive_gripper.locating.observer import (cluster_contacts, ContactObserver, Observation,
                                                ObserverConfig)
from adaptive_gripper.locating.stages import stage_name, StageConfig, StageMachine
import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class LocatingSnapshot:
    """
    The fields of the contract's LocatingState (without the header), SI units.

    :param stamp: time in s
    :param stage: stage constant (see :mod:`adaptive_gripper.locating.stages`)
    :param stage_name: its name
    :param rank: rank of the support matrix
    :param dof: 6 - rank
    :param determinant: det R_d (0 unless six supports)
    :param condition_number: sigma_1 / sigma_6 of R_d
    :param free_motions: shape (dof, 6), rows [vx, vy, vz, wx, wy, wz]
    :param reactions: support reactions in N, shape (N,) (empty when nothing clamps)
    :param reactions_positive: every reaction positive under the clamping wrench
    :param distance_to_stop: a in m
    :param contact_count: merged contacts on the part
    :param source: 'contacts' or 'model'
    :param observation: the full observation behind it (None for a model)
    """

    stamp: float
    stage: int
    stage_name: str
    rank: int
    dof: int
    determinant: float
    condition_number: float
    free_motions: NDArray[np.float64]
    reactions: NDArray[np.float64]
    reactions_positive: bool
    distance_to_stop: float
    contact_count: int
    source: str = 'contacts'
    observation: Optional[Observation] = None


class ContactLocator:
    """Follow the locating process of one grasp from the part's contacts."""

    def __init__(self, observer_config: 'ObserverConfig | None' = None,
                 stage_config: 'StageConfig | None' = None, memory: float = 0.2,
                 memory_distance: float = 0.003) -> None:
        """
        Create the observer and the stage machine (None: their defaults).

        :param memory: how long contacts are kept, s (0: not at all)
        :param memory_distance: contacts are forgotten when the part's gap to the stop jumps
            by more than this between two samples (a knock, not a slide), m
        """
        if not (math.isfinite(memory) and memory >= 0):
            raise ValueError(f'memory must be a non-negative time in s, got {memory}')
        if not (math.isfinite(memory_distance) and memory_distance > 0):
            raise ValueError(f'memory_distance must be positive, got {memory_distance}')
        self.observer = ContactObserver(observer_config)
        self.machine = StageMachine(stage_config)
        self.memory = memory
        self.memory_distance = memory_distance
        self._recent: list[tuple[float, Contact]] = []
        self._recent_gap = math.nan

    def start(self, stamp: float) -> None:
        """Begin following a grasp at ``stamp`` (s): the machine goes to APPROACH."""
        self.machine.start(stamp)
        self._recent = []
        self._recent_gap = math.nan

    def _remembered(self, stamp: float, contacts: Sequence[Contact],
                    gap: 'float | None') -> list[Contact]:
        """Return the contacts now plus the supports of the recent past, moved with the part."""
        if gap is None:
            gap = self.observer.observe(stamp, contacts).distance_to_stop
        config = self.observer.config
        supports = [c for c in contacts if c.body in config.support_bodies]
        present = {c.body for c in supports}
        last_gap, kept = self._recent_gap, self._recent
        if not (math.isfinite(gap) and math.isfinite(last_gap)
                and abs(gap - last_gap) <= self.memory_distance):
            kept = []
        shift = np.array([gap - last_gap, 0.0, 0.0]) if kept else np.zeros(3)
        old = [(t, Contact(c.body, c.position + shift, c.normal, c.normal_force))
               for t, c in kept if t >= stamp - self.memory and c.body in present]
        # The newest first: a cluster takes the time of its newest member, its seed.
        old.sort(key=lambda entry: -entry[0])
        stamps = [stamp] * len(supports) + [t for t, _ in old]
        merged, seeds = cluster_contacts(supports + [c for _, c in old],
                                         config.cluster_distance, config.cluster_angle)
        self._recent = [(stamps[seed], c) for c, seed in zip(merged, seeds)]
        self._recent_gap = gap
        return [c for c in contacts if c.body not in config.support_bodies] + merged

    def update(self, stamp: float, contacts: Sequence[Contact],
               distance_to_stop: 'float | None' = None,
               external_wrench: 'NDArray[np.float64] | None' = None,
               symmetry: 'tuple[NDArray[np.float64], NDArray[np.float64]] | None' = None
               ) -> LocatingSnapshot:
        """Observe the contacts (see :meth:`ContactObserver.observe`) and advance the stages."""
        remembered = self._remembered(stamp, contacts, distance_to_stop)
        observation = self.observer.observe(stamp, remembered, distance_to_stop,
                                            external_wrench, symmetry)
        stage = self.machine.update(stamp, observation)
        reactions = (observation.reactions if observation.reactions is not None
                     else np.zeros(0))
        return LocatingSnapshot(
            stamp=float(stamp), stage=stage, stage_name=stage_name(stage),
            rank=observation.rank, dof=observation.dof, determinant=observation.determinant,
            condition_number=observation.condition_number,
            free_motions=observation.free_motions, reactions=reactions,
            reactions_positive=observation.reactions_positive,
            distance_to_stop=observation.distance_to_stop,
            contact_count=observation.contact_count, observation=observation)
