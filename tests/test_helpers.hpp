// Shared test fixtures: the committed maps loaded once, worlds on them, scripted vehicles.
#pragma once
#include <memory>
#include <string>

#include "sim/route_table.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"

namespace fastsim::test {

struct LoadedMap {
  Map map;
  RouteTable routes;
};

// The committed map `name` (cached for the whole test run).
const LoadedMap& loaded_map(const std::string& name);

// IDM for every vehicle: scenes whose expected figures come from SUMO's IDM trajectories (deterministic
// with speed factor 1, unlike Krauss's dawdling).
SimConfig idm_config();

// A fresh world on a committed map with no scheduled trips.
std::unique_ptr<World> empty_world(const std::string& map, SimConfig cfg = {});

int lane_index(const World& w, const std::string& lane_id);
int route_index(const World& w, const std::string& route_id);

// Minimum bumper gap between consecutive vehicles over all lanes (+inf with fewer than two).
double min_lane_gap(const World& w);

// Hash of the full dynamic state, for bit-identical comparisons.
uint64_t state_hash(const World& w);

}  // namespace fastsim::test
