"""What every seacue datagram shares: frame checks (CRC-32 or a keyed MAC), sequence
arithmetic and shared keys.

Protocol v1 frames (native ``SQC1`` / ``SQF1``, motion input ``SQM1``) end in a CRC-32
(``zlib.crc32``, little-endian) of every byte before it: it catches corruption, not intent.
Protocol v2 frames (``SQC2`` / ``SQF2`` / ``SQM2``) have the same layout up to the check and
end instead in the first 16 bytes of HMAC-SHA256 (RFC 2104, FIPS 180-4) over every byte before
it, with a key shared by both ends (:func:`load_key`): a peer without the key can neither forge
nor alter a frame. Truncating HMAC-SHA256 to 128 bits is allowed by NIST SP 800-107 (section
5.3.4) and RFC 4868 uses the same length for IPsec.

The MAC does not stop a replay of a recorded frame by itself; the receivers' sequence rule
(:func:`seq_newer`: only frames newer than the last accepted one) does, and the ``t_us`` time
stamp that every frame carries is inside the MAC.
"""

from __future__ import annotations

import hashlib
import hmac
import logging
import os
import struct
import zlib
from pathlib import Path

from seacue.errors import ConfigError, ProtocolError

__all__ = [
    "CRC_SIZE",
    "MAC_SIZE",
    "MIN_KEY_BYTES",
    "check_frame",
    "check_mac_frame",
    "load_key",
    "mac16",
    "seal_crc",
    "seal_mac",
    "seq_newer",
]

log = logging.getLogger(__name__)

CRC_SIZE = 4
MAC_SIZE = 16
#: Shortest shared key accepted [bytes] (128 bits, the MAC's length).
MIN_KEY_BYTES = 16
_CRC = struct.Struct("<I")


def seq_newer(seq: int, last: int | None) -> bool:
    """True if ``seq`` is newer than ``last`` modulo 2^32 (serial-number arithmetic,
    RFC 1982); any ``seq`` is newer than ``None``."""
    if last is None:
        return True
    d = (seq - last) & 0xFFFFFFFF
    return 0 < d < 0x80000000


def seal_crc(body: bytes) -> bytes:
    """``body`` followed by its CRC-32 (v1 frames)."""
    return body + _CRC.pack(zlib.crc32(body))


def check_frame(data: bytes, size: int, magic: bytes) -> None:
    """The checks every v1 datagram passes: its size, its 4-byte magic, and the CRC-32 in
    its last four bytes (little-endian) over all bytes before them.

    Raises
    ------
    ProtocolError
        Whose message starts with the reason: ``size``, ``magic`` or ``crc``.
    """
    if len(data) != size:
        raise ProtocolError(f"size: expected {size} bytes, got {len(data)}", reason="size")
    if data[0:4] != magic:
        raise ProtocolError(f"magic: expected {magic!r}, got {bytes(data[0:4])!r}", reason="magic")
    (crc,) = _CRC.unpack_from(data, size - CRC_SIZE)
    if zlib.crc32(data[0 : size - CRC_SIZE]) != crc:
        raise ProtocolError(
            f"crc: checksum does not match bytes 0..{size - CRC_SIZE - 1}", reason="crc"
        )


def mac16(key: bytes, body: bytes) -> bytes:
    """The first 16 bytes of HMAC-SHA256(key, body)."""
    return hmac.new(key, body, hashlib.sha256).digest()[:MAC_SIZE]


def seal_mac(body: bytes, key: bytes) -> bytes:
    """``body`` followed by :func:`mac16` of it (v2 frames)."""
    return body + mac16(key, body)


def check_mac_frame(data: bytes, size: int, magic: bytes, key: bytes) -> None:
    """The checks of a v2 datagram: size, magic, and the 16-byte MAC in its last bytes
    (compared in constant time).

    Raises
    ------
    ProtocolError
        Whose message starts with the reason: ``size``, ``magic`` or ``mac``.
    """
    if len(data) != size:
        raise ProtocolError(f"size: expected {size} bytes, got {len(data)}", reason="size")
    if data[0:4] != magic:
        raise ProtocolError(f"magic: expected {magic!r}, got {bytes(data[0:4])!r}", reason="magic")
    body = bytes(data[0 : size - MAC_SIZE])
    if not hmac.compare_digest(mac16(key, body), bytes(data[size - MAC_SIZE :])):
        raise ProtocolError("mac: the message authentication code does not match", reason="mac")


def load_key(path: str | Path, what: str = "key_file") -> bytes:
    """A shared key from a file: hexadecimal text (64 hex digits from ``openssl rand -hex
    32``, say) or, if the file is not hex, its raw bytes; at least 16 bytes either way.

    A key file that others can read is logged as a warning (it should be ``chmod 600``).

    Raises
    ------
    ConfigError
        Naming ``what`` and the file if it cannot be read or holds too short a key.
    """
    p = Path(path)
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise ConfigError(f"{what}: cannot read the key file {p}: {exc.strerror}") from None
    text = raw.strip()
    try:
        key = bytes.fromhex(text.decode("ascii"))
    except (UnicodeDecodeError, ValueError):
        key = raw
    if len(key) < MIN_KEY_BYTES:
        raise ConfigError(
            f"{what}: the key in {p} has {len(key)} bytes; at least {MIN_KEY_BYTES} are needed "
            "(e.g. openssl rand -hex 32 > FILE)"
        )
    try:
        mode = os.stat(p).st_mode
    except OSError:  # pragma: no cover - read above
        mode = 0
    if mode & 0o077:
        log.warning("%s: the key file %s can be read by other users (chmod 600 it)", what, p)
    return key
