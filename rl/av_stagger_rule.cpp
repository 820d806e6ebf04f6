// The staggered meter made of AVs (av_stagger_rule.hpp).
#include "rl/av_stagger_rule.hpp"

#include <algorithm>

#include "sim/common/error.hpp"

namespace fastsim::rl {

namespace {
constexpr double kSiteStep_s = 1.0;  // the site's own detectors (ALINEA's) are not read: the cycle is fixed

control::StaggerParams virtual_meter(const AvStaggerParams& p) {
  if (!(p.rate_vph > 0.0 && p.rate_vph <= 1e4)) throw InputError("--av-stagger-rate must be within (0, 10000] veh/h");
  control::StaggerParams s = control::stagger_recipe();
  const double stretch = s.rate.initial_rate_vph / p.rate_vph;
  s.rate.initial_rate_vph = p.rate_vph;
  s.rate.min_cycle_s = s.rate.green_s + s.rate.yellow_s;
  s.rate.max_cycle_s = 600.0;
  s.guard_cycle_s = std::min(600.0, s.guard_cycle_s * stretch);
  return s;
}
}  // namespace

AvStaggerRule::AvStaggerRule(const Map& map, const AvStaggerParams& p)
    : map_(map),
      site_(control::stagger_site(map, kSiteStep_s)),
      ctl_(control::make_stagger_controller(virtual_meter(p), site_)) {
  const Network& net = map.net;
  lane_link_.assign(net.lanes.size(), -1);
  const std::vector<int>& links = net.traffic_lights[site_.meter.light].links;
  for (int l = 0; l < site_.meter.links; ++l) lane_link_[net.links[links[l]].target_lane] = l;
}

void AvStaggerRule::reset() {
  ctl_.reset();
  started_ = false;
  released_.clear();
}

void AvStaggerRule::act(const Env& env, int32_t* actions) {
  const World& w = env.world();
  if (released_.size() != static_cast<size_t>(w.capacity)) released_.assign(w.capacity, 0);
  // The guard's reading over the interval that just ended (the stagger meter reads it after each step).
  if (started_) {
    const control::GuardReading g = control::guard_reading(w, site_);
    ctl_.after_step(0.0, g.speed_sum_mps, g.vehicles, env.config().decision_interval_s);
  }
  started_ = true;
  // A slot's vehicle that is not on a lane after the light is not (or no longer) one the rule released.
  for (int i = 0; i < w.capacity; ++i)
    if (!w.alive[i] || lane_link_[w.lane[i]] < 0) released_[i] = 0;
  const std::vector<int>& links = map_.net.traffic_lights[site_.meter.light].links;
  const std::string& state = ctl_.before_step([&](int link) {
    int n = 0;
    for (int i : w.lane_vehicles[map_.net.links[links[link]].target_lane]) n += w.speed_mps[i] < kQueuedMps;
    return n;
  });
  for (int s = 0; s < env.N(); ++s) {
    const int i = env.slot_vehicle(s);
    if (i < 0) {
      actions[s] = -1;
      continue;
    }
    const int link = lane_link_[w.lane[i]];
    if (link >= 0 && !released_[i] && state[link] == 'G') released_[i] = 1;
    actions[s] = link >= 0 && !released_[i] ? kFirstSpeedAction : kFullSpeedAction;
  }
}

}  // namespace fastsim::rl
