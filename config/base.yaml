# Shared defaults that every deckloc config includes (`include: base.yaml`, or `../base.yaml` from
# config/scenarios/). An including file's keys override these: maps merge key by key, while the
# thread table and other sequences are replaced whole.
#
# This file is not a complete config by itself: it names no `backend:`, which each including
# file chooses (replay, sim or hardware). Keys and ranges: firmware_app/config/config_types.hpp.

loop:
  mode: lockstep        # lockstep: deterministic replay and sim; realtime: follow the wall clock
  max_duration_s: 0     # 0 = until the input ends or SIGINT/SIGTERM
  lock_memory: true     # mlockall where permitted; a warning where not

# Every queue and pool is allocated once at start-up and never grows; a full queue drops its
# oldest entry and counts it.
capacity:
  stereo_frame_pool: 6
  lidar_scan_pool: 6
  camera_queue: 4
  lidar_queue: 4
  imu_queue: 256
  odometry_queue: 64
  output_queue: 1024

# The static thread table for a 2-core machine. Core 0 carries acquisition, lidar odometry and
# fusion; core 1 visual odometry, calibration and output. Priorities are SCHED_FIFO (1..99, higher runs first;
# 0 = normal scheduling): acquisition never waits behind processing, fusion outranks the
# odometries so a fused pose is never late, calibration only runs in the idle time.
#   trigger sensor:   woken by its sensor;      period_ms must be 0
#   trigger queue:    woken by its input queue; period_ms must be 0
#   trigger periodic: woken every period_ms
#   deadline_ms 0 = the period, or the sample period of its input.
threads:
  - {name: acquisition, cpu: 0, priority: 60, trigger: sensor, period_ms: 0, deadline_ms: 0}
  - {name: visual_odometry, cpu: 1, priority: 50, trigger: queue, period_ms: 0, deadline_ms: 33}
  - {name: lidar_odometry, cpu: 0, priority: 55, trigger: queue, period_ms: 0, deadline_ms: 100}
  - {name: fusion, cpu: 0, priority: 58, trigger: queue, period_ms: 0, deadline_ms: 10}
  - {name: calibration, cpu: 1, priority: 10, trigger: periodic, period_ms: 1000, deadline_ms: 0}
  # 20 ms = 1 / output.pose_rate_hz below; change the two together.
  - {name: output, cpu: 1, priority: 40, trigger: periodic, period_ms: 20, deadline_ms: 0}

output:
  pose_rate_hz: 50          # forward-predicted pose output rate
  write_groundtruth: true   # groundtruth.tum, when the input knows it
  write_report: true        # report.html
