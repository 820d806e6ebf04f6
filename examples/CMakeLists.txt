# Thin command-line mains over the library.
add_executable(fastsim-run fastsim_run.cpp)
target_link_libraries(fastsim-run PRIVATE fastsim_sim CLI11::CLI11)
