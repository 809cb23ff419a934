# Command-line contract tests: run the real `mla` binary and check its outputs.
# One script per module: <module>_cli_test.sh, called as `bash script MLA_BINARY WORK_DIR`.
foreach(module IN LISTS MLA_MODULES)
  set(script ${CMAKE_CURRENT_SOURCE_DIR}/${module}_cli_test.sh)
  if(EXISTS ${script})
    add_test(NAME ${module}_cli COMMAND bash ${script} $<TARGET_FILE:mla>
             ${CMAKE_CURRENT_BINARY_DIR}/${module}_cli)
    set_tests_properties(${module}_cli PROPERTIES TIMEOUT 600 LABELS cli
      ENVIRONMENT "MLA_SOURCE_DIR=${PROJECT_SOURCE_DIR};MLA_DATA_DIR=${MLA_DEFAULT_DATA_DIR}")
  endif()
endforeach()
# The numeric flags of every subcommand (one shared mechanism, apps/mla/cli_flags.hpp).
add_test(NAME flags_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/flags_cli_test.sh
         $<TARGET_FILE:mla> ${CMAKE_CURRENT_BINARY_DIR}/flags_cli)
# About 700 starts of `mla` that each end in the flag's refusal (label startups): the sanitizer
# stage leaves them to the Release stage (the number reader, core::parse_double, is fuzzed).
set_tests_properties(flags_cli PROPERTIES TIMEOUT 600 LABELS "cli;startups"
  ENVIRONMENT "MLA_SOURCE_DIR=${PROJECT_SOURCE_DIR};MLA_DATA_DIR=${MLA_DEFAULT_DATA_DIR}")
# `mla joint swing` (the residual swing experiment, src/sim/residual_swing.cpp).
add_test(NAME joint_swing_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/joint_swing_cli_test.sh
         $<TARGET_FILE:mla> ${CMAKE_CURRENT_BINARY_DIR}/joint_swing_cli)
set_tests_properties(joint_swing_cli PROPERTIES TIMEOUT 600 LABELS cli
  ENVIRONMENT "MLA_SOURCE_DIR=${PROJECT_SOURCE_DIR};MLA_DATA_DIR=${MLA_DEFAULT_DATA_DIR}")
# The installation from files: `mla scene check`, arm files and vessel files in `mla run` and
# `mla pursuit`.
add_test(NAME install_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_cli_test.sh
         $<TARGET_FILE:mla> ${CMAKE_CURRENT_BINARY_DIR}/install_cli)
set_tests_properties(install_cli PROPERTIES TIMEOUT 600 LABELS cli
  ENVIRONMENT "MLA_SOURCE_DIR=${PROJECT_SOURCE_DIR};MLA_DATA_DIR=${MLA_DEFAULT_DATA_DIR}")
# `mla calib base-frame` and `mla calib iso9283` (the calibration tools).
if(TARGET mla::calib)
  add_test(NAME calib_tools_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/calib_tools_cli_test.sh
           $<TARGET_FILE:mla> ${CMAKE_CURRENT_BINARY_DIR}/calib_tools_cli)
  set_tests_properties(calib_tools_cli PROPERTIES TIMEOUT 600 LABELS cli
    ENVIRONMENT "MLA_SOURCE_DIR=${PROJECT_SOURCE_DIR};MLA_DATA_DIR=${MLA_DEFAULT_DATA_DIR}")
endif()
# The longest start first (as in tests/sim).
foreach(long predict_cli sim_cli install_cli)
  if(TEST ${long})
    set_tests_properties(${long} PROPERTIES COST 50)
  endif()
endforeach()
