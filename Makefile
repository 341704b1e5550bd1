# Entry point. Everything builds through CMake into build/ (or build-san-<sanitizers>/ for
# sanitizer runs, e.g. build-san-thread/ for SANITIZE=thread).
#   make deps   install the Debian packages the product needs (idempotent; needs root)
#   make        release build
#   make test   build and run every CppUTest suite through CTest
#   make sim    run the default software-in-the-loop mission
#   make bench  Google Benchmark suites, JSON under build/bench/
#   make clean  remove build trees
# The board (aarch64) from an x86-64 machine, ARCH=arm64 (docs/operations.md, "The board build"):
#   make deps ARCH=arm64     cross toolchain, qemu-user, and the arm64 sysroot build-arm64-sysroot/
#   make flight ARCH=arm64   build-flight-arm64/bin/fsw, flight configuration, no simulator
#   make test ARCH=arm64     the flight-logic suites (ctest -L flight) cross-built, run under qemu
#   make sim ARCH=arm64      the default SIL landing, arm64 build with the simulator, under qemu
#   make package ARCH=arm64  build-flight-arm64/quadfsw_<version>_arm64.deb
#   make package-check ARCH=arm64  install that package into an arm64 root, run it there
SHELL := /bin/bash
JOBS ?= $(shell nproc)
SANITIZE ?=
BUILD_TYPE ?= Release

ifeq ($(strip $(SANITIZE)),)
BUILD_DIR := build
else
# One tree per sanitizer set (build-san-thread, build-san-address-undefined): the instrumented
# objects of two sets cannot share a tree, and each set's suite can then be re-run alone.
comma := ,
BUILD_DIR := build-san-$(subst $(comma),-,$(strip $(SANITIZE)))
# Optimised with debug info: the sanitizers still see every access, and the vision and SIL
# suites stay within their time limits (an -O0 build runs them about ten times slower).
BUILD_TYPE := RelWithDebInfo
endif

DEB_PACKAGES := build-essential cmake pkg-config \
	libcpputest-dev libtomlplusplus-dev libcli11-dev libsodium-dev \
	libopencv-dev libeigen3-dev libgpiod-dev libbenchmark-dev \
	opencv-doc clang libclang-rt-14-dev tshark \
	libcpp-httplib-dev chromium python3-websocket

.PHONY: all deps build test sim bench clean campaign fuzz hil flight check-deps package package-check

all: build

# $(call install_debs,<packages>): installs only what is missing, so it is cheap to call
# before every build.
define install_debs
	@missing=""; for p in $(1); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -z "$$missing" ]; then echo "deps: all Debian packages present"; exit 0; fi; \
	if [ "$$(id -u)" != "0" ]; then \
	  echo "deps: missing packages:$$missing"; \
	  echo "deps: run 'sudo make deps' (installing Debian packages needs root)"; exit 1; fi; \
	echo "deps: installing$$missing"; \
	export DEBIAN_FRONTEND=noninteractive; \
	apt-get update -q && apt-get install -y -q --no-install-recommends $$missing
endef

HOST_ARCH := $(shell dpkg --print-architecture 2>/dev/null || echo amd64)
ARCH ?= $(HOST_ARCH)
ifneq ($(ARCH),$(HOST_ARCH))
ifneq ($(ARCH)-$(HOST_ARCH),arm64-amd64)
$(error ARCH=$(ARCH): only ARCH=arm64 from an amd64 machine is a supported cross-build)
endif
CROSS := arm64
endif

ifeq ($(CROSS),)
deps:
	$(call install_debs,$(DEB_PACKAGES))
