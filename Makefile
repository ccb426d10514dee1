# Front door: `make demo` runs the main job, `make test` runs every test (ctest and pytest).
# Both do their own set-up first (scripts/setup.sh).
VENV ?= .venv
BUILD ?= build/cpp
JOBS ?= $(shell nproc)
OUT ?= results/demo

.PHONY: setup demo test cpp-test py-test bench clean

setup:
	bash scripts/setup.sh

demo: setup
	$(VENV)/bin/pi2kcca-cli demo --out $(OUT)

cpp-test:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DPI2KCCA_BUILD_TESTS=ON
	cmake --build $(BUILD) -j $(JOBS)
	cd $(BUILD) && ctest --output-on-failure --no-tests=error -j $(JOBS)

py-test:
	$(VENV)/bin/python -m pytest -q tests

test: setup cpp-test py-test

bench: setup
	bash bench/run.sh

clean:
	rm -rf build $(VENV)
