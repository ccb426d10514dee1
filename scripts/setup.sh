#!/usr/bin/env bash
# One-step set-up on Debian 12: system libraries from Debian, a virtual environment in
# .venv with the Python package installed from this checkout. Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."

DEB_PACKAGES=(build-essential cmake libeigen3-dev liborocos-kdl-dev liburdfdom-dev libgtest-dev libspectra-dev ccache chromium python3-venv python3-dev)
missing=()
for pkg in "${DEB_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
# python3-venv/python3-dev are only needed when the python3 on PATH is Debian's own.
if python3 -c 'import venv, sysconfig, os, sys; sys.exit(0 if os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")) else 1)' 2>/dev/null; then
  missing=("${missing[@]/python3-venv}"); missing=("${missing[@]/python3-dev}")
fi
# cmake and a C++ compiler may come from elsewhere (pip, pyenv); only ask for them when absent.
command -v cmake >/dev/null && missing=("${missing[@]/cmake}")
command -v g++ >/dev/null && missing=("${missing[@]/build-essential}")
read -r -a missing <<<"${missing[*]}"
if ((${#missing[@]})); then
  if [[ $(id -u) -eq 0 ]]; then
    echo "setup: installing Debian packages: ${missing[*]}"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
  else
    echo "setup: missing Debian packages; run:  sudo apt-get install -y ${missing[*]}" >&2
    exit 1
  fi
fi

VENV=${VENV:-.venv}
if [[ ! -x $VENV/bin/python ]]; then
  echo "setup: creating the virtual environment $VENV"
  python3 -m venv "$VENV"
fi
echo "setup: Python build tools (pip, scikit-build-core, pybind11, cmake, ninja)"
"$VENV/bin/python" -m pip install -q --upgrade pip
"$VENV/bin/python" -m pip install -q "scikit-build-core>=0.10" "pybind11>=2.12" "cmake>=3.18" ninja

# The package: its Python dependencies, then the C++ core and the pybind11 module compiled by
# CMake and Ninja. pip is verbose here so that the compile shows; the filter keeps one line
# per dependency and per compiled file, and the whole output goes to the log.
LOG=build/setup-pip.log
mkdir -p build
if [[ -d build/python/CMakeFiles ]]; then
  echo "setup: updating pi2kcca (only changed files are compiled; a few seconds to a minute)"
else
  echo "setup: first build: installs the Python dependencies (ray is the largest), then compiles the"
  echo "       C++ core and the Python module; several minutes on 2 free cores, up to half an hour on a"
  echo "       busy machine (ccache then serves the objects to 'make test' and later builds)"
fi
# Line by line as pip writes them (mawk, Debian's awk, would read the pipe in blocks).
show_progress() {
  local line re_step='^ *\[([0-9]+/[0-9]+)\] .* ([^ ]+)$'
  while IFS= read -r line; do
    if [[ $line == Collecting\ * ]]; then
      read -r -a words <<<"$line"
      echo "  dependency ${words[1]}"
    elif [[ $line == "Installing collected packages"* ]]; then
      echo "  installing ${line#*: }"
    elif [[ $line =~ $re_step ]]; then
      echo "  [${BASH_REMATCH[1]}] ${BASH_REMATCH[2]}"
    elif [[ $line == *error:* || $line == *"CMake Error"* ]]; then
      echo "  $line"
    fi
  done
}
started=$SECONDS
# No build isolation: the build directory build/python is reused between installs. The
# extra "ray" (the sweep's distributed backend) is installed so that its tests run too.
if ! "$VENV/bin/python" -m pip install -v --no-build-isolation ".[test,ray]" 2>&1 | tee "$LOG" | show_progress; then
  echo "setup: the build failed; the last lines of $LOG:" >&2
  tail -n 40 "$LOG" >&2
  exit 1
fi
echo "setup: ready ($VENV; pi2kcca built and installed in $((SECONDS - started)) s; log: $LOG)"
