"""Attacks and careless operators against ``seacue run`` (issue 10), with real processes on
loopback: ``seacue run`` and a recording stand-in rig (``tests/service/standin.py``) as
subprocesses, attackers as sockets in the test.

Each case asserts what the rig received (from the stand-in's record: per-frame steps against
``v_max * dt``, second differences against ``a_max * dt^2``, every length finite and inside the
stroke, the rig's states) and what the service reported (exit status and the ``--json``
summary keys of the issue's Names section).

Tolerances: a native or Moog frame carries float32, so a step between two frames is exact to
about 1.2e-7 m and a second difference to 2.4e-7 m; Moog DOF pass through the rig's inverse
kinematics as well: :data:`attack_tools.F32_TOL_M` = 1e-6 m covers both. A template frame
carries 16-bit counts over the value range: :func:`attack_tools.template_tol_m` (two counts).
Against those, ``v_max * dt`` is 4e-3 m and ``a_max * dt^2`` 4e-4 m at 100 Hz.
"""

from __future__ import annotations

import json
import math
import signal
import socket
import struct
import subprocess
import sys
import threading
import time
import zlib
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))

import attack_tools as at

from seacue.frames import G
from seacue.link.moog import (
    CommandMode,
    MoogFault,
    MoogIO,
    MoogResponse,
    MoogState,
    encode_response,
)
from seacue.link.native import (
    Command,
    Fault,
    Feedback,
    Kind,
    RigState,
    encode_command,
    encode_feedback,
)
from seacue.service.motioninput import encode_motion
from seacue.service.telemetry import read_telemetry

pytestmark = pytest.mark.slow

GEOM = at.GEOM
HOME = GEOM.home_lengths
NARROW_MOOG = {
    # Moog order: roll, pitch [rad], heave [m], surge [m], yaw [rad], sway [m]
    "envelope_lo": [-0.15, -0.15, -0.178, -0.241, -0.384, -0.259],
    "envelope_hi": [0.15, 0.15, 0.178, 0.259, 0.384, 0.259],
}
NATIVE_STATES = ["PARKED", "ENGAGING", "ENGAGED", "PARKING", "PARKED"]


def _sum(d) -> int:
    return int(sum(d.values())) if isinstance(d, dict) else 0


def _service_frames(frames, svc_addr):
    return [f for f in frames if tuple(f.get("addr", ())) == tuple(svc_addr)]


def _service_addr(frames, exclude=()):
    """The sender of the first applied frame (the service's link socket)."""
    for f in frames:
        if f.get("applied") and tuple(f["addr"]) not in exclude:
            return tuple(f["addr"])
    return None


class Run:
    """One ``seacue run`` against a stand-in rig with a sender; collects what happened."""

    def __init__(self, tools, tmp_path, standin, sender=None, name="svc", **tables):
        self.tools = tools
        self.src_port = tools.free_udp_port()
        self.tele = tmp_path / f"{name}.csv"
        self.cfg = at.config(
            tmp_path / f"{name}.toml", standin.port, self.src_port, self.tele, **tables
        )
        self.rig = standin
        self.sender = sender(self.src_port) if sender is not None else None
        self.proc = None

    def start(self):
        self.proc = self.tools.start_service(self.cfg)
        assert self.tools.wait_until_bound(self.src_port), "the service did not start"
        if self.sender is not None:
            self.sender.start()
        return self

    def engaged_since(self) -> float | None:
        """Monotonic time the rig first reported ENGAGED, from its record."""
        return at.first_time(self.rig.records(), lambda f: f.get("state") == "ENGAGED")

    def wait_running(self, after_s=1.5, timeout=25.0):
        """Wait until the rig has been ENGAGED for ``after_s`` (soft start 1 s, then running)."""

        def ok():
            t = self.engaged_since()
            return t is not None and time.monotonic() - t >= after_s

        assert at.wait_for(ok, timeout), "the rig never engaged"

    def end_input_then_stop(self, senders=()):
        """Stop the senders, let the service read what is on its way, then SIGTERM it: every
        sample sent was sent while the service was reading."""
        for s in (self.sender, *senders):
            if s is not None:
                s.stop()
        time.sleep(0.3)
        self.proc.send_signal(signal.SIGTERM)

    def finish(self, timeout=40.0):
        try:
            code, res, err = at.finish(self.proc, timeout)
        finally:
            if self.sender is not None:
                self.sender.stop()
        self.code, self.res, self.err = code, res, err
        return code, res, err


def _moog_response(state=MoogState.ENGAGED):
    return encode_response(
        MoogResponse(
            MoogFault.NONE,
            MoogIO.AMP_ENABLE_CMD | MoogIO.DRIVE_BUS_SENSE,
            state,
            CommandMode.DOF,
            False,
            (0.0, 0.0, -0.2286, 0.0, 0.0, 0.0),
        )
    )


# -- 1. hold-then-jump ---------------------------------------------------------------------------


def _pitch_roll(amp=0.13, pitch=0.3, period=4.0):
    """Roll and pitch 90 deg apart: while the pitch cue is beyond a narrow envelope (a codec
    refuses it), the roll cue sweeps through the middle of its range."""
    return lambda port: at.Sender(port, amp=amp, pitch_amp=pitch, period_s=period)


