"""Ship benchmark: standard manoeuvres against shipmmg and the MMG paper, and speed.

Prints one JSON object:

- ``maneuvers``: the KVLCC2 L7 model at U0 = 1.179 m/s and the self-propulsion rate
  (11.852 rps), rudder rate 15.8 deg/s: 35 deg turning circle, 10/10 and 20/20 zig-zag, with
  seacue's indices (3-DOF, the MMG equations; and 4-DOF for the heel), the independent
  reference of ``tests/data/kvlcc2_l7_maneuvers.csv`` (the MMG equations written again,
  SciPy RK45 at rtol 1e-10), shipmmg's on the same manoeuvre and the values the MMG paper
  reports (Yasukawa & Yoshimura 2015, section 4).
- ``ocean``: the FFT ocean's frame and sampling cost against numpy's inverse real FFT of the
  same size, timed interleaved (the measurements of ``benchmarks/ocean.py``).
- ``speed``: one simulated hour at a fixed 0.1 s step of the 3-DOF model, compiled, as the
  plain-Python RK4 reference, and shipmmg's adaptive RK45 on a gentle one-hour turn, in the
  same run, as ratios; the 4-DOF model (the source paper's 0.475 s for 4-DOF is quoted, not
  measured here, and no ratio is formed with it); the 6-DOF model with wind, drift and the
  default 64-component sea as a real-time factor (integration alone and with the bridge
  motion at every sample); a batch of 100 ships for an hour (states kept every second); the
  cost of one real-time tick at dt = 0.01 s.

shipmmg (0.0.11) is run with the KVLCC2 L7 parameters of the MMG paper (x_P = -0.48,
k2 = -0.1385) at the same speed and propeller rate, with the rudder ramped at 15.8 deg/s
(its turning example puts the rudder over instantly). What still differs, in shipmmg: the
wake w_P = w_P0 exp(-4 beta_P^2) instead of the paper's C1/C2 formula, U and beta from
v - x_G r while v' = v / U, and the sway velocity integrated in the equations is the same
midship velocity but its position is that of midship too (as here).

The machine is shared: timings are medians of repeated runs and the ratios (same run) are
the figures to read.
"""

from __future__ import annotations

import json
import math
import os
import statistics
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from seacue.ship.compiled import CompiledShip, reference_run
from seacue.ship.dynamics import ModelConfig
from seacue.ship.maneuvers import Maneuvers, _extrema, _interp_at
from seacue.ship.presets import KVLCC2_MODEL
from seacue.ship.simulation import Scenario, ShipSimulation

SHIP = KVLCC2_MODEL
U0 = 1.179
RATE = math.radians(15.8)
PAPER = {
    "turning_35": {"advance_L": 3.1, "tactical_diameter_L": 3.1},
    "zigzag_10_10": {"first_overshoot_deg": 5.0},
    "zigzag_20_20": {},
}


def _median(f, n):
    ts = []
    out = None
    for _ in range(n):
        t0 = time.perf_counter()
        out = f()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), out


def _shipmmg_params():
    from shipmmg.mmg_3dof import Mmg3DofBasicParams, Mmg3DofManeuveringParams

    s, h, p, r = SHIP, SHIP.hull, SHIP.propeller, SHIP.rudder
    m = s.mass
    q = 0.5 * s.rho * s.length**2 * s.draught
    basic = Mmg3DofBasicParams(
        L_pp=s.length,
        B=s.beam,
        d=s.draught,
        x_G=s.x_g,
        D_p=p.D_P,
        m=m,
        I_zG=s.i_zg,
        A_R=r.A_R,
        η=p.D_P / r.H_R,
        m_x=h.m_x * q,
        m_y=h.m_y * q,
        J_z=h.J_z * q * s.length**2,
        f_α=r.f_alpha,
        ϵ=r.epsilon,
        t_R=r.t_R,
        x_R=r.x_R * s.length,
        a_H=r.a_H,
        x_H=r.x_H * s.length,
        γ_R_minus=r.gamma_R_minus,
        γ_R_plus=r.gamma_R_plus,
        l_R=r.l_R,
        κ=r.kappa,
        t_P=p.t_P,
        w_P0=p.w_P0,
        x_P=p.x_P,
    )
    man = Mmg3DofManeuveringParams(
        k_0=p.k0,
        k_1=p.k1,
        k_2=p.k2,
        R_0_dash=h.R_0,
        X_vv_dash=h.X_vv,
        X_vr_dash=h.X_vr,
        X_rr_dash=h.X_rr,
        X_vvvv_dash=h.X_vvvv,
        Y_v_dash=h.Y_v,
        Y_r_dash=h.Y_r,
        Y_vvv_dash=h.Y_vvv,
        Y_vvr_dash=h.Y_vvr,
        Y_vrr_dash=h.Y_vrr,
        Y_rrr_dash=h.Y_rrr,
        N_v_dash=h.N_v,
        N_r_dash=h.N_r,
        N_vvv_dash=h.N_vvv,
        N_vvr_dash=h.N_vvr,
        N_vrr_dash=h.N_vrr,
        N_rrr_dash=h.N_rrr,
    )
    return basic, man


