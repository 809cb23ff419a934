# Instrumentation of the whole build (every library, test, tool and harness), set at configure
# time; `make test-sanitize` and `make fuzz` use it in their own build folders.
#  MLA_SANITIZE: sanitizers, e.g. "address;undefined". Any finding aborts the program
#    (-fno-sanitize-recover=all), so a test with a memory error or undefined behaviour fails;
#    frame pointers keep the reports' stack traces complete. GCC or clang.
#  MLA_FUZZ: the libFuzzer binaries (clang only). The libraries' parsers get libFuzzer's
#    coverage instrumentation (-fsanitize=fuzzer-no-link, the PARSERS of mla_add_module), so
#    the fuzzer is guided by their own branches; fuzz/CMakeLists.txt links each harness with
#    libFuzzer's main.
set(MLA_SANITIZE_LINK_OPTIONS "")
if(MLA_SANITIZE)
  list(JOIN MLA_SANITIZE "," mla_sanitizers)
  message(STATUS "mla: sanitizers ${mla_sanitizers}")
  add_compile_options(-fsanitize=${mla_sanitizers} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  set(MLA_SANITIZE_LINK_OPTIONS -fsanitize=${mla_sanitizers})
  add_link_options(${MLA_SANITIZE_LINK_OPTIONS})
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC's flow analysis is unreliable on instrumented code: false "may be used uninitialized"
    # warnings inside the standard library (std::function in <regex>).
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

if(MLA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MLA_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14; "
                        "`make fuzz` configures it")
  endif()
endif()
