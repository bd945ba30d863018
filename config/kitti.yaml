# Replays a KITTI odometry sequence (image_0/, image_1/, velodyne/*.bin, times.txt, calib.txt,
# poses/NN.txt) read unchanged:
#   deckloc run --config config/kitti.yaml --set replay.sequence_dir=PATH --out DIR
# replay.sequence_dir has no default and must be given (a relative path is relative to the current
# working directory). Intrinsics and the stereo baseline come from the sequence's calib.txt; the
# camera values here only size the image pools (KITTI images are about 1241x376). A sequence with
# only some sensors (stereo only; one camera and the lidar) runs with those.
include: base.yaml

backend: replay

sensors:
  camera:
    enabled: true
    rate_hz: 10
    max_width: 1600
    max_height: 600
    # The body frame is placed at the left camera (KITTI poses are cam0 poses). The rotation turns
    # the camera optical frame (z forward, x right, y down) into the body frame (x forward, y left,
    # z up): body x = camera z, body y = -camera x, body z = -camera y.
    # R = Rz(yaw) * Ry(pitch) * Rx(roll) with roll -90, pitch 0, yaw -90 degrees.
    T_body_camera: {xyz_m: [0, 0, 0], rpy_deg: [-90, 0, -90]}
  lidar:
    enabled: true
    rate_hz: 10
    beams: 64               # Velodyne HDL-64E
    max_points: 150000      # a KITTI scan holds about 120000 points
    min_range_m: 0.3
    max_range_m: 120        # the HDL-64E's rated range
    # Zero here on purpose: the replay takes the lidar extrinsic from calib.txt's Tr (velodyne to
    # cam0) when the sequence has one, and uses this value only when it has not.
    T_body_lidar: {xyz_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
  imu:
    enabled: false          # KITTI odometry sequences carry no IMU

replay:
  # sequence_dir: required, given with --set replay.sequence_dir=PATH
  ground_truth_file: ""     # empty = the sequence's poses/NN.txt when present
  playback_speed: 1         # realtime mode only

fusion:
  # A car on a road climbs and pitches with it; the deck contact (base.yaml) holds for an aircraft
  # on a flight deck only.
  deck_contact: {enabled: false}
