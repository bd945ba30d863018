# Scenario `camera_freeze`: the nominal run where the camera driver delivers the same frame
# again, with fresh timestamps, from 40 s to 50 s (a hung capture pipeline). Nothing in the
# images says so; only their content does.
include: nominal.yaml

sim:
  scenario_name: camera_freeze
  faults:
    - {kind: camera_freeze, start_s: 40, duration_s: 10}
