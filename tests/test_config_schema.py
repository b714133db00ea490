"""The configuration schema: field metadata checked when a dataclass is built (in code) and
when a TOML table is read, with messages that name the field, the value and what is allowed."""

from __future__ import annotations

import dataclasses
import math
import tomllib
from dataclasses import dataclass, field

import pytest

from seacue.config import (
    SPEC_KEY,
    check_fields,
    check_types,
    from_table,
    kwargs_from_table,
    read_table,
    spec,
)
from seacue.cueing.params import ClassicalParams
from seacue.errors import ConfigError
from seacue.link.moog import MoogConfig
from seacue.link.template import TemplateConfig
from seacue.platform.geometry import RigTable
from seacue.rigsim.actuators import MockRigParams
from seacue.service.config import (
    EXAMPLE_CONFIG,
    EngageSettings,
    LimitSettings,
    LinkSettings,
    PlausibleSettings,
    ServiceConfig,
    SourceSettings,
    TelemetrySettings,
    parse_config,
)


@dataclass(frozen=True)
class Toy:
    """One field of each kind the schema knows."""

    rate: float = field(default=10.0, metadata=spec("Hz", 1.0, 100.0))
    count: int = field(default=3, metadata=spec("", 1, 9))
    on: bool = field(default=True, metadata=spec())
    mode: str = field(default="a", metadata=spec(choices=("a", "b")))
    gains: tuple[float, float, float] = field(
        default=(1.0, 1.0, 1.0), metadata=spec("-", 0.0, 2.0, broadcast=True)
    )
    pair: tuple[float, float] | None = field(default=None, metadata=spec("m"))
    six: tuple[float, ...] = field(default=(0.0,) * 6, metadata=spec("m", -1.0, 1.0, n=6))
    sign: float = field(default=1.0, metadata=spec(choices=(1.0, -1.0)))
    names: tuple[str, ...] = field(default=(), metadata=spec(table="sub"))
    wait_s: float = field(default=0.5, metadata=spec("s", 0.0, 5.0, table="sub", key="wait"))
    derived: bool = field(default=False, metadata=spec(in_file=False))
    free: object = None  # no metadata: not checked, not a key

    def __post_init__(self) -> None:
        check_fields(self, "toy")
        if self.count == 7 and self.rate == 7.0:
            raise ConfigError("toy.count and toy.rate must not both be 7")


def test_values_built_in_code_are_coerced_to_their_type():
    t = Toy(rate=5, count=4.0, gains=0.5, pair=[1, 2], six=[0] * 6, names=["x"])
    assert t.rate == 5.0 and isinstance(t.rate, float)
    assert t.count == 4 and isinstance(t.count, int)
    assert t.gains == (0.5, 0.5, 0.5) and t.pair == (1.0, 2.0) and t.six == (0.0,) * 6
    assert t.names == ("x",)


@pytest.mark.parametrize(
    ("kw", "message"),
    [
        ({"rate": 0.5}, "toy.rate must be in [1.0, 100.0], got 0.5 Hz"),
        ({"rate": math.nan}, "toy.rate must be in [1.0, 100.0], got nan Hz"),
        ({"rate": "5"}, "toy.rate must be a number, got '5'"),
        ({"rate": True}, "toy.rate must be a number, got True"),
        ({"count": 10}, "toy.count must be an integer in 1..9, got 10"),
        ({"count": 2.5}, "toy.count must be an integer, got 2.5"),
        ({"on": 1}, "toy.on must be true or false, got 1"),
        ({"mode": "c"}, "toy.mode must be 'a' or 'b', got 'c'"),
        ({"gains": (1.0, 3.0, 1.0)}, "toy.gains values must be in [0.0, 2.0], got (1.0, 3.0, 1.0)"),
        ({"gains": (1.0, 1.0)}, "toy.gains must have 3 values, got 2"),
        ({"gains": "big"}, "toy.gains must be a number or 3 numbers, got 'big'"),
        ({"pair": (1.0, math.inf)}, "toy.pair values must be finite, got (1.0, inf)"),
        ({"six": (0.0,) * 5}, "toy.six must have 6 values, got 5"),
        ({"sign": 0.5}, "toy.sign must be 1.0 or -1.0, got 0.5"),
        ({"names": "x"}, "toy.sub.names must be strings, got 'x'"),
        ({"wait_s": 9.0}, "toy.sub.wait must be in [0.0, 5.0], got 9.0 s"),
        ({"derived": "no"}, "toy.derived must be true or false, got 'no'"),
    ],
)
def test_a_bad_value_built_in_code_names_field_value_and_range(kw, message):
    with pytest.raises(ConfigError) as exc:
        Toy(**kw)
    assert str(exc.value) == message


