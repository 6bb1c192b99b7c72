"""
The parts to be located: the paper's four test parts and custom cylinders and convex prisms.

Pure computation (no rclpy, no pybullet). A part is a straight extrusion along its own axis, which
lies along the gripper's +Y (see :mod:`adaptive_gripper.hardware.interface`). Its cross-section
lives in the part frame's (u, v) plane: u across the part (along the guide, gripper +X, when the
yaw psi is 0) and v its height above the guide (gripper +Z). Prism sections are convex polygons,
counter-clockwise, normalised so that min u = min v = 0: the part rests on the guide and its
nearest point to the basing stop S is at u = 0. All lengths in m, masses in kg.

The presets follow Section 5 of the paper: the stated angles and sizes of the two
triangles do not describe one triangle each, so the height and base are kept and the triangles are
taken right-angled, lying on the base with the vertical leg at the back (away from S): the contact
link presses on the top corner, and the line of that force meets the base inside it, so the
part slides instead of tipping over its front edge. The length l = 38 mm is not given by the
paper; it is chosen inside 35 < l < 40 mm of eq. (9) so that the same parts also fit between the
walls of the rigid jaw example.
"""

from dataclasses import dataclass, field
import heapq
import math

import numpy as np
from numpy.typing import NDArray

#: Density of the plastic parts in kg/m^3 (ABS, 1.04-1.06 g/cm^3 in supplier data sheets).
PLASTIC_DENSITY = 1050.0

#: Largest accepted cross-section size and length in m (far beyond either jaw's reach).
MAX_SIZE = 0.5

#: Smallest accepted radius, length and section width and height in m: a smaller part is no
#: physical part for a hand-sized gripper (and its mass and inertia vanish in the simulation).
MIN_SIZE = 0.001

#: Most vertices a section keeps: a finer outline is simplified to this many (see make_part).
MAX_SECTION_VERTICES = 64

#: Most vertices a section may be given with.
MAX_SECTION_INPUT = 10000

#: Distance in m within which section vertices coincide, lie on the line through their
#: neighbours (dropped) or are taken as convex though slightly inside it.
SECTION_TOLERANCE = 1e-6

SHAPES = ('cylinder', 'prism')

# Part.msg shape codes (SHAPE_UNSET=0, SHAPE_CYLINDER=1, SHAPE_PRISM=2).
_SHAPE_CODES = {0: '', 1: 'cylinder', 2: 'prism'}

PRESET_LENGTH = 0.038


@dataclass(frozen=True)
class PartSpec:
    """
    A part: a cylinder or a convex prism, extruded along its axis (gripper +Y).

    :param preset: 'T1', 'T2', 'C', 'P' or '' for a custom part
    :param shape: 'cylinder' or 'prism'
    :param radius: cylinder radius in m (0 for a prism)
    :param length: length l along the axis in m
    :param section: prism section vertices (u, v) in m, shape (K, 2), counter-clockwise, convex,
        min u = min v = 0; shape (0, 2) for a cylinder
    """

    preset: str
    shape: str
    radius: float
    length: float
    section: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 2)))

    @property
    def width(self) -> float:
        """Return the section's extent along u (the guide) in m."""
        if self.shape == 'cylinder':
            return 2.0 * self.radius
        return float(np.ptp(self.section[:, 0]))

    @property
    def height(self) -> float:
        """Return the section's extent along v (above the guide) in m."""
        if self.shape == 'cylinder':
            return 2.0 * self.radius
        return float(np.ptp(self.section[:, 1]))

    @property
    def area(self) -> float:
        """Return the cross-section area in m^2."""
        if self.shape == 'cylinder':
            return math.pi * self.radius ** 2
        return polygon_area(self.section)

    @property
    def centroid(self) -> NDArray[np.float64]:
        """Return the centroid of the section, (u, v) in m, shape (2,)."""
        if self.shape == 'cylinder':
            return np.array([self.radius, self.radius])
        return polygon_centroid(self.section)

    def mass(self, density: float = PLASTIC_DENSITY) -> float:
        """Return the mass in kg of the part made of a material of ``density`` kg/m^3."""
        return density * self.area * self.length

    def polygon(self, sides: int = 32) -> NDArray[np.float64]:
        """
        Return the outline of the cross-section: convex, vertices (u, v) in m, shape (K, 2).

        A cylinder becomes a regular polygon of ``sides`` sides resting on one of its sides (so a
        simulated cylinder lies on a narrow flat, as a real one on its line contact).
        """
        if self.shape == 'prism':
            return self.section.copy()
        angles = -math.pi / 2 + math.pi / sides + 2.0 * math.pi * np.arange(sides) / sides
        circumradius = self.radius / math.cos(math.pi / sides)
        points = circumradius * np.column_stack([np.cos(angles), np.sin(angles)])
        return points - points.min(axis=0)


