cmake_minimum_required(VERSION 3.25)
project(mla VERSION 0.1.0 DESCRIPTION "OpenMLA: automatic connection of offshore marine loading arms"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MLA_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MLA_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(MLA_BUILD_APPS "Build the mla command-line tool" ON)
option(MLA_BUILD_EXAMPLES "Build the tutorial programs in examples/ (CTest runs them)" ON)
set(MLA_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address;undefined")
option(MLA_FUZZ "Build the libFuzzer binaries of fuzz/ (needs clang)" OFF)
option(MLA_PRECOMPILE_HEADERS "Precompile the headers the test suites and the command-line tool share (faster builds)" ON)
option(MLA_USE_LLD "Link with LLVM's lld when the compiler can (Debian lld)" ON)

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
# lld links the hundred-odd test and tool programs about 2.5 times as fast as GNU ld (an
# instrumented suite: 0.8 s against 2.1 s); GNU ld when it is missing.
if(MLA_USE_LLD)
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=lld MLA_HAVE_LLD)
  if(MLA_HAVE_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()
include(MlaModule)
include(MlaSanitizers)

# Where the shared third-party data (WAMIT sets) live by default: ../shared/data next to the
# source tree (DESIGN.md 5b). Overridable at run time with MLA_DATA_DIR or per-command flags.
set(MLA_DEFAULT_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Default location of the shared data sets")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
mla_package_dependency(Eigen3)

# Modules in dependency order (DESIGN.md 3): each one that exists is added.
# MLA_ENABLE_MODULES restricts the build to some modules (and their subcommands), e.g. while
# working on one of them: -DMLA_ENABLE_MODULES="viz;sea". The default "all" follows the list
# below, so that a build folder configured before a module was added builds it too.
set(MLA_ALL_MODULES viz otg sea kin dyn calib ident joint predict plan connect plc sensorlink sim hmi deploy)
set(MLA_ENABLE_MODULES "all" CACHE STRING "Modules to build (all, or a list)")
if(MLA_ENABLE_MODULES STREQUAL "all")
  set(MLA_ENABLE_MODULES ${MLA_ALL_MODULES})
endif()
# core (strict parsing, random numbers) is the foundation of every module: always built.
set(MLA_MODULES core)
foreach(module IN LISTS MLA_ALL_MODULES)
  if(module IN_LIST MLA_ENABLE_MODULES)
    list(APPEND MLA_MODULES ${module})
  endif()
endforeach()
foreach(module IN LISTS MLA_MODULES)
  if(EXISTS "${PROJECT_SOURCE_DIR}/src/${module}/CMakeLists.txt")
    add_subdirectory(src/${module})
  endif()
endforeach()

# The Python package openmla (python/, docs/python.md): on by default when pybind11 is found for
# the system interpreter (Debian's /usr/bin/python3, which has numpy, scipy, pytest and Dask).
set(MLA_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter of openmla")
set(Python_EXECUTABLE ${MLA_PYTHON_EXECUTABLE})
set(Python3_EXECUTABLE ${MLA_PYTHON_EXECUTABLE})
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
# Not in an instrumented build: the interpreter does not load the sanitizers' runtimes.
set(mla_python_default ${pybind11_FOUND})
if(MLA_SANITIZE OR MLA_FUZZ)
  set(mla_python_default OFF)
endif()
option(MLA_BUILD_PYTHON "Build the Python package openmla (needs pybind11)" ${mla_python_default})
set(MLA_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where cmake --install puts the openmla package (relative to the prefix)")
if(MLA_BUILD_PYTHON AND NOT pybind11_FOUND)
  message(FATAL_ERROR "MLA_BUILD_PYTHON: pybind11 not found (scripts/install-deps installs it)")
endif()
# The package binds the simulations and its tests compare with the command-line tool.
set(MLA_WITH_PYTHON OFF)
if(MLA_BUILD_PYTHON AND MLA_BUILD_APPS AND "sim" IN_LIST MLA_MODULES)
  set(MLA_WITH_PYTHON ON)
endif()

if(MLA_BUILD_APPS)
  add_subdirectory(apps/mla)
endif()

if(MLA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(fuzz)
  include(MlaSourceChecks)
endif()

if(MLA_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(MLA_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(MLA_WITH_PYTHON)
  add_subdirectory(python)
endif()

include(MlaPackage)
