#!/usr/bin/env bash
# Configures and builds fastsim in ./build (Release). BUILD_DIR and CMAKE_ARGS override.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release ${CMAKE_ARGS:-} >/dev/null
cmake --build "$build" -j"$(nproc)"
