# Thin command-line mains over the libraries.
add_executable(fastsim-run fastsim_run.cpp)
target_link_libraries(fastsim-run PRIVATE fastsim_control CLI11::CLI11)
add_executable(fastsim-train fastsim_train.cpp)
target_link_libraries(fastsim-train PRIVATE fastsim_ppo CLI11::CLI11)
add_executable(fastsim-eval fastsim_eval.cpp)
target_link_libraries(fastsim-eval PRIVATE fastsim_ppo CLI11::CLI11)
add_executable(queue-discharge queue_discharge.cpp)
target_link_libraries(queue-discharge PRIVATE fastsim_sim CLI11::CLI11)
