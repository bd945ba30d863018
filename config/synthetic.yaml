# Replays the small synthetic sequence the project generates itself for the README demo: a KITTI
# odometry layout with a 640x480 stereo camera and a 16-beam lidar, both at 10 Hz.
#   deckloc run --config config/synthetic.yaml --out DIR
# replay.sequence_dir defaults to out/synthetic_sequence, where the generator writes it. A relative
# sequence_dir is relative to the current working directory (not to this file), so run from the
# repository root or pass --set replay.sequence_dir=PATH.
include: base.yaml

backend: replay

sensors:
  camera:
    enabled: true
    rate_hz: 10
    max_width: 640
    max_height: 480
    # The generator's camera mount (sim_hal/synthetic: 0.5 m ahead, 1.5 m up, pitched 5 deg
    # down): camera optical frame (z forward, x right, y down) in the body frame (x forward,
    # y left, z up). Replayed ground truth is T_deck_body through this transform; a unit test
    # checks it against the generator.
    T_body_camera: {xyz_m: [0.5, 0, 1.5], rpy_deg: [-95, 0, -90]}
  lidar:
    enabled: true
    rate_hz: 10
    beams: 16
    max_points: 40000
    # As for KITTI: calib.txt's Tr, when present, takes precedence over this value.
    T_body_lidar: {xyz_m: [0, 0, 2], rpy_deg: [0, 0, 0]}
  imu:
    enabled: false          # the KITTI layout has no IMU stream

replay:
  sequence_dir: out/synthetic_sequence