def same_part(first: 'PartSpec | None', second: 'PartSpec | None') -> bool:
    """Return whether two part specs describe the same part (same preset, shape and sizes)."""
    if first is None or second is None:
        return first is second
    return (first.preset == second.preset and first.shape == second.shape
            and first.radius == second.radius and first.length == second.length
            and np.array_equal(first.section, second.section))


def polygon_area(section: NDArray[np.float64]) -> float:
    """Return the signed area (m^2, positive counter-clockwise) of a polygon (K, 2) in m."""
    u, v = section[:, 0], section[:, 1]
    return 0.5 * float(np.sum(u * np.roll(v, -1) - np.roll(u, -1) * v))


def polygon_centroid(section: NDArray[np.float64]) -> NDArray[np.float64]:
    """Return the centroid (u, v) in m of a polygon (K, 2) in m."""
    u, v = section[:, 0], section[:, 1]
    cross = u * np.roll(v, -1) - np.roll(u, -1) * v
    area = 0.5 * np.sum(cross)
    cu = np.sum((u + np.roll(u, -1)) * cross) / (6.0 * area)
    cv = np.sum((v + np.roll(v, -1)) * cross) / (6.0 * area)
    return np.array([cu, cv])


def section_inertia(section: NDArray[np.float64]) -> NDArray[np.float64]:
    """
    Return the second moments of area of a polygon about its centroid.

    :param section: counter-clockwise polygon (u, v) in m, shape (K, 2)
    :return: [I_uu, I_vv, I_uv] in m^4 (I_uu = integral of v^2, I_vv of u^2, I_uv of u v)
    """
    points = section - polygon_centroid(section)
    u, v = points[:, 0], points[:, 1]
    un, vn = np.roll(u, -1), np.roll(v, -1)
    cross = u * vn - un * v
    i_uu = np.sum((v ** 2 + v * vn + vn ** 2) * cross) / 12.0
    i_vv = np.sum((u ** 2 + u * un + un ** 2) * cross) / 12.0
    i_uv = np.sum((u * vn + 2 * u * v + 2 * un * vn + un * v) * cross) / 24.0
    return np.array([i_uu, i_vv, i_uv])


def _validate_section(section: 'NDArray[np.float64] | list') -> NDArray[np.float64]:
    """
    Return a section as a counter-clockwise convex polygon of at most MAX_SECTION_VERTICES.

    The outline must be simple (it winds once: a pentagram or a square listed twice is refused)
    and convex within SECTION_TOLERANCE, each corner listed once. Vertices within
    SECTION_TOLERANCE of the line through their neighbours (collinear ones, a finely sampled
    arc) are dropped, then, while more than MAX_SECTION_VERTICES remain, the vertex nearest to
    the chord of its neighbours, so that a 1000-point round prism becomes a 64-gon inscribed in
    it (its area 0.2 % smaller).

    :raises ValueError: naming the offending vertex or size
    """
    points = np.asarray(section, dtype=float)
    if points.ndim != 2 or points.shape[1] != 2:
        raise ValueError(f'section must be a list of (u, v) vertices, got shape {points.shape}')
    if len(points) < 3:
        raise ValueError(f'section needs at least 3 vertices, got {len(points)}')
    if len(points) > MAX_SECTION_INPUT:
        raise ValueError(f'section has {len(points)} vertices, more than {MAX_SECTION_INPUT}')
    if not np.all(np.isfinite(points)):
        bad = int(np.argmin(np.isfinite(points).all(axis=1)))
        raise ValueError(f'section has a non-finite vertex coordinate (vertex {bad})')
    size = float(np.max(np.ptp(points, axis=0)))
    if size > MAX_SIZE:
        raise ValueError(f'section is {size:.3f} m across, larger than {MAX_SIZE} m')
    order = np.arange(len(points))
    area = polygon_area(points)
    if abs(area) < 1e-8:
        raise ValueError(f'section encloses no area ({abs(area):.3g} m^2): degenerate polygon')
    if area < 0:
        points, order = points[::-1], order[::-1]
    edges = np.roll(points, -1, axis=0) - points
    short = np.linalg.norm(edges, axis=1) < SECTION_TOLERANCE
    if short.any():
        first = int(np.argmax(short))
        pair = sorted((int(order[first]), int(order[(first + 1) % len(points)])))
        raise ValueError(f'section vertices {pair[0]} and {pair[1]} coincide: list each '
                         'corner once')
    turns = np.arctan2(_cross(np.roll(edges, 1, axis=0), edges),
                       np.sum(np.roll(edges, 1, axis=0) * edges, axis=1))
    windings = float(np.sum(turns)) / (2.0 * math.pi)
    if abs(windings - 1.0) > 1e-6:
        raise ValueError(f'section is not simple: its outline winds {windings:.3g} times '
                         'around (self-intersecting, or listed more than once)')
    bulges = _bulges(points)
    if bulges.min() < -SECTION_TOLERANCE:
        bad = int(order[int(np.argmin(bulges))])
        raise ValueError(f'section is not convex (vertex {bad} turns the wrong way)')
    points = _simplify(points)
    points = points - points.min(axis=0)
    for name, extent in zip(('wide', 'high'), points.max(axis=0)):
        if extent < MIN_SIZE:
            raise ValueError(f'section is {extent * 1e3:.3g} mm {name}, less than '
                             f'{MIN_SIZE * 1e3:g} mm')
    return points


