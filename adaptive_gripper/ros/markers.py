"""
The locating state as RViz / Foxglove markers: supports as lines, forces, free motions, stage.

No rclpy here (messages are plain Python classes), so this is unit-tested without a context.
Everything is in the gripper frame (origin at the basing stop S), SI units. Namespaces:

- ``supports``: each support as its Plücker line, a segment of ``SUPPORT_HALF_LENGTH`` each side
  of the contact point along the direction of its action on the part; coloured by surface
  (guide blue, wall green, stop red, anything else grey);
- ``forces``: the contact normals as arrows from the point, ``FORCE_SCALE`` m per N;
- ``free_motions``: a translation as an arrow from the supports' centroid along it; a rotation
  (or screw) as a line along its axis with a sphere on the axis point nearest the centroid;
- ``stage``: the stage name and rank as text above the part.
"""

from typing import Any, Sequence

from builtin_interfaces.msg import Duration
from geometry_msgs.msg import Point, Vector3
import numpy as np
from numpy.typing import NDArray
from std_msgs.msg import ColorRGBA, Header
from visualization_msgs.msg import Marker, MarkerArray

SUPPORT_HALF_LENGTH = 0.02
FORCE_SCALE = 0.002
MOTION_LENGTH = 0.03
COLOURS = {'guide': (0.2, 0.4, 1.0), 'wall': (0.2, 0.8, 0.3), 'stop': (1.0, 0.2, 0.2)}
OTHER = (0.6, 0.6, 0.6)
# Markers are replaced every sample; a stale one disappears on its own after this long, s.
LIFETIME = 1.0


def _point(values: Sequence[float]) -> Point:
    x, y, z = (float(value) for value in values)
    return Point(x=x, y=y, z=z)


def _colour(rgb: Sequence[float], alpha: float = 1.0) -> ColorRGBA:
    r, g, b = rgb
    return ColorRGBA(r=float(r), g=float(g), b=float(b), a=float(alpha))


def _marker(header: Header, namespace: str, ident: int, kind: int) -> Marker:
    return Marker(header=header, ns=namespace, id=ident, type=kind, action=Marker.ADD,
                  lifetime=Duration(sec=int(LIFETIME), nanosec=0))


def support_markers(header: Header, bodies: Sequence[str], points: NDArray[np.float64],
                    directions: NDArray[np.float64],
                    forces: 'Sequence[float] | None' = None) -> list[Marker]:
    """
    Return the supports as line segments (one LINE_LIST) and, with forces, their normals.

    :param bodies: the surface of each support, length N
    :param points: support points in m, shape (N, 3)
    :param directions: unit directions of the supports' action on the part, shape (N, 3)
    :param forces: normal forces in N, length N (None: no force arrows)
    """
    lines = _marker(header, 'supports', 0, Marker.LINE_LIST)
    lines.scale = Vector3(x=0.0015)
    lines.pose.orientation.w = 1.0
    markers = [lines]
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    directions = np.asarray(directions, dtype=float).reshape(-1, 3)
    for index, (body, point, direction) in enumerate(zip(bodies, points, directions)):
        colour = _colour(COLOURS.get(body, OTHER))
        for end in (point - SUPPORT_HALF_LENGTH * direction,
                    point + SUPPORT_HALF_LENGTH * direction):
            lines.points.append(_point(end))
            lines.colors.append(colour)
        if forces is not None:
            arrow = _marker(header, 'forces', index, Marker.ARROW)
            arrow.points = [_point(point), _point(point + FORCE_SCALE * forces[index] * direction)]
            arrow.scale = Vector3(x=0.001, y=0.002, z=0.003)
            arrow.color = colour
            arrow.pose.orientation.w = 1.0
            markers.append(arrow)
    return markers


def motion_markers(header: Header, motions: NDArray[np.float64],
                   centre: NDArray[np.float64]) -> list[Marker]:
    """
    Return the free motions: a translation as an arrow, a rotation as its axis.

    :param motions: unit twists, shape (K, 6), rows [vx, vy, vz, wx, wy, wz]
    :param centre: where translations start and next to which axes are drawn, m, shape (3,)
    """
    markers = []
    centre = np.asarray(centre, dtype=float)
    for index, motion in enumerate(np.asarray(motions, dtype=float).reshape(-1, 6)):
        v, w = motion[:3], motion[3:]
        norm = float(np.linalg.norm(w))
        marker = _marker(header, 'free_motions', index, Marker.ARROW)
        marker.color = _colour((1.0, 0.6, 0.0))
        marker.pose.orientation.w = 1.0
        if norm < 1e-6:
            marker.points = [_point(centre),
                             _point(centre + MOTION_LENGTH * v / np.linalg.norm(v))]
            marker.scale = Vector3(x=0.002, y=0.004, z=0.006)
        else:
            axis = w / norm
            # The axis point of the twist nearest the centre: w x v / |w|^2 lies on the axis.
            on_axis = np.cross(w, v) / norm ** 2
            nearest = on_axis + np.dot(centre - on_axis, axis) * axis
            marker.type = Marker.LINE_LIST
            marker.points = [_point(nearest - MOTION_LENGTH * axis),
                             _point(nearest + MOTION_LENGTH * axis)]
            marker.scale = Vector3(x=0.001)
            pivot = _marker(header, 'free_motions', 100 + index, Marker.SPHERE)
            pivot.pose.position = _point(nearest)
            pivot.pose.orientation.w = 1.0
            pivot.scale = Vector3(x=0.004, y=0.004, z=0.004)
            pivot.color = marker.color
            markers.append(pivot)
        markers.append(marker)
    return markers


def locating_markers(snapshot: Any, header: Header) -> MarkerArray:
    """
    Return the markers of a locating snapshot (see the module docstring).

    :param snapshot: a :class:`~adaptive_gripper.locating.locator.LocatingSnapshot`; its
        ``observation`` gives the supports (without one, only the free motions and the text)
    :param header: stamp and frame (the gripper frame)
    """
    markers = [Marker(header=header, action=Marker.DELETEALL)]
    observation = getattr(snapshot, 'observation', None)
    centre = np.zeros(3)
    if observation is not None and len(observation.support_points):
        points = np.asarray(observation.support_points, dtype=float)
        centre = points.mean(axis=0)
        forces = _support_forces(observation)
        markers += support_markers(header, observation.support_bodies, points,
                                   observation.support_directions, forces)
    markers += motion_markers(header, snapshot.free_motions if snapshot.dof else np.zeros((0, 6)),
                              centre)
    text = _marker(header, 'stage', 0, Marker.TEXT_VIEW_FACING)
    text.text = f'{snapshot.stage_name}  rank {snapshot.rank}'
    text.pose.position = _point(centre + np.array([0.0, 0.0, 0.05]))
    text.pose.orientation.w = 1.0
    text.scale = Vector3(z=0.008)
    text.color = _colour((1.0, 1.0, 1.0))
    markers.append(text)
    return MarkerArray(markers=markers)


def _support_forces(observation: Any) -> 'list[float] | None':
    """Return the supports' reactions in N when the analysis has them, else None."""
    reactions = getattr(observation, 'reactions', None)
    if reactions is None or len(reactions) != len(observation.support_points):
        return None
    return [max(0.0, float(value)) for value in reactions]
