// The fastsim side of a case: the same trips as the exported .rou.xml, stepped with the timer around
// the step only, observed after every step like the SUMO side.
#include <chrono>
#include <memory>

#include "control/meter.hpp"
#include "sim/episode.hpp"
#include "sim/step.hpp"
#include "sim/vehicle_type.hpp"
#include "validation/simulators.hpp"

namespace fastsim::validation {

CaseResult run_fastsim_case(const CaseSpec& c, const Map& map, const RouteTable& routes,
                            const std::vector<TripSpec>& trips) {
  SimConfig cfg;
  cfg.step_length_s = c.step_length_s;
  cfg.car_follow = parse_car_follow(c.car_follow);
  World w(map.net, map.scenario, routes, cfg);
  w.reset(trips, episode_rng_seed(c.seed, c.episode));  // as fastsim-run: the same Krauss dawdling
  BottleneckObserver obs(map.scenario.bottlenecks, static_cast<int>(trips.size()));
  std::unique_ptr<control::AlineaMeter> meter;
  if (c.controller == "alinea")
    meter = std::make_unique<control::AlineaMeter>(map, c.alinea, c.step_length_s, c.alinea_detector_edge,
                                                   c.alinea_detector_pos_m);
  double wall = 0.0;
  while (w.time_s < c.duration_s - 1e-9) {
    if (meter) meter->before_step(w);
    const auto t0 = std::chrono::steady_clock::now();
    step(w);
    if (meter) meter->after_step(w);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    obs.begin_step();
    for (int s = 0; s < w.capacity; ++s)
      if (w.alive[s]) obs.vehicle(w.trip[s], map.net.lanes[w.lane[s]].edge, w.pos_m[s], w.speed_mps[s]);
    obs.end_step(w.time_s);
  }
  CaseResult r;
  r.simulator = "fastsim";
  r.version = "fastsim 0.1.0";
  r.inserted_s = w.trips.inserted_s;
  r.exit_s = w.trips.exit_s;
  r.stats = w.stats;
  r.bottlenecks = obs.take();
  r.step_wall_s = wall;
  return r;
}

}  // namespace fastsim::validation
