"""Wave preview from the sources: ``predict(horizon_s, dt)`` of the ship and replay sources.

The ship source runs its own simulator ahead, so its prediction is the simulator's future
itself: the nodes on the simulator's steps are, bit for bit, what the following reads return
(the tolerance 1e-12 below is only there to say "exact"; the arrays are in fact equal). The
replay source knows its recording: its prediction is what ``read`` returns later.
"""

import math

import numpy as np
import pytest

from seacue.errors import SeacueError
from seacue.frames import G
from seacue.motion import VehicleMotion
from seacue.service.sources import (
    PREDICT_HORIZON_MAX_S,
    ReplaySource,
    ShipSource,
    UdpSource,
    predict_nodes,
)
from seacue.ship.simulation import Scenario, scenario_preset

DT = 0.01  # the service's tick and the simulator's step [s]
#: Agreement of a prediction with the reads it predicts: the same compiled step on the same
#: state gives the same bits, so anything above round-off is a real difference.
EXACT = 1e-12


def _rows(m):
    return np.hstack([m.f_body, m.omega_body, m.euler])


def _reads(src, n, now=0.0, dt=DT):
    out = []
    for k in range(n):
        s = src.read(now + (k + 1) * dt)
        assert s is not None
        out.append(np.concatenate(s))
    return np.array(out)


@pytest.fixture(scope="module")
def seaway():
    """The default service scenario (a sea, wind, current, the heading autopilot) at 100 Hz."""
    return ShipSource(scenario_preset("seaway"), DT)


def test_ship_prediction_is_the_next_reads(seaway):
    src = seaway
    src.start(0.0)
    assert src.predict(1.5, DT) is None  # nothing read yet
    first = np.concatenate(src.read(0.0))
    for _ in range(20):  # a little way into the run
        last = np.concatenate(src.read(0.0))
    m = src.predict(1.5, DT)
    assert isinstance(m, VehicleMotion) and len(m) == 151
    np.testing.assert_allclose(m.t, DT * np.arange(151), rtol=0, atol=1e-15)
    rows = _rows(m)
    np.testing.assert_array_equal(rows[0], last)  # t = 0: the sample just read
    later = _reads(src, 150)
    np.testing.assert_allclose(rows[1:], later, rtol=0, atol=EXACT)
    # Not trivially so: the ship moves in the sea over the horizon.
    assert np.ptp(later[:, 1]) > 0.05 and np.ptp(later[:, 6]) > 1e-3
    assert not np.array_equal(first, last)


def test_ship_prediction_every_tick_costs_one_step_each(seaway):
    """Called every tick the run-ahead buffer grows by one step per call, and every
    prediction still equals the reads it predicts."""
    src = seaway
    src.start(0.0)
    src.read(0.0)
    la = src.lookahead
    steps0, restarts0 = la.steps, la.restarts
    n_ticks, n_h = 300, 200  # 3 s of ticks, a 2 s horizon
    preds, reads = [], []
    for _ in range(n_ticks):
        reads.append(np.concatenate(src.read(0.0)))
        preds.append(_rows(src.predict(2.0, DT)))
    reads = np.array(reads)
    # One restart (the first call after start) and then one step per call.
    assert la.restarts - restarts0 == 1
    assert la.steps - steps0 == n_h + n_ticks - 1
    # The buffer does not grow with the run: room for twice the horizon, rows moved down
    # when it is full.
    assert la._x.shape[0] <= 2 * (n_h + 1)
    for k in range(0, n_ticks, 37):
        ahead = min(n_h, n_ticks - 1 - k)
        np.testing.assert_allclose(preds[k][: ahead + 1], reads[k : k + ahead + 1], atol=EXACT)


def test_ship_prediction_leaves_the_simulation_alone(seaway):
    """The reads after predictions are bit for bit those of a source that never predicts."""
    other = ShipSource(scenario_preset("seaway"), DT)
    for s in (seaway, other):
        s.start(0.0)
        s.read(0.0)
    state = seaway.sim.state.copy()
    for h, dt in ((2.0, DT), (0.5, 0.025), (3.0, 0.013), (0.01, 0.5)):
        seaway.predict(h, dt)
        np.testing.assert_array_equal(seaway.sim.state, state)
    np.testing.assert_array_equal(_reads(seaway, 50), _reads(other, 50))
    for _ in range(60):  # interleaved, as in the service
        a, b = seaway.read(0.0), other.read(0.0)
        seaway.predict(1.0, DT)
        np.testing.assert_array_equal(np.concatenate(a), np.concatenate(b))
    np.testing.assert_array_equal(seaway.sim.state, other.sim.state)


