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
# Each bench executable rewritten in one sequential copy (its time stamp kept, so that the
# build does not relink it): the linker writes its output piecemeal, and the page cache then
# held the file so that the task-space bench, whose code is spread over KDL, libm and Eigen,
# ran 27 % slower from it than from a copy of the same bytes (13.9 against 10.8 ms).
for program in build/bench/cpp/bench/bench_* build/bench/cpp/bench/kcca_growth; do
  [ -x "$program" ] && [ -f "$program" ] || continue
  cp -p "$program" "$program.copy" && mv -f "$program.copy" "$program"
done
exec "$VENV/bin/python" bench/interleave.py "$@"
