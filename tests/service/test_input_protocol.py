"""The motion-input decoders against hostile datagrams (issue 10, item 5) and motion input v2
(SQM2, HMAC-SHA256) beside v1 (item 3): nothing but ProtocolError ever leaves a decoder."""

import hashlib
import hmac
import struct

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from seacue.errors import ProtocolError
from seacue.service.motioninput import (
    JSON_MAX_BYTES,
    MotionInputReceiver,
    decode_json_motion,
    decode_motion,
    encode_motion,
)

KEY = bytes(range(32))
F = (0.5, -0.25, -9.75)
W = (0.125, 0.0, -0.0625)
E = (0.03125, -0.015625, 1.5)


def reason(data, **kw):
    rx = MotionInputReceiver(**kw)
    assert rx.accept(data) is None
    assert rx.rejected_total == 1
    return next(iter(rx.rejected))


# The three datagrams of the issue that each killed the service with a traceback.
DEEP = b'{"f": ' + b"[" * 1000 + b"]" * 1000 + b"}"
T_HUGE = b'{"t": 1e303, "f": [0, 0, -9.8], "omega": [0, 0, 0], "euler": [0, 0, 0]}'
INT_HUGE = b'{"f": [1' + b"0" * 310 + b', 0, -9.8], "omega": [0, 0, 0], "euler": [0, 0, 0]}'
INT_LONG = (
    b'{"seq": ' + b"7" * 5000 + b', "f": [0, 0, -9.8], "omega": [0, 0, 0], "euler": [0, 0, 0]}'
)


@pytest.mark.parametrize(
    ("data", "why", "text"),
    [
        (DEEP, "json", "arrays and objects"),  # RecursionError before
        (T_HUGE, "json", "t must be a time of 0 to 1e+12 s"),  # OverflowError before
        (INT_HUGE, "json", "integer with 311 digits"),  # OverflowError (int to float) before
        (INT_LONG[:2040] + b"}", "json", "integer with"),  # a 320-digit seq: accepted, masked
        (INT_LONG, "json", "bytes (at most 2048)"),  # ValueError (4300-digit limit) before
        (b'{"f": [1e400, 0, 0], "omega": [0, 0, 0], "euler": [0, 0, 0]}', "json", "float range"),
        (b'{"f": [Infinity, 0, 0], "omega": [0, 0, 0], "euler": [0, 0, 0]}', "nonfinite", ""),
        (b"{" + b" " * JSON_MAX_BYTES + b"}", "json", "bytes (at most 2048)"),
        (b'{"f": [0, 0, 0], "omega": [0, 0, 0], "euler": [0, 0, 0], "t": -1}', "json", "t must"),
        (b'{"f": [0, 0, 0], "omega": [0, 0, 0], "euler": [0, 0, 0], "t": true}', "json", "t must"),
        (b'{"f": [0, 0, 0], "omega": [0, 0, 0], "eulr": [0, 0, 0]}', "json", "unknown key(s) eulr"),
        (b"{\xff\xfe}", "json", "not UTF-8"),
        (b'{"f": "' + b"\\ud800" * 10 + b'"}', "json", "must be a list"),
    ],
)
def test_hostile_json_lines_are_refused_with_a_reason(data, why, text):
    with pytest.raises(ProtocolError) as exc:
        decode_json_motion(data)
    assert str(exc.value).split(":")[0] == why and text in str(exc.value)
    assert reason(data) == why


def test_json_time_stamp_at_the_bound_converts_exactly():
    ok = b'{"t": 1e12, "f": [0, 0, -9.8], "omega": [0, 0, 0], "euler": [0, 0, 0]}'
    assert decode_json_motion(ok).t_us == 10**18  # fits u64 with room; int(t*1e6) is safe


@settings(max_examples=300, deadline=None)
@given(
    st.recursive(
        st.none() | st.booleans() | st.floats() | st.integers() | st.text(max_size=8),
        lambda kids: st.lists(kids, max_size=4) | st.dictionaries(st.text(max_size=6), kids),
        max_leaves=40,
    )
)
def test_any_json_value_only_raises_protocol_error(value):
    import json

    data = json.dumps({"f": value, "omega": [0, 0, 0], "euler": [0, 0, 0]}).encode()
    try:
        msg = decode_json_motion(data)
    except ProtocolError:
        return
    assert np.all(np.isfinite(msg.f))


# --- v2 ---------------------------------------------------------------------------------


def test_v2_layout_byte_by_byte():
    data = encode_motion(0x0A0B0C0D, 0x0102030405060708, F, W, E, key=KEY)
    assert len(data) == 68 and data[0:4] == b"SQM2"
    assert data[4:8] == bytes([0x0D, 0x0C, 0x0B, 0x0A])
    assert struct.unpack("<3f", data[16:28]) == F
    assert struct.unpack("<3f", data[40:52]) == E
    assert data[52:68] == hmac.new(KEY, data[:52], hashlib.sha256).digest()[:16]
    # The same bytes 4..51 as v1.
    assert data[4:52] == encode_motion(0x0A0B0C0D, 0x0102030405060708, F, W, E)[4:52]
    msg = decode_motion(data, KEY)
    assert msg.seq == 0x0A0B0C0D and msg.t_us == 0x0102030405060708


def _flip(data, i):
    return data[:i] + bytes([data[i] ^ 1]) + data[i + 1 :]


@pytest.mark.parametrize(
    ("make", "why"),
    [
        (lambda: encode_motion(1, 5, F, W, E), "unkeyed"),  # v1 when a key is set
        (lambda: b'{"f": [0, 0, -9.8], "omega": [0, 0, 0], "euler": [0, 0, 0]}', "unkeyed"),
        (lambda: encode_motion(1, 5, F, W, E, key=bytes(32)), "mac"),  # another key
        (lambda: _flip(encode_motion(1, 5, F, W, E, key=KEY), 20), "mac"),  # one bit changed
        (lambda: encode_motion(1, 5, F, W, E, key=KEY)[:67], "size"),
    ],
)
def test_keyed_receiver_refuses_everything_but_valid_v2(make, why):
    assert reason(make(), key=KEY) == why
    rx = MotionInputReceiver(key=KEY)
    assert rx.accept(encode_motion(1, 5, F, W, E, key=KEY)) is not None


def test_v2_without_a_key_is_refused_naming_the_key_file():
    rx = MotionInputReceiver()
    assert rx.accept(encode_motion(1, 5, F, W, E, key=KEY)) is None
    assert rx.rejected == {"magic": 1} and "source.udp.key_file" in rx.messages["magic"]
