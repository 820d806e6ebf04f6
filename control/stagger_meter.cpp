// The staggered meter applied through the world's signal command (stagger_meter.hpp).
#include "control/stagger_meter.hpp"

#include <algorithm>
#include <stdexcept>

#include "control/meter.hpp"
#include "sim/common/error.hpp"
#include "sim/junctions/signals.hpp"

namespace fastsim::control {

namespace {

Alinea make_rate(const AlineaParams& p) {
  if (*alinea_params_problem(p)) throw InputError(std::string("stagger meter: ") + alinea_params_problem(p));
  return Alinea(p);
}

Stagger make_stagger(const StaggerParams& p, int links) {
  std::vector<double> o = p.offsets.empty() ? default_stagger_offsets(links) : p.offsets;
  if (static_cast<int>(o.size()) != links)
    throw InputError("stagger meter: " + std::to_string(o.size()) + " offsets for a light of " +
                     std::to_string(links) + " links");
  try {
    return Stagger(o, p.rate.green_s, p.rate.yellow_s);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("stagger meter: ") + e.what());
  }
}

}  // namespace

StaggerMeter::StaggerMeter(const Map& map, const StaggerParams& p, double dt, const std::string& detector_edge,
                           double detector_pos_m)
    : alinea_(make_rate(p.rate)),
      stagger_(make_stagger(p, meter_site(map, dt, detector_edge, detector_pos_m).links)) {
  const MeterSite site = meter_site(map, dt, detector_edge, detector_pos_m);
  light_ = site.light;
  state_.assign(static_cast<size_t>(site.links), 'r');
  pair_choice_ = p.pair_choice;
  queue_zone_m_ = p.queue_zone_m;
  green_s_ = p.rate.green_s;
  yellow_s_ = p.rate.yellow_s;
  // A link's partner: the light's link whose lane, two links on, is a zipper foe of its own lane's.
  const Network& net = map.net;
  const std::vector<int>& tl_links = net.traffic_lights[light_].links;
  auto onward = [&](int l) {
    const int lane = net.links[tl_links[l]].target_lane;
    return net.lanes[lane].links.empty() ? -1 : net.lanes[lane].links.front();
  };
  for (int l = 0; l < site.links; ++l) {
    queue_lane_.push_back(net.links[tl_links[l]].from_lane);
    int partner = -1;
    const int mine = onward(l);
    for (int m = 0; m < site.links && mine >= 0; ++m) {
      const int theirs = onward(m);
      if (m == l || theirs < 0) continue;
      for (int f : net.links[mine].foes)
        if (f == theirs) partner = m;
    }
    partner_.push_back(partner);
  }
  guard_speed_ = p.guard_speed_mps;
  guard_release_ = std::max(p.guard_release_mps, p.guard_speed_mps);
  guard_cycle_ = p.guard_cycle_s;
  if (guard_speed_ > 0.0 && !(guard_cycle_ >= p.rate.green_s + p.rate.yellow_s))
    throw InputError("stagger meter: the guard's cycle must hold the green and the yellow");
  guard_lanes_ = net.edges[net.edge_index(check_meter_edge(map, detector_edge))].lanes;
  guard_from_m_ = site.detector_pos_m;
  reset();
  for (const std::string& lane : site.detector_lanes)
    loops_.push_back(make_induction_loop(map.net, lane, site.detector_pos_m, dt, "meter"));
}

void StaggerMeter::reset() {
  alinea_.reset();
  stagger_.reset();
  was_green_.assign(partner_.size(), 0);
  guarding_ = false;
  since_green_s_.assign(partner_.size(), 1e9);
}

int StaggerMeter::queued(const World& w, int link) const {
  const int lane = queue_lane_[link];
  const double from = w.net.lanes[lane].length_m - queue_zone_m_;
  int n = 0;
  for (int i : w.lane_vehicles[lane]) n += w.pos_m[i] >= from;
  return n;
}

void StaggerMeter::before_step(World& w) {
  step_cycle_s_ = guarding_ ? guard_cycle_ : alinea_.cycle_s();
  const int links = stagger_.links();
  if (!pair_choice_) {
    for (int l = 0; l < links; ++l) {
      const MeterLight m = stagger_.light(l, step_cycle_s_);
      state_[l] = m == MeterLight::Green ? 'G' : m == MeterLight::Yellow ? 'y' : 'r';
    }
  } else {
    // Greens start where the fixed schedule starts one; each goes to the link or its partner, whichever
    // has more queued (the link itself on a tie).
    for (int l = 0; l < links; ++l) {
      const bool green = stagger_.light(l, step_cycle_s_) == MeterLight::Green;
      if (green && !was_green_[l]) {
        const int p = partner_[l];
        const int to = p >= 0 && queued(w, p) > queued(w, l) ? p : l;
        since_green_s_[to] = 0.0;
      }
      was_green_[l] = green;
    }
    constexpr double kEps = 1e-9;
    for (int l = 0; l < links; ++l)
      state_[l] = since_green_s_[l] < green_s_ - kEps                 ? 'G'
                  : since_green_s_[l] < green_s_ + yellow_s_ - kEps ? 'y'
                                                                    : 'r';
  }
  set_signal_state(w, light_, state_);
}

void StaggerMeter::after_step(const World& w) {
  double occ = 0.0;
  for (const InductionLoop& loop : loops_) occ += read_induction_loop(w, loop).occupancy_pct;
  alinea_.observe(occ / static_cast<double>(loops_.size()), w.cfg.step_length_s);
  stagger_.advance(w.cfg.step_length_s, step_cycle_s_);
  for (double& t : since_green_s_) t += w.cfg.step_length_s;
  if (guard_speed_ > 0.0) {
    double sum = 0.0;
    int n = 0;
    for (int lane : guard_lanes_)
      for (int i : w.lane_vehicles[lane])
        if (w.pos_m[i] >= guard_from_m_) {
          sum += w.speed_mps[i];
          ++n;
        }
    const double v = n > 0 ? sum / n : 1e9;  // nobody there: nothing slowed
    if (v < guard_speed_) guarding_ = true;
    if (v > guard_release_) guarding_ = false;
  }
}

}  // namespace fastsim::control
