// Environment: episodes, activation slots, actions, reward.
#include "rl/env.hpp"

#include <cmath>

#include "sim/error.hpp"
#include "sim/step.hpp"

namespace fastsim::rl {

Env::Env(const Map& map, const RouteTable& routes, const EnvConfig& cfg, int env_index, int num_envs)
    : map_(map),
      routes_(routes),
      cfg_(cfg),
      zones_(build_activation_map(map.net, map.scenario)),
      world_(map.net, map.scenario, routes, cfg.sim),
      env_index_(env_index),
      num_envs_(num_envs) {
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
  reset_next();
}

void Env::reset_to(const EpisodeId& id) {
  episode_ = id;
  generate_episode(map_.scenario, cfg_.episodes, id, trips_);
  world_.reset(trips_, Rng(cfg_.episodes.seed, episode_stream(id) ^ 0xD1CE).next_u64());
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

int Env::lane_target(int i, int dir) const {
  const int lane = world_.lane[i];
  const Lane& l = map_.net.lanes[lane];
  if (l.internal) return -1;
  const int target = dir > 0 ? l.left : l.right;
  if (target < 0) return -1;
  // Only towards a lane that continues the route at least as well, or towards the route's best lane.
  const int route = world_.route[i];
  constexpr double kSameContinuation_m = 0.5;
  const bool keeps = routes_.continuation(route, target) >= routes_.continuation(route, lane) - kSameContinuation_m;
  const int best = routes_.best_lane(route, lane);
  const bool towards_best = best >= 0 && (map_.net.lanes[best].index - l.index) * dir > 0 &&
                            routes_.continuation(route, best) > routes_.continuation(route, lane) + kSameContinuation_m;
  return keeps || towards_best ? target : -1;
}

bool Env::action_allowed(int i, int action) const {
  if (action == kActionLeft) return lane_target(i, +1) >= 0;
  if (action == kActionRight) return lane_target(i, -1) >= 0;
  return action >= kFirstSpeedAction && action < kActions;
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
      const double limit = map_.net.lanes[world_.lane[i]].speed_mps;
      set_speed_cap(world_, i, kSpeedActionFractions[a - kFirstSpeedAction] * limit);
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
  // Release slots whose AV left the map or its activation zone.
  for (int s = 0; s < N(); ++s) {
    const int i = slot_vehicle_[s];
    if (i < 0) continue;
    const bool same = w.alive[i] && w.trip[i] == slot_trip_[s];
    if (same && zones_.active(w.lane[i], w.pos_m[i])) continue;
    if (same) {  // back to the default driver
      w.policy_controlled[i] = 0;
      set_speed_cap(w, i, kNoCap);
      w.lc_request_dir[i] = 0;
    }
    vehicle_slot_[i] = -1;
    slot_vehicle_[s] = -1;
    slot_trip_[s] = -1;
  }
  if (!cfg_.control_avs) return;
  // Activate AVs that entered a zone, in lane order, into the lowest free slots.
  int free_slot = 0;
  for (const std::vector<int>& on_lane : w.lane_vehicles)
    for (int i : on_lane) {
      if (w.kind[i] == static_cast<uint8_t>(VehicleKind::Human) || vehicle_slot_[i] >= 0 || w.arrived[i]) continue;
      if (!zones_.active(w.lane[i], w.pos_m[i])) continue;
      while (free_slot < N() && slot_vehicle_[free_slot] >= 0) ++free_slot;
      if (free_slot == N()) return;  // more AVs than slots: the rest keep driving by default
      slot_vehicle_[free_slot] = i;
      slot_trip_[free_slot] = w.trip[i];
      vehicle_slot_[i] = free_slot;
      w.policy_controlled[i] = 1;
    }
}

void Env::observe(const ObsView& out) const {
  const World& w = world_;
  const Scenario& sc = map_.scenario;
  const int c_max = C(), n_max = N();
  std::fill(out.state_mask, out.state_mask + c_max, 0.0f);
  std::fill(out.features, out.features + c_max * kFeatures, 0.0f);
  std::fill(out.av_mask, out.av_mask + n_max, 0.0f);
  std::fill(out.av_row, out.av_row + n_max, -1);
  std::fill(out.obs_mask, out.obs_mask + n_max * c_max, 0.0f);
  std::fill(out.action_mask, out.action_mask + n_max * kActions, 0.0f);
  const double sx = 1.0 / (sc.box_max_x - sc.box_min_x), sy = 1.0 / (sc.box_max_y - sc.box_min_y);
  // Rows: vehicles in lane order; positions kept for the observation mask.
  int row = 0;
  std::vector<Point>& row_xy = row_xy_;
  for (const std::vector<int>& on_lane : w.lane_vehicles)
    for (int i : on_lane) {
      if (row == c_max) break;
      double heading = 0.0;
      const Point p = map_.net.position_at(w.lane[i], w.pos_m[i], &heading);
      row_xy[row] = p;
      float* f = out.features + row * kFeatures;
      f[0] = static_cast<float>((p.x - sc.box_min_x) * sx);
      f[1] = static_cast<float>((p.y - sc.box_min_y) * sy);
      f[2] = static_cast<float>(std::sin(heading));
      f[3] = static_cast<float>(std::cos(heading));
      f[4] = static_cast<float>(w.speed_mps[i] / map_.net.lanes[w.lane[i]].speed_mps);
      f[5] = static_cast<float>(w.turn_signal[i]);
      const bool is_av = w.kind[i] != static_cast<uint8_t>(VehicleKind::Human);
      const int slot = vehicle_slot_[i];
      f[6] = !is_av ? -1.0f : (slot >= 0 ? 1.0f : 0.0f);
      f[7] = is_av ? static_cast<float>((w.time_s - w.trips.inserted_s[w.trip[i]]) / kTravelTimeScale_s) : -1.0f;
      out.state_mask[row] = 1.0f;
      if (slot >= 0) {
        out.av_row[slot] = row;
        out.av_mask[slot] = 1.0f;
        float* am = out.action_mask + slot * kActions;
        for (int a = 0; a < kActions; ++a) am[a] = action_allowed(i, a) ? 1.0f : 0.0f;
      }
      ++row;
    }
  const double r2 = cfg_.obs_range_m * cfg_.obs_range_m;
  for (int s = 0; s < n_max; ++s) {
    const int me = out.av_row[s];
    if (me < 0) continue;
    float* om = out.obs_mask + s * c_max;
    for (int j = 0; j < row; ++j) {
      const double dx = row_xy[j].x - row_xy[me].x, dy = row_xy[j].y - row_xy[me].y;
      om[j] = dx * dx + dy * dy <= r2 ? 1.0f : 0.0f;
    }
    om[me] = 1.0f;  // every AV sees itself
  }
}

}  // namespace fastsim::rl
