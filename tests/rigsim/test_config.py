"""The mock rig's set-up: its tables merged with the options of ``seacue mock-rig``."""

import pytest

from seacue.errors import ConfigError
from seacue.link.moog import MoogConfig
from seacue.link.template import TemplateConfig
from seacue.rigsim.actuators import MockRigParams
from seacue.rigsim.config import (
    DEFAULT_HOST,
    DEFAULT_PORT,
    listen_address,
    mock_rig_params,
    moog_with,
    template_with,
)


def test_listen_address_defaults_link_url_and_options():
    assert listen_address() == (DEFAULT_HOST, DEFAULT_PORT) == ("127.0.0.1", 7701)
    # The service config's udp link gives the default; an option wins over it, one by one.
    url = "udp://127.0.0.2:7800"
    assert listen_address(url) == ("127.0.0.2", 7800)
    assert listen_address(url, port=0) == ("127.0.0.2", 0)
    assert listen_address(url, host="0.0.0.0") == ("0.0.0.0", 7800)
    # On a serial port (or with a serial link) there is no UDP address to take.
    assert listen_address(url, serial_url="loop://") == (DEFAULT_HOST, DEFAULT_PORT)
    assert listen_address("serial:///dev/ttyUSB0?baud=115200") == (DEFAULT_HOST, DEFAULT_PORT)


def test_mock_rig_params_options_win_over_the_table():
    table = {"timeout_s": 1.0, "ramp_speed": 0.2, "power_up_s": 0.0}
    p = mock_rig_params(table)
    assert (p.timeout_s, p.ramp_speed, p.power_up_s) == (1.0, 0.2, 0.0)
    p = mock_rig_params(table, timeout_s=0.5, ramp_speed=0.05)
    assert (p.timeout_s, p.ramp_speed, p.power_up_s) == (0.5, 0.05, 0.0)
    assert table == {"timeout_s": 1.0, "ramp_speed": 0.2, "power_up_s": 0.0}  # not changed
    assert mock_rig_params({}) == MockRigParams()
    with pytest.raises(ConfigError, match=r"mock_rig.timeout_s must be in .* \(--timeout\)$"):
        mock_rig_params({}, timeout_s=0.0, where="--timeout")


def test_template_with_replaces_only_what_is_given():
    base = TemplateConfig(bits=12, start="<1>")
    assert template_with(base) is base
    frame = "<A1>,<A2>,<A3>,<A4>,<A5>,<A6>!"
    t = template_with(base, frame=frame, encoding="decimal", stop="<2>")
    assert (t.format, t.bits, t.binary, t.start, t.stop) == (
        frame,
        12,
        False,
        "<1>",
        "<2>",
    )
    assert template_with(t, encoding="binary").binary is True
    with pytest.raises(ConfigError, match=r"template\.bits must be an integer in 1\.\.32"):
        template_with(base, bits=40)  # the new config is validated like any other


def test_moog_with_replaces_only_what_is_given():
    base = MoogConfig(length_offset=0.5)
    assert moog_with(base) is base
    m = moog_with(base, mode="length", heave_sign=-1.0)
    assert (m.mode, m.heave_sign, m.length_offset) == ("length", -1.0, 0.5)
    with pytest.raises(ConfigError, match=r"moog\.mode must be 'dof' or 'length'"):
        moog_with(base, mode="pose")
