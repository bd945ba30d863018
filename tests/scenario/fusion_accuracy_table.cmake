# The accuracy table (issue 7): every scenario of config/scenarios/ at full length, then the
# fused, visual and lidar trajectories against the ground truth (SE(3)-aligned ATE RMSE and max
# error), written as a markdown table to OUT_DIR/scenario_accuracy.md — the table the README shows.
# Driven by toolchain/scenario_accuracy.sh; slow (minutes per scenario), so not a ctest.
# Inputs: -DDECKLOC=path/to/deckloc -DSOURCE_DIR=repo -DOUT_DIR=directory
#         -DCAMERA_SCALE=1 (0.5: the camera at half resolution, as the Quick start runs it)
#         -DSCENARIOS="a;b" (default: all)
#         -DDURATION_S=n (default: each scenario's own length; shorter only to try the script)
include(${CMAKE_CURRENT_LIST_DIR}/fusion_scenario_run.cmake)

if(NOT DEFINED CAMERA_SCALE)
  set(CAMERA_SCALE 1)
endif()
if(NOT DEFINED SCENARIOS OR SCENARIOS STREQUAL "")
  file(GLOB files ${SOURCE_DIR}/config/scenarios/*.yaml)
  set(SCENARIOS)
  foreach(f IN LISTS files)
    get_filename_component(name ${f} NAME_WE)
    list(APPEND SCENARIOS ${name})
  endforeach()
endif()

# The issue's targets for the fused trajectory: RMSE, max.
set(target_default "0.05;0.10")
set(target_lidar_dropout "0.07;0.10")
set(target_camera_freeze "0.07;0.10")

set(rows "")
foreach(scenario IN LISTS SCENARIOS)
  set(out ${OUT_DIR}/${scenario})
  message(STATUS "running ${scenario} ...")
  set(overrides "sim.camera_scale=${CAMERA_SCALE}")
  if(DEFINED DURATION_S)
    list(APPEND overrides "sim.duration_s=${DURATION_S}")
  endif()
  fusion_scenario_run(${out} ${scenario} "${overrides}")
  foreach(stream fused vo lo)
    fusion_scenario_eval(${out} ${stream} ${stream})
    fusion_scenario_format(${stream}_ate "${${stream}_ate}")
    fusion_scenario_format(${stream}_max "${${stream}_max}")
  endforeach()
  if(DEFINED target_${scenario})
    set(target ${target_${scenario}})
  else()
    set(target ${target_default})
  endif()
  list(GET target 0 target_ate)
  list(GET target 1 target_max)
  set(verdict "met")
  if(fused_ate STREQUAL "-" OR fused_ate GREATER target_ate OR fused_max GREATER target_max)
    set(verdict "**not met**")
  endif()
  string(APPEND rows "| ${scenario} | ${fused_ate} | ${fused_max} | ${vo_ate} | ${lo_ate} | ≤ ${target_ate} / ≤ ${target_max} | ${verdict} |\n")
  message(STATUS "${scenario}: fused ${fused_ate} m (max ${fused_max} m), vo ${vo_ate} m, lo ${lo_ate} m")
endforeach()

string(TIMESTAMP when "%Y-%m-%d" UTC)
set(length "whole runs")
if(DEFINED DURATION_S)
  set(length "first ${DURATION_S} s")
endif()
file(WRITE ${OUT_DIR}/scenario_accuracy.md
  "Scenario accuracy (${when}; camera scale ${CAMERA_SCALE}; ${length}; SE(3)-aligned ATE against the simulator's truth, metres)\n\n"
  "| scenario | fused ATE RMSE | fused max | visual ATE | lidar ATE | target (RMSE / max) | |\n"
  "|---|---|---|---|---|---|---|\n"
  "${rows}")
message(STATUS "wrote ${OUT_DIR}/scenario_accuracy.md")