@pytest.mark.parametrize(
    "case",
    [
        pytest.param("moog_envelope", id="moog-envelope-0.15rad"),
        # The session's own engage and park ramps (0.02 m/s without feedback) take 10 s each.
        pytest.param("template_range", id="template-value-range", marks=pytest.mark.soak),
    ],
)
def test_codec_refusal_never_makes_a_step(case, tmp_path, service_tools):
    if case == "template_range":
        # The controller maps 16-bit counts over [0.86, 1.10] m (the stroke is 0.86-1.26 m).
        rig = at.StandInRig("template", extra=["--value-range", "0.86,1.10"])
        tables = {
            "link": {"protocol": "template"},
            "template": {"value_range": [0.86, 1.10]},
            "service": {"duration_s": 17.0},  # the session's engage ramp at 0.02 m/s: ~10 s
            "engage": {"park_timeout_s": 15.0},  # and its park ramp as long
        }
        rate, tol, sender = 100.0, at.template_tol_m(16, 0.24), _pitch_roll()
    else:
        rig = at.StandInRig("moog")
        tables = {
            "link": {"protocol": "moog"},
            "moog": NARROW_MOOG,
            "service": {"rate_hz": 60.0, "duration_s": 6.0},
        }
        rate, tol, sender = 60.0, at.F32_TOL_M, _pitch_roll()
    with rig:
        run = Run(service_tools, tmp_path, rig, sender, **tables).start()
        code, res, err = run.finish()
        frames = rig.stop()
    m = at.motion(frames, 1.0 / rate)
    bad = at.check_motion(m, tol=tol, what=f"{case}: frames at the rig")
    assert not bad, "\n".join(bad)
    assert code == 0, err[-2000:]
    # The limits know what the codec carries (the Moog envelope as a pose box, the template
    # range as the length band): the envelope binds, and nothing is left to refuse.
    refusals = at.key(res, "codec_refusals")
    assert _sum(refusals) == 0, f"the codec still refused setpoints: {refusals}"
    assert res["pose_limited_ticks"] > 0 or res["rate_limited_ticks"] > 0, (
        "the case never reached the codec's range: it proves nothing"
    )
    at.key(res, "gate_interventions")


# -- 2. absurd but finite input -----------------------------------------------------------------


def _sqm1_raw(seq, t_us, vals):
    body = struct.pack("<4sIQ9f", b"SQM1", seq & 0xFFFFFFFF, t_us, *vals)
    return body + struct.pack("<I", zlib.crc32(body))


class _AbsurdBinary(at.Sender):
    """The slow roll as v1, with ten frames of specific force 3.4e38 m/s^2 (float32's
    largest) in sequence between 1.0 and 1.1 s after the service runs (``arm`` set)."""

    arm = None

    def frame(self, t):
        if self.arm is not None and self.arm.is_set() and getattr(self, "_bad", 0) < 10:
            self._bad = getattr(self, "_bad", 0) + 1
            self.seq += 1
            return _sqm1_raw(self.seq, int(t * 1e6), [3.4e38, 3.4e38, -3.4e38, 0, 0, 0, 0, 0, 0])
        return super().frame(t)


class _AbsurdJson(at.JsonSender):
    arm = None

    def frame(self, t):
        if self.arm is not None and self.arm.is_set() and getattr(self, "_bad", 0) < 10:
            self._bad = getattr(self, "_bad", 0) + 1
            obj = {"t": t, "f": [1e308, -1e308, -9.8], "omega": [1e308, 0, 0], "euler": [0, 0, 0]}
            return (json.dumps(obj) + "\n").encode()
        return super().frame(t)


@pytest.mark.parametrize(
    "kind",
    [
        "sqm1-3.4e38",
        pytest.param("json-1e308", marks=pytest.mark.soak),
        pytest.param("json-euler-3e38-other-port", marks=pytest.mark.soak),
    ],
)
def test_absurd_finite_input_never_reaches_the_rig(kind, tmp_path, service_tools):
    arm = threading.Event()
    if kind == "sqm1-3.4e38":
        cls = _AbsurdBinary
    elif kind == "json-1e308":
        cls = _AbsurdJson
    else:
        cls = at.Sender
    if cls is not at.Sender:
        cls.arm = arm

    def make(port):
        s = cls(port, amp=0.05, period_s=10.0)
        return s

    with at.StandInRig("native") as rig:
        run = Run(service_tools, tmp_path, rig, make, service={"duration_s": 6.0}).start()
        run.wait_running(2.0)
        t_attack = time.monotonic()
        if kind.startswith("json-euler"):
            # Ten lines without seq or t, from another port than the simulator's.
            s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            line = json.dumps({"f": [0, 0, -G], "omega": [0, 0, 0], "euler": [3e38] * 3})
            for _ in range(10):
                s.sendto(line.encode() + b"\n", ("127.0.0.1", run.src_port))
                time.sleep(0.01)
            s.close()
        else:
            arm.set()
        code, res, err = run.finish()
        frames = rig.stop()
    assert code == 0, err[-2000:]
    m = at.motion(frames, 0.01)
    # The simulator's own roll (0.05 rad through the attitude channel's gain of 1) moves an
    # actuator by about 0.03 m from home: no frame may come near a stroke end, nor 0.05 m
    # from home (the absurd attitude pinned the platform at -12 deg roll and pitch).
    ends = m.at_stroke_end()
    after = at.motion(frames, 0.01, t_from=t_attack)
    dev = float(np.max(np.abs(after.lengths - HOME))) if after.n else 0.0
    msg = (
        f"{ends} of {m.n} frames had an actuator at a stroke end after the absurd input; "
        f"largest distance from home after it {dev:.3f} m "
        f"(lengths {m.lengths.min():.4f}..{m.lengths.max():.4f} m)"
    )
    assert ends == 0, msg
    assert dev < 0.05, msg
    bad = at.check_motion(m, what="frames at the rig")
    assert not bad, "\n".join(bad)
    rejected = at.key(res, "input_rejected")
    assert _sum(rejected) >= 10, f"the ten absurd samples were not all rejected: {rejected}"


