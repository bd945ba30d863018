# CAN: the DBC held against the encoder (fast, no bus; label "can", not "unit": the sanitizer
# build makes only the unit-test executable), and hardware-in-the-loop tests on a real
# kernel's vcan (label "hil"): the host's vcan where it exists, otherwise a qemu VM
# (toolchain/vm_run.sh).
find_program(DECKLOC_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT DECKLOC_SYSTEM_PYTHON)
  find_program(DECKLOC_SYSTEM_PYTHON NAMES python3 REQUIRED)
endif()

add_executable(can_codec_probe ${CMAKE_CURRENT_SOURCE_DIR}/can_codec_probe.cpp)
target_link_libraries(can_codec_probe PRIVATE deckloc_app deckloc_warnings)

add_test(NAME can_dbc_matches_encoder
  COMMAND ${CMAKE_COMMAND} -DPROBE=$<TARGET_FILE:can_codec_probe> -DPYTHON=${DECKLOC_SYSTEM_PYTHON}
          -DSOURCE_DIR=${DECKLOC_ROOT} -DOUT_DIR=${CMAKE_BINARY_DIR}/test_output/can_dbc
          -P ${CMAKE_CURRENT_SOURCE_DIR}/dbc_check.cmake)
set_tests_properties(can_dbc_matches_encoder PROPERTIES LABELS can TIMEOUT 60)

# The SocketCAN backend on vcan: round trip, error frames, a full kernel queue, interface down/up.
add_executable(socketcan_hil_test ${CMAKE_CURRENT_SOURCE_DIR}/socketcan_hil_test.cpp)
target_link_libraries(socketcan_hil_test PRIVATE deckloc_drivers GTest::gtest GTest::gtest_main deckloc_warnings)
add_test(NAME hil_socketcan
  COMMAND ${DECKLOC_ROOT}/toolchain/vm_run.sh ${CMAKE_BINARY_DIR}/test_output/hil_socketcan
          ${CMAKE_CURRENT_SOURCE_DIR}/socketcan_hil.sh $<TARGET_FILE:socketcan_hil_test>)
set_tests_properties(hil_socketcan PROPERTIES LABELS hil TIMEOUT 900 COST 33 SKIP_RETURN_CODE 77 RESOURCE_LOCK deckloc_vcan)

# The service on vcan: 3 s of the nominal scenario (lidar only, lock-step, so the VM's slowness
# changes nothing but the wall time), captured with candump, decoded with the DBC and compared
# with fused.tum and fused_uncertainty.csv; commands sent with cansend meanwhile (service_hil.sh). lock_memory is off: mlockall makes the VM fault in ~400 MB it never uses.
add_test(NAME hil_service_can
  COMMAND ${DECKLOC_ROOT}/toolchain/vm_run.sh ${CMAKE_BINARY_DIR}/test_output/hil_service_can
          ${CMAKE_CURRENT_SOURCE_DIR}/service_hil.sh $<TARGET_FILE:deckloc> ${DECKLOC_ROOT} lockstep 3 1
          --set loop.lock_memory=false)
set_tests_properties(hil_service_can PROPERTIES LABELS hil TIMEOUT 900 COST 70 SKIP_RETURN_CODE 77 RESOURCE_LOCK deckloc_vcan
                     ENVIRONMENT "DECKLOC_VM_CPUS=2")
