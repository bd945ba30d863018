# Scenario `extrinsic_shift`: the nominal run where the camera mount is knocked at 45 s: a step
# of 5 cm and about 2 degrees in the camera's own axes, blended in over 0.2 s. The true
# camera-lidar extrinsic over time is in extrinsic_truth.csv of a recording; the online
# calibration must follow it.
include: nominal.yaml

sim:
  scenario_name: extrinsic_shift
  mount_shifts:
    - {sensor: camera, start_s: 45, ramp_s: 0.2, xyz_m: [0.03, -0.03, 0.0283], rpy_deg: [1.2, -1.0, 1.2]}
