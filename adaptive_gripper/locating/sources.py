"""
The locating sources and how one is chosen (pure: no rclpy, no pybullet).

Two sources follow a grasp behind the same protocol (``start(stamp, part)``, ``step(state)``,
``machine``, ``part_lost(state)``, ``source``: its name) and give the same
:class:`LocatingSnapshot`:

- ``contacts``: :class:`~adaptive_gripper.locating.locator.ContactLocator`, from the part's
  sensed contacts (a simulation, a tactile gripper);
- ``model``: :class:`~adaptive_gripper.locating.model.ModelLocator`, from the motor alone.

The default follows the backend: ``contacts`` when it senses contacts, ``model`` when its
:class:`~adaptive_gripper.hardware.interface.HardwareState` has ``contacts`` None.
:class:`CompareLocator` runs both on the same samples; the grasp decides on the selected one.
"""

import math
import time
from typing import Any, Callable, Optional

from adaptive_gripper.locating.locator import ContactLocator, LocatingSnapshot
from adaptive_gripper.locating.stages import LOCATED
from adaptive_gripper.parts import PartSpec

SOURCES = ('contacts', 'model')
#: The values of the ``source`` parameter: a source, or 'auto' (by the backend's sensing).
SOURCE_CHOICES = ('auto',) + SOURCES


def default_source(senses_contacts: bool) -> str:
    """Return the source for a backend that does (``contacts``) or does not (``model``) sense."""
    return 'contacts' if senses_contacts else 'model'


def resolve_source(choice: str, senses_contacts: bool) -> str:
    """
    Return the source to run for the parameter value ``choice`` ('auto', 'contacts', 'model').

    :raises ValueError: an unknown choice, or 'contacts' on a backend that senses none
    """
    if choice not in SOURCE_CHOICES:
        raise ValueError(f"source must be one of {', '.join(SOURCE_CHOICES)}, got '{choice}'")
    if choice == 'auto':
        return default_source(senses_contacts)
    if choice == 'contacts' and not senses_contacts:
        raise ValueError('source contacts needs a backend that senses contacts; this one does '
                         'not (use model or auto)')
    return choice


def make_locator(source: str, **settings: Any) -> Any:
    """
    Return a new locator of ``source``.

    :param settings: ``observer_config``, ``stage_config`` (both sources), ``model_config``,
        ``design`` (model: the tuning, and the mechanism whose linkage it follows) and
        ``current_resolution`` (the drive's current resolution, A: the model's threshold
        floor) where not the defaults
    """
    observer, stages = settings.get('observer_config'), settings.get('stage_config')
    if source == 'contacts':
        return ContactLocator(observer, stages)
    if source == 'model':
        # Imported here: the contact source needs no linkage geometry.
        from adaptive_gripper.locating.linkage import LinkageGeometry
        from adaptive_gripper.locating.model import ModelLocator
        design = settings.get('design')
        geometry = LinkageGeometry.from_config(design) if design is not None else None
        return ModelLocator(settings.get('model_config'), stages, observer_config=observer,
                            geometry=geometry,
                            current_resolution=settings.get('current_resolution', 0.0))
    raise ValueError(f"unknown locating source '{source}': expected contacts or model")


class CompareLocator:
    """
    Run a ``shadow`` source beside the ``primary`` one on the same samples (validation).

    The grasp sees only the primary's snapshots (:meth:`step` returns them, :attr:`machine` is
    the primary's); every sample's pair is kept in :attr:`samples`, and each source's time per
    sample in :attr:`cost` (s, wall clock).
    """

    def __init__(self, primary: Any, shadow: Any) -> None:
        """Follow with ``primary``; watch ``shadow``."""
        self.primary = primary
        self.shadow = shadow
        self.samples: list[tuple[float, LocatingSnapshot, Optional[LocatingSnapshot]]] = []
        self.cost = {'primary': 0.0, 'shadow': 0.0}
        self.shadow_error = ''

    @property
    def machine(self) -> Any:
        """Return the stage machine of the primary (the history of the grasp)."""
        return self.primary.machine

    @property
    def source(self) -> str:
        """Return the source of the primary (the one the grasp decides on)."""
        return self.primary.source

    def start(self, stamp: float, part: 'PartSpec | None' = None) -> None:
        """Start both; the primary's refusal refuses the goal, the shadow's is only recorded."""
        self.primary.start(stamp, part)
        self.samples = []
        try:
            self.shadow.start(stamp, part)
        except ValueError as error:
            self.shadow_error = str(error)

    def step(self, state: Any) -> LocatingSnapshot:
        """Advance both by one sample; return the primary's snapshot."""
        begin = time.perf_counter()
        snapshot = self.primary.step(state)
        middle = time.perf_counter()
        shadow = None if self.shadow_error else self.shadow.step(state)
        end = time.perf_counter()
        self.cost['primary'] += middle - begin
        self.cost['shadow'] += end - middle
        self.samples.append((state.stamp, snapshot, shadow))
        return snapshot

    def part_lost(self, state: Any) -> bool:
        """Return the judgement of the primary."""
        return self.primary.part_lost(state)


def factory(source: str, compare: bool = False, **settings: Any) -> Callable[[], Any]:
    """
    Return a locator factory for the driver loop: ``source``, or with ``compare`` both.

    :param source: 'contacts' or 'model' (the grasp decides on it)
    :param compare: run the other source beside it (:class:`CompareLocator`)
    """
    if source not in SOURCES:
        raise ValueError(f"unknown locating source '{source}': expected contacts or model")
    other = SOURCES[1 - SOURCES.index(source)]

    def build() -> Any:
        primary = make_locator(source, **settings)
        return CompareLocator(primary, make_locator(other, **settings)) if compare else primary
    return build


def stage_agreement(samples: list) -> float:
    """
    Return the share of samples (0..1) where both sources give the same stage (nan: none).

    CLAMPED counts as LOCATED: only the contacts measure the forces that clamping is judged
    on, the model never says CLAMPED.
    """
    pairs = [(min(s.stage, LOCATED), min(t.stage, LOCATED)) for _, s, t in samples
             if t is not None]
    if not pairs:
        return math.nan
    return sum(a == b for a, b in pairs) / len(pairs)
