// Traffic demand: the trips of an episode. Arrivals are a Poisson count per second and route at a
// (possibly time-varying) rate; vehicle kind by penetration rate; speed factor drawn once per vehicle.
#pragma once
#include <functional>
#include <vector>

#include "sim/common/rng.hpp"
#include "sim/net/scenario.hpp"
#include "sim/models/vehicle_type.hpp"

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

// Rate of route r in second t, veh/h.
using RouteRate = std::function<double(int route, int second)>;

// Draws arrivals for every second of [0, duration_s) and route into `out` (cleared first, capacity
// kept), sorted by scheduled time. Deterministic for a given rng state.
void draw_arrivals(const Scenario& sc, const RouteRate& rate_vph, double duration_s, double av_share,
                   bool conservative_avs, Rng& rng, std::vector<TripSpec>& out);

// Constant-rate arrivals with the scenario's route shares.
std::vector<TripSpec> constant_demand(const Scenario& sc, const ConstantDemand& d, Rng& rng);

// Evenly spaced arrivals (one every 3600 / rate s, from a random phase, on whole seconds) with routes
// drawn by the scenario's shares: the uniform arrivals a capacity measurement uses (SUMO's "period").
std::vector<TripSpec> uniform_demand(const Scenario& sc, const ConstantDemand& d, Rng& rng);

}  // namespace fastsim
