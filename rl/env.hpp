// One RL environment (SPEC §5): a world on a map, an episode of the split, the activated-AV slots,
// actions applied through the simulator's commands, and the reward. Observations are written by
// observe() into caller-owned buffers; nothing is allocated per step.
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include "sim/traffic/episode.hpp"
#include "rl/activation.hpp"
#include "rl/activation_slots.hpp"
#include "rl/env_config.hpp"
#include "rl/movements.hpp"
#include "rl/observation.hpp"
#include "sim/net/route_table.hpp"
#include "rl/rl_scenario.hpp"
#include "sim/step/world.hpp"

namespace fastsim::rl {

// What an episode achieved, kept when the env moves on to its next episode.
struct EpisodeSummary {
  bool valid = false;
  long long scheduled = 0, released = 0;
  double throughput_pct = 0.0;
};

// Vehicles scheduled so far and released, of the episode the world is running.
EpisodeSummary summarize_episode(const World& w);

struct StepResult {
  double reward = 0.0;
  int released = 0;
  bool truncated = false;  // the episode reached its duration (time limit, not a terminal state)
};

class Env {
 public:
  // env_index / num_envs: this env works through training episodes env_index, env_index + num_envs, ...
  Env(const RlMap& map, const RouteTable& routes, const EnvConfig& cfg, int env_index = 0, int num_envs = 1);

  int C() const { return map_.rl.max_vehicles_C; }
  int N() const { return map_.rl.max_avs_N; }

  // Starts the next episode of this env's share of the split.
  void reset_next();
  void reset_to(const EpisodeId& id);
  // Starts an episode with these trips (e.g. the very vehicles exported to SUMO) and this seed of the
  // world's in-step randomness instead of generating them from `id` (kept as episode()).
  void reset_with(const EpisodeId& id, const std::vector<TripSpec>& trips, uint64_t world_seed);
  // Applies actions[N] (one per AV slot; ignored for empty slots, -1 = keep the previous command) and
  // simulates one decision interval.
  StepResult step(const int32_t* actions);
  void observe(const ObsView& out) const;
  // The vehicles of the state in row order (lane order) as observe() reads them.
  void vehicle_table(std::vector<VehicleView>& out) const;
  // A controller acting around every simulation step (a signal meter such as ALINEA); it is reset with
  // every episode. nullptr detaches it. Not owned.
  void attach_step_hooks(StepHooks* hooks) { hooks_ = hooks; }

  const EnvConfig& config() const { return cfg_; }
  const World& world() const { return world_; }
  World& world() { return world_; }
  const EpisodeId& episode() const { return episode_; }
  int episode_cursor() const { return cursor_; }
  void set_episode_cursor(int cursor) { cursor_ = cursor; }
  const EpisodeSummary& last_episode() const { return last_episode_; }
  int slot_vehicle(int slot) const { return slot_vehicle_[slot]; }  // world slot of an AV slot, -1 if empty
  // CVTSC (EnvConfig::virtual_signals): the movements in slot order and whether each one's virtual
  // signal shows stop.
  const std::vector<Movement>& movements() const { return movements_; }
  bool movement_stopped(int m) const { return movement_stop_[m] != 0; }

 private:
  void start_episode(const EpisodeId& id, uint64_t world_seed);  // of the trips in trips_
  void update_activation();
  void set_virtual_signals(const int32_t* actions);
  void observe_movements(const ObsView& out) const;
  bool action_allowed(int vehicle, int action) const;

  const RlMap& map_;
  const RouteTable& routes_;
  EnvConfig cfg_;
  ActivationMap zones_;
  World world_;
  int env_index_, num_envs_;
  int cursor_ = 0;  // training: the next episode is env_index + cursor * num_envs; eval: episode cursor
  EpisodeId episode_;
  std::vector<TripSpec> trips_;
  ActivationSlots slots_;          // which trip holds which AV slot (shared with the SUMO side)
  std::vector<SlotCandidate> candidates_;  // scratch of update_activation(): the vehicles in lane order
  std::vector<int> candidate_vehicle_;     // ... and their world slots
  std::vector<int> released_;
  std::vector<SlotActivation> activated_;
  std::vector<int> slot_vehicle_;  // [N] world slot, -1 empty
  std::vector<int> slot_trip_;     // [N] trip of that vehicle (slots of world vehicles are recycled)
  std::vector<int> vehicle_slot_;  // [capacity] AV slot of a world slot, -1 none
  EpisodeSummary last_episode_;
  StepHooks* hooks_ = nullptr;
  std::vector<Movement> movements_;      // CVTSC: slot m is movement m
  std::vector<uint8_t> movement_stop_;   // ... its virtual signal shows stop
  std::vector<double> movement_since_s_; // ... since when it shows what it shows
  mutable std::vector<Point> row_xy_;        // [C] scratch of observe(): positions of the state's rows
  mutable std::vector<VehicleView> rows_;    // scratch of observe(): the vehicle table
};

}  // namespace fastsim::rl
