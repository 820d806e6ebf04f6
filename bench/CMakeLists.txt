# Speed benchmarks: a separate program, never a test.
add_executable(fastsim-bench fastsim_bench.cpp)
target_link_libraries(fastsim-bench PRIVATE fastsim_rl CLI11::CLI11)
