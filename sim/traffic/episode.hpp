// Running one episode on a map: the piece shared by fastsim-run, the benchmark and the tests. The world
// is reset with the episode's trips and stepped to the duration.
#pragma once
#include <cstdint>
#include <string>

#include "sim/traffic/demand.hpp"
#include "sim/step/world.hpp"

namespace fastsim {

// Something that acts around every simulation step through the world's commands and detectors (a
// signal controller): reset at the start of each episode, then called before and after each step.
struct StepHooks {
  virtual ~StepHooks() = default;
  virtual void reset() {}
  virtual void before_step(World&) {}
  virtual void after_step(const World&) {}
};

struct EpisodeSpec {
  ConstantDemand demand;
  uint64_t seed = 1;
  int episode = 0;  // random stream of the episode: (seed, episode)
};

// Draws the episode's trips (deterministic in seed and episode) and resets the world with them.
void start_episode(World& w, const EpisodeSpec& spec);

// start_episode, then steps to demand.duration_s; writes FCD trajectories when fcd_path is non-empty.
void run_episode(World& w, const EpisodeSpec& spec, const std::string& fcd_path = "");

// Resets the world with `trips` and steps to duration_s (FCD trajectories when fcd_path is non-empty).
void run_trips(World& w, const std::vector<TripSpec>& trips, double duration_s, const std::string& fcd_path = "",
               uint64_t rng_seed = 0, StepHooks* hooks = nullptr);

// The in-step random seed of episode `episode` of a run with `seed` (fastsim-run, validation: the same
// episode gets the same Krauss dawdling wherever it runs).
uint64_t episode_rng_seed(uint64_t seed, int episode);

// Conservation check (scheduled so far = waiting + present + left); throws InvariantError if broken.
void check_conservation(const World& w);

}  // namespace fastsim
