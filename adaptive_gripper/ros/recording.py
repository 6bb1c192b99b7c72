"""
Recording the gripper's topics to MCAP (the format Foxglove and ``ros2 bag`` read), without ROS.

The messages are written as the CDR bytes that arrive (raw subscriptions: nothing is decoded
or re-encoded), each channel with its ``ros2msg`` schema: the message's own ``.msg`` text
followed by the text of every message type it uses, as ``ros2 bag`` writes it. The ``.msg``
files come from the installed interface packages (``share/<package>/msg/``).
"""

import importlib
import os
from pathlib import Path
import re
import sys
import threading
from typing import Any, BinaryIO, Callable, Optional

from mcap.writer import Writer

#: The topics of a gripper (relative names resolve in its namespace) and their types.
TOPICS = {
    'locating_state': 'adaptive_gripper_interfaces/msg/LocatingState',
    'locating_markers': 'visualization_msgs/msg/MarkerArray',
    'motor_state': 'adaptive_gripper_interfaces/msg/MotorState',
    'contacts': 'adaptive_gripper_interfaces/msg/ContactArray',
    'joint_states': 'sensor_msgs/msg/JointState',
    'robot_description': 'std_msgs/msg/String',
    '/diagnostics': 'diagnostic_msgs/msg/DiagnosticArray',
    '/clock': 'rosgraph_msgs/msg/Clock',
}
_PRIMITIVES = {'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16',
               'int32', 'uint32', 'int64', 'uint64', 'string', 'wstring'}
_SEPARATOR = '=' * 80


def _share_folders() -> list[Path]:
    """Return the folders that may hold ``<package>/msg/*.msg`` (ament prefixes, this env)."""
    prefixes = [Path(item) for item in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep)
                if item]
    prefixes += [Path(sys.prefix)]
    return [prefix / 'share' for prefix in prefixes]


def message_text(type_name: str) -> str:
    """
    Return the ``.msg`` text of ``package/msg/Name``.

    :raises FileNotFoundError: no installed package has it
    """
    package, _, name = type_name.split('/')
    for share in _share_folders():
        path = share / package / 'msg' / f'{name}.msg'
        if path.is_file():
            return path.read_text()
    raise FileNotFoundError(f'no {package}/msg/{name}.msg in {_share_folders()}')


def _used_types(text: str, package: str) -> list[str]:
    """Return the message types that the fields of a ``.msg`` text use, in order."""
    used = []
    for line in text.splitlines():
        line = line.split('#', 1)[0].strip()
        if not line or '=' in line.split()[0] or len(line.split()) < 2:
            continue
        base = re.sub(r'\[.*\]$', '', line.split()[0])
        base = re.sub(r'<=\d+$', '', base)
        if base in _PRIMITIVES or base.startswith('string<=') or base.startswith('wstring<='):
            continue
        if base == 'Header':
            base = 'std_msgs/Header'
        if '/' not in base:
            base = f'{package}/{base}'
        owner, name = base.split('/')[0], base.split('/')[-1]
        used.append(f'{owner}/msg/{name}')
    return used


def schema_text(type_name: str) -> str:
    """Return the full ``ros2msg`` schema of a type: its text, then each dependency's once."""
    parts = [message_text(type_name)]
    seen = {type_name}
    queue = _used_types(parts[0], type_name.split('/')[0])
    while queue:
        used = queue.pop(0)
        if used in seen:
            continue
        seen.add(used)
        text = message_text(used)
        package, _, name = used.split('/')
        parts.append(f'{_SEPARATOR}\nMSG: {package}/{name}\n{text}')
        queue += _used_types(text, package)
    return '\n'.join(part.rstrip('\n') for part in parts) + '\n'


class McapRecorder:
    """Writes raw ROS 2 messages of a gripper's topics into one MCAP file; thread-safe."""

    def __init__(self, stream: BinaryIO, namespace: str = '/gripper') -> None:
        """Start an MCAP file on ``stream`` (binary, writable) with a channel per topic."""
        self._writer = Writer(stream)
        self._writer.start(profile='ros2', library='adaptive_gripper')
        self._channels: dict[str, int] = {}
        self._sequence = 0
        self._lock = threading.Lock()
        self.counts: dict[str, int] = {}
        for topic, type_name in TOPICS.items():
            self.add_topic(full_topic(namespace, topic), type_name)

    def add_topic(self, topic: str, type_name: str) -> None:
        """Declare a channel for ``topic`` (its full name) with the schema of ``type_name``."""
        schema = self._writer.register_schema(name=type_name.replace('/msg/', '/'),
                                              encoding='ros2msg',
                                              data=schema_text(type_name).encode())
        self._channels[topic] = self._writer.register_channel(
            topic=topic, message_encoding='cdr', schema_id=schema)
        self.counts[topic] = 0

    def write(self, topic: str, data: bytes, log_time: int,
              publish_time: Optional[int] = None) -> None:
        """Write one serialized message (CDR bytes); times in ns."""
        with self._lock:
            self._sequence += 1
            self.counts[topic] += 1
            self._writer.add_message(channel_id=self._channels[topic], log_time=log_time,
                                     data=bytes(data), sequence=self._sequence,
                                     publish_time=log_time if publish_time is None
                                     else publish_time)

    def finish(self) -> None:
        """Write the summary and close the MCAP structure (the stream stays open)."""
        with self._lock:
            self._writer.finish()


def full_topic(namespace: str, topic: str) -> str:
    """Return a topic's full name: relative names resolve under ``namespace``."""
    return topic if topic.startswith('/') else f'{namespace.rstrip("/")}/{topic}'


def subscribe_all(node: Any, write: Callable[[str, bytes, int], None], namespace: str) -> None:
    """
    Subscribe ``node`` to every gripper topic, raw; hand each message to ``write``.

    :param write: called with (full topic name, CDR bytes, receive time in ns), e.g. a
        :meth:`McapRecorder.write`
    """
    from rclpy.qos import DurabilityPolicy, QoSProfile
    clock = node.get_clock()
    for topic, type_name in TOPICS.items():
        name = full_topic(namespace, topic)
        durability = (DurabilityPolicy.TRANSIENT_LOCAL if topic == 'robot_description'
                      else DurabilityPolicy.VOLATILE)
        qos = QoSProfile(depth=1000, durability=durability)

        def on_message(data: bytes, name: str = name) -> None:
            write(name, data, clock.now().nanoseconds)
        node.create_subscription(message_class(type_name), name, on_message, qos, raw=True)


def message_class(type_name: str) -> Any:
    """Return the Python class of ``package/msg/Name``."""
    package, _, name = type_name.split('/')
    return getattr(importlib.import_module(f'{package}.msg'), name)
