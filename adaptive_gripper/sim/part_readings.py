"""
What a simulation can tell of the part in its gripper: its pose, hull, gap and the truth at S.

:class:`PartProbe` answers the sim-only questions a real drive cannot (simulated runs report
them, tests and validations check the locating state against them; no locating source or
executor reads them). A :class:`~adaptive_gripper.sim.backend.SimulatedGripper` makes one for
each part it places (:attr:`~adaptive_gripper.sim.backend.SimulatedGripper.probe`); it reads the
placed part's body (:class:`~adaptive_gripper.sim.part.PlacedPart`) and the engine's contacts,
and changes nothing.
"""

from adaptive_gripper.parts import PartSpec
from adaptive_gripper.sim.part import PlacedPart
from adaptive_gripper.sim.quiet import BulletClient
import numpy as np
from numpy.typing import NDArray


class PartProbe:
    """
    The readings of one placed part (sim-only).

    :param client: the pybullet client it lies in
    :param placed: the part's body
    :param surface_of: (body id, link index) -> the gripper surface's name, as the scene has it
    :param tolerance: a gap up to this counts as touching, m (the simulation's)
    """

    def __init__(self, client: BulletClient, placed: PlacedPart, surface_of: dict,
                 tolerance: float) -> None:
        """Probe ``placed``."""
        self._client = client
        self._placed = placed
        self._surface_of = surface_of
        self._tolerance = tolerance

    @property
    def part(self) -> PartSpec:
        """Return the part's description."""
        return self._placed.spec

    @property
    def body(self) -> int:
        """Return the part's pybullet body id."""
        return self._placed.body

    def pose(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Return the part's centre of mass [x, y, z] (m) and its orientation [x, y, z, w]."""
        return self._placed.pose()

    def vertices(self) -> NDArray[np.float64]:
        """Return the part's hull vertices in the gripper frame, m, shape (V, 3)."""
        return self._placed.vertices()

    def symmetry(self) -> 'tuple[NDArray[np.float64], NDArray[np.float64]] | None':
        """Return a cylinder's axis (a point in m, a unit direction) in the gripper frame."""
        return self._placed.symmetry()

    def gap(self) -> float:
        """Return a, the gap between the part's nearest point and the stop face x = 0, m."""
        return self._placed.gap()

    def stop_truth(self) -> tuple[bool, float]:
        """
        Return the simulator's truth about the part and the stop S (validation only).

        :return: (whether the engine has the part's collision shape touching S; the gap between
            that shape and S, m, which is the outline's gap less the hull margin it collides
            with, 0 with true_size)
        """
        placed = self._placed
        return self._touches('stop'), placed.gap() - placed.outside

    def wall_truth(self) -> tuple[bool, float]:
        """
        Return the simulator's truth about the part and the wall its end face was placed on.

        :return: (whether the engine has the part's collision shape touching the wall; the gap
            between that shape and the wall, m, as :meth:`stop_truth` measures it)
        """
        placed = self._placed
        gap = float(placed.vertices()[:, 1].min()) - placed.wall_y - placed.outside
        return self._touches('wall'), gap

    def _touches(self, surface: str) -> bool:
        """Whether the engine has the part's collision shape touching the named surface."""
        return any(self._surface_of.get((point[2], point[4])) == surface
                   and point[8] <= self._tolerance
                   for point in self._client.getContactPoints(bodyA=self._placed.body))
