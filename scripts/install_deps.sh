#!/usr/bin/env bash
# Installs the Debian packages fastsim builds with (run as root on a fresh Debian machine).
# WITH_SUMO=1 also installs SUMO 1.15 (validation only; netconvert rebuilds the committed nets).
# WITH_PYTHON=1 also installs pybind11, PyTorch and pytest (the fastsim Python module and its tests).
# WITH_FUZZ=1 also installs clang with libFuzzer and LLVM's OpenMP (scripts/fuzz.sh).
set -euo pipefail
pkgs=(build-essential cmake libeigen3-dev libcli11-dev catch2 libpugixml-dev nlohmann-json3-dev libtomlplusplus-dev
      python3-matplotlib python3-numpy)
# sumo-tools holds /usr/share/sumo (SUMO_HOME: the CMake config that finds libsumo, data, tools); sumo only
# recommends it, and without it the build finds no SUMO and the sumo tests are skipped.
[ "${WITH_SUMO:-0}" = 1 ] && pkgs+=(sumo sumo-tools)
[ "${WITH_PYTHON:-0}" = 1 ] && pkgs+=(pybind11-dev python3-dev python3-torch python3-pytest)
[ "${WITH_FUZZ:-0}" = 1 ] && pkgs+=(clang libclang-rt-14-dev libomp-14-dev)
missing=()
for p in "${pkgs[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
