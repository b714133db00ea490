"""Property-based tests: random and mutated frames into every decoder and mock rig. Nothing
raises past a decoder (bad input is counted), nothing invalid is applied, and the simulated
actuators never leave the stroke. ``make soak`` runs the same properties with many more cases.
"""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from seacue.errors import ProtocolError
from seacue.link.codec import Setpoint
from seacue.link.moog import (
    MCW,
    MoogCodec,
    MoogConfig,
    decode_frame,
    decode_response,
    encode_frame,
)
from seacue.link.native import (
    Command,
    CommandReceiver,
    Feedback,
    Kind,
    RigState,
    decode_command,
    decode_feedback,
    encode_command,
    encode_feedback,
)
from seacue.link.nativecodec import NativeCodec
from seacue.link.template import TemplateCodec, TemplateConfig, TemplateDecoder
from seacue.platform import StewartGeometry
from seacue.rigsim.actuators import MockRigParams
from seacue.rigsim.moog import MoogMockRig
from seacue.rigsim.native import MockRig
from seacue.rigsim.template import TemplateMockRig

GEOM = StewartGeometry.default()
LO, HI = GEOM.stroke
PARAMS = MockRigParams(ramp_speed=1.0, power_up_s=0.0)
HOME = tuple(GEOM.home_lengths.tolist())
NATIVE_GOOD = encode_command(Command(5, 1, Kind.LENGTHS, HOME))
FEEDBACK_GOOD = encode_feedback(Feedback(5, 1, RigState.ENGAGED, 0, 0, HOME))
MOOG_GOOD = encode_frame(MCW.NEW_POSITION, (0.01, -0.02, -0.2, 0.03, 0.0, -0.01))
MOOG_RESP = MoogCodec(geometry=GEOM).decode  # for decode of responses
TEMPLATES = [
    TemplateConfig(
        "<255><255>F1<A1>2<A2>3<A3>4<A4>5<A5>6<A6>!", 16, True, None, "<255><255>S", "<255><255>E"
    ),
    TemplateConfig("<A1>,<A2>,<A3>,<A4>,<A5>,<A6>X", 12, False),
    TemplateConfig("P<A1><A2><A3><A4><A5><A6>", 10, True),
]
FUZZ = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
SOAK = settings(max_examples=5000, deadline=None, suppress_health_check=list(HealthCheck))


@st.composite
def mutated(draw, good: bytes):
    """A valid frame with random byte flips, cuts, insertions, or plain random bytes."""
    if draw(st.booleans()):
        return draw(st.binary(max_size=96))
    data = bytearray(good)
    for _ in range(draw(st.integers(0, 4))):
        op = draw(st.sampled_from(["flip", "cut", "insert", "set"]))
        if not data:
            break
        i = draw(st.integers(0, len(data) - 1))
        if op == "flip":
            data[i] ^= 1 << draw(st.integers(0, 7))
        elif op == "set":
            data[i] = draw(st.integers(0, 255))
        elif op == "cut":
            del data[i:]
        else:
            data[i:i] = draw(st.binary(min_size=1, max_size=4))
    return bytes(data)


def _finite_in_stroke(lengths):
    a = np.asarray(lengths, float)
    return bool(np.all(np.isfinite(a)) and np.all(a >= LO) and np.all(a <= HI))


def _check_native(frames):
    rx = CommandReceiver()
    for data in frames:
        try:
            cmd = decode_command(data)
            assert all(math.isfinite(v) for v in cmd.lengths)
            assert cmd.kind in tuple(Kind)
        except ProtocolError:
            pass
        try:
            decode_feedback(data)
        except ProtocolError:
            pass
        got = rx.accept(data)
        assert got is None or all(math.isfinite(v) for v in got.lengths)
    rig = MockRig(GEOM, PARAMS, 0.0)
    codec = NativeCodec(GEOM)
    for i, data in enumerate(frames):
        rig.handle_input(data, 0.01 * i, stream=bool(i % 2))
        assert _finite_in_stroke(rig.lengths) and _finite_in_stroke(rig.target)
        for status in codec.decode(data):
            assert status.lengths is not None and np.all(np.isfinite(status.lengths))
    rig.advance(0.01 * len(frames) + 0.5)
    assert _finite_in_stroke(rig.lengths)


def _check_moog(frames):
    rig = MoogMockRig(GEOM, PARAMS, MoogConfig(), 0.0)
    rig.handle_input(encode_frame(MCW.START, (0, 0, -0.2286, 0, 0, 0)), 0.0)
    rig.advance(1.0)
    for i, data in enumerate(frames):
        try:
            _, vals = decode_frame(data)
            assert all(math.isfinite(v) for v in vals)
        except ProtocolError:
            pass
        try:
            decode_response(data)
        except ProtocolError:
            pass
        for status in MOOG_RESP(data):
            # Measurements are reported as received (finite); a pose only where FK converged.
            assert status.pose is None or np.all(np.isfinite(status.pose))
            assert status.lengths is None or np.all(np.isfinite(status.lengths))
        rig.handle_input(data, 1.0 + 0.01 * i)
        assert _finite_in_stroke(rig.lengths) and _finite_in_stroke(rig.target)
    rig.advance(2.0 + 0.01 * len(frames))
    assert _finite_in_stroke(rig.lengths)


