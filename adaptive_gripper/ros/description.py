"""
The robot description the driver publishes: its names follow ``frame_id`` and ``joint_prefix``.

The backend's URDF is rooted at the link ``gripper`` (the gripper frame) and names its joints as
the backend's state does (``joint_o``, ``joint_b``, ...). Two grippers in one TF tree need their
own names, so the driver renames: the root link becomes ``frame_id`` (the frame of contacts,
locating states and markers), every other link and every joint gets ``joint_prefix`` in front,
as ``joint_states`` does. Pure (no rclpy): the XML is rewritten with ElementTree.

A backend that describes nothing itself (a real drive knows its motor, not its links) has its
design file's URDF published: :func:`design_description` generates it with the model of
:mod:`adaptive_gripper.sim.model`, the pure geometry-to-URDF half of the simulation package (no
engine, no pybullet), the same document the simulation publishes for that design.
"""

import math
import re
from xml.etree import ElementTree

from adaptive_gripper.hardware.design import load_config
from adaptive_gripper.sim.model import build_model, description_urdf

#: The root link of a backend's description: the gripper frame.
ROOT_LINK = 'gripper'


def renamed_description(urdf: str, frame_id: str = ROOT_LINK, prefix: str = '') -> str:
    """
    Return the URDF with its root link named ``frame_id`` and ``prefix`` before every other name.

    :param urdf: the backend's description, rooted at the link ``gripper``
    :param frame_id: the root link's name (the driver's ``frame_id``)
    :param prefix: put before the other links' and the joints' names (``joint_prefix``)
    :raises ValueError: the text is not URDF, or its root link is not ``gripper``
    """
    try:
        # The comments stay: the description lists its closed loops in one.
        parser = ElementTree.XMLParser(target=ElementTree.TreeBuilder(insert_comments=True))
        robot = ElementTree.fromstring(urdf, parser)
    except ElementTree.ParseError as error:
        raise ValueError(f'robot description is not XML: {error}') from None
    links = {link.get('name') for link in robot.iter('link') if link.get('name')}
    if ROOT_LINK not in links:
        raise ValueError(f'robot description has no root link {ROOT_LINK!r}')

    def link_name(name: str) -> str:
        return frame_id if name == ROOT_LINK else prefix + name

    for link in robot.findall('link'):
        link.set('name', link_name(link.get('name')))
    for comment in robot.iter(ElementTree.Comment):
        # A closed loop's pin, '[link_8 - link_5 at (x, y, z) m]', names its links.
        comment.text = re.sub(r'\[(\w+) - (\w+) at',
                              lambda m: f'[{link_name(m[1])} - {link_name(m[2])} at',
                              comment.text)
    for joint in robot.findall('joint'):
        joint.set('name', prefix + joint.get('name'))
        for end in ('parent', 'child'):
            element = joint.find(end)
            if element is not None:
                element.set('link', link_name(element.get('link')))
        mimic = joint.find('mimic')
        if mimic is not None and mimic.get('joint'):
            mimic.set('joint', prefix + mimic.get('joint'))
    return ElementTree.tostring(robot, encoding='unicode')


def joint_limits(urdf: str) -> dict[str, tuple[float, float]]:
    """
    Return the position limits of the description's revolute and prismatic joints.

    :return: joint name -> (lower, upper), rad or m; joints without limits are left out
    """
    limits = {}
    for joint in ElementTree.fromstring(urdf).iter('joint'):
        limit = joint.find('limit')
        if joint.get('type') not in ('revolute', 'prismatic') or limit is None:
            continue
        lower = float(limit.get('lower', '0'))
        upper = float(limit.get('upper', '0'))
        if math.isfinite(lower) and math.isfinite(upper) and lower <= upper:
            limits[joint.get('name')] = (lower, upper)
    return limits


def design_description(design: str = 'adaptive', design_file: 'str | None' = None) -> str:
    """
    Return the URDF of a design file for viewers, rooted at the link ``gripper``.

    The geometry, masses and joint ranges are the design file's; the design's packaged engine
    file only completes the model (its settings shape no link).

    :param design_file: the design file (None or '': config/design/<design>.yaml)
    :raises ValueError: the file is unreadable or does not describe a design
    """
    return description_urdf(build_model(load_config(None, design, design_file or None), design))
