// The AV yield rule: activated AVs on priority approaches stop for the waiting vehicles they see.
#include "rl/av_yield_rule.hpp"

#include <algorithm>
#include <cmath>

#include "sim/common/error.hpp"

namespace fastsim::rl {
namespace {
constexpr double kStandingMps = 0.1;  // SUMO's waiting-time threshold (World::waiting_s counts from it)

// The link a vehicle takes next along its route, -1 at the route's end.
int next_link(const World& w, int i) {
  const Lane& ln = w.net.lanes[w.lane[i]];
  if (ln.internal) return ln.links.empty() ? -1 : ln.links.front();
  return w.routes.step(w.route[i], w.lane[i]).link;
}
}  // namespace

AvYieldRule::AvYieldRule(const Map& map, const AvYieldParams& p) : map_(map), p_(p) {
  if (!(p.within_m > 0)) throw InputError("--yield-within must be > 0 m");
  if (!(p.max_hold_s > 0)) throw InputError("--yield-max-hold must be > 0 s");
  if (!(p.waiting_s >= 0)) throw InputError("--yield-waiting must be >= 0 s");
}

void AvYieldRule::reset() {
  trip_.clear();
  held_s_.clear();
  done_.clear();
}

bool waits_to_cross(const World& w, int j, int lane, double waiting_s) {
  if (w.waiting_s[j] < waiting_s || w.speed_mps[j] > kStandingMps) return false;
  const int lk = next_link(w, j);
  if (lk < 0) return false;
  const Network& net = w.net;
  if (!net.lanes[w.lane[j]].internal && net.lanes[w.lane[j]].length_m - w.pos_m[j] > AvYieldRule::kStopLineReach_m)
    return false;
  const Link& link = net.links[lk];
  return std::any_of(link.must_yield.begin(), link.must_yield.end(),
                     [&](int f) { return net.links[f].from_lane == lane; });
}

void AvYieldRule::act(const Env& env, int32_t* actions) {
  const World& w = env.world();
  const Network& net = map_.net;
  if (static_cast<int>(trip_.size()) != w.capacity) {
    trip_.assign(w.capacity, -1);
    held_s_.assign(w.capacity, 0.0);
    done_.assign(w.capacity, 0);
  }
  const double range = env.config().obs_range_m;
  for (int s = 0; s < env.N(); ++s) {
    const int i = env.slot_vehicle(s);
    if (i < 0) {
      actions[s] = -1;
      continue;
    }
    if (trip_[i] != w.trip[i]) {  // a new vehicle in this slot
      trip_[i] = w.trip[i];
      held_s_[i] = 0.0;
      done_[i] = 0;
    }
    actions[s] = kFullSpeedAction;
    const int lane = w.lane[i];
    const Lane& ln = net.lanes[lane];
    if (ln.internal || done_[i]) continue;
    const double to_line = ln.length_m - w.pos_m[i];
    const double decel = w.cf[w.kind[i]].krauss.decel_mps2;
    const double v = w.speed_mps[i];
    if (to_line > p_.within_m || to_line < v * v / (2.0 * decel) + kStopMargin_m) continue;
    const Point me = net.position_at(lane, w.pos_m[i]);
    bool yield = false;
    for (int j = 0; j < w.capacity && !yield; ++j) {
      if (!w.alive[j] || j == i || !waits_to_cross(w, j, lane, p_.waiting_s)) continue;
      const Point other = net.position_at(w.lane[j], w.pos_m[j]);
      yield = std::hypot(other.x - me.x, other.y - me.y) <= range;
    }
    if (!yield) continue;
    actions[s] = kFirstSpeedAction;
    held_s_[i] += env.config().decision_interval_s;
    if (held_s_[i] >= p_.max_hold_s) done_[i] = 1;
  }
}

}  // namespace fastsim::rl
