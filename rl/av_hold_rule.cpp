// The AV hold rule: a density switch with hysteresis over the activated AVs of one edge.
#include "rl/av_hold_rule.hpp"

#include "sim/error.hpp"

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

}  // namespace fastsim::rl
