#!/usr/bin/env bash
# Sets up a fresh Debian machine for mixer_py: Eigen from Debian, the pinned Python
# tools, then the package itself (its C++ extension is compiled here).
set -euo pipefail
export PIP_ROOT_USER_ACTION=ignore
cd "$(dirname "$0")/.."

if [ ! -f /usr/share/eigen3/cmake/Eigen3Config.cmake ]; then
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq libeigen3-dev >/dev/null
fi

python3 -m pip install -q --disable-pip-version-check -r requirements-dev.txt
python3 -m pip install -q --disable-pip-version-check --no-build-isolation --no-deps -e .