def test_ship_prediction_between_steps_interpolates(seaway):
    src = seaway
    src.start(0.0)
    last = np.concatenate(src.read(0.0))
    m = src.predict(0.6, 0.025)  # nodes every 2.5 simulator steps
    assert len(m) == 25 and m.t[-1] == pytest.approx(0.6)
    ahead = np.vstack([last, _reads(src, 60)])  # rows 0..60: steps 0..60
    rows = _rows(m)
    for k, t in enumerate(m.t):
        p = t / DT
        i = math.floor(p + 1e-9)
        a = p - i
        if abs(a) < 1e-9:
            expected = ahead[i]  # a node on a step is that step's sample
            np.testing.assert_allclose(rows[k], expected, rtol=0, atol=EXACT)
        else:
            expected = (1 - a) * ahead[i] + a * ahead[i + 1]
            np.testing.assert_allclose(rows[k], expected, rtol=0, atol=1e-9)


def test_ship_prediction_after_start_and_after_a_rejected_read(seaway, monkeypatch):
    src = seaway
    src.start(0.0)
    src.read(0.0)
    old = src.predict(1.0, DT)
    _reads(src, 30)
    src.start(0.0)  # back on board: the buffer is started again from the boarded state
    assert src.predict(1.0, DT) is None
    src.read(0.0)
    new = src.predict(1.0, DT)
    np.testing.assert_array_equal(_rows(new), _rows(old))
    # A read whose sample the plausibility check rejects leaves nothing to predict from.
    real = src.sim.step

    def absurd():
        f, w, e = real()
        return f * 1e6, w, e

    monkeypatch.setattr(src.sim, "step", absurd)
    assert src.read(0.0) is None
    monkeypatch.undo()
    assert src.predict(1.0, DT) is None
    src.read(0.0)
    m = src.predict(1.0, DT)
    np.testing.assert_allclose(_rows(m)[1:], _reads(src, 100), rtol=0, atol=EXACT)


def test_ship_prediction_through_a_waypoint_switch():
    """The track autopilot's guide switches segment inside the horizon: the prediction
    switches with it, and the live guide is not moved on by the prediction."""
    sc = Scenario(
        ship="kvlcc2",
        dof=4,
        autopilot="track",
        waypoints=((0.0, 0.0), (60.0, 0.0), (60.0, 800.0)),
        acceptance_m=20.0,
    )
    dt = 0.1
    src = ShipSource(sc, dt)
    src.start(0.0)
    src.read(0.0)
    guide = src.sim.guide
    segment = tuple(guide.segment)
    m = src.predict(12.0, dt)
    assert tuple(src.sim.guide.segment) == segment  # the live guide did not switch
    later = _reads(src, 120, dt=dt)
    assert tuple(src.sim.guide.segment) != segment  # the reads did, within the horizon
    np.testing.assert_allclose(_rows(m)[1:], later, rtol=0, atol=EXACT)


def test_ship_prediction_in_a_sampled_sea():
    """A sampled sea carries loads from step to step (the held loads of the snapshot)."""
    sc = Scenario(
        ship="yacht-12",
        hs=1.0,
        tp=5.0,
        wave_heading_deg=90.0,
        autopilot="heading",
        sea_model="ocean-sampled",
        ocean_n=64,
    )
    dt = 0.1
    src = ShipSource(sc, dt)
    src.start(0.0)
    src.read(0.0)
    m = src.predict(3.0, dt)
    later = _reads(src, 30, dt=dt)
    np.testing.assert_allclose(_rows(m)[1:], later, rtol=0, atol=EXACT)
    assert np.ptp(later[:, 3]) > 1e-3  # it rolls in the beam sea


def _recording(n=40, dt=0.1):
    t = np.arange(n) * dt
    f = np.tile([0.0, 0.0, -G], (n, 1))
    f[:, 0] = np.sin(t)
    w = np.zeros((n, 3))
    w[:, 2] = 0.1 * np.cos(3 * t)
    yaw = np.where(t < 2.0, 3.1, -3.1)  # wraps through +-pi
    return VehicleMotion(t, f, w, np.column_stack([0.01 * t, 0 * t, yaw]))


