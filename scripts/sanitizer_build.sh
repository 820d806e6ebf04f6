#!/usr/bin/env bash
# The sanitizer build shared by the test command's SANITIZE=1 pass and scripts/fuzz.sh: clang with
# AddressSanitizer + UndefinedBehaviorSanitizer and libFuzzer's coverage instrumentation, in
# build-asan/. One build serves both (it was two, a GCC ASan build and a clang fuzz build, 17 + 5 min
# of CI's time). -O1 and line tables only: ASan's usual optimisation, and stack traces keep file:line
# while the build takes less than half the time of -O2 -g.
#   usage: bash scripts/sanitizer_build.sh [TARGET ...]   (no target: everything)
set -euo pipefail
cd "$(dirname "$0")/.."
WITH_FUZZ=1 bash scripts/install_deps.sh
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DFASTSIM_FUZZ=ON \
      "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG" >/dev/null
if [ $# -gt 0 ]; then
  cmake --build build-asan -j"$(nproc)" --target "$@"
else
  cmake --build build-asan -j"$(nproc)"
fi
