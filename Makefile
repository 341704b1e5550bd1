# Entry point. Everything builds through CMake into build/ (or build-san/ for sanitizer runs).
#   make deps   install the Debian packages the product needs (idempotent; needs root)
#   make        release build
#   make test   build and run every CppUTest suite through CTest
#   make sim    run the default software-in-the-loop mission
#   make bench  Google Benchmark suites, JSON under build/bench/
#   make clean  remove build trees
SHELL := /bin/bash
JOBS ?= $(shell nproc)
SANITIZE ?=
BUILD_TYPE ?= Release

ifeq ($(strip $(SANITIZE)),)
BUILD_DIR := build
else
BUILD_DIR := build-san
# Optimised with debug info: the sanitizers still see every access, and the vision and SIL
# suites stay within their time limits (an -O0 build runs them about ten times slower).
BUILD_TYPE := RelWithDebInfo
endif

DEB_PACKAGES := build-essential cmake pkg-config \
	libcpputest-dev libtomlplusplus-dev libcli11-dev libsodium-dev \
	libopencv-dev libeigen3-dev libgpiod-dev libbenchmark-dev \
	opencv-doc clang libclang-rt-14-dev tshark \
	libcpp-httplib-dev chromium python3-websocket

.PHONY: all deps build test sim bench clean campaign fuzz hil flight check-deps

all: build

# Installs only what is missing, so it is cheap to call before every build.
deps:
	@missing=""; for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -z "$$missing" ]; then echo "deps: all Debian packages present"; exit 0; fi; \
	if [ "$$(id -u)" != "0" ]; then \
	  echo "deps: missing packages:$$missing"; \
	  echo "deps: run 'sudo make deps' (installing Debian packages needs root)"; exit 1; fi; \
	echo "deps: installing$$missing"; \
	export DEBIAN_FRONTEND=noninteractive; \
	apt-get update -q && apt-get install -y -q --no-install-recommends $$missing

$(BUILD_DIR)/CMakeCache.txt:
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DFSW_SANITIZE="$(SANITIZE)"

build: deps $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 600

sim: build
	./$(BUILD_DIR)/bin/fsw --scenario tables/scenarios/landing_a.toml --report $(BUILD_DIR)/sim_report.json --summary --quiet

CAMPAIGN_RUNS ?= 100
campaign: build
	./$(BUILD_DIR)/bin/campaign --runs $(CAMPAIGN_RUNS) --jobs $(JOBS) --out $(BUILD_DIR)/campaign

bench: build
	mkdir -p $(BUILD_DIR)/bench
	cmake --build $(BUILD_DIR) --target run_benchmarks

fuzz: deps
	cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DFSW_FUZZ=ON
	cmake --build build-fuzz -j $(JOBS) --target fuzz_targets
	cmake --build build-fuzz --target run_fuzz

# Hardware-in-the-loop bench: fsw --hil and bench_sim as two real-time processes on loopback.
hil: build
	platform/linux/tools/run_hil.sh $(BUILD_DIR) tables/scenarios/landing_a.toml $(BUILD_DIR)/hil_report.json

# Flight configuration: real drivers only; the simulator is not even configured (FSW_FLIGHT).
flight: deps
	cmake -S . -B build-flight -DCMAKE_BUILD_TYPE=Release -DFSW_FLIGHT=ON
	cmake --build build-flight -j $(JOBS) --target fsw
	@if grep -q sim_world build-flight/fsw/CMakeFiles/fsw.dir/link.txt; then \
	  echo "flight: the simulator is linked into fsw -- refusing"; exit 1; fi
	@echo "flight: build-flight/bin/fsw --flight tables/hil/board.toml   (pre-flight check: add --preflight)"

clean:
	rm -rf build build-san build-fuzz build-flight
