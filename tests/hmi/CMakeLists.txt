# The hmi module: the alarm list, the command gate, the live feed, the replay (GoogleTest), the
# server over real HTTP (cpp-httplib's client), and the page in headless Chromium (Playwright,
# tests/hmi/hmi_test.mjs) against `mla hmi replay` and `mla control` with `mla plant serve`.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED cpp-httplib)
foreach(unit alarm_list command_gate live_feed replay)
  mla_add_test(NAME hmi_${unit}_test SOURCES ${unit}_test.cpp LIBS mla::hmi mla::core
               LABEL hmi TIMEOUT 120)
endforeach()
mla_add_test(NAME hmi_server_test SOURCES server_test.cpp
             LIBS mla::hmi mla::core ${HTTPLIB_LIBRARIES} LABEL hmi TIMEOUT 120)
target_compile_options(hmi_server_test PRIVATE ${HTTPLIB_CFLAGS_OTHER})
if(MLA_BUILD_APPS AND EXISTS ${PROJECT_SOURCE_DIR}/tests/hmi/hmi_test.mjs)
  foreach(case replay auth connection estop dropout)
    add_test(NAME hmi_browser_${case}
             COMMAND ${MLA_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/hmi_test.mjs --mla $<TARGET_FILE:mla>
                     --out ${CMAKE_CURRENT_BINARY_DIR}/browser --case ${case})
    # Alone (RUN_SERIAL): a browser rendering in software takes most of a core, and beside the
    # other tests it would starve the controller's real-time loop.
    set_tests_properties(hmi_browser_${case} PROPERTIES TIMEOUT 600 LABELS "hmi;hil;browser"
                         RUN_SERIAL TRUE ENVIRONMENT "MLA_HIL_TIME_SCALE=${MLA_HIL_TIME_SCALE}")
  endforeach()
endif()
