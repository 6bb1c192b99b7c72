"""
The observer and the stage machine together: contacts in, a LocatingState-like record out.

The locator sees what a tactile gripper would sense, and what the goal says: the contacts on the
part, and the part's shape and size (:meth:`ContactLocator.start`). It is told nothing else of
the part: its gap to the stop is estimated from the contacts (:func:`contact_gap`), and a
cylinder's axis, the one motion that leaves it where it is, from its radius (a cylinder on the
stop has its axis at x = z = R, along +Y).

Every sample is judged on its own contacts: what the part touches at that moment. A physics
engine (and a tactile sensor) reports a face contact as a few points that come and go from one
sample to the next, and a part rocking under the clamp shows only an edge for a while. A support
the part no longer touches never counts: a part that has tipped off a support is not located,
however recently it rested on it. The stage machine's hysteresis
(:class:`~adaptive_gripper.locating.stages.StageConfig`) rides over the flicker: a stage is
entered once its condition has held for ``confirm_time`` and left once it has been lost for
``drop_time``; the rank and the supports of a snapshot are always its own sample's, and a grasp
answers success only on samples located by their own contacts.
"""

from dataclasses import dataclass
import math
from typing import Any, Iterable, Optional

from adaptive_gripper.hardware.interface import Contact, contact_array
from adaptive_gripper.locating.observer import ContactObserver, Observation, ObserverConfig
from adaptive_gripper.locating.stages import stage_name, StageConfig, StageMachine
from adaptive_gripper.parts import PartSpec, polygon_centroid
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
    :param observation: the full observation behind it (for a model: of the supports it placed)
    :param model_residual: the model source's measured minus predicted stop angle, rad (nan:
        not felt yet, or the contact source)
    :param evidence: what the source's answer about S rests on: '' (nothing yet), 'contacts' (a
        sensed contact on S), and for the model 'load_step', 'stop_switch', 'stopped_short',
        'stroke_end', 'other_part' (:attr:`~adaptive_gripper.locating.model.ModelLocator.
        evidence`; docs/CONTRACT.md)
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
    model_residual: float = math.nan
    evidence: str = ''


def snapshot_of(stamp: float, stage: int, observation: Observation, source: str = 'contacts',
                model_residual: float = math.nan, evidence: 'str | None' = None
                ) -> LocatingSnapshot:
    """
    Return the snapshot of an observation at ``stamp`` (s) in ``stage``.

    :param evidence: see :class:`LocatingSnapshot` (None: 'contacts' when the observation has
        the part on S, else '')
    """
    reactions = observation.reactions if observation.reactions is not None else np.zeros(0)
    return LocatingSnapshot(
        stamp=float(stamp), stage=stage, stage_name=stage_name(stage), rank=observation.rank,
        dof=observation.dof, determinant=observation.determinant,
        condition_number=observation.condition_number, free_motions=observation.free_motions,
        reactions=reactions, reactions_positive=observation.reactions_positive,
        distance_to_stop=observation.distance_to_stop, contact_count=observation.contact_count,
        source=source, observation=observation, model_residual=model_residual,
        evidence=evidence if evidence is not None else
        ('contacts' if observation.on_stop else ''))


#: A prism section whose vertices lie within this fraction of one circle's radius is round.
ROUND_TOLERANCE = 0.02


#: Guide contacts spanning the resting face's width less this (m) show the whole face.
FACE_TOLERANCE = 0.003
#: A gap estimate from contacts at one end of the face is kept only within this (m) of the
#: last one: more is the other end (a jump by the face's width), not a slide ...
GAP_JUMP = 0.003
#: ... and only when it is at most this (m) farther from S than the last one: the drive pushes
#: the part toward S, so a gap that grows is the wrong end drifting, not the part.
GAP_RISE = 0.0005


def contact_gap(contacts: 'Iterable[Contact] | NDArray[np.void]', setback: float = 0.0,
                centred: bool = False, base: float = 0.0,
                previous: float = math.nan) -> float:
    """
    Estimate a, the part's gap to the stop S, from its contacts (m; nan while unknown).

    0 while the part touches the stop. Else from the part's contacts with the guide, less
    ``setback``, how far behind the part's nearest point they start (from the goal's shape, see
    :func:`guide_setback`): for a round part (``centred``) the middle of their extent along x (it
    touches the guide under its axis, on a line or a narrow flat); for a prism of known face
    width ``base`` (:func:`guide_base`) their smallest x once they span the whole face (within
    :data:`FACE_TOLERANCE`). A prism rocking as it is dragged lifts one end of its face for an
    instant: contacts at one end only cannot say which end they are, so the estimate is the end
    nearer the ``previous`` one, and only within :data:`GAP_JUMP` of it (and no more than
    :data:`GAP_RISE` farther from S); without a previous estimate, or farther, it is unknown
    (nan), never a jump by the face's width. A part of
    unknown shape (``base`` 0): their smallest x, an upper bound of the gap. Contacts with the
    wall are not used: they lie anywhere on the part's end face.

    :param contacts: an array of :data:`~adaptive_gripper.hardware.interface.CONTACT_DTYPE`
        (or :class:`Contact` s)
    """
    contacts = contact_array(contacts)
    bodies = contacts['body']
    if (bodies == 'stop').any():
        return 0.0
    xs = contacts['position'][bodies == 'guide', 0]
    if not len(xs):
        return math.nan
    low, high = float(xs.min()), float(xs.max())
    if centred:
        return max(0.0, 0.5 * (low + high) - setback)
    near = max(0.0, low - setback)
    if base <= 0.0 or high - low >= base - FACE_TOLERANCE:
        return near
    if not math.isfinite(previous):
        return math.nan
    far = max(0.0, high - base - setback)
    best = near if abs(near - previous) <= abs(far - previous) else far
    return best if -GAP_JUMP <= best - previous <= GAP_RISE else math.nan


