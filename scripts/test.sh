#!/usr/bin/env bash
# The test command: installs what is missing, builds, runs every test (ctest).
# SANITIZE=1 builds into build-asan with AddressSanitizer + UndefinedBehaviorSanitizer instead.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
if [ "${SANITIZE:-0}" = 1 ]; then
  BUILD_DIR=build-asan CMAKE_ARGS="-DFASTSIM_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo" bash scripts/build.sh
  cd build-asan
else
  bash scripts/build.sh
  cd build
fi
ctest --output-on-failure -j"$(nproc)"
