# The experiment harness (SPEC 8): grid files, job lists, running jobs as processes, the report.
# It runs fastsim-train and fastsim-eval as programs and links only the simulator (for the maps).
find_package(Threads REQUIRED)
add_library(fastsim_harness grid.cpp job_state.cpp runner.cpp report.cpp)
target_link_libraries(fastsim_harness PUBLIC fastsim_sim PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
                      Threads::Threads)
