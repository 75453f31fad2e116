#!/usr/bin/env bash
# Sets up a fresh Debian machine for mixer_py: Eigen, clang, the Arm toolchain and QEMU
# from Debian, the pinned Python tools, then the package itself (its C++ extension is
# compiled here).
set -euo pipefail
export PIP_ROOT_USER_ACTION=ignore
cd "$(dirname "$0")/.."

# Debian packages, each only when missing: Eigen; clang with its sanitizer and libFuzzer
# runtimes (libclang-rt-dev), for the fuzzing and ASan/UBSan tests (tests/test_cpp_fuzz.py).
missing=""
[ -f /usr/share/eigen3/cmake/Eigen3Config.cmake ] || missing="$missing libeigen3-dev"
command -v clang++ >/dev/null || missing="$missing clang"
compgen -G "/usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-*.a" >/dev/null \
  || missing="$missing libclang-rt-dev"
# the Cortex-M4F toolchain and QEMU, for the firmware tests (tests/test_firmware.py)
# and valgrind, for instruction counts free of the machine's load (bench/bench_instructions.py)
for package in gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib \
  qemu-system-arm valgrind; do
  dpkg -s "$package" >/dev/null 2>&1 || missing="$missing $package"
done
if [ -n "$missing" ]; then
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  # shellcheck disable=SC2086  # the list is meant to split
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends $missing >/dev/null
fi

python3 -m pip install -q --disable-pip-version-check -r requirements-dev.txt
# test-only oracles without their (unused, heavy) dependencies: see requirements-oracle.txt
python3 -m pip install -q --disable-pip-version-check --no-deps -r requirements-oracle.txt
python3 -m pip install -q --disable-pip-version-check --no-build-isolation --no-deps -e .
