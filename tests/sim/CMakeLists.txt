# The predicted reference against the oracle, half of the suite's time, is a CTest entry of its
# own, so that both cores share the suite.
set(oracle_case Pursuit.PredictedReferenceAgainstOracle)
mla_add_test(NAME sim_pursuit_test SOURCES pursuit_test.cpp LIBS mla::sim LABEL sim
             ARGS --gtest_filter=-${oracle_case})
add_test(NAME sim_pursuit_oracle_test COMMAND sim_pursuit_test --gtest_filter=${oracle_case})
set_tests_properties(sim_pursuit_oracle_test PROPERTIES TIMEOUT 600 LABELS sim)
# Likewise the sine experiments over ten seeds, half of the connection suite's time.
set(seed_sweep Connection.SineExperimentsConnectForTenSeeds)
mla_add_test(NAME sim_connection_test SOURCES connection_test.cpp LIBS mla::sim LABEL sim
             ARGS --gtest_filter=-${seed_sweep})
add_test(NAME sim_connection_seeds_test COMMAND sim_connection_test --gtest_filter=${seed_sweep})
set_tests_properties(sim_connection_seeds_test PROPERTIES TIMEOUT 600 LABELS sim)
target_compile_definitions(sim_connection_test PRIVATE MLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(sim_pursuit_test PRIVATE MLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mla_add_test(NAME sim_scenario_file_test SOURCES scenario_file_test.cpp LIBS mla::sim LABEL sim)
target_compile_definitions(sim_scenario_file_test PRIVATE MLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The connection report rendered by headless Chromium: the arm views drawn where the data says
# (skipped, with the reason, when chromium is not installed).
if(TARGET mla)
  add_test(NAME sim_report_render_test
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_test.py $<TARGET_FILE:mla>
                   ${CMAKE_CURRENT_BINARY_DIR}/report_render)
  set_tests_properties(sim_report_render_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS sim)
endif()
mla_add_test(NAME sim_sensors_test SOURCES sensors_test.cpp LIBS mla::sim LABEL sim)
mla_add_test(NAME sim_joint_drive_test SOURCES joint_drive_test.cpp LIBS mla::sim mla::core LABEL sim)
mla_add_test(NAME sim_dynamics_study_test SOURCES dynamics_study_test.cpp LIBS mla::sim mla::core LABEL sim)
mla_add_test(NAME sim_residual_swing_test SOURCES residual_swing_test.cpp LIBS mla::sim LABEL sim)
mla_add_test(NAME sim_installation_file_test SOURCES installation_file_test.cpp LIBS mla::sim LABEL sim)
target_compile_definitions(sim_installation_file_test PRIVATE MLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mla_add_test(NAME sim_clearance_test SOURCES clearance_test.cpp LIBS mla::sim LABEL sim)
mla_add_test(NAME sim_connection_controller_test SOURCES connection_controller_test.cpp LIBS mla::sim LABEL sim)
# The longest suites start first (CTest runs the costliest first; a new build folder has no
# measured costs), so that none is left running alone at the end.
set_tests_properties(sim_connection_seeds_test sim_connection_test sim_pursuit_oracle_test
                     sim_pursuit_test PROPERTIES COST 100)
