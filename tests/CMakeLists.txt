find_package(GTest REQUIRED)
mla_add_test_headers()
# The time scale of the hardware-in-the-loop tests (deploy, hmi): lower in a sanitizer build,
# whose processes are slower.
set(MLA_HIL_TIME_SCALE 5)
if(MLA_SANITIZE)
  set(MLA_HIL_TIME_SCALE 2)
endif()
# One folder per module: tests/<module>/CMakeLists.txt declares its suites with mla_add_test().
foreach(module IN LISTS MLA_MODULES)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt" AND TARGET mla::${module})
    add_subdirectory(${module})
  endif()
endforeach()
if(MLA_BUILD_APPS)
  add_subdirectory(cli)
endif()
add_subdirectory(package)