@pytest.mark.parametrize("speed, loop", [(1.0, False), (2.0, False), (1.5, True)])
def test_replay_prediction_is_what_read_returns_later(speed, loop):
    src = ReplaySource(_recording(), speed=speed, loop=loop)
    t0 = 50.0
    src.start(t0)
    assert src.predict(1.0, 0.01) is None  # nothing read yet
    now = t0 + 1.234
    src.read(now)
    m = src.predict(3.0, 0.01)  # beyond the end of the 3.9 s recording at speed >= 1.5
    assert len(m) == 301
    other = ReplaySource(_recording(), speed=speed, loop=loop)
    other.start(t0)
    held = 0
    for k, t in enumerate(m.t):
        s = other.read(now + t)
        if s is None:  # past the end: the prediction holds the last sample
            assert not loop
            np.testing.assert_array_equal(_rows(m)[k], other._data[-1])
            held += 1
        else:
            np.testing.assert_allclose(_rows(m)[k], np.concatenate(s), rtol=0, atol=EXACT)
    # The 3.9 s recording from playback time 1.234 s * speed ends inside the 3 s horizon
    # unless it loops.
    assert (held > 0) == (not loop)
    # The yaw of the prediction is the read's unwrapped yaw (no swing through zero).
    assert np.all(np.abs(m.euler[:, 2]) > 3.0)
    # No side effect: the next read is the same as that of a replay never asked.
    a, b = ReplaySource(_recording(), speed=speed, loop=loop), src
    a.start(t0)
    np.testing.assert_array_equal(
        np.concatenate(a.read(now + 0.5)), np.concatenate(b.read(now + 0.5))
    )


def test_replay_prediction_ends_with_the_replay():
    src = ReplaySource(_recording(), speed=1.0)
    src.start(0.0)
    src.read(3.85)
    m = src.predict(1.0, 0.1)
    np.testing.assert_array_equal(_rows(m)[1:], np.tile(src._data[-1], (10, 1)))
    assert src.read(4.0) is None and src.finished
    assert src.predict(1.0, 0.1) is None


@pytest.mark.parametrize(
    "horizon_s, dt, name",
    [
        (0.0, 0.01, "horizon_s"),
        (-1.0, 0.01, "horizon_s"),
        (math.nan, 0.01, "horizon_s"),
        (math.inf, 0.01, "horizon_s"),
        ("2", 0.01, "horizon_s"),
        (None, 0.01, "horizon_s"),
        (PREDICT_HORIZON_MAX_S * 1.01, 0.01, "horizon_s"),
        (2.0, 0.0, "dt"),
        (2.0, -0.01, "dt"),
        (2.0, math.nan, "dt"),
        (2.0, -math.inf, "dt"),
        (2.0, 1e-9, "dt"),  # 2e9 nodes
    ],
)
def test_bad_arguments_name_the_argument(horizon_s, dt, name, seaway):
    replay = ReplaySource(_recording())
    replay.start(0.0)
    replay.read(0.0)
    seaway.start(0.0)
    seaway.read(0.0)
    for src in (replay, seaway):
        with pytest.raises(SeacueError, match=f"predict: {name}"):
            src.predict(horizon_s, dt)
    # Checked before anything else: also before the first read.
    replay.start(0.0)
    seaway.start(0.0)
    for src in (replay, seaway):
        with pytest.raises(SeacueError, match=f"predict: {name}"):
            src.predict(horizon_s, dt)


def test_nodes_cover_the_horizon():
    np.testing.assert_allclose(predict_nodes(1.5, 0.01), 0.01 * np.arange(151), atol=1e-15)
    t = predict_nodes(1.0, 0.3)  # not a multiple: the last node is just beyond
    np.testing.assert_allclose(t, [0.0, 0.3, 0.6, 0.9, 1.2], atol=1e-15)
    assert predict_nodes(0.01, 0.5).tolist() == [0.0, 0.5]


def test_sources_without_prediction_do_not_have_the_method():
    # The service reads getattr(source, "predict", None) as "cannot predict".
    assert not hasattr(UdpSource, "predict")
