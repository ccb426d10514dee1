#!/usr/bin/env bash
# `make bench` (never part of the test verdict): builds the C++ benches, then measures every
# case of bench/ interleaved and prints one table (bench/interleave.py; bench/README.md).
# Arguments go to bench/interleave.py, e.g. `bash bench/run.sh --rounds 3 --only 'kcca.*'`.
# Expects `make setup`'s venv (.venv, with pi2kcca); the peers' venvs are made from PyPI
# under build/bench/venvs on first use; the table goes to build/bench/table.md.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=${VENV:-.venv}
# The same generator and compiler as the extension's build, so that ccache serves the
# core's objects (as in the Makefile's cpp-test).
cxx=$(sed -n 's/^CMAKE_CXX_COMPILER:FILEPATH=//p' build/python/CMakeCache.txt 2>/dev/null || true)
"$VENV/bin/cmake" -G Ninja -S . -B build/bench/cpp -DCMAKE_BUILD_TYPE=Release -DPI2KCCA_BUILD_TESTS=OFF \
  -DPI2KCCA_BUILD_BENCH=ON -DCMAKE_MAKE_PROGRAM="$(pwd)/$VENV/bin/ninja" ${cxx:+-DCMAKE_CXX_COMPILER=$cxx} >/dev/null
"$VENV/bin/cmake" --build build/bench/cpp -j "$(nproc)" >/dev/null
exec "$VENV/bin/python" bench/interleave.py "$@"
