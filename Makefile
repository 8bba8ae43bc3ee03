# tpsmooth: the two commands of a fresh Debian 12 machine (as root).
#   make demo   install missing packages, build (Release), smooth a bundled example
#   make test   same set-up, then every test through ctest, then each fuzz target briefly
# Also: make build, make bench (Google Benchmark, not part of the tests),
#   make test-sanitize (the suite under AddressSanitizer + UBSan, in the fuzz tree),
#   make controller-bench (LinuxCNC's planner times tpsmooth's output),
#   make fuzz (each libFuzzer target for FUZZ_SECONDS), make python (the
#   Python module in place), make occt-compare
#   (OpenCASCADE point fitting against the optimal method), make clean.

BUILD_DIR ?= build
JOBS      ?= $(shell nproc)
SUDO      := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
TPSMOOTH  := $(BUILD_DIR)/bin/tpsmooth

# Debian packages the build needs.
BUILD_PACKAGES := cmake make g++ pkg-config libeigen3-dev libfmt-dev nlohmann-json3-dev \
                  libcli11-dev libdxflib-dev libgtest-dev libgmock-dev libbenchmark-dev
# Debian packages only the tests need: LinuxCNC's rs274 interpreter judges our
# G-code and its simulator (shared/tools/linuxcnc, with numpy and scipy for
# the as-run deviation) times it; headless Chromium renders the HTML report.
# Installed without recommends, which would pull a real-time kernel.
# Also clang and its libFuzzer / sanitizer runtimes for the fuzz targets
# (with libstdc++, so the Debian fmt and dxflib link as they are).
FUZZ_PACKAGES := clang-14 libclang-rt-14-dev
# The Python module and its tests, from Debian's python3.
PYTHON_PACKAGES := pybind11-dev python3-dev python3-numpy python3-setuptools python3-wheel python3-venv python3-pytest
# FreeCAD 0.20, whose freecadcmd runs the FreeCAD post-processor's test
# (freecad/, tests/freecad).
FREECAD_PACKAGES := freecad
TEST_PACKAGES := linuxcnc-uspace python3-numpy python3-scipy chromium $(FUZZ_PACKAGES) $(PYTHON_PACKAGES) $(FREECAD_PACKAGES)

.PHONY: all deps deps-test deps-fuzz configure build demo test test-sanitize fuzz fuzz-build python bench controller-bench occt-compare clean

all: build

# Install each package only when it is missing (apt-get update once, first).
define apt_install_missing
	@missing=""; for p in $(1); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'install ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "tpsmooth: installing Debian packages:$$missing"; \
	  $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $(2) $$missing; \
	fi
endef

deps:
	$(call apt_install_missing,$(BUILD_PACKAGES),)

deps-test: deps
	$(call apt_install_missing,$(TEST_PACKAGES),--no-install-recommends)

deps-fuzz: deps
	$(call apt_install_missing,$(FUZZ_PACKAGES),--no-install-recommends)

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

demo: build
	@./examples/demo.sh $(TPSMOOTH)

test: deps-test configure
	cmake --build $(BUILD_DIR) -j $(JOBS)
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)
	$(MAKE) fuzz-build
	tests/fuzz/run.sh $(FUZZ_DIR) replay $(FUZZ_TARGETS)
	FUZZ_SEED=1 FUZZ_RUNS=$(FUZZ_TEST_RUNS) tests/fuzz/run.sh $(FUZZ_DIR) $(FUZZ_TEST_SECONDS) $(FUZZ_TARGETS)

# The whole suite under AddressSanitizer and UndefinedBehaviorSanitizer, built
# in the fuzz targets' tree (clang, the library compiled once for both); any
# report fails the run. Left out: LinuxCNC's simulator tests (real time, and
# only the bundled programs, which the rest of the suite smooths under the
# sanitizers too), the corpus's two large rasters (camotics-tiger-raster-large,
# gsender-mb23-3d-raster-large: over 20 minutes each instrumented; the
# sanitized suite still reads them against rs274) and the corpus in style
# arcs (the arc drawing has its own tests); make test runs them all.
test-sanitize: deps-test fuzz-build
	cmake --build $(FUZZ_DIR) -j $(JOBS) --target tpsmooth_tests tpsmooth_cli
	cd $(FUZZ_DIR) && ASAN_OPTIONS=abort_on_error=1:detect_leaks=1 \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --output-on-failure -j $(JOBS) \
	  -E '^LinuxcncSimulator[.]|^Real/Corpus[.].*(_raster_large_|_arcs( |$$))'

# libFuzzer targets (tests/fuzz): the G-code, DXF, JSON and CSV readers and
# smoothing what they accept, built with clang, ASan and UBSan. `make fuzz`
# replays the committed inputs, then fuzzes each target for FUZZ_SECONDS;
# `make test` does the same for FUZZ_TEST_SECONDS each.
FUZZ_DIR          ?= build-fuzz
FUZZ_TARGETS      ?= gcode dxf json csv smooth rs274_diff
FUZZ_SECONDS      ?= 300
FUZZ_TEST_SECONDS ?= 20
FUZZ_TEST_RUNS    ?= 20000
fuzz-build: deps-fuzz
	cmake -S . -B $(FUZZ_DIR) -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTPSMOOTH_FUZZ=ON
	cmake --build $(FUZZ_DIR) -j $(JOBS) --target $(FUZZ_TARGETS:%=%_fuzz)

fuzz: fuzz-build
	tests/fuzz/run.sh $(FUZZ_DIR) replay $(FUZZ_TARGETS)
	tests/fuzz/run.sh $(FUZZ_DIR) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

# The Python module, built in place beside python/tpsmooth/__init__.py.
python: deps
	$(call apt_install_missing,$(PYTHON_PACKAGES),--no-install-recommends)
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD_DIR) -j $(JOBS) --target tpsmooth_python

bench: configure
	cmake --build $(BUILD_DIR) -j $(JOBS) --target tpsmooth_bench
	$(BUILD_DIR)/bin/tpsmooth_bench

# LinuxCNC's own planner (shared/tools/linuxcnc, real time: about an hour)
# runs every bundled program and the corpus programs that machine in under
# 60 s, before and after smoothing at R = 0.01 and 0.05 mm, beside the
# G64 P Q peers; the table goes to build/controller-bench.md.
CONTROLLER_BENCH_ARGS ?=
controller-bench: deps-test build
	python3 bench/controller/controller_bench.py --output $(BUILD_DIR)/controller-bench.md $(CONTROLLER_BENCH_ARGS)

# OpenCASCADE's GeomAPI_PointsToBSpline against the optimal method on the five
# cases (bench/occt_compare.cpp): only this target needs OpenCASCADE.
OCCT_PACKAGES := libocct-foundation-dev libocct-modeling-data-dev libocct-modeling-algorithms-dev
occt-compare: deps
	$(call apt_install_missing,$(OCCT_PACKAGES),--no-install-recommends)
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD_DIR) -j $(JOBS) --target tpsmooth_occt_compare
	$(BUILD_DIR)/bin/tpsmooth_occt_compare examples/cases/*.json

clean:
	rm -rf $(BUILD_DIR)
