#!/usr/bin/env bash
# The test command: installs what is missing, builds, runs every test (ctest).
# SANITIZE=1 builds into build-asan with AddressSanitizer + UndefinedBehaviorSanitizer instead (clang,
# scripts/sanitizer_build.sh; property tests run fewer seeds there).
set -euo pipefail
cd "$(dirname "$0")/.."
WITH_PYTHON="${WITH_PYTHON:-1}" bash scripts/install_deps.sh  # the Python module is tested too
if [ "${SANITIZE:-0}" = 1 ]; then
  bash scripts/sanitizer_build.sh
  cd build-asan
else
  bash scripts/build.sh
  cd build
fi
ctest --output-on-failure -j"$(nproc)"
