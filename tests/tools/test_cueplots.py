"""The washout plots: only the channels a set has, one unit per axis and labelled, curves that
do not hide each other, and the set named in every title (checked on the figure objects)."""

import json

import pytest

from seacue.cli import main
from seacue.cueing.classical import FLIGHT_CLASSICAL, SHIP_ATTITUDE, ClassicalWashout
from seacue.tools.cueplots import (
    active_channels,
    bode_figure,
    channel_response_at,
    plot_washout,
    steps_figure,
    vestibular_figure,
)

pytest.importorskip("matplotlib")
DT = 0.02


def _legend(ax):
    leg = ax.get_legend()
    assert leg is not None, ax.get_title()
    return [t.get_text() for t in leg.get_texts()]


def test_channels_a_set_has():
    flight = ClassicalWashout(FLIGHT_CLASSICAL, DT)
    ship = ClassicalWashout(SHIP_ATTITUDE, DT)
    # The flight set has no attitude channel; the ship set's rotational channel carries yaw
    # only (roll and pitch go through the attitude channel).
    assert active_channels(flight) == {
        "acceleration": ("x", "y", "z"),
        "tilt": ("x", "y"),
        "rate": ("roll", "pitch", "yaw"),
    }
    assert active_channels(ship)["rate"] == ("yaw",)
    assert active_channels(ship)["attitude"] == ("roll", "pitch")
    assert "attitude" not in channel_response_at(flight, 0.6)


def test_bode_names_the_set_and_hides_no_curve():
    fig = bode_figure(ClassicalWashout(FLIGHT_CLASSICAL, DT), "preset flight")
    assert "preset flight" in fig._suptitle.get_text()
    axes = fig.axes
    assert len(axes) == 2 * 3  # gain and phase of three channels: no attitude column
    titles = [a.get_title() for a in axes if a.get_title()]
    assert not any("attitude" in t for t in titles)
    for a in axes:
        assert a.get_ylabel() in ("gain [dB]", "phase [deg]")
    mag = axes[:3]
    # x and y have the same filters: drawn once, named together; z differs and has its own
    # line style, so neither hides the other.
    assert _legend(mag[0]) == ["x = y", "z", "wave periods 4-20 s"]
    assert _legend(mag[2]) == ["roll = pitch = yaw", "wave periods 4-20 s"]
    for a in axes:
        styles = [(ln.get_linestyle(), ln.get_linewidth()) for ln in a.get_lines()]
        assert len(set(styles)) == len(styles)
    for a in axes[3:]:
        assert a.get_xlabel() == "frequency [rad/s]"
    ship = bode_figure(ClassicalWashout(SHIP_ATTITUDE, DT), "preset ship")
    assert len(ship.axes) == 2 * 4
    assert _legend(ship.axes[2]) == ["yaw", "wave periods 4-20 s"]
    assert _legend(ship.axes[3]) == ["roll = pitch", "wave periods 4-20 s"]


def test_steps_one_unit_per_axis():
    fig = steps_figure(ClassicalWashout(FLIGHT_CLASSICAL, DT), "w.toml (preset flight)", 20.0)
    assert "w.toml (preset flight)" in fig._suptitle.get_text()
    axes = fig.axes
    assert len(axes) == 8
    for k, a in enumerate(axes):
        unit = "position [m]" if k < 4 else "angle [deg]"
        assert a.get_ylabel() == unit
        names = _legend(a)
        # Only DOFs of that unit on the axis.
        allowed = {"x", "y", "z", "no translation"} if k < 4 else {"roll", "pitch", "yaw"}
        assert set(names) <= allowed, names
        if k >= 4:
            assert a.get_xlabel() == "time [s]"
    assert axes[0].get_title() == "step: 1 m/s^2 forward specific force"
    assert _legend(axes[4]) == ["pitch"]  # surge step: the tilt pitches the platform
    assert axes[4].get_legend().get_title().get_text() == "zero: roll, yaw"
    assert _legend(axes[2]) == ["no translation"]  # a yaw-rate step moves nothing linearly


def test_vestibular_titles_labels_legends():
    fig = vestibular_figure()
    assert "Vestibular models" in fig._suptitle.get_text()
    oto, can = fig.axes
    assert _legend(oto) == ["x = y = z"] and _legend(can) == ["roll", "pitch", "yaw"]
    for a in (oto, can):
        assert a.get_ylabel() and a.get_xlabel() == "time [s]" and a.get_title()


def test_plot_washout_writes_the_files(tmp_path):
    res = plot_washout(ClassicalWashout(SHIP_ATTITUDE, DT), tmp_path, "preset ship")
    for name in ("bode.png", "steps.png", "vestibular.png"):
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert res["channels"]["rate"] == ["yaw"]
    assert set(res["at_10s_period"]["rate"]) == {"yaw"}
    json.dumps(res)  # printable with --json


def test_cli_prints_only_the_channels_of_the_set(tmp_path, capsys):
    args = ["washout", "plot", "--preset", "flight", "--rate", "50", "--out", str(tmp_path)]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert out.startswith("washout preset flight\n")
    assert "attitude" not in out and "rate at a 10 s period: roll" in out
    # (An unknown preset is refused by the argument parser: tests/test_cli.py.)