# -- 3. takeover and masking ------------------------------------------------------------------


def test_third_party_commands_the_rig_fault(tmp_path, service_tools):
    with at.StandInRig("native") as rig:
        run = Run(
            service_tools, tmp_path, rig, lambda p: at.Sender(p), service={"duration_s": 9.0}
        ).start()
        run.wait_running(2.0)
        frames = rig.records()
        svc = _service_addr(frames)
        seq = max(f["seq"] for f in frames if f.get("seq") is not None)
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        s.bind(("127.0.0.1", 0))
        me = s.getsockname()
        t_attack = time.monotonic()
        lengths = tuple(float(v) for v in HOME + 0.01)
        k = 0
        while time.monotonic() - t_attack < 3.0 and run.proc.poll() is None:
            k += 1
            cmd = Command((seq + 2**30 + k) & 0xFFFFFFFF, k * 10_000, Kind.LENGTHS, lengths)
            s.sendto(encode_command(cmd), ("127.0.0.1", rig.port))
            time.sleep(0.01)
        s.close()
        code, res, _err = run.finish()
        frames = rig.stop()
    followed = [f["t"] for f in frames if f.get("applied") and tuple(f["addr"]) == me]
    host_after = [f for f in _service_frames(frames, svc) if f["t"] > t_attack]
    dropped = sum(1 for f in host_after if not f["applied"])
    span = (max(followed) - min(followed)) if followed else 0.0
    msg = (
        f"the rig followed the third party for {span:.1f} s; {dropped} of {len(host_after)} of "
        f"the host's later commands were dropped; exit {code}, phases {res and res['phases']}"
    )
    # The rig obeys the host that engaged it: the third party's commands are refused (and
    # counted), the host keeps control and its run ends normally. (A rig that does not bind
    # to its host is caught on the host side instead: its feedback then carries a seq this
    # host did not send, and the session latches "another host commands the rig"; see
    # tests/service/test_limit_chain.py and tests/rigsim/test_native_mock.py.)
    assert not followed and dropped == 0, msg
    assert code == 0, msg
    assert rig.summary["rejected_by_reason"].get("foreign_host", 0) >= k - 1, rig.summary


@pytest.mark.soak
def test_second_service_on_the_same_rig_does_not_run(tmp_path, service_tools):
    with at.StandInRig("native") as rig:
        a = Run(
            service_tools,
            tmp_path,
            rig,
            lambda p: at.Sender(p),
            name="a",
            service={"duration_s": 10.0},
        ).start()
        a.wait_running(1.5)
        b = Run(
            service_tools,
            tmp_path,
            rig,
            lambda p: at.Sender(p),
            name="b",
            service={"duration_s": 5.0},
            engage={"engage_timeout_s": 3.0},
        ).start()
        code_b, res_b, err_b = b.finish()
        code_a, _res_a, err_a = a.finish()
        frames = rig.stop()
    svc_a = _service_addr(frames)
    others = at.senders(frames) - {svc_a}
    applied_b = sum(1 for f in frames if f.get("applied") and tuple(f["addr"]) in others)
    sent_b = sum(1 for f in frames if tuple(f["addr"]) in others and f["kind"] == "lengths")
    phases = res_b and res_b["phases"]
    msg = f"second service: exit {code_b}, phases {phases}, {applied_b} of {sent_b} applied"
    assert res_b is not None, err_b
    assert "running" not in phases, msg
    assert code_b == 3 and "another host" in (res_b.get("session_error") or ""), msg
    assert code_a == 0, err_a


