# fastsim: options and subdirectories in dependency order (sim <- apps, tests, bench).
cmake_minimum_required(VERSION 3.18)
project(fastsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# One instruction-set level for every program and test, so that the test build trains as fast as the
# main job and a seed gives the same bytes on every machine of that level (SPEC 11). x86-64-v4 (AVX-512
# F/BW/DQ/VL: AMD Zen 4 and later, Intel server CPUs since Skylake-SP) by default, the fastest build on
# the reference machine (docs/speed.md); a CPU without it gets one line saying so. x86-64-v3 (AVX2, FMA)
# for other CPUs, "native" for this CPU only: their results differ from x86-64-v4's.
set(FASTSIM_ISA "x86-64-v4" CACHE STRING "Instruction-set level of every program (-march=...): x86-64-v4, x86-64-v3, native or x86-64")
option(FASTSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FASTSIM_BUILD_TESTS "Build the Catch2 test suite" ON)
option(FASTSIM_FUZZ "Build the libFuzzer harnesses (clang; implies ASan + UBSan)" OFF)

add_compile_options(-Wall -Wextra)
# No fused multiply-adds behind our back: a -march=native build then computes the same trajectories,
# bit for bit, as the portable one (GCC contracts a*b+c by default, differently per context).
add_compile_options(-ffp-contract=off)
# errno is never read: sqrt() then compiles to one instruction (and may vectorize), same results.
add_compile_options(-fno-math-errno)
add_compile_definitions(EIGEN_DONT_PARALLELIZE)
# The libraries link into the Python module (a shared object) too, so they are position-independent
# (Debian's compiler makes every executable so already, -fPIE). Without semantic interposition -fPIC
# code may still inline and specialise a file's own global functions as -fPIE code does.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)
if(NOT FASTSIM_ISA MATCHES "^(x86-64|x86-64-v2|x86-64-v3|x86-64-v4|native)$")
  message(FATAL_ERROR "FASTSIM_ISA=${FASTSIM_ISA}: expected x86-64, x86-64-v2, x86-64-v3, x86-64-v4 or native")
endif()
add_compile_options(-march=${FASTSIM_ISA})
# GCC 12 warns that AVX-512's _mm512_undefined_ps() is used uninitialised inside Eigen's GEMM packing
# (hundreds of lines for every file that multiplies matrices); it is undefined on purpose.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND FASTSIM_ISA MATCHES "^(x86-64-v4|native)$")
  add_compile_options(-Wno-maybe-uninitialized)
endif()
if(FASTSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FASTSIM_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(FASTSIM_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(FASTSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)
find_package(pugixml REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)

# Where the committed maps live; the apps take --maps-dir or FASTSIM_MAPS_DIR to override.
set(FASTSIM_MAPS_DIR "${CMAKE_SOURCE_DIR}/maps")

add_subdirectory(sim)
add_subdirectory(control)
add_subdirectory(rl)
# The Python module (pybind11), when pybind11 is installed; never in the sanitizer or fuzz builds.
if(NOT FASTSIM_SANITIZE)
  add_subdirectory(python)
endif()
add_subdirectory(harness)
add_subdirectory(examples)
add_subdirectory(bench)
add_subdirectory(validation)
if(FASTSIM_FUZZ)
  add_subdirectory(fuzz)
endif()
if(FASTSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
