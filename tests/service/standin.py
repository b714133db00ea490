"""A recording stand-in rig for the attack tests: a real process on loopback.

It runs one of seacue's mock rigs (native protocol v1 :class:`~seacue.rigsim.native.MockRig`,
Moog 6DOF2000E :class:`~seacue.rigsim.moog.MoogMockRig`, template
:class:`~seacue.rigsim.template.TemplateMockRig`) on a UDP socket the way ``seacue
mock-rig`` does (a reply to every datagram, and at least every ``feedback_period_s`` to the last
sender of an applied command), and records every datagram it receives as one JSON line, flushed
per frame:

``t`` (receive time [s] on this process's monotonic clock), ``addr`` ([host, port] of the
sender), ``n`` (bytes), ``kind`` (``lengths``, ``park``, ``hold``, ``start``, ``stop``, or the
Moog command word's name in lower case; ``bad`` for a frame the rig's decoder refuses, with
``reason``), ``seq`` (native), ``lengths`` (the actuator lengths as the rig reads them [m]:
native lengths; Moog DOF mode through :func:`~seacue.platform.kinematics.inverse_kinematics` of
the DOF, with ``dof`` [rad, rad, m, m, rad, m] as sent; template counts mapped by the value
range), ``applied`` (the rig took it), ``state`` (the rig's state name after it), ``meas`` (the
lengths the rig reports [m]).

Behaviours (``--behaviour``):

``normal``
    The mock rig as it is.
``stuck``
    Native only: feedback acknowledges every seq and follows the state machine, but the
    measured lengths stay at the home lengths once ENGAGED (a rig whose actuators do not move:
    a following error).
``silent-after-engage``
    Once the rig has been ENGAGED for ``--silent-after`` seconds it answers nothing more and
    its actuators stop where they are (a dead rig); it still records what it receives.

Run: ``python tests/service/standin.py --protocol native --port-file F --record FILE``; SIGTERM
or ``--max-duration`` ends it (it parks first, as ``seacue mock-rig`` does, and prints a JSON
summary on stdout).
"""

from __future__ import annotations

import argparse
import json
import math
import select
import signal
import socket
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from seacue.errors import KinematicsError, ProtocolError
from seacue.link.moog import MCW, CommandMode, MoogConfig, decode_frame
from seacue.link.native import Kind, RigState, decode_command
from seacue.link.template import TemplateCodec, TemplateConfig, TemplateDecoder
from seacue.platform.geometry import StewartGeometry
from seacue.platform.kinematics import inverse_kinematics
from seacue.rigsim.actuators import MockRigParams
from seacue.rigsim.native import MockRig
from seacue.rigsim.server import make_mock_rig

BEHAVIOURS = ("normal", "stuck", "silent-after-engage")


class StuckRig(MockRig):
    """A native mock rig whose measured lengths stay at home once ENGAGED."""

    def feedback(self, now: float, peer: object = None):  # type: ignore[no-untyped-def]
        fb = super().feedback(now, peer)
        if self.state is RigState.ENGAGED:
            fb = replace(fb, lengths=tuple(float(v) for v in self.geometry.home_lengths))
        return fb


class Reader:
    """Decodes a datagram the way the rig reads it (for the record only)."""

    def __init__(self, protocol: str, geometry: StewartGeometry, moog: MoogConfig, codec=None):
        self.protocol = protocol
        self.geometry = geometry
        self.moog = moog
        self.codec = codec
        self.decoder = TemplateDecoder(codec.format) if codec is not None else None
        self.moog_mode = CommandMode.DOF

    def read(self, data: bytes) -> list[dict]:
        if self.protocol == "native":
            try:
                cmd = decode_command(data)
            except ProtocolError as exc:
                return [{"kind": "bad", "reason": exc.reason}]
            return [
                {
                    "kind": Kind(cmd.kind).name.lower(),
                    "seq": cmd.seq,
                    "lengths": [float(v) for v in cmd.lengths],
                }
            ]
        if self.protocol == "moog":
            try:
                mcw, values = decode_frame(data)
            except ProtocolError as exc:
                return [{"kind": "bad", "reason": exc.reason}]
            rec: dict = {"kind": MCW(mcw).name.lower(), "dof": [float(v) for v in values]}
            if mcw is MCW.LENGTH_MODE:
                self.moog_mode = CommandMode.LENGTH
            elif mcw is MCW.DOF_MODE:
                self.moog_mode = CommandMode.DOF
            if mcw is MCW.NEW_POSITION:
                rec["kind"] = "lengths"
                if self.moog_mode is CommandMode.LENGTH:
                    lengths = np.array(values) + self.moog.length_offset
                else:
                    try:
                        lengths = inverse_kinematics(self.geometry, self.moog.dof_to_pose(values))
                    except (KinematicsError, ValueError):
                        lengths = np.full(6, math.nan)
                rec["lengths"] = [float(v) for v in lengths]
            return [rec]
        out = []
        n_bad = sum(self.decoder.rejected.values())
        for ev in self.decoder.feed_datagram(data):
            if ev.kind in ("start", "stop"):
                out.append({"kind": ev.kind})
            else:
                lengths = self.codec.values(ev.counts)
                out.append({"kind": "lengths", "lengths": [float(v) for v in lengths]})
        if not out and sum(self.decoder.rejected.values()) > n_bad:
            out.append({"kind": "bad", "reason": "template"})
        return out


