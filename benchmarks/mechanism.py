"""Platform kinematics and codecs: timings as JSON (one object on stdout).

Run: python benchmarks/mechanism.py [--poses N] [--repeats R]

- Batch inverse kinematics: seacue's ``inverse_kinematics`` against a plain numpy reference
  (rotation matrices from ``Rz @ Ry @ Rx`` stacks, then one ``np.linalg.norm`` per leg) on the
  same poses in the same run; poses per second (median of R rounds) and the ratio
  (goal: >= 1, no slower).
- Forward kinematics: one Newton solve per sample along a 100 Hz trajectory, warm-started from
  the previous sample's pose (goal: median under 50 us), and cold from neutral; the default
  path runs the Newton steps compiled to C (``seacue.platform.forward``), the pure-Python
  Newton iteration is timed beside it in the same run.
- The pose limiter on an unreachable pose, the actuator rate limiter step, and one encode of
  each codec.

The machine may be shared: absolute times are noisy, so medians and ratios are reported.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

from seacue.frames import rot_x, rot_y, rot_z
from seacue.link.moog import MoogCodec
from seacue.link.nativecodec import NativeCodec
from seacue.link.template import TemplateCodec, TemplateConfig
from seacue.platform import (
    ActuatorRateLimiter,
    StewartGeometry,
    Workspace,
    forward_kinematics,
    inverse_kinematics,
)
from seacue.platform.chain import LimitChain
from seacue.platform.setpoint import Setpoint


def reference_ik(geometry: StewartGeometry, poses: np.ndarray) -> np.ndarray:
    """Plain numpy: stacked rotations, then each leg's norm."""
    rot = rot_z(poses[:, 5]) @ rot_y(poses[:, 4]) @ rot_x(poses[:, 3])
    t = poses[:, 0:3] - np.array([0.0, 0.0, geometry.home_height])
    out = np.empty((poses.shape[0], 6))
    for i in range(6):
        top = t + rot @ geometry.platform_joints[i]
        out[:, i] = np.linalg.norm(top - geometry.base_joints[i], axis=1)
    return out


def _per_call_us(fn, n: int) -> dict[str, float]:
    ts = np.empty(n)
    for i in range(n):
        t0 = time.perf_counter_ns()
        fn(i)
        ts[i] = (time.perf_counter_ns() - t0) / 1e3
    return {"median_us": float(np.median(ts)), "p99_us": float(np.percentile(ts, 99))}


