# Front door: `make demo` runs the main job, `make test` runs every test (ctest and pytest).
# Both do their own set-up first (scripts/setup.sh).
VENV ?= .venv
BUILD ?= build/cpp
JOBS ?= $(shell nproc)
OUT ?= results/demo
# The demo is the paper's Experiment 1 (SCARA, one via-point), then its Experiment 3 (UR5),
# where PI²-KCCA's recording and guidance act with the paper's thresholds (in the SCARA
# experiments they hardly ever do), each at a size that runs in seconds, each into
# $(OUT)/<experiment>. The full tables are `make paper`: 30 seeds of each experiment with every
# method of its config (PI²-KCCA's shuffled control included), in the default regime
# (configs/*.yaml, results/) and in the paper's (configs/paper/*.yaml: per-step noise, via
# weight 1e12/m²; results/paper/).
DEMO_CONFIGS ?= configs/scara_via_one.yaml configs/ur5_via_one.yaml
DEMO_SEEDS ?= 10
METHODS ?= pi2,pi2-cma,pi2-kcca
PAPER_SEEDS ?= 30
PAPER_CONFIGS ?= $(foreach name,scara_via_one scara_via_two ur5_via_one,configs/$(name).yaml configs/paper/$(name).yaml)

.PHONY: setup demo paper test cpp-test cpp-sanitize py-test bench bench-readme clean

setup:
	bash scripts/setup.sh

demo: setup
	for config in $(DEMO_CONFIGS); do \
		$(VENV)/bin/pi2kcca-cli run $$config --seeds $(DEMO_SEEDS) --methods $(METHODS) \
			--workers $(JOBS) --out $(OUT)/$$(basename $$config .yaml) || exit $$?; \
	done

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

# The C++ tests again under AddressSanitizer and UndefinedBehaviorSanitizer (CI runs it
# after `make test`): any report fails the run. Its own build folder and flags; ccache keeps
# its objects, so a rerun compiles only what changed.
SANITIZE_BUILD ?= build/cpp-sanitize
SANITIZE_FLAGS = -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
cpp-sanitize:
	$(VENV)/bin/cmake -G Ninja -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPI2KCCA_BUILD_TESTS=ON \
		-DCMAKE_MAKE_PROGRAM=$(abspath $(VENV))/bin/ninja -DCMAKE_CXX_FLAGS="$(SANITIZE_FLAGS)" \
		-DCMAKE_EXE_LINKER_FLAGS="$(SANITIZE_FLAGS)" -DCMAKE_SHARED_LINKER_FLAGS="$(SANITIZE_FLAGS)"
	$(VENV)/bin/cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	cd $(SANITIZE_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
		UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --output-on-failure --no-tests=error -j $(JOBS)

py-test:
	$(VENV)/bin/python -m pytest -q tests

test: setup cpp-test py-test

# The benchmark table (bench/README.md): every case interleaved over rounds, pi2kcca beside
# its peers from PyPI; e.g. `make bench BENCH_ARGS="--rounds 3"`. bench-readme puts the last
# table (build/bench/table.md) into README.md's Performance section.
bench: setup
	bash bench/run.sh $(BENCH_ARGS)

bench-readme:
	python3 bench/readme_table.py build/bench/table.md README.md

clean:
	rm -rf build $(VENV)
