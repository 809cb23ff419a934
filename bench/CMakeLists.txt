find_package(benchmark REQUIRED)
# One program per module: bench/<module>_bench.cpp linked with mla::<module>.
foreach(module IN LISTS MLA_MODULES)
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/${module}_bench.cpp)
  if(EXISTS ${source} AND TARGET mla::${module})
    add_executable(${module}_bench ${source})
    target_compile_options(${module}_bench PRIVATE ${MLA_WARNINGS})
    target_link_libraries(${module}_bench PRIVATE mla::${module} benchmark::benchmark
                          benchmark::benchmark_main)
  endif()
endforeach()
# The joint benchmark drives the closed loop of sim::HydraulicJoints too.
if(TARGET joint_bench AND TARGET mla::sim)
  target_link_libraries(joint_bench PRIVATE mla::sim)
endif()
# The calibration tools (pose selection, observability).
if(TARGET mla::calib)
  add_executable(calib_tools_bench calib_tools_bench.cpp)
  target_compile_options(calib_tools_bench PRIVATE ${MLA_WARNINGS})
  target_link_libraries(calib_tools_bench PRIVATE mla::calib mla::core benchmark::benchmark
                        benchmark::benchmark_main)
endif()
# The trajectory generator's calculation time per category of problem (docs/results.md).
if(TARGET mla::otg)
  add_executable(otg_categories_bench otg_categories_bench.cpp)
  target_compile_options(otg_categories_bench PRIVATE ${MLA_WARNINGS})
  target_link_libraries(otg_categories_bench PRIVATE mla::otg mla::core benchmark::benchmark
                        benchmark::benchmark_main)
endif()
# Optional side-by-side comparison with Ruckig, from its source tree (never a dependency):
#   cmake -DMLA_RUCKIG_SOURCE=<dir> ... && cmake --build build --target otg_ruckig_compare
set(MLA_RUCKIG_SOURCE "" CACHE PATH "A Ruckig source tree for bench/otg_ruckig_compare (optional)")
if(MLA_RUCKIG_SOURCE AND TARGET mla::otg)
  file(GLOB ruckig_sources ${MLA_RUCKIG_SOURCE}/src/ruckig/*.cpp)
  list(FILTER ruckig_sources EXCLUDE REGEX "cloud_client")
  add_library(mla_bench_ruckig STATIC ${ruckig_sources})
  target_include_directories(mla_bench_ruckig SYSTEM PUBLIC ${MLA_RUCKIG_SOURCE}/include)
  target_compile_features(mla_bench_ruckig PUBLIC cxx_std_17)
  add_executable(otg_ruckig_compare otg_ruckig_compare.cpp)
  target_compile_options(otg_ruckig_compare PRIVATE ${MLA_WARNINGS})
  target_link_libraries(otg_ruckig_compare PRIVATE mla::otg mla::core mla_bench_ruckig)
endif()
