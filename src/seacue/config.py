"""Helpers for reading TOML configuration with errors that name the file, key and range.

Every reader takes ``where``, a dotted location such as ``"rig.toml: rig.stroke"``, and puts it
at the start of its message, so a user sees exactly what to fix.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from seacue.errors import ConfigError

__all__ = ["check_keys", "get_bool", "get_float", "get_floats", "get_str", "load_toml"]


def load_toml(path: str | Path) -> dict[str, Any]:
    """Parse a TOML file; a missing file or a syntax error becomes a :class:`ConfigError`."""
    p = Path(path)
    try:
        with p.open("rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError:
        raise ConfigError(f"{p}: no such config file") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{p}: invalid TOML: {exc}") from None


def check_keys(table: Mapping[str, Any], allowed: Iterable[str], where: str) -> None:
    """Raise on any key of ``table`` not in ``allowed``, listing the valid keys."""
    valid = sorted(allowed)
    unknown = sorted(set(table) - set(valid))
    if unknown:
        raise ConfigError(
            f"{where}: unknown key(s) {', '.join(unknown)}; valid keys: {', '.join(valid)}"
        )


def get_float(
    table: Mapping[str, Any],
    key: str,
    where: str,
    lo: float = -math.inf,
    hi: float = math.inf,
    default: float | None = None,
) -> float:
    """``table[key]`` as a float in ``[lo, hi]`` (``default`` if absent and given)."""
    if key not in table:
        if default is None:
            raise ConfigError(f"{where}.{key}: required key is missing")
        return float(default)
    return _number(table[key], f"{where}.{key}", lo, hi)


def _number(v: Any, name: str, lo: float, hi: float) -> float:
    """``v`` as a finite float in ``[lo, hi]``; ``name`` says where it came from."""
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise ConfigError(f"{name}: expected a number, got {v!r}")
    f = float(v)
    if not (math.isfinite(f) and lo <= f <= hi):
        raise ConfigError(f"{name}: {f} is outside the allowed range [{lo}, {hi}]")
    return f


def get_floats(
    table: Mapping[str, Any],
    key: str,
    where: str,
    n: int | None = None,
    lo: float = -math.inf,
    hi: float = math.inf,
) -> list[float]:
    """``table[key]`` as a list of floats (of length ``n`` if given), each in ``[lo, hi]``."""
    if key not in table:
        raise ConfigError(f"{where}.{key}: required key is missing")
    v = table[key]
    if not isinstance(v, list):
        raise ConfigError(f"{where}.{key}: expected a list of numbers, got {v!r}")
    if n is not None and len(v) != n:
        raise ConfigError(f"{where}.{key}: expected {n} values, got {len(v)}")
    return [_number(x, f"{where}.{key}[{i}]", lo, hi) for i, x in enumerate(v)]


def get_bool(table: Mapping[str, Any], key: str, where: str, default: bool) -> bool:
    """``table[key]`` as a boolean (``default`` if absent)."""
    v = table.get(key, default)
    if not isinstance(v, bool):
        raise ConfigError(f"{where}.{key}: expected true or false, got {v!r}")
    return v


def get_str(
    table: Mapping[str, Any],
    key: str,
    where: str,
    default: str | None,
    choices: Iterable[str] | None = None,
) -> str | None:
    """``table[key]`` as a string (``default`` if absent), one of ``choices`` if given."""
    v = table.get(key, default)
    if v is not None and not isinstance(v, str):
        raise ConfigError(f"{where}.{key}: expected a string, got {v!r}")
    if choices is not None:
        allowed = tuple(choices)
        if v not in allowed:
            raise ConfigError(f"{where}.{key}: {v!r} is not one of {', '.join(allowed)}")
    return v