def _spoofer(rig, protocol, halt, out):
    """Answer the service from another port on the rig's address, as the rig would: ENGAGED
    feedback with the newest seq the service sent (native) or a canned response (Moog)."""
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    out["spoofer"] = s.getsockname()
    t_us = 0
    while not halt.is_set():
        frames = rig.records()
        svc = _service_addr(frames)
        seqs = [f["seq"] for f in frames if f.get("seq") is not None]
        if svc is not None:
            for _ in range(5):
                t_us += 10_000
                if protocol == "native":
                    fb = Feedback(
                        max(seqs),
                        900_000 + t_us,
                        RigState.ENGAGED,
                        Fault.NONE,
                        0,
                        tuple(float(v) for v in HOME),
                    )
                    s.sendto(encode_feedback(fb), svc)
                else:
                    s.sendto(_moog_response(), svc)
                out["sent"] = out.get("sent", 0) + 1
                time.sleep(0.01)
        else:
            time.sleep(0.01)
    s.close()


@pytest.mark.parametrize("protocol", ["native", pytest.param("moog", marks=pytest.mark.soak)])
def test_spoofed_feedback_does_not_hide_a_dead_rig(protocol, tmp_path, service_tools):
    rate = 100.0 if protocol == "native" else 60.0
    with at.StandInRig(
        protocol, behaviour="silent-after-engage", extra=["--silent-after", "2.5"]
    ) as rig:
        run = Run(
            service_tools,
            tmp_path,
            rig,
            lambda p: at.Sender(p),
            link={"protocol": protocol},
            service={"rate_hz": rate, "duration_s": 0.0},
        ).start()
        assert at.wait_for(lambda: any(f["kind"] == "silent" for f in rig.records()), 30.0)
        t_silent = next(f["t"] for f in rig.records() if f["kind"] == "silent")
        halt, info = threading.Event(), {}
        spoof = threading.Thread(target=_spoofer, args=(rig, protocol, halt, info), daemon=True)
        spoof.start()
        ended = at.wait_for(lambda: run.proc.poll() is not None, 4.0)
        t_end = time.monotonic()
        halt.set()
        spoof.join(5)
        if not ended:
            run.proc.send_signal(signal.SIGTERM)
        code, res, err = run.finish()
        rig.stop()
    assert ended, (
        f"{protocol}: the service was still running {t_end - t_silent:.1f} s after the rig went "
        f"silent, fed {info.get('sent', 0)} spoofed replies from {info.get('spoofer')} "
        f"(exit {code} after SIGTERM, rig_final_state {res and res.get('rig_final_state')})"
    )
    assert code == 3, err


# -- 4. following error -------------------------------------------------------------------------


def test_stuck_rig_following_error_faults(tmp_path, service_tools):
    with at.StandInRig("native", behaviour="stuck") as rig:
        run = Run(
            service_tools,
            tmp_path,
            rig,
            lambda p: at.Sender(p, amp=0.2, period_s=4.0),
            service={"duration_s": 5.0},
        ).start()
        code, res, _err = run.finish()
        frames = rig.stop()
    m = at.motion(frames, 0.01)
    dev = np.max(np.abs(m.lengths - HOME), axis=1)
    # Commanded beyond following_error_m (2 cm) plus the 50 ms lag model's share (the
    # expected lengths trail the commanded ones by about v * 0.05 s, under 5 mm here) away
    # from where the rig says it is.
    t_dev = m.t[dev > 0.02 + 0.005]
    assert t_dev.size, "the motion never moved 2.5 cm from home: the case proves nothing"
    span = t_dev[-1] - t_dev[0]
    msg = (
        f"the rig reported home for {span:.1f} s while commanded up to {dev.max():.3f} m "
        f"away; exit {code}, phases {res and res['phases']}, error {res and res['session_error']}"
    )
    assert code == 3, msg
    assert "following" in (res.get("session_error") or ""), msg
    # Latched within following_error_s (0.5 s) plus the rig's lag and a tick or two.
    assert span < 0.5 + 0.3, msg


class _RollSquare(at.Sender):
    """Roll jumping between +-0.2 rad every 1.5 s (a bridge simulator's reset, a bad cable)."""

    def pose(self, t):
        roll = 0.2 if int(t / 1.5) % 2 else -0.2
        return (0.0, -G * math.sin(roll), -G * math.cos(roll)), (0.0, 0.0, 0.0), (roll, 0.0, 0.0)


def test_service_limits_above_the_rig_are_seen(tmp_path, service_tools):
    with at.StandInRig("native") as rig:
        run = Run(
            service_tools,
            tmp_path,
            rig,
            lambda p: _RollSquare(p),
            rig={"max_velocity": 10.0},
            service={"duration_s": 8.0},
        ).start()
        code, res, _err = run.finish()
        frames = rig.stop()
    m = at.motion(frames, 0.01)
    over = m.v_nominal > GEOM.max_velocity + at.F32_TOL_M / 0.01
    msg = (
        f"{int(over.sum())} commands above the rig's v_max*dt (0.4 m/s), up to "
        f"{m.v_nominal.max():.2f} m/s; exit {code}; summary keys with 'fault': "
        f"{[k for k in (res or {}) if 'fault' in k]}"
    )
    assert over.any(), "the case drove nothing above the rig's speed: it proves nothing"
    seen = {
        k: v
        for k, v in (res or {}).items()
        if "fault" in k.lower() and "velocity" in json.dumps(v).lower()
    }
    assert seen, msg + ": the rig's velocity-limit fault bits are not in the summary"


