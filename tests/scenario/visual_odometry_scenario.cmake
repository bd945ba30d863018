# Scenario check of the visual odometry's health (label "scenario", not part of -L unit;
# ~2-4 min on two loaded cores): for `visual_degraded` (night) and `camera_freeze` (the same
# frame again), a shortened window around the degradation - the fault moved to 8 s and lasting
# 10 s, the run ending 6 s after it, camera at half resolution (960x540), lidar off (it plays no
# part in the visual health) - then visual_health_check on the outputs:
#   health leaves ok within kMaxFlagDelayS of the degradation's start (the issue's 0.5 s);
#   health is ok again within kMaxRecoveryDelayS of its end, and stays ok for 2 s;
#   no pose jump on recovery: every frame motion in vo.tum from the end of the degradation to
#   1 s after the recovery matches the ground-truth motion over the same frame within
#   kMaxStepJumpM, and the motion reported across the whole degradation (last pose before it to
#   the first ok pose after) within kMaxGapErrorM of the truth.
# Thresholds. The recovery bound: after the degradation the first real frame fails against the
# old map or is lost, the next starts a new map and the one after is tracked ok (measured 67 ms
# on both); 1 s leaves room for a slower fade. The step bound, 5 cm, is 3/4 of a frame's travel
# at the taxi speed (2 m/s / 30 Hz = 6.7 cm) and ~1.8x the largest frame motion error of normal
# tracking (2.8 cm in the 5 s before the fault, where a keyframe's BA correction lands; printed
# by the checker): a new map put where the pose stood still, or a pose that waited for the frame
# after the re-initialisation, shows as one frame's travel or the whole gap's (metres). The gap
# bound, 0.5 m, is 2.5 % of the ~20 m taxied blind during the 10 s fault: the odometry dead-
# reckons on its smoothed constant-velocity model across it (measured 0.21 m frozen, 0.43 m at
# night, where a few weakly tracked frames add noise); the issue's 1 % per 10 m is for tracked
# travel, which a blind stretch cannot meet.
# Run: ctest --test-dir BUILD -L scenario -R scenario_visual_odometry
# Inputs: -DDECKLOC=deckloc -DCHECK=visual_health_check -DSOURCE_DIR=repo -DOUT_DIR=scratch dir
#         -DSCENARIO=visual_degraded or camera_freeze (one ctest test each, run in parallel)
include(${CMAKE_CURRENT_LIST_DIR}/unpinned_threads.cmake)

set(kFaultStartS 8)
set(kFaultDurationS 10)
set(kRunS 24)
set(kMaxFlagDelayS 0.5)
set(kMaxRecoveryDelayS 1.0)
set(kMaxStepJumpM 0.05)
set(kMaxGapErrorM 0.5)

math(EXPR fault_end "${kFaultStartS} + ${kFaultDurationS}")
set(failures "")
foreach(scenario ${SCENARIO})
  set(out ${OUT_DIR}/${scenario})
  file(REMOVE_RECURSE ${out})
  file(MAKE_DIRECTORY ${out})
  execute_process(
    COMMAND ${DECKLOC} run --config ${SOURCE_DIR}/config/scenarios/${scenario}.yaml
            --set sim.duration_s=${kRunS} --set sim.camera_scale=0.5
            --set sensors.lidar.enabled=false ${DECKLOC_UNPINNED_THREADS}
            --set sim.faults[0].start_s=${kFaultStartS} --set sim.faults[0].duration_s=${kFaultDurationS}
            --out ${out}
    RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE log)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "deckloc run ${scenario} failed (${rc}):\n${log}")
  endif()
  execute_process(
    COMMAND ${CHECK} ${out} ${kFaultStartS} ${fault_end} ${kMaxFlagDelayS} ${kMaxRecoveryDelayS}
            ${kMaxStepJumpM} ${kMaxGapErrorM}
    RESULT_VARIABLE rc OUTPUT_VARIABLE check_text ERROR_VARIABLE check_text)
  message(STATUS "${scenario} (fault ${kFaultStartS}-${fault_end} s):\n${check_text}")
  if(NOT rc EQUAL 0)
    list(APPEND failures ${scenario})
  endif()
endforeach()
if(failures)
  message(FATAL_ERROR "visual odometry health check failed on: ${failures}")
endif()
