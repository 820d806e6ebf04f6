// Environment: episodes, activation slots, actions, reward.
#include "rl/env.hpp"

#include <cmath>

#include "sim/common/error.hpp"
#include "sim/junctions/signals.hpp"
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
  if (cfg_.virtual_signals) {
    movements_ = junction_movements(map.net);
    if (movements_.empty())
      throw InputError("map " + map.scenario.name + " has no intersection: virtual signals (cvtsc) need a junction "
                       "that two roads enter");
    if (static_cast<int>(movements_.size()) > N() || static_cast<int>(movements_.size()) >= C())
      throw InputError("map " + map.scenario.name + ": its " + std::to_string(movements_.size()) +
                       " movements do not fit the state (max_avs_N " + std::to_string(N()) + ", max_vehicles_C " +
                       std::to_string(C()) + ")");
    movement_stop_.assign(movements_.size(), 0);
    movement_since_s_.assign(movements_.size(), 0.0);
  }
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
  std::fill(movement_stop_.begin(), movement_stop_.end(), 0);  // the world's virtual signals start at go
  std::fill(movement_since_s_.begin(), movement_since_s_.end(), 0.0);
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
  if (cfg_.virtual_signals) set_virtual_signals(actions);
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
  if (!cfg_.control_avs || cfg_.virtual_signals) return;  // no AV is ever activated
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
  if (cfg_.virtual_signals) observe_movements(out);
}

void Env::set_virtual_signals(const int32_t* actions) {
  for (size_t m = 0; m < movements_.size(); ++m) {
    const int a = actions[m];
    if (a < 0) continue;  // keep what it shows
    if (a != kFirstSpeedAction && a != kFullSpeedAction)
      throw InvariantError("Env::step: action " + std::to_string(a) + " is masked for movement " + std::to_string(m));
    const uint8_t stop = a == kFirstSpeedAction;
    if (stop == movement_stop_[m]) continue;
    movement_stop_[m] = stop;
    movement_since_s_[m] = world_.time_s;
    for (int link : movements_[m].links) set_av_stop(world_, link, stop);
  }
}

// The movements' tokens in the last rows of the state (over the vehicles beyond C - M): position and
// heading of the stop line, v = 1 while it shows go, l = its turn, c = +1 (the policy's), t = time since
// it last switched. Each sees every row; it may stop or go.
void Env::observe_movements(const ObsView& out) const {
  const RlScenario& sc = map_.rl;
  const int c_max = C(), m_count = static_cast<int>(movements_.size());
  const double sx = 1.0 / (sc.box_max_x - sc.box_min_x), sy = 1.0 / (sc.box_max_y - sc.box_min_y);
  for (int m = 0; m < m_count; ++m) {
    const Movement& mv = movements_[m];
    const int row = c_max - m_count + m;
    out.state_mask[row] = 1.0f;
    float* f = out.features + row * kFeatures;
    f[0] = static_cast<float>((mv.stop_line.x - sc.box_min_x) * sx);
    f[1] = static_cast<float>((mv.stop_line.y - sc.box_min_y) * sy);
    f[2] = static_cast<float>(std::sin(mv.heading_rad));
    f[3] = static_cast<float>(std::cos(mv.heading_rad));
    f[4] = movement_stop_[m] ? 0.0f : 1.0f;
    f[5] = static_cast<float>(mv.turn);
    f[6] = 1.0f;
    f[7] = static_cast<float>((world_.time_s - movement_since_s_[m]) / kTravelTimeScale_s);
  }
  for (int m = 0; m < m_count; ++m) {
    out.av_mask[m] = 1.0f;
    out.av_row[m] = c_max - m_count + m;
    std::copy(out.state_mask, out.state_mask + c_max, out.obs_mask + m * c_max);
    float* am = out.action_mask + m * kActions;
    std::fill(am, am + kActions, 0.0f);
    am[kFirstSpeedAction] = 1.0f;
    am[kFullSpeedAction] = 1.0f;
  }
}

}  // namespace fastsim::rl