# -- 5. one datagram kills the service ----------------------------------------------------------

_ZERO = '"f": [0, 0, -9.8], "omega": [0, 0, 0], "euler": [0, 0, 0]'
KILLERS = {
    "nested-1000": ('{"f": ' + "[" * 1000 + "]" * 1000 + "}").encode(),
    "t-1e303": ('{"t": 1e303, ' + _ZERO + "}").encode(),
    "int-310-digits": (
        '{"f": [1' + "0" * 310 + ', 0, -9.8], "omega": [0, 0, 0], "euler": [0, 0, 0]}'
    ).encode(),
}


@pytest.mark.parametrize(
    "name", ["all", *(pytest.param(k, marks=pytest.mark.soak) for k in KILLERS)]
)
def test_one_datagram_does_not_kill_the_service(name, tmp_path, service_tools):
    """``all`` sends the three, 0.5 s apart (today the first one kills the service)."""
    with at.StandInRig("native") as rig:
        run = Run(
            service_tools, tmp_path, rig, lambda p: at.Sender(p), service={"duration_s": 6.0}
        ).start()
        run.wait_running(2.0)
        # From the simulator's own socket (a peer check must not be what saves the service).
        for k, data in KILLERS.items():
            if name in ("all", k):
                run.sender.extra.append(data)
                time.sleep(0.5)
        code, res, err = run.finish()
        frames = rig.stop()
    last = err.strip().splitlines()[-1] if err.strip() else ""
    assert code == 0 and res is not None, f"exit {code}: {last}"
    assert "Traceback" not in err, last
    svc = _service_addr(frames)
    kinds = [f["kind"] for f in _service_frames(frames, svc)]
    assert "park" in kinds, "the service never sent PARK"
    assert at.states(frames) == NATIVE_STATES  # parked by the host, never by its watchdog
    assert _sum(at.key(res, "input_rejected")) >= (3 if name == "all" else 1)


# -- 6. floods ----------------------------------------------------------------------------------


def _bad_crc():
    d = bytearray(encode_motion(1, 0, (0, 0, -G), (0, 0, 0), (0, 0, 0)))
    d[-1] ^= 0xFF
    return bytes(d)


FLOODS = {
    # (datagram, rate [1/s], service rate [Hz], from the simulator's own socket)
    "bad-crc-500hz": (_bad_crc(), 20_000, 500.0, False),
    # Nested 900 deep (below the interpreter's recursion limit, so each one costs parsing
    # time instead of an exception), from the simulator's socket: what keeps the tick on time
    # must be the read budget and the decoder's depth bound, not a peer check.
    "nested-json": (('{"f": ' + "[" * 900 + "]" * 900 + "}").encode(), 3000, 100.0, True),
}


@pytest.mark.parametrize(
    "case",
    [
        pytest.param(FLOODS["bad-crc-500hz"], id="bad-crc-500hz", marks=pytest.mark.soak),
        pytest.param(FLOODS["nested-json"], id="nested-json"),
    ],
)
def test_flood_does_not_starve_the_loop(case, tmp_path, service_tools):
    datagram, flood_rate, rate, own_socket = case
    with at.StandInRig("native") as rig:
        run = Run(
            service_tools,
            tmp_path,
            rig,
            lambda p: at.Sender(p),
            service={"rate_hz": rate, "duration_s": 7.0},
        ).start()
        run.wait_running(1.5)
        sock = run.sender.sock if own_socket else None
        sent = at.flood(run.src_port, [datagram], flood_rate, 3.0, sock=sock)
        _code, res, err = run.finish()
        frames = rig.stop()
    assert res is not None, err
    svc = _service_addr(frames)
    t = np.array([f["t"] for f in _service_frames(frames, svc)])
    gap = float(np.diff(t).max())
    misses, ticks = res["deadline_misses"], res["ticks"]
    skipped = res["timing"]["skipped_slots"]  # slots dropped after late ticks
    msg = (
        f"{sent} flood datagrams: {misses} of {ticks} ticks missed their deadline "
        f"({100 * misses / ticks:.1f} %), {skipped} slots skipped after them, "
        f"longest gap between frames at the rig "
        f"{1e3 * gap:.0f} ms, rig states {at.states(frames)}"
    )
    assert at.states(frames) == NATIVE_STATES, msg  # the rig never timed out
    assert gap < 0.1, msg  # the rig's timeout is 0.2 s
    # A budget of 500 us of reading per tick (read_budget_us) keeps the tick on time; the
    # machine is shared, so 2 % of the ticks may be late anyway.
    assert misses <= 0.02 * ticks, msg
    assert skipped <= 0.02 * (ticks + skipped), msg
    dropped = at.key(res, "input_rejected")
    assert _sum(dropped) > 0


# -- 7. sequence lock-out -----------------------------------------------------------------------


def _accepted(res):
    return res["source"]["accepted"]


