// Episode runner.
#include "sim/traffic/episode.hpp"

#include <memory>
#include <string>

#include "sim/common/error.hpp"
#include "sim/io/fcd_writer.hpp"
#include "sim/step/step.hpp"
#include "sim/common/rng_streams.hpp"

namespace fastsim {

void start_episode(World& w, const EpisodeSpec& spec) {
  Rng rng(spec.seed, rng_streams::kConstantArrivalsBase + static_cast<uint64_t>(spec.episode));
  const std::vector<TripSpec> trips = constant_demand(w.sc, spec.demand, rng);
  w.reset(trips, rng.next_u64());
}

void run_trips(World& w, const std::vector<TripSpec>& trips, double duration_s, const std::string& fcd_path,
               uint64_t rng_seed, StepHooks* hooks) {
  w.reset(trips, rng_seed);
  if (hooks) hooks->reset();
  std::unique_ptr<FcdWriter> fcd;
  if (!fcd_path.empty()) fcd = std::make_unique<FcdWriter>(fcd_path);
  while (w.time_s < duration_s - 1e-9) {
    const double t = w.time_s;
    if (hooks) hooks->before_step(w);
    step(w);
    if (hooks) hooks->after_step(w);
    if (fcd) fcd->write_step(w, t);
  }
  if (fcd) fcd->finish();
}

void run_episode(World& w, const EpisodeSpec& spec, const std::string& fcd_path) {
  Rng rng(spec.seed, rng_streams::kConstantArrivalsBase + static_cast<uint64_t>(spec.episode));
  const std::vector<TripSpec> trips = constant_demand(w.sc, spec.demand, rng);
  run_trips(w, trips, spec.demand.duration_s, fcd_path, rng.next_u64());
}

uint64_t episode_rng_seed(uint64_t seed, int episode) {
  return Rng(seed, rng_streams::kEpisodeDawdlingBase + static_cast<uint64_t>(episode)).next_u64();
}

void check_conservation(const World& w) {
  // The last step (which began at time_s - dt) inserted trips scheduled up to its start.
  const double last_step_start = w.time_s - w.cfg.step_length_s;
  long long due = 0, waiting = 0;
  for (size_t t = 0; t < w.trips.spec.size(); ++t)
    if (w.trips.spec[t].scheduled_s <= last_step_start + 1e-9) {
      ++due;
      if (w.trips.inserted_s[t] < 0.0) ++waiting;
    }
  const long long present = w.num_present();
  if (due != waiting + present + w.stats.left)
    throw InvariantError("vehicle conservation broken at t=" + std::to_string(w.time_s) + ": scheduled " +
                         std::to_string(due) + " != waiting " + std::to_string(waiting) + " + present " +
                         std::to_string(present) + " + left " + std::to_string(w.stats.left));
}

}  // namespace fastsim
