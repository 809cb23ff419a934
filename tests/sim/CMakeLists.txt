mla_add_test(NAME sim_pursuit_test SOURCES pursuit_test.cpp LIBS mla::sim LABEL sim)
mla_add_test(NAME sim_connection_test SOURCES connection_test.cpp LIBS mla::sim LABEL sim)
target_compile_definitions(sim_connection_test PRIVATE MLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(sim_pursuit_test PRIVATE MLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