def _cross(first: NDArray[np.float64], second: NDArray[np.float64]) -> NDArray[np.float64]:
    """Return the z components of the cross products of 2D vectors, shape (K,)."""
    return first[:, 0] * second[:, 1] - first[:, 1] * second[:, 0]


def _bulges(points: NDArray[np.float64]) -> NDArray[np.float64]:
    """Return each vertex's distance outside the chord of its neighbours, m (< 0: concave)."""
    before, after = np.roll(points, 1, axis=0), np.roll(points, -1, axis=0)
    chords = after - before
    lengths = np.linalg.norm(chords, axis=1)
    # A chord of zero length means the outline turns back on itself: as concave as it gets.
    return np.where(lengths > 0.0, _cross(points - before, chords) / np.maximum(lengths, 1e-300),
                    -np.inf)


def _simplify(points: NDArray[np.float64]) -> NDArray[np.float64]:
    """Drop the flattest vertices of a convex polygon (see :func:`_validate_section`)."""
    count = len(points)
    before = [(index - 1) % count for index in range(count)]
    after = [(index + 1) % count for index in range(count)]
    alive = [True] * count

    def bulge(index: int) -> float:
        (pu, pv), (u, v), (nu, nv) = points[before[index]], points[index], points[after[index]]
        chord = math.hypot(nu - pu, nv - pv)
        return ((u - pu) * (nv - pv) - (v - pv) * (nu - pu)) / chord if chord > 0.0 else 0.0

    heap = [(bulge(index), index) for index in range(count)]
    heapq.heapify(heap)
    while heap and count > 3:
        value, index = heapq.heappop(heap)
        if not alive[index] or value != bulge(index):
            continue  # removed, or a stale entry from before a neighbour was dropped
        if value > SECTION_TOLERANCE and count <= MAX_SECTION_VERTICES:
            break
        alive[index] = False
        count -= 1
        left, right = before[index], after[index]
        after[left], before[right] = right, left
        heapq.heappush(heap, (bulge(left), left))
        heapq.heappush(heap, (bulge(right), right))
    return points[np.array(alive)]


def _validate_positive(name: str, value: float) -> float:
    value = float(value)
    if not math.isfinite(value) or value <= 0.0:
        raise ValueError(f'{name} must be a positive finite length in m, got {value}')
    if not MIN_SIZE <= value <= MAX_SIZE:
        raise ValueError(f'{name} = {value:g} m is outside [{MIN_SIZE:g}, {MAX_SIZE:g}] m')
    return value


def _pentagon(height: float) -> NDArray[np.float64]:
    """Return a regular pentagon of ``height`` (flat side to opposite vertex), on a flat side."""
    circumradius = height / (1.0 + math.cos(math.pi / 5))
    angles = -math.pi / 2 + math.pi / 5 + 2.0 * math.pi * np.arange(5) / 5
    points = circumradius * np.column_stack([np.cos(angles), np.sin(angles)])
    return points - points.min(axis=0)


