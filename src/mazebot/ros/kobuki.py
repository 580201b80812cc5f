"""kobuki_msgs/BumperEvent as a genpy message (Debian ships no kobuki_msgs).

Field for field and md5 for md5 the message of the Kobuki driver, so it interoperates with a
real TurtleBot 2's `mobile_base/events/bumper` topic.
"""

from __future__ import annotations

import struct
from typing import Any, ClassVar

from mazebot.msgs import BUMPER_EVENT_MD5, BUMPER_EVENT_TEXT

__all__ = ["BUMPER_EVENT_MD5", "BUMPER_EVENT_TEXT", "bumper_event_class"]


def bumper_event_class() -> type:
    """Build the BumperEvent class on genpy (imported lazily with ROS)."""
    import genpy

    class BumperEvent(genpy.Message):  # type: ignore[misc]
        _md5sum = BUMPER_EVENT_MD5
        _type = "kobuki_msgs/BumperEvent"
        _has_header = False
        _full_text = BUMPER_EVENT_TEXT
        LEFT, CENTER, RIGHT, RELEASED, PRESSED = 0, 1, 2, 0, 1
        __slots__ = ["bumper", "state"]
        _slot_types: ClassVar[list[str]] = ["uint8", "uint8"]

        def __init__(self, *args: Any, **kwds: Any) -> None:
            super().__init__(*args, **kwds)
            self.bumper = getattr(self, "bumper", None) or 0
            self.state = getattr(self, "state", None) or 0

        def _get_types(self) -> list[str]:
            return self._slot_types

        def serialize(self, buff: Any) -> None:
            buff.write(struct.pack("<2B", self.bumper, self.state))

        def deserialize(self, str_: bytes) -> BumperEvent:
            self.bumper, self.state = struct.unpack("<2B", str_[0:2])
            return self

        def serialize_numpy(self, buff: Any, numpy: Any) -> None:
            self.serialize(buff)

        def deserialize_numpy(self, str_: bytes, numpy: Any) -> BumperEvent:
            return self.deserialize(str_)

    return BumperEvent
