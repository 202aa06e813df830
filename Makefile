# The README's commands. Every target installs what is missing first, so a fresh
# clone needs nothing else: `make demo` renders, `make test` runs the whole suite.
BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc)
# CI turns warnings into errors; a developer's build only warns.
WERROR ?= $(if $(filter true,$(CI)),ON,OFF)
SANITIZE ?= OFF

SPEECHFACE := $(BUILD_DIR)/speechface

.PHONY: all deps configure build demo test bench fuzz clean

all: build

deps:
	@bash tools/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) \
	  -DSPEECHFACE_WERROR=$(WERROR) -DSPEECHFACE_SANITIZE=$(SANITIZE) >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

# The demo needs only the renderer: build only that (make test builds the rest).
demo: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target speechface
	@bash tools/run-demo.sh $(SPEECHFACE)

test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

bench: build
	@bash tools/run-bench.sh $(BUILD_DIR)

# Every parser under libFuzzer with ASan + UBSan, FUZZ_SECONDS each (docs/reliability.md).
FUZZ_SECONDS ?= 60
fuzz: deps
	@bash tools/fuzz.sh $(FUZZ_SECONDS)

clean:
	rm -rf $(BUILD_DIR) build-fuzz out