def _right_triangle(base: float, height: float) -> NDArray[np.float64]:
    """Right triangle: the base on the guide, the vertical leg at the back (u = base)."""
    return np.array([[0.0, 0.0], [base, 0.0], [base, height]])


PRESETS: dict[str, PartSpec] = {
    'T1': PartSpec('T1', 'prism', 0.0, PRESET_LENGTH, _right_triangle(0.050, 0.044)),
    'T2': PartSpec('T2', 'prism', 0.0, PRESET_LENGTH, _right_triangle(0.050, 0.025)),
    'C': PartSpec('C', 'cylinder', 0.025, PRESET_LENGTH),
    'P': PartSpec('P', 'prism', 0.0, PRESET_LENGTH, _pentagon(0.047)),
}


def _lookup(name: str) -> PartSpec:
    try:
        return PRESETS[name]
    except KeyError:
        raise ValueError(f'unknown part preset {name!r}: expected one of '
                         f'{", ".join(PRESETS)}') from None


def preset(name: str) -> PartSpec:
    """Return the preset part ``name`` ('T1', 'T2', 'C' or 'P'; ValueError otherwise)."""
    return _lookup(name)


def make_part(preset: str = '', shape: 'str | int' = '', radius: float = 0.0,
              length: float = 0.0, section: 'NDArray[np.float64] | list | None' = None
              ) -> PartSpec:
    """
    Build and validate a part, as the fields of Part.msg describe it.

    A preset supplies the defaults; a non-zero ``radius`` or ``length`` or a non-empty ``section``
    overrides the preset's value (a radius only for a cylinder, a section only for a prism).
    Without a preset, ``shape`` is required with its dimensions.

    :param preset: 'T1', 'T2', 'C', 'P' or ''
    :param shape: 'cylinder', 'prism', '' or Part.msg's code (0 unset, 1 cylinder, 2 prism)
    Sizes are finite and within [MIN_SIZE, MAX_SIZE] (1 mm to 0.5 m): the radius, the length,
    and a section's width and height. A section is a simple convex polygon, each corner listed
    once (3 to MAX_SECTION_INPUT vertices); collinear vertices are dropped and a finer outline
    (a round prism of 100 or 1000 points) is simplified to at most MAX_SECTION_VERTICES (64)
    vertices inscribed in it.

    :param radius: cylinder radius in m (0: unset)
    :param length: length along the axis in m (0: unset, i.e. the presets' 38 mm)
    :param section: prism section vertices (u, v) in m, shape (K, 2), convex (either orientation)
    :return: the validated part
    :raises ValueError: naming the offending field
    """
    if isinstance(shape, (int, np.integer)) and not isinstance(shape, bool):
        if int(shape) not in _SHAPE_CODES:
            raise ValueError(f'shape code {shape} is not one of 0 (unset), 1 (cylinder), '
                             '2 (prism)')
        shape = _SHAPE_CODES[int(shape)]
    if shape not in ('',) + SHAPES:
        raise ValueError(f'shape {shape!r} is not one of "cylinder", "prism"')
    has_section = section is not None and len(section) > 0
    if preset:
        base = _lookup(preset)
        if shape and shape != base.shape:
            raise ValueError(f'shape {shape!r} contradicts preset {preset} (a {base.shape})')
        shape = base.shape
    elif not shape:
        raise ValueError('a custom part (empty preset) needs a shape: cylinder or prism')
    else:
        base = None
    if shape == 'cylinder':
        if has_section:
            raise ValueError('section is given for a cylinder: it applies to prisms only')
        if radius:
            radius = _validate_positive('radius', radius)
        elif base is not None:
            radius = base.radius
        else:
            raise ValueError('a custom cylinder needs a positive radius')
        points = np.zeros((0, 2))
    else:
        if radius:
            raise ValueError('radius is given for a prism: it applies to cylinders only')
        if has_section:
            points = _validate_section(section)
        elif base is not None:
            points = base.section
        else:
            raise ValueError('a custom prism needs a section of at least 3 vertices')
        radius = 0.0
    length = _validate_positive('length', length) if length else PRESET_LENGTH
    return PartSpec(preset, shape, float(radius), float(length), points)
