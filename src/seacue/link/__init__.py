"""The rig links: the codec interface and protocol registry, :class:`RigSession` (the
engage/run/park state machine and the last gate on every frame), the native, Moog 6DOF2000E
and template codecs, and the UDP and serial transports.
"""
