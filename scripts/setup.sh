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
  python3 -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install -q --upgrade pip
"$VENV/bin/python" -m pip install -q "scikit-build-core>=0.10" "pybind11>=2.12" "cmake>=3.18" ninja
# No build isolation: the build directory build/python is reused between installs. The
# extra "ray" (the sweep's distributed backend) is installed so that its tests run too.
"$VENV/bin/python" -m pip install -q --no-build-isolation ".[test,ray]"
echo "setup: ready ($VENV)"
