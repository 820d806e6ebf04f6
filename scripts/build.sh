#!/usr/bin/env bash
# Configures and builds fastsim in ./build (Release). BUILD_DIR and CMAKE_ARGS override; TARGETS
# (space-separated) builds only those targets and what they need (default: everything).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release ${CMAKE_ARGS:-} >/dev/null
targets=()
for t in ${TARGETS:-}; do targets+=(--target "$t"); done
cmake --build "$build" -j"$(nproc)" "${targets[@]}"
