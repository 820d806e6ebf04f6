// The AV hold rule: a density switch with hysteresis over the activated AVs of one edge.
#include "rl/av_hold_rule.hpp"

#include <algorithm>

#include "sim/common/error.hpp"

namespace fastsim::rl {
namespace {
constexpr double kVehicleSpacing_m = 7.5;  // length + minGap of the default car, as a jam's spacing
}  // namespace

AvHoldRule::AvHoldRule(const Map& map, const AvHoldParams& p) : map_(map), p_(p) {
  hold_edge_ = map.net.edge_index(p.hold_edge);
  density_edge_ = map.net.edge_index(p.density_edge);
  if (hold_edge_ < 0) throw InputError("--hold-edge: map " + map.scenario.name + " has no edge '" + p.hold_edge + "'");
  if (density_edge_ < 0)
    throw InputError("--hold-density-edge: map " + map.scenario.name + " has no edge '" + p.density_edge + "'");
  if (!(p.off >= 0 && p.off <= p.on && p.on <= 1))
    throw InputError("--hold-on and --hold-off must satisfy 0 <= off <= on <= 1");
  for (int l : map.net.edges[density_edge_].lanes) density_length_m_ += map.net.lanes[l].length_m;
}

void AvHoldRule::act(const Env& env, int32_t* actions) {
  if (p_.seen) return act_on_what_is_seen(env, actions);
  const World& w = env.world();
  int n = 0;
  for (int i = 0; i < w.capacity; ++i)
    if (w.alive[i] && map_.net.lanes[w.lane[i]].edge == density_edge_) ++n;
  const double density = n * kVehicleSpacing_m / density_length_m_;
  if (density > p_.on) holding_ = true;
  if (density < p_.off) holding_ = false;
  for (int s = 0; s < env.N(); ++s) {
    const int i = env.slot_vehicle(s);
    if (i < 0) {
      actions[s] = -1;
      continue;
    }
    const bool here = map_.net.lanes[w.lane[i]].edge == hold_edge_;
    actions[s] = here && holding_ ? kFirstSpeedAction : kFullSpeedAction;
  }
}

void AvHoldRule::act_on_what_is_seen(const Env& env, int32_t* actions) const {
  constexpr double kStoppedMps = 0.5;  // below this the AV counts as holding
  const World& w = env.world();
  const Edge& dens = map_.net.edges[density_edge_];
  const double dens_len = map_.net.lanes[dens.lanes.front()].length_m;
  const double lanes = static_cast<double>(dens.lanes.size());
  const double range = env.config().obs_range_m;
  // The activated AVs already holding on the hold edge: an AV that sees one ahead holds too, so that
  // the AVs of the edge hold together, as the global form makes them.
  std::vector<double> holding_at;
  for (int s = 0; s < env.N(); ++s) {
    const int i = env.slot_vehicle(s);
    if (i >= 0 && map_.net.lanes[w.lane[i]].edge == hold_edge_ && w.speed_mps[i] < kStoppedMps)
      holding_at.push_back(w.pos_m[i]);
  }
  for (int s = 0; s < env.N(); ++s) {
    const int i = env.slot_vehicle(s);
    if (i < 0) {
      actions[s] = -1;
      continue;
    }
    actions[s] = kFullSpeedAction;
    if (map_.net.lanes[w.lane[i]].edge != hold_edge_) continue;
    // How far into the density edge (assumed to follow the hold edge) this AV sees.
    const double to_end = map_.net.lanes[w.lane[i]].length_m - w.pos_m[i];
    const double seen = std::min(dens_len, range - to_end);
    const bool sees_a_hold = std::any_of(holding_at.begin(), holding_at.end(), [&](double x) {
      return x > w.pos_m[i] && x - w.pos_m[i] <= range;
    });
    if (p_.follow && sees_a_hold) {
      actions[s] = kFirstSpeedAction;
      continue;
    }
    if (seen < kMinSeen_m) continue;
    int n = 0;
    for (int l : dens.lanes)
      for (int j : w.lane_vehicles[l])
        if (w.pos_m[j] <= seen) ++n;
    const double density = n * kVehicleSpacing_m / (lanes * seen);
    const bool stopped = w.speed_mps[i] < kStoppedMps;
    if (stopped ? density >= p_.off : density > p_.on) actions[s] = kFirstSpeedAction;
  }
}

}  // namespace fastsim::rl
