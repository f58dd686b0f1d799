# dgpos — the two set-up commands: `make demo` and `make test` (each installs what is missing,
# configures, builds, then runs). Other targets: build, bench, sanitize, fuzz, clean.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps configure build test demo bench sanitize fuzz clean

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > $(BUILD).cmake.log 2>&1 || (cat $(BUILD).cmake.log; exit 1)

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 900 -LE slow

demo: build
	@$(BUILD)/bin/dgpos demo --out out/demo

bench: build
	@bash scripts/run-benchmarks.sh $(BUILD)

# ASan + UBSan build of the unit tests.
sanitize: deps
	@cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" -DDGPOS_SANITIZE=ON -DDGPOS_BUILD_BENCH=OFF > build-asan.cmake.log 2>&1 || (cat build-asan.cmake.log; exit 1)
	@cmake --build build-asan -j $(JOBS)
	@cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure -j $(JOBS) -L unit -LE slow --timeout 900

# libFuzzer on every parser, FUZZ_SECONDS each (default 30).
FUZZ_SECONDS ?= 30
fuzz:
	@DGPOS_WITH_FUZZ=1 bash scripts/install-deps.sh
	@CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" -DDGPOS_FUZZ=ON -DDGPOS_BUILD_TESTS=OFF > build-fuzz.cmake.log 2>&1 || (cat build-fuzz.cmake.log; exit 1)
	@cmake --build build-fuzz -j $(JOBS) --target fuzzers
	@bash scripts/run-fuzzers.sh build-fuzz $(FUZZ_SECONDS)

clean:
	rm -rf $(BUILD) build-asan build-fuzz *.cmake.log