def _shipmmg_turn(duration, rudder_deg, dt=0.1):
    from shipmmg.mmg_3dof import simulate_mmg_3dof

    basic, man = _shipmmg_params()
    t = np.arange(0.0, duration + dt / 2, dt)
    delta = np.minimum(RATE * t, math.radians(rudder_deg))
    sol = simulate_mmg_3dof(basic, man, t, delta, np.full(t.size, SHIP.rps), u0=U0)
    y = sol.sol(t)
    return t, y


def _indices_turn(t, x, y, psi):
    L = SHIP.length
    t90, adv = _interp_at(t, psi, x, math.pi / 2)
    _, trans = _interp_at(t, psi, y, math.pi / 2)
    t180, tact = _interp_at(t, psi, y, math.pi)
    return {
        "advance_L": adv / L,
        "transfer_L": trans / L,
        "tactical_diameter_L": tact / L,
        "t90_s": t90,
        "t180_s": t180,
    }


def _shipmmg_zigzag(angle_deg, duration=200.0, dt=0.05):
    from shipmmg.mmg_3dof import zigzag_test_mmg_3dof

    basic, man = _shipmmg_params()
    t = np.arange(0.0, duration + dt / 2, dt)
    out = zigzag_test_mmg_3dof(
        basic,
        man,
        math.radians(angle_deg),
        math.radians(angle_deg),
        t,
        np.full(t.size, SHIP.rps),
        δ_rad_rate=RATE,
        u0=U0,
    )
    r = np.asarray(out[3])
    psi = np.asarray(out[6])
    pt, pv = _extrema(t, psi, r)
    a = math.radians(angle_deg)
    return {
        "overshoots_deg": [math.degrees(abs(v) - a) for v in pv[:4]],
        "peak_times_s": pt[:4],
    }


def _reference():
    path = Path(__file__).resolve().parents[1] / "tests" / "data" / "kvlcc2_l7_maneuvers.csv"
    rows = [ln.split(",") for ln in path.read_text().splitlines() if ln and ln[0] != "#"]
    return {name: float(val) for name, val, _ in rows[1:]}


def maneuvers():
    ref = _reference()
    m3 = Maneuvers(SHIP, dt=0.1, dof=3)
    m4 = Maneuvers(SHIP, dt=0.1, dof=4)
    turn3 = m3.turning(35.0).as_dict()
    turn4 = m4.turning(35.0).as_dict()
    t, y = _shipmmg_turn(120.0, 35.0)
    ship_turn = _indices_turn(t, y[3], y[4], y[5])
    res = {
        "turning_35": {
            "seacue_3dof": {
                k: turn3[k]
                for k in (
                    "advance_L",
                    "transfer_L",
                    "tactical_diameter_L",
                    "t90_s",
                    "t180_s",
                    "steady_diameter_L",
                    "speed_ratio",
                )
            },
            "seacue_4dof": {
                k: turn4[k]
                for k in ("advance_L", "tactical_diameter_L", "heel_steady_deg", "heel_max_deg")
            },
            "independent_reference": {
                k: ref[f"turning_35.{k}"]
                for k in ("advance_L", "transfer_L", "tactical_diameter_L", "t90_s")
            },
            "shipmmg": ship_turn,
            "mmg_paper": PAPER["turning_35"],
        }
    }
    for a in (10.0, 20.0):
        z = m3.zigzag(a).as_dict()
        res[f"zigzag_{a:.0f}_{a:.0f}"] = {
            "seacue_3dof": {
                "overshoots_deg": z["overshoots_deg"],
                "peak_times_s": z["peak_times_s"],
            },
            "independent_reference": {
                "overshoots_deg": [
                    ref[f"zigzag_{a:.0f}_{a:.0f}.overshoot_{k}_deg"] for k in (1, 2, 3, 4)
                ],
                "peak_times_s": [ref[f"zigzag_{a:.0f}_{a:.0f}.peak_{k}_s"] for k in (1, 2, 3, 4)],
            },
            "shipmmg": _shipmmg_zigzag(a),
            "mmg_paper": PAPER[f"zigzag_{a:.0f}_{a:.0f}"],
        }
    return res


