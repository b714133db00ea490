"""Coverage-guided fuzzing (atheris) of every decoder the service exposes to the network.

Run with ``make fuzz`` (installs atheris, runs for a bounded time), or directly:
``python fuzz/fuzz_decoders.py -max_total_time=60``. The first input byte picks the decoder:

- 0: vehicle-motion input (binary v1 and JSON lines), ``MotionInputReceiver.accept`` with the
  default plausibility ranges and the forget and clock rules (arrival times from the input);
- 1: native rig feedback, ``NativeCodec.decode``;
- 2: Moog 6DOF2000E responses, ``MoogCodec.decode`` (DOF mode);
- 3: Moog responses in actuator-length mode (measured lengths through forward kinematics);
- 4: motion input v2 (``SQM2``, HMAC-SHA256) with a key set;
- 5: the JSON decoder alone, ``decode_json_motion`` (only ``ProtocolError`` may leave it);
- 6: native rig feedback v2 (``SQF2``, HMAC-SHA256), ``NativeCodec.decode`` with a key.

A crash is any exception escaping a decoder, or a decoded value that is not finite. The seed
inputs (:data:`SEEDS`: valid frames and lines, JSON nested 1000 deep, ``"t": 1e303``, a
310-digit integer) are written to a corpus folder when none is given, so the search starts
from the inputs that once killed the service. Without atheris installed the module still
imports: ``tests/link/test_fuzz_decoders.py`` runs :func:`test_one_input` under
hypothesis.
"""

import os
import sys
import tempfile

try:
    import atheris
except ImportError:  # the hypothesis test imports this module without atheris
    atheris = None


def _imports():
    global GEOM, MOTION, KEYED, NATIVE, NATIVE_V2, MOOG_DOF, MOOG_LEN, decode_json_motion
    global ProtocolError, np, encode_motion, encode_json_motion, encode_feedback, Feedback
    global RigState, Fault
    import numpy as np

    from seacue.errors import ProtocolError
    from seacue.link.moog import MoogCodec, MoogConfig
    from seacue.link.native import Fault, Feedback, RigState, encode_feedback
    from seacue.link.nativecodec import NativeCodec
    from seacue.platform import StewartGeometry
    from seacue.service.config import PlausibleSettings
    from seacue.service.motioninput import (
        MotionInputReceiver,
        decode_json_motion,
        encode_json_motion,
        encode_motion,
    )
    from seacue.service.plausible import PlausibilityCheck

    GEOM = StewartGeometry.default()
    MOTION = MotionInputReceiver(plausible=PlausibilityCheck(PlausibleSettings()))
    KEYED = MotionInputReceiver(key=KEY, plausible=PlausibilityCheck(PlausibleSettings()))
    NATIVE = NativeCodec(GEOM)
    NATIVE_V2 = NativeCodec(GEOM, key=KEY)
    MOOG_DOF = MoogCodec(MoogConfig(), GEOM)
    MOOG_LEN = MoogCodec(MoogConfig(mode="length"), GEOM)


KEY = bytes(range(32))
if atheris is not None:
    with atheris.instrument_imports(include=["seacue"]):  # not numpy or scipy: minutes
        _imports()
else:
    _imports()

_NOW = [0.0]
_LINE_TAIL = b', "omega": [0, 0, 0], "euler": [0, 0, 0]}'
SEEDS = [
    b"\x00" + encode_motion(1, 1_000_000, (0, 0, -9.81), (0, 0, 0), (0, 0, 0)),
    b"\x00" + encode_json_motion((0, 0, -9.81), (0, 0.01, 0), (0.02, 0, 1.5), seq=3, t=2.5),
    b"\x00" + b'{"f": ' + b"[" * 1000 + b"]" * 1000 + b"}",
    b"\x00" + b'{"t": 1e303, "f": [0, 0, -9.8]' + _LINE_TAIL,
    b"\x00" + b'{"f": [1' + b"0" * 310 + b", 0, -9.8]" + _LINE_TAIL,
    b"\x00" + b'{"seq": ' + b"9" * 400 + b', "f": [0, 0, -9.8]' + _LINE_TAIL,
    b"\x00" + b'{"euler": [3e38, 3e38, 3e38], "f": [3e38, 3e38, 3e38], "omega": [0, 0, 0]}',
    b"\x04" + encode_motion(1, 1_000_000, (0, 0, -9.81), (0, 0, 0), (0, 0, 0), key=KEY),
    b"\x05" + b'{"f": [1e400, 0, 0]' + _LINE_TAIL,
    b"\x05" + b'{"f": [NaN, -Infinity, 0]' + _LINE_TAIL,
    b"\x06"
    + encode_feedback(
        Feedback(1, 1, RigState.ENGAGED, Fault.NONE, 0, tuple(GEOM.home_lengths.tolist())), KEY
    ),
]


def _finite(*arrays):
    for a in arrays:
        if a is not None and not np.all(np.isfinite(a)):
            raise AssertionError(f"decoder returned a non-finite value: {a}")


def test_one_input(data: bytes) -> None:
    if not data:
        return
    which, payload = data[0] % 7, data[1:]
    if which in (0, 4):
        rx = MOTION if which == 0 else KEYED
        _NOW[0] += 0.01  # arrival times move on: the forget and clock rules run too
        msg = rx.accept(payload, now=_NOW[0])
        if msg is not None:
            _finite(msg.f, msg.omega, msg.euler)
        return
    if which == 5:
        try:
            msg = decode_json_motion(payload)
        except ProtocolError:
            return
        _finite(msg.f, msg.omega, msg.euler)
        return
    codec = (NATIVE, MOOG_DOF, MOOG_LEN, None, None, NATIVE_V2)[which - 1]
    for st in codec.decode(payload):
        _finite(st.lengths, st.pose)


def _seed_corpus(argv: list[str]) -> list[str]:
    """``argv`` with a corpus folder of :data:`SEEDS` added if it names none."""
    if any(not a.startswith("-") for a in argv[1:]):
        return argv
    folder = tempfile.mkdtemp(prefix="seacue-fuzz-")
    for i, seed in enumerate(SEEDS):
        with open(os.path.join(folder, f"seed{i:02d}"), "wb") as fh:
            fh.write(seed)
    return [*argv, folder]


def main() -> None:
    if atheris is None:
        sys.exit("fuzz_decoders.py needs atheris: pip install -e '.[fuzz]' (or make fuzz)")
    atheris.Setup(_seed_corpus(sys.argv), test_one_input)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
