// Environment: episodes, activation slots, actions, reward.
#include "rl/env.hpp"

#include <cmath>

#include "sim/common/error.hpp"
#include "sim/step/step.hpp"
#include "sim/common/rng_streams.hpp"

namespace fastsim::rl {

Env::Env(const RlMap& map, const RouteTable& routes, const EnvConfig& cfg, int env_index, int num_envs)
    : map_(map),
      routes_(routes),
      cfg_(cfg),
      zones_(build_activation_map(map.net, map.rl)),
      world_(map.net, map.scenario, routes, cfg.sim),
      env_index_(env_index),
      num_envs_(num_envs),
      slots_(map.rl.max_avs_N) {
  const double steps = cfg_.decision_interval_s / cfg_.sim.step_length_s;
  if (std::fabs(steps - std::round(steps)) > 1e-9 || steps < 1)
    throw InputError("the decision interval must be a whole number of simulation steps");
  cfg_.episodes.av_share = cfg_.av_share;
  cfg_.episodes.conservative_avs = cfg_.conservative_avs;
  slot_vehicle_.assign(N(), -1);
  slot_trip_.assign(N(), -1);
  vehicle_slot_.assign(world_.capacity, -1);
  trips_.reserve(4096);
  row_xy_.resize(C());
  rows_.reserve(world_.capacity);
  candidates_.reserve(world_.capacity);
  candidate_vehicle_.reserve(world_.capacity);
  released_.reserve(N());
  activated_.reserve(N());
  reset_next();
}

void Env::reset_to(const EpisodeId& id) {
  generate_episode(map_.scenario, cfg_.episodes, id, trips_);
  start_episode(id, Rng(cfg_.episodes.seed, episode_stream(id) ^ rng_streams::kEnvEpisodeXor).next_u64());
}

void Env::reset_with(const EpisodeId& id, const std::vector<TripSpec>& trips, uint64_t world_seed) {
  trips_.assign(trips.begin(), trips.end());
  start_episode(id, world_seed);
}

void Env::start_episode(const EpisodeId& id, uint64_t world_seed) {
  episode_ = id;
  world_.reset(trips_, world_seed);
  slots_.reset(static_cast<int>(trips_.size()));
  std::fill(slot_vehicle_.begin(), slot_vehicle_.end(), -1);
  std::fill(slot_trip_.begin(), slot_trip_.end(), -1);
  std::fill(vehicle_slot_.begin(), vehicle_slot_.end(), -1);
  if (hooks_) hooks_->reset();
}

EpisodeSummary summarize_episode(const World& w) {
  EpisodeSummary sum;
  sum.valid = true;
  for (size_t t = 0; t < w.trips.spec.size(); ++t) {
    if (w.trips.spec[t].scheduled_s > w.time_s) continue;
    ++sum.scheduled;
    if (w.trips.exit_s[t] >= 0.0) ++sum.released;
  }
  sum.throughput_pct = sum.scheduled > 0 ? 100.0 * sum.released / sum.scheduled : 0.0;
  return sum;
}

void Env::reset_next() {
  if (!world_.trips.spec.empty()) last_episode_ = summarize_episode(world_);
  if (cfg_.split == EpisodeSplit::Train) {
    const int size = cfg_.episodes.train_size;
    const int index =
        static_cast<int>((static_cast<long long>(env_index_) + static_cast<long long>(cursor_) * num_envs_) % size);
    reset_to(train_episode(map_.scenario, cfg_.episodes, index));
  } else {
    reset_to(eval_episode(cfg_.episodes, cfg_.eval_condition_vph,
                          (env_index_ + cursor_ * num_envs_) % cfg_.episodes.eval_size));
  }
  ++cursor_;
}

bool Env::action_allowed(int i, int action) const {
  return rl::action_allowed(map_.net, routes_, world_.lane[i], world_.route[i], action);
}

StepResult Env::step(const int32_t* actions) {
  for (int s = 0; s < N(); ++s) {
    const int i = slot_vehicle_[s];
    const int a = actions[s];
    if (i < 0 || a < 0) continue;
    if (a >= kActions || !action_allowed(i, a))
      throw InvariantError("Env::step: action " + std::to_string(a) + " is masked for slot " + std::to_string(s));
    if (a == kActionLeft || a == kActionRight) {
      request_lane_change(world_, i, a == kActionLeft ? +1 : -1, cfg_.lane_change_request_s);
    } else {
      const double fraction = kSpeedActionFractions[a - kFirstSpeedAction];
      if (cfg_.speed_reference == SpeedReference::Driver) {
        // Full speed is no cap: the driver's own maximum on every lane it reaches before the next decision.
        set_speed_cap(world_, i, a == kFullSpeedAction ? kNoCap : fraction * world_.max_speed(i));
      } else {
        set_speed_cap(world_, i, fraction * map_.net.lanes[world_.lane[i]].speed_mps);
      }
    }
  }
  StepResult r;
  const int steps = static_cast<int>(std::lround(cfg_.decision_interval_s / cfg_.sim.step_length_s));
  double tau_sum = 0.0;
  for (int k = 0; k < steps; ++k) {
    if (hooks_) hooks_->before_step(world_);
    fastsim::step(world_);
    if (hooks_) hooks_->after_step(world_);
    for (int t : world_.released_last_step) {
      tau_sum += world_.trips.exit_s[t] - world_.trips.spec[t].scheduled_s;
      ++r.released;
    }
  }
  if (cfg_.reward_form == RewardForm::PerVehicle)
    r.reward = r.released * cfg_.eta_b + cfg_.eta_a * tau_sum;
  else
    r.reward = r.released > 0 ? cfg_.eta_b + cfg_.eta_a * tau_sum : 0.0;
  update_activation();
  r.truncated = world_.time_s >= cfg_.episodes.duration_s - 1e-9;
  return r;
}

void Env::update_activation() {
  World& w = world_;
  if (!cfg_.control_avs) return;  // no AV is ever activated
  candidates_.clear();
  candidate_vehicle_.clear();
  for (const std::vector<int>& on_lane : w.lane_vehicles)
    for (int i : on_lane) {
      const bool is_av = w.kind[i] != static_cast<uint8_t>(VehicleKind::Human);
      candidates_.push_back({w.trip[i], is_av, !w.arrived[i] && zones_.active(w.lane[i], w.pos_m[i])});
      candidate_vehicle_.push_back(i);
    }
  slots_.update(candidates_, released_, activated_);
  for (int s : released_) {
    const int i = slot_vehicle_[s];
    if (w.alive[i] && w.trip[i] == slot_trip_[s]) {  // left its zone: back to the default driver
      w.policy_controlled[i] = 0;
      set_speed_cap(w, i, kNoCap);
      w.lc_request_dir[i] = 0;
    }
    vehicle_slot_[i] = -1;
    slot_vehicle_[s] = -1;
    slot_trip_[s] = -1;
  }
  for (const SlotActivation& a : activated_) {
    const int i = candidate_vehicle_[a.candidate];
    slot_vehicle_[a.slot] = i;
    slot_trip_[a.slot] = w.trip[i];
    vehicle_slot_[i] = a.slot;
    w.policy_controlled[i] = 1;
  }
}

void Env::vehicle_table(std::vector<VehicleView>& out) const {
  const World& w = world_;
  out.clear();
  for (const std::vector<int>& on_lane : w.lane_vehicles)
    for (int i : on_lane) {
      VehicleView v;
      v.lane = w.lane[i];
      v.pos_m = w.pos_m[i];
      v.speed_mps = w.speed_mps[i];
      v.turn_signal = w.turn_signal[i];
      v.is_av = w.kind[i] != static_cast<uint8_t>(VehicleKind::Human);
      v.av_slot = vehicle_slot_[i];
      v.av_age_s = v.is_av ? w.time_s - w.trips.inserted_s[w.trip[i]] : 0.0;
      v.route = w.route[i];
      out.push_back(v);
    }
}

void Env::observe(const ObsView& out) const {
  vehicle_table(rows_);
  build_observation(map_, routes_, rows_.data(), static_cast<int>(rows_.size()), cfg_.obs_range_m, out,
                    row_xy_.data());
}

}  // namespace fastsim::rl
