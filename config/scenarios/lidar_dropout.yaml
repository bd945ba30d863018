# Scenario `lidar_dropout`: the nominal run with no lidar scans at all from 40 s to 50 s (a
# dropped Ethernet link); the camera and IMU go on.
include: nominal.yaml

sim:
  scenario_name: lidar_dropout
  faults:
    - {kind: lidar_dropout, start_s: 40, duration_s: 10}
