# A short real run's report.html rendered by headless Chromium, then checked by report_render_check:
# every section present, drawn where the run wrote its input, and a screenshot with plots painted.
# Chromium missing is a failure, not a skip: toolchain/bootstrap.sh installs it.
# -D: DECKLOC, CHECK, CHROMIUM, SOURCE_DIR, OUT_DIR, DURATION_S (default 4)
if(NOT DURATION_S)
  set(DURATION_S 4)
endif()
if(NOT CHROMIUM OR NOT EXISTS "${CHROMIUM}")
  message(FATAL_ERROR "headless Chromium not found (CHROMIUM='${CHROMIUM}'): run toolchain/bootstrap.sh, which installs the Debian package chromium")
endif()
file(REMOVE_RECURSE "${OUT_DIR}")
file(MAKE_DIRECTORY "${OUT_DIR}")
include(${CMAKE_CURRENT_LIST_DIR}/unpinned_threads.cmake)

set(RUN_DIR "${OUT_DIR}/run")

execute_process(
  COMMAND "${DECKLOC}" run --config "${SOURCE_DIR}/config/demo.yaml"
          --set sim.duration_s=${DURATION_S} ${DECKLOC_UNPINNED_THREADS} --out "${RUN_DIR}"
  RESULT_VARIABLE run_rc OUTPUT_VARIABLE run_out ERROR_VARIABLE run_err)
message("${run_out}${run_err}")
if(NOT run_rc EQUAL 0)
  message(FATAL_ERROR "deckloc run failed (${run_rc})")
endif()
if(NOT EXISTS "${RUN_DIR}/report.html")
  message(FATAL_ERROR "deckloc run wrote no report.html")
endif()

# Root in a container needs --no-sandbox; the rest keeps Chromium from reaching any network
# service, and a fresh profile keeps runs independent.
set(CHROMIUM_FLAGS --headless --no-sandbox --disable-gpu --disable-quic --no-first-run
    --disable-background-networking --disable-component-update --disable-sync
    --hide-scrollbars --window-size=1280,5000)
foreach(step dom shot)
  file(REMOVE_RECURSE "${OUT_DIR}/profile-${step}")
  file(MAKE_DIRECTORY "${OUT_DIR}/profile-${step}")
endforeach()
execute_process(
  COMMAND "${CHROMIUM}" ${CHROMIUM_FLAGS} "--user-data-dir=${OUT_DIR}/profile-dom" --dump-dom
          "file://${RUN_DIR}/report.html"
  RESULT_VARIABLE dom_rc OUTPUT_FILE "${OUT_DIR}/dom.html" ERROR_VARIABLE dom_err TIMEOUT 120)
if(NOT dom_rc EQUAL 0)
  message(FATAL_ERROR "chromium --dump-dom failed (${dom_rc}): ${dom_err}")
endif()
execute_process(
  COMMAND "${CHROMIUM}" ${CHROMIUM_FLAGS} "--user-data-dir=${OUT_DIR}/profile-shot"
          "--screenshot=${OUT_DIR}/report.png" "file://${RUN_DIR}/report.html"
  RESULT_VARIABLE shot_rc OUTPUT_VARIABLE shot_out ERROR_VARIABLE shot_err TIMEOUT 120)
if(NOT shot_rc EQUAL 0 OR NOT EXISTS "${OUT_DIR}/report.png")
  message(FATAL_ERROR "chromium --screenshot failed (${shot_rc}): ${shot_err}")
endif()

execute_process(
  COMMAND "${CHECK}" "${RUN_DIR}" "${OUT_DIR}/dom.html" "${OUT_DIR}/report.png"
  RESULT_VARIABLE check_rc)
if(NOT check_rc EQUAL 0)
  message(FATAL_ERROR "report_render_check failed; see ${OUT_DIR}/report.png and dom.html")
endif()
