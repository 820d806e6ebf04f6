#!/usr/bin/env bash
# Installs the Debian packages fastsim builds with (run as root on a fresh Debian machine).
# WITH_SUMO=1 also installs SUMO 1.15 (validation only; netconvert rebuilds the committed nets).
# WITH_PYTHON=1 also installs pybind11, PyTorch and pytest (the fastsim Python module and its tests).
# WITH_FUZZ=1 also installs clang with libFuzzer and LLVM's OpenMP (scripts/fuzz.sh).
# WITH_GEMM_LIBS=1 also installs OpenBLAS and oneDNN (bench/fastsim-gemm-libs, a measurement only).
# chromium (the replay's browser test) is installed where the archive has it; WITH_BROWSER=0 leaves it out.
set -euo pipefail
pkgs=(build-essential cmake libeigen3-dev libxsmm-dev libcli11-dev catch2 libpugixml-dev nlohmann-json3-dev libtomlplusplus-dev
      python3-matplotlib python3-numpy)
# sumo-tools holds /usr/share/sumo (SUMO_HOME: the CMake config that finds libsumo, data, tools); sumo only
# recommends it, and without it the build finds no SUMO and the sumo tests are skipped.
[ "${WITH_SUMO:-0}" = 1 ] && pkgs+=(sumo sumo-tools)
[ "${WITH_PYTHON:-0}" = 1 ] && pkgs+=(pybind11-dev python3-dev python3-torch python3-pytest)
[ "${WITH_FUZZ:-0}" = 1 ] && pkgs+=(clang libclang-rt-14-dev libomp-14-dev)
[ "${WITH_GEMM_LIBS:-0}" = 1 ] && pkgs+=(libopenblas-dev libdnnl-dev)
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
missing=()
for p in "${pkgs[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
updated=0
if [ ${#missing[@]} -gt 0 ]; then
  $SUDO apt-get update -qq && updated=1
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# Not every architecture or derivative ships chromium: without it the build is the same and only the
# browser test is skipped, so its absence (or a failed install) is a note, never an error.
if [ "${WITH_BROWSER:-1}" = 1 ] && ! dpkg -s chromium >/dev/null 2>&1; then
  apt-cache show chromium >/dev/null 2>&1 || [ "$updated" = 1 ] || $SUDO apt-get update -qq || true
  if apt-cache show chromium >/dev/null 2>&1; then
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends chromium ||
      echo "install_deps: chromium did not install; the replay's browser test will be skipped" >&2
  else
    echo "install_deps: no chromium package here; the replay's browser test will be skipped" >&2
  fi
fi
