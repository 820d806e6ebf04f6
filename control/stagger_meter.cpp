// The staggered meter applied through the world's signal command (stagger_meter.hpp).
#include "control/stagger_meter.hpp"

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
  for (const std::string& lane : site.detector_lanes)
    loops_.push_back(make_induction_loop(map.net, lane, site.detector_pos_m, dt, "meter"));
}

void StaggerMeter::reset() {
  alinea_.reset();
  stagger_.reset();
}

void StaggerMeter::before_step(World& w) {
  step_cycle_s_ = alinea_.cycle_s();
  for (int l = 0; l < stagger_.links(); ++l) {
    const MeterLight m = stagger_.light(l, step_cycle_s_);
    state_[l] = m == MeterLight::Green ? 'G' : m == MeterLight::Yellow ? 'y' : 'r';
  }
  set_signal_state(w, light_, state_);
}

void StaggerMeter::after_step(const World& w) {
  double occ = 0.0;
  for (const InductionLoop& loop : loops_) occ += read_induction_loop(w, loop).occupancy_pct;
  alinea_.observe(occ / static_cast<double>(loops_.size()), w.cfg.step_length_s);
  stagger_.advance(w.cfg.step_length_s, step_cycle_s_);
}

}  // namespace fastsim::control
