// The staggered meter applied through the world's signal command (stagger_meter.hpp).
#include "control/stagger_meter.hpp"

#include <stdexcept>

#include "sim/common/error.hpp"
#include "sim/junctions/signals.hpp"

namespace fastsim::control {

StaggerSite stagger_site(const Map& map, double dt, const std::string& detector_edge, double detector_pos_m) {
  StaggerSite site;
  site.meter = meter_site(map, dt, detector_edge, detector_pos_m);
  // A link's partner: the light's link whose lane, two links on, is a zipper foe of its own lane's.
  const Network& net = map.net;
  const std::vector<int>& tl_links = net.traffic_lights[site.meter.light].links;
  auto onward = [&](int l) {
    const int lane = net.links[tl_links[l]].target_lane;
    return net.lanes[lane].links.empty() ? -1 : net.lanes[lane].links.front();
  };
  for (int l = 0; l < site.meter.links; ++l) {
    site.queue_lanes.push_back(net.links[tl_links[l]].from_lane);
    int partner = -1;
    const int mine = onward(l);
    for (int m = 0; m < site.meter.links && mine >= 0; ++m) {
      const int theirs = onward(m);
      if (m == l || theirs < 0) continue;
      for (int f : net.links[mine].foes)
        if (f == theirs) partner = m;
    }
    site.partners.push_back(partner);
  }
  site.guard_lanes = net.edges[net.edge_index(check_meter_edge(map, detector_edge))].lanes;
  return site;
}

GuardReading guard_reading(const World& w, const StaggerSite& site) {
  GuardReading r;
  for (int lane : site.guard_lanes)
    for (int i : w.lane_vehicles[lane])
      if (w.pos_m[i] >= site.meter.detector_pos_m) {
        r.speed_sum_mps += w.speed_mps[i];
        ++r.vehicles;
      }
  return r;
}

StaggerController make_stagger_controller(const StaggerParams& p, const StaggerSite& site) {
  try {
    return StaggerController(p, site.partners);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("stagger meter: ") + e.what());
  }
}

StaggerMeter::StaggerMeter(const Map& map, const StaggerParams& p, double dt, const std::string& detector_edge,
                           double detector_pos_m)
    : site_(stagger_site(map, dt, detector_edge, detector_pos_m)),
      ctl_(make_stagger_controller(p, site_)),
      queue_zone_m_(p.queue_zone_m) {
  for (const std::string& lane : site_.meter.detector_lanes)
    loops_.push_back(make_induction_loop(map.net, lane, site_.meter.detector_pos_m, dt, "meter"));
}

int StaggerMeter::queued(const World& w, int link) const {
  const int lane = site_.queue_lanes[link];
  const double from = w.net.lanes[lane].length_m - queue_zone_m_;
  int n = 0;
  for (int i : w.lane_vehicles[lane]) n += w.pos_m[i] >= from;
  return n;
}

void StaggerMeter::before_step(World& w) {
  set_signal_state(w, site_.meter.light, ctl_.before_step([&](int link) { return queued(w, link); }));
}

void StaggerMeter::after_step(const World& w) {
  double occ = 0.0;
  for (const InductionLoop& loop : loops_) occ += read_induction_loop(w, loop).occupancy_pct;
  const GuardReading g = ctl_.guard_on() ? guard_reading(w, site_) : GuardReading{};
  ctl_.after_step(occ / static_cast<double>(loops_.size()), g.speed_sum_mps, g.vehicles, w.cfg.step_length_s);
}

}  // namespace fastsim::control
