# The two entry points of the README: `make demo` and `make test`.
BUILD      ?= build
JOBS       ?= $(shell nproc)
CMAKE_ARGS ?=
CLI         = $(BUILD)/cli/tpg-explain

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

# Every test, every label.
test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD)
