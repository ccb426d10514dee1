# Front door: `make demo` runs the main job, `make test` runs every test (ctest and pytest).
# Both do their own set-up first (scripts/setup.sh).
VENV ?= .venv
BUILD ?= build/cpp
JOBS ?= $(shell nproc)
OUT ?= results/demo
# The demo is the paper's Experiment 3 (UR5), where PI²-KCCA's recording and guidance act
# with the paper's thresholds (in the SCARA experiments they hardly ever do), at a size that
# runs in seconds. The full tables are `make paper`: 30 seeds of each experiment with every
# method of its config (PI²-KCCA's shuffled control included), in the default regime
# (configs/*.yaml, results/) and in the paper's (configs/paper/*.yaml: per-step noise, via
# weight 1e12/m²; results/paper/).
DEMO_CONFIG ?= configs/ur5_via_one.yaml
DEMO_SEEDS ?= 10
METHODS ?= pi2,pi2-cma,pi2-kcca
PAPER_SEEDS ?= 30
PAPER_CONFIGS ?= $(foreach name,scara_via_one scara_via_two ur5_via_one,configs/$(name).yaml configs/paper/$(name).yaml)

.PHONY: setup demo paper test cpp-test py-test bench clean

setup:
	bash scripts/setup.sh

demo: setup
	$(VENV)/bin/pi2kcca-cli run $(DEMO_CONFIG) --seeds $(DEMO_SEEDS) --methods $(METHODS) \
		--workers $(JOBS) --out $(OUT)

paper: setup
	for config in $(PAPER_CONFIGS); do \
		$(VENV)/bin/pi2kcca-cli run $$config --seeds $(PAPER_SEEDS) --workers $(JOBS) --quiet || exit $$?; \
	done

# The same generator (Ninja), flags and compiler as the extension's build, so that ccache
# serves the core's objects from that build instead of compiling them a second time. The
# compiler is read from the extension's CMake cache: scikit-build-core picks g++ where
# CMake alone picks c++, and ccache keys on the compiler's name, so with c++ every object
# missed.
cpp-test:
	cxx=$$(sed -n 's/^CMAKE_CXX_COMPILER:FILEPATH=//p' build/python/CMakeCache.txt 2>/dev/null); \
	$(VENV)/bin/cmake -G Ninja -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DPI2KCCA_BUILD_TESTS=ON \
		-DCMAKE_MAKE_PROGRAM=$(abspath $(VENV))/bin/ninja $${cxx:+-DCMAKE_CXX_COMPILER=$$cxx}
	$(VENV)/bin/cmake --build $(BUILD) -j $(JOBS)
	cd $(BUILD) && ctest --output-on-failure --no-tests=error -j $(JOBS)

py-test:
	$(VENV)/bin/python -m pytest -q tests

test: setup cpp-test py-test

bench: setup
	bash bench/run.sh

clean:
	rm -rf build $(VENV)
