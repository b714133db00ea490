"""The exception family of seacue.

Every error a user can cause by giving bad input derives from :class:`SeacueError`, itself a
:class:`ValueError`, so a caller can catch the whole family or one member.
"""


class SeacueError(ValueError):
    """Base class of every input error raised by seacue."""


class ConfigError(SeacueError):
    """A configuration file, key or value is invalid (the message names which)."""


class MotionDataError(SeacueError):
    """A motion time series (array or file) has the wrong shape, units or values."""


class ProtocolError(SeacueError):
    """A message on a rig or motion-input link is malformed (size, magic, CRC, kind, value),
    or a setpoint cannot be encoded (outside what the protocol carries).

    ``reason`` is a short word for counters (``size``, ``crc``, ``envelope``, ``stroke``,
    ...), given by whoever raises it: the message is for people and is never parsed.
    """

    def __init__(self, message: str, *, reason: str) -> None:
        super().__init__(message)
        self.reason = reason


class KinematicsError(SeacueError):
    """A platform pose or actuator length set cannot be realised by the rig geometry."""
