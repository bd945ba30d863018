# Scenario check of the lidar odometry (label "scenario", not part of -L unit; ~10 s):
#   1. the first 20 s of `nominal` with the camera disabled: lo.tum against ground truth, SE(3)-
#      aligned ATE RMSE and drift per 10 m within regression bounds (measured 0.043 m and 0.57 %
#      with paint points, the tracked motion prior and the IMU-aided prediction; 0.28 m and 3.0 %
#      before the first two; the issue's targets, 0.10 m and 0.5 % over the whole run, are not met
#      yet: the whole run gives 0.65 m and 1.8 %);
#   2. the first 5 s of `lidar_degenerate`: health.csv must report lidar_odometry degenerate or
#      lost within the first second (the cleared deck leaves the along-deck motion unconstrained).
# Run: ctest --test-dir BUILD -L scenario
# Inputs: -DDECKLOC=path/to/deckloc -DSOURCE_DIR=repo -DOUT_DIR=scratch directory
include(${CMAKE_CURRENT_LIST_DIR}/unpinned_threads.cmake)

set(kMaxAteRmseM 0.10)
set(kMaxDriftPercent 2.0)
set(kMaxFlagDelayS 1.0)

function(run_deckloc out scenario duration_s)
  file(REMOVE_RECURSE ${out})
  file(MAKE_DIRECTORY ${out})
  execute_process(
    COMMAND ${DECKLOC} run --config ${SOURCE_DIR}/config/scenarios/${scenario}.yaml
            --set sensors.camera.enabled=false --set sim.duration_s=${duration_s} ${DECKLOC_UNPINNED_THREADS} --out ${out}
    RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE log)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "deckloc run ${scenario} failed (${rc}):\n${log}")
  endif()
endfunction()

# 1. Accuracy on the nominal deck.
set(nominal ${OUT_DIR}/nominal_20s)
run_deckloc(${nominal} nominal 20)
execute_process(
  COMMAND ${DECKLOC} eval --gt ${nominal}/groundtruth.tum --est ${nominal}/lo.tum --json ${nominal}/eval.json
  RESULT_VARIABLE rc OUTPUT_VARIABLE eval_text ERROR_VARIABLE eval_text)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "deckloc eval failed (${rc}):\n${eval_text}")
endif()
file(READ ${nominal}/eval.json json)
string(JSON ate GET "${json}" ate aligned rmse_m)
string(JSON drift GET "${json}" drift_percent_per_10m)
message(STATUS "nominal 20 s: ATE (aligned) ${ate} m, drift ${drift} % per 10 m")
if(ate GREATER kMaxAteRmseM)
  message(FATAL_ERROR "lidar odometry ATE ${ate} m exceeds ${kMaxAteRmseM} m\n${eval_text}")
endif()
if(drift GREATER kMaxDriftPercent)
  message(FATAL_ERROR "lidar odometry drift ${drift} % exceeds ${kMaxDriftPercent} %\n${eval_text}")
endif()

# 2. Degeneracy reported on the cleared deck.
set(cleared ${OUT_DIR}/lidar_degenerate_5s)
run_deckloc(${cleared} lidar_degenerate 5)
file(STRINGS ${cleared}/health.csv rows REGEX "^[0-9.]+,lidar_odometry,(degenerate|lost),")
list(LENGTH rows flagged)
if(flagged EQUAL 0)
  message(FATAL_ERROR "lidar_degenerate: lidar odometry never reported degenerate or lost")
endif()
list(GET rows 0 first)
string(REGEX MATCH "^[0-9.]+" first_s "${first}")
message(STATUS "lidar_degenerate: first flag at ${first_s} s: ${first}")
if(first_s GREATER kMaxFlagDelayS)
  message(FATAL_ERROR "lidar_degenerate: degeneracy flagged only at ${first_s} s (> ${kMaxFlagDelayS} s)")
endif()
