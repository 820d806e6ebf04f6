// Demand until the episode generator of §4 lands: constant-rate Poisson arrivals per second per route,
// vehicle kind by penetration rate, speed factor drawn once per vehicle.
#pragma once
#include <vector>

#include "sim/rng.hpp"
#include "sim/scenario.hpp"
#include "sim/vehicle_type.hpp"

namespace fastsim {

// One scheduled vehicle of an episode.
struct TripSpec {
  double scheduled_s = 0.0;  // scheduled entry time; waiting at the entry counts in travel time
  int route = 0;
  VehicleKind kind = VehicleKind::Human;
  double speed_factor = 1.0;
};

struct ConstantDemand {
  double demand_vph = 2000.0;     // total over all entries
  double duration_s = 1200.0;     // arrivals in [0, duration)
  double av_share = 0.0;          // probability that a vehicle is an AV
  bool conservative_avs = false;  // AVs are the conservative type of §5
};

// Trips sorted by scheduled time (ties by route, then draw order): deterministic for a given rng state.
std::vector<TripSpec> constant_demand(const Scenario& sc, const ConstantDemand& d, Rng& rng);

}  // namespace fastsim