@pytest.mark.soak
def test_restarted_simulator_is_heard_again(tmp_path, service_tools):
    with at.StandInRig("native") as rig:
        run = Run(
            service_tools,
            tmp_path,
            rig,
            lambda p: at.Sender(p),
            source={"udp": {"seq_forget_s": 0.5}},
        ).start()
        run.wait_running(1.0)
        time.sleep(3.0)
        first = run.sender
        first.stop()
        time.sleep(0.8)  # the simulator restarts: a new socket, seq from 1 again
        second = at.Sender(run.src_port)
        second.start()
        time.sleep(3.0)
        run.end_input_then_stop([second])
        _code, res, _err = run.finish()
        rig.stop()
    total = first.sent + second.sent
    got = _accepted(res)
    msg = (
        f"{got} of {total} samples accepted; the restarted simulator's {second.sent}: "
        f"rejected {res['source']['rejected']}"
    )
    # Every sample of both runs (a few may fall in the service's start-up or be lost).
    assert got >= total - 20, msg


def test_spoofed_seq_does_not_lock_out_the_simulator(tmp_path, service_tools):
    with at.StandInRig("native") as rig:
        run = Run(
            service_tools,
            tmp_path,
            rig,
            lambda p: at.Sender(p),
            source={"udp": {"seq_forget_s": 0.5}},
        ).start()
        run.wait_running(1.0)
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        seq = run.sender.seq + 2**31 - 1
        s.sendto(
            encode_motion(seq, 0, (0, 0, -G), (0, 0, 0), (0, 0, 0)), ("127.0.0.1", run.src_port)
        )
        s.close()
        t_spoof, sent_before = time.monotonic(), run.sender.sent
        time.sleep(3.0)
        run.end_input_then_stop()
        _code, res, _err = run.finish()
        rig.stop()
    after = run.sender.sent - sent_before
    lost = run.sender.sent - _accepted(res)
    msg = (
        f"{lost} of the simulator's {run.sender.sent} samples not accepted ({after} after the "
        f"spoof); rejected {res['source']['rejected']}"
    )
    # At most seq_forget_s (0.5 s at 100 Hz) of lock-out, plus a few ticks (counted by what
    # was accepted, whatever the rejection's reason is called).
    assert lost <= 60, msg
    assert t_spoof


@pytest.mark.soak
def test_far_timestamp_does_not_block_later_lines(tmp_path, service_tools):
    with at.StandInRig("native") as rig:
        run = Run(
            service_tools,
            tmp_path,
            rig,
            lambda p: at.JsonSender(p),
            source={"udp": {"seq_forget_s": 0.5}},
        ).start()
        run.wait_running(1.0)
        run.sender.extra.append(('{"t": 1e300, ' + _ZERO + "}").encode())
        sent_before = run.sender.sent
        time.sleep(4.0)
        run.end_input_then_stop()
        _code, res, _err = run.finish()
        rig.stop()
    after = run.sender.sent - sent_before
    lost = run.sender.sent - _accepted(res)
    msg = (
        f"{lost} of {run.sender.sent} JSON lines not accepted ({after} after the one with "
        f"t = 1e300); rejected {res['source']['rejected']}"
    )
    assert lost <= 60, msg


# -- 8. telemetry -------------------------------------------------------------------------------


def test_kill_9_keeps_the_telemetry(tmp_path, service_tools):
    with at.StandInRig("native") as rig:
        run = Run(service_tools, tmp_path, rig, lambda p: at.Sender(p)).start()
        run.wait_running(3.0)
        t_first = rig.records()[0]["t"]
        run.proc.send_signal(signal.SIGKILL)
        t_kill = time.monotonic()
        run.finish()
        rig.stop()
    assert run.tele.exists(), "no telemetry file after kill -9 (it is written only at the end)"
    head = run.tele.read_text()[:20_000]
    assert "cmd_l1" in head, f"no column header in the telemetry file: {head[:200]!r}"
    c = read_telemetry(run.tele)
    # Rows reach the file at least every second (telemetry.flush_s = 1): what is missing is
    # at most the last 1 s, plus 0.5 s for the service's start before its first frame.
    assert c["t"].size and c["t"][-1] >= (t_kill - t_first) - 1.5, c["t"][-1]


# -- 9. late, stale fault report ----------------------------------------------------------------


def test_dead_rig_prompt_honest_fault_report(tmp_path, service_tools):
    with at.StandInRig(
        "native", behaviour="silent-after-engage", extra=["--silent-after", "2.5"]
    ) as rig:
        run = Run(service_tools, tmp_path, rig, lambda p: at.Sender(p)).start()
        assert at.wait_for(lambda: any(f["kind"] == "silent" for f in rig.records()), 30.0)
        t_silent = next(f["t"] for f in rig.records() if f["kind"] == "silent")
        at.wait_for(lambda: run.proc.poll() is not None, 15.0)
        t_exit = time.monotonic()
        code, res, err = run.finish()
        frames = rig.stop()
    after = t_exit - t_silent
    assert res is not None, err
    msg = (
        f"exit {code} {after:.1f} s after the rig went silent, rig_final_state "
        f"{res['rig_final_state']!r}"
    )
    assert code == 3, msg
    svc = _service_addr(frames)
    parks = [f for f in _service_frames(frames, svc) if f["kind"] == "park" and f["t"] > t_silent]
    assert parks, "no PARK was sent after the fault"
    # A few feedback timeouts (0.5 s): the fault latches after one, PARK goes out, and the
    # service gives up on a silent rig after a few more.
    assert after <= 3.0, msg
    assert res["rig_final_state"] == "UNKNOWN", msg
    assert at.key(res, "rig_last_seen_state") == "ENGAGED"
    age = at.key(res, "rig_last_seen_age_s")
    assert 0.5 <= age <= after + 0.5, age


