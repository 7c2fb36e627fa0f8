# The two entry points of the README: `make demo` and `make test`.
BUILD      ?= build
ASAN_BUILD ?= build-asan
FUZZ_BUILD ?= build-fuzz
JOBS       ?= $(shell nproc)
CMAKE_ARGS ?=
CLI         = $(BUILD)/cli/tpg-explain

# The sanitizer build: clang when present (the fuzz build needs it anyway), else the default
# compiler; -O1 keeps ASan's reports readable and the suite fast. Labels listed in
# SANITIZE_EXCLUDE_LABELS (a CTest regex) are left out of the sanitizer run only: by default the
# `long` ones (whole bundled-agent episodes, run in the Release pass) and `browser` (the report
# in Chromium: the report's C++ side runs under the sanitizers in the webview tests, the browser
# adds only JavaScript), so that the suite stays within CI's time; SANITIZE_EXCLUDE_LABELS= runs
# every test twice.
SANITIZE_CXX            ?= $(shell command -v clang++ 2>/dev/null)
SANITIZE_CC             ?= $(shell command -v clang 2>/dev/null)
SANITIZE_EXCLUDE_LABELS ?= long|browser
SANITIZE_ENV = ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1:check_initialization_order=1 \
               LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp \
               UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

# Fuzzing: FUZZ_SECONDS per target; FUZZ_TARGETS to pick some (default: every target built).
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?=
FIXTURES     ?= $(CURDIR)/../shared/fixtures/gegelati

.PHONY: all deps configure build demo test test-release test-sanitize lint fuzz bench clean

all: build

deps:
	bash scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# The main job on the bundled defaults.
demo: build
	bash scripts/demo.sh $(CLI)

# Every test, every label: the Release build, then the whole suite again under ASan + UBSan.
test: test-release test-sanitize

test-release: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

test-sanitize: deps
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
	  -DCMAKE_C_FLAGS_DEBUG="-O1 -g1" -DTPGX_SANITIZE=ON -DTPGX_BUILD_BENCH=OFF -DTPGX_MPI=OFF -DTPGX_PYTHON=OFF \
	  $(if $(SANITIZE_CXX),-DCMAKE_CXX_COMPILER=$(SANITIZE_CXX) -DCMAKE_C_COMPILER=$(SANITIZE_CC)) \
	  $(CMAKE_ARGS)
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && $(SANITIZE_ENV) ctest --output-on-failure -j $(JOBS) \
	  $(if $(SANITIZE_EXCLUDE_LABELS),-LE '$(SANITIZE_EXCLUDE_LABELS)')

# Formatting (clang-format) and clang-tidy on the files changed against LINT_BASE (default:
# origin/main, else HEAD~1); LINT_ALL=1 checks every file. clang-tidy reads $(BUILD)'s
# compile_commands.json, so the build folder is configured first.
lint: configure
	BUILD=$(BUILD) bash scripts/lint.sh

# Every libFuzzer target, FUZZ_SECONDS each, on the seed corpora; new inputs are kept in
# $(FUZZ_BUILD)/corpus/, crashing inputs in $(FUZZ_BUILD)/artifacts/ (then add them under
# fuzz/regressions/<target>/ with the fix).
fuzz: deps
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTPGX_FUZZ=ON \
	  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DTPGX_BUILD_TESTS=OFF \
	  -DTPGX_BUILD_BENCH=OFF -DTPGX_MPI=OFF "-DTPGX_SKIP_LAYERS=render;webview" $(CMAKE_ARGS)
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target tpgx_fuzzers
	FUZZ_BUILD=$(FUZZ_BUILD) FUZZ_SECONDS=$(FUZZ_SECONDS) FIXTURES=$(FIXTURES) \
	  bash fuzz/run.sh $(FUZZ_TARGETS)

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(FUZZ_BUILD)