def test_reader_returns_the_keys_present_checked():
    kw = read_table(Toy, {"rate": 20, "gains": [1, 2, 0], "sub": {"wait": 1}}, "f.toml: toy")
    assert kw == {"rate": 20.0, "gains": (1.0, 2.0, 0.0), "wait_s": 1.0}  # no defaults
    t = from_table(Toy, {"mode": "b"}, "f.toml: toy", free="given")
    assert t.mode == "b" and t.free == "given" and t.rate == 10.0  # the dataclass's default


@pytest.mark.parametrize(
    ("table", "message"),
    [
        (
            {"rat": 1},
            "f.toml: toy: unknown key(s) rat; valid keys: count, gains, mode, on, pair, "
            "rate, sign, six, sub",
        ),
        ({"derived": True}, "f.toml: toy: unknown key(s) derived"),
        ({"free": 1}, "f.toml: toy: unknown key(s) free"),
        ({"sub": {"wiat": 1}}, "f.toml: toy.sub: unknown key(s) wiat; valid keys: names, wait"),
        ({"sub": 3}, "f.toml: toy.sub must be a table"),
        ({"rate": 500}, "f.toml: toy.rate: 500.0 is outside the allowed range [1.0, 100.0] Hz"),
        ({"rate": "x"}, "f.toml: toy.rate: expected a number, got 'x'"),
        ({"count": 0}, "f.toml: toy.count: 0 is outside the allowed range [1, 9]"),
        ({"count": 1.5}, "f.toml: toy.count: expected an integer, got 1.5"),
        ({"on": "yes"}, "f.toml: toy.on: expected true or false, got 'yes'"),
        ({"mode": "z"}, "f.toml: toy.mode: 'z' is not one of a, b"),
        ({"gains": [1, 5, 1]}, "f.toml: toy.gains[1]: 5.0 is outside the allowed range [0.0, 2.0]"),
        ({"pair": [1]}, "f.toml: toy.pair: expected 2 values, got 1"),
        ({"six": "x"}, "f.toml: toy.six: expected a list of 6 numbers, got 'x'"),
        ({"sub": {"names": [1]}}, "f.toml: toy.sub.names: expected a list of strings, got [1]"),
        (
            {"sub": {"wait": -1}},
            "f.toml: toy.sub.wait: -1.0 is outside the allowed range [0.0, 5.0] s",
        ),
    ],
)
def test_a_bad_table_names_file_key_and_what_is_allowed(table, message):
    with pytest.raises(ConfigError) as exc:
        read_table(Toy, table, "f.toml: toy")
    assert str(exc.value).startswith(message)


def test_an_error_between_fields_is_prefixed_with_the_table():
    with pytest.raises(ConfigError) as exc:
        from_table(Toy, {"count": 7, "rate": 7}, "f.toml: toy")
    assert str(exc.value) == "f.toml: toy: toy.count and toy.rate must not both be 7"


def test_types_of_a_plain_dataclass_and_tables_kept_as_keyword_arguments():
    @dataclass
    class Plain:
        times: tuple[float, ...] = ()
        name: str = ""

    check_types(Plain, {"times": [1, 2], "other": "left to the class"}, "w")
    with pytest.raises(ConfigError, match=r"^w\.times: expected a list of numbers, got 'x'$"):
        check_types(Plain, {"times": "x"}, "w")
    assert kwargs_from_table(MockRigParams, {"timeout_s": 1}, "f.toml", "mock_rig") == {
        "timeout_s": 1
    }
    with pytest.raises(ConfigError, match=r"^f\.toml: \[mock_rig\] must be a table$"):
        kwargs_from_table(MockRigParams, 3, "f.toml", "mock_rig")