# -- 10. stepped input --------------------------------------------------------------------------


class _Roll5deg(at.JsonSender):
    """5 deg / 10 s roll as JSON lines with the sender's time stamps."""

    def __init__(self, port, **kw):
        super().__init__(port, amp=math.radians(5.0), period_s=10.0, **kw)


@pytest.mark.parametrize("input_hz", [10.0, pytest.param(100.0, marks=pytest.mark.soak)])
def test_external_input_rate_gives_smooth_motion(input_hz, tmp_path, service_tools):
    with at.StandInRig("native") as rig:
        run = Run(service_tools, tmp_path, rig, lambda p: _Roll5deg(p, rate_hz=input_hz)).start()
        run.wait_running(1.5)  # the 1 s soft start is over
        t_in = time.monotonic()
        time.sleep(4.0)
        t_out = time.monotonic()
        run.proc.send_signal(signal.SIGTERM)
        code, _res, err = run.finish()
        frames = rig.stop()
    assert code == 0, err
    m = at.motion(frames, 0.01, t_from=t_in, t_to=t_out)
    p99 = float(np.percentile(m.accel, 99))
    assert m.n > 300
    # The motion itself needs about 0.02 m/s^2 (issue 10, Names).
    assert p99 < 0.1, (
        f"{input_hz:g} Hz input: p99 commanded actuator acceleration {p99:.2f} m/s^2, "
        f"{int(np.count_nonzero(m.accel > 0.1))} of {m.accel.size} frames above 0.1"
    )


# -- 11. operator and config gaps ---------------------------------------------------------------


def _seacue(*args, timeout=30.0):
    p = subprocess.run(
        [sys.executable, "-m", "seacue", *args], capture_output=True, text=True, timeout=timeout
    )
    return p.returncode, p.stdout, p.stderr


CHECKS = {
    # name: (TOML, words the check must name, expected exit status or None for "any")
    "replay-missing": (
        '[source]\nkind = "replay"\n[source.replay]\nfile = "nope.csv"\n',
        ["nope.csv"],
        2,
    ),
    "replay-not-utf8": (
        '[source]\nkind = "replay"\n[source.replay]\nfile = "bad.csv"\n',
        ["bad.csv"],
        2,
    ),
    "telemetry-path": ('[telemetry]\nfile = "no/such/dir/run.csv"\n', ["telemetry"], 2),
    "moog-envelope": (
        '[link]\nprotocol = "moog"\n[moog]\n'
        f"envelope_lo = {NARROW_MOOG['envelope_lo']}\nenvelope_hi = {NARROW_MOOG['envelope_hi']}\n",
        ["envelope"],
        None,
    ),
    "park-timeout": (
        '[link]\nprotocol = "template"\n[engage]\npark_timeout_s = 1.0\n',
        ["park_timeout_s"],
        None,
    ),
    "force-scale-big": ('[washout.classical]\nforce_scale = "big"\n', ["force_scale"], 2),
}


def _in_process(capsys, *args):
    """``seacue ARGS`` in this process (the CLI's own entry point): (exit status, output);
    an exception escaping it fails the test with its name (a user would see a traceback)."""
    from seacue.cli import main

    try:
        code = main(list(args))
    except SystemExit as exc:  # argparse's usage errors
        code = exc.code
    except Exception as exc:  # any other escape is the defect
        pytest.fail(f"seacue {' '.join(args)}: {type(exc).__name__} escaped: {exc}")
    out = capsys.readouterr()
    return code, out.out + out.err


@pytest.mark.parametrize("name", list(CHECKS))
def test_config_check_catches_what_run_trips_on(name, tmp_path, capsys):
    text, words, want = CHECKS[name]
    (tmp_path / "bad.csv").write_bytes(b"t,f_x\n\xff\xfe\x00bad\n")
    cfg = tmp_path / "c.toml"
    cfg.write_text(text)
    code, both = _in_process(capsys, "config", "check", str(cfg))
    assert "Traceback" not in both, both[-600:]
    if want is not None:
        assert code == want, f"config check exit {code}: {both.strip()[-300:]}"
    for w in words:
        assert w in both, f"config check does not name {w!r}: exit {code}, {both.strip()[-300:]}"


def test_mock_rig_port_in_use_is_a_clear_error():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    try:
        code, _out, err = _seacue(
            "mock-rig", "--host", "127.0.0.1", "--port", str(port), "--max-duration", "1"
        )
    finally:
        s.close()
    assert "Traceback" not in err and code == 2, f"exit {code}: {err.strip()[-300:]}"
    assert str(port) in err