def speed():
    n = 36000
    cs = CompiledShip(SHIP, ModelConfig(dof=3), 0.1, chunk=600)
    x0 = cs.model.initial_state()
    p = cs.model.params()
    u = np.zeros((n, 5))
    u[:, 0] = math.radians(5.0)
    u[:, 1] = SHIP.rps
    t_c, xc = _median(lambda: cs.run(x0, u, p), 9)
    t0 = time.perf_counter()
    xr = reference_run(SHIP, cs.config, 0.1, x0, u, p)
    t_ref = time.perf_counter() - t0
    agree = float(np.max(np.abs(xc - xr)))
    t_smg, _ = _median(lambda: _shipmmg_turn(3600.0, 5.0), 3)
    cs4 = CompiledShip(SHIP, ModelConfig(dof=4), 0.1, chunk=600)
    t_c4, _ = _median(lambda: cs4.run(cs4.model.initial_state(), u, cs4.model.params()), 9)
    # 6-DOF with wind, drift and the default scenario sea (8 x 8 = 64 components).
    sc = Scenario(
        ship="kvlcc2",
        hs=4.0,
        tp=11.0,
        wave_heading_deg=210.0,
        wind_speed=15.0,
        wind_from_deg=40.0,
        current_speed=0.5,
        rudder_times=(0.0,),
        rudder_deg=(5.0,),
    )
    sim = ShipSimulation(sc, 0.1)
    ctl = np.zeros((n, 5))
    ctl[:, 0] = math.radians(5.0)
    ctl[:, 1] = sim.ship.rps
    x6 = sim.state.copy()
    t6, x6run = _median(lambda: sim.engine.run(x6, ctl, sim.params), 5)
    ctl_all = np.vstack([ctl, ctl[-1:]])
    t6m, _ = _median(lambda: sim.engine.motion_series(x6run, ctl_all, sim.params, sim.lever), 5)
    # The same with a finer 16 x 9 = 144-component sea, same run.
    sim144 = ShipSimulation(replace(sc, n_frequencies=16, n_directions=9), 0.1)
    x144 = sim144.state.copy()
    t144, _ = _median(lambda: sim144.engine.run(x144, ctl, sim144.params), 5)
    # Batch of 100 ships, each with its own rudder and propeller rate, for an hour.
    nb = 100
    cb = CompiledShip(SHIP, ModelConfig(dof=3), 0.1, chunk=600, n_ships=nb)
    ub = np.zeros((n, nb, 5))
    ub[:, :, 0] = np.radians(np.linspace(-35.0, 35.0, nb))[None, :]
    ub[:, :, 1] = SHIP.rps * np.linspace(0.8, 1.2, nb)[None, :]
    pb = np.tile(cb.model.params(), (nb, 1))
    xb = np.tile(cb.model.initial_state(), (nb, 1))
    tb, _ = _median(lambda: cb.run_batch(xb, ub, pb, every=10), 3)
    # One real-time tick (step + bridge motion) at 100 Hz in the seaway scenario.
    tick = ShipSimulation(Scenario(**{**sc.__dict__}), 0.01)
    for _ in range(200):
        tick.step()
    ts = []
    for _ in range(2000):
        t0 = time.perf_counter()
        tick.step()
        ts.append(time.perf_counter() - t0)
    return {
        "hour_3dof_dt0.1": {
            "seacue_compiled_s": t_c,
            "seacue_reference_s": t_ref,
            "shipmmg_rk45_gentle_turn_s": t_smg,
            "reference_over_compiled": t_ref / t_c,
            "shipmmg_over_compiled": t_smg / t_c,
            "compiled_vs_reference_max_abs_diff": agree,
            "target_s": 0.025,
        },
        "hour_4dof_dt0.1": {
            "seacue_compiled_s": t_c4,
            "quoted_not_measured": {
                "source_paper_4dof_s": 0.475,
                "note": "the 4-DOF time reported by the project's source paper ('Data-driven "
                "ship motion simulation') on other hardware; a quotation, not a "
                "measurement in this run, so no ratio is formed",
            },
        },
        "six_dof_waves_dt0.1": {
            "n_wave_components": int(sim.config.n_waves),
            "integration_s_per_hour": t6,
            "real_time_factor": 3600.0 / t6,
            "with_bridge_motion_real_time_factor": 3600.0 / (t6 + t6m),
            "target_real_time_factor": 10000,
            "with_144_components_real_time_factor": 3600.0 / t144,
            "time_144_over_default": t144 / t6,
        },
        "batch_100_ships_hour_3dof_s": tb,
        "batch_output": "states every 1 s (every = 10 steps)",
        "batch_target_s": 2.0,
        "tick_dt0.01_seaway_us": {
            "median": 1e6 * statistics.median(ts),
            "p99": 1e6 * float(np.percentile(ts, 99)),
        },
    }


def _ocean_timings() -> dict[str, object]:
    """The measurements of benchmarks/ocean.py, beside this script (loaded by path)."""
    import importlib.util

    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "ocean.py")
    spec = importlib.util.spec_from_file_location("seacue_bench_ocean", path)
    assert spec is not None and spec.loader is not None, path
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.ocean_timings()


def main() -> None:
    out = {"ship": SHIP.name, "u0_m_s": U0, "rps": SHIP.rps}
    out["maneuvers"] = maneuvers()
    out["speed"] = speed()
    out["ocean"] = _ocean_timings()
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
