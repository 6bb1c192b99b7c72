"""Pictures of the scene: pybullet's TinyRenderer, seen from -Y (X right, Z up)."""

import math

from adaptive_gripper.sim.quiet import BulletClient, pybullet
from adaptive_gripper.sim.scene import Scene
import numpy as np
from numpy.typing import NDArray

# Vertical field of view of the rendering camera, deg.
FIELD_OF_VIEW = 40.0


def render(client: BulletClient, scene: Scene, part_body: 'int | None', width: int, height: int,
           distance: float = 0.0) -> NDArray[np.uint8]:
    """
    Render the gripper and the part.

    :param client: the pybullet client (it carries its client id)
    :param scene: the gripper in ``client``
    :param part_body: the part's body id, or None
    :param width: image width in pixels
    :param height: image height in pixels
    :param distance: camera distance from the target in m (0: see :func:`camera`)
    :return: RGB image, shape (height, width, 3)
    """
    view, projection = camera(client, scene, part_body, width, height, distance)
    # The camera looks through the wall in front of the linkage (at y < 0).
    for link in ('wall', 'wall_8'):
        if link in scene.links:
            client.changeVisualShape(scene.body, scene.links[link], rgbaColor=(1, 1, 1, 0))
    image = client.getCameraImage(width, height, view, projection,
                                  renderer=pybullet.ER_TINY_RENDERER)
    return np.reshape(np.asarray(image[2], dtype=np.uint8), (height, width, 4))[:, :, :3]


def camera(client: BulletClient, scene: Scene, part_body: 'int | None', width: int, height: int,
           distance: float = 0.0) -> tuple[list, list]:
    """
    Return the view and projection matrices of :func:`render` (pybullet's layout).

    :param distance: camera distance from the target in m (0: the mechanism and the part fill
        about 85 % of the frame)
    """
    low, high = _scene_box(client, scene, part_body)
    target = 0.5 * (low + high)
    if not distance:
        # The mechanism and the part fill about 85 % of the frame (seen along Y).
        half_height = math.tan(math.radians(FIELD_OF_VIEW / 2))
        needed = max((high[2] - low[2]) / 2, (high[0] - low[0]) / 2 * height / width)
        distance = needed / (0.85 * half_height) + (high[1] - low[1]) / 2
    view = pybullet.computeViewMatrix((target[0], target[1] - distance, target[2]),
                                      target.tolist(), (0, 0, 1))
    projection = pybullet.computeProjectionMatrixFOV(FIELD_OF_VIEW, width / height, 0.01, 2.0)
    return view, projection


def _scene_box(client: BulletClient, scene: Scene,
               part_body: 'int | None') -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Return the corners (m) of the box around every link of the gripper and the part."""
    boxes = [client.getAABB(scene.body, link)
             for link in range(-1, client.getNumJoints(scene.body))]
    if part_body is not None:
        boxes.append(client.getAABB(part_body))
    corners = np.array([corner for box in boxes for corner in box])
    return corners.min(axis=0), corners.max(axis=0)
