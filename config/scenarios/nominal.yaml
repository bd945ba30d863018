# Scenario `nominal`: a ~95 s taxi of ~190 m on a busy deck (parked aircraft, crates, tow
# tractors, crew) in daylight and a moderate sea, with the paper's sensors: stereo camera 30 Hz
# 1920x1080 (7 cm baseline, 16 mm lens) under the nose, 32-beam lidar 10 Hz on the fuselage,
# IMU 100 Hz. The route runs aft to forward along the centre line, turns to port and ends short
# of the bow's parked aircraft; the simulator refuses it at start-up if the hull would touch
# anything.
#   deckloc run --config config/scenarios/nominal.yaml --out DIR
include: ../base.yaml

backend: sim

sim:
  scenario_name: nominal
  seed: 1
  scene_file: ../scenes/carrier_deck.yaml
  sea_state: moderate
  shake_scale: 1.0
  lighting: day
  camera_scale: 1.0
  # [x, y, speed to the next waypoint] in the deck frame (x to the bow, y to port).
  route:
    - [-120, 0, 2.0]
    - [0, 0, 1.5]
    - [20, 18, 2.5]
    - [60, 18, 0]

sensors:
  camera:
    enabled: true
    rate_hz: 30
    max_width: 1920
    max_height: 1080
    # Under the nose, 7 m ahead of the body origin and 1.6 m above the deck, looking forward:
    # optical frame (z forward, x right, y down) in the body frame (x forward, y left, z up).
    T_body_camera: {xyz_m: [7.0, 0, 1.6], rpy_deg: [-90, 0, -90]}
  lidar:
    enabled: true
    rate_hz: 10
    beams: 32
    max_points: 11520      # 32 beams x 360 columns
    min_range_m: 0.3
    max_range_m: 130
    T_body_lidar: {xyz_m: [2.0, 0, 3.2], rpy_deg: [0, 0, 0]}
  imu:
    enabled: true
    rate_hz: 100
    # At the body origin, with body axes. Not where a real unit sits: the simulated taxi steps
    # the yaw rate where its straights meet its arcs, so a point off the origin jumps in velocity
    # (0.8 m/s sideways 3 m ahead in a 15 deg/s turn) at an instant no accelerometer sample holds.
    # Measured with the IMU 3 m ahead and 1.2 m up (forward-right-down axes), calm sea, no shake:
    # the lidar odometry alone 2.04 m ATE against 0.38 m here. Curvature-continuous turns in the
    # simulator come first.
    T_body_imu: {xyz_m: [0, 0, 0], rpy_deg: [0, 0, 0]}

# The parking spot at the route's start, as the deck handler would give it (CAN "set initial
# pose"): the fused pose is published in the deck frame. The odometries' own trajectories
# (vo.tum, lo.tum) stay in frames at their first sample.
fusion:
  initial_pose: {xyz_m: [-120, 0, 0], rpy_deg: [0, 0, 0]}
