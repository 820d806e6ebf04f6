// The RL part of a map's scenario.json (SPEC 5): where AVs are activated, the state's rows C and AV slots
// N, and the box positions are normalised by. The simulator reads the same file's traffic part
// (sim/net/scenario.hpp); a map the RL side works on carries both.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/net/network.hpp"
#include "sim/net/scenario.hpp"

namespace fastsim::rl {

struct ActivationZone {
  int edge = -1;
  double from_m = 0.0, to_m = 0.0;  // along the edge's lanes
};

struct RlScenario {
  double box_min_x = 0, box_min_y = 0, box_max_x = 1, box_max_y = 1;
  std::vector<ActivationZone> activation_zones;
  int max_vehicles_C = 0;
  int max_avs_N = 0;
};

// Reads and checks the RL fields of a scenario file against its network (zones on existing edges within
// their lengths, a non-empty box, positive integer C and N).
RlScenario rl_scenario_from_json(const nlohmann::json& j, const std::string& source, const Network& net);
RlScenario read_rl_scenario(const std::string& path, const Network& net);

// A map with its RL part: what environments, trainers and evaluations run on. It is a sim::Map, so the
// simulator's functions take it as one.
struct RlMap : Map {
  RlScenario rl;
};

// load_map plus the RL part of the same scenario file.
RlMap load_rl_map(const std::string& name, const std::string& dir);

}  // namespace fastsim::rl
