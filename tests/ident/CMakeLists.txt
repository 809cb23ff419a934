# The ident module's suites, and its scipy oracle (skipped, saying why, without scipy).
foreach(unit table frf step gain_curve chirp modes)
  mla_add_test(NAME ident_${unit}_test SOURCES ${unit}_test.cpp LIBS mla::ident mla::core
               LABEL ident TIMEOUT 300)
endforeach()
if(MLA_BUILD_APPS)
  add_test(NAME ident_frf_scipy
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/frf_scipy_test.py
                   $<TARGET_FILE:mla> ${CMAKE_CURRENT_BINARY_DIR}/frf_scipy)
  set_tests_properties(ident_frf_scipy PROPERTIES TIMEOUT 300 LABELS ident SKIP_RETURN_CODE 77)
endif()