# -- every settings class of seacue ------------------------------------------------------------

SETTINGS = {
    "service": ServiceConfig,
    "source": SourceSettings,
    "source.plausible": PlausibleSettings,
    "link": LinkSettings,
    "engage": EngageSettings,
    "limits": LimitSettings,
    "telemetry": TelemetrySettings,
    "": ClassicalParams,
    "moog": MoogConfig,
    "template": TemplateConfig,
    "mock_rig": MockRigParams,
    "rig": RigTable,
}


def _ranged():
    """(prefix, class, field name, label, low bound) of every field with a finite lower bound."""
    for prefix, cls in SETTINGS.items():
        for f in dataclasses.fields(cls):
            s = f.metadata.get(SPEC_KEY)
            if s is not None and s.choices is None and math.isfinite(s.lo):
                label = ".".join(p for p in (prefix, s.table, s.key or f.name) if p)
                yield pytest.param(cls, f.name, label, s.lo, id=f"{cls.__name__}.{f.name}")


@pytest.mark.parametrize(("cls", "name", "label", "lo"), list(_ranged()))
def test_every_settings_field_refuses_a_value_below_its_range_in_code(cls, name, label, lo):
    default = cls.__dataclass_fields__[name].default
    bad = lo - 1.0 if not isinstance(default, tuple) else (lo - 1.0,) * len(default)
    if isinstance(default, int) and not isinstance(default, bool):
        bad = int(lo) - 1
    with pytest.raises(ConfigError) as exc:
        cls(**{name: bad})
    assert str(exc.value).startswith(f"{label} ")  # the field's name, as in the file


@pytest.mark.parametrize(
    ("cls", "kw", "message"),
    [
        (
            SourceSettings,
            {"kind": "shp"},
            "source.kind must be 'ship', 'udp' or 'replay', got 'shp'",
        ),
        (SourceSettings, {"kind": "replay"}, "source.replay.file: required"),
        (SourceSettings, {"allow": ("",)}, 'source.udp.allow: expected a list of "host"'),
        (SourceSettings, {"listen": ("h", "p")}, "source.udp.listen must be (str, int), got"),
        (LinkSettings, {"protocol": "mog"}, "link.protocol must be 'native', 'moog' or 'template'"),
        (LinkSettings, {"url": "tcp://x:1"}, "link.url: unsupported transport URL"),
        (TelemetrySettings, {"format": "xls"}, "telemetry.format must be 'csv' or 'parquet'"),
        (LimitSettings, {"pose_limiter": "yes"}, "limits.pose_limiter must be true or false"),
        (ServiceConfig, {"mock_rig": {"ramp_speed": 100}}, "mock_rig.ramp_speed must be in"),
        (MoogConfig, {"mode": "pose"}, "moog.mode must be 'dof' or 'length', got 'pose'"),
        (MoogConfig, {"engage_word": "go"}, "moog.engage must be 'start' or 'engage'"),
        (TemplateConfig, {"bits": 33}, "template.bits must be an integer in 1..32, got 33"),
    ],
)
def test_settings_built_in_code_name_the_field_value_and_choices(cls, kw, message):
    with pytest.raises(ConfigError) as exc:
        cls(**kw)
    assert str(exc.value).startswith(message)


def test_the_example_config_shows_the_defaults_of_the_fields():
    # Defaults are written once, on the fields; the example file must show the same values.
    cfg = parse_config(tomllib.loads(EXAMPLE_CONFIG))
    base = ServiceConfig()
    for name in ("link", "engage", "limits", "telemetry", "washout", "moog", "template"):
        assert getattr(cfg, name) == getattr(base, name), name
    assert cfg.source == dataclasses.replace(base.source, scenario=cfg.source.scenario)
    for f in dataclasses.fields(ServiceConfig):
        if SPEC_KEY in f.metadata:
            assert getattr(cfg, f.name) == getattr(base, f.name), f.name