def _check_template(cfg, frames):
    codec = TemplateCodec(cfg, GEOM.stroke)
    dec = TemplateDecoder(codec.format)
    for data in frames:
        for ev in dec.feed(data) + TemplateDecoder(codec.format).feed_datagram(data):
            if ev.kind == "frame":
                assert len(ev.counts) == 6
                assert all(0 <= k <= codec.format.max_value for k in ev.counts)
    rig = TemplateMockRig(GEOM, PARAMS, codec, 0.0)
    for i, data in enumerate(frames):
        rig.handle_input(data, 0.01 * i, stream=bool(i % 2))
        assert _finite_in_stroke(rig.lengths) and _finite_in_stroke(rig.target)


@FUZZ
@given(st.lists(mutated(NATIVE_GOOD) | mutated(FEEDBACK_GOOD), max_size=12))
def test_native_decoders_and_mock_rig(frames):
    _check_native(frames)


@FUZZ
@given(st.lists(mutated(MOOG_GOOD) | mutated(bytes(40)), max_size=12))
def test_moog_decoders_and_mock_mbc(frames):
    _check_moog(frames)


def _template_frames(cfg):
    good = TemplateCodec(cfg, GEOM.stroke).motion(Setpoint.neutral(GEOM))
    return st.lists(mutated(good), max_size=10)


@pytest.mark.parametrize("cfg", TEMPLATES, ids=["flypt", "decimal", "tenbit"])
def test_template_decoders_and_mock_controller(cfg):
    @FUZZ
    @given(_template_frames(cfg))
    def inner(frames):
        _check_template(cfg, frames)

    inner()


@pytest.mark.soak
@SOAK
@given(
    st.lists(mutated(NATIVE_GOOD), max_size=30),
    st.lists(mutated(MOOG_GOOD), max_size=30),
    st.lists(
        mutated(b"\xff\xffF1\x00\x002\x00\x003\x00\x004\x00\x005\x00\x006\x00\x00!"), max_size=30
    ),
)
def test_soak_every_decoder(native, moog, template):
    _check_native(native)
    _check_moog(moog)
    _check_template(TEMPLATES[0], template)


# --- the vehicle-motion input: the fuzz harness's own entry point under hypothesis ----------


def _harness():
    import importlib.util
    import sys
    from pathlib import Path

    path = Path(__file__).parents[2] / "fuzz" / "fuzz_decoders.py"
    spec = importlib.util.spec_from_file_location("fuzz_decoders", path)
    mod = importlib.util.module_from_spec(spec)
    # Without atheris's import instrumentation (minutes of start-up, and no use here).
    saved = sys.modules.get("atheris")
    sys.modules["atheris"] = None
    try:
        spec.loader.exec_module(mod)
    finally:
        if saved is None:
            del sys.modules["atheris"]
        else:
            sys.modules["atheris"] = saved
    return mod


HARNESS = _harness()


def test_harness_seeds_pass():
    """The seeds are the datagrams that killed the service (JSON nested 1000 deep, t = 1e303,
    a 310-digit integer): each must now be refused without an exception."""
    assert len(HARNESS.SEEDS) >= 8
    for seed in HARNESS.SEEDS:
        HARNESS.test_one_input(seed)


_JSON_ATOMS = st.sampled_from(
    [
        b"0",
        b"-1",
        b"1e308",
        b"1e309",
        b"-1e400",
        b"NaN",
        b"Infinity",
        b"true",
        b"null",
        b'"x"',
        b"1" * 25,
        b"9" * 400,
        b"0.5",
        b"3e38",
        b"1e303",
    ]
)


@st.composite
def json_lines(draw):
    """JSON-shaped lines: the motion keys (and others) with atoms, deep nests and junk."""
    keys = draw(
        st.lists(st.sampled_from([b"f", b"omega", b"euler", b"t", b"seq", b"eulr"]), max_size=6)
    )
    parts = []
    for k in keys:
        depth = draw(st.integers(0, 1200)) if draw(st.integers(0, 9)) == 0 else 1
        inner = b", ".join(draw(st.lists(_JSON_ATOMS, min_size=0, max_size=4)))
        parts.append(b'"' + k + b'": ' + b"[" * depth + inner + b"]" * depth)
    line = b"{" + b", ".join(parts) + b"}"
    if draw(st.booleans()):
        cut = draw(st.integers(0, len(line)))
        line = line[:cut] + draw(st.binary(max_size=8))
    return line


@FUZZ
@given(json_lines(), st.sampled_from([0, 5]))
def test_motion_json_decoder_never_raises(line, which):
    HARNESS.test_one_input(bytes([which]) + line)


@FUZZ
@given(st.binary(max_size=200))
def test_motion_harness_any_bytes(data):
    HARNESS.test_one_input(data)