def _rates(fns, poses: np.ndarray, repeats: int) -> list[float]:
    """Poses per second of each function, interleaved round by round (so that a change in
    the machine's load hits all of them alike); medians over the rounds."""
    rates = np.empty((repeats, len(fns)))
    for k in range(repeats):
        for j, fn in enumerate(fns):
            t0 = time.perf_counter()
            fn(poses)
            rates[k, j] = poses.shape[0] / (time.perf_counter() - t0)
    return [float(v) for v in np.median(rates, axis=0)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--poses", type=int, default=20000)
    ap.add_argument("--repeats", type=int, default=31)
    ap.add_argument("--fk-samples", type=int, default=3000)
    args = ap.parse_args()
    g = StewartGeometry.default()
    rng = np.random.default_rng(0)
    poses = np.column_stack(
        [rng.uniform(-0.1, 0.1, (args.poses, 3)), rng.uniform(-0.2, 0.2, (args.poses, 3))]
    )
    # Same answer first (so the timing compares like with like).
    err = float(np.max(np.abs(inverse_kinematics(g, poses) - reference_ik(g, poses))))
    ours, ref = (lambda q: inverse_kinematics(g, q)), (lambda q: reference_ik(g, q))
    seacue_rate, ref_rate = _rates([ours, ref], poses, args.repeats)
    small_seacue, small_ref = _rates([ours, ref], poses[:100], 300)

    # FK along a smooth 100 Hz trajectory: warm start from the previous solution.
    n = args.fk_samples
    t = np.arange(n) * 0.01
    traj = np.column_stack(
        [
            0.08 * np.sin(0.7 * t),
            0.05 * np.sin(0.5 * t + 1),
            0.06 * np.sin(0.9 * t),
            0.12 * np.sin(0.6 * t),
            0.10 * np.sin(0.8 * t + 2),
            0.15 * np.sin(0.4 * t),
        ]
    )
    lengths = inverse_kinematics(g, traj)
    state = {"q": traj[0].copy()}
    worst = [0.0]

    def fk_warm(i: int) -> None:
        q = forward_kinematics(g, lengths[i], state["q"])
        worst[0] = max(worst[0], float(np.max(np.abs(q - traj[i]))))
        state["q"] = q

    for i in range(min(200, n)):  # warm-up (and the C build if the cache is cold)
        forward_kinematics(g, lengths[i], traj[i])
    fk_warm_stats = _per_call_us(fk_warm, n)

    def fk_warm_python(i: int) -> None:
        state["q"] = forward_kinematics(g, lengths[i], state["q"], compiled=False)

    state["q"] = traj[0].copy()
    fk_python_stats = _per_call_us(fk_warm_python, n)
    fk_cold_stats = _per_call_us(lambda i: forward_kinematics(g, lengths[i]), n)

    ws = Workspace(g)
    far = np.array([0.3, 0.2, 0.25, 0.3, 0.2, 0.4])
    limiter = ActuatorRateLimiter(g, 0.01)
    band = (g.stroke[0] + 0.005, g.stroke[1] - 0.005)
    chain = LimitChain(g, 0.01, band)
    chain_plain = LimitChain(g, 0.01, band, compiled=False)
    native = NativeCodec(g)
    moog = MoogCodec(geometry=g)
    template = TemplateCodec(TemplateConfig(), g.stroke)
    sp = Setpoint.from_pose(g, traj[10])
    single_ik = _per_call_us(lambda i: inverse_kinematics(g, traj[i]), n)
    res = {
        "benchmark": "platform",
        "note": "shared machine: medians and ratios; absolute times are noisy",
        "load_average_1min": os.getloadavg()[0],
        "cores": os.cpu_count(),
        "batch_ik": {
            "poses": args.poses,
            "seacue_poses_per_s": seacue_rate,
            "numpy_reference_poses_per_s": ref_rate,
            "ratio_seacue_over_reference": seacue_rate / ref_rate,
            "max_abs_difference_m": err,
            "poses_100": {
                "seacue_poses_per_s": small_seacue,
                "numpy_reference_poses_per_s": small_ref,
                "ratio_seacue_over_reference": small_seacue / small_ref,
            },
        },
        "single_pose_ik": single_ik,
        "fk_warm_started_python_newton": fk_python_stats,
        "fk_warm_started": fk_warm_stats
        | {
            "max_pose_error": worst[0],
            "goal_median_us": 50,
            # Load-independent-ish: one FK solve in units of one single-pose IK call.
            "ratio_over_single_pose_ik": fk_warm_stats["median_us"] / single_ik["median_us"],
        },
        "fk_from_neutral": fk_cold_stats,
        "pose_limiter_unreachable": _per_call_us(lambda i: ws.limit(far), 500),
        "rate_limiter_step": _per_call_us(lambda i: limiter.step(lengths[i]), n),
        # The service's limits: pose box, pose limiter, IK, rate limiter in one step (the
        # compiled call where it applies, and the plain blocks alone).
        "limit_chain_step": {
            "compiled": chain.compiled,
            "compiled_us": _per_call_us(lambda i: chain.step(traj[i]), n),
            "plain_us": _per_call_us(lambda i: chain_plain.step(traj[i]), n),
        },
        "encode_us": {
            "native": _per_call_us(lambda i: native.motion(sp), n)["median_us"],
            "moog": _per_call_us(lambda i: moog.motion(sp), n)["median_us"],
            "template": _per_call_us(lambda i: template.motion(sp), n)["median_us"],
        },
    }
    print(json.dumps(res, indent=2))


if __name__ == "__main__":
    main()
