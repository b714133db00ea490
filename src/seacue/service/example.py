"""The complete commented service configuration that ``seacue config example`` prints.

It runs as it is against ``seacue mock-rig`` on its default port, and every value it shows
is the default of its field (a test reads it back and compares).
"""

__all__ = ["EXAMPLE_CONFIG"]

#: The complete commented example printed by ``seacue config example``.
EXAMPLE_CONFIG = """\
# seacue service configuration (seacue run --config THIS_FILE).
# Units are SI unless a key says otherwise (_deg: degrees, _s: seconds, _m: metres).
# Start a mock rig first to run it as it is:  seacue mock-rig
# Every key is optional; the values shown are the defaults.

[service]
rate_hz = 100.0            # tick rate [Hz], 1-2000
duration_s = 0.0           # stop (fade, park) after this long [s]; 0 = until SIGINT/SIGTERM
status_interval_s = 1.0    # status line period on stderr [s]; 0 = off
send_thread = true         # send from an I/O thread (the tick does not wait in sendto)
realtime_priority = 0      # 1-99: run the loop under SCHED_FIFO at this priority (Linux; needs
                           # the right to, e.g. CAP_SYS_NICE); 0 = normal scheduling
cpu = -1                   # pin the service to this CPU (Linux); -1 = any

[source]
kind = "ship"              # "ship" (built-in simulator), "udp" (external simulator), "replay"
stale_s = 0.25             # no new sample for this long [s]: the cue fades to neutral
fade_s = 1.0               # fade to neutral and back [s]

[source.ship]
preset = "seaway"          # built-in scenario: "seaway", "calm-turn", "yacht-beam-sea"
# Any scenario field overrides the preset, for example:
# ship = "bulk-160"        # "kvlcc2", "kvlcc2-model", "bulk-160", "yacht-12"
# hs = 3.0                 # significant wave height [m]
# tp = 9.0                 # peak period [s]
# wave_heading_deg = 210.0 # direction the waves travel toward [deg]
# wind_speed = 12.0        # [m/s]; wind_from_deg = 40.0
# current_speed = 0.5      # [m/s]; current_to_deg = 90.0
# autopilot = "heading"    # "heading" (the presets: hold course_deg), "track", "none"
# course_deg = 30.0        # set course [deg]; default: the initial heading
# waypoints = [[0.0, 0.0], [4000.0, 0.0], [6000.0, 2000.0]]  # with "track", [north, east] m
# rudder_times = [0.0, 60.0, 120.0]  # a rudder schedule needs autopilot = "none"
# rudder_deg = [0.0, 10.0, 0.0]

[source.udp]
listen = "127.0.0.1:7702"  # vehicle-motion input v1 (56 bytes) or JSON lines (docs/protocol.md)
allow = []                 # senders accepted, "host" or "host:port"; [] = the first one heard
# key_file = "motion.key"  # shared key: accept only motion input v2 (SQM2, HMAC-SHA256)
seq_forget_s = 2.0         # no accepted sample for this long [s]: forget the last seq and sender
read_budget_us = 500.0     # most time one tick spends reading input [us]; the rest is dropped
read_max = 64              # most datagrams one tick reads
resample = "interpolate"   # "interpolate" (by time stamp), "extrapolate" or "hold"
resample_delay_s = 0.0     # interpolation delay [s]; 0 = one measured input period
extrapolate_max_s = 0.1    # longest extrapolation horizon [s]

[source.plausible]         # input outside these is rejected and counted (docs/input.md)
f_max_mps2 = 30.0          # each specific-force component [m/s^2]
omega_max_rad_s = 2.0      # each angular-velocity component [rad/s]
roll_pitch_max_deg = 60.0  # roll and pitch [deg]
f_rate_max_mps3 = 500.0    # change of specific force between samples [m/s^3]
omega_rate_max_rad_s2 = 50.0 # change of angular velocity between samples [rad/s^2]

[source.replay]
# file = "motion.csv"      # a VehicleMotion CSV (seacue) or an IMU log (docs/imu.md)
format = "auto"
loop = false
speed = 1.0                # time scale
# mounting = "FLU"         # IMU logs: sensor axes in the vehicle (required for them)
specific_force = "measured" # or "gravity", "gravity+centripetal" for logs without acc
acc_sign = 1.0

[washout]
algorithm = "classical"    # "classical" (filters), "optimal" (LQ-designed filters) or "mpc"
                           # (model-predictive, with workspace constraints; docs/cueing.md)
preset = "ship"            # "ship" (attitude channel), "ship-classical", "flight"; the
                           # classical set, also the fallback of "mpc"
# [washout.classical]      # any ClassicalParams field overrides the preset (docs/config.md)
# tilt_rate_limit_deg = 3.0
# [washout.optimal]        # any OptimalParams field overrides its defaults (docs/config.md)
# accel_weight = 0.1       # weight on the platform acceleration [(m/s^2)^-2]
# [washout.mpc]            # any MPCParams field overrides its defaults (docs/config.md)
# horizon_s = 1.5          # prediction horizon [s]
# step_s = 0.1             # prediction interval [s]
# time_budget_s = 0.008    # a solve longer than this falls back to the classical set [s]
# preview = false          # ask the source for its predicted motion (ship, replay sources)

# [rig]                    # rig geometry (docs/config.md); the default rig if absent
# base_radius = 0.9
# stroke = [0.86, 1.26]

# [mock_rig]               # read by seacue mock-rig --config THIS_FILE only; run ignores it
# timeout_s = 0.2          # (and seacue rig info --config THIS_FILE reads [rig] from here)
# ramp_speed = 0.1

[link]
protocol = "native"        # "native", "moog" (then a [moog] table) or "template" ([template])
url = "udp://127.0.0.1:7701"   # or "serial:///dev/ttyUSB0?baud=115200"
feedback_timeout_s = 0.5   # rig silent this long while moving: park and latch a fault
# key_file = "rig.key"     # shared key: native protocol v2 (HMAC-SHA256) instead of v1
following_error_m = 0.02   # measured lengths this far from the commanded ones [m] ...
following_error_s = 0.5    # ... for this long [s]: park and latch a fault

[engage]
soft_start_s = 5.0         # blend the washout in after the rig reports ENGAGED [s]
park_fade_s = 2.0          # ramp back to neutral before PARK [s]
engage_timeout_s = 30.0
park_timeout_s = 20.0
auto_engage = true

[limits]
stroke_margin_m = 0.005    # kept from each stroke end [m]
pose_limiter = true        # scale an unreachable pose back toward neutral
rate_limiter = true        # actuator velocity and acceleration limits of the rig

[telemetry]
file = ""                  # e.g. "run.csv" (or .parquet with format = "parquet")
format = "csv"
flush_s = 1.0              # rows reach the file at least this often [s]
"""
