# Runs can_codec_probe and decodes its frames with dbc_check.py (an independent DBC reader).
file(MAKE_DIRECTORY ${OUT_DIR})
execute_process(COMMAND ${PROBE} 50 OUTPUT_FILE ${OUT_DIR}/probe.txt RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "can_codec_probe failed: ${rc}")
endif()
execute_process(COMMAND ${PYTHON} ${SOURCE_DIR}/tests/hil/dbc_check.py ${SOURCE_DIR}/config/deckloc.dbc
                        ${OUT_DIR}/probe.txt RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "dbc_check.py found disagreements between config/deckloc.dbc and the encoder")
endif()