else
# The arm64 libraries and headers come from a Debian arm64 root that mmdebstrap builds by
# extracting the packages (no maintainer script runs, so no emulation is needed). Multiarch
# (dpkg --add-architecture arm64) cannot hold them beside the amd64 ones: libopencv-dev is
# not Multi-Arch: same, and libopencv-imgcodecs-dev:arm64 needs libgdal32:arm64, which
# conflicts with libgdal32:amd64. A changed package list rebuilds the sysroot.
ARM64_HOST_PACKAGES := g++-aarch64-linux-gnu qemu-user mmdebstrap file
ARM64_SYSROOT_PACKAGES := libc6-dev,libstdc++-12-dev,libopencv-dev,libgpiod-dev,libsodium-dev,libtomlplusplus-dev,libcpputest-dev,libbenchmark-dev,libeigen3-dev,libcli11-dev
ARM64_SYSROOT ?= $(CURDIR)/build-arm64-sysroot
export FSW_ARM64_SYSROOT := $(ARM64_SYSROOT)
ARM64_CMAKE := -DCMAKE_TOOLCHAIN_FILE=$(CURDIR)/cmake/toolchain-aarch64-linux-gnu.cmake -DFSW_ARM64_SYSROOT=$(ARM64_SYSROOT)
QEMU_ARM64 := qemu-aarch64 -L $(ARM64_SYSROOT)

deps:
	$(call install_debs,$(DEB_PACKAGES) $(ARM64_HOST_PACKAGES))
	packaging/make_arm64_sysroot.sh $(ARM64_SYSROOT) $(ARM64_SYSROOT_PACKAGES)
endif

ifeq ($(CROSS),)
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

# Debug keeps NDEBUG undefined (assertions on); cmake/fsw_helpers.cmake compiles the fuzz tree
# with -O2 -g, coverage and ASan + UBSan on every library.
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

else
# ---- ARCH=arm64 from an amd64 machine -------------------------------------------------------
ARM64_FLIGHT_DIR := build-flight-arm64
ARM64_TEST_DIR := build-arm64

# The flight executable, flight configuration (no simulator), same link check as make flight.
flight: deps
	cmake -S . -B $(ARM64_FLIGHT_DIR) -DCMAKE_BUILD_TYPE=Release -DFSW_FLIGHT=ON $(ARM64_CMAKE)
	cmake --build $(ARM64_FLIGHT_DIR) -j $(JOBS) --target fsw
	@if grep -q sim_world $(ARM64_FLIGHT_DIR)/fsw/CMakeFiles/fsw.dir/link.txt; then \
	  echo "flight: the simulator is linked into fsw -- refusing"; exit 1; fi
	@file -b $(ARM64_FLIGHT_DIR)/bin/fsw | grep -q "ARM aarch64" || { echo "flight: $(ARM64_FLIGHT_DIR)/bin/fsw is not an aarch64 executable"; exit 1; }
	@echo "flight: $(ARM64_FLIGHT_DIR)/bin/fsw: $$(file -b $(ARM64_FLIGHT_DIR)/bin/fsw | cut -d, -f1-2)"

$(ARM64_TEST_DIR)/CMakeCache.txt:
	cmake -S . -B $(ARM64_TEST_DIR) -DCMAKE_BUILD_TYPE=Release $(ARM64_CMAKE)

# Full configuration (the simulator too, for make sim ARCH=arm64), but only the suites labelled
# `flight` are built and run: those that link neither the simulator nor the ground tool.
test: deps $(ARM64_TEST_DIR)/CMakeCache.txt
	cmake --build $(ARM64_TEST_DIR) -j $(JOBS) --target flight_tests
	cd $(ARM64_TEST_DIR) && ctest -L flight --output-on-failure -j $(JOBS)

# The default SIL landing flown by the arm64 build under qemu; compare its telemetry_sha256
# with the x86-64 run's (make sim).
sim: deps $(ARM64_TEST_DIR)/CMakeCache.txt
	cmake --build $(ARM64_TEST_DIR) -j $(JOBS) --target fsw
	$(QEMU_ARM64) ./$(ARM64_TEST_DIR)/bin/fsw --scenario tables/scenarios/landing_a.toml \
	  --report $(ARM64_TEST_DIR)/sim_report.json --summary --quiet

package: flight
	packaging/build_deb.sh $(ARM64_FLIGHT_DIR)/bin/fsw arm64 $(ARM64_FLIGHT_DIR)

# Installs the package into a fresh arm64 root (the sysroot's libraries plus an empty dpkg
# database) with dpkg --root, then runs the installed fsw there under qemu.
package-check: package
	packaging/check_install.sh $(ARM64_FLIGHT_DIR) $(ARM64_SYSROOT)
endif

clean:
	rm -rf build build-san build-san-* build-fuzz build-flight build-arm64 build-flight-arm64
