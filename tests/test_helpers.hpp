// Shared test fixtures: the committed maps loaded once, worlds on them, scripted vehicles.
#pragma once
#include <algorithm>
#include <memory>
#include <string>

#include "sim/net/route_table.hpp"
#include "rl/rl_scenario.hpp"
#include "sim/net/scenario.hpp"
#include "sim/step/world.hpp"

namespace fastsim::test {

// Property tests run all their seeds in the plain build. Under the sanitizers (ASan + UBSan at -O1,
// ~10x slower) they run a quarter of them, at least three: memory errors show on any seed, and the
// plain pass of the same CI run covers every seed.
#ifdef FASTSIM_SANITIZED_BUILD
constexpr bool kSanitizedBuild = true;
#else
constexpr bool kSanitizedBuild = false;
#endif
constexpr int property_seeds(int plain) { return kSanitizedBuild ? std::max(3, plain / 4) : plain; }

struct LoadedMap {
  rl::RlMap map;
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

// `name` inside this test process's own scratch directory: a fresh mkdtemp directory under
// $TMPDIR (or /tmp), created on first use and removed with everything in it when the process
// exits, so that two test runs never share or leave behind a file.
std::string scratch_path(const std::string& name);

}  // namespace fastsim::test
