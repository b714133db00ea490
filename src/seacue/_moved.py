"""Public names that moved: the old path keeps working for a while, with a warning.

The modules that moved when the package was split into layers (docs/architecture.md) are
listed in :data:`MOVED_MODULES`. Importing an old path gives a stand-in module whose names
come from the new modules, with a :class:`DeprecationWarning` that names the new path;
:func:`install` puts the finder that does this on :data:`sys.meta_path` (after the normal
finders: a module that exists is always found first). :func:`moved_attribute` serves a
package's ``__getattr__`` for a name that moved out of the package (``seacue.tools``).

The table holds module names only, as strings: nothing here imports a module before it is
asked for, so this core module depends on no layer.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import sys
import types
import warnings
from collections.abc import Sequence
from typing import Any

__all__ = ["MOVED_MODULES", "install", "moved_attribute", "warn_moved"]

#: Old module path -> the modules its public names are in now (searched in this order).
MOVED_MODULES: dict[str, tuple[str, ...]] = {
    "seacue.ccache": ("seacue.compiled.cache",),
    "seacue.configtools": ("seacue.config",),
    "seacue.cueing.evaluate": ("seacue.tools.evaluate",),
    "seacue.cueing.filters": ("seacue.filters",),
    "seacue.cueing.plots": ("seacue.tools.cueplots",),
    "seacue.cueing.washfast": ("seacue.cueing.compiled",),
    "seacue.platform.codec": (
        "seacue.link.codec",
        "seacue.link.session",
        "seacue.platform.setpoint",
    ),
    "seacue.platform.fkfast": ("seacue.platform.forward",),
    "seacue.platform.limitfast": ("seacue.platform.compiled",),
    "seacue.platform.mockmoog": ("seacue.rigsim.moog",),
    "seacue.platform.mockproc": ("seacue.rigsim.process",),
    "seacue.platform.mockrig": ("seacue.rigsim.native", "seacue.rigsim.actuators"),
    "seacue.platform.mockserve": ("seacue.rigsim.server",),
    "seacue.platform.mocktemplate": ("seacue.rigsim.template",),
    "seacue.platform.moog": ("seacue.link.moog",),
    "seacue.platform.native": ("seacue.link.native", "seacue.link.nativecodec"),
    "seacue.platform.rigconfig": ("seacue.service.rigfile",),
    "seacue.platform.template": ("seacue.link.template",),
    "seacue.platform.transport": ("seacue.link.transport",),
    "seacue.ship.components": ("seacue.ship.waves.components",),
    "seacue.ship.ocean": ("seacue.ship.waves.ocean",),
    "seacue.ship.oceanplot": ("seacue.tools.oceanplots",),
    "seacue.ship.oceanpoints": ("seacue.ship.waves.sampling",),
    "seacue.ship.report": ("seacue.tools.shipreport",),
    "seacue.ship.runner": ("seacue.ship.compiled",),
    "seacue.ship.seastates": ("seacue.ship.waves.seastates",),
    "seacue.ship.spectra": ("seacue.ship.waves.spectra",),
    "seacue.tools.imulog": ("seacue.imu.readers", "seacue.imu.log"),
    "seacue.tools.imumotion": ("seacue.imu.motion",),
    "seacue.tools.imutext": ("seacue.imu.text",),
    "seacue.tools.ulog": ("seacue.imu.ulog",),
    "seacue.tools.witmotion": ("seacue.imu.witmotion",),
}


def _stacklevel() -> int:
    """The stack level of the first frame outside this module (so that a warning points at
    the user's ``import`` line). Frames of the import machinery are not counted: the
    :mod:`warnings` module skips them itself."""
    level = 1
    frame: types.FrameType | None = sys._getframe(2)  # the caller of warn_moved
    while frame is not None and frame.f_code.co_filename in (
        __file__,
        "<frozen importlib._bootstrap>",
        "<frozen importlib._bootstrap_external>",
    ):
        if "importlib" not in frame.f_code.co_filename:
            level += 1
        frame = frame.f_back
    return level + 1


def warn_moved(old: str, new: str, skip: int = 0) -> None:
    """Warn that ``old`` is now ``new`` (a :class:`DeprecationWarning`), attributed to the
    first frame outside this module, or ``skip`` frames further out."""
    warnings.warn(
        f"{old} moved to {new}; the old name will be removed in a later release",
        DeprecationWarning,
        stacklevel=_stacklevel() + skip,
    )


def moved_attribute(old_module: str, name: str, new_module: str) -> Any:
    """``name`` from ``new_module``, with a warning that ``old_module.name`` moved there
    (for a module's ``__getattr__``: the warning points at the line that read the name)."""
    warn_moved(f"{old_module}.{name}", f"{new_module}.{name}", skip=1)
    return getattr(importlib.import_module(new_module), name)


class _MovedModule(types.ModuleType):
    """The stand-in at an old path: its attributes are those of the new modules."""

    def __init__(self, name: str, targets: Sequence[str]) -> None:
        super().__init__(name, f"Moved to {', '.join(targets)}.")
        self._targets = tuple(importlib.import_module(t) for t in targets)
        names: list[str] = []
        for module in self._targets:
            names += [n for n in getattr(module, "__all__", ()) if n not in names]
        self.__all__ = names

    def __getattr__(self, name: str) -> Any:
        for module in self._targets:
            if hasattr(module, name):
                return getattr(module, name)
        raise AttributeError(f"module {self.__name__!r} has no attribute {name!r}")

    def __dir__(self) -> list[str]:
        return sorted(set(super().__dir__()) | set(self.__all__))


class _MovedLoader(importlib.abc.Loader):
    def create_module(self, spec: importlib.machinery.ModuleSpec) -> types.ModuleType:
        targets = MOVED_MODULES[spec.name]
        warn_moved(spec.name, " and ".join(targets))
        return _MovedModule(spec.name, targets)

    def exec_module(self, module: types.ModuleType) -> None:
        pass  # everything is in the stand-in already


class _MovedFinder(importlib.abc.MetaPathFinder):
    def find_spec(
        self, fullname: str, path: Sequence[str] | None, target: types.ModuleType | None = None
    ) -> importlib.machinery.ModuleSpec | None:
        if fullname not in MOVED_MODULES:
            return None
        return importlib.machinery.ModuleSpec(fullname, _MovedLoader())


def install() -> None:
    """Put the finder of old module paths on :data:`sys.meta_path` (once)."""
    if not any(isinstance(f, _MovedFinder) for f in sys.meta_path):
        sys.meta_path.append(_MovedFinder())