def _state_name(rig) -> str:  # type: ignore[no-untyped-def]
    return rig.state.name


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--protocol", choices=("native", "moog", "template"), default="native")
    ap.add_argument("--port-file", required=True)
    ap.add_argument("--record", required=True)
    ap.add_argument("--behaviour", choices=BEHAVIOURS, default="normal")
    ap.add_argument("--silent-after", type=float, default=2.0, help="[s] ENGAGED, then silent")
    ap.add_argument("--max-duration", type=float, default=60.0, help="[s] then park and exit")
    ap.add_argument("--ramp-speed", type=float, default=0.5, help="[m/s] engage / park ramp")
    ap.add_argument("--timeout", type=float, default=0.2, help="[s] command timeout")
    ap.add_argument("--value-range", default=None, help="template: LO,HI [m]")
    ap.add_argument("--bits", type=int, default=16, help="template bits")
    args = ap.parse_args(argv)

    geometry = StewartGeometry.default()
    params = MockRigParams(timeout_s=args.timeout, ramp_speed=args.ramp_speed)
    moog = MoogConfig()
    vr = None
    if args.value_range:
        vr = tuple(float(v) for v in args.value_range.split(","))
    template = TemplateConfig(bits=args.bits, value_range=vr)
    start = time.monotonic()
    if args.behaviour == "stuck":
        if args.protocol != "native":
            ap.error("--behaviour stuck is for the native protocol")
        rig = StuckRig(geometry, params, start)
    else:
        rig = make_mock_rig(args.protocol, geometry, params, start, moog, template)
    codec = TemplateCodec(template, geometry.stroke) if args.protocol == "template" else None
    reader = Reader(args.protocol, geometry, moog, codec)

    stop = {"flag": False}

    def _on_signal(_signum: int, _frame: object) -> None:
        stop["flag"] = True

    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, _on_signal)
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", 0))
    sock.setblocking(False)
    rec = Path(args.record).open("w", encoding="utf-8")
    tmp = Path(f"{args.port_file}.tmp")
    tmp.write_text(f"{sock.getsockname()[1]}\n", encoding="ascii")
    tmp.replace(args.port_file)

    engaged_at: float | None = None
    silent = False
    last_sender = None
    next_feedback = start + params.feedback_period_s
    park_deadline: float | None = None
    frames = 0
    replies = 0
    try:
        while True:
            now = time.monotonic()
            if now - start > args.max_duration:
                stop["flag"] = True
            if stop["flag"] and park_deadline is None:
                if not silent:
                    rig.park(now)
                park_deadline = now + (geometry.stroke[1] - geometry.stroke[0]) / args.ramp_speed
                park_deadline += 1.0
            if park_deadline is not None and (silent or rig.parked or now > park_deadline):
                break
            select.select([sock], [], [], max(0.0, min(next_feedback - now, 0.01)))
            for _ in range(256):
                try:
                    data, addr = sock.recvfrom(4096)
                except (BlockingIOError, InterruptedError):
                    break
                now = time.monotonic()
                frames += 1
                items = reader.read(data)
                applied = False
                if not silent and park_deadline is None:
                    applied = rig.handle_input(data, now, peer=addr)
                    if applied:
                        last_sender = addr
                elif not silent:
                    rig.advance(now)
                meas = [round(float(v), 9) for v in rig.lengths]
                for item in items or [{"kind": "bad", "reason": "empty"}]:
                    item.update(
                        t=now,
                        addr=list(addr),
                        n=len(data),
                        applied=applied,
                        state=_state_name(rig),
                        meas=meas,
                    )
                    rec.write(json.dumps(item) + "\n")
                rec.flush()
                if not silent:
                    reply = rig.reply(now, addr)
                    if reply:
                        sock.sendto(reply, addr)
                        replies += 1
            now = time.monotonic()
            if not silent:
                # (ENGAGED is the state's name in all three mock rigs.)
                if _state_name(rig) == "ENGAGED":
                    engaged_at = engaged_at if engaged_at is not None else now
                else:
                    engaged_at = None
                if (
                    args.behaviour == "silent-after-engage"
                    and engaged_at is not None
                    and now - engaged_at >= args.silent_after
                ):
                    silent = True
                    rec.write(json.dumps({"kind": "silent", "t": now}) + "\n")
                    rec.flush()
            if not silent and now >= next_feedback:
                rig.advance(now)
                reply = rig.reply(now, last_sender) if last_sender is not None else b""
                if reply:
                    sock.sendto(reply, last_sender)
                    replies += 1
                next_feedback = now + params.feedback_period_s
    finally:
        sock.close()
        rec.close()
    out = rig.summary()
    out.update(frames=frames, replies=replies, silent=silent, behaviour=args.behaviour)
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
