# The simulator library: knows nothing about RL, CLI11, Catch2 or libsumo.
add_library(fastsim_sim
  net_reader.cpp
  scenario.cpp
  route_table.cpp
  demand.cpp
  episodes.cpp
  rou_writer.cpp
  world.cpp
  signals.cpp
  induction_loop.cpp
  neighbours.cpp
  plan_speeds.cpp
  decide_junctions.cpp
  approach.cpp
  priority.cpp
  junction_conflicts.cpp
  crossing_leaders.cpp
  zipper.cpp
  lane_change_help.cpp
  lane_change_wants.cpp
  lane_change_prepass.cpp
  move_vehicles.cpp
  change_lanes.cpp
  insert_vehicles.cpp
  remove_arrived.cpp
  step.cpp
  episode.cpp
  metrics.cpp
  fcd_writer.cpp
  atomic_file.cpp
)
target_include_directories(fastsim_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(fastsim_sim PRIVATE FASTSIM_DEFAULT_MAPS_DIR="${FASTSIM_MAPS_DIR}")
target_link_libraries(fastsim_sim PUBLIC pugixml::pugixml nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