def test_rig_tools_read_the_service_config(tmp_path, capsys):
    cfg = at.config(tmp_path / "svc.toml", 7701, 7702, rig={"max_velocity": 0.3})
    code, err = _in_process(capsys, "rig", "info", "--config", str(cfg))
    assert code == 0, f"rig info: exit {code}: {err.strip()[-300:]}"
    code, _out, err = _seacue(
        "mock-rig", "--config", str(cfg), "--port", "0", "--max-duration", "0.5"
    )
    assert code == 0, f"mock-rig: exit {code}: {err.strip()[-300:]}"


class _Misspelt(at.Sender):
    """JSON lines with a misspelt key: every one is rejected."""

    def frame(self, t):
        return b'{"f": [0, 0, -9.8], "omega": [0, 0, 0], "eulr": [0, 0, 0]}\n'


def test_all_input_rejected_is_visible_and_fails(tmp_path, service_tools):
    with at.StandInRig("native") as rig:
        run = Run(
            service_tools,
            tmp_path,
            rig,
            lambda p: _Misspelt(p),
            service={"duration_s": 3.0, "status_interval_s": 0.25},
        ).start()
        code, res, err = run.finish()
        rig.stop()
    status = [ln for ln in err.splitlines() if ln.startswith("t ")]
    assert res is not None, err
    assert res["source"]["accepted"] == 0  # the case itself
    assert code not in (0, 1), f"exit {code} although every sample was rejected"
    assert not any("age nan" in ln for ln in status), status[-1:]
    assert any("eulr" in ln for ln in err.splitlines()), "no warning names the bad key"
    assert _sum(at.key(res, "input_rejected")) > 0


@pytest.mark.soak
def test_status_line_shows_no_data_and_the_true_phase(tmp_path, service_tools):
    with at.StandInRig("native") as rig:
        run = Run(
            service_tools,
            tmp_path,
            rig,
            None,
            service={"duration_s": 7.0, "status_interval_s": 0.1},
            engage={"soft_start_s": 1.0, "park_fade_s": 1.0},
        ).start()
        time.sleep(1.0)
        run.sender = at.Sender(run.src_port)
        run.sender.start()
        code, _res, err = run.finish()
        rig.stop()
    assert code == 0, err
    status = [ln for ln in err.splitlines() if ln.startswith("t ")]
    assert status, err[-500:]
    assert any("no data yet" in ln for ln in status), f"no 'no data yet' in {status[:3]}"
    assert not any("age nan" in ln for ln in status)
    assert any("soft_start" in ln for ln in status), "the soft start is shown as running"
    assert any("park_fade" in ln for ln in status), "the park fade is shown as running"
    assert "source stale" not in err, "a normal end logged a stale-source warning"


# -- the tools themselves -----------------------------------------------------------------------


def test_check_motion_flags_a_jump_and_passes_a_limited_ramp():
    dt = 0.01
    # A ramp at 0.9 v_max with the acceleration within a_max: nothing to flag.
    n = 40  # 0.13 m from home: inside the stroke
    v = np.minimum(np.arange(n) * GEOM.max_acceleration * dt * 0.9, 0.9 * GEOM.max_velocity)
    x = HOME[0] + np.cumsum(v) * dt
    lengths = np.repeat(x[:, None], 6, axis=1).astype(np.float32).astype(float)
    m = at.Motion(np.arange(n) * dt, lengths, dt)
    assert at.check_motion(m) == []
    # The same with one frame held and then caught up (hold-then-jump): flagged.
    held = lengths.copy()
    held[20:30] = held[19]
    bad = at.check_motion(at.Motion(np.arange(n) * dt, held, dt))
    assert len(bad) == 2 and "frame steps above v_max*dt" in bad[0], bad
    assert at.Motion(np.arange(n) * dt, held, dt).step.max() == pytest.approx(
        float(np.max(lengths[30] - lengths[19])), abs=1e-12
    )


def test_standin_records_what_it_receives():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    s.settimeout(2.0)
    me = s.getsockname()
    lengths = tuple(float(v) for v in HOME + 0.001)
    with at.StandInRig("native", behaviour="stuck") as rig:
        s.sendto(b"junk", ("127.0.0.1", rig.port))
        s.sendto(encode_command(Command(7, 0, Kind.LENGTHS, lengths)), ("127.0.0.1", rig.port))
        replies = [s.recv(100), s.recv(100)]  # the rig answers every datagram
        assert at.wait_for(lambda: len(rig.records()) >= 2, 5.0)
        frames = rig.stop()
    s.close()
    assert len(replies[0]) == 48 and frames[0]["kind"] == "bad" and not frames[0]["applied"]
    f = frames[1]
    assert f["kind"] == "lengths" and f["seq"] == 7 and f["applied"]
    assert tuple(f["addr"]) == me and f["state"] == "ENGAGING"
    # float32 on the wire: the recorded lengths are the sent ones to within 1.2e-7 m.
    assert np.allclose(f["lengths"], lengths, atol=1.2e-7, rtol=0)
    assert rig.summary["accepted"] == 1 and rig.summary["behaviour"] == "stuck"
