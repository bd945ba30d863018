find_package(GTest REQUIRED)
include(GoogleTest)

# All unit tests build into one executable (one link instead of dozens on a 2-core machine),
# labelled "unit". The checks preset leaves them out: CI runs them in the sanitizer build only,
# which compiles them anyway (toolchain/run_tests.sh).
option(DECKLOC_BUILD_UNIT_TESTS "Build the unit-test executable" ON)
if(DECKLOC_BUILD_UNIT_TESTS)
  file(GLOB DECKLOC_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
  add_executable(deckloc_unit_tests ${DECKLOC_UNIT_TEST_SOURCES})
  target_link_libraries(deckloc_unit_tests PRIVATE deckloc_app GTest::gtest GTest::gtest_main deckloc_warnings)
  target_compile_definitions(deckloc_unit_tests PRIVATE
    DECKLOC_BINARY="$<TARGET_FILE:deckloc>"
    DECKLOC_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test_output")
  add_dependencies(deckloc_unit_tests deckloc)
  # The system headers most test files include, parsed once: measured under the sanitizers, one
  # test file took 30 s instead of 38 s, another 39 s instead of 43 s.
  target_precompile_headers(deckloc_unit_tests PRIVATE
    <algorithm> <cmath> <filesystem> <fstream> <random> <string> <vector>
    <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry> <opencv2/core.hpp>)
  if(NOT DECKLOC_SANITIZE)
    # ctest sees every TEST() separately.
    gtest_discover_tests(deckloc_unit_tests
      PROPERTIES LABELS unit
      DISCOVERY_TIMEOUT 60)
  else()
    # Under the sanitizers the executable runs in a few shards, not once per TEST(): starting it
    # (loading OpenCV, Ceres and the sanitizer runtime) took ~1 s, most of the 540 s that the 468
    # tests took one by one on two cores. gtest's sharding splits the tests round-robin.
    set(shards 4)
    math(EXPR last "${shards} - 1")
    foreach(i RANGE ${last})
      # sanitized_shard.sh runs a shard again only when LeakSanitizer's tracer crashed after every
      # test passed (an intermittent fault of the runtime, see there).
      add_test(NAME unit_sanitized_shard_${i}
        COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sanitized_shard.sh $<TARGET_FILE:deckloc_unit_tests>
                --gtest_filter=-SimOrbRealism.* --gtest_brief=1)
      set_tests_properties(unit_sanitized_shard_${i} PROPERTIES LABELS unit
        ENVIRONMENT "GTEST_TOTAL_SHARDS=${shards};GTEST_SHARD_INDEX=${i}")
    endforeach()
    # After OpenCV's ORB has loaded a plugin in SimOrbRealism, LeakSanitizer's tracer crashes
    # (SIGSEGV) scanning the plugin's dynamic TLS at exit although the tests pass; without TLS
    # scanning it reports libgdal's thread-local caches as leaks instead. These run with
    # AddressSanitizer and UBSan but without the leak check.
    add_test(NAME unit_sanitized_orb_realism COMMAND deckloc_unit_tests --gtest_filter=SimOrbRealism.* --gtest_brief=1)
    set_tests_properties(unit_sanitized_orb_realism PROPERTIES LABELS unit ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
endif()

# Scenario checks: whole runs of the service on the simulator, labelled "scenario" (not "unit").
add_test(NAME scenario_lidar_odometry
  COMMAND ${CMAKE_COMMAND} -DDECKLOC=$<TARGET_FILE:deckloc> -DSOURCE_DIR=${DECKLOC_ROOT}
          -DOUT_DIR=${CMAKE_BINARY_DIR}/test_output/scenario_lidar_odometry
          -P ${CMAKE_CURRENT_SOURCE_DIR}/scenario/lidar_odometry_scenario.cmake)
set_tests_properties(scenario_lidar_odometry PROPERTIES LABELS scenario TIMEOUT 600)

# COST: the seconds each whole-run check took in CI on two cores, so that ctest starts the long
# ones first and the short ones fill in after (a fresh clone has no timings of its own).
# TIMEOUT: about four times that, as run_tests.sh runs two checks per core.
#
# Fusion on every scenario of config/scenarios/ at CI size, one test each so that ctest runs them
# in parallel (tests/scenario/fusion_scenario.cmake, which holds each one's CI size and bounds;
# 3-5 min each with four checks on two cores).
file(GLOB DECKLOC_SCENARIO_FILES CONFIGURE_DEPENDS ${DECKLOC_ROOT}/config/scenarios/*.yaml)
foreach(file IN LISTS DECKLOC_SCENARIO_FILES)
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME scenario_fusion_${name}
    COMMAND ${CMAKE_COMMAND} -DDECKLOC=$<TARGET_FILE:deckloc> -DSOURCE_DIR=${DECKLOC_ROOT}
            -DOUT_DIR=${CMAKE_BINARY_DIR}/test_output/scenario_fusion -DSCENARIO=${name}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/scenario/fusion_scenario.cmake)
  set_tests_properties(scenario_fusion_${name} PROPERTIES LABELS "scenario;fusion" TIMEOUT 1800 COST 280)
endforeach()

if(DECKLOC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Visual odometry health around a degradation (visual_degraded, camera_freeze): the checker reads
# a run's health.csv, vo.tum and groundtruth.tum (tests/scenario/visual_health_check.cpp).
add_executable(visual_health_check ${CMAKE_CURRENT_SOURCE_DIR}/scenario/visual_health_check.cpp)
target_link_libraries(visual_health_check PRIVATE deckloc_app deckloc_warnings)
foreach(scenario visual_degraded camera_freeze)
  add_test(NAME scenario_visual_odometry_${scenario}
    COMMAND ${CMAKE_COMMAND} -DDECKLOC=$<TARGET_FILE:deckloc> -DCHECK=$<TARGET_FILE:visual_health_check>
            -DSOURCE_DIR=${DECKLOC_ROOT} -DOUT_DIR=${CMAKE_BINARY_DIR}/test_output/scenario_visual_odometry
            -DSCENARIO=${scenario} -P ${CMAKE_CURRENT_SOURCE_DIR}/scenario/visual_odometry_scenario.cmake)
  set_tests_properties(scenario_visual_odometry_${scenario} PROPERTIES LABELS scenario TIMEOUT 1200 COST 200)
endforeach()

# deckloc calibrate on a simulated recording with Tr 10 cm / 3 degrees off (~10 s on two cores;
# tests/scenario/calibrate_check.cpp).
add_executable(calibrate_check ${CMAKE_CURRENT_SOURCE_DIR}/scenario/calibrate_check.cpp)
target_link_libraries(calibrate_check PRIVATE deckloc_app deckloc_warnings)
add_test(NAME scenario_calibrate
  COMMAND calibrate_check $<TARGET_FILE:deckloc> ${DECKLOC_ROOT} ${CMAKE_BINARY_DIR}/test_output/scenario_calibrate)
set_tests_properties(scenario_calibrate PROPERTIES LABELS scenario TIMEOUT 1200)

# The live calibration task in a 20 s `nominal` run: extrinsic.csv against the simulator's truth,
# overlay.png, the keys in config.yaml; and in a 16 s `extrinsic_shift` run with the knock at 10 s:
# taken within 4 s (~2.5 min on two cores; tests/scenario/live_calibration_check.cpp).
add_executable(live_calibration_check ${CMAKE_CURRENT_SOURCE_DIR}/scenario/live_calibration_check.cpp)
target_link_libraries(live_calibration_check PRIVATE deckloc_app deckloc_warnings)
include(${CMAKE_CURRENT_SOURCE_DIR}/scenario/unpinned_threads.cmake)
add_test(NAME scenario_live_calibration
  COMMAND live_calibration_check $<TARGET_FILE:deckloc> ${DECKLOC_ROOT}
          ${CMAKE_BINARY_DIR}/test_output/scenario_live_calibration ${DECKLOC_UNPINNED_THREADS})
set_tests_properties(scenario_live_calibration PROPERTIES LABELS scenario TIMEOUT 1200 COST 240)

add_subdirectory(hil)

# report.html of a short real run, rendered in headless Chromium and checked section by section
# (tests/scenario/report_render.cmake). Chromium absent fails the test: bootstrap installs it.
find_program(DECKLOC_CHROMIUM NAMES chromium chromium-browser)
add_executable(report_render_check ${CMAKE_CURRENT_SOURCE_DIR}/scenario/report_render_check.cpp)
target_link_libraries(report_render_check PRIVATE deckloc_app deckloc_warnings)
add_test(NAME report_render
  COMMAND ${CMAKE_COMMAND} -DDECKLOC=$<TARGET_FILE:deckloc> -DCHECK=$<TARGET_FILE:report_render_check>
          -DCHROMIUM=${DECKLOC_CHROMIUM} -DSOURCE_DIR=${DECKLOC_ROOT}
          -DOUT_DIR=${CMAKE_BINARY_DIR}/test_output/report_render
          -P ${CMAKE_CURRENT_SOURCE_DIR}/scenario/report_render.cmake)
set_tests_properties(report_render PROPERTIES LABELS "report;scenario" TIMEOUT 1200 COST 50)
