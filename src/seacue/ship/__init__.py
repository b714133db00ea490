"""Ship motion: wave spectra, linear seas and the motion felt on a ship's bridge.

- :func:`jonswap_spectrum`, :func:`pierson_moskowitz_spectrum`, :func:`cos2s_spreading`:
  spectra in the DNV-RP-C205 form.
- :func:`cosn_spreading`, :func:`phillips_spectrum`, :func:`directional_wavenumber_spectrum`,
  :func:`dispersion_omega`, :func:`dispersion_wavenumber`, :func:`group_velocity`: the
  wavenumber-plane spectra and finite-depth dispersion used by the FFT ocean.
- :class:`OceanSurface`: a periodic FFT ocean patch (Tessendorf) with slopes and choppy
  displacement; :class:`OceanFrame`, :class:`OceanComponents` (its waves as components).
- :class:`WaveComponents`: a sea as a seeded sum of linear wave components.
- :class:`LinearSeakeeping`, :class:`LinearShipParams`: linear heave, roll and pitch and the
  specific force and angular velocity at a lever arm (the bridge), as
  :class:`seacue.motion.VehicleMotion`.

Manoeuvring (the MMG standard method with roll, heave and pitch, wind, current and drift):

- :class:`ShipParams` and the presets :data:`KVLCC2`, :data:`KVLCC2_MODEL`, :data:`BULK_160`,
  :data:`YACHT_12` (:func:`ship_preset` by name).
- :class:`ModelConfig`, :class:`ShipModel`: the equations; :class:`CompiledShip`: the
  RK4 step compiled to C with CasADi (runs, batches, single steps); :func:`reference_run`.
- :class:`Scenario`, :class:`ShipSimulation`: the stepping simulation for the cue.
- :class:`Maneuvers`: turning circles and zig-zags.

Importing :mod:`seacue.ship` does not import CasADi; the model functions do when built.
"""

from seacue.ship.compiled import CompiledShip, reference_run
from seacue.ship.dynamics import ModelConfig, ShipModel
from seacue.ship.linear import CARGO_160, LinearSeakeeping, LinearShipParams
from seacue.ship.maneuvers import Maneuvers, TurningResult, ZigzagResult
from seacue.ship.presets import (
    BULK_160,
    KVLCC2,
    KVLCC2_MODEL,
    PRESETS,
    YACHT_12,
    ShipParams,
    ship_preset,
)
from seacue.ship.simulation import (
    SCENARIOS,
    Scenario,
    ShipRun,
    ShipSimulation,
    scenario_preset,
)
from seacue.ship.waves.components import WaveComponents
from seacue.ship.waves.ocean import OceanFrame, OceanSurface
from seacue.ship.waves.sampling import OceanComponents
from seacue.ship.waves.spectra import (
    cos2s_spreading,
    cosn_spreading,
    directional_wavenumber_spectrum,
    dispersion_omega,
    dispersion_wavenumber,
    group_velocity,
    jonswap_period_ratios,
    jonswap_spectrum,
    phillips_spectrum,
    pierson_moskowitz_spectrum,
    pressure_attenuation,
    spectral_moment,
    spreading_directions,
)

__all__ = [
    "CARGO_160",
    "LinearSeakeeping",
    "LinearShipParams",
    "OceanComponents",
    "OceanFrame",
    "OceanSurface",
    "WaveComponents",
    "cos2s_spreading",
    "cosn_spreading",
    "directional_wavenumber_spectrum",
    "dispersion_omega",
    "dispersion_wavenumber",
    "group_velocity",
    "jonswap_period_ratios",
    "jonswap_spectrum",
    "phillips_spectrum",
    "pierson_moskowitz_spectrum",
    "pressure_attenuation",
    "spectral_moment",
    "spreading_directions",
]

# Manoeuvring (MMG): kept as a separate block.
__all__ += [
    "BULK_160",
    "KVLCC2",
    "KVLCC2_MODEL",
    "PRESETS",
    "SCENARIOS",
    "YACHT_12",
    "CompiledShip",
    "Maneuvers",
    "ModelConfig",
    "Scenario",
    "ShipModel",
    "ShipParams",
    "ShipRun",
    "ShipSimulation",
    "TurningResult",
    "ZigzagResult",
    "reference_run",
    "scenario_preset",
    "ship_preset",
]
