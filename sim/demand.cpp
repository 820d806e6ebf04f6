// Constant-rate random arrivals (a Poisson count per second and route).
#include "sim/demand.hpp"

#include <algorithm>

#include "sim/error.hpp"

namespace fastsim {

std::vector<TripSpec> constant_demand(const Scenario& sc, const ConstantDemand& d, Rng& rng) {
  if (!(d.demand_vph >= 0.0)) throw InputError("demand must be non-negative");
  if (!(d.av_share >= 0.0 && d.av_share <= 1.0)) throw InputError("AV share must be within [0, 1]");
  const VehicleType human = human_type();
  std::vector<TripSpec> trips;
  const int seconds = static_cast<int>(d.duration_s);
  for (int t = 0; t < seconds; ++t)
    for (int r = 0; r < static_cast<int>(sc.routes.size()); ++r) {
      const int n = rng.poisson(d.demand_vph * sc.routes[r].share / 3600.0);
      for (int k = 0; k < n; ++k) {
        TripSpec trip;
        trip.scheduled_s = t;
        trip.route = r;
        if (rng.uniform() < d.av_share) trip.kind = d.conservative_avs ? VehicleKind::ConservativeAv : VehicleKind::Av;
        // All our types share the passenger-car speed distribution normc(1, 0.1, 0.2, 2).
        trip.speed_factor = rng.truncated_normal(human.speed_factor_mean, human.speed_factor_dev, 0.2, 2.0);
        trips.push_back(trip);
      }
    }
  return trips;
}

}  // namespace fastsim
