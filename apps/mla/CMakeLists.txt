find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# One source file per subcommand, named after its module (cmd_<module>.cpp, or
# cmd_<module>_<job>.cpp); each registers itself with the registry.
set(MLA_COMMAND_SOURCES "")
foreach(module IN LISTS MLA_MODULES)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_${module}.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/cmd_${module}_*.cpp)
  list(APPEND MLA_COMMAND_SOURCES ${sources})
endforeach()
# `mla campaign` runs the Python driver of the openmla package (python/, docs/campaign.md).
if(MLA_WITH_PYTHON)
  list(APPEND MLA_COMMAND_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cmd_campaign.cpp)
endif()
add_executable(mla main.cpp command_registry.cpp cli_flags.cpp stop_signals.cpp ${MLA_COMMAND_SOURCES})
target_compile_options(mla PRIVATE ${MLA_WARNINGS})
target_include_directories(mla PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# CLI11 and nlohmann/json, header-only, parsed once for all the units (15 % of a unit's compile
# time; CLI11's inline virtual functions are still compiled in every unit that includes it).
if(MLA_PRECOMPILE_HEADERS)
  target_precompile_headers(mla PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <Eigen/Core>
                            <Eigen/Geometry> <filesystem> <fstream> <optional> <string> <vector>)
  set_source_files_properties(stop_signals.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
endif()
target_compile_definitions(mla PRIVATE MLA_DEFAULT_DATA_DIR="${MLA_DEFAULT_DATA_DIR}"
  MLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(MLA_WITH_PYTHON)
  target_compile_definitions(mla PRIVATE MLA_PYTHON_EXECUTABLE="${MLA_PYTHON_EXECUTABLE}"
    MLA_PYTHON_BUILD_DIR="${PROJECT_BINARY_DIR}/python"
    MLA_PYTHON_INSTALL_DIR="${CMAKE_INSTALL_PREFIX}/${MLA_PYTHON_INSTALL_DIR}")
endif()
target_link_libraries(mla PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json mla::core)
foreach(module IN LISTS MLA_MODULES)
  if(TARGET mla::${module})
    target_link_libraries(mla PRIVATE mla::${module})
  endif()
endforeach()
install(TARGETS mla RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
