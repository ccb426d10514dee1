#!/usr/bin/env bash
# Benchmarks (never part of the test verdict): the C++ benches, then the Python ones beside
# their peers from PyPI, in a separate venv so the peers' pins cannot touch the test venv.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build/bench -DPI2KCCA_BUILD_TESTS=OFF -DPI2KCCA_BUILD_BENCH=ON >/dev/null
cmake --build build/bench -j "$(nproc)" >/dev/null
for exe in build/bench/bench/bench_*; do
  [[ -x $exe ]] && "$exe"
done
VENV=build/bench-venv
[[ -x $VENV/bin/python ]] || python3 -m venv "$VENV"
"$VENV/bin/python" -m pip install -q "scikit-build-core>=0.10" "pybind11>=2.12" numpy
"$VENV/bin/python" -m pip install -q -r bench/requirements.txt
"$VENV/bin/python" -m pip install -q --no-build-isolation ".[ray]"
# One thread each: the targets are single-core numbers.
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
for script in bench/bench_*.py; do
  "$VENV/bin/python" "$script"
done
