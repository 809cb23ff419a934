# OpenMLA: the two commands are `make demo` and `make test` (README.md).
#   make test-sanitize   the test suite built with ASan + UBSan (build-sanitize/, clang)
#   make fuzz            every libFuzzer harness, FUZZ_RUNS inputs each (the same build)
#   make fuzz-smoke      the same, short (CI)
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
# A compiler cache speeds up rebuilds when the machine has one; nothing needs it. Without one,
# the headers the suites and the tool share are precompiled instead (ccache does not cache a
# translation unit that uses a precompiled header).
CCACHE := $(shell command -v ccache 2>/dev/null)
LAUNCHER := $(if $(CCACHE),-DCMAKE_CXX_COMPILER_LAUNCHER=$(CCACHE) -DMLA_PRECOMPILE_HEADERS=OFF)

# The sanitizer build: clang with ASan + UBSan, optimized (the suite must stay quick), line
# tables for the reports' stack traces, every finding fatal (cmake/MlaSanitizers.cmake). The
# same build holds the libFuzzer harnesses, so that the libraries are instrumented and compiled
# once for both. Benchmarks are not built there.
SANITIZERS ?= address;undefined
SANITIZE_DIR ?= build-sanitize
SANITIZE_CXX ?= clang++-14
SANITIZE_OPTIMIZE ?= -O2 -g1 -DNDEBUG
export ASAN_OPTIONS ?= detect_leaks=1
export UBSAN_OPTIONS ?= print_stacktrace=1:halt_on_error=1

# Fuzzing: libFuzzer in the sanitizer build.
FUZZ_RUNS ?= 1000000
FUZZ_TIME ?= 0
FUZZ_SMOKE_RUNS ?= 20000
FUZZ_SMOKE_TIME ?= 30
FUZZERS ?=

.PHONY: deps configure build demo test bench sanitize-configure test-sanitize fuzz-build fuzz fuzz-smoke clean

deps:
	scripts/install-deps

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(LAUNCHER) $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

demo: build
	scripts/demo $(BUILD_DIR)

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

bench: build
	scripts/run-benchmarks $(BUILD_DIR)

sanitize-configure: deps
	cmake -S . -B $(SANITIZE_DIR) -DCMAKE_CXX_COMPILER=$(SANITIZE_CXX) \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$(SANITIZE_OPTIMIZE)" \
	  -DMLA_SANITIZE="$(SANITIZERS)" -DMLA_FUZZ=ON -DMLA_BUILD_BENCH=OFF $(LAUNCHER) $(CMAKE_FLAGS)

# The browser cases (label browser) run in `make test` only: under the sanitizers the C++ they
# reach is the screen's server, which hmi_server_test drives over HTTP there, and a page
# rendered in software beside an instrumented controller and plant costs minutes. Two more
# run there only: the connection in the loop (label realtime), whose error at the clamp against
# the in-process run doubles when the instrumented processes miss deadlines; and the flags'
# contract (label startups), about 700 starts of an instrumented `mla` that each end in a
# refusal (the number reader is fuzzed).
SANITIZE_CTEST_ARGS ?= -LE "browser|realtime|startups"

test-sanitize: sanitize-configure
	cmake --build $(SANITIZE_DIR) -j $(JOBS)
	ctest --test-dir $(SANITIZE_DIR) --output-on-failure -j $(JOBS) $(SANITIZE_CTEST_ARGS)

fuzz-build: sanitize-configure
	cmake --build $(SANITIZE_DIR) -j $(JOBS) --target fuzz_all

fuzz: fuzz-build
	FUZZ_RUNS=$(FUZZ_RUNS) FUZZ_TIME=$(FUZZ_TIME) scripts/run-fuzzers $(SANITIZE_DIR) $(FUZZERS)

fuzz-smoke: fuzz-build
	FUZZ_RUNS=$(FUZZ_SMOKE_RUNS) FUZZ_TIME=$(FUZZ_SMOKE_TIME) scripts/run-fuzzers $(SANITIZE_DIR) $(FUZZERS)

clean:
	rm -rf $(BUILD_DIR) $(SANITIZE_DIR)
