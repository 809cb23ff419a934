# Fuzz harnesses of every parser (libFuzzer). Each harness fuzz/<name>_fuzz.cpp defines
# LLVMFuzzerTestOneInput; its seed corpus is fuzz/corpus/<name>/, an optional dictionary of the
# format's tokens is fuzz/dict/<name>.dict, and the reproducers of crashes once found are in
# fuzz/regressions/<name>/ (docs/fuzzing.md).
#  - Always: fuzz_<name>_regression replays the corpus and the reproducers as a CTest test
#    (label fuzz), so they stay regression tests in every build, the sanitizer build included.
#  - With -DMLA_FUZZ=ON (clang, `make fuzz`): fuzz_<name> is the libFuzzer binary; the target
#    fuzz_all builds every one of them, and harnesses.txt lists them for scripts/run-fuzzers.
set(MLA_FUZZ_MANIFEST ${CMAKE_CURRENT_BINARY_DIR}/harnesses.txt)
file(WRITE ${MLA_FUZZ_MANIFEST} "# name\tbinary\tcorpus\tregressions\tdictionary\n")
if(MLA_FUZZ)
  add_custom_target(fuzz_all)
endif()

# The regression tests' driver, compiled once for all of them.
add_library(fuzz_regression_main OBJECT regression_main.cpp)
target_compile_options(fuzz_regression_main PRIVATE ${MLA_WARNINGS})

# mla_add_fuzzer(NAME <name> SOURCES <name>_fuzz.cpp [more...] LIBS <targets...>)
# The harness is compiled once (with MLA_FUZZ, with libFuzzer's coverage instrumentation) and
# linked into both programs.
function(mla_add_fuzzer)
  cmake_parse_arguments(F "" "NAME" "SOURCES;LIBS" ${ARGN})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${F_NAME})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${F_NAME})
  set(dictionary ${CMAKE_CURRENT_SOURCE_DIR}/dict/${F_NAME}.dict)
  if(NOT IS_DIRECTORY ${corpus})
    message(FATAL_ERROR "fuzz harness ${F_NAME}: its seed corpus ${corpus} is missing")
  endif()
  add_library(fuzz_${F_NAME}_harness OBJECT ${F_SOURCES})
  target_compile_options(fuzz_${F_NAME}_harness PRIVATE ${MLA_WARNINGS}
                         $<$<BOOL:${MLA_FUZZ}>:-fsanitize=fuzzer-no-link>)
  target_link_libraries(fuzz_${F_NAME}_harness PRIVATE ${F_LIBS})
  add_executable(fuzz_${F_NAME}_regression $<TARGET_OBJECTS:fuzz_${F_NAME}_harness>
                 $<TARGET_OBJECTS:fuzz_regression_main>)
  target_link_libraries(fuzz_${F_NAME}_regression PRIVATE ${F_LIBS})
  set(folders ${corpus})
  if(EXISTS ${regressions})
    list(APPEND folders ${regressions})
  endif()
  add_test(NAME fuzz_${F_NAME}_regression COMMAND fuzz_${F_NAME}_regression ${folders})
  set_tests_properties(fuzz_${F_NAME}_regression PROPERTIES LABELS fuzz TIMEOUT 300)
  if(MLA_FUZZ)
    add_executable(fuzz_${F_NAME} $<TARGET_OBJECTS:fuzz_${F_NAME}_harness>)
    target_link_options(fuzz_${F_NAME} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${F_NAME} PRIVATE ${F_LIBS})
    add_dependencies(fuzz_all fuzz_${F_NAME})
  endif()
  if(NOT EXISTS ${dictionary})
    set(dictionary "")
  endif()
  file(APPEND ${MLA_FUZZ_MANIFEST}
       "${F_NAME}\t${CMAKE_CURRENT_BINARY_DIR}/fuzz_${F_NAME}\t${corpus}\t${regressions}\t${dictionary}\n")
endfunction()

# The core readers (the examples of the convention).
mla_add_fuzzer(NAME core_parse SOURCES core_parse_fuzz.cpp LIBS mla::core)
mla_add_fuzzer(NAME core_yaml SOURCES core_yaml_fuzz.cpp LIBS mla::core)

# Harnesses are added below, one line each.
mla_add_fuzzer(NAME otg_batch SOURCES otg_batch_fuzz.cpp LIBS mla::otg)
mla_add_fuzzer(NAME scenario SOURCES scenario_fuzz.cpp LIBS mla::sim)
mla_add_fuzzer(NAME arm_yaml SOURCES arm_yaml_fuzz.cpp LIBS mla::kin mla::dyn)
mla_add_fuzzer(NAME kin_pose SOURCES kin_pose_fuzz.cpp LIBS mla::kin)
mla_add_fuzzer(NAME wamit SOURCES wamit_fuzz.cpp LIBS mla::sea)
mla_add_fuzzer(NAME sea_metadata SOURCES sea_metadata_fuzz.cpp LIBS mla::sea)
mla_add_fuzzer(NAME predict_model SOURCES predict_model_fuzz.cpp LIBS mla::predict)
mla_add_fuzzer(NAME sea_csv SOURCES sea_csv_fuzz.cpp LIBS mla::predict)
mla_add_fuzzer(NAME ident_table SOURCES ident_table_fuzz.cpp LIBS mla::ident)
mla_add_fuzzer(NAME sensorlink_geocom SOURCES sensorlink_geocom_fuzz.cpp LIBS mla::sensorlink)
mla_add_fuzzer(NAME sensorlink_nmea SOURCES sensorlink_nmea_fuzz.cpp LIBS mla::sensorlink)
mla_add_fuzzer(NAME plc_map SOURCES plc_map_fuzz.cpp LIBS mla::plc)
mla_add_fuzzer(NAME plc_decode SOURCES plc_decode_fuzz.cpp LIBS mla::plc)
if(TARGET mla::hmi)
  mla_add_fuzzer(NAME hmi_gate SOURCES hmi_gate_fuzz.cpp LIBS mla::hmi)
endif()
if(TARGET mla::calib)
  mla_add_fuzzer(NAME calib_arm SOURCES calib_arm_fuzz.cpp LIBS mla::calib)
endif()
if(TARGET mla::deploy)
  mla_add_fuzzer(NAME controller_config SOURCES controller_config_fuzz.cpp LIBS mla::deploy)
endif()
