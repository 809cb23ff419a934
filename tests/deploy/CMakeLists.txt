# The deploy module: the cycle clock and the PLC mapping (GoogleTest), and the
# hardware-in-the-loop tests of the two processes (pytest through /usr/bin/python3).
foreach(unit cycle_clock plc_mapping controller_config)
  mla_add_test(NAME deploy_${unit}_test SOURCES ${unit}_test.cpp LIBS mla::deploy mla::core
               LABEL deploy TIMEOUT 120)
endforeach()
target_compile_definitions(deploy_controller_config_test PRIVATE MLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mla_add_test(NAME deploy_controller_alloc_test SOURCES controller_alloc_test.cpp
             LIBS mla::sim mla::core LABEL deploy TIMEOUT 300)
target_compile_definitions(deploy_controller_alloc_test PRIVATE
                           MLA_DEPLOY_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
if(MLA_BUILD_APPS)
  foreach(case dcma_connection killing_the_plant killing_the_controller restarted
          garbage_and_total_station garbage_and_modbus pymodbus)
    string(REPLACE "_and_" " and " selector "${case}")
    add_test(NAME deploy_hil_${case}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/hil_test.py $<TARGET_FILE:mla>
                     ${CMAKE_CURRENT_BINARY_DIR}/hil -k ${selector})
    # Alone (RUN_SERIAL): beside another test's compute, the two processes miss deadlines and
    # the true error at the clamp, a one-instant figure, doubles (43.9 mm once against 19.0).
    set_tests_properties(deploy_hil_${case} PROPERTIES TIMEOUT 900 LABELS "deploy;hil"
                         RUN_SERIAL TRUE ENVIRONMENT "MLA_HIL_TIME_SCALE=${MLA_HIL_TIME_SCALE}")
  endforeach()
  # The connection's quality against the in-process run is a real-time figure (label
  # realtime): the sanitizer stage, where the instrumented processes miss deadlines, leaves it
  # to the Release stage (the link code it reaches runs there in the other cases).
  set_property(TEST deploy_hil_dcma_connection APPEND PROPERTY LABELS realtime)
endif()
