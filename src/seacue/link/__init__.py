"""The rig links: :mod:`~seacue.link.codec` (the codec interface every protocol shows the
service), :mod:`~seacue.link.registry` (the protocols by name and ``open_codec``),
:mod:`~seacue.link.session` (``RigSession``: the engage/run/park state machine and the last
gate on every frame), the protocols (:mod:`~seacue.link.native` frames and
:mod:`~seacue.link.nativecodec`, :mod:`~seacue.link.moog`, :mod:`~seacue.link.template`) and
the UDP and serial transports (:mod:`~seacue.link.transport`).
"""
