# Thin wrapper over CMake. `make demo` and `make test` install what is missing first.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=RelWithDebInfo

# Debian 12 packages; nothing is downloaded from anywhere else. The build
# needs BUILD_DEB_PACKAGES (docker/Dockerfile installs only these, with
# `make deps-build`); plots, the compose-file tests (docker-compose config), the
# network-namespace tests (ip netns) and the container tests (docker.io's daemon
# and client, debootstrap for base images without a registry) need the rest.
BUILD_DEB_PACKAGES := cmake g++ make pkg-config libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools \
  libeigen3-dev libyaml-cpp-dev libgtest-dev libgmock-dev libcli11-dev nlohmann-json3-dev \
  libbenchmark-dev libssl-dev libtinyxml2-dev libzstd-dev libboost-dev \
  python3-dev pybind11-dev python3-pybind11 python3-numpy
# clang and its runtime build the YAML loader's libFuzzer target (tests/faults).
DEB_PACKAGES := $(BUILD_DEB_PACKAGES) python3 python3-matplotlib python3-pytest docker-compose iproute2 \
  clang libclang-rt-14-dev
# The container tests (make test, make test-docker): Docker's daemon and
# client, and debootstrap for the base images when no registry answers.
DOCKER_DEB_PACKAGES := docker.io debootstrap

.PHONY: all deps deps-build build install-python test test-docker demo bench format clean

all: build

# $(call install_missing,PACKAGES): apt-get install those not installed yet.
define install_missing
	@missing=$$(for p in $(1); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "make deps: installing:" $$missing; \
	  if [ "$$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi; \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	else echo "make deps: all Debian packages present"; fi
endef

# The recordings' tests (ctest -L viz) read MCAP files back with the reference
# reader from npm: Node and npm (Debian's, unless a Node with npm is already
# installed), then the exact versions of tests/record/package-lock.json.
NODE_DEB_PACKAGES := nodejs npm

deps: tests/record/node_modules/.package-lock.json
	$(call install_missing,$(DEB_PACKAGES))

tests/record/node_modules/.package-lock.json: tests/record/package-lock.json
	@if ! command -v npm >/dev/null 2>&1; then \
	  echo "make deps: installing:" $(NODE_DEB_PACKAGES); \
	  if [ "$$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi; \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $(NODE_DEB_PACKAGES); \
	fi
	cd tests/record && npm ci --no-audit --no-fund --loglevel=error
	@touch $@

deps-build:
	$(call install_missing,$(BUILD_DEB_PACKAGES))

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j$(JOBS)

# The Python module into Debian's dist-packages (docs/python.md).
install-python: build
	cmake --install $(BUILD) --component python

# The suite, then the container tests (ctest -L docker, docs/deploy.md): they
# start their own Docker daemon when none runs, build the image from this
# build's programs and fly the team in containers, serially, after the others
# (the containers load the whole machine). The image built from source (ctest
# -L image-from-source) takes longer than the suite's budget: run by hand.
test: build
	cd $(BUILD) && ctest --output-on-failure --timeout 600 -LE 'docker|image-from-source|scale-netns'
	$(call install_missing,$(DOCKER_DEB_PACKAGES))
	cd $(BUILD) && ctest --output-on-failure --timeout 900 -L docker

test-docker: build
	$(call install_missing,$(DOCKER_DEB_PACKAGES))
	cd $(BUILD) && ctest --output-on-failure --timeout 900 -L docker

# The paper's pre-flight check, then its five-quadrotor flight end to end with
# the live monitor; the figures land in out/demo/.
demo: build
	$(BUILD)/bin/continuum-plan check config/five_agent.yaml
	mkdir -p out/demo
	$(BUILD)/bin/continuum-launch config/five_agent.yaml --log out/demo/flight.csv --plot out/demo
	@echo "make demo: figures in out/demo/ (constraints.png, paths.png), log out/demo/flight.csv"

bench: build
	$(BUILD)/bin/bench_sim_step --benchmark_format=json
	$(BUILD)/bin/bench_monitor_sample --benchmark_format=json
	$(BUILD)/bin/bench_rtf
	$(BUILD)/bin/paper_table1
	$(BUILD)/bin/bench_discovery
	FASTRTPS_DEFAULT_PROFILES_FILE=config/dds_localhost.xml $(BUILD)/bin/bench_liveliness
	$(BUILD)/bin/bench_security

format:
	find core agent simulator monitor dds tools tests bench python -name '*.cpp' -o -name '*.hpp' | xargs clang-format -i

clean:
	rm -rf $(BUILD)
