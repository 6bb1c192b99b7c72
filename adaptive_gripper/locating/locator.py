"""The observer and the stage machine together: contacts in, a LocatingState-like record out."""

from dataclasses import dataclass
from typing import Optional, Sequence

from adaptive_gripper.hardware.interface import Contact
from adaptive_gripper.locating.observer import ContactObserver, Observation, ObserverConfig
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
                 stage_config: 'StageConfig | None' = None) -> None:
        """Create the observer and the stage machine (None: their defaults)."""
        self.observer = ContactObserver(observer_config)
        self.machine = StageMachine(stage_config)

    def start(self, stamp: float) -> None:
        """Begin following a grasp at ``stamp`` (s): the machine goes to APPROACH."""
        self.machine.start(stamp)

    def update(self, stamp: float, contacts: Sequence[Contact],
               distance_to_stop: 'float | None' = None,
               external_wrench: 'NDArray[np.float64] | None' = None) -> LocatingSnapshot:
        """Observe the contacts (see :meth:`ContactObserver.observe`) and advance the stages."""
        observation = self.observer.observe(stamp, contacts, distance_to_stop, external_wrench)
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
