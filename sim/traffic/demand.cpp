// Poisson arrivals per second and route.
#include "sim/traffic/demand.hpp"

#include <cmath>

#include "sim/common/error.hpp"

namespace fastsim {

void draw_arrivals(const Scenario& sc, const RouteRate& rate_vph, double duration_s, double av_share,
                   bool conservative_avs, Rng& rng, std::vector<TripSpec>& out) {
  if (!(av_share >= 0.0 && av_share <= 1.0)) throw InputError("AV share must be within [0, 1]");
  out.clear();
  const VehicleType human = human_type();
  const int seconds = static_cast<int>(duration_s);
  for (int t = 0; t < seconds; ++t)
    for (int r = 0; r < static_cast<int>(sc.routes.size()); ++r) {
      const int n = rng.poisson(rate_vph(r, t) / 3600.0);
      for (int k = 0; k < n; ++k) {
        TripSpec trip;
        trip.scheduled_s = t;
        trip.route = r;
        if (rng.uniform() < av_share) trip.kind = conservative_avs ? VehicleKind::ConservativeAv : VehicleKind::Av;
        // All our types share the passenger-car speed distribution normc(1, 0.1, 0.2, 2).
        trip.speed_factor = rng.truncated_normal(human.speed_factor_mean, human.speed_factor_dev, 0.2, 2.0);
        out.push_back(trip);
      }
    }
}

std::vector<TripSpec> constant_demand(const Scenario& sc, const ConstantDemand& d, Rng& rng) {
  if (!(d.demand_vph >= 0.0)) throw InputError("demand must be non-negative");
  std::vector<TripSpec> trips;
  draw_arrivals(
      sc, [&](int r, int) { return d.demand_vph * sc.routes[r].share; }, d.duration_s, d.av_share, d.conservative_avs,
      rng, trips);
  return trips;
}

std::vector<TripSpec> uniform_demand(const Scenario& sc, const ConstantDemand& d, Rng& rng) {
  if (!(d.demand_vph > 0.0 && std::isfinite(d.demand_vph))) throw InputError("demand must be positive and finite");
  if (!(d.av_share >= 0.0 && d.av_share <= 1.0)) throw InputError("AV share must be within [0, 1]");
  const VehicleType human = human_type();
  const double headway_s = 3600.0 / d.demand_vph;
  std::vector<TripSpec> trips;
  for (double t = rng.uniform() * headway_s; t < d.duration_s; t += headway_s) {
    TripSpec trip;
    trip.scheduled_s = std::floor(t);
    double u = rng.uniform(), acc = 0.0;
    trip.route = static_cast<int>(sc.routes.size()) - 1;
    for (int r = 0; r < static_cast<int>(sc.routes.size()); ++r)
      if (u < (acc += sc.routes[r].share)) {
        trip.route = r;
        break;
      }
    if (rng.uniform() < d.av_share) trip.kind = d.conservative_avs ? VehicleKind::ConservativeAv : VehicleKind::Av;
    trip.speed_factor = rng.truncated_normal(human.speed_factor_mean, human.speed_factor_dev, 0.2, 2.0);
    trips.push_back(trip);
  }
  return trips;
}

}  // namespace fastsim
