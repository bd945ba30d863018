find_package(GTest REQUIRED)
include(GoogleTest)

# All unit tests build into one executable (one link instead of dozens on a 2-core machine);
# ctest sees every TEST() separately, labelled "unit".
file(GLOB DECKLOC_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(deckloc_unit_tests ${DECKLOC_UNIT_TEST_SOURCES})
target_link_libraries(deckloc_unit_tests PRIVATE deckloc_app GTest::gtest GTest::gtest_main deckloc_warnings)
target_compile_definitions(deckloc_unit_tests PRIVATE
  DECKLOC_BINARY="$<TARGET_FILE:deckloc>"
  DECKLOC_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test_output")
add_dependencies(deckloc_unit_tests deckloc)
gtest_discover_tests(deckloc_unit_tests
  PROPERTIES LABELS unit
  DISCOVERY_TIMEOUT 60)

# Scenario checks: whole runs of the service on the simulator, labelled "scenario" (not "unit").
add_test(NAME scenario_lidar_odometry
  COMMAND ${CMAKE_COMMAND} -DDECKLOC=$<TARGET_FILE:deckloc> -DSOURCE_DIR=${DECKLOC_ROOT}
          -DOUT_DIR=${CMAKE_BINARY_DIR}/test_output/scenario_lidar_odometry
          -P ${CMAKE_CURRENT_SOURCE_DIR}/scenario/lidar_odometry_scenario.cmake)
set_tests_properties(scenario_lidar_odometry PROPERTIES LABELS scenario TIMEOUT 300)

# Fusion on every scenario of config/scenarios/ at CI size, one test each so that ctest runs them
# in parallel (tests/scenario/fusion_scenario.cmake, which holds each one's CI size and bounds;
# ~1-2 min each on one core).
file(GLOB DECKLOC_SCENARIO_FILES CONFIGURE_DEPENDS ${DECKLOC_ROOT}/config/scenarios/*.yaml)
foreach(file IN LISTS DECKLOC_SCENARIO_FILES)
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME scenario_fusion_${name}
    COMMAND ${CMAKE_COMMAND} -DDECKLOC=$<TARGET_FILE:deckloc> -DSOURCE_DIR=${DECKLOC_ROOT}
            -DOUT_DIR=${CMAKE_BINARY_DIR}/test_output/scenario_fusion -DSCENARIO=${name}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/scenario/fusion_scenario.cmake)
  set_tests_properties(scenario_fusion_${name} PROPERTIES LABELS "scenario;fusion" TIMEOUT 900)
endforeach()

if(DECKLOC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Visual odometry health around a degradation (visual_degraded, camera_freeze): the checker reads
# a run's health.csv, vo.tum and groundtruth.tum (tests/scenario/visual_health_check.cpp).
add_executable(visual_health_check ${CMAKE_CURRENT_SOURCE_DIR}/scenario/visual_health_check.cpp)
target_link_libraries(visual_health_check PRIVATE deckloc_app deckloc_warnings)
add_test(NAME scenario_visual_odometry
  COMMAND ${CMAKE_COMMAND} -DDECKLOC=$<TARGET_FILE:deckloc> -DCHECK=$<TARGET_FILE:visual_health_check>
          -DSOURCE_DIR=${DECKLOC_ROOT} -DOUT_DIR=${CMAKE_BINARY_DIR}/test_output/scenario_visual_odometry
          -P ${CMAKE_CURRENT_SOURCE_DIR}/scenario/visual_odometry_scenario.cmake)
set_tests_properties(scenario_visual_odometry PROPERTIES LABELS scenario TIMEOUT 600)

# deckloc calibrate on a simulated recording with Tr 10 cm / 3 degrees off (~10 s on two cores;
# tests/scenario/calibrate_check.cpp).
add_executable(calibrate_check ${CMAKE_CURRENT_SOURCE_DIR}/scenario/calibrate_check.cpp)
target_link_libraries(calibrate_check PRIVATE deckloc_app deckloc_warnings)
add_test(NAME scenario_calibrate
  COMMAND calibrate_check $<TARGET_FILE:deckloc> ${DECKLOC_ROOT} ${CMAKE_BINARY_DIR}/test_output/scenario_calibrate)
set_tests_properties(scenario_calibrate PROPERTIES LABELS scenario TIMEOUT 600)

# The live calibration task in a 20 s `nominal` run: extrinsic.csv against the simulator's truth,
# overlay.png, the keys in config.yaml (~1.5 min on two cores; tests/scenario/live_calibration_check.cpp).
add_executable(live_calibration_check ${CMAKE_CURRENT_SOURCE_DIR}/scenario/live_calibration_check.cpp)
target_link_libraries(live_calibration_check PRIVATE deckloc_app deckloc_warnings)
add_test(NAME scenario_live_calibration
  COMMAND live_calibration_check $<TARGET_FILE:deckloc> ${DECKLOC_ROOT}
          ${CMAKE_BINARY_DIR}/test_output/scenario_live_calibration)
set_tests_properties(scenario_live_calibration PROPERTIES LABELS scenario TIMEOUT 600)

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
set_tests_properties(report_render PROPERTIES LABELS "report;scenario" TIMEOUT 600)
