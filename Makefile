# The two commands of the README:
#   make run    install dependencies if missing, build, start the daemon on
#               http://127.0.0.1:8080 with the embedded SQLite database var/ogns.db
#   make test   install dependencies if missing, build, run every test except
#               the `slow` label
# Other targets: make build, make bench, make slow-test, make fuzz-build, make clean.

MAKEFLAGS += --no-print-directory
BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
PORT ?= 8080
DB ?= var/ogns.db
CTEST_ARGS ?=

.PHONY: all deps configure build test slow-test run bench fuzz-build clean

all: build

deps:
	@bash deploy/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	@cd $(BUILD_DIR) && ctest -LE slow --output-on-failure -j $(JOBS) $(CTEST_ARGS)

slow-test: build
	@cd $(BUILD_DIR) && ctest -L slow --output-on-failure $(CTEST_ARGS)

run: build
	@mkdir -p $(dir $(DB))
	@./$(BUILD_DIR)/server/ogns serve --port $(PORT) --db $(DB) --demo

bench: build
	@for b in $(BUILD_DIR)/bench/*_bench; do echo "== $$b"; $$b; done

# libFuzzer targets (clang, ASan+UBSan) in build-fuzz/; see tests/fuzz/CMakeLists.txt.
fuzz-build: deps
	@CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOGNS_BUILD_FUZZ=ON -DOGNS_BUILD_BENCH=OFF >/dev/null
	@cmake --build build-fuzz -j $(JOBS)

clean:
	@rm -rf $(BUILD_DIR)