def resting_face(section: NDArray[np.float64]) -> tuple[float, float]:
    """Return where along X the lowest face of a section begins and ends, m (u of its ends)."""
    section = np.asarray(section, dtype=float)
    lowest = section[section[:, 1] <= section[:, 1].min() + 1e-6, 0]
    return float(lowest.min()), float(lowest.max())


def guide_base(part: 'PartSpec | None') -> float:
    """
    Return the width along X of the face a prism rests on the guide with, m (0: not a prism).

    The part's lowest edge of its section as spawned; 0 for a round part (it touches the guide
    on a line) or an unknown one.
    """
    if part is None or part_symmetry(part) is not None:
        return 0.0
    start, end = resting_face(part.section)
    return end - start


def guide_setback(part: 'PartSpec | None') -> float:
    """
    Return how far along X the part's contact with the guide starts behind its nearest point, m.

    A cylinder touches the guide under its axis (R behind its nearest point); a prism resting on
    the face it is spawned on (its lowest edge) touches it from that face's nearest vertex. 0 for
    an unknown part.
    """
    if part is None:
        return 0.0
    symmetry = part_symmetry(part)
    if symmetry is not None:
        return float(symmetry[0][0])
    return resting_face(part.section)[0] - float(np.min(np.asarray(part.section)[:, 0]))


def part_symmetry(part: 'PartSpec | None'
                  ) -> 'tuple[NDArray[np.float64], NDArray[np.float64]] | None':
    """
    Return the symmetry axis of a part resting on the guide against the stop, from its goal.

    :param part: the goal's part (None: unknown)
    :return: (a point [x, y, z] in m, a unit direction) of a cylinder's axis when it lies on the
        guide against the stop S (x = z = R, along +Y), also for a prism whose section is round
        (see ROUND_TOLERANCE); None for any other prism or an unknown part
    """
    if part is None:
        return None
    if part.shape == 'cylinder':
        radius = float(part.radius)
    else:
        # A round prism (vertices within ROUND_TOLERANCE of one circle) turns like a cylinder.
        section = np.asarray(part.section, dtype=float)
        distances = np.linalg.norm(section - polygon_centroid(section), axis=1)
        spread = distances.max() - distances.min()
        if len(section) < 8 or spread > ROUND_TOLERANCE * distances.max():
            return None
        radius = float(distances.mean())
    return np.array([radius, 0.0, radius]), np.array([0.0, 1.0, 0.0])


class ContactLocator:
    """Follow the locating process of one grasp from the part's contacts."""

    #: The source its snapshots name.
    source = 'contacts'

    def __init__(self, observer_config: 'ObserverConfig | None' = None,
                 stage_config: 'StageConfig | None' = None) -> None:
        """Create the observer and the stage machine (None: their defaults)."""
        self.observer = ContactObserver(observer_config)
        self.machine = StageMachine(stage_config)
        self._symmetry: 'tuple[NDArray[np.float64], NDArray[np.float64]] | None' = None
        self._setback = 0.0
        self._base = 0.0
        self._gap = math.nan

    def start(self, stamp: float, part: 'PartSpec | None' = None) -> None:
        """
        Begin following a grasp at ``stamp`` (s): the machine goes to APPROACH.

        :param part: the goal's part: its shape and size (a cylinder's free turn about its own
            axis leaves it located); None: unknown
        """
        self.machine.start(stamp)
        self._symmetry = part_symmetry(part)
        self._setback = guide_setback(part)
        self._base = guide_base(part)
        self._gap = math.nan

    def part_lost(self, state: Any) -> bool:
        """Whether a held part is gone: no contact with it any more."""
        return state.contacts is None or not len(state.contacts)

    def step(self, state: Any) -> LocatingSnapshot:
        """
        Advance by one control sample of the hardware (what the driver loop calls).

        :param state: a :class:`~adaptive_gripper.hardware.interface.HardwareState`; this
            source reads its ``stamp`` and ``contacts``
        """
        return self.update(state.stamp, state.contacts)

    def update(self, stamp: float, contacts: 'Iterable[Contact] | NDArray[np.void] | None'
               ) -> LocatingSnapshot:
        """
        Observe the contacts (see :meth:`ContactObserver.observe`) and advance the stages.

        :param stamp: time of the contacts, s
        :param contacts: the part's contacts in the gripper frame, an array of
            :data:`~adaptive_gripper.hardware.interface.CONTACT_DTYPE` (or :class:`Contact` s;
            None: the backend senses none, as no contact)
        """
        contacts = contact_array(contacts)
        gap = contact_gap(contacts, self._setback, self._symmetry is not None, self._base,
                          self._gap)
        if math.isfinite(gap):
            self._gap = gap
        observation = self.observer.observe(stamp, contacts, gap, symmetry=self._symmetry)
        stage = self.machine.update(stamp, observation)
        return snapshot_of(stamp, stage, observation)
