# The service publishing on vcan (run through toolchain/vm_run.sh): a short simulator run with
# the CAN output on (the fused pose, as by default), recorded by candump, then decoded with the
# DBC and held against the run's fused.tum and fused_uncertainty.csv (can_capture_check.py; a
# pose that reached the output after the Standby below is withheld, as metrics.json counts).
# Once the service is on the bus (its first heartbeat), the deck handler's DL_SetInitialPose is
# sent with cansend; the fused trajectory must move to that spot (initial_pose_command.py). Five poses later DL_Reset (target All) is sent: every part must
# say it restarts, and the lidar odometry's trajectory must go on without a jump (reset_command.py).
# Three poses after that DL_ModeRequest Standby, five heartbeats later Maintenance, and five more
# later Localize: the heartbeat must carry each mode, no pose go out in standby or maintenance, and
# the odometry and fusion start again after them (mode_command.py).
#   service_hil.sh DECKLOC SOURCE_DIR MODE DURATION_S SPEED [--set key=value]...
# MODE: lockstep or realtime; SPEED: replay.playback_speed (real time only). Writes run/,
# candump.log and can_summary.json in the working directory.
set -e
deckloc="$1"; src="$2"; mode="$3"; duration="$4"; speed="$5"
shift 5
rm -rf run candump.log can_summary.json
mkdir -p run
candump -L "$DECKLOC_CAN_IF" > candump.log &
dump=$!
sleep 0.5  # candump is listening before the first frame
# The deck handler's parking spot, far from the configured start (-120, 0, heading 0).
spot_x=50; spot_y=-7; spot_yaw=30
frame=$(/usr/bin/python3 "$src/tests/hil/initial_pose_command.py" frame "$src/config/deckloc.dbc" $spot_x $spot_y $spot_yaw 2)
# Then, five poses later, the flight computer's DL_Reset of everything (target All).
reset=$(/usr/bin/python3 "$src/tests/hil/reset_command.py" frame "$src/config/deckloc.dbc" 0)
standby=$(/usr/bin/python3 "$src/tests/hil/mode_command.py" frame "$src/config/deckloc.dbc" 0 0)
maintenance=$(/usr/bin/python3 "$src/tests/hil/mode_command.py" frame "$src/config/deckloc.dbc" 3 1)
localize=$(/usr/bin/python3 "$src/tests/hil/mode_command.py" frame "$src/config/deckloc.dbc" 1 2)
# Waits until candump.log holds N more frames with id ID than it did when asked.
wait_for_more() {
  local before
  before=$(grep -c " $1#" candump.log || true)
  for _ in $(seq 1 600); do
    [ "$(grep -c " $1#" candump.log || true)" -ge $((before + $2)) ] && return 0
    sleep 0.1
  done
}
(
  for _ in $(seq 1 600); do
    grep -q " 120#" candump.log && break
    sleep 0.1
  done
  cansend "$DECKLOC_CAN_IF" "$frame" && echo "service_hil: sent DL_SetInitialPose $frame"
  wait_for_more 100 5
  cansend "$DECKLOC_CAN_IF" "$reset" && echo "service_hil: sent DL_Reset $reset"
  wait_for_more 100 3
  cansend "$DECKLOC_CAN_IF" "$standby" && echo "service_hil: sent DL_ModeRequest (Standby) $standby"
  wait_for_more 120 5
  cansend "$DECKLOC_CAN_IF" "$maintenance" && echo "service_hil: sent DL_ModeRequest (Maintenance) $maintenance"
  wait_for_more 120 5
  cansend "$DECKLOC_CAN_IF" "$localize" && echo "service_hil: sent DL_ModeRequest (Localize) $localize"
) &
sender=$!
start=$(date +%s%N)
status=0
"$deckloc" run --config "$src/config/scenarios/nominal.yaml" \
  --set loop.mode="$mode" --set replay.playback_speed="$speed" --set sim.duration_s="$duration" --set sensors.camera.enabled=false \
  --set can.enabled=true --set can.interface="$DECKLOC_CAN_IF" --set can.pose_stream=fused "$@" \
  --out run > run/stdout.txt 2> run/stderr.txt || status=$?
echo "service_hil: deckloc run ($mode, ${duration} s of data) took $(( ($(date +%s%N) - start) / 1000000 )) ms wall, exit $status"
wait "$sender" || true
sleep 0.3
kill "$dump"
wait "$dump" 2>/dev/null || true
tail -3 run/stderr.txt
[ "$status" = 0 ] || exit "$status"
grep -h "CPU\|cpu" run/stdout.txt | head -20 || true
/usr/bin/python3 "$src/tests/hil/can_capture_check.py" "$src/config/deckloc.dbc" candump.log run/fused.tum \
  run/health.csv can_summary.json --pose-rate 10 --playback-speed "$speed" --uncertainty run/fused_uncertainty.csv \
  --metrics run/metrics.json
/usr/bin/python3 "$src/tests/hil/initial_pose_command.py" check run/fused.tum run/health.csv \
  $spot_x $spot_y $spot_yaw -120 0
/usr/bin/python3 "$src/tests/hil/reset_command.py" check run/health.csv run/lo.tum
/usr/bin/python3 "$src/tests/hil/mode_command.py" check "$src/config/deckloc.dbc" candump.log run/health.csv run/lo.tum
