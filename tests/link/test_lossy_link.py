"""The native mock rig behind a lossy, duplicating, reordering UDP proxy (real sockets, a real
``seacue mock-rig`` process): nothing stale or invalid is ever applied."""

import itertools
import json
import socket
import time

import numpy as np
import pytest

from seacue.link.native import Command, Kind, decode_feedback, encode_command, seq_newer
from seacue.platform import StewartGeometry, inverse_kinematics
from seacue.rigsim.process import MockRigProcess

GEOM = StewartGeometry.default()


@pytest.mark.slow
def test_loss_duplication_and_reordering_never_apply_stale_commands(lossy_proxy):
    with MockRigProcess(
        ["--ramp-speed", "1.0", "--timeout", "0.5", "--json"], capture_stdout=True
    ) as rig:
        proxy = lossy_proxy(
            ("127.0.0.1", rig.port), drop=0.2, dup=0.1, hold=0.15, seed=7, max_s=30.0
        )
        proxy.start()
        client = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        client.bind(("127.0.0.1", 0))
        client.setblocking(False)
        feedback = []
        n = 400
        for seq in range(1, n + 1):
            t = seq / 200.0
            pose = [0.05 * np.sin(2 * t), 0, 0.03 * np.sin(3 * t), 0.08 * np.sin(t), 0, 0]
            lengths = tuple(inverse_kinematics(GEOM, pose).tolist())
            client.sendto(
                encode_command(Command(seq, seq * 5000, Kind.LENGTHS, lengths)), proxy.address
            )
            time.sleep(0.005)
            while True:
                try:
                    feedback.append(decode_feedback(client.recv(2048)))
                except BlockingIOError:
                    break
        time.sleep(0.2)
        proxy.stop()
        code = rig.stop()
    assert code == 0
    summary = json.loads(rig.stdout)
    # What the rig should have done with what it was given, computed independently here.
    stale, last = 0, None
    for s in proxy.delivered:
        if seq_newer(s, last):
            last = s
        else:
            stale += 1
    assert proxy.counts["dropped"] > 0.15 * n and stale > 20  # the impairments really happened
    assert summary["rejected_by_reason"].get("stale", 0) == stale
    assert summary["accepted"] == len(proxy.delivered) - stale
    assert summary["last_seq"] == last
    # Feedback: the applied seq never goes back, and every measured length is in the stroke.
    seqs = [fb.seq for fb in feedback]
    assert len(seqs) > 100 and all(b >= a for a, b in itertools.pairwise(seqs))
    lo, hi = GEOM.stroke
    lengths = np.array([fb.lengths for fb in feedback])
    assert np.all(lengths >= lo) and np.all(lengths <= hi)
    assert summary["final_state"] == "PARKED"
