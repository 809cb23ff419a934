# mla_add_module(NAME <name> SOURCES <files...> [PARSERS <files...>] [PUBLIC_DEPS <targets...>]
#                [PRIVATE_DEPS <targets...>])
# Creates the library target mla_<name> with the alias mla::<name>, public headers under
# include/mla/<name>/, the house warnings, and registers it for export in the package config.
# PARSERS (some of SOURCES): the sources that read outside input (files, packets, requests),
# which the fuzz harnesses exercise. With MLA_FUZZ only they get libFuzzer's coverage
# instrumentation: it guides the fuzzer by the parsers' own branches, and kept off the
# numerics it leaves the sanitizer build's test suite three times faster.
set(MLA_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wno-missing-field-initializers)

function(mla_add_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;PARSERS;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target mla_${M_NAME})
  add_library(${target} STATIC ${M_SOURCES})
  foreach(parser IN LISTS M_PARSERS)
    if(NOT parser IN_LIST M_SOURCES)
      message(FATAL_ERROR "mla_add_module(${M_NAME}): PARSERS ${parser} is not one of its SOURCES")
    endif()
  endforeach()
  if(MLA_FUZZ AND M_PARSERS)
    set_source_files_properties(${M_PARSERS} PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
  endif()
  add_library(mla::${M_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${M_NAME} POSITION_INDEPENDENT_CODE ON)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${target} PRIVATE ${MLA_WARNINGS})
  target_link_libraries(${target} PUBLIC ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  # An instrumented library needs the sanitizer runtimes in every program that links it, the
  # installed package's consumers included (cmake/MlaSanitizers.cmake).
  target_link_options(${target} INTERFACE ${MLA_SANITIZE_LINK_OPTIONS})
  install(TARGETS ${target} EXPORT mlaTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/mla/${M_NAME}
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mla)
  set_property(GLOBAL APPEND PROPERTY MLA_INSTALLED_MODULES ${M_NAME})
endfunction()

# The headers every test suite includes, GoogleTest's and Eigen's above all: precompiled once,
# in mla_test_headers, and reused by every suite (with MLA_PRECOMPILE_HEADERS). Parsing them
# was about a fifth of each suite's compile time.
set(MLA_TEST_PRECOMPILED_HEADERS <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry> <algorithm>
    <array> <cmath> <cstdio> <filesystem> <fstream> <limits> <memory> <numbers> <optional>
    <sstream> <stdexcept> <string> <vector>)

# mla_add_test_headers(): the target whose precompiled headers the suites reuse (the suites'
# flags, an empty source); call it before the first mla_add_test.
function(mla_add_test_headers)
  if(NOT MLA_PRECOMPILE_HEADERS)
    return()
  endif()
  set(source ${PROJECT_BINARY_DIR}/mla_test_headers.cpp)
  file(CONFIGURE OUTPUT ${source} CONTENT "// The precompiled headers of the test suites.\n")
  add_library(mla_test_headers STATIC ${source})
  target_compile_options(mla_test_headers PRIVATE ${MLA_WARNINGS})
  target_compile_features(mla_test_headers PRIVATE cxx_std_20)
  target_link_libraries(mla_test_headers PRIVATE GTest::gtest Eigen3::Eigen)
  target_precompile_headers(mla_test_headers PRIVATE ${MLA_TEST_PRECOMPILED_HEADERS})
endfunction()

# mla_add_test(NAME <name> SOURCES <files...> LIBS <targets...> [TIMEOUT <s>] [LABEL <label>]
#              [ARGS <arguments...>])
# One GoogleTest executable registered as one CTest test (run with ARGS), labelled with its
# module.
function(mla_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT;LABEL" "SOURCES;LIBS;ARGS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_compile_options(${T_NAME} PRIVATE ${MLA_WARNINGS})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  if(TARGET mla_test_headers)
    # Eigen's include path too: a suite that does not otherwise see Eigen reads the headers.
    target_link_libraries(${T_NAME} PRIVATE Eigen3::Eigen)
    target_precompile_headers(${T_NAME} REUSE_FROM mla_test_headers)
  endif()
  add_test(NAME ${T_NAME} COMMAND ${T_NAME} ${T_ARGS})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  set_tests_properties(${T_NAME} PROPERTIES TIMEOUT ${T_TIMEOUT})
  if(T_LABEL)
    set_tests_properties(${T_NAME} PROPERTIES LABELS ${T_LABEL})
  endif()
endfunction()

# mla_package_dependency(<PackageName>): a package that consumers of the installed targets must
# find too (static libraries carry their link dependencies). Eigen3, yaml-cpp, nlohmann_json, FFTW3.
function(mla_package_dependency name)
  set_property(GLOBAL APPEND PROPERTY MLA_FIND_DEPENDENCIES ${name})
endfunction()
