# Shared by the fusion scenario check (fusion_scenario.cmake) and the accuracy table
# (fusion_accuracy_table.cmake): one run of the service on a scenario and the evaluation of its
# trajectories against the ground truth.

# Runs `deckloc run --config SOURCE_DIR/config/scenarios/<scenario>.yaml` with the given --set
# overrides (a list) into `out`; fails the script on a non-zero exit.
include(${CMAKE_CURRENT_LIST_DIR}/unpinned_threads.cmake)

function(fusion_scenario_run out scenario overrides)
  file(REMOVE_RECURSE ${out})
  file(MAKE_DIRECTORY ${out})
  set(args)
  foreach(o IN LISTS overrides)
    list(APPEND args --set "${o}")
  endforeach()
  execute_process(
    COMMAND ${DECKLOC} run --config ${SOURCE_DIR}/config/scenarios/${scenario}.yaml ${args} ${DECKLOC_UNPINNED_THREADS}
            --out ${out}
    RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE log)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "deckloc run ${scenario} failed (${rc}):\n${log}")
  endif()
endfunction()

# Evaluates `out`/<stream>.tum against `out`/groundtruth.tum (SE(3)-aligned, deckloc eval) and
# sets <prefix>_ate and <prefix>_max in the caller (metres), or "-" when the stream is absent.
function(fusion_scenario_eval out stream prefix)
  if(NOT EXISTS ${out}/${stream}.tum)
    set(${prefix}_ate "-" PARENT_SCOPE)
    set(${prefix}_max "-" PARENT_SCOPE)
    return()
  endif()
  execute_process(
    COMMAND ${DECKLOC} eval --gt ${out}/groundtruth.tum --est ${out}/${stream}.tum --json ${out}/eval_${stream}.json
    RESULT_VARIABLE rc OUTPUT_VARIABLE text ERROR_VARIABLE text)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "deckloc eval ${out}/${stream}.tum failed (${rc}):\n${text}")
  endif()
  file(READ ${out}/eval_${stream}.json json)
  string(JSON ate GET "${json}" ate aligned rmse_m)
  string(JSON worst GET "${json}" ate aligned max_m)
  set(${prefix}_ate ${ate} PARENT_SCOPE)
  set(${prefix}_max ${worst} PARENT_SCOPE)
endfunction()

# `value` cut to millimetres into `var`, for tables ("-" stays).
function(fusion_scenario_format var value)
  string(REGEX MATCH "^-?[0-9]+(\\.[0-9]?[0-9]?[0-9]?)?" cut "${value}")
  if(cut STREQUAL "")
    set(cut "${value}")
  endif()
  set(${var} ${cut} PARENT_SCOPE)
endfunction()
