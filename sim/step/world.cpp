// World construction, episode reset, slot management and the commands.
#include "sim/step/world.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "sim/common/error.hpp"
#include "sim/junctions/signals.hpp"
#include "sim/common/rng_streams.hpp"

namespace fastsim {

const char* car_follow_name(CarFollowModel m) { return m == CarFollowModel::Krauss ? "krauss" : "idm"; }

CarFollowModel parse_car_follow(const std::string& name) {
  if (name == "idm") return CarFollowModel::Idm;
  if (name == "krauss") return CarFollowModel::Krauss;
  throw InputError("unknown car-following model '" + name + "' (use idm or krauss)");
}

void check_step_length(double dt) {
  for (double allowed : {1.0, 0.5, 0.25, 0.1})
    if (std::fabs(dt - allowed) < 1e-9) return;
  throw InputError("step length " + std::to_string(dt) + " s is not one of 1, 0.5, 0.25, 0.1");
}

std::array<VehicleType, kNumVehicleKinds> world_types(const SimConfig& cfg) {
  std::array<VehicleType, kNumVehicleKinds> t = vehicle_types(cfg.car_follow);
  if (cfg.sigma >= 0)
    for (VehicleType& v : t) v.sigma = cfg.sigma;
  return t;
}

World::World(const Network& n, const Scenario& s, const RouteTable& r, SimConfig c) : net(n), sc(s), routes(r), cfg(c) {
  check_step_length(cfg.step_length_s);
  types = world_types(cfg);
  for (int k = 0; k < kNumVehicleKinds; ++k) cf[k] = car_follow_params(types[k], cfg.step_length_s);
  sg_decay = std::pow(0.5, cfg.step_length_s);
  sg_decay_equal = std::pow(0.8, cfg.step_length_s);
  // Vehicles never overlap, so no lane holds more than length / (shortest vehicle) of them: the slots of
  // the map's fullest state (a reused slot keeps its index, so the capacity changes no result).
  double min_length = types[0].length_m;
  for (const VehicleType& t : types) min_length = std::min(min_length, t.length_m);
  lane_vehicles.resize(net.lanes.size());
  lane_vehicles_next.resize(net.lanes.size());
  double total = 0.0;
  for (size_t l = 0; l < net.lanes.size(); ++l) {
    const int cap_lane = static_cast<int>(net.lanes[l].length_m / min_length) + 2;
    lane_vehicles[l].reserve(cap_lane);
    lane_vehicles_next[l].reserve(cap_lane);
    total += cap_lane;
  }
  capacity = static_cast<int>(total) + 16;
  each_vehicle_column([&](auto& col, auto start) { col.assign(capacity, start); });
  free_slots.reserve(capacity);
  scratch.reserve(capacity);
  scratch_mps.assign(capacity, 0.0);
  last_blocked.assign(net.lanes.size(), -1);
  first_blocked.assign(net.lanes.size(), -1);
  lane_brutto_m.assign(net.lanes.size(), 0.0);
  lane_dens_m.assign(net.lanes.size(), 0.0);
  lc_view.assign(capacity, LaneChangeView{});
  lane_touched.assign(net.lanes.size(), 0);
  released_last_step.reserve(capacity);
  link_signal.assign(net.links.size(), SignalState::Off);
  signal_phase.assign(net.traffic_lights.size(), 0);
  signal_phase_end_s.assign(net.traffic_lights.size(), 0.0);
  signal_external.assign(net.traffic_lights.size(), 0);
  link_av_stop.assign(net.links.size(), 0);
  signal_state.assign(net.traffic_lights.size(), std::string());
  entry_trips.resize(sc.entry_edges.size());
  entry_cursor.assign(sc.entry_edges.size(), 0);
  reset({});
}

void World::reset(const std::vector<TripSpec>& new_trips, uint64_t rng_seed) {
  rng = Rng(rng_seed, rng_streams::kDawdling);
  time_s = 0.0;
  step_index = 0;
  stats = StepStats{};
  trips.spec = new_trips;
  trips.inserted_s.assign(new_trips.size(), -1.0);
  trips.exit_s.assign(new_trips.size(), -1.0);
  std::fill(alive.begin(), alive.end(), 0);
  released_last_step.clear();
  free_slots.clear();
  for (int s = capacity - 1; s >= 0; --s) free_slots.push_back(s);
  for (auto& l : lane_vehicles) l.clear();
  reset_signals(*this);
  for (auto& e : entry_trips) e.clear();
  std::fill(entry_cursor.begin(), entry_cursor.end(), 0);
  for (size_t t = 0; t < new_trips.size(); ++t) {
    if (t > 0 && new_trips[t].scheduled_s < new_trips[t - 1].scheduled_s)
      throw InvariantError("World::reset: trips must be sorted by scheduled time");
    if (new_trips[t].route < 0 || new_trips[t].route >= static_cast<int>(sc.routes.size()))
      throw InvariantError("World::reset: trip with unknown route");
    entry_trips[sc.entry_of_route(new_trips[t].route)].push_back(static_cast<int>(t));
  }
}

int World::num_waiting() const {
  int n = 0;
  for (size_t e = 0; e < entry_trips.size(); ++e)
    for (size_t k = entry_cursor[e]; k < entry_trips[e].size(); ++k) {
      if (trips.spec[entry_trips[e][k]].scheduled_s > time_s + 1e-9) break;
      ++n;
    }
  return n;
}

int World::add_vehicle(int trip_id, int lane_idx, double pos, double speed) {
  if (free_slots.empty()) return -1;
  const int s = free_slots.back();
  free_slots.pop_back();
  const TripSpec& spec = trips.spec[trip_id];
  each_vehicle_column([&](auto& col, auto start) { col[s] = start; });  // nothing of the slot's last vehicle stays
  alive[s] = 1;
  trip[s] = trip_id;
  route[s] = spec.route;
  kind[s] = static_cast<uint8_t>(spec.kind);
  lane[s] = lane_idx;
  pos_m[s] = pos;
  speed_mps[s] = speed;
  length_m[s] = types[kind[s]].length_m;
  speed_factor[s] = spec.speed_factor;
  lookahead_speed_mps[s] = speed;
  std::vector<int>& lv = lane_vehicles[lane_idx];
  const auto at = std::upper_bound(lv.begin(), lv.end(), pos, [&](double p, int o) { return p < pos_m[o]; });
  lv.insert(at, s);
  for (size_t k = 0; k < lv.size(); ++k) rank[lv[k]] = static_cast<int>(k);
  trips.inserted_s[trip_id] = time_s;
  return s;
}

int World::spawn_vehicle(int route_idx, VehicleKind k, int lane_idx, double pos, double speed, double sf) {
  if (route_idx < 0 || route_idx >= static_cast<int>(sc.routes.size()))
    throw InputError("spawn_vehicle: unknown route");
  if (lane_idx < 0 || lane_idx >= static_cast<int>(net.lanes.size())) throw InputError("spawn_vehicle: unknown lane");
  if (routes.step(route_idx, lane_idx).next_lane == kOffRoute)
    throw InputError("spawn_vehicle: lane '" + net.lanes[lane_idx].id + "' is not on route '" +
                     sc.routes[route_idx].id + "'");
  TripSpec spec;
  spec.scheduled_s = time_s;
  spec.route = route_idx;
  spec.kind = k;
  spec.speed_factor = sf;
  trips.spec.push_back(spec);
  trips.inserted_s.push_back(-1.0);
  trips.exit_s.push_back(-1.0);
  const int s = add_vehicle(static_cast<int>(trips.spec.size()) - 1, lane_idx, pos, speed);
  if (s < 0) throw InputError("spawn_vehicle: the world is full");
  return s;
}

void World::remove_vehicle(int s) {
  std::vector<int>& lv = lane_vehicles[lane[s]];
  lv.erase(lv.begin() + rank[s]);
  for (size_t k = rank[s]; k < lv.size(); ++k) rank[lv[k]] = static_cast<int>(k);
  alive[s] = 0;
  rank[s] = -1;
  lane[s] = -1;
  free_slots.push_back(s);
}

void World::sort_lane(int l) {
  std::vector<int>& lv = lane_vehicles[l];
  // Insertion sort: the order is nearly always already right; ties keep their previous order.
  for (size_t i = 1; i < lv.size(); ++i) {
    const int v = lv[i];
    size_t j = i;
    while (j > 0 && pos_m[lv[j - 1]] > pos_m[v]) {
      lv[j] = lv[j - 1];
      --j;
    }
    lv[j] = v;
  }
  for (size_t k = 0; k < lv.size(); ++k) rank[lv[k]] = static_cast<int>(k);
}

void set_speed_cap(World& w, int slot, double cap_mps) {
  if (!(cap_mps >= 0.0)) throw InputError("speed cap must be non-negative");
  w.speed_cap_mps[slot] = cap_mps;
}

void request_lane_change(World& w, int slot, int dir, double duration_s) {
  if (dir != -1 && dir != 1) throw InputError("lane-change direction must be -1 (right) or +1 (left)");
  w.lc_request_dir[slot] = static_cast<int8_t>(dir);
  w.lc_request_until_s[slot] = w.time_s + duration_s;
}

}  // namespace fastsim
